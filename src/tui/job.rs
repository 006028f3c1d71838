//! The one job type of the explorer: every background feature (simulation,
//! sweep, continuation, map — and the views to come) keeps its job's state in
//! a [`Job`], asks the runtime for work with a [`Command`], hears back through
//! [`JobMsg`]s, and does the work in a [`Task`].
//!
//! Conventions:
//! - Latest wins. Each submission raises the generation [`Job::gen_`]; a
//!   message of an older generation is stale and ignored, and so is one that
//!   arrives after the job was cancelled (cancelling raises the generation).
//! - A finished job keeps its newest result; a failed one keeps the result
//!   before it (drawn as stale) and shows its error. `elapsed_ms` is the wall
//!   time of the newest finished job (a feature may update it while running).
//! - A [`Task`] runs on the runtime's worker thread: it checks `ctx.cancel`
//!   inside its loops, posts its progress or partial results through
//!   `ctx.post` and returns `Ok(None)` when cancelled (nothing more is
//!   posted), `Ok(Some(out))` or `Err(message)`. Panics are caught by the
//!   runtime and become the job's error.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use gearscope::physical::{Model, StiffnessCache};
use gearscope::preset::Preset;
use gearscope::stiffness::quadrature::Guard;

use super::pool::PoolHandle;

/// The state of one feature's background job, with its newest result.
#[derive(Debug, Clone, PartialEq)]
pub struct Job<R> {
    /// Generation of the newest job submitted.
    pub gen_: u64,
    /// A job newer than the shown result is running.
    pub running: bool,
    /// Progress of the running job in [0, 1].
    pub progress: f64,
    /// The newest result (of generation `result_gen`).
    pub result: Option<R>,
    /// Generation of `result`.
    pub result_gen: u64,
    /// The newest job's error, if it failed.
    pub error: Option<String>,
    /// Wall time of the newest finished job.
    pub elapsed_ms: Option<u128>,
}

impl<R> Default for Job<R> {
    fn default() -> Self {
        Job {
            gen_: 0,
            running: false,
            progress: 0.0,
            result: None,
            result_gen: 0,
            error: None,
            elapsed_ms: None,
        }
    }
}

/// What a feature asks the runtime to do with its job.
#[derive(Debug, Clone, PartialEq)]
pub enum Command<J> {
    /// Run `job` as generation `gen_`, replacing any queued or running one.
    Start {
        /// Job generation.
        gen_: u64,
        /// What to run.
        job: Box<J>,
    },
    /// Cancel the running job and drop a queued one.
    Cancel,
}

/// A message of job `gen_` to the UI.
#[derive(Debug, Clone, PartialEq)]
pub struct JobMsg<U, R> {
    /// Job generation.
    pub gen_: u64,
    /// What happened.
    pub event: JobEvent<U, R>,
}

/// Progress (or a partial result) and the end of a job.
#[derive(Debug, Clone, PartialEq)]
pub enum JobEvent<U, R> {
    /// Still running: the task's own update (a fraction, a row, a part…).
    Update(U),
    /// The job ended.
    Done {
        /// The output, or why it failed.
        result: Result<R, String>,
        /// Wall time of the job.
        elapsed_ms: u128,
    },
}

impl<U, R> JobMsg<U, R> {
    /// An update of job `gen_`.
    pub fn update(gen_: u64, u: U) -> Self {
        JobMsg {
            gen_,
            event: JobEvent::Update(u),
        }
    }

    /// The end of job `gen_`.
    pub fn done(gen_: u64, result: Result<R, String>, elapsed_ms: u128) -> Self {
        JobMsg {
            gen_,
            event: JobEvent::Done { result, elapsed_ms },
        }
    }
}

impl<R> Job<R> {
    /// A job state whose first job `gen_` is running.
    pub fn started(gen_: u64) -> Self {
        Job {
            gen_,
            running: true,
            ..Job::default()
        }
    }

    /// Submit a new job: its generation, for the [`Command::Start`].
    pub fn submit(&mut self) -> u64 {
        self.gen_ += 1;
        self.running = true;
        self.progress = 0.0;
        self.gen_
    }

    /// [`Job::submit`] `job` as a command.
    pub fn start<J>(&mut self, job: J) -> Command<J> {
        Command::Start {
            gen_: self.submit(),
            job: Box::new(job),
        }
    }

    /// Cancel the running job (whatever it still posts is dropped); `None`
    /// when nothing runs.
    pub fn cancel<J>(&mut self) -> Option<Command<J>> {
        if !self.running {
            return None;
        }
        self.running = false;
        self.gen_ += 1;
        Some(Command::Cancel)
    }

    /// Whether a message of generation `gen_` belongs to the running job.
    pub fn is_live(&self, gen_: u64) -> bool {
        gen_ == self.gen_ && self.running
    }

