//! Signals: SIGTERM, SIGINT, SIGHUP and SIGQUIT become a [`Msg::Signal`] in
//! the UI thread's inbox; the UI thread restores the terminal (mouse off, raw mode off,
//! alternate screen left, cursor shown) and the process exits with
//! 128 + the signal's number, as a shell expects. Should the UI thread not
//! get there within [`GRACE`], this thread restores the terminal and exits.

use std::sync::Arc;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::mpsc::Sender;
use std::time::Duration;

use signal_hook::consts::{SIGHUP, SIGINT, SIGQUIT, SIGTERM};
use signal_hook::iterator::Signals;

use crate::tui::app::Msg;

/// The signals that end the explorer.
pub const HANDLED: [i32; 4] = [SIGTERM, SIGINT, SIGHUP, SIGQUIT];

/// How long the UI thread has to restore the terminal itself.
const GRACE: Duration = Duration::from_secs(2);

/// The conventional exit code for death by signal `signo`.
pub fn exit_code(signo: i32) -> i32 {
    128 + signo
}

/// Forward the handled signals to `tx`; the last one is kept in the
/// returned cell (0: none).
pub fn forward(tx: Sender<Msg>) -> std::io::Result<Arc<AtomicI32>> {
    let mut signals = Signals::new(HANDLED)?;
    let got = Arc::new(AtomicI32::new(0));
    let cell = got.clone();
    std::thread::Builder::new()
        .name("gearscope-signals".into())
        .spawn(move || {
            if let Some(signo) = signals.forever().next() {
                cell.store(signo, Ordering::SeqCst);
                let _ = tx.send(Msg::Signal(signo));
                std::thread::sleep(GRACE);
                super::terminal::restore();
                std::process::exit(exit_code(signo));
            }
        })?;
    Ok(got)
}
