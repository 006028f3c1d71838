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
