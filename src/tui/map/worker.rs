//! The map view's background job: the rows of a regime map computed on the
//! rayon pool (both cores), each finished row posted to the UI as it comes,
//! cancellable through the runtime's latest-wins worker.
//!
//! Each cell uses the shortened recording of the bifurcation view
//! ([`TRANSIENT`], [`RECORDED`] periods at most), so a 32 × 20 map of the
//! default preset takes tens of seconds, not minutes.

use gearscope::preset::Preset;
use gearscope::regime_map::{MapControl, MapSpec, Row, compute_rows};

use crate::tui::job::{JobCtx, Task};

/// Longest transient of one cell, mesh periods.
pub const TRANSIENT: i64 = 200;
/// Longest recording of one cell, mesh periods.
pub const RECORDED: i64 = 128;

/// One map job.
#[derive(Debug, Clone, PartialEq)]
pub struct MapJob {
    /// The base preset.
    pub preset: Preset,
    /// Axes.
    pub spec: MapSpec,
    /// Rows in the order to compute.
    pub rows: Vec<usize>,
}

impl Task for MapJob {
    type Update = Box<Row>;
    type Output = ();
    const THREAD: &'static str = "gearscope-map";

    fn run(&self, ctx: &JobCtx<'_, Box<Row>>) -> Result<Option<()>, String> {
        let mut preset = self.preset.clone();
        preset.solver.transient_periods = preset.solver.transient_periods.min(TRANSIENT);
        preset.solver.recorded_periods = preset.solver.recorded_periods.min(RECORDED);
        let on_row = |r: &Row| (ctx.post)(Box::new(r.clone()));
        let control = MapControl {
            cancel: Some(ctx.cancel),
            on_cell: None,
            on_row: Some(&on_row),
            stiffness: Some(ctx.cache),
        };
        match compute_rows(&preset, &self.spec, &self.rows, &control) {
            Ok(_) => Ok(Some(())),
            Err(e) if e.is_cancelled() => Ok(None), // a newer job or the view closed
            Err(e) => Err(e.to_string()),
        }
    }
}
