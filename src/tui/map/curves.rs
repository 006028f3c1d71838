//! The map view's bifurcation curves (`C`): the curves of folds (LP), period
//! doublings (PD) and grazings (GR) of the periodic orbits over the open
//! map's rectangle, with their codimension-two points
//! (`gearscope::orbit::curves`, as `gearscope curves`), computed in the
//! background and drawn over the cells by [`super::overlay`].
//!
//! Conventions: the overlay belongs to a map window — its base preset, its
//! two keys and their ranges — and is kept apart from the map's cells (the
//! map's rows and the curves are two jobs; neither waits for the other).
//! While the overlay is on, every change of the open window (zoom, typed
//! range, new axes) starts the new window's curves, latest wins; turning it
//! off or closing the map cancels a running job. The work is bounded: the
//! explorer's settings ([`SEEDS`], [`MAX_PERIOD`], [`MAX_POINTS`]) and the
//! up-front estimate against the preset's work budget (`solver.max_steps`),
//! refused with the reason before any work.

use gearscope::orbit::curves::{
    CurveControl, CurveError, CurveSet, CurveSpec, Progress, curves, estimate, validate,
};
use gearscope::preset::Preset;

use super::MapState;
use crate::tui::job::{Command, Job, JobCtx, JobEvent, JobMsg, Task};

/// Seed lines (one-parameter continuations along x).
pub const SEEDS: usize = 2;
/// Longest period of the orbits whose curves are followed.
pub const MAX_PERIOD: usize = 2;
/// Most points per curve.
pub const MAX_POINTS: usize = 200;

/// What the curves worker posts: progress, then the curves.
pub type CurvesMsg = JobMsg<Progress, Box<CurveSet>>;

/// One computation of curves.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvesJob {
    /// The map's base preset.
    pub preset: Preset,
    /// The keys, ranges and settings.
    pub spec: CurveSpec,
}

impl CurvesJob {
    /// The curves over the window of map `m`, at the explorer's settings.
    pub fn for_map(m: &MapState) -> Self {
        let (x, y) = (&m.spec.x, &m.spec.y);
        let mut spec = CurveSpec::new(&x.key, [x.from, x.to], &y.key, [y.from, y.to]);
        spec.seeds = SEEDS;
        spec.max_period = MAX_PERIOD;
        spec.max_points = MAX_POINTS;
        CurvesJob {
            preset: m.base.clone(),
            spec,
        }
    }
}

/// A curve error as the explorer says it: the key's own reason, without
/// the command line's flag names.
fn explain(e: CurveError) -> String {
    match e {
        CurveError::Key { source, .. } => source.to_string(),
        CurveError::SameParameter { x, y, parameter } => format!(
            "{x} and {y} both set the dimensionless parameter {parameter}: choose two independent axes (x, y)"
        ),
        e => e.to_string(),
    }
}

impl Task for CurvesJob {
    type Update = Progress;
    type Output = Box<CurveSet>;
    const THREAD: &'static str = "gearscope-curves";

    fn run(&self, ctx: &JobCtx<'_, Progress>) -> Result<Option<Box<CurveSet>>, String> {
        let plane = validate(&self.preset, &self.spec).map_err(explain)?;
        let steps = estimate(&plane, &self.spec).map_err(explain)?;
        let budget = self.preset.solver.max_steps;
        if steps > budget as f64 {
            return Err(format!(
                "these curves would take about {} solver steps, above the work budget of {budget} steps (solver.max_steps): zoom in or raise solver.max_steps",
                gearscope::numfmt::sig(steps, 2)
            ));
        }
        let post = |p: Progress| (ctx.post)(p);
        let control = CurveControl {
            cancel: Some(ctx.cancel),
            progress: Some(&post),
        };
        match curves(&self.preset, &self.spec, &control) {
            Ok(set) => Ok(Some(Box::new(set))),
            Err(CurveError::Cancelled) => Ok(None),
            Err(e) => Err(explain(e)),
        }
    }
}

/// The overlay's state: whether it is on, its job (with the newest curves)
/// and what the newest job is for.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CurvesState {
    /// The user turned the overlay on (`C`).
    pub on: bool,
    /// The job and its newest curves.
    pub job: Job<Box<CurveSet>>,
    /// Progress of the running job.
    pub progress: Progress,
    /// What the newest job is (or was) for.
    pub basis: Option<CurvesJob>,
}

impl CurvesState {
    /// The curves of `m`'s window, when they are the newest result (a
    /// finished job of this window), else `None`.
    pub fn for_map(&self, m: &MapState) -> Option<&CurveSet> {
        let current = self.basis.as_ref()? == &CurvesJob::for_map(m);
        let fresh = self.job.result_gen == self.job.gen_ && !self.job.running;
        self.job.result.as_deref().filter(|_| current && fresh)
    }

