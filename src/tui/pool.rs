//! The compute pool of `gearscope serve`: one thread per core, shared by the
//! background jobs of every session, scheduled fairly (docs/serve.md,
//! "Computation"). The local explorer does not use it.
//!
//! - Work comes as *units* (a closure) of a session, in a [`Lane`].
//!   Interactive units (the simulation behind a slider) are taken first, in
//!   the order they came. Bulk units (map rows, sweeps, basins, …) are taken
//!   by session: the session with the fewest units running first (ties in
//!   turn after the one served last), and a session starts a unit only below
//!   its share, ⌈threads / sessions with bulk work⌉ — so a session with a
//!   long map holds at most its share while others have work, and every
//!   thread when it is alone.
//! - Bulk units that can pause (a map row, between two cells) call
//!   [`PoolHandle::help`] there, which runs the interactive units waiting: a
//!   slider's simulation waits at most one map cell even when every thread
//!   holds a row. Bulk units that cannot pause hold at most threads − 1
//!   threads together (with two threads or more), so one thread is always
//!   free or on a unit that pauses.
//! - Latest-wins stays with each session's workers (`runtime::worker`): a
//!   session has at most one job of each kind queued or running here, and a
//!   cancelled job's units see their cancel flag as soon as they start.
//! - The threads belong to a rayon pool of their own and run this
//!   scheduler's loop: the core's parallel loops inside a unit run on the
//!   unit's thread (the other threads wait here, never in rayon, so they do
//!   not steal), so a unit is one core's work and the server computes on at
//!   most `threads` cores.

use std::collections::{BTreeMap, VecDeque};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, mpsc};
use std::time::Duration;

/// A unit of work.
type Work = Box<dyn FnOnce() + Send>;

/// How often a waiting session looks at its job's cancel flag.
pub const WATCH: Duration = Duration::from_millis(20);

/// How a unit is scheduled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lane {
    /// Short work a person waits for (a slider's simulation): taken first.
    Interactive,
    /// Long work, shared fairly between sessions; `pauses` when it calls
    /// [`PoolHandle::help`] between its steps.
    Bulk {
        /// The unit calls [`PoolHandle::help`] between its steps.
        pauses: bool,
    },
}

/// A queued bulk unit.
struct Queued {
    id: u64,
    work: Work,
    pauses: bool,
}

/// How a unit waited for with [`PoolHandle::run`] ended.
#[derive(Debug, PartialEq)]
pub enum Outcome<R> {
    /// It ran: its result.
    Done(R),
    /// It was cancelled before it started, and taken off the queue.
    Withdrawn,
    /// It panicked.
    Panicked,
}

/// What the scheduler knows.
#[derive(Default)]
struct State {
    interactive: VecDeque<(u64, Work)>,
    /// Queued bulk units by session, each in the order they came.
    bulk: BTreeMap<u64, VecDeque<Queued>>,
    /// Bulk units running, by session.
    running: BTreeMap<u64, usize>,
    /// Running bulk units that cannot pause.
    opaque: usize,
    /// The session whose bulk unit was started last.
    last: u64,
    shutdown: bool,
}

/// A unit taken off the queue.
enum Taken {
    Interactive(Work),
    Bulk {
        session: u64,
        work: Work,
        pauses: bool,
    },
}

impl State {
    /// Sessions with bulk work queued or running.
    fn active(&self) -> usize {
        let mut n = self.running.len();
        n += self
            .bulk
            .keys()
            .filter(|s| !self.running.contains_key(s))
            .count();
        n
    }

    /// The next unit to run on a free thread, if any may start.
    fn take(&mut self, threads: usize) -> Option<Taken> {
        if let Some((_, w)) = self.interactive.pop_front() {
            return Some(Taken::Interactive(w));
        }
        let share = threads.div_ceil(self.active().max(1));
        let max_opaque = if threads >= 2 { threads - 1 } else { 1 };
        let may_start = |s: &u64, q: &VecDeque<Queued>| {
            let front = q.front()?;
            let held = self.running.get(s).copied().unwrap_or(0);
            let fits = front.pauses || self.opaque < max_opaque;
            (held < share && fits).then_some((held, s.wrapping_sub(self.last + 1), *s))
        };
        let (_, _, session) = self
            .bulk
            .iter()
            .filter_map(|(s, q)| may_start(s, q))
            .min()?;
        let q = self.bulk.get_mut(&session)?;
        let Queued { work, pauses, .. } = q.pop_front()?;
        if q.is_empty() {
            self.bulk.remove(&session);
        }
        *self.running.entry(session).or_insert(0) += 1;
        if !pauses {
            self.opaque += 1;
        }
        self.last = session;
        Some(Taken::Bulk {
            session,
            work,
            pauses,
        })
    }

