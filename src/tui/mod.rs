//! The interactive terminal explorer (ratatui + crossterm), as model /
//! update / view with feature modules.
//!
//! - **The shell** ([`app`]): [`app::App`] is plain data — the features'
//!   states plus focus, dialogs, the preset and the view mode — changed only
//!   by [`app::App::update`], which routes keys (one table, [`keys::KEYS`]),
//!   mouse events and job messages to the features and returns
//!   [`app::Effect`]s; `impl Widget for &App` ([`app::screen`]) lays out
//!   the panels.
//! - **The features**, each with its state, its `update` on that state, its
//!   panels (`impl Widget`) and its worker ([`job::Task`]):
//!   [`simulation`] (the live response: charts, regime panel, physics
//!   line), [`sweep`] (the bifurcation view), [`continuation`] (its overlay),
//!   [`map`] (the regime map), [`basins`] (basins of attraction), plus [`sliders`] (the parameters) and
//!   [`dialogs`]. Every background feature keeps its job in one type,
//!   [`job::Job`] (generation, running, progress, error, elapsed; latest
//!   wins). The features form a DAG and none of them refers to the shell
//!   (a test checks it: tests/tui_modules.rs).
//! - **The runtime** ([`runtime`]): one [`runtime::jobs::JobRunner`] per
//!   kind of job (one latest-wins worker thread each), the presets folder,
//!   the event loop (generic over the backend and the inbox), the local
//!   terminal's setup and restore, its input thread and signals.
//!
//! The terminal is restored on quit, on error (the `Result` path), on a
//! panic of the UI thread (the panic hook) and on SIGTERM, SIGINT, SIGHUP
//! and SIGQUIT (exit code 128 + the signal's number).
//!
//! Environment: `GEARSCOPE_CONFIG_DIR` replaces `<config dir>/gearscope` (saved
//! presets live in its `presets/` folder); `GEARSCOPE_TUI_TIMING=FILE` appends
//! one line per redrawn result: the time from the key press to the redraw;
//! `GEARSCOPE_TUI_TEST_PANIC=1` panics the UI thread after the first draw
//! (for the test that the terminal is restored on a panic);
//! `GEARSCOPE_NO_MOUSE` (non-empty) leaves the mouse to the terminal.

pub mod app;
pub mod basins;
pub mod continuation;
pub mod dense;
pub mod dialogs;
pub mod export;
pub mod fmt;
pub mod help;
pub mod job;
pub mod keys;
pub mod lesson;
pub mod map;
pub mod note;
#[cfg_attr(not(feature = "serve"), allow(dead_code))]
pub mod pool;
pub mod presets;
pub mod runtime;
pub mod simulation;
pub mod sliders;
pub mod sweep;
pub mod theme;
pub mod widgets;

#[cfg(test)]
mod fixtures;

use std::sync::atomic::Ordering;
use std::sync::mpsc;

use gearscope::lesson::Lesson;
use gearscope::preset::Preset;

use app::{App, Msg};
use runtime::event_loop::{LoopOptions, Timing, event_loop};
pub use runtime::presets_dir;
use runtime::{input, signals, terminal};

/// Open the explorer on `preset` (or walking `lesson`) in the local
/// terminal, with the mouse captured when `mouse`; returns when the user
/// quits. On a signal the process exits here, with 128 + the signal's number.
pub fn run(preset: Preset, lesson: Option<Lesson>, mouse: bool) -> anyhow::Result<()> {
    let mouse = mouse && std::env::var_os("GEARSCOPE_NO_MOUSE").is_none_or(|v| v.is_empty());
    let mut terminal = terminal::open(mouse)?;
    let (tx, mut rx) = mpsc::channel::<Msg>();
    let signal = signals::forward(tx.clone());
    let suspend = move |signo| terminal::suspend(signo, mouse);
    input::spawn_local(tx.clone());
    let mut runtime = runtime::Runtime::new(tx, presets_dir());
    let options = LoopOptions {
        timing: Timing::from_env(),
        panic_after_first_draw: std::env::var_os("GEARSCOPE_TUI_TEST_PANIC").is_some(),
        suspend: Some(Box::new(suspend)),
        observe: None,
    };
    let app = match lesson {
        Some(l) => App::with_lesson(l),
        None => App::new(preset),
    };
    let result = event_loop(&mut terminal, app, &mut rx, options, |e| runtime.perform(e));
    terminal::restore();
    let signo = signal.as_ref().map_or(0, |s| s.load(Ordering::SeqCst));
    if signo != 0 {
        std::process::exit(signals::exit_code(signo));
    }
    result.map(|_| ())
}
