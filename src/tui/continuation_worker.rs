//! The continuation's background job: the current orbit continued toward
//! both ends of the bifurcation view's range, one thread per side, each
//! side's branches posted to the UI as they are done, cancellable through
//! the latest-wins [`Worker`].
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

use super::app::Msg;
use super::branches::BranchesView;
use super::continuation::{ContJob, ContMsg};
use super::worker::Worker;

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

/// Run `job` as generation `gen_`, posting to `tx`; returns nothing when cancelled.
pub fn run_job(gen_: u64, job: &ContJob, cancel: &AtomicBool, tx: &Sender<Msg>) {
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
                    let _ = tx.send(Msg::Cont(ContMsg::Part {
                        gen_,
                        side,
                        view: Box::new(view),
                    }));
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            let _ = tx.send(Msg::Cont(ContMsg::Progress {
                gen_,
                done,
                total: planned.load(Ordering::Relaxed).max(done),
                elapsed_ms: start.elapsed().as_millis(),
            }));
        }
        handles
            .into_iter()
            .filter_map(|h| h.join().unwrap_or(Some("internal error (panic)".into())))
            .collect()
    });
    if cancel.load(Ordering::Relaxed) {
        return; // a newer job or the user: nothing more to show
    }
    let result = if errors.is_empty() {
        Ok(())
    } else {
        Err(errors.join("; "))
    };
    let _ = tx.send(Msg::Cont(ContMsg::Done {
        gen_,
        result,
        elapsed_ms: start.elapsed().as_millis(),
    }));
}

/// Start the continuation worker thread; results go to `tx`.
pub fn spawn(tx: Sender<Msg>) -> Worker<ContJob> {
    Worker::spawn("gearscope-continue", move |gen_, job: ContJob, cancel| {
        run_job(gen_, &job, cancel, &tx)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearscope::preset::Preset;

    /// A job on the linear textbook oscillator (no impacts: one branch, no
    /// special points, quick), continued in the error amplitude.
    fn linear_job() -> ContJob {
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

    fn messages(rx: &mpsc::Receiver<Msg>) -> Vec<ContMsg> {
        let mut out = Vec::new();
        while let Ok(Msg::Cont(m)) = rx.recv_timeout(Duration::from_secs(120)) {
            let end = matches!(m, ContMsg::Done { .. });
            out.push(m);
            if end {
                break;
            }
        }
        out
    }

    #[test]
    fn both_sides_stream_in_then_done() {
        let (tx, rx) = mpsc::channel();
        let job = linear_job();
        run_job(7, &job, &AtomicBool::new(false), &tx);
        let msgs = messages(&rx);
        let parts: Vec<(usize, &BranchesView)> = msgs
            .iter()
            .filter_map(|m| match m {
                ContMsg::Part {
                    gen_: 7,
                    side,
                    view,
                } => Some((*side, &**view)),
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
        assert!(matches!(
            msgs.last(),
            Some(ContMsg::Done {
                gen_: 7,
                result: Ok(()),
                ..
            })
        ));
    }

    #[test]
    fn a_bad_start_is_an_error_message() {
        let (tx, rx) = mpsc::channel();
        let mut job = linear_job();
        job.start = [1e6, -1e6]; // nowhere near the orbit
        job.key = "operating.not_a_key".into();
        run_job(3, &job, &AtomicBool::new(false), &tx);
        match messages(&rx).last() {
            Some(ContMsg::Done { result: Err(e), .. }) => assert!(e.contains("not_a_key"), "{e}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn latest_wins_and_cancel_through_the_worker() {
        let (tx, rx) = mpsc::channel();
        let worker = spawn(tx);
        let job = linear_job();
        // job 1 is replaced by job 2 at once: only job 2 reports its end
        worker.submit(1, job.clone());
        worker.submit(2, job.clone());
        let mut done = Vec::new();
        let deadline = Instant::now() + Duration::from_secs(120);
        while done.is_empty() && Instant::now() < deadline {
            if let Ok(Msg::Cont(ContMsg::Done { gen_, .. })) =
                rx.recv_timeout(Duration::from_secs(1))
            {
                done.push(gen_);
            }
        }
        assert_eq!(done, [2]);
        // a cancelled job posts no end
        worker.submit(3, job);
        worker.cancel();
        let end = Instant::now() + Duration::from_secs(2);
        while Instant::now() < end {
            if let Ok(Msg::Cont(ContMsg::Done { gen_, .. })) =
                rx.recv_timeout(Duration::from_millis(100))
            {
                assert_ne!(gen_, 3, "a cancelled job reported its end");
            }
        }
    }
}