    /// Take unit `id` of `session` off the queue; whether it was there.
    fn withdraw(&mut self, session: u64, id: u64) -> bool {
        if let Some(i) = self.interactive.iter().position(|(u, _)| *u == id) {
            self.interactive.remove(i);
            return true;
        }
        let Some(q) = self.bulk.get_mut(&session) else {
            return false;
        };
        let Some(i) = q.iter().position(|u| u.id == id) else {
            return false;
        };
        q.remove(i);
        if q.is_empty() {
            self.bulk.remove(&session);
        }
        true
    }

    /// A bulk unit of `session` has ended.
    fn ended(&mut self, session: u64, pauses: bool) {
        if let Some(n) = self.running.get_mut(&session) {
            *n -= 1;
            if *n == 0 {
                self.running.remove(&session);
            }
        }
        if !pauses {
            self.opaque -= 1;
        }
    }
}

struct Inner {
    state: Mutex<State>,
    wake: Condvar,
    threads: usize,
    next_session: AtomicU64,
    next_unit: AtomicU64,
}

impl Inner {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// One thread's loop: take a unit, run it, tell the scheduler.
    fn serve(&self) {
        loop {
            let taken = {
                let mut st = self.lock();
                loop {
                    if st.shutdown {
                        return;
                    }
                    if let Some(t) = st.take(self.threads) {
                        break t;
                    }
                    st = self.wake.wait(st).unwrap_or_else(|e| e.into_inner());
                }
            };
            match taken {
                Taken::Interactive(work) => run(work),
                Taken::Bulk {
                    session,
                    work,
                    pauses,
                } => {
                    run(work);
                    self.lock().ended(session, pauses);
                    self.wake.notify_all();
                }
            }
        }
    }
}

/// Run a unit; a panic ends the unit only (its result channel closes).
fn run(work: Work) {
    let _ = catch_unwind(AssertUnwindSafe(work));
}

/// The shared pool: `threads` threads, ended when the pool is dropped.
pub struct Pool {
    inner: Arc<Inner>,
    _threads: rayon::ThreadPool,
}

impl Pool {
    /// A pool of `threads` threads (at least one).
    pub fn new(threads: usize) -> std::io::Result<Pool> {
        let threads = threads.max(1);
        let inner = Arc::new(Inner {
            state: Mutex::default(),
            wake: Condvar::new(),
            threads,
            next_session: AtomicU64::new(1),
            next_unit: AtomicU64::new(1),
        });
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("gearscope-pool-{i}"))
            .build()
            .map_err(std::io::Error::other)?;
        // Every thread enters its loop before any unit comes: a thread still
        // idle in rayon could otherwise steal a loop while it waits inside a
        // unit's parallel join, and that unit would never end.
        let started = Arc::new(std::sync::Barrier::new(threads + 1));
        for _ in 0..threads {
            let (inner, started) = (inner.clone(), started.clone());
            pool.spawn(move || {
                started.wait();
                inner.serve()
            });
        }
        started.wait();
        Ok(Pool {
            inner,
            _threads: pool,
        })
    }

    /// A pool with one thread per core of this machine.
    pub fn per_core() -> std::io::Result<Pool> {
        Pool::new(std::thread::available_parallelism().map_or(1, |n| n.get()))
    }

    /// The handle of a new session.
    pub fn session(&self) -> PoolHandle {
        PoolHandle {
            inner: self.inner.clone(),
            session: self.inner.next_session.fetch_add(1, Ordering::Relaxed),
        }
    }
}

impl Drop for Pool {
    fn drop(&mut self) {
        self.inner.lock().shutdown = true;
        self.inner.wake.notify_all();
    }
}

/// One session's door to the pool.
#[derive(Clone)]
pub struct PoolHandle {
    inner: Arc<Inner>,
    session: u64,
}

impl PoolHandle {
    /// Queue `work` in `lane`; its number, for [`PoolHandle::withdraw`].
    pub fn submit(&self, lane: Lane, work: impl FnOnce() + Send + 'static) -> u64 {
        let id = self.inner.next_unit.fetch_add(1, Ordering::Relaxed);
        let work: Work = Box::new(work);
        let mut st = self.inner.lock();
        match lane {
            Lane::Interactive => st.interactive.push_back((id, work)),
            Lane::Bulk { pauses } => {
                st.bulk
                    .entry(self.session)
                    .or_default()
                    .push_back(Queued { id, work, pauses })
            }
        }
        drop(st);
        self.inner.wake.notify_one();
        id
    }

