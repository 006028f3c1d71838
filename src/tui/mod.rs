//! The interactive terminal explorer (ratatui + crossterm).
//!
//! Model / update / view: [`app::App`] is plain data changed only by
//! [`app::App::update`], which returns [`app::Effect`]s; the panels render
//! `&App` (one file each); the keys are one table ([`keys::KEYS`]). This
//! module is the event loop:
//!
//! - One inbox (`mpsc`) for the UI thread: key, mouse and resize events from a
//!   small input thread, signals ([`signals`]), progress and results from four
//!   latest-wins workers ([`runtime::Runtime`]: the live response, the
//!   bifurcation sweep, the continuation and the regime map).
//! - The UI thread blocks on the inbox; after each message it drains whatever
//!   else is queued (coalescing key repeats), performs the effects — only the
//!   newest simulation and sweep are submitted — and redraws once, only if
//!   something changed. Nothing is drawn while nothing happens.
//! - [`event_loop`] is generic over the ratatui backend and the effect
//!   performer: tests drive a whole run with injected messages on a
//!   `TestBackend` and snapshot the screens.
//! - The terminal is restored on quit, on error (the `Result` path), on a
//!   panic of the UI thread (the panic hook) and on SIGTERM, SIGINT, SIGHUP
//!   and SIGQUIT (exit code 128 + the signal's number).
//!
//! Environment: `GEARSCOPE_CONFIG_DIR` replaces `<config dir>/gearscope` (saved
//! presets live in its `presets/` folder); `GEARSCOPE_TUI_TIMING=FILE` appends
//! one line per redrawn result: the time from the key press to the redraw;
//! `GEARSCOPE_TUI_TEST_PANIC=1` panics the UI thread after the first draw
//! (for the test that the terminal is restored on a panic).

mod app;
mod bifurcation;
mod branch_overlay;
mod branches;
mod charts;
mod continuation;
mod continuation_worker;
mod data;
pub(crate) mod dialog;
mod edit_dialog;
mod help;
mod keys;
mod map;
mod map_view;
mod map_worker;
mod mouse;
mod open_dialog;
mod physics;
mod regime;
mod runtime;
mod save;
mod save_dialog;
mod signals;
mod sliders;
mod status;
mod theme;
mod ui;
mod worker;

#[cfg(test)]
mod run_tests;

use std::io::Write;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{self, Receiver, Sender};
use std::time::Instant;

use anyhow::Context;
use crossterm::event::{self, Event, KeyEventKind, MouseEventKind};
use gearscope::preset::Preset;
use ratatui::Terminal;
use ratatui::backend::Backend;

use app::{App, Effect, Msg};
pub use runtime::presets_dir;

