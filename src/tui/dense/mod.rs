//! Dense attractors: once the current point's regime is chaotic, its
//! Poincaré section keeps filling in the background — the simulation
//! continued from its final state without the early stop, in chunks of
//! [`CHUNK_PERIODS`] mesh periods, each chunk's points posted as it ends —
//! up to [`DENSE_TARGET`] points. Latest wins: any change of the preset
//! cancels it (the shell drops it with the simulation it belongs to). The
//! Poincaré panel draws the points as a density ([`density`]).

pub mod density;
pub mod worker;

use gearscope::preset::Preset;

use super::job::{Command, Job, JobEvent, JobMsg};

/// Poincaré points a dense section stops at.
pub const DENSE_TARGET: usize = 30_000;

/// Mesh periods simulated per chunk (one Poincaré point each).
pub const CHUNK_PERIODS: usize = 1000;

/// What the dense worker posts: each chunk's points (x, x′), then the end.
pub type DenseMsg = JobMsg<Box<Vec<(f64, f64)>>, ()>;

/// One dense section to fill.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseJob {
    /// The preset simulated.
    pub preset: Preset,
    /// The state to continue from (the simulation's final state, at phase 0).
    pub start: [f64; 2],
    /// Points to reach.
    pub target: usize,
}

/// The dense section of the current point.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DenseState {
    /// The job (running, its error, its wall time).
    pub job: Job<()>,
    /// The points so far, in the order computed.
    pub points: Vec<(f64, f64)>,
    /// The preset the points belong to.
    pub basis: Option<Preset>,
}

impl DenseState {
    /// Fill the section of `preset` from `start` (the points so far dropped).
    pub fn start(&mut self, preset: &Preset, start: [f64; 2]) -> Command<DenseJob> {
        self.points.clear();
        self.job.error = None;
        self.basis = Some(preset.clone());
        self.job.start(DenseJob {
            preset: preset.clone(),
            start,
            target: DENSE_TARGET,
        })
    }

    /// The point changed: drop the section, cancelling its job.
    pub fn drop_section(&mut self) -> Option<Command<DenseJob>> {
        self.points.clear();
        self.basis = None;
        self.job.cancel()
    }

    /// The points of `preset`'s section, when there are any.
    pub fn points_for(&self, preset: &Preset) -> Option<&[(f64, f64)]> {
        (self.basis.as_ref() == Some(preset) && !self.points.is_empty()).then_some(&self.points[..])
    }

    /// Apply a worker message; returns whether anything changed.
    pub fn update(&mut self, msg: DenseMsg) -> bool {
        if !self.job.is_live(msg.gen_) {
            return false;
        }
        match msg.event {
            JobEvent::Update(batch) => {
                let room = DENSE_TARGET.saturating_sub(self.points.len());
                self.points.extend(batch.into_iter().take(room));
                self.job.progress = self.points.len() as f64 / DENSE_TARGET as f64;
            }
            JobEvent::Done { result, elapsed_ms } => self.job.finish(result, elapsed_ms),
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_fill_the_section_until_the_point_changes() {
        let p = Preset::default();
        let mut d = DenseState::default();
        let Command::Start { gen_, job } = d.start(&p, [1.0, 0.0]) else {
            panic!("a start");
        };
        assert_eq!((job.start, job.target), ([1.0, 0.0], DENSE_TARGET));
        assert!(d.update(JobMsg::update(gen_, Box::new(vec![(1.0, 0.1); 10]))));
        assert!(
            !d.update(JobMsg::update(gen_ + 1, Box::new(vec![(0.0, 0.0)]))),
            "stale"
        );
        assert_eq!(d.points_for(&p).map(<[_]>::len), Some(10));
        let mut other = p.clone();
        other.operating.speed_rpm += 1.0;
        assert!(d.points_for(&other).is_none());
        // Never more than the target.
        d.update(JobMsg::update(
            gen_,
            Box::new(vec![(1.0, 0.1); DENSE_TARGET]),
        ));
        assert_eq!(d.points.len(), DENSE_TARGET);
        assert_eq!(d.drop_section(), Some(Command::Cancel));
        assert!(d.points_for(&p).is_none());
        assert!(!d.update(JobMsg::done(gen_, Ok(()), 1)), "cancelled");
    }
}