    /// Take unit `id` off the queue if it has not started; whether it had not.
    pub fn withdraw(&self, id: u64) -> bool {
        self.inner.lock().withdraw(self.session, id)
    }

    /// Run `work` in `lane` and wait for it; once `cancel` is raised, a unit
    /// that has not started is withdrawn (one that has runs to its end, which
    /// it finds soon: it watches the same flag).
    pub fn run<R: Send + 'static>(
        &self,
        lane: Lane,
        cancel: &AtomicBool,
        work: impl FnOnce() -> R + Send + 'static,
    ) -> Outcome<R> {
        let (tx, rx) = mpsc::sync_channel(1);
        let id = self.submit(lane, move || {
            let _ = tx.send(work());
        });
        loop {
            match rx.recv_timeout(WATCH) {
                Ok(r) => return Outcome::Done(r),
                Err(mpsc::RecvTimeoutError::Disconnected) => return Outcome::Panicked,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if cancel.load(Ordering::Relaxed) && self.withdraw(id) {
                        return Outcome::Withdrawn;
                    }
                }
            }
        }
    }

    /// Between two steps of a bulk unit that pauses: run the interactive
    /// units waiting (on this thread, before the unit goes on).
    pub fn help(&self) {
        loop {
            let Some((_, work)) = self.inner.lock().interactive.pop_front() else {
                return;
            };
            run(work);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Barrier;
    use std::time::Instant;

    /// Busy for `ms` milliseconds (fake work: it holds its thread).
    fn busy(ms: u64) {
        let end = Instant::now() + Duration::from_millis(ms);
        while Instant::now() < end {
            std::hint::spin_loop();
        }
    }

    /// Start units on `free` threads, without threads: each taken unit runs
    /// at once (and stays counted as running until [`State::ended`]).
    fn start(st: &mut State, threads: usize, free: usize) {
        for _ in 0..free {
            match st.take(threads) {
                Some(Taken::Interactive(w)) | Some(Taken::Bulk { work: w, .. }) => w(),
                None => return,
            }
        }
    }

    fn tagged(log: &mpsc::Sender<String>, tag: String) -> Work {
        let log = log.clone();
        Box::new(move || log.send(tag).unwrap())
    }

    #[test]
    fn a_lone_session_takes_every_thread_and_two_share_them() {
        let (log, seen) = mpsc::channel();
        let mut st = State::default();
        for i in 0..4 {
            for s in [1, 2] {
                st.bulk.entry(s).or_default().push_back(Queued {
                    id: 0,
                    work: tagged(&log, format!("s{s}.{i}")),
                    pauses: true,
                });
            }
        }
        // Two threads, two sessions: one unit each, then the share is full.
        start(&mut st, 2, 3);
        let first: Vec<String> = seen.try_iter().collect();
        assert_eq!(first, ["s1.0", "s2.0"]);
        assert_eq!(st.running, BTreeMap::from([(1, 1), (2, 1)]));
        // Session 1's unit ends: session 1 (below its share) goes next, not 2.
        st.ended(1, true);
        start(&mut st, 2, 1);
        assert_eq!(seen.try_iter().collect::<Vec<_>>(), ["s1.1"]);
        // Session 2 drains; session 1 alone then gets both threads.
        st.ended(1, true);
        st.ended(2, true);
        st.bulk.remove(&2);
        start(&mut st, 2, 3);
        assert_eq!(seen.try_iter().collect::<Vec<_>>(), ["s1.2", "s1.3"]);
        assert_eq!(st.running, BTreeMap::from([(1, 2)]));
    }

    #[test]
    fn interactive_units_go_first_and_opaque_bulk_leaves_a_thread() {
        let (log, seen) = mpsc::channel();
        let mut st = State::default();
        for s in [1, 2, 3] {
            st.bulk.entry(s).or_default().push_back(Queued {
                id: 0,
                work: tagged(&log, format!("bulk{s}")),
                pauses: false,
            });
        }
        st.interactive.push_back((0, tagged(&log, "slider".into())));
        start(&mut st, 2, 4);
        // The slider first; then one opaque unit only: the other thread
        // stays for interactive work.
        assert_eq!(seen.try_iter().collect::<Vec<_>>(), ["slider", "bulk1"]);
        assert_eq!(st.opaque, 1);
        st.ended(1, false);
        start(&mut st, 2, 4);
        assert_eq!(seen.try_iter().collect::<Vec<_>>(), ["bulk2"]);
    }

    #[test]
    fn sessions_take_turns_when_their_counts_tie() {
        let (log, seen) = mpsc::channel();
        let mut st = State::default();
        for i in 0..2 {
            for s in [1, 2, 3] {
                st.bulk.entry(s).or_default().push_back(Queued {
                    id: 0,
                    work: tagged(&log, format!("s{s}.{i}")),
                    pauses: true,
                });
            }
        }
        // One thread: each unit ends before the next starts.
        let mut got = Vec::new();
        while let Some(Taken::Bulk { session, work, .. }) = st.take(1) {
            work();
            st.ended(session, true);
            got.extend(seen.try_iter());
        }
        assert_eq!(got, ["s1.0", "s2.0", "s3.0", "s1.1", "s2.1", "s3.1"]);
    }

    /// With real threads: while one session's long units hold both threads
    /// (pausing between steps, as map rows do), another session's
    /// interactive units all run before the first long unit ends, and a
    /// third session's bulk unit starts before the first session's second
    /// round.
    #[test]
    fn a_long_map_does_not_hold_back_slider_work_or_another_sessions_rows() {
        let pool = Pool::new(2).unwrap();
        let (map, student, other) = (pool.session(), pool.session(), pool.session());
        let (log, seen) = mpsc::channel::<String>();
        let started = Arc::new(Barrier::new(3));
        for i in 0..6 {
            let (helper, log, started) = (map.clone(), log.clone(), started.clone());
            map.submit(Lane::Bulk { pauses: true }, move || {
                if i < 2 {
                    started.wait();
                }
                for _ in 0..40 {
                    busy(5);
                    helper.help();
                }
                log.send(format!("row{i}")).unwrap();
            });
        }
        started.wait(); // both threads are in a row of the map
        for k in 0..5 {
            let log = log.clone();
            student.submit(Lane::Interactive, move || {
                busy(2);
                log.send(format!("sim{k}")).unwrap();
            });
        }
        let l = log.clone();
        let no = AtomicBool::new(false);
        let other_row = other.run(Lane::Bulk { pauses: true }, &no, move || {
            l.send("other".into()).unwrap();
            7
        });
        assert_eq!(other_row, Outcome::Done(7));
        drop(log);
        let mut got = Vec::new();
        while got.len() < 12 {
            got.push(seen.recv_timeout(Duration::from_secs(60)).unwrap());
        }
        let at = |tag: &str| got.iter().position(|g| g == tag).unwrap();
        for k in 0..5 {
            assert!(
                at(&format!("sim{k}")) < at("row0").min(at("row1")),
                "{got:?}"
            );
        }
        // "other" started when the first row ended, before the map's third row.
        assert!(at("other") < at("row3"), "{got:?}");
    }

    #[test]
    fn a_panicking_unit_is_reported_and_the_pool_goes_on() {
        let pool = Pool::new(1).unwrap();
        let s = pool.session();
        let no = AtomicBool::new(false);
        let boom = s.run(Lane::Bulk { pauses: false }, &no, || -> u32 {
            panic!("boom")
        });
        assert_eq!(boom, Outcome::Panicked);
        assert_eq!(s.run(Lane::Interactive, &no, || 3), Outcome::Done(3));
    }

    #[test]
    fn a_cancelled_unit_that_has_not_started_is_withdrawn() {
        let pool = Pool::new(1).unwrap();
        let (a, b) = (pool.session(), pool.session());
        let (go_tx, go_rx) = mpsc::channel::<()>();
        // One thread, held by session a until told to go.
        a.submit(Lane::Bulk { pauses: false }, move || {
            let _ = go_rx.recv_timeout(Duration::from_secs(60));
        });
        let cancel = Arc::new(AtomicBool::new(false));
        let raise = cancel.clone();
        let stopper = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(100));
            raise.store(true, Ordering::Relaxed);
        });
        let ran = Arc::new(AtomicBool::new(false));
        let r = ran.clone();
        let out = b.run(Lane::Bulk { pauses: false }, &cancel, move || {
            r.store(true, Ordering::Relaxed)
        });
        assert_eq!(out, Outcome::Withdrawn);
        stopper.join().unwrap();
        go_tx.send(()).unwrap();
        assert_eq!(
            b.run(Lane::Interactive, &AtomicBool::new(false), || 1),
            Outcome::Done(1)
        );
        assert!(!ran.load(Ordering::Relaxed), "the withdrawn unit never ran");
        assert!(pool.inner.lock().bulk.is_empty());
    }
}
