//! The continuation's background job: the current orbit continued toward
//! both ends of the bifurcation view's range, one thread per side, each
//! side's branches posted to the UI as they are done, cancellable through
//! the runtime's latest-wins worker.
//!
//! Each side runs in two stages so that something is on screen early: the
//! starting branch alone (no branch switching), then — only if that branch
//! has a period doubling — again with switching onto the doubled branches
//! (at most [`MAX_BRANCHES`]), which replaces the first stage's part. While
//! the sides run, the job thread posts the stages done and the time so far
//! every [`HEARTBEAT_MS`] ms (the progress indication).

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Sender};
use std::time::{Duration, Instant};

use gearscope::orbit::{
    Continuation, ContinuationError, ContinuationSettings, PresetFamily, SpecialKind, continuation,
};

use super::branches::BranchesView;
use super::{ContJob, ContUpdate};
use crate::tui::job::{JobCtx, Task};

/// Most branches per side (the starting one and its doublings).
pub const MAX_BRANCHES: usize = 8;
/// Interval of the progress messages while the job runs.
pub const HEARTBEAT_MS: u64 = 250;

/// What one stage of one side produced.
enum Outcome {
    /// Branches (complete for this stage).
    Done(Box<Continuation>),
    /// Cancelled: a newer job or the user.
    Cancelled,
    /// It could not start or failed.
    Failed(String),
}

/// One stage of one side: continue `job` from its value toward `to`.
fn run_stage(job: &ContJob, to: f64, switch: bool, cancel: &AtomicBool) -> Outcome {
    let family = match PresetFamily::new(&job.preset, &job.key) {
        Ok(f) => f,
        Err(e) => return Outcome::Failed(e.to_string()),
    };
    let settings = ContinuationSettings {
        from: job.value,
        to,
        // the whole view: a branch that folds back past the start goes on
        // to the view's other end (both folds of a hysteresis loop)
        bounds: Some([job.lo, job.hi]).filter(|b| b.iter().all(|e| e.is_finite())),
        period: job.period,
        start: Some(job.start),
        switch_branches: switch,
        max_branches: if switch { MAX_BRANCHES } else { 1 },
        ..ContinuationSettings::default()
    };
    let out = catch_unwind(AssertUnwindSafe(|| {
        continuation(&family, &settings, Some(cancel))
    }));
    match out {
        Ok(Ok(c)) => Outcome::Done(Box::new(c)),
        Ok(Err(ContinuationError::Cancelled(_))) => Outcome::Cancelled,
        Ok(Err(e)) => Outcome::Failed(e.to_string()),
        Err(_) => Outcome::Failed("internal error (panic) in the continuation".into()),
    }
}

fn has_doubling(c: &Continuation) -> bool {
    c.special
        .iter()
        .any(|s| s.kind == SpecialKind::PeriodDoubling)
}

/// The ends to continue toward: side 0 toward `hi`, side 1 toward `lo`
/// (a side is left out when the value is already at its end).
fn ends(job: &ContJob) -> [Option<f64>; 2] {
    let end = |e: f64| (e.is_finite() && e != job.value).then_some(e);
    [end(job.hi), end(job.lo)]
}

/// Side `side` of `job`: its stages, each finished part sent to `parts`.
/// Returns why it failed, if it did; `None` also when cancelled.
fn run_side(
    job: &ContJob,
    side: usize,
    to: f64,
    cancel: &AtomicBool,
    planned: &AtomicUsize,
    parts: &Sender<(usize, BranchesView)>,
) -> Option<String> {
    let first = match run_stage(job, to, false, cancel) {
        Outcome::Done(c) => c,
        Outcome::Cancelled => return None,
        Outcome::Failed(e) => return Some(e),
    };
    let _ = parts.send((side, BranchesView::from_continuation(&first)));
    if !has_doubling(&first) {
        planned.fetch_sub(1, Ordering::Relaxed);
        return None;
    }
    match run_stage(job, to, true, cancel) {
        Outcome::Done(c) => {
            let _ = parts.send((side, BranchesView::from_continuation(&c)));
            None
        }
        Outcome::Cancelled => None,
        Outcome::Failed(e) => Some(e),
    }
}

