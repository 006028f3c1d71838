//! The basins view (`B`): the basins of attraction of the current point
//! over the phase plane at mesh phase 0 — for each initial condition of a
//! [`NX`] × [`NV`] grid the attractor it reaches (`gearscope::basins`:
//! periodic ones exact by shooting, aperiodic ones by recurrence, cells
//! that do not settle shown as such) — computed in the background
//! ([`worker`]) and drawn by [`view`].
//!
//! Conventions: the window is the current response's phase-plane extent
//! (x and v = dx/dτ in the equation's dimensionless units) widened by
//! [`WIDEN`] on each side (a fixed window around the origin before a
//! response exists). Latest wins: a change of the preset while the view is
//! open cancels the running grid and starts the new point's; closing the
//! view cancels it; a finished grid of the same preset and window is shown
//! again without recomputing.

pub mod view;
pub mod worker;

use gearscope::basins::{BasinProgress, BasinResult, BasinSpec};
use gearscope::preset::Preset;

use super::job::{Command, Job, JobEvent, JobMsg};

/// Initial conditions along x.
pub const NX: usize = 48;
/// Initial conditions along v (two per character row: half-blocks).
pub const NV: usize = 32;
/// Mesh periods each initial condition may take to settle.
pub const MAX_PERIODS: usize = 400;
/// The window is the phase plane's extent plus this fraction of its width
/// on each side.
pub const WIDEN: f64 = 0.5;

/// What the basins worker posts: progress, then the grid.
pub type BasinsMsg = JobMsg<BasinProgress, Box<BasinResult>>;

/// One grid to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinsJob {
    /// The point.
    pub preset: Preset,
    /// The grid of initial conditions.
    pub spec: BasinSpec,
}

/// The basins view's state.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BasinsState {
    /// The view is open.
    pub open: bool,
    /// The job and its newest grid.
    pub job: Job<Box<BasinResult>>,
    /// The preset and grid the newest job is (or was) for.
    pub basis: Option<(Preset, BasinSpec)>,
}

/// The grid for a phase-plane extent `[x_lo, x_hi]`, `[v_lo, v_hi]`.
pub fn grid(x: [f64; 2], v: [f64; 2]) -> BasinSpec {
    let widen = |[lo, hi]: [f64; 2], fallback: f64| {
        let (lo, hi) = if lo.is_finite() && hi.is_finite() && hi > lo {
            (lo, hi)
        } else {
            (-fallback, fallback)
        };
        let pad = (WIDEN * (hi - lo)).max(0.05);
        (lo - pad, hi + pad)
    };
    let (x0, x1) = widen(x, 1.0);
    let (v0, v1) = widen(v, 1.0);
    let mut spec = BasinSpec::new((x0, x1, NX), (v0, v1, NV));
    spec.max_periods = MAX_PERIODS;
    spec
}

impl BasinsState {
    /// Open the view on `preset` with the grid `spec` (the finished grid
    /// kept when it is of the same point and window).
    pub fn open(&mut self, preset: &Preset, spec: BasinSpec) -> Option<Command<BasinsJob>> {
        self.open = true;
        self.refresh(preset, spec)
    }

    /// Close the view, cancelling a running grid.
    pub fn close(&mut self) -> Option<Command<BasinsJob>> {
        self.open = false;
        let cancel = self.job.cancel();
        if cancel.is_some() {
            self.basis = None;
        }
        cancel
    }

    /// The point changed: while open, start its grid (latest wins).
    pub fn refresh(&mut self, preset: &Preset, spec: BasinSpec) -> Option<Command<BasinsJob>> {
        if !self.open {
            return None;
        }
        let wanted = (preset.clone(), spec.clone());
        if self.basis.as_ref() == Some(&wanted) && (self.job.running || self.job.result.is_some()) {
            return None;
        }
        self.basis = Some(wanted);
        self.job.error = None;
        self.job.result = None;
        Some(self.job.start(BasinsJob {
            preset: preset.clone(),
            spec,
        }))
    }

    /// Apply a worker message; returns whether anything changed.
    pub fn update(&mut self, msg: BasinsMsg) -> bool {
        if !self.job.is_live(msg.gen_) {
            return false;
        }
        match msg.event {
            JobEvent::Update(p) => {
                self.job.progress = p.done as f64 / p.total.max(1) as f64;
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
    fn the_latest_point_wins_and_closing_cancels() {
        let p = Preset::default();
        let spec = grid([-1.0, 1.0], [-0.5, 0.5]);
        let mut b = BasinsState::default();
        assert_eq!(b.refresh(&p, spec.clone()), None, "closed: nothing to do");
        let Some(Command::Start { gen_, job }) = b.open(&p, spec.clone()) else {
            panic!("opening starts the grid");
        };
        assert_eq!((job.spec.x0.2, job.spec.v0.2), (NX, NV));
        assert_eq!(
            b.refresh(&p, spec.clone()),
            None,
            "same point: not restarted"
        );
        let mut q = p.clone();
        q.operating.speed_rpm += 100.0;
        let Some(Command::Start { gen_: newer, .. }) = b.refresh(&q, spec.clone()) else {
            panic!("a new point restarts");
        };
        assert!(newer > gen_);
        let progress = BasinProgress { done: 3, total: 12 };
        assert!(!b.update(JobMsg::update(gen_, progress)), "stale");
        assert!(b.update(JobMsg::update(newer, progress)));
        assert_eq!(b.job.progress, 0.25);
        assert_eq!(b.close(), Some(Command::Cancel));
        assert!(!b.open);
        assert!(!b.update(JobMsg::done(newer, Err("late".into()), 1)));
    }

    #[test]
    fn the_window_widens_the_extent_and_survives_a_degenerate_one() {
        let s = grid([0.0, 2.0], [-1.0, 1.0]);
        assert_eq!((s.x0.0, s.x0.1), (-1.0, 3.0));
        assert_eq!((s.v0.0, s.v0.1), (-2.0, 2.0));
        let d = grid([f64::NAN, 1.0], [0.3, 0.3]);
        assert!(d.x0.0 < d.x0.1 && d.v0.0 < d.v0.1);
        assert!(gearscope::basins::validate(&d).is_ok());
    }
}
