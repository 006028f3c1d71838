//! The event loop: one inbox of [`Msg`]s, the model's `update`, the
//! runtime's effects, and a redraw when something changed.
//!
//! - The UI thread blocks on the inbox; after each message it drains whatever
//!   else is queued (coalescing key repeats), performs the effects — only the
//!   newest start or cancel of each kind of job is submitted — and redraws
//!   once, only if something changed. Nothing is drawn while nothing happens.
//! - [`event_loop`] is generic over the ratatui backend, the input source
//!   ([`Inbox`]) and the effect performer: the local terminal, a test's
//!   `TestBackend` with scripted messages, or any `Terminal<CrosstermBackend<W>>`
//!   over a `Write` with events parsed from bytes all run the same loop.

use std::io::Write;
use std::sync::mpsc::Receiver;
use std::time::Instant;

use ratatui::Terminal;
use ratatui::backend::Backend;

use crate::tui::app::{App, Effect, Msg};
use crate::tui::job::Command;

/// Add `new` effects to the pending ones, coalescing as they come: a burst of
/// thousands of keys in one drain then holds one pending simulation (one
/// preset copy), not one per key.
fn queue_effects(pending: &mut Vec<Effect>, new: Vec<Effect>) {
    for e in new {
        if let Some(kind) = e.job_kind() {
            pending.retain(|p| p.job_kind() != Some(kind));
        }
        pending.push(e);
    }
}

/// Keep only the newest start or cancel of each kind of job (a start
/// replaces, and a cancel drops, whatever came before it); other effects
/// in order.
fn coalesce(effects: Vec<Effect>) -> Vec<Effect> {
    let mut out = Vec::with_capacity(effects.len());
    queue_effects(&mut out, effects);
    out
}

/// Appends key-to-redraw timings to `$GEARSCOPE_TUI_TIMING`.
#[derive(Default)]
pub struct Timing {
    file: Option<std::fs::File>,
    pending: Option<(u64, Instant)>,
}

impl Timing {
    /// The timings file of `$GEARSCOPE_TUI_TIMING`, if set.
    pub fn from_env() -> Self {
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
pub struct LoopOptions {
    /// Where key-to-redraw timings go.
    pub timing: Timing,
    /// Panic after the first draw (the test that a panic restores the terminal).
    pub panic_after_first_draw: bool,
}

/// Run `app` on `terminal` until it quits: messages from `inbox`, effects
/// to `perform`. Returns the app as it ended (for tests and the exit code).
pub fn event_loop<B: Backend>(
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
            if let Effect::Sim(Command::Start { gen_, .. }) = &effect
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
    use crate::tui::simulation::SimJob;
    use gearscope::preset::Preset;

    #[test]
    fn coalesce_keeps_the_newest_jobs_only() {
        let job = SimJob {
            preset: Preset::default(),
        };
        let sim = |g| {
            Effect::Sim(Command::Start {
                gen_: g,
                job: Box::new(job.clone()),
            })
        };
        let effects = vec![
            sim(1),
            Effect::ListPresets,
            sim(2),
            Effect::Sweep(Command::Cancel),
            Effect::Map(Command::Cancel),
            sim(3),
            Effect::Sim(Command::Cancel),
        ];
        let out = coalesce(effects.clone());
        assert_eq!(
            out,
            vec![
                Effect::ListPresets,
                Effect::Sweep(Command::Cancel),
                Effect::Map(Command::Cancel),
                Effect::Sim(Command::Cancel),
            ]
        );
        let mut pending = Vec::new();
        for e in effects {
            queue_effects(&mut pending, vec![e]);
        }
        assert_eq!(pending, out, "coalescing as they come is the same");
    }
}
