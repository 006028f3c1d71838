//! The sweep's background job: the bifurcation sweep of one key on the rayon
//! pool, at a shortened transient and recording per point (a sweep takes
//! seconds), cancellable inside its points.

use std::sync::atomic::AtomicBool;

use gearscope::bifurcation::{Direction, SweepSpec, sweep};
use gearscope::physical::StiffnessCache;
use gearscope::preset::Preset;
use gearscope::simulate::Control;

use super::view_model::SweepView;
use crate::tui::job::{JobCtx, Task, throttled};

/// Longest transient and recording of one sweep point (keeps a sweep to seconds).
const SWEEP_TRANSIENT: i64 = 200;
const SWEEP_RECORDED: i64 = 128;

/// One bifurcation sweep to run.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepJob {
    /// The base preset.
    pub preset: Preset,
    /// Dotted key swept.
    pub key: String,
    /// Start value.
    pub from: f64,
    /// End value.
    pub to: f64,
    /// Number of steps.
    pub steps: usize,
    /// Up, down or both (hysteresis).
    pub direction: Direction,
}

fn compute_sweep(
    job: &SweepJob,
    cache: &StiffnessCache,
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<Option<SweepView>, String> {
    let mut preset = job.preset.clone();
    preset.solver.transient_periods = preset.solver.transient_periods.min(SWEEP_TRANSIENT);
    preset.solver.recorded_periods = preset.solver.recorded_periods.min(SWEEP_RECORDED);
    let spec = SweepSpec {
        key: job.key.clone(),
        from: job.from,
        to: job.to,
        steps: job.steps,
        direction: job.direction,
        parallel: true,
    };
    let control = Control {
        cancel: Some(cancel),
        progress: Some(progress),
        stiffness: Some(cache),
    };
    match sweep(&preset, &spec, &control) {
        Ok(s) => Ok(Some(SweepView::from_sweep(
            &s,
            job.from,
            job.to,
            job.direction,
        ))),
        Err(e) if e.is_cancelled() => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

impl Task for SweepJob {
    type Update = f64;
    type Output = Box<SweepView>;
    const THREAD: &'static str = "gearscope-sweep";

    fn run(&self, ctx: &JobCtx<'_, f64>) -> Result<Option<Box<SweepView>>, String> {
        let progress = throttled(ctx.post);
        compute_sweep(self, ctx.cache, ctx.cancel, &progress).map(|r| r.map(Box::new))
    }
}
