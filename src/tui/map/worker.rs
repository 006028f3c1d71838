//! The map view's background job: the rows of a regime map computed on the
//! rayon pool (both cores), each finished row posted to the UI as it comes,
//! cancellable through the runtime's latest-wins worker. In a served
//! explorer each row is one unit of the shared compute pool instead, pausing
//! between its cells for the sessions' slider work (`tui::pool`).
//!
//! Each cell uses the shortened recording of the bifurcation view
//! ([`TRANSIENT`], [`RECORDED`] periods at most), so a 32 × 20 map of the
//! default preset takes tens of seconds, not minutes.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};

use gearscope::physical::StiffnessCache;
use gearscope::preset::Preset;
use gearscope::regime_map::{MapControl, MapSpec, Row, compute_rows};

use crate::tui::job::{JobCtx, Placement, Task};
use crate::tui::pool::{Lane, PoolHandle, WATCH};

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
    const PLACEMENT: Placement = Placement::Spread;

    fn run(&self, ctx: &JobCtx<'_, Box<Row>>) -> Result<Option<()>, String> {
        let mut preset = self.preset.clone();
        preset.solver.transient_periods = preset.solver.transient_periods.min(TRANSIENT);
        preset.solver.recorded_periods = preset.solver.recorded_periods.min(RECORDED);
        if let Some(pool) = ctx.pool {
            return self.run_pooled(preset, pool, ctx);
        }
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

/// A row computed on the pool: `None` when cancelled.
type RowResult = Result<Option<Row>, String>;

impl MapJob {
    /// Every row one bulk unit of `pool` (pausing between cells), posted in
    /// completion order; the worker waits, watching its cancel flag.
    fn run_pooled(
        &self,
        preset: Preset,
        pool: &PoolHandle,
        ctx: &JobCtx<'_, Box<Row>>,
    ) -> Result<Option<()>, String> {
        let cancel = Arc::new(AtomicBool::new(false));
        let cache = Arc::new(StiffnessCache::new());
        let job = Arc::new((preset, self.spec.clone()));
        let (tx, rx) = mpsc::channel::<RowResult>();
        let mut units = Vec::with_capacity(self.rows.len());
        for &iy in &self.rows {
            let (cancel, cache, job, tx) = (cancel.clone(), cache.clone(), job.clone(), tx.clone());
            let helper = pool.clone();
            units.push(pool.submit(Lane::Bulk { pauses: true }, move || {
                let help = || helper.help();
                let control = MapControl {
                    cancel: Some(&cancel),
                    on_cell: Some(&help),
                    on_row: None,
                    stiffness: Some(&cache),
                };
                let out = catch_unwind(AssertUnwindSafe(|| {
                    compute_rows(&job.0, &job.1, &[iy], &control)
                }));
                let _ = tx.send(match out {
                    Ok(Ok(mut rows)) => Ok(rows.pop()),
                    Ok(Err(e)) if e.is_cancelled() => Ok(None),
                    Ok(Err(e)) => Err(e.to_string()),
                    Err(_) => Err("internal error (panic) in a map row".into()),
                });
            }));
        }
        drop(tx);
        // Stop: the rows running see the flag, the queued ones leave the queue.
        let stop = |r| {
            cancel.store(true, Ordering::Relaxed);
            for &id in &units {
                pool.withdraw(id);
            }
            r
        };
        for _ in &self.rows {
            let row = loop {
                if ctx.cancel.load(Ordering::Relaxed) {
                    return stop(Ok(None));
                }
                match rx.recv_timeout(WATCH) {
                    Ok(r) => break r,
                    Err(mpsc::RecvTimeoutError::Timeout) => continue,
                    Err(mpsc::RecvTimeoutError::Disconnected) => {
                        return stop(Err("internal error: a map row was lost".into()));
                    }
                }
            };
            match row {
                Ok(Some(row)) => (ctx.post)(Box::new(row)),
                Ok(None) => return stop(Ok(None)),
                Err(e) => return stop(Err(e)),
            }
        }
        Ok(Some(()))
    }
}

#[cfg(test)]
mod tests {
    use std::sync::mpsc;
    use std::time::Duration;

    use gearscope::regime_map::{Axis, Branch, MapSpec, Row};

    use super::*;
    use crate::tui::app::Msg;
    use crate::tui::job::{Command, JobEvent};
    use crate::tui::pool::Pool;
    use crate::tui::runtime::jobs::JobRunner;

    /// The rows of a 3 × 4 map job, run by a runner with or without a pool.
    fn rows_of(pool: Option<PoolHandle>) -> Vec<Row> {
        let mut preset = Preset::default();
        preset.solver.transient_periods = 30;
        preset.solver.recorded_periods = 16;
        let axis = |key: &str, from, to, n| Axis {
            key: key.into(),
            from,
            to,
            n,
        };
        let spec = MapSpec {
            x: axis("operating.speed_rpm", 800.0, 1200.0, 3),
            y: axis("operating.backlash_mm", 0.3, 0.6, 4),
            direction: Branch::Both,
        };
        let job = MapJob {
            preset,
            spec,
            rows: vec![2, 0, 3, 1],
        };
        let (tx, rx) = mpsc::channel();
        let runner = JobRunner::spawn(tx, Msg::Map, pool);
        runner.perform(Command::Start {
            gen_: 1,
            job: Box::new(job),
        });
        let mut rows = Vec::new();
        loop {
            match rx
                .recv_timeout(Duration::from_secs(300))
                .expect("the map ends")
            {
                Msg::Map(m) => match m.event {
                    JobEvent::Update(row) => rows.push(*row),
                    JobEvent::Done { result, .. } => {
                        result.unwrap();
                        break;
                    }
                },
                other => panic!("{other:?}"),
            }
        }
        rows.sort_by_key(|r| r.stats.iy);
        rows
    }

    #[test]
    fn a_map_on_the_shared_pool_is_the_local_explorers_map() {
        let local = rows_of(None);
        let pool = Pool::new(2).unwrap();
        let pooled = rows_of(Some(pool.session()));
        assert_eq!(local.len(), 4);
        assert_eq!(pooled, local);
    }
}
