//! The simulation's background job: the stiffness of the preset's pair
//! (from the worker's cache when the geometry did not change), the work
//! budget check, then the simulation, cancellable inside both stages.

use std::sync::atomic::{AtomicBool, Ordering};

use gearscope::budget;
use gearscope::physical::StiffnessCache;
use gearscope::preset::Preset;
use gearscope::simulate::{Control, SimulationSettings, simulate};

use super::SimJob;
use super::view_model::{Physics, Response};
use crate::tui::job::{JobCtx, Placement, Task, cached_model, throttled};

/// Simulate `preset`; `Ok(None)` when cancelled. The stiffness comes from
/// (and goes to) the worker's `cache`; `cancel` stops the stiffness stage
/// inside its integrals as well as the simulation. A run beyond the preset's
/// work budget (`solver.max_steps`) is refused before it starts.
pub fn compute_response(
    preset: &Preset,
    cache: &StiffnessCache,
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<Option<Response>, String> {
    let Some(model) = cached_model(preset, cache, cancel)? else {
        return Ok(None);
    };
    if cancel.load(Ordering::Relaxed) {
        return Ok(None);
    }
    let settings = SimulationSettings::from_preset(preset);
    budget::check(&model.params, &settings, preset.solver.max_steps).map_err(|e| e.to_string())?;
    let control = Control {
        cancel: Some(cancel),
        progress: Some(progress),
    };
    let physics = Physics::from_model(&model, preset);
    match simulate(&model.params, &settings, &control) {
        Ok(sim) => Ok(Some(Response::from_simulation(&sim, Some(physics)))),
        Err(e) if e.is_cancelled() => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

impl Task for SimJob {
    type Update = f64;
    type Output = Box<Response>;
    const THREAD: &'static str = "gearscope-sim";
    const PLACEMENT: Placement = Placement::Interactive;

    fn run(&self, ctx: &JobCtx<'_, f64>) -> Result<Option<Box<Response>>, String> {
        let progress = throttled(ctx.post);
        compute_response(&self.preset, ctx.cache, ctx.cancel, &progress).map(|r| r.map(Box::new))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_preset_computes_a_response() {
        let cancel = AtomicBool::new(false);
        let r = compute_response(&Preset::default(), &StiffnessCache::new(), &cancel, &|_| {})
            .unwrap()
            .unwrap();
        assert!(!r.trace.is_empty() && !r.poincare.is_empty() && !r.spectrum.is_empty());
        cancel.store(true, Ordering::Relaxed);
        assert_eq!(
            compute_response(&Preset::default(), &StiffnessCache::new(), &cancel, &|_| {}),
            Ok(None)
        );
    }
}
