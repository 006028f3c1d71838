//! The local terminal, set up and restored in one place: raw mode and the
//! alternate screen (ratatui's `try_init`), mouse reporting, and the panic
//! hook that restores the terminal when the UI thread panics. The explorer
//! itself only draws on a `Terminal<B>`; a terminal of another kind (an SSH
//! channel) is set up by whoever owns it.

use std::io::{Stdout, Write};

use anyhow::Context;
use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;

/// The local terminal, in raw mode on the alternate screen, with the panic
/// hook installed and, when `mouse`, mouse reporting on.
pub fn open(mouse: bool) -> anyhow::Result<Terminal<CrosstermBackend<Stdout>>> {
    let terminal = ratatui::try_init().context("cannot open the terminal")?;
    install_panic_hook();
    if mouse {
        enable_mouse();
    }
    Ok(terminal)
}

/// Mouse reporting on: presses and releases (1000), motion with a button
/// held (1002), in SGR coordinates (1006). Unlike crossterm's
/// `EnableMouseCapture` no motion without a button (1003): the terminal
/// sends nothing while the pointer merely moves (no traffic over SSH, no
/// wake-ups). `DisableMouseCapture` switches all of these off.
fn enable_mouse() {
    let mut out = std::io::stdout();
    let _ = out.write_all(b"\x1b[?1000h\x1b[?1002h\x1b[?1006h");
    let _ = out.flush();
}

/// Mouse reporting off, raw mode off, alternate screen left, cursor shown.
pub fn restore() {
    let _ = crossterm::execute!(std::io::stdout(), crossterm::event::DisableMouseCapture);
    ratatui::restore();
    let _ = crossterm::execute!(std::io::stdout(), crossterm::cursor::Show);
}

/// Stop the process for the stop signal `signo` (TSTP, TTIN, TTOU) with the
/// terminal restored, and set it up again (raw mode, alternate screen, the
/// mouse when `mouse`) once a SIGCONT continues it; the caller redraws. A
/// process outside the terminal's foreground group (a background job that
/// got TTIN/TTOU for touching it) leaves the terminal alone: touching it
/// again would only raise another TTOU.
pub fn suspend(signo: i32, mouse: bool) {
    if in_foreground() {
        restore();
    }
    // The default action of a stop signal: SIGSTOP, until SIGCONT.
    let _ = signal_hook::low_level::emulate_default_handler(signo);
    let _ = crossterm::terminal::enable_raw_mode();
    let _ = crossterm::execute!(
        std::io::stdout(),
        crossterm::terminal::EnterAlternateScreen,
        crossterm::cursor::Hide
    );
    if mouse {
        enable_mouse();
    }
}

/// Whether this process is in its terminal's foreground process group
/// (`/proc/self/stat`: the process group, field 5, equals the terminal's
/// foreground group, field 8); true when that cannot be read.
fn in_foreground() -> bool {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return true;
    };
    // After the command name, which is in parentheses and may hold spaces.
    let Some((_, rest)) = stat.rsplit_once(") ") else {
        return true;
    };
    let fields: Vec<&str> = rest.split_whitespace().collect();
    match (fields.get(2), fields.get(5)) {
        (Some(pgrp), Some(tpgid)) => pgrp == tpgid,
        _ => true,
    }
}

/// ratatui's hook restores the terminal; only do that for a panic of the UI
/// thread. A worker's panic is caught and shown as an error instead.
fn install_panic_hook() {
    let restore_and_report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let name = std::thread::current().name().map(str::to_owned);
        if name.as_deref().is_some_and(|n| n.starts_with("gearscope-")) {
            return; // reported through the job's result
        }
        let _ = crossterm::execute!(std::io::stdout(), crossterm::event::DisableMouseCapture);
        restore_and_report(info);
    }));
}