/// Open the explorer on `preset`, with the mouse captured when `mouse`;
/// returns when the user quits. On a signal the process exits here, with
/// 128 + the signal's number.
pub fn run(preset: Preset, mouse: bool) -> anyhow::Result<()> {
    let mut terminal = ratatui::try_init().context("cannot open the terminal")?;
    install_panic_hook();
    if mouse && std::env::var_os("GEARSCOPE_NO_MOUSE").is_none_or(|v| v.is_empty()) {
        enable_mouse();
    }
    let (tx, rx) = mpsc::channel::<Msg>();
    let signal = signals::forward(tx.clone());
    spawn_input_thread(tx.clone());
    let mut runtime = runtime::Runtime::new(tx, presets_dir());
    let options = LoopOptions {
        timing: Timing::from_env(),
        panic_after_first_draw: std::env::var_os("GEARSCOPE_TUI_TEST_PANIC").is_some(),
    };
    let mut rx = rx;
    let result = event_loop(&mut terminal, App::new(preset), &mut rx, options, |e| {
        runtime.perform(e)
    });
    restore_terminal();
    let signo = signal.as_ref().map_or(0, |s| s.load(Ordering::SeqCst));
    if signo != 0 {
        std::process::exit(signals::exit_code(signo));
    }
    result.map(|_| ())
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
pub(crate) fn restore_terminal() {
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

fn spawn_input_thread(tx: Sender<Msg>) {
    let _ = std::thread::Builder::new()
        .name("gearscope-input".into())
        .spawn(move || {
            loop {
                let msg = match event::read() {
                    Ok(Event::Key(k)) if k.kind != KeyEventKind::Release => Msg::Key(k),
                    Ok(Event::Resize(..)) => Msg::Resize,
                    Ok(Event::Mouse(m)) if m.kind != MouseEventKind::Moved => {
                        let (width, height) = crossterm::terminal::size().unwrap_or((0, 0));
                        Msg::Mouse {
                            event: m,
                            width,
                            height,
                        }
                    }
                    Ok(_) => continue,
                    Err(_) => break,
                };
                if tx.send(msg).is_err() {
                    break;
                }
            }
        });
}

/// Add `new` effects to the pending ones, coalescing as they come: a burst of
/// thousands of keys in one drain then holds one pending simulation (one
/// preset copy), not one per key.
fn queue_effects(pending: &mut Vec<Effect>, new: Vec<Effect>) {
    let is_sim = |e: &Effect| matches!(e, Effect::Simulate { .. });
    let is_sweep = |e: &Effect| matches!(e, Effect::Sweep { .. } | Effect::CancelSweep);
    for e in new {
        if is_sim(&e) {
            pending.retain(|p| !is_sim(p));
        } else if is_sweep(&e) {
            pending.retain(|p| !is_sweep(p));
        }
        pending.push(e);
    }
}

/// Keep only the newest simulation and the newest sweep; other effects in order.
fn coalesce(effects: Vec<Effect>) -> Vec<Effect> {
    let last_sim = effects
        .iter()
        .rposition(|e| matches!(e, Effect::Simulate { .. }));
    let last_sweep = effects
        .iter()
        .rposition(|e| matches!(e, Effect::Sweep { .. } | Effect::CancelSweep));
    effects
        .into_iter()
        .enumerate()
        .filter(|(i, e)| match e {
            Effect::Simulate { .. } => Some(*i) == last_sim,
            Effect::Sweep { .. } | Effect::CancelSweep => Some(*i) == last_sweep,
            _ => true,
        })
        .map(|(_, e)| e)
        .collect()
}

/// Appends key-to-redraw timings to `$GEARSCOPE_TUI_TIMING`.
#[derive(Default)]
struct Timing {
    file: Option<std::fs::File>,
    pending: Option<(u64, Instant)>,
}

impl Timing {
    fn from_env() -> Self {
        let file = std::env::var_os("GEARSCOPE_TUI_TIMING").and_then(|p| {
            std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(p)
                .ok()
        });
        Timing {
            file,
            pending: None,
        }
    }

    fn drawn(&mut self, app: &App) {
        if let (Some(f), Some((gen_, t))) = (self.file.as_mut(), self.pending)
            && app.sim.result_gen >= gen_
            && !app.sim.running
        {
            let _ = writeln!(
                f,
                "gen={} key_to_redraw_ms={:.1} compute_ms={}",
                app.sim.result_gen,
                t.elapsed().as_secs_f64() * 1e3,
                app.sim.elapsed_ms.unwrap_or(0)
            );
            self.pending = None;
        }
    }
}

/// Where the event loop's messages come from.
pub(crate) trait Inbox {
    /// The next message, waiting for it; `None` when no more will come.
    fn next(&mut self) -> Option<Msg>;
    /// A message already queued, without waiting.
    fn try_next(&mut self) -> Option<Msg>;
}

impl Inbox for Receiver<Msg> {
    fn next(&mut self) -> Option<Msg> {
        self.recv().ok()
    }
    fn try_next(&mut self) -> Option<Msg> {
        self.try_recv().ok()
    }
}

/// What the event loop does besides drawing.
#[derive(Default)]
struct LoopOptions {
    timing: Timing,
    panic_after_first_draw: bool,
}

/// Run `app` on `terminal` until it quits: messages from `inbox`, effects
/// to `perform`. Returns the app as it ended (for tests and the exit code).
fn event_loop<B: Backend>(
    terminal: &mut Terminal<B>,
    mut app: App,
    inbox: &mut impl Inbox,
    mut options: LoopOptions,
    mut perform: impl FnMut(Effect),
) -> anyhow::Result<App>
where
    B::Error: Send + Sync + 'static,
{
    let mut effects = app.start();
    let mut key_at = Instant::now();
    loop {
        for effect in coalesce(std::mem::take(&mut effects)) {
            if let Effect::Simulate { gen_, .. } = &effect
                && options.timing.file.is_some()
            {
                options.timing.pending = Some((*gen_, key_at));
            }
            perform(effect);
        }
        if app.quit {
            return Ok(app);
        }
        if app.dirty {
            terminal.draw(|f| f.render_widget(&app, f.area()))?;
            app.dirty = false;
            options.timing.drawn(&app);
            if options.panic_after_first_draw {
                panic!("GEARSCOPE_TUI_TEST_PANIC: a panic on the UI thread");
            }
        }
        // Block until something happens, then take everything already queued.
        let Some(first) = inbox.next() else {
            return Ok(app); // no sender left: nothing more can happen
        };
        let mut next = Some(first);
        while let Some(msg) = next {
            if matches!(msg, Msg::Key(_)) {
                key_at = Instant::now();
            }
            queue_effects(&mut effects, app.update(msg));
            next = if app.quit { None } else { inbox.try_next() };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coalesce_keeps_the_newest_jobs_only() {
        let p = Box::new(Preset::default());
        let sim = |g| Effect::Simulate {
            gen_: g,
            preset: p.clone(),
        };
        let out = coalesce(vec![
            sim(1),
            Effect::ListPresets,
            sim(2),
            Effect::CancelSweep,
            sim(3),
        ]);
        assert_eq!(out, vec![Effect::ListPresets, Effect::CancelSweep, sim(3)]);
        let mut pending = Vec::new();
        for e in [
            sim(1),
            Effect::ListPresets,
            sim(2),
            Effect::CancelSweep,
            sim(3),
        ] {
            queue_effects(&mut pending, vec![e]);
        }
        assert_eq!(pending, out, "coalescing as they come is the same");
    }
}