/// Run `job`, posting its parts and progress; `Ok(None)` when cancelled
/// (nothing more to show), `Err` listing what failed (the parts so far stay).
pub fn run_job(
    job: &ContJob,
    cancel: &AtomicBool,
    post: &(dyn Fn(ContUpdate) + Sync),
) -> Result<Option<()>, String> {
    let start = Instant::now();
    let sides = ends(job);
    let planned = AtomicUsize::new(2 * sides.iter().flatten().count());
    let (parts_tx, parts_rx) = mpsc::channel::<(usize, BranchesView)>();
    let mut done = 0;
    let errors: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = sides
            .iter()
            .enumerate()
            .filter_map(|(side, to)| to.map(|to| (side, to)))
            .map(|(side, to)| {
                let (parts_tx, planned) = (parts_tx.clone(), &planned);
                scope.spawn(move || run_side(job, side, to, cancel, planned, &parts_tx))
            })
            .collect();
        drop(parts_tx);
        loop {
            match parts_rx.recv_timeout(Duration::from_millis(HEARTBEAT_MS)) {
                Ok((side, view)) => {
                    done += 1;
                    post(ContUpdate::Part {
                        side,
                        view: Box::new(view),
                    });
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            post(ContUpdate::Progress {
                done,
                total: planned.load(Ordering::Relaxed).max(done),
                elapsed_ms: start.elapsed().as_millis(),
            });
        }
        handles
            .into_iter()
            .filter_map(|h| h.join().unwrap_or(Some("internal error (panic)".into())))
            .collect()
    });
    if cancel.load(Ordering::Relaxed) {
        return Ok(None); // a newer job or the user: nothing more to show
    }
    if errors.is_empty() {
        Ok(Some(()))
    } else {
        Err(errors.join("; "))
    }
}

impl Task for ContJob {
    type Update = ContUpdate;
    type Output = ();
    const THREAD: &'static str = "gearscope-continue";

    fn run(&self, ctx: &JobCtx<'_, ContUpdate>) -> Result<Option<()>, String> {
        run_job(self, ctx.cancel, ctx.post)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use gearscope::preset::Preset;

    /// A job on the linear textbook oscillator (no impacts: one branch, no
    /// special points, quick), continued in the error amplitude.
    pub(crate) fn linear_job() -> ContJob {
        let preset = Preset::builtin("linear-textbook").unwrap();
        let model = gearscope::physical::Model::from_preset(&preset).unwrap();
        let settings = gearscope::simulate::SimulationSettings::from_preset(&preset);
        let sim = gearscope::simulate::simulate(
            &model.params,
            &settings,
            &gearscope::simulate::Control::default(),
        )
        .unwrap();
        let orbit = sim
            .orbit
            .expect("the linear oscillator settles on an orbit");
        let key = "operating.error_amplitude".to_string();
        let value = preset.get_f64(&key).unwrap();
        ContJob {
            preset,
            key,
            value,
            lo: value * 0.5,
            hi: value * 1.5,
            period: orbit.period,
            start: orbit.y,
        }
    }

    /// Run `job` to its end: the updates it posted and its result.
    pub(crate) fn run_collecting(job: &ContJob) -> (Vec<ContUpdate>, Result<Option<()>, String>) {
        let seen = std::sync::Mutex::new(Vec::new());
        let post = |u: ContUpdate| seen.lock().unwrap().push(u);
        let result = run_job(job, &AtomicBool::new(false), &post);
        (seen.into_inner().unwrap(), result)
    }

    #[test]
    fn both_sides_stream_in_then_done() {
        let job = linear_job();
        let (updates, result) = run_collecting(&job);
        let parts: Vec<(usize, &BranchesView)> = updates
            .iter()
            .filter_map(|m| match m {
                ContUpdate::Part { side, view } => Some((*side, &**view)),
                _ => None,
            })
            .collect();
        let mut sides: Vec<usize> = parts.iter().map(|p| p.0).collect();
        sides.sort();
        assert_eq!(sides, [0, 1], "one part per side (no doubling)");
        for (side, v) in &parts {
            assert_eq!(v.branches, 1);
            assert!(v.points >= 2);
            let xs: Vec<f64> = v.xy().map(|p| p.0).collect();
            let (lo, hi) = (job.value.min(job.lo), job.value.max(job.hi));
            assert!(xs.iter().all(|x| *x >= lo - 1e-9 && *x <= hi + 1e-9));
            // side 0 goes up from the value, side 1 down
            let far = if *side == 0 { job.hi } else { job.lo };
            assert!(xs.iter().any(|x| (x - far).abs() < 0.1 * (job.hi - job.lo)));
            assert!(
                v.runs.iter().all(|r| r.stable),
                "the linear orbit is stable"
            );
        }
        assert_eq!(result, Ok(Some(())));
    }

    #[test]
    fn a_bad_start_is_an_error_message() {
        let mut job = linear_job();
        job.start = [1e6, -1e6]; // nowhere near the orbit
        job.key = "operating.not_a_key".into();
        match run_collecting(&job).1 {
            Err(e) => assert!(e.contains("not_a_key"), "{e}"),
            other => panic!("{other:?}"),
        }
    }
}
