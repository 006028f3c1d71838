//! A latest-wins background worker (in the manner of gitui's `asyncjob`).
//!
//! - Jobs carry a generation number. [`Worker::submit`] replaces any job still
//!   queued (a stale job is dropped without running) and raises the cancel
//!   flag of the running one, which the solver checks inside its loop.
//! - The job function delivers its own result (it holds a clone of the UI's
//!   inbox sender); the UI also ignores results whose generation is old.
//! - Dropping the worker stops the thread after the running job returns; it
//!   is not joined, so quitting never waits for a long computation.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread;

struct State<J> {
    pending: Option<(u64, J)>,
    running: Option<(u64, Arc<AtomicBool>)>,
    shutdown: bool,
}

struct Shared<J> {
    state: Mutex<State<J>>,
    wake: Condvar,
}

/// A worker thread that runs the newest job only.
pub struct Worker<J: Send + 'static> {
    shared: Arc<Shared<J>>,
}

impl<J: Send + 'static> Worker<J> {
    /// Start the thread; `run(gen, job, cancel)` does one job.
    pub fn spawn<F>(name: &str, mut run: F) -> Self
    where
        F: FnMut(u64, J, &Arc<AtomicBool>) + Send + 'static,
    {
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                pending: None,
                running: None,
                shutdown: false,
            }),
            wake: Condvar::new(),
        });
        let inner = Arc::clone(&shared);
        thread::Builder::new()
            .name(name.to_string())
            .spawn(move || {
                loop {
                    let (gen_, job, cancel) = {
                        let mut st = inner.state.lock().unwrap_or_else(|e| e.into_inner());
                        loop {
                            if st.shutdown {
                                return;
                            }
                            if let Some((gen_, job)) = st.pending.take() {
                                let cancel = Arc::new(AtomicBool::new(false));
                                st.running = Some((gen_, Arc::clone(&cancel)));
                                break (gen_, job, cancel);
                            }
                            st = inner.wake.wait(st).unwrap_or_else(|e| e.into_inner());
                        }
                    };
                    run(gen_, job, &cancel);
                    let mut st = inner.state.lock().unwrap_or_else(|e| e.into_inner());
                    if st.running.as_ref().is_some_and(|(g, _)| *g == gen_) {
                        st.running = None;
                    }
                }
            })
            .expect("spawn worker thread");
        Worker { shared }
    }

    /// Queue `job` as generation `gen_`: drops the queued job, cancels the running one.
    pub fn submit(&self, gen_: u64, job: J) {
        let mut st = self.shared.state.lock().unwrap_or_else(|e| e.into_inner());
        st.pending = Some((gen_, job));
        if let Some((_, cancel)) = &st.running {
            cancel.store(true, Ordering::Relaxed);
        }
        self.shared.wake.notify_one();
    }

    /// Drop the queued job and cancel the running one.
    pub fn cancel(&self) {
        let mut st = self.shared.state.lock().unwrap_or_else(|e| e.into_inner());
        st.pending = None;
        if let Some((_, cancel)) = &st.running {
            cancel.store(true, Ordering::Relaxed);
        }
    }
}

impl<J: Send + 'static> Drop for Worker<J> {
    fn drop(&mut self) {
        let mut st = self.shared.state.lock().unwrap_or_else(|e| e.into_inner());
        st.shutdown = true;
        st.pending = None;
        if let Some((_, cancel)) = &st.running {
            cancel.store(true, Ordering::Relaxed);
        }
        self.shared.wake.notify_one();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;
    use std::sync::mpsc;
    use std::time::{Duration, Instant};

    /// A job that "computes" for `ms` milliseconds, checking the cancel flag
    /// like the solver does.
    fn busy(ms: u64, cancel: &AtomicBool) -> bool {
        let end = Instant::now() + Duration::from_millis(ms);
        while Instant::now() < end {
            if cancel.load(Ordering::Relaxed) {
                return false;
            }
            thread::sleep(Duration::from_millis(1));
        }
        true
    }

    #[test]
    fn only_the_last_of_three_quick_jobs_is_delivered() {
        let started = Arc::new(AtomicUsize::new(0));
        let cancelled = Arc::new(AtomicUsize::new(0));
        let (tx, rx) = mpsc::channel();
        let (s, c) = (Arc::clone(&started), Arc::clone(&cancelled));
        let worker = Worker::spawn("test-worker", move |gen_, ms: u64, cancel| {
            s.fetch_add(1, Ordering::SeqCst);
            if busy(ms, cancel) {
                tx.send(gen_).unwrap();
            } else {
                c.fetch_add(1, Ordering::SeqCst);
            }
        });
        worker.submit(1, 10_000);
        let deadline = Instant::now() + Duration::from_secs(5);
        while started.load(Ordering::SeqCst) == 0 {
            assert!(Instant::now() < deadline, "job 1 never started");
            thread::sleep(Duration::from_millis(1));
        }
        worker.submit(2, 10_000);
        worker.submit(3, 20);
        let got = rx
            .recv_timeout(Duration::from_secs(5))
            .expect("job 3 delivers");
        assert_eq!(got, 3);
        assert!(
            rx.recv_timeout(Duration::from_millis(100)).is_err(),
            "nothing else is delivered"
        );
        assert_eq!(cancelled.load(Ordering::SeqCst), 1, "job 1 was cancelled");
        assert_eq!(
            started.load(Ordering::SeqCst),
            2,
            "job 2 was dropped unstarted"
        );
    }

    #[test]
    fn cancel_stops_the_running_job() {
        let (tx, rx) = mpsc::channel();
        let (started_tx, started_rx) = mpsc::channel();
        let worker = Worker::spawn("test-worker", move |gen_, ms: u64, cancel| {
            started_tx.send(gen_).unwrap();
            tx.send((gen_, busy(ms, cancel))).unwrap();
        });
        worker.submit(1, 10_000);
        assert_eq!(started_rx.recv_timeout(Duration::from_secs(5)).unwrap(), 1);
        worker.cancel();
        assert_eq!(rx.recv_timeout(Duration::from_secs(5)).unwrap(), (1, false));
        worker.submit(2, 1);
        assert_eq!(rx.recv_timeout(Duration::from_secs(5)).unwrap(), (2, true));
    }
}
