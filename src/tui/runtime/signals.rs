//! Signals: every signal whose default action ends the process and that can
//! be caught asynchronously ([`handled`]: TERM, INT, HUP, QUIT, USR1, USR2,
//! ALRM, PIPE, ABRT, VTALRM, PROF, XCPU, XFSZ, IO, PWR, STKFLT and the
//! real-time signals) becomes a [`Msg::Signal`] in the UI thread's inbox; the UI thread restores the terminal (mouse off, raw mode off,
//! alternate screen left, cursor shown) and the process exits with
//! 128 + the signal's number, as a shell expects. Should the UI thread not
//! get there within [`GRACE`], this thread restores the terminal and exits.
//! Not caught: KILL and STOP (they cannot be), the synchronous faults SEGV,
//! BUS, ILL, FPE, TRAP and SYS (a handler that returns would re-run the
//! faulting instruction), and the stop signals TSTP, TTIN, TTOU (the default
//! stop is kept; the shell's `fg` resumes the explorer's screen).

use std::sync::Arc;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::mpsc::Sender;
use std::time::Duration;

use signal_hook::iterator::Signals;

use crate::tui::app::Msg;

/// The signals that end the explorer, the terminal restored.
pub fn handled() -> Vec<i32> {
    let mut all = vec![
        libc::SIGTERM,
        libc::SIGINT,
        libc::SIGHUP,
        libc::SIGQUIT,
        libc::SIGUSR1,
        libc::SIGUSR2,
        libc::SIGALRM,
        libc::SIGPIPE,
        libc::SIGABRT,
        libc::SIGVTALRM,
        libc::SIGPROF,
        libc::SIGXCPU,
        libc::SIGXFSZ,
        libc::SIGIO,
        libc::SIGPWR,
        libc::SIGSTKFLT,
    ];
    all.extend(libc::SIGRTMIN()..=libc::SIGRTMAX());
    all
}

/// How long the UI thread has to restore the terminal itself.
const GRACE: Duration = Duration::from_secs(2);

/// The conventional exit code for death by signal `signo`.
pub fn exit_code(signo: i32) -> i32 {
    128 + signo
}

/// Forward the handled signals to `tx`; the last one is kept in the
/// returned cell (0: none).
pub fn forward(tx: Sender<Msg>) -> std::io::Result<Arc<AtomicI32>> {
    let mut signals = Signals::new(handled())?;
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
