//! The shell: the explorer's model as plain data — the features' states plus
//! the preset, the focus, the view mode, dialogs and the status line — its
//! messages and its effects. [`App::update`] ([`update`]) routes each
//! message to the feature it belongs to; nothing here touches the terminal,
//! a thread or a file: side effects are returned as [`Effect`]s for the
//! runtime to perform.
//!
//! The shell's parts: [`update`] (messages, keys, actions, dialogs),
//! [`mouse`] (hit testing and clicks), [`screen`] (the layout and `impl
//! Widget for &App`), [`status`] (the status line).

pub mod explore;
pub mod mouse;
pub mod screen;
pub mod status;
pub mod update;

#[cfg(test)]
mod run_tests;
#[cfg(test)]
mod tests;

use std::path::PathBuf;

use crossterm::event::KeyEvent;
use gearscope::preset::{Preset, builtin_names};
use ratatui::symbols::Marker;

use super::basins::{BasinsJob, BasinsMsg, BasinsState};
use super::continuation::{ContJob, ContMsg, ContState};
use super::dense::{DenseJob, DenseMsg, DenseState};
use super::dialogs::Dialog;
use super::export::{ExportJob, ExportMsg, ExportState};
use super::job::Command;
use super::lesson::LessonState;
use super::map::curves::{CurvesJob, CurvesMsg};
use super::map::worker::MapJob;
use super::map::{MapMsg, MapViews};
use super::note::Note;
use super::presets::PresetEntry;
use super::simulation::{SimJob, SimMsg, SimState};
use super::sliders::{self, SliderDef};
use super::sweep::worker::SweepJob;
use super::sweep::{SweepMsg, SweepState};
use gearscope::catalog::Source;
use gearscope::lesson::LoadedStep;

/// Marker sets for the charts; the default (first) needs no Braille font.
pub const MARKERS: [(Marker, &str); 4] = [
    (Marker::HalfBlock, "half-block"),
    (Marker::Dot, "dot"),
    (Marker::Block, "block"),
    (Marker::Braille, "braille"),
];

/// Which main view is on the right.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Trace, Poincaré (or phase plane) and spectrum.
    Charts,
    /// The bifurcation diagram of the focused parameter.
    Bifurcation,
}

/// Everything the explorer shows.
#[derive(Debug, Clone, PartialEq)]
pub struct App {
    /// The preset being explored.
    pub preset: Preset,
    /// What `r` returns to (the preset as opened).
    pub reset_to: Preset,
    /// Where the preset came from: its name.
    pub origin: String,
    /// Where the preset came from, when known (a built-in or a file).
    pub source: Option<Source>,
    /// Index of the focused slider.
    pub focus: usize,
    /// Right-hand view.
    pub view: View,
    /// Show the phase plane instead of the bare Poincaré scatter.
    pub phase_plane: bool,
    /// Index into [`MARKERS`].
    pub marker: usize,
    /// Help overlay shown.
    pub help: bool,
    /// The help shows the glossary (scrolled by this many lines), not the keys.
    pub glossary: Option<u16>,
    /// The info panel (`i`) is shown.
    pub info: bool,
    /// The lesson being walked (`--lesson`), if any.
    pub lesson: Option<LessonState>,
    /// Start a continuation once the current point's result is in (a
    /// lesson step or preset that opens on the continuation view).
    pub pending_continue: bool,
    /// Modal dialog.
    pub dialog: Option<Dialog>,
    /// The live simulation (src/tui/simulation).
    pub sim: SimState,
    /// The bifurcation sweep (src/tui/sweep).
    pub sweep: SweepState,
    /// The map view (`M`, src/tui/map).
    pub map: MapViews,
    /// The basins view (`B`, src/tui/basins).
    pub basins: BasinsState,
    /// A drag in progress (src/tui/app/mouse.rs).
    pub mouse: mouse::MouseState,
    /// The continuation overlay of the bifurcation view (`c`, src/tui/continuation).
    pub cont: ContState,
    /// The dense Poincaré section of a chaotic point (src/tui/dense).
    pub dense: DenseState,
    /// The last export (`E`, src/tui/export).
    pub export: ExportState,
    /// The last status message.
    pub message: Option<Note>,
    /// Set when the user asked to quit.
    pub quit: bool,
    /// The signal that ended the explorer (SIGTERM, SIGINT, SIGHUP, SIGQUIT).
    pub signal: Option<i32>,
    /// Something changed since the last draw.
    pub dirty: bool,
}

/// Everything that can happen to the explorer.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// A key press (or repeat).
    Key(KeyEvent),
    /// The terminal was resized.
    Resize,
    /// A mouse event on a screen of `width` × `height` (src/tui/app/mouse.rs).
    Mouse {
        /// The event.
        event: crossterm::event::MouseEvent,
        /// Screen width when it happened.
        width: u16,
        /// Screen height when it happened.
        height: u16,
    },
    /// The process got this signal: restore the terminal and exit.
    Signal(i32),
    /// A stop signal (TSTP, TTIN, TTOU): the event loop has the runtime
    /// leave the terminal and stop; once continued, everything is redrawn.
    Suspend(i32),
    /// Progress or end of a simulation job.
    Sim(SimMsg),
    /// Progress or end of a sweep job.
    Sweep(SweepMsg),
    /// A row or the end of a map job.
    Map(MapMsg),
    /// Progress or the end of the map's curves.
    Curves(CurvesMsg),
    /// Progress or the end of a basins grid.
    Basins(BasinsMsg),
    /// Progress, a part or the end of a continuation job.
    Cont(ContMsg),
    /// A chunk or the end of a dense section.
    Dense(DenseMsg),
    /// The end of an export.
    Export(ExportMsg),
    /// The presets that can be opened (answer to [`Effect::ListPresets`]).
    PresetList(Vec<PresetEntry>),
    /// A preset was read (answer to [`Effect::Load`]).
    Loaded(Box<Result<(Preset, Source), String>>),
    /// A preset was written (answer to [`Effect::Save`]).
    Saved(Result<PathBuf, String>),
    /// A lesson step was read (answer to [`Effect::LoadStep`]).
    StepLoaded(Box<Result<LoadedStep, String>>),
}

