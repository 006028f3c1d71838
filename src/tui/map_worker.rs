//! The map view's background job: the rows of a regime map computed on the
//! rayon pool (both cores), each finished row posted to the UI as it comes,
//! cancellable through the latest-wins [`Worker`].
//!
//! Each cell uses the shortened recording of the bifurcation view
//! ([`TRANSIENT`], [`RECORDED`] periods at most), so a 32 × 20 map of the
//! default preset takes tens of seconds, not minutes.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;
use std::sync::mpsc::Sender;
use std::time::Instant;

use gearscope::physical::StiffnessCache;
use gearscope::preset::Preset;
use gearscope::regime_map::{MapControl, MapSpec, Row, compute_rows};

use super::app::Msg;
use super::map::MapMsg;
use super::worker::Worker;

/// Longest transient of one cell, mesh periods.
pub const TRANSIENT: i64 = 200;
/// Longest recording of one cell, mesh periods.
pub const RECORDED: i64 = 128;

/// One map job.
pub struct MapJob {
    /// The base preset.
    pub preset: Preset,
    /// Axes.
    pub spec: MapSpec,
    /// Rows in the order to compute.
    pub rows: Vec<usize>,
}

/// Start the map worker thread; results go to `tx`.
pub fn spawn(tx: Sender<Msg>) -> Worker<MapJob> {
    // The worker's own stiffness cache, kept across its jobs.
    let cache = StiffnessCache::new();
    Worker::spawn("gearscope-map", move |gen_, job: MapJob, cancel| {
        let start = Instant::now();
        let mut preset = job.preset;
        preset.solver.transient_periods = preset.solver.transient_periods.min(TRANSIENT);
        preset.solver.recorded_periods = preset.solver.recorded_periods.min(RECORDED);
        let post = Mutex::new(tx.clone());
        let on_row = |r: &Row| {
            if let Ok(tx) = post.lock() {
                let _ = tx.send(Msg::Map(MapMsg::Row {
                    gen_,
                    row: Box::new(r.clone()),
                }));
            }
        };
        let control = MapControl {
            cancel: Some(cancel),
            on_cell: None,
            on_row: Some(&on_row),
            stiffness: Some(&cache),
        };
        let out = catch_unwind(AssertUnwindSafe(|| {
            compute_rows(&preset, &job.spec, &job.rows, &control)
        }));
        let result = match out {
            Ok(Ok(_)) => Ok(()),
            Ok(Err(e)) if e.is_cancelled() => return, // a newer job or the view closed
            Ok(Err(e)) => Err(e.to_string()),
            Err(_) => Err("internal error (panic) in the map job".to_string()),
        };
        let _ = tx.send(Msg::Map(MapMsg::Done {
            gen_,
            result,
            elapsed_ms: start.elapsed().as_millis(),
        }));
    })
}
