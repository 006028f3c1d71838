//! One runner for every kind of background job: a latest-wins [`Worker`]
//! thread that runs a [`Task`] with its own stiffness cache, times it, turns
//! a panic into the job's error, and posts the task's updates and its end to
//! the UI's inbox, wrapped in the feature's [`Msg`] variant.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::mpsc::Sender;
use std::time::Instant;

use gearscope::physical::StiffnessCache;

use super::worker::Worker;
use crate::tui::app::Msg;
use crate::tui::job::{Command, JobCtx, JobMsg, Task};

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

impl<T: Task> JobRunner<T> {
    /// Start the worker thread; its messages go to `tx` as `wrap(msg)`.
    pub fn spawn(tx: Sender<Msg>, wrap: fn(JobMsg<T::Update, T::Output>) -> Msg) -> Self {
        let cache = StiffnessCache::new();
        let worker = Worker::spawn(T::THREAD, move |gen_, job: Box<T>, cancel| {
            let start = Instant::now();
            let post = |u: T::Update| {
                let _ = tx.send(wrap(JobMsg::update(gen_, u)));
            };
            let ctx = JobCtx {
                cancel,
                cache: &cache,
                post: &post,
            };
            let out = catch_unwind(AssertUnwindSafe(|| job.run(&ctx)))
                .unwrap_or_else(|p| Err(panic_text(p)));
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
    fn latest_wins_and_cancel_through_the_runner() {
        let (tx, rx) = mpsc::channel();
        let runner = JobRunner::spawn(tx, Msg::Cont);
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
    fn a_panic_is_the_jobs_error() {
        let (tx, rx) = mpsc::channel();
        let runner = JobRunner::spawn(tx, |m: JobMsg<f64, ()>| {
            Msg::Map(JobMsg {
                gen_: m.gen_,
                event: match m.event {
                    JobEvent::Update(_) => unreachable!("Boom posts nothing"),
                    JobEvent::Done { result, elapsed_ms } => JobEvent::Done { result, elapsed_ms },
                },
            })
        });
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