/// What the runtime must do for the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Start or cancel a simulation (latest wins).
    Sim(Command<SimJob>),
    /// Start or cancel a bifurcation sweep (latest wins).
    Sweep(Command<SweepJob>),
    /// Start or cancel a map job (latest wins).
    Map(Command<MapJob>),
    /// Start or cancel the map's curves (latest wins).
    Curves(Command<CurvesJob>),
    /// Start or cancel a basins grid (latest wins).
    Basins(Command<BasinsJob>),
    /// Start or cancel a continuation (latest wins).
    Cont(Command<ContJob>),
    /// Start or cancel the filling of a dense section (latest wins).
    Dense(Command<DenseJob>),
    /// Start an export (latest wins).
    Export(Command<ExportJob>),
    /// List built-in and saved presets, answer with [`Msg::PresetList`].
    ListPresets,
    /// Read a preset, answer with [`Msg::Loaded`].
    Load(Source),
    /// Read step `number` of `lesson`, answer with [`Msg::StepLoaded`].
    LoadStep {
        /// The lesson.
        lesson: std::sync::Arc<gearscope::lesson::Lesson>,
        /// The step (from 1).
        number: usize,
    },
    /// Write `preset` as `<presets dir>/<name>.toml`, answer with [`Msg::Saved`].
    Save {
        /// Validated file stem.
        name: String,
        /// The preset to write.
        preset: Box<Preset>,
        /// Where the preset came from: its layout and comments are kept.
        template: Option<Source>,
    },
}

impl Effect {
    /// The kind of job a start or cancel is for (the event loop keeps only
    /// the newest of each kind).
    pub fn job_kind(&self) -> Option<u8> {
        match self {
            Effect::Sim(_) => Some(0),
            Effect::Sweep(_) => Some(1),
            Effect::Map(_) => Some(2),
            Effect::Cont(_) => Some(3),
            Effect::Dense(_) => Some(4),
            Effect::Export(_) => Some(5),
            Effect::Basins(_) => Some(6),
            Effect::Curves(_) => Some(7),
            Effect::ListPresets
            | Effect::Load(_)
            | Effect::LoadStep { .. }
            | Effect::Save { .. } => None,
        }
    }
}

impl App {
    /// A new explorer on `preset`, with nothing computed yet.
    pub fn new(preset: Preset) -> Self {
        let origin = if preset.name.is_empty() {
            "preset".to_string()
        } else {
            preset.name.clone()
        };
        let source = builtin_names()
            .contains(&preset.name.as_str())
            .then(|| Source::Builtin(preset.name.clone()));
        App {
            source,
            reset_to: preset.clone(),
            preset,
            origin,
            focus: 0,
            view: View::Charts,
            phase_plane: false,
            marker: 0,
            help: false,
            glossary: None,
            info: false,
            lesson: None,
            pending_continue: false,
            dialog: None,
            sim: SimState::default(),
            sweep: SweepState::default(),
            map: MapViews::default(),
            basins: BasinsState::default(),
            mouse: mouse::MouseState::default(),
            cont: ContState::default(),
            dense: DenseState::default(),
            export: ExportState::default(),
            message: None,
            quit: false,
            signal: None,
            dirty: true,
        }
    }

    /// The effects to perform at start-up: the first simulation with the
    /// preset's `[explore]` view, or the lesson's first step.
    pub fn start(&mut self) -> Vec<Effect> {
        if let Some(l) = &self.lesson {
            return vec![Effect::LoadStep {
                lesson: l.lesson.clone(),
                number: 1,
            }];
        }
        let explore = self.preset.explore.clone();
        let mut out = vec![self.resimulate()];
        out.extend(self.apply_explore(&explore));
        out
    }

    /// A new explorer walking `lesson` (its first step opens at start).
    pub fn with_lesson(lesson: gearscope::lesson::Lesson) -> Self {
        let mut app = App::new(Preset::default());
        app.lesson = Some(LessonState::new(lesson));
        app.info = true;
        app
    }

    /// The marker of the charts.
    pub fn marker(&self) -> Marker {
        MARKERS[self.marker % MARKERS.len()].0
    }

    /// The focused slider.
    pub fn focused(&self) -> &'static SliderDef {
        sliders::slider(self.focus)
    }

    /// The current value of slider `i`.
    pub fn value(&self, i: usize) -> f64 {
        sliders::value(&self.preset, i)
    }

    /// The continuation of the focused parameter and the current preset, if any.
    pub fn current_cont(&self) -> Option<&ContState> {
        self.cont
            .is_current(self.focused().key, &self.preset)
            .then_some(&self.cont)
    }

    /// Show `note` on the status line.
    pub(super) fn note(&mut self, note: Note) {
        self.message = Some(note);
    }

    /// Simulate the current preset (latest wins).
    fn resimulate(&mut self) -> Effect {
        Effect::Sim(super::simulation::resimulate(&mut self.sim, &self.preset))
    }
}