    /// Record the end of the running job: its result (kept, with the error
    /// cleared) or its error (the older result kept).
    pub fn finish(&mut self, result: Result<R, String>, elapsed_ms: u128) {
        self.running = false;
        self.elapsed_ms = Some(elapsed_ms);
        match result {
            Ok(r) => {
                self.result = Some(r);
                self.result_gen = self.gen_;
                self.error = None;
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// Apply a message of a job whose updates are its progress fraction;
    /// returns whether anything changed (false for a stale message).
    pub fn apply(&mut self, msg: JobMsg<f64, Box<R>>) -> bool {
        if !self.is_live(msg.gen_) {
            return false;
        }
        match msg.event {
            JobEvent::Update(fraction) => self.progress = fraction,
            JobEvent::Done { result, elapsed_ms } => self.finish(result.map(|r| *r), elapsed_ms),
        }
        true
    }
}

/// Where a served explorer's runtime runs a [`Task`] (on the shared compute
/// pool, `tui::pool`); the local explorer runs every task on its worker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// The whole job is one interactive unit of the pool (taken first).
    Interactive,
    /// The whole job is one bulk unit of the pool (shared fairly).
    Bulk,
    /// The job runs on its worker and hands its own units (that pause
    /// between steps) to the pool through [`JobCtx::pool`].
    Spread,
}

/// What a running [`Task`] gets from the runtime.
pub struct JobCtx<'a, U> {
    /// Raised when a newer job is submitted or the job is cancelled.
    pub cancel: &'a AtomicBool,
    /// The worker's stiffness cache, kept across its jobs (a slider that
    /// moves no geometry reuses the stiffness).
    pub cache: &'a StiffnessCache,
    /// Post an update to the UI.
    pub post: &'a (dyn Fn(U) + Sync),
    /// The shared compute pool of a served explorer, given to a
    /// [`Placement::Spread`] task (`None` in the local explorer).
    pub pool: Option<&'a PoolHandle>,
}

/// The work of one kind of job (runs on its own worker thread).
pub trait Task: Send + 'static {
    /// What the task posts while it runs.
    type Update: Send + 'static;
    /// What it returns.
    type Output: Send + 'static;
    /// The worker thread's name (`gearscope-…`: its panics are reported as
    /// the job's error, not by the terminal's panic hook).
    const THREAD: &'static str;
    /// Where a served explorer runs it.
    const PLACEMENT: Placement = Placement::Bulk;
    /// Do the job: `Ok(None)` when cancelled.
    fn run(&self, ctx: &JobCtx<'_, Self::Update>) -> Result<Option<Self::Output>, String>;
}

/// A progress callback that posts at most ~50 fractions per job.
pub fn throttled<'a>(post: &'a (dyn Fn(f64) + Sync)) -> impl Fn(f64) + Sync + 'a {
    let last = AtomicUsize::new(usize::MAX);
    move |f: f64| {
        let step = (f.clamp(0.0, 1.0) * 50.0) as usize;
        if last.swap(step, Ordering::Relaxed) != step {
            post(f);
        }
    }
}

/// The model of `preset` in a worker: the stiffness from (and into) the
/// worker's `cache`, `cancel` stopping its integrals; `Ok(None)` when
/// cancelled, the model's refusal as text otherwise.
pub fn cached_model(
    preset: &Preset,
    cache: &StiffnessCache,
    cancel: &AtomicBool,
) -> Result<Option<Model>, String> {
    let guard = Guard {
        cancel: Some(cancel),
        ..Guard::default()
    };
    match Model::from_preset_cached(preset, guard, Some(cache)) {
        Ok(m) => Ok(Some(m)),
        Err(e) if e.is_cancelled() => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_and_cancelled_messages_are_ignored() {
        let mut job: Job<u32> = Job::default();
        let g1 = job.submit();
        let g2 = job.submit();
        assert!(!job.apply(JobMsg::done(g1, Ok(Box::new(1)), 5)), "stale");
        assert!(job.result.is_none() && job.running);
        assert!(job.apply(JobMsg::update(g2, 0.5)));
        assert_eq!(job.progress, 0.5);
        assert!(job.apply(JobMsg::done(g2, Ok(Box::new(2)), 7)));
        assert_eq!(
            (job.result, job.result_gen, job.elapsed_ms),
            (Some(2), g2, Some(7))
        );
        // A failure keeps the older result and shows the error.
        let g3 = job.submit();
        job.apply(JobMsg::done(g3, Err("boom".into()), 1));
        assert_eq!((job.result, job.error.as_deref()), (Some(2), Some("boom")));
        // A cancelled job's end is dropped.
        let g4 = job.submit();
        assert_eq!(job.cancel::<()>(), Some(Command::Cancel));
        assert_eq!(job.cancel::<()>(), None, "nothing runs any more");
        assert!(!job.apply(JobMsg::done(g4, Ok(Box::new(4)), 1)));
        assert_eq!(job.result, Some(2));
    }

    #[test]
    fn throttled_progress_posts_each_fiftieth_once() {
        let seen = std::sync::Mutex::new(Vec::new());
        let post = |f: f64| seen.lock().unwrap().push(f);
        let p = throttled(&post);
        for i in 0..=1000 {
            p(i as f64 / 1000.0);
        }
        assert_eq!(seen.lock().unwrap().len(), 51);
    }
}