    /// Whether the newest job is for `m`'s window.
    pub fn is_for(&self, m: &MapState) -> bool {
        self.basis.as_ref() == Some(&CurvesJob::for_map(m))
    }

    /// Bring the job in line with the open map (`None`: the view is
    /// closed): start the window's curves when the overlay is on and they
    /// are not (being) computed, cancel a running job that is not wanted.
    pub fn sync(&mut self, open: Option<&MapState>) -> Option<Command<CurvesJob>> {
        let wanted = open.filter(|_| self.on).map(CurvesJob::for_map);
        match wanted {
            None => {
                let cancel = self.job.cancel();
                if cancel.is_some() {
                    self.basis = None;
                }
                cancel
            }
            Some(w) if self.basis.as_ref() == Some(&w) && self.job.gen_ > 0 => {
                let done = self.job.result_gen == self.job.gen_ || self.job.error.is_some();
                if self.job.running || done {
                    None
                } else {
                    self.start(w)
                }
            }
            Some(w) => self.start(w),
        }
    }

    fn start(&mut self, job: CurvesJob) -> Option<Command<CurvesJob>> {
        self.basis = Some(job.clone());
        self.job.error = None;
        self.progress = Progress::default();
        Some(self.job.start(job))
    }

    /// Apply a worker message; returns whether anything changed.
    pub fn update(&mut self, msg: CurvesMsg) -> bool {
        if !self.job.is_live(msg.gen_) {
            return false;
        }
        match msg.event {
            JobEvent::Update(p) => self.progress = p,
            JobEvent::Done { result, elapsed_ms } => self.job.finish(result, elapsed_ms),
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::map::MapState;

    fn map(xi: usize, yi: usize) -> MapState {
        let mut m = MapState::new(1, xi, yi, &Preset::default());
        m.job.running = false;
        m
    }

    #[test]
    fn the_overlay_follows_the_window_latest_wins_and_closing_cancels() {
        let (a, b) = (map(0, 1), map(2, 1));
        let mut c = CurvesState::default();
        assert_eq!(c.sync(Some(&a)), None, "off: nothing to do");
        c.on = true;
        let Some(Command::Start { gen_, job }) = c.sync(Some(&a)) else {
            panic!("on: the window's curves start");
        };
        assert_eq!(job.spec.x, a.spec.x.key);
        assert_eq!(job.spec.y_range, [a.spec.y.from, a.spec.y.to]);
        assert_eq!((job.spec.seeds, job.spec.max_period), (SEEDS, MAX_PERIOD));
        assert_eq!(c.sync(Some(&a)), None, "running: not restarted");
        let Some(Command::Start { gen_: newer, .. }) = c.sync(Some(&b)) else {
            panic!("a new window restarts");
        };
        assert!(newer > gen_);
        assert!(
            !c.update(JobMsg::update(gen_, Progress::default())),
            "stale"
        );
        let p = Progress {
            lines: 1,
            curves: 2,
            points: 30,
        };
        assert!(c.update(JobMsg::update(newer, p)));
        assert_eq!(c.progress, p);
        assert!(c.for_map(&b).is_none(), "nothing finished yet");
        assert_eq!(c.sync(None), Some(Command::Cancel), "closing cancels");
        assert!(!c.update(JobMsg::done(newer, Err("late".into()), 1)));
    }

    #[test]
    fn finished_curves_are_drawn_for_their_window_only_and_an_error_is_kept() {
        let (a, b) = (map(0, 1), map(2, 1));
        let mut c = CurvesState {
            on: true,
            ..CurvesState::default()
        };
        let Some(Command::Start { gen_, job }) = c.sync(Some(&a)) else {
            panic!("starts");
        };
        let set = CurveSet {
            spec: job.spec.clone(),
            curves: Vec::new(),
            codim2: Vec::new(),
            notes: Vec::new(),
            seeds: [0, 0],
            solver_steps: 0,
        };
        assert!(c.update(JobMsg::done(gen_, Ok(Box::new(set)), 10)));
        assert!(c.for_map(&a).is_some());
        assert!(c.for_map(&b).is_none(), "another window");
        assert_eq!(c.sync(Some(&a)), None, "finished: not recomputed");
        let Some(Command::Start { gen_: g2, .. }) = c.sync(Some(&b)) else {
            panic!("starts");
        };
        assert!(c.update(JobMsg::done(g2, Err("refused".into()), 1)));
        assert_eq!(c.sync(Some(&b)), None, "a failed window is not retried");
        assert_eq!(c.job.error.as_deref(), Some("refused"));
        assert!(c.for_map(&b).is_none() && c.for_map(&a).is_none());
    }
}
