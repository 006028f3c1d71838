//! One runner for every kind of background job: a latest-wins [`Worker`]
//! thread that runs a [`Task`] with its own stiffness cache, times it, turns
//! a panic into the job's error, and posts the task's updates and its end to
//! the UI's inbox, wrapped in the feature's [`Msg`] variant. In a served
//! explorer the task computes on the shared pool ([`crate::tui::pool`]) as its
//! [`Placement`] says, the worker waiting for it (so latest-wins holds).

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc::Sender;
use std::time::Instant;

use gearscope::physical::StiffnessCache;

use super::worker::Worker;
use crate::tui::app::Msg;
use crate::tui::job::{Command, JobCtx, JobMsg, Placement, Task};
use crate::tui::pool::{Lane, Outcome, PoolHandle};

/// A panic's payload as the job's error.
fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    let what = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".into());
    format!("internal error (panic): {what}")
}

/// The worker of one kind of job.
pub struct JobRunner<T: Task> {
    worker: Worker<Box<T>>,
}

/// Run `job` as generation `gen_`, its updates posted to `tx` as `wrap(…)`;
/// a panic is the job's error.
fn attempt<T: Task>(
    job: &T,
    gen_: u64,
    ctx: (&AtomicBool, &StiffnessCache, Option<&PoolHandle>),
    tx: &Sender<Msg>,
    wrap: fn(JobMsg<T::Update, T::Output>) -> Msg,
) -> Result<Option<T::Output>, String> {
    let post = |u: T::Update| {
        let _ = tx.send(wrap(JobMsg::update(gen_, u)));
    };
    let (cancel, cache, pool) = ctx;
    let ctx = JobCtx {
        cancel,
        cache,
        post: &post,
        pool,
    };
    catch_unwind(AssertUnwindSafe(|| job.run(&ctx))).unwrap_or_else(|p| Err(panic_text(p)))
}

impl<T: Task> JobRunner<T> {
    /// Start the worker thread; its messages go to `tx` as `wrap(msg)`. It
    /// computes on the shared `pool` when given (as the task's [`Placement`]
    /// says), else on its own thread.
    pub fn spawn(
        tx: Sender<Msg>,
        wrap: fn(JobMsg<T::Update, T::Output>) -> Msg,
        pool: Option<PoolHandle>,
    ) -> Self {
        let cache = Arc::new(StiffnessCache::new());
        let worker = Worker::spawn(T::THREAD, move |gen_, job: Box<T>, cancel| {
            let start = Instant::now();
            let lane = match T::PLACEMENT {
                Placement::Interactive => Some(Lane::Interactive),
                Placement::Bulk => Some(Lane::Bulk { pauses: false }),
                Placement::Spread => None,
            };
            let out = match (&pool, lane) {
                (Some(pool), Some(lane)) => {
                    let (cache, tx) = (cache.clone(), tx.clone());
                    let flag = cancel.clone();
                    let unit = move || attempt(&*job, gen_, (&flag, &cache, None), &tx, wrap);
                    match pool.run(lane, cancel, unit) {
                        Outcome::Done(out) => out,
                        Outcome::Withdrawn => Ok(None),
                        Outcome::Panicked => Err("internal error (panic) in the pool".into()),
                    }
                }
                (pool, _) => attempt(&*job, gen_, (cancel, &cache, pool.as_ref()), &tx, wrap),
            };
            let result = match out {
                Ok(Some(r)) => Ok(r),
                Ok(None) => return, // cancelled: a newer job is on its way
                Err(e) => Err(e),
            };
            let elapsed_ms = start.elapsed().as_millis();
            let _ = tx.send(wrap(JobMsg::done(gen_, result, elapsed_ms)));
        });
        JobRunner { worker }
    }

    /// Start or cancel a job.
    pub fn perform(&self, command: Command<T>) {
        match command {
            Command::Start { gen_, job } => self.worker.submit(gen_, job),
            Command::Cancel => self.worker.cancel(),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::mpsc;
    use std::time::{Duration, Instant};

    use super::*;
    use crate::tui::continuation::worker::tests::linear_job;
    use crate::tui::job::JobEvent;

    #[test]
    fn latest_wins_and_cancel_through_the_runner_locally_and_on_the_pool() {
        let pool = crate::tui::pool::Pool::new(2).unwrap();
        for on in [None, Some(pool.session())] {
            latest_wins_and_cancel(on);
        }
    }

    fn latest_wins_and_cancel(pool: Option<PoolHandle>) {
        let (tx, rx) = mpsc::channel();
        let runner = JobRunner::spawn(tx, Msg::Cont, pool);
        let job = linear_job();
        let start = |gen_| Command::Start {
            gen_,
            job: Box::new(job.clone()),
        };
        // job 1 is replaced by job 2 at once: only job 2 reports its end
        runner.perform(start(1));
        runner.perform(start(2));
        let ended = |m: Msg| match m {
            Msg::Cont(JobMsg {
                gen_,
                event: JobEvent::Done { .. },
            }) => Some(gen_),
            _ => None,
        };
        let mut done = Vec::new();
        let deadline = Instant::now() + Duration::from_secs(120);
        while done.is_empty() && Instant::now() < deadline {
            if let Ok(m) = rx.recv_timeout(Duration::from_secs(1)) {
                done.extend(ended(m));
            }
        }
        assert_eq!(done, [2]);
        // a cancelled job posts no end
        runner.perform(start(3));
        runner.perform(Command::Cancel);
        let end = Instant::now() + Duration::from_secs(2);
        while Instant::now() < end {
            if let Ok(m) = rx.recv_timeout(Duration::from_millis(100)) {
                assert_ne!(ended(m), Some(3), "a cancelled job reported its end");
            }
        }
    }

    /// A task that panics.
    struct Boom;

    impl Task for Boom {
        type Update = f64;
        type Output = ();
        const THREAD: &'static str = "gearscope-test-boom";
        fn run(&self, _: &JobCtx<'_, f64>) -> Result<Option<()>, String> {
            panic!("boom")
        }
    }

    #[test]
    fn a_panic_is_the_jobs_error_locally_and_on_the_pool() {
        let pool = crate::tui::pool::Pool::new(1).unwrap();
        for on in [None, Some(pool.session())] {
            panic_becomes_the_error(on);
        }
    }

    fn panic_becomes_the_error(pool: Option<PoolHandle>) {
        let (tx, rx) = mpsc::channel();
        let wrap = |m: JobMsg<f64, ()>| {
            Msg::Map(JobMsg {
                gen_: m.gen_,
                event: match m.event {
                    JobEvent::Update(_) => unreachable!("Boom posts nothing"),
                    JobEvent::Done { result, elapsed_ms } => JobEvent::Done { result, elapsed_ms },
                },
            })
        };
        let runner = JobRunner::spawn(tx, wrap, pool);
        runner.perform(Command::Start {
            gen_: 9,
            job: Box::new(Boom),
        });
        match rx.recv_timeout(Duration::from_secs(10)).unwrap() {
            Msg::Map(JobMsg {
                gen_: 9,
                event: JobEvent::Done { result: Err(e), .. },
            }) => assert_eq!(e, "internal error (panic): boom"),
            other => panic!("{other:?}"),
        }
    }
}
