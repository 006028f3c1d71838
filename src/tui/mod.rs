//! The interactive terminal explorer (ratatui + crossterm).
//!
//! Model / update / view: [`app::App`] is plain data changed only by
//! [`app::App::update`], which returns [`app::Effect`]s; the panels render
//! `&App` (one file each). This module is the runtime:
//!
//! - One inbox (`mpsc`) for the UI thread: key and resize events from a small
//!   input thread, progress and results from two latest-wins
//!   [`worker::Worker`]s (the live response and the bifurcation sweep).
//! - The UI thread blocks on the inbox; after each message it drains whatever
//!   else is queued (coalescing key repeats), performs the effects — only the
//!   newest simulation and sweep are submitted — and redraws once, only if
//!   something changed. Nothing is drawn while nothing happens.
//! - The terminal is restored on quit, on error (the `Result` path) and on a
//!   panic of the UI thread (the panic hook).
//!
//! Environment: `GEARSCOPE_CONFIG_DIR` replaces `<config dir>/gearscope` (saved
//! presets live in its `presets/` folder); `GEARSCOPE_TUI_TIMING=FILE` appends
//! one line per redrawn result: the time from the key press to the redraw.

mod app;
mod bifurcation;
mod charts;
mod data;
mod dialog;
mod help;
mod map;
mod map_view;
mod map_worker;
mod physics;
mod regime;
mod sliders;
mod status;
mod theme;
mod ui;
mod worker;

use std::io::Write;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Sender};
use std::time::Instant;

use anyhow::Context;
use crossterm::event::{self, Event, KeyEventKind};
use gearscope::bifurcation::{Direction, SweepSpec, sweep};
use gearscope::physical::Model;
use gearscope::preset::{Preset, builtin_names};
use gearscope::simulate::{Control, SimulationSettings, simulate};

use app::{App, Effect, Msg, PresetSource};
use data::{Physics, Response, SweepView};
use worker::Worker;

/// Open the explorer on `preset`; returns when the user quits.
pub fn run(preset: Preset) -> anyhow::Result<()> {
    let mut terminal = ratatui::try_init().context("cannot open the terminal")?;
    install_panic_hook();
    let result = event_loop(&mut terminal, preset);
    ratatui::restore();
    let _ = crossterm::execute!(std::io::stdout(), crossterm::cursor::Show);
    result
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
        restore_and_report(info);
    }));
}

/// `<config dir>/gearscope/presets`, or `$GEARSCOPE_CONFIG_DIR/presets`.
pub fn presets_dir() -> Option<PathBuf> {
    let base = match std::env::var_os("GEARSCOPE_CONFIG_DIR") {
        Some(d) if !d.is_empty() => PathBuf::from(d),
        _ => dirs::config_dir()?.join("gearscope"),
    };
    Some(base.join("presets"))
}

/// Built-in presets, then the saved `*.toml` files by name.
fn list_presets() -> Vec<PresetSource> {
    let mut out: Vec<PresetSource> = builtin_names()
        .into_iter()
        .map(|n| PresetSource::Builtin(n.to_string()))
        .collect();
    if let Some(dir) = presets_dir()
        && let Ok(rd) = std::fs::read_dir(&dir)
    {
        let mut files: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
            .collect();
        files.sort();
        out.extend(files.into_iter().map(PresetSource::File));
    }
    out
}

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    let what = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".into());
    format!("internal error (panic): {what}")
}

