//! Progress of a long batch computation counted in cells: an indicatif bar
//! (cells done, cells/s, time left) when stderr is a terminal, otherwise one
//! plain line every [`PLAIN_EVERY`] (a cluster's log file is not a terminal).

use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Interval of the plain progress lines.
pub const PLAIN_EVERY: Duration = Duration::from_secs(5);

/// A running progress report.
pub struct Progress {
    bar: Option<ProgressBar>,
    done: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    ticker: Option<JoinHandle<()>>,
}

/// `1h02m`, `4m05s`, `12s`.
fn duration(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match (s / 3600, s / 60 % 60, s % 60) {
        (0, 0, s) => format!("{s}s"),
        (0, m, s) => format!("{m}m{s:02}s"),
        (h, m, _) => format!("{h}h{m:02}m"),
    }
}

/// `n` and the noun, singular for one: `1 cell`, `2 cells`, `1 row`.
pub fn counted(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// One plain progress line.
fn line(what: &str, done: u64, total: u64, elapsed: f64) -> String {
    let rate = done as f64 / elapsed.max(1e-9);
    let left = if done > 0 {
        duration((total - done.min(total)) as f64 / rate)
    } else {
        "?".into()
    };
    let pct = 100.0 * done as f64 / (total.max(1)) as f64;
    let total = counted(total, "cell", "cells");
    format!("gearscope {what}: {done}/{total} ({pct:.1}%), {rate:.2} cells/s, {left} left")
}

impl Progress {
    /// Start reporting `total` cells of `what`.
    pub fn start(total: u64, what: &'static str) -> Self {
        let done = Arc::new(AtomicU64::new(0));
        let stop = Arc::new(AtomicBool::new(false));
        if std::io::stderr().is_terminal() {
            let b = ProgressBar::new(total);
            b.set_style(
                ProgressStyle::with_template(
                    "{spinner} {msg} [{bar:30}] {pos}/{len} cells {per_sec} (eta {eta})",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            b.set_message(what);
            b.enable_steady_tick(Duration::from_millis(200));
            return Progress {
                bar: Some(b),
                done,
                stop,
                ticker: None,
            };
        }
        let (d, s) = (done.clone(), stop.clone());
        let ticker = std::thread::spawn(move || {
            let start = Instant::now();
            let mut last = start;
            while !s.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(100));
                if last.elapsed() >= PLAIN_EVERY {
                    last = Instant::now();
                    let n = d.load(Ordering::Relaxed);
                    eprintln!("{}", line(what, n, total, start.elapsed().as_secs_f64()));
                }
            }
        });
        Progress {
            bar: None,
            done,
            stop,
            ticker: Some(ticker),
        }
    }

    /// One more cell done.
    pub fn inc(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }

    /// Stop reporting.
    pub fn finish(mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        if let Some(t) = self.ticker.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_line_has_count_rate_and_time_left() {
        let l = line("map", 25, 100, 10.0);
        assert_eq!(
            l,
            "gearscope map: 25/100 cells (25.0%), 2.50 cells/s, 30s left"
        );
        assert!(line("map", 0, 100, 1.0).ends_with("? left"));
        assert_eq!(duration(3725.0), "1h02m");
        assert!(line("map", 0, 1, 1.0).starts_with("gearscope map: 0/1 cell (0.0%)"));
        assert_eq!(counted(1, "row", "rows"), "1 row");
        assert_eq!(counted(0, "row", "rows"), "0 rows");
        assert_eq!(duration(245.0), "4m05s");
    }
}
