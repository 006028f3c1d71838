//! The dense section's background job: the preset's model (from the
//! worker's stiffness cache), then chunk after chunk of [`CHUNK_PERIODS`]
//! mesh periods without the early stop or the Lyapunov exponents, each
//! started from the last one's final state, posting its Poincaré points,
//! until the target is reached or the job is cancelled. Each chunk passes
//! the preset's work budget like any simulation.

use std::sync::atomic::{AtomicBool, Ordering};

use gearscope::budget;
use gearscope::physical::StiffnessCache;
use gearscope::simulate::{Control, SimulationSettings, simulate};

use super::{CHUNK_PERIODS, DenseJob};
use crate::tui::job::{JobCtx, Task, cached_model};

/// Fill `job`'s section, posting each chunk's points; `Ok(false)` when
/// cancelled.
pub fn fill(
    job: &DenseJob,
    cache: &StiffnessCache,
    cancel: &AtomicBool,
    post: &(dyn Fn(Vec<(f64, f64)>) + Sync),
) -> Result<bool, String> {
    let Some(model) = cached_model(&job.preset, cache, cancel)? else {
        return Ok(false);
    };
    let mut settings = SimulationSettings::from_preset(&job.preset);
    settings.early_stop = false;
    settings.lyapunov = false;
    settings.transient_periods = 0;
    settings.recorded_periods = CHUNK_PERIODS;
    settings.trace_periods = 1;
    budget::check(&model.params, &settings, job.preset.solver.max_steps)
        .map_err(|e| e.to_string())?;
    let control = Control {
        cancel: Some(cancel),
        progress: None,
    };
    let (mut state, mut n) = (job.start, 0);
    while n < job.target {
        if cancel.load(Ordering::Relaxed) {
            return Ok(false);
        }
        settings.initial = Some(state);
        let sim = match simulate(&model.params, &settings, &control) {
            Ok(s) => s,
            Err(e) if e.is_cancelled() => return Ok(false),
            Err(e) => return Err(e.to_string()),
        };
        let points: Vec<(f64, f64)> = sim
            .poincare
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .map(|p| (p[0], p[1]))
            .collect();
        if points.is_empty() {
            return Err("the continued simulation gave no Poincaré points".into());
        }
        n += points.len();
        state = sim.final_state;
        post(points);
    }
    Ok(true)
}

impl Task for DenseJob {
    type Update = Box<Vec<(f64, f64)>>;
    type Output = ();
    const THREAD: &'static str = "gearscope-dense";

    fn run(&self, ctx: &JobCtx<'_, Box<Vec<(f64, f64)>>>) -> Result<Option<()>, String> {
        let post = |v: Vec<(f64, f64)>| (ctx.post)(Box::new(v));
        fill(self, ctx.cache, ctx.cancel, &post).map(|done| done.then_some(()))
    }
}