/// Simulate `preset`; `Ok(None)` when cancelled.
fn compute_response(
    preset: &Preset,
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<Option<Response>, String> {
    let model = Model::from_preset(preset).map_err(|e| e.to_string())?;
    let settings = SimulationSettings::from_preset(preset);
    let control = Control {
        cancel: Some(cancel),
        progress: Some(progress),
    };
    let physics = Physics::from_model(&model);
    match simulate(&model.params, &settings, &control) {
        Ok(sim) => Ok(Some(Response::from_simulation(&sim, Some(physics)))),
        Err(e) if e.is_cancelled() => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

/// Longest transient and recording of one sweep point (keeps a sweep to seconds).
const SWEEP_TRANSIENT: i64 = 200;
const SWEEP_RECORDED: i64 = 128;

struct SweepJob {
    preset: Preset,
    key: String,
    from: f64,
    to: f64,
    steps: usize,
    direction: Direction,
}

fn compute_sweep(
    job: &SweepJob,
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<Option<SweepView>, String> {
    let mut preset = job.preset.clone();
    preset.solver.transient_periods = preset.solver.transient_periods.min(SWEEP_TRANSIENT);
    preset.solver.recorded_periods = preset.solver.recorded_periods.min(SWEEP_RECORDED);
    let spec = SweepSpec {
        key: job.key.clone(),
        from: job.from,
        to: job.to,
        steps: job.steps,
        direction: job.direction,
        parallel: true,
    };
    let control = Control {
        cancel: Some(cancel),
        progress: Some(progress),
    };
    match sweep(&preset, &spec, &control) {
        Ok(s) => Ok(Some(SweepView::from_sweep(
            &s,
            job.from,
            job.to,
            job.direction,
        ))),
        Err(e) if e.is_cancelled() => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

/// A progress callback that posts at most ~50 messages per job.
fn progress_poster(tx: Sender<Msg>, make: impl Fn(f64) -> Msg + Sync) -> impl Fn(f64) + Sync {
    let last = AtomicUsize::new(usize::MAX);
    let tx = std::sync::Mutex::new(tx);
    move |f: f64| {
        let step = (f.clamp(0.0, 1.0) * 50.0) as usize;
        if last.swap(step, Ordering::Relaxed) != step
            && let Ok(tx) = tx.lock()
        {
            let _ = tx.send(make(f));
        }
    }
}

fn spawn_sim_worker(tx: Sender<Msg>) -> Worker<Box<Preset>> {
    Worker::spawn("gearscope-sim", move |gen_, preset: Box<Preset>, cancel| {
        let start = Instant::now();
        let progress = progress_poster(tx.clone(), move |fraction| Msg::SimProgress {
            gen_,
            fraction,
        });
        let out = catch_unwind(AssertUnwindSafe(|| {
            compute_response(&preset, cancel, &progress)
        }))
        .unwrap_or_else(|p| Err(panic_text(p)));
        let result = match out {
            Ok(Some(r)) => Ok(Box::new(r)),
            Ok(None) => return, // cancelled: a newer job is on its way
            Err(e) => Err(e),
        };
        let _ = tx.send(Msg::SimDone {
            gen_,
            result,
            elapsed_ms: start.elapsed().as_millis(),
        });
    })
}

fn spawn_sweep_worker(tx: Sender<Msg>) -> Worker<SweepJob> {
    Worker::spawn("gearscope-sweep", move |gen_, job: SweepJob, cancel| {
        let start = Instant::now();
        let progress = progress_poster(tx.clone(), move |fraction| Msg::SweepProgress {
            gen_,
            fraction,
        });
        let out = catch_unwind(AssertUnwindSafe(|| compute_sweep(&job, cancel, &progress)))
            .unwrap_or_else(|p| Err(panic_text(p)));
        let result = match out {
            Ok(Some(r)) => Ok(Box::new(r)),
            Ok(None) => return,
            Err(e) => Err(e),
        };
        let _ = tx.send(Msg::SweepDone {
            gen_,
            result,
            elapsed_ms: start.elapsed().as_millis(),
        });
    })
}

fn spawn_input_thread(tx: Sender<Msg>) {
    let _ = std::thread::Builder::new()
        .name("gearscope-input".into())
        .spawn(move || {
            loop {
                let msg = match event::read() {
                    Ok(Event::Key(k)) if k.kind != KeyEventKind::Release => Msg::Key(k),
                    Ok(Event::Resize(..)) => Msg::Resize,
                    Ok(_) => continue,
                    Err(_) => break,
                };
                if tx.send(msg).is_err() {
                    break;
                }
            }
        });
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

fn event_loop(terminal: &mut ratatui::DefaultTerminal, preset: Preset) -> anyhow::Result<()> {
    let (tx, rx) = mpsc::channel::<Msg>();
    spawn_input_thread(tx.clone());
    let sim = spawn_sim_worker(tx.clone());
    let sweeper = spawn_sweep_worker(tx.clone());
    let mapper = map_worker::spawn(tx.clone());
    let mut timing = Timing::from_env();
    let mut app = App::new(preset);
    let mut effects = app.start();
    let mut key_at = Instant::now();
    loop {
        for effect in coalesce(std::mem::take(&mut effects)) {
            match effect {
                Effect::Simulate { gen_, preset } => {
                    if timing.file.is_some() {
                        timing.pending = Some((gen_, key_at));
                    }
                    sim.submit(gen_, preset);
                }
                Effect::Sweep {
                    gen_,
                    preset,
                    key,
                    from,
                    to,
                    steps,
                    direction,
                } => sweeper.submit(
                    gen_,
                    SweepJob {
                        preset: *preset,
                        key,
                        from,
                        to,
                        steps,
                        direction,
                    },
                ),
                Effect::CancelSweep => sweeper.cancel(),
                Effect::Map {
                    gen_,
                    preset,
                    spec,
                    rows,
                } => mapper.submit(
                    gen_,
                    map_worker::MapJob {
                        preset: *preset,
                        spec,
                        rows,
                    },
                ),
                Effect::CancelMap => mapper.cancel(),
                Effect::ListPresets => {
                    let _ = tx.send(Msg::PresetList(list_presets()));
                }
                Effect::Load(source) => {
                    let label = source.label();
                    let result = match &source {
                        PresetSource::Builtin(n) => Preset::builtin(n),
                        PresetSource::File(p) => Preset::from_file(p),
                    };
                    let result = result.map(|p| (p, label)).map_err(|e| e.to_string());
                    let _ = tx.send(Msg::Loaded(Box::new(result)));
                }
                Effect::Save { name, preset } => {
                    let result = match presets_dir() {
                        Some(dir) => {
                            let path = dir.join(format!("{name}.toml"));
                            preset.save(&path).map(|()| path).map_err(|e| e.to_string())
                        }
                        None => Err(
                            "no configuration directory on this system; set GEARSCOPE_CONFIG_DIR"
                                .into(),
                        ),
                    };
                    let _ = tx.send(Msg::Saved(result));
                }
            }
        }
        if app.quit {
            return Ok(());
        }
        if app.dirty {
            terminal.draw(|f| f.render_widget(&app, f.area()))?;
            app.dirty = false;
            timing.drawn(&app);
        }
        // Block until something happens, then take everything already queued.
        let msg = rx.recv().context("the event channel closed")?;
        if matches!(msg, Msg::Key(_)) {
            key_at = Instant::now();
        }
        effects.extend(app.update(msg));
        while let Ok(msg) = rx.try_recv() {
            if matches!(msg, Msg::Key(_)) {
                key_at = Instant::now();
            }
            effects.extend(app.update(msg));
            if app.quit {
                break;
            }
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
    }

    #[test]
    fn presets_dir_honours_the_override() {
        // Only this test touches the variable.
        unsafe { std::env::set_var("GEARSCOPE_CONFIG_DIR", "/tmp/gs-test-config") };
        assert_eq!(
            presets_dir().unwrap(),
            PathBuf::from("/tmp/gs-test-config/presets")
        );
        let list = list_presets();
        assert!(list.contains(&PresetSource::Builtin("default".into())));
        unsafe { std::env::remove_var("GEARSCOPE_CONFIG_DIR") };
    }

    #[test]
    fn the_default_preset_computes_a_response() {
        let cancel = AtomicBool::new(false);
        let r = compute_response(&Preset::default(), &cancel, &|_| {})
            .unwrap()
            .unwrap();
        assert!(!r.trace.is_empty() && !r.poincare.is_empty() && !r.spectrum.is_empty());
        cancel.store(true, Ordering::Relaxed);
        assert_eq!(
            compute_response(&Preset::default(), &cancel, &|_| {}),
            Ok(None)
        );
    }
}
