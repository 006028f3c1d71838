//! The basins view's background job: the point's model (from the worker's
//! stiffness cache), then `gearscope::basins` over the grid on the rayon
//! pool (both cores), posting the share of initial conditions classified as
//! it goes; cancelled through the runtime's latest-wins worker. The grid
//! passes the preset's work budget (`solver.max_steps`) like any command.

use gearscope::basins::{BasinControl, BasinError, BasinProgress, BasinResult, basins};
use gearscope::physical::Model;
use gearscope::stiffness::quadrature::Guard;

use super::BasinsJob;
use crate::tui::job::{JobCtx, Task};

impl Task for BasinsJob {
    type Update = BasinProgress;
    type Output = Box<BasinResult>;
    const THREAD: &'static str = "gearscope-basins";

    fn run(&self, ctx: &JobCtx<'_, BasinProgress>) -> Result<Option<Box<BasinResult>>, String> {
        let guard = Guard {
            cancel: Some(ctx.cancel),
            ..Guard::default()
        };
        let model = match Model::from_preset_cached(&self.preset, guard, Some(ctx.cache)) {
            Ok(m) => m,
            Err(e) if e.is_cancelled() => return Ok(None),
            Err(e) => return Err(e.to_string()),
        };
        let mut spec = self.spec.clone();
        spec.max_steps = self.preset.solver.max_steps as u64;
        // Every 32nd initial condition and the last: a redraw each, not one per cell.
        let post = |p: BasinProgress| {
            if p.done % 32 == 0 || p.done == p.total {
                (ctx.post)(p)
            }
        };
        let control = BasinControl {
            cancel: Some(ctx.cancel),
            progress: Some(&post),
        };
        match basins(&model.params, &spec, &control) {
            Ok(r) => Ok(Some(Box::new(r))),
            Err(BasinError::Cancelled) => Ok(None),
            Err(e) => Err(e.to_string()),
        }
    }
}
