//! The explorer's model (plain data), its messages and the one `update` that
//! changes it. Nothing here touches the terminal, a thread or a file: side
//! effects are returned as [`Effect`]s for the runtime (`mod.rs`) to perform.

use std::path::PathBuf;

use crossterm::event::{KeyCode, KeyEvent};
use gearscope::bifurcation::Direction;
use gearscope::preset::{KeyKind, Preset, Range, builtin_names, key_spec};
use ratatui::symbols::Marker;

use super::data::{Response, SweepView, fmt_num};
use super::dialog::{Dialog, Outcome};
use super::edit_dialog::EditDialog;
use super::keys::{self, Action};
use super::open_dialog::OpenDialog;
use super::save_dialog::SaveDialog;

/// How a slider steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// Add ± this much.
    Add(f64),
    /// Multiply / divide by this factor.
    Mul(f64),
}

/// One slider: a numeric preset key with its explore range and steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliderDef {
    /// Dotted preset key.
    pub key: &'static str,
    /// Short label.
    pub label: &'static str,
    /// The range drawn by the bar and swept by the bifurcation view (inside
    /// the schema range, which still bounds the value).
    pub explore: (f64, f64),
    /// Fine step (h/l, ←/→).
    pub fine: Step,
    /// Coarse step (H/L, Shift+←/→, PgUp/PgDn).
    pub coarse: Step,
    /// Drawn with a bar (the four main sliders).
    pub primary: bool,
}

/// The sliders, in screen order: the four main ones, then the secondary ones.
pub const SLIDERS: [SliderDef; 8] = [
    SliderDef {
        key: "operating.backlash_mm",
        label: "backlash b",
        explore: (0.0, 0.8),
        fine: Step::Add(0.01),
        coarse: Step::Add(0.1),
        primary: true,
    },
    SliderDef {
        key: "operating.error_amplitude",
        label: "error ampl. fe",
        explore: (0.0, 0.3),
        fine: Step::Add(0.005),
        coarse: Step::Add(0.05),
        primary: true,
    },
    SliderDef {
        key: "operating.speed_rpm",
        label: "speed n",
        explore: (100.0, 9000.0),
        fine: Step::Add(50.0),
        coarse: Step::Add(500.0),
        primary: true,
    },
    SliderDef {
        key: "operating.damping_ratio",
        label: "damping ζ",
        explore: (0.05, 0.2),
        fine: Step::Add(0.005),
        coarse: Step::Add(0.05),
        primary: true,
    },
    SliderDef {
        key: "operating.torque_nm",
        label: "torque T",
        explore: (0.005, 0.2),
        fine: Step::Add(0.005),
        coarse: Step::Add(0.05),
        primary: false,
    },
    SliderDef {
        key: "operating.characteristic_length_mm",
        label: "scale b_c",
        explore: (0.1, 1.0),
        fine: Step::Add(0.01),
        coarse: Step::Add(0.1),
        primary: false,
    },
    SliderDef {
        key: "inertia.driver_kg_m2",
        label: "inertia worm",
        explore: (1e-7, 1e-3),
        fine: Step::Mul(1.1),
        coarse: Step::Mul(2.0),
        primary: false,
    },
    SliderDef {
        key: "inertia.driven_kg_m2",
        label: "inertia gear",
        explore: (1e-6, 1e-2),
        fine: Step::Mul(1.1),
        coarse: Step::Mul(2.0),
        primary: false,
    },
];

impl SliderDef {
    /// The schema range of the key (the single source of truth for limits).
    pub fn range(&self) -> Range {
        match key_spec(self.key).map(|s| s.kind) {
            Some(KeyKind::Float(r)) | Some(KeyKind::Int(r)) => r,
            _ => Range {
                min: self.explore.0,
                max: self.explore.1,
                min_open: false,
                max_open: false,
            },
        }
    }

    /// The unit from the schema.
    pub fn unit(&self) -> &'static str {
        key_spec(self.key).map(|s| s.unit).unwrap_or("")
    }

    /// The one-line help from the schema.
    pub fn help(&self) -> &'static str {
        key_spec(self.key).map(|s| s.help).unwrap_or("")
    }
}

/// Marker sets for the charts; the default (first) needs no Braille font.
pub const MARKERS: [(Marker, &str); 4] = [
    (Marker::HalfBlock, "half-block"),
    (Marker::Dot, "dot"),
    (Marker::Block, "block"),
    (Marker::Braille, "braille"),
];

/// Sweep resolution of the bifurcation view.
pub const SWEEP_STEPS: usize = 60;

/// The next sweep direction of the `d` key: up → down → both → up.
pub fn next_direction(d: Direction) -> Direction {
    match d {
        Direction::Up => Direction::Down,
        Direction::Down => Direction::Both,
        Direction::Both => Direction::Up,
    }
}

/// The direction with its arrow, for titles and the status line.
pub fn direction_label(d: Direction) -> &'static str {
    match d {
        Direction::Up => "up ↑",
        Direction::Down => "down ↓",
        Direction::Both => "both ↕",
    }
}

/// Which main view is on the right.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Trace, Poincaré (or phase plane) and spectrum.
    Charts,
    /// The bifurcation diagram of the focused parameter.
    Bifurcation,
}

/// Where a preset in the open list comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PresetSource {
    /// A built-in preset.
    Builtin(String),
    /// A saved preset file.
    File(PathBuf),
}

impl PresetSource {
    /// The name shown in lists and the title.
    pub fn label(&self) -> String {
        match self {
            PresetSource::Builtin(n) => n.clone(),
            PresetSource::File(p) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| p.display().to_string()),
        }
    }
}

/// Severity of the status message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// Neutral information.
    Info,
    /// Something was refused or failed.
    Error,
}

/// The background simulation of the current operating point.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimState {
    /// Generation of the newest job submitted.
    pub gen_: u64,
    /// A job newer than the shown result is running.
    pub running: bool,
    /// Progress of the running job in [0, 1].
    pub progress: f64,
    /// The newest result (of generation `result_gen`).
    pub result: Option<Response>,
    /// Generation of `result`.
    pub result_gen: u64,
    /// The newest job's error, if it failed.
    pub error: Option<String>,
    /// Wall time of the newest finished job.
    pub elapsed_ms: Option<u128>,
}

/// The background bifurcation sweep.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepState {
    /// Generation of the newest sweep submitted.
    pub gen_: u64,
    /// A sweep is running.
    pub running: bool,
    /// Progress in [0, 1].
    pub progress: f64,
    /// Key, base preset and direction of the running or shown sweep.
    pub basis: Option<(String, Preset, Direction)>,
    /// The newest finished sweep.
    pub result: Option<SweepView>,
    /// Why the newest sweep failed.
    pub error: Option<String>,
    /// Wall time of the newest finished sweep.
    pub elapsed_ms: Option<u128>,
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
    pub source: Option<PresetSource>,
    /// Index of the focused slider.
    pub focus: usize,
    /// Right-hand view.
    pub view: View,
    /// Show the phase plane instead of the bare Poincaré scatter.
    pub phase_plane: bool,
    /// Index into [`MARKERS`].
    pub marker: usize,
    /// Direction(s) of the bifurcation sweep (`d`).
    pub sweep_dir: Direction,
    /// Help overlay shown.
    pub help: bool,
    /// Modal dialog.
    pub dialog: Option<Dialog>,
    /// Simulation job state.
    pub sim: SimState,
    /// Sweep job state.
    pub sweep: SweepState,
    /// The map view (`M`, src/tui/map.rs).
    pub map: super::map::MapViews,
    /// A drag in progress (src/tui/mouse.rs).
    pub mouse: super::mouse::MouseState,
    /// The continuation overlay of the bifurcation view (`c`, src/tui/continuation.rs).
    pub cont: super::continuation::ContState,
    /// The last status message.
    pub message: Option<(String, Level)>,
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
    /// A mouse event on a screen of `width` × `height` (src/tui/mouse.rs).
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
    /// Progress of simulation job `gen_`.
    SimProgress {
        /// Job generation.
        gen_: u64,
        /// Fraction done.
        fraction: f64,
    },
    /// Simulation job `gen_` finished.
    SimDone {
        /// Job generation.
        gen_: u64,
        /// The response, or the error message.
        result: Result<Box<Response>, String>,
        /// Wall time of the job.
        elapsed_ms: u128,
    },
    /// Progress of sweep job `gen_`.
    SweepProgress {
        /// Job generation.
        gen_: u64,
        /// Fraction done.
        fraction: f64,
    },
    /// Sweep job `gen_` finished.
    SweepDone {
        /// Job generation.
        gen_: u64,
        /// The sweep, or the error message.
        result: Result<Box<SweepView>, String>,
        /// Wall time of the job.
        elapsed_ms: u128,
    },
    /// The presets that can be opened (answer to [`Effect::ListPresets`]).
    PresetList(Vec<PresetSource>),
    /// A preset was read (answer to [`Effect::Load`]).
    Loaded(Box<Result<(Preset, PresetSource), String>>),
    /// A preset was written (answer to [`Effect::Save`]).
    Saved(Result<PathBuf, String>),
    /// Progress or end of a map job (src/tui/map.rs).
    Map(super::map::MapMsg),
    /// Progress, a part or the end of a continuation job (src/tui/continuation.rs).
    Cont(super::continuation::ContMsg),
}

/// What the runtime must do for the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Simulate `preset` as job `gen_` (latest wins).
    Simulate {
        /// Job generation.
        gen_: u64,
        /// The preset to simulate.
        preset: Box<Preset>,
    },
    /// Sweep `key` of `preset` from `from` to `to` as job `gen_` (latest wins).
    Sweep {
        /// Job generation.
        gen_: u64,
        /// The base preset.
        preset: Box<Preset>,
        /// Dotted key swept.
        key: String,
        /// Start value.
        from: f64,
        /// End value.
        to: f64,
        /// Number of steps.
        steps: usize,
        /// Up, down or both (hysteresis).
        direction: Direction,
    },
    /// Cancel the running sweep.
    CancelSweep,
    /// Compute the rows `rows` of map `spec` of `preset` as job `gen_` (latest wins).
    Map {
        /// Job generation.
        gen_: u64,
        /// The base preset.
        preset: Box<Preset>,
        /// Axes.
        spec: gearscope::regime_map::MapSpec,
        /// Rows in the order to compute.
        rows: Vec<usize>,
    },
    /// Cancel the running map job.
    CancelMap,
    /// Continue the current orbit as job `gen_` (latest wins).
    Continue {
        /// Job generation.
        gen_: u64,
        /// What to continue.
        job: Box<super::continuation::ContJob>,
    },
    /// Cancel the running continuation.
    CancelContinue,
    /// List built-in and saved presets, answer with [`Msg::PresetList`].
    ListPresets,
    /// Read a preset, answer with [`Msg::Loaded`].
    Load(PresetSource),
    /// Write `preset` as `<presets dir>/<name>.toml`, answer with [`Msg::Saved`].
    Save {
        /// Validated file stem.
        name: String,
        /// The preset to write.
        preset: Box<Preset>,
        /// Where the preset came from: its layout and comments are kept.
        template: Option<PresetSource>,
    },
}

/// A float as the preset wants it: at most 10 significant digits, no noise.
fn clean(v: f64) -> f64 {
    format!("{v:.9e}").parse().unwrap_or(v)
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
            .then(|| PresetSource::Builtin(preset.name.clone()));
        App {
            source,
            reset_to: preset.clone(),
            preset,
            origin,
            focus: 0,
            view: View::Charts,
            phase_plane: false,
            marker: 0,
            sweep_dir: Direction::Up,
            help: false,
            dialog: None,
            sim: SimState::default(),
            sweep: SweepState::default(),
            map: Default::default(),
            mouse: Default::default(),
            cont: Default::default(),
            message: None,
            quit: false,
            signal: None,
            dirty: true,
        }
    }

    /// The effects to perform at start-up (the first simulation).
    pub fn start(&mut self) -> Vec<Effect> {
        vec![self.resimulate()]
    }

    /// The marker of the charts.
    pub fn marker(&self) -> Marker {
        MARKERS[self.marker % MARKERS.len()].0
    }

    /// The focused slider.
    pub fn focused(&self) -> &'static SliderDef {
        &SLIDERS[self.focus.min(SLIDERS.len() - 1)]
    }

    /// The current value of slider `i`.
    pub fn value(&self, i: usize) -> f64 {
        self.preset.get_f64(SLIDERS[i].key).unwrap_or(f64::NAN)
    }

    // Messages quote file names and values: no control character reaches
    // the terminal raw.
    pub(super) fn info(&mut self, text: impl Into<String>) {
        self.message = Some((gearscope::numfmt::clean(&text.into()), Level::Info));
    }

    pub(super) fn error(&mut self, text: impl Into<String>) {
        self.message = Some((gearscope::numfmt::clean(&text.into()), Level::Error));
    }

    fn resimulate(&mut self) -> Effect {
        self.sim.gen_ += 1;
        self.sim.running = true;
        self.sim.progress = 0.0;
        Effect::Simulate {
            gen_: self.sim.gen_,
            preset: Box::new(self.preset.clone()),
        }
    }

    /// Whether the shown (or running) sweep still fits the current preset.
    fn sweep_is_current(&self) -> bool {
        let key = self.focused().key;
        match &self.sweep.basis {
            Some((k, base, dir)) if k == key && *dir == self.sweep_dir => {
                same_except(base, &self.preset, key)
            }
            _ => false,
        }
    }

    fn start_sweep(&mut self) -> Effect {
        let def = *self.focused();
        self.sweep.gen_ += 1;
        self.sweep.running = true;
        self.sweep.progress = 0.0;
        self.sweep.error = None;
        self.sweep.basis = Some((def.key.to_string(), self.preset.clone(), self.sweep_dir));
        let r = def.range();
        let lo = def.explore.0.max(r.min);
        let hi = def.explore.1.min(r.max);
        Effect::Sweep {
            gen_: self.sweep.gen_,
            preset: Box::new(self.preset.clone()),
            key: def.key.to_string(),
            from: lo,
            to: hi,
            steps: SWEEP_STEPS,
            direction: self.sweep_dir,
        }
    }

    /// After the preset or the focus changed: what to recompute.
    pub(super) fn after_change(&mut self, preset_changed: bool) -> Vec<Effect> {
        let mut out = Vec::new();
        if preset_changed {
            out.push(self.resimulate());
        }
        if self.view == View::Bifurcation && !self.sweep_is_current() {
            out.push(self.start_sweep());
        }
        out.extend(super::continuation::after_change(self));
        out
    }

    /// Set slider `i` to `v` (clamped to the schema range).
    pub(super) fn set_slider(&mut self, i: usize, v: f64) -> Vec<Effect> {
        let def = SLIDERS[i];
        let r = def.range();
        let old = self.value(i);
        let mut v = clean(v);
        if v <= r.min {
            v = r.min;
            if r.min_open {
                self.info(format!(
                    "{} is at its minimum (> {} {})",
                    def.label,
                    r.min,
                    def.unit()
                ));
                return Vec::new();
            }
            self.info(format!(
                "{} is at its minimum {} {}",
                def.label,
                r.min,
                def.unit()
            ));
        } else if v >= r.max {
            v = r.max;
            if r.max_open {
                self.info(format!(
                    "{} is at its maximum (< {} {})",
                    def.label,
                    r.max,
                    def.unit()
                ));
                return Vec::new();
            }
            self.info(format!(
                "{} is at its maximum {} {}",
                def.label,
                r.max,
                def.unit()
            ));
        } else {
            self.message = None;
        }
        if v == old {
            return Vec::new();
        }
        match self.preset.set(def.key, &format!("{v}")) {
            Ok(()) => self.after_change(true),
            Err(e) => {
                self.error(e.to_string());
                Vec::new()
            }
        }
    }

    pub(super) fn step(&mut self, coarse: bool, up: bool) -> Vec<Effect> {
        let def = *self.focused();
        let v = self.value(self.focus);
        let step = if coarse { def.coarse } else { def.fine };
        let next = match step {
            Step::Add(d) => {
                // Snap to the step grid so that repeated steps stay round.
                let k = (v / d).round();
                let on_grid = ((v / d) - k).abs() < 1e-6;
                let base = if on_grid {
                    k
                } else if up {
                    (v / d).floor()
                } else {
                    (v / d).ceil()
                };
                (base + if up { 1.0 } else { -1.0 }) * d
            }
            Step::Mul(f) => {
                if v <= 0.0 {
                    if up { def.explore.0 } else { 0.0 }
                } else if up {
                    v * f
                } else {
                    v / f
                }
            }
        };
        self.set_slider(self.focus, next)
    }

    fn load(&mut self, preset: Preset, source: PresetSource) -> Vec<Effect> {
        self.reset_to = preset.clone();
        self.preset = preset;
        self.origin = source.label();
        self.source = Some(source);
        self.info(format!("opened {}", self.origin));
        self.after_change(true)
    }

    /// Apply one message; returns the effects for the runtime.
    pub fn update(&mut self, msg: Msg) -> Vec<Effect> {
        match msg {
            Msg::Key(key) => {
                self.dirty = true;
                self.key(key)
            }
            Msg::Resize => {
                self.dirty = true;
                Vec::new()
            }
            Msg::Mouse {
                event,
                width,
                height,
            } => super::mouse::update(self, event, ratatui::layout::Rect::new(0, 0, width, height)),
            Msg::Signal(signo) => {
                self.quit = true;
                self.signal = Some(signo);
                Vec::new()
            }
            Msg::SimProgress { gen_, fraction } => {
                if gen_ == self.sim.gen_ && self.sim.running {
                    self.sim.progress = fraction;
                    self.dirty = true;
                }
                Vec::new()
            }
            Msg::SimDone {
                gen_,
                result,
                elapsed_ms,
            } => self.sim_done(gen_, result, elapsed_ms),
            Msg::SweepProgress { gen_, fraction } => {
                if gen_ == self.sweep.gen_ && self.sweep.running {
                    self.sweep.progress = fraction;
                    self.dirty = true;
                }
                Vec::new()
            }
            Msg::SweepDone {
                gen_,
                result,
                elapsed_ms,
            } => self.sweep_done(gen_, result, elapsed_ms),
            Msg::Map(m) => super::map::update(self, m),
            Msg::Cont(m) => super::continuation::update(self, m),
            Msg::PresetList(entries) => self.preset_list(entries),
            Msg::Loaded(result) => self.loaded(*result),
            Msg::Saved(result) => self.saved(result),
        }
    }

    fn sim_done(
        &mut self,
        gen_: u64,
        result: Result<Box<Response>, String>,
        elapsed_ms: u128,
    ) -> Vec<Effect> {
        if gen_ != self.sim.gen_ {
            return Vec::new(); // stale: a newer job was submitted
        }
        self.sim.running = false;
        self.sim.elapsed_ms = Some(elapsed_ms);
        match result {
            Ok(r) => {
                self.sim.result = Some(*r);
                self.sim.result_gen = gen_;
                self.sim.error = None;
            }
            Err(e) => self.sim.error = Some(e),
        }
        self.dirty = true;
        Vec::new()
    }

    fn sweep_done(
        &mut self,
        gen_: u64,
        result: Result<Box<SweepView>, String>,
        elapsed_ms: u128,
    ) -> Vec<Effect> {
        if gen_ != self.sweep.gen_ {
            return Vec::new();
        }
        self.sweep.running = false;
        self.sweep.elapsed_ms = Some(elapsed_ms);
        match result {
            Ok(s) => {
                self.sweep.result = Some(*s);
                self.sweep.error = None;
            }
            Err(e) => self.sweep.error = Some(e),
        }
        self.dirty = true;
        Vec::new()
    }

    fn loaded(&mut self, result: Result<(Preset, PresetSource), String>) -> Vec<Effect> {
        self.dirty = true;
        match result {
            Ok((preset, source)) => {
                self.dialog = None;
                self.load(preset, source)
            }
            Err(e) => {
                if let Some(Dialog::Open(d)) = &mut self.dialog {
                    d.refuse(e.clone());
                }
                self.error(e);
                Vec::new()
            }
        }
    }

    fn saved(&mut self, result: Result<PathBuf, String>) -> Vec<Effect> {
        self.dirty = true;
        match result {
            Ok(path) => {
                self.reset_to = self.preset.clone();
                self.origin = PresetSource::File(path.clone()).label();
                self.source = Some(PresetSource::File(path.clone()));
                self.info(format!("saved {}", path.display()));
            }
            Err(e) => self.error(format!("save failed: {e}")),
        }
        Vec::new()
    }

    /// Back from the bifurcation view to the charts, cancelling a running sweep.
    fn close_bifurcation(&mut self) -> Vec<Effect> {
        self.view = View::Charts;
        let mut out = super::continuation::cancel(self);
        if self.sweep.running {
            self.sweep.running = false;
            self.sweep.gen_ += 1; // drop its result
            self.sweep.basis = None;
            out.insert(0, Effect::CancelSweep);
        }
        out
    }

    fn key(&mut self, key: KeyEvent) -> Vec<Effect> {
        if keys::is_force_quit(&key) {
            self.quit = true;
            return Vec::new();
        }
        if self.help {
            // Any key closes the help; q still quits.
            self.help = false;
            if key.code == KeyCode::Char('q') {
                self.quit = true;
            }
            return Vec::new();
        }
        if let Some(dialog) = self.dialog.take() {
            return self.dialog_key(dialog, key);
        }
        if self.map.open.is_some() {
            return super::map::key(self, key);
        }
        match keys::action_for(&key) {
            Some(action) => self.act(action),
            None => {
                self.dirty = false;
                Vec::new()
            }
        }
    }

    /// Perform one action of the key table.
    fn act(&mut self, action: Action) -> Vec<Effect> {
        let n = SLIDERS.len();
        match action {
            Action::Back if self.cont.running => super::continuation::cancel(self),
            Action::Back if self.view == View::Bifurcation => self.close_bifurcation(),
            Action::Back | Action::Quit | Action::ForceQuit => {
                self.quit = true;
                Vec::new()
            }
            Action::Map => super::map::open(self),
            Action::FocusPrev => {
                self.focus = (self.focus + n - 1) % n;
                self.after_change(false)
            }
            Action::FocusNext => {
                self.focus = (self.focus + 1) % n;
                self.after_change(false)
            }
            Action::Fine(up) => self.step(false, up),
            Action::Coarse(up) => self.step(true, up),
            Action::Edit => {
                let v = self.value(self.focus);
                self.dialog = Some(Dialog::Edit(EditDialog::new(self.focus, v)));
                Vec::new()
            }
            Action::Bifurcation => self.toggle_bifurcation(),
            Action::Direction => self.cycle_direction(),
            Action::Continue => super::continuation::toggle(self),
            Action::Save => {
                self.dialog = Some(Dialog::Save(SaveDialog::new(self.save_name())));
                Vec::new()
            }
            Action::Open => {
                // Open at once: keys typed before the list arrives go to it.
                self.dialog = Some(Dialog::Open(OpenDialog::loading()));
                vec![Effect::ListPresets]
            }
            Action::Reset => self.reset(),
            Action::NextPreset => self.next_builtin(true),
            Action::PrevPreset => self.next_builtin(false),
            Action::Markers => {
                self.marker = (self.marker + 1) % MARKERS.len();
                self.info(format!("markers: {}", MARKERS[self.marker].1));
                Vec::new()
            }
            Action::PhasePlane => {
                self.phase_plane = !self.phase_plane;
                Vec::new()
            }
            Action::Help => {
                self.help = true;
                Vec::new()
            }
        }
    }

    pub(super) fn toggle_bifurcation(&mut self) -> Vec<Effect> {
        match self.view {
            View::Charts => {
                self.view = View::Bifurcation;
                if self.sweep_is_current() {
                    Vec::new()
                } else {
                    vec![self.start_sweep()]
                }
            }
            View::Bifurcation => self.close_bifurcation(),
        }
    }

    fn cycle_direction(&mut self) -> Vec<Effect> {
        self.sweep_dir = next_direction(self.sweep_dir);
        let what = direction_label(self.sweep_dir);
        match self.view {
            View::Bifurcation => {
                self.info(format!("sweep direction: {what}"));
                self.after_change(false)
            }
            View::Charts => {
                self.info(format!(
                    "sweep direction: {what} (b opens the bifurcation view)"
                ));
                Vec::new()
            }
        }
    }

    /// The name the save dialog proposes: a built-in's name gets "-mine".
    fn save_name(&self) -> String {
        let name = &self.preset.name;
        if name.is_empty() {
            "preset-mine".into()
        } else if builtin_names().contains(&name.as_str()) {
            format!("{name}-mine")
        } else {
            name.clone()
        }
    }

    fn reset(&mut self) -> Vec<Effect> {
        if self.preset == self.reset_to {
            self.info("already at the preset's values");
            return Vec::new();
        }
        self.preset = self.reset_to.clone();
        self.info(format!("reset to {}", self.origin));
        self.after_change(true)
    }

    fn next_builtin(&mut self, forward: bool) -> Vec<Effect> {
        let names = builtin_names();
        let here = names.iter().position(|n| *n == self.origin);
        let next = match (here, forward) {
            (Some(i), true) => (i + 1) % names.len(),
            (Some(i), false) => (i + names.len() - 1) % names.len(),
            (None, true) => 0,
            (None, false) => names.len() - 1,
        };
        self.load_builtin(names[next])
    }

    fn load_builtin(&mut self, name: &str) -> Vec<Effect> {
        match Preset::builtin(name) {
            Ok(p) => self.load(p, PresetSource::Builtin(name.to_string())),
            Err(e) => {
                self.error(e.to_string());
                Vec::new()
            }
        }
    }

    /// A key for the open dialog: each dialog decides, the app acts on the
    /// outcome.
    fn dialog_key(&mut self, dialog: Dialog, key: KeyEvent) -> Vec<Effect> {
        match dialog {
            Dialog::Edit(mut d) => match d.key(&key) {
                Outcome::Submit(v) => self.submit_value(d, v),
                Outcome::Cancel => Vec::new(),
                Outcome::Stay => {
                    self.dialog = Some(Dialog::Edit(d));
                    Vec::new()
                }
                Outcome::Refused(e) => {
                    self.error(e);
                    self.dialog = Some(Dialog::Edit(d));
                    Vec::new()
                }
            },
            Dialog::Save(mut d) => match d.key(&key) {
                Outcome::Submit(name) => {
                    let mut preset = self.preset.clone();
                    preset.name = name.clone();
                    self.preset.name = name.clone();
                    vec![Effect::Save {
                        name,
                        preset: Box::new(preset),
                        template: self.source.clone(),
                    }]
                }
                Outcome::Cancel => Vec::new(),
                Outcome::Stay | Outcome::Refused(_) => {
                    self.dialog = Some(Dialog::Save(d));
                    Vec::new()
                }
            },
            Dialog::Open(mut d) => {
                let outcome = d.key(&key);
                self.open_outcome(d, outcome)
            }
        }
    }

    /// Set the typed value; a refusal (the schema's range) keeps the dialog.
    fn submit_value(&mut self, mut d: EditDialog, v: f64) -> Vec<Effect> {
        let def = SLIDERS[d.index];
        match self.preset.set_f64(def.key, v) {
            Ok(()) => {
                self.focus = d.index;
                self.info(format!("{} = {} {}", def.label, fmt_num(v), def.unit()));
                self.after_change(true)
            }
            Err(e) => {
                let e = e.to_string();
                self.error(e.clone());
                d.refuse(e);
                self.dialog = Some(Dialog::Edit(d));
                Vec::new()
            }
        }
    }

    /// Act on what the open dialog made of a key (or of its pending keys).
    fn open_outcome(&mut self, d: OpenDialog, outcome: Outcome<PresetSource>) -> Vec<Effect> {
        match outcome {
            Outcome::Submit(PresetSource::Builtin(name)) => self.load_builtin(&name),
            Outcome::Submit(source) => {
                // Keep the list open until the file is read: on error the
                // user can pick another one.
                self.dialog = Some(Dialog::Open(d));
                vec![Effect::Load(source)]
            }
            Outcome::Cancel => Vec::new(),
            Outcome::Stay | Outcome::Refused(_) => {
                self.dialog = Some(Dialog::Open(d));
                Vec::new()
            }
        }
    }

    /// The list of presets arrived: give it to the open dialog, which applies
    /// the keys typed meanwhile; keys typed after its Enter go to the screen.
    fn preset_list(&mut self, entries: Vec<PresetSource>) -> Vec<Effect> {
        let Some(Dialog::Open(mut d)) = self.dialog.take() else {
            return Vec::new(); // closed before the list came
        };
        let (outcome, rest) = d.listed(entries, &self.origin);
        let mut effects = self.open_outcome(d, outcome);
        for k in rest {
            effects.extend(self.key(k));
        }
        self.dirty = true;
        effects
    }
}

/// Whether two presets are equal apart from the dotted `key`.
pub fn same_except(a: &Preset, b: &Preset, key: &str) -> bool {
    let strip = |p: &Preset| {
        let mut v = p.to_value();
        let parts: Vec<&str> = key.split('.').collect();
        let mut t = v.as_table_mut();
        for part in &parts[..parts.len() - 1] {
            t = t
                .and_then(|t| t.get_mut(*part))
                .and_then(|v| v.as_table_mut());
        }
        if let Some(t) = t {
            t.remove(parts[parts.len() - 1]);
        }
        v
    };
    strip(a) == strip(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::data::tests::fixed_response;
    use crate::tui::dialog::edit_buffer;
    use crate::tui::edit_dialog::parse_number;
    use crate::tui::save_dialog::validate_name;
    use crossterm::event::KeyModifiers;

    /// Until the explorer reads the core's slider table
    /// (`gearscope::preset::sliders()`), its own table must equal it.
    #[test]
    fn the_slider_table_is_the_registrys() {
        use gearscope::preset::{Step as CoreStep, sliders};
        let step = |s: CoreStep| match s {
            CoreStep::Add(d) => Step::Add(d),
            CoreStep::Mul(f) => Step::Mul(f),
        };
        let core: Vec<SliderDef> = sliders()
            .iter()
            .map(|s| SliderDef {
                key: s.key,
                label: s.label,
                explore: s.explore,
                fine: step(s.fine),
                coarse: step(s.coarse),
                primary: s.primary,
            })
            .collect();
        assert_eq!(core, SLIDERS.to_vec());
    }

    fn press(code: KeyCode) -> Msg {
        Msg::Key(KeyEvent::new(code, KeyModifiers::NONE))
    }

    fn shift(code: KeyCode) -> Msg {
        Msg::Key(KeyEvent::new(code, KeyModifiers::SHIFT))
    }

    fn sim_gen(effects: &[Effect]) -> Option<u64> {
        effects.iter().find_map(|e| match e {
            Effect::Simulate { gen_, .. } => Some(*gen_),
            _ => None,
        })
    }

    #[test]
    fn start_submits_the_first_job() {
        let mut app = App::new(Preset::default());
        assert_eq!(sim_gen(&app.start()), Some(1));
        assert!(app.sim.running);
    }

    #[test]
    fn slider_move_changes_preset_and_emits_a_job() {
        let mut app = App::new(Preset::default());
        app.start();
        let b0 = app.preset.operating.backlash_mm;
        let fx = app.update(press(KeyCode::Right));
        assert!((app.preset.operating.backlash_mm - (b0 + 0.01)).abs() < 1e-12);
        assert_eq!(sim_gen(&fx), Some(2));
        let fx = app.update(shift(KeyCode::Left));
        // a coarse step from off its grid snaps to the grid: 0.51 → 0.5
        assert_eq!(app.preset.operating.backlash_mm, 0.5);
        assert_eq!(sim_gen(&fx), Some(3));
        // h/j/k/l do the same as the arrows.
        app.update(press(KeyCode::Char('j')));
        assert_eq!(app.focus, 1);
        let fe = app.preset.operating.error_amplitude;
        app.update(press(KeyCode::Char('l')));
        assert!((app.preset.operating.error_amplitude - (fe + 0.005)).abs() < 1e-12);
        app.update(press(KeyCode::Char('k')));
        assert_eq!(app.focus, 0);
        // The emitted job carries the new preset.
        let fx = app.update(press(KeyCode::Char('L')));
        match &fx[0] {
            Effect::Simulate { preset, .. } => assert_eq!(**preset, app.preset),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn steps_stay_on_a_round_grid() {
        let mut app = App::new(Preset::default());
        app.focus = 1; // error amplitude, fine step 0.005
        for _ in 0..7 {
            app.update(press(KeyCode::Right));
        }
        assert_eq!(app.preset.operating.error_amplitude, 0.075);
    }

    #[test]
    fn ranges_clamp_at_the_schema_limits() {
        let mut app = App::new(Preset::default());
        app.start();
        // backlash: closed range [0, 10]
        for _ in 0..20 {
            app.update(shift(KeyCode::Left));
        }
        assert_eq!(app.preset.operating.backlash_mm, 0.0);
        let before = app.sim.gen_;
        let fx = app.update(press(KeyCode::Left));
        assert!(fx.is_empty(), "no job when nothing changes");
        assert_eq!(app.sim.gen_, before);
        assert!(app.message.as_ref().unwrap().0.contains("minimum"));
        // speed: (0, 100000] is open at 0, so it stops before reaching 0
        app.focus = 2;
        for _ in 0..10 {
            app.update(press(KeyCode::PageDown));
        }
        assert!(app.preset.operating.speed_rpm > 0.0);
        app.preset.validate().unwrap();
    }

    #[test]
    fn typed_value_is_validated_with_a_visible_error() {
        let mut app = App::new(Preset::default());
        app.start();
        app.focus = 3; // damping ratio in [0, 2]
        app.update(press(KeyCode::Enter));
        assert!(matches!(
            app.dialog,
            Some(Dialog::Edit(EditDialog { index: 3, .. }))
        ));
        for _ in 0..10 {
            app.update(press(KeyCode::Backspace));
        }
        for c in "5".chars() {
            app.update(press(KeyCode::Char(c)));
        }
        let fx = app.update(press(KeyCode::Enter));
        assert!(fx.is_empty());
        match &app.dialog {
            Some(Dialog::Edit(EditDialog { error: Some(e), .. })) => {
                assert!(e.contains("[0, 2]"), "{e}")
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(app.message.as_ref().unwrap().1, Level::Error);
        assert_eq!(app.preset.operating.damping_ratio, 0.1, "unchanged");
        // not a number
        app.update(press(KeyCode::Backspace));
        app.update(press(KeyCode::Char('x')));
        app.update(press(KeyCode::Enter));
        assert!(
            matches!(&app.dialog, Some(Dialog::Edit(EditDialog { error: Some(e), .. })) if e.contains("not a number"))
        );
        // a good value closes the dialog and emits a job
        app.update(press(KeyCode::Backspace));
        for c in "0.15".chars() {
            app.update(press(KeyCode::Char(c)));
        }
        let fx = app.update(press(KeyCode::Enter));
        assert!(app.dialog.is_none());
        assert_eq!(app.preset.operating.damping_ratio, 0.15);
        assert!(sim_gen(&fx).is_some());
    }

    #[test]
    fn stale_results_are_ignored() {
        let mut app = App::new(Preset::default());
        app.start(); // gen 1
        app.update(press(KeyCode::Right)); // gen 2
        app.dirty = false;
        let stale = app.update(Msg::SimDone {
            gen_: 1,
            result: Ok(Box::new(fixed_response())),
            elapsed_ms: 5,
        });
        assert!(stale.is_empty());
        assert!(app.sim.result.is_none() && app.sim.running && !app.dirty);
        app.update(Msg::SimProgress {
            gen_: 1,
            fraction: 0.5,
        });
        assert!(!app.dirty && app.sim.progress == 0.0);
        app.update(Msg::SimDone {
            gen_: 2,
            result: Ok(Box::new(fixed_response())),
            elapsed_ms: 7,
        });
        assert!(app.sim.result.is_some() && !app.sim.running && app.dirty);
        assert_eq!(app.sim.elapsed_ms, Some(7));
        // an error keeps the last result and shows the error
        app.update(press(KeyCode::Right)); // gen 3
        app.update(Msg::SimDone {
            gen_: 3,
            result: Err("boom".into()),
            elapsed_ms: 1,
        });
        assert!(app.sim.result.is_some());
        assert_eq!(app.sim.error.as_deref(), Some("boom"));
    }

    #[test]
    fn bifurcation_sweeps_the_focused_parameter() {
        let mut app = App::new(Preset::default());
        app.start();
        app.focus = 1;
        let fx = app.update(press(KeyCode::Char('b')));
        match &fx[..] {
            [
                Effect::Sweep {
                    key,
                    from,
                    to,
                    steps,
                    gen_,
                    ..
                },
            ] => {
                assert_eq!(key, "operating.error_amplitude");
                assert_eq!((*from, *to, *steps, *gen_), (0.0, 0.3, SWEEP_STEPS, 1));
            }
            other => panic!("{other:?}"),
        }
        // moving the swept parameter only moves the marker: no new sweep
        let fx = app.update(press(KeyCode::Right));
        assert!(fx.iter().all(|e| !matches!(e, Effect::Sweep { .. })));
        // changing focus to another parameter sweeps that one
        let fx = app.update(press(KeyCode::Down));
        assert!(matches!(&fx[..], [Effect::Sweep { key, .. }] if key == "operating.speed_rpm"));
        // progress and the result of an old sweep are ignored
        app.dirty = false;
        app.update(Msg::SweepProgress {
            gen_: 1,
            fraction: 0.5,
        });
        assert!(!app.dirty);
        app.update(Msg::SweepProgress {
            gen_: 2,
            fraction: 0.5,
        });
        assert_eq!(app.sweep.progress, 0.5);
        // leaving the view cancels a running sweep
        let fx = app.update(press(KeyCode::Char('b')));
        assert_eq!(fx, vec![Effect::CancelSweep]);
        assert_eq!(app.view, View::Charts);
    }

    fn sweep_dir_of(effects: &[Effect]) -> Option<Direction> {
        effects.iter().find_map(|e| match e {
            Effect::Sweep { direction, .. } => Some(*direction),
            _ => None,
        })
    }

    #[test]
    fn d_cycles_the_sweep_direction_and_resweeps() {
        let mut app = App::new(Preset::default());
        app.start();
        // In the charts view `d` only chooses (no sweep runs there).
        let fx = app.update(press(KeyCode::Char('d')));
        assert!(fx.is_empty());
        assert_eq!(app.sweep_dir, Direction::Down);
        assert!(app.message.as_ref().unwrap().0.contains("down"));
        // Opening the view sweeps in the chosen direction.
        let fx = app.update(press(KeyCode::Char('b')));
        assert_eq!(sweep_dir_of(&fx), Some(Direction::Down));
        app.update(Msg::SweepDone {
            gen_: app.sweep.gen_,
            result: Ok(Box::new(crate::tui::data::tests::fixed_sweep())),
            elapsed_ms: 3,
        });
        // down → both → up, each a new sweep (and a new generation).
        let g = app.sweep.gen_;
        let fx = app.update(press(KeyCode::Char('d')));
        assert_eq!(sweep_dir_of(&fx), Some(Direction::Both));
        assert_eq!(app.sweep.gen_, g + 1);
        assert!(app.sweep.running);
        assert!(app.message.as_ref().unwrap().0.contains("both"));
        let fx = app.update(press(KeyCode::Char('d')));
        assert_eq!(sweep_dir_of(&fx), Some(Direction::Up));
        assert_eq!(app.sweep_dir, Direction::Up);
        // The direction sticks across parameters and closing/reopening.
        app.update(press(KeyCode::Char('d')));
        let fx = app.update(press(KeyCode::Down));
        assert_eq!(sweep_dir_of(&fx), Some(Direction::Down));
        assert_eq!(
            app.update(press(KeyCode::Char('b'))),
            vec![Effect::CancelSweep]
        );
        let fx = app.update(press(KeyCode::Char('b')));
        assert_eq!(sweep_dir_of(&fx), Some(Direction::Down));
        // Moving the swept parameter keeps the sweep (only the marker moves).
        let fx = app.update(press(KeyCode::Right));
        assert_eq!(sweep_dir_of(&fx), None);
        assert_eq!(next_direction(Direction::Both), Direction::Up);
    }

    #[test]
    fn garbage_in_the_value_editor_is_refused_and_lenient_numbers_accepted() {
        let mut app = App::new(Preset::default());
        app.start();
        app.focus = 3; // damping ratio in [0, 2]
        let type_value = |app: &mut App, text: &str| {
            app.update(press(KeyCode::Enter));
            for _ in 0..70 {
                app.update(press(KeyCode::Backspace));
            }
            for c in text.chars() {
                app.update(press(KeyCode::Char(c)));
            }
            let fx = app.update(press(KeyCode::Enter));
            let refusal = match &app.dialog {
                Some(Dialog::Edit(EditDialog { error: Some(e), .. })) => Some(e.clone()),
                Some(other) => panic!("{other:?}"),
                None => None,
            };
            app.dialog = None;
            (fx, refusal)
        };
        for (text, why) in [
            ("abc", "not a number"),
            ("", "type a value"),
            ("   ", "type a value"),
            ("nan", "not a number"),
            ("inf", "not a number"),
            ("-infinity", "not a number"),
            ("1e400", "not a finite number"),
            ("0x10", "not a number"),
            ("1.2.3", "not a number"),
            ("1e", "not a number"),
            ("--1", "not a number"),
            ("0.1; rm -rf /", "not a number"),
            ("ζ=0.1", "not a number"),
            ("5", "[0, 2]"),
            ("05", "[0, 2]"),
            ("-0.5", "[0, 2]"),
            (&"9".repeat(64), "[0, 2]"),
        ] {
            let (fx, refusal) = type_value(&mut app, text);
            let e = refusal.unwrap_or_else(|| panic!("{text:?} was accepted"));
            assert!(e.contains(why), "{text:?}: {e}");
            assert!(fx.is_empty(), "{text:?}");
            assert_eq!(app.preset.operating.damping_ratio, 0.1, "{text:?}");
            app.preset.validate().unwrap();
        }
        // Numbers that are not TOML literals are still numbers.
        for (text, want) in [
            (".15", 0.15),
            ("0,12", 0.12),
            ("00.1", 0.1),
            ("1.", 1.0),
            ("+0.11", 0.11),
            (" 0.13 ", 0.13),
            ("−0", 0.0),
            ("1_0e-2", 0.1),
        ] {
            let (fx, refusal) = type_value(&mut app, text);
            assert_eq!(refusal, None, "{text:?}");
            assert_eq!(app.preset.operating.damping_ratio, want, "{text:?}");
            assert!(sim_gen(&fx).is_some(), "{text:?}");
        }
        assert_eq!(parse_number("2,5"), Some(2.5));
        assert_eq!(parse_number("1,000.5"), None);
    }

    #[test]
    fn save_asks_for_a_valid_name() {
        let mut app = App::new(Preset::default());
        app.update(press(KeyCode::Char('s')));
        assert!(
            matches!(&app.dialog, Some(Dialog::Save(SaveDialog { buffer, .. })) if buffer == "default-mine")
        );
        for _ in 0..20 {
            app.update(press(KeyCode::Backspace));
        }
        for c in "../evil".chars() {
            app.update(press(KeyCode::Char(c)));
        }
        assert!(app.update(press(KeyCode::Enter)).is_empty());
        assert!(matches!(
            &app.dialog,
            Some(Dialog::Save(SaveDialog { error: Some(_), .. }))
        ));
        for _ in 0..20 {
            app.update(press(KeyCode::Backspace));
        }
        for c in "lab-1".chars() {
            app.update(press(KeyCode::Char(c)));
        }
        let fx = app.update(press(KeyCode::Enter));
        assert!(
            matches!(&fx[..], [Effect::Save { name, preset, .. }] if name == "lab-1" && preset.name == "lab-1")
        );
        app.update(Msg::Saved(Ok("/x/presets/lab-1.toml".into())));
        assert_eq!(app.origin, "lab-1");
        assert!(app.message.as_ref().unwrap().0.contains("saved"));
        assert!(validate_name("a/b").unwrap_err().contains("not allowed"));
        assert_eq!(validate_name("ok.toml").unwrap(), "ok");
        assert!(validate_name(" ").is_err() && validate_name(".hidden").is_err());
    }

    #[test]
    fn open_lists_then_loads_and_a_broken_file_keeps_running() {
        let mut app = App::new(Preset::default());
        assert_eq!(
            app.update(press(KeyCode::Char('o'))),
            vec![Effect::ListPresets]
        );
        let file = PresetSource::File("/x/presets/broken.toml".into());
        app.update(Msg::PresetList(vec![
            PresetSource::Builtin("default".into()),
            file.clone(),
        ]));
        app.update(press(KeyCode::End));
        assert_eq!(app.update(press(KeyCode::Enter)), vec![Effect::Load(file)]);
        app.update(Msg::Loaded(Box::new(Err(
            "/x/presets/broken.toml:3: bad".into()
        ))));
        assert_eq!(app.message.as_ref().unwrap().1, Level::Error);
        assert!(
            matches!(&app.dialog, Some(Dialog::Open(OpenDialog { error: Some(e), .. })) if e.ends_with(": bad")),
            "list stays open after an error, with the whole error: {:?}",
            app.dialog
        );
        assert!(!app.quit);
        // pick the built-in: loaded directly
        app.update(press(KeyCode::Home));
        let fx = app.update(press(KeyCode::Enter));
        assert!(sim_gen(&fx).is_some() && app.dialog.is_none());
    }

    #[test]
    fn reset_next_preset_marker_help_and_quit() {
        let mut app = App::new(Preset::default());
        app.update(press(KeyCode::Right));
        assert_ne!(app.preset, app.reset_to);
        let fx = app.update(press(KeyCode::Char('r')));
        assert_eq!(app.preset, Preset::default());
        assert!(sim_gen(&fx).is_some());
        app.update(press(KeyCode::Char('n')));
        assert_eq!(app.origin, builtin_names()[1]);
        app.update(press(KeyCode::Char('p')));
        assert_eq!(app.origin, "default");
        app.update(press(KeyCode::Char('m')));
        assert_eq!(app.marker(), Marker::Dot);
        app.update(press(KeyCode::Char('?')));
        assert!(app.help);
        app.update(press(KeyCode::Esc));
        assert!(!app.help && !app.quit, "Esc closes the help first");
        app.update(press(KeyCode::Esc));
        assert!(app.quit);
        let mut app = App::new(Preset::default());
        app.update(Msg::Key(KeyEvent::new(
            KeyCode::Char('c'),
            KeyModifiers::CONTROL,
        )));
        assert!(app.quit);
    }

    #[test]
    fn esc_closes_the_bifurcation_view_instead_of_quitting() {
        let mut app = App::new(Preset::default());
        app.update(press(KeyCode::Char('b')));
        assert_eq!(app.view, View::Bifurcation);
        let effects = app.update(press(KeyCode::Esc));
        assert_eq!(app.view, View::Charts);
        assert!(!app.quit);
        assert!(effects.iter().any(|e| matches!(e, Effect::CancelSweep)));
        app.update(press(KeyCode::Esc));
        assert!(app.quit);
    }

    #[test]
    fn ctrl_chords_edit_the_value_instead_of_typing_letters() {
        let mut buffer = String::from("0.055 abc");
        edit_buffer(
            &mut buffer,
            &KeyEvent::new(KeyCode::Char('w'), KeyModifiers::CONTROL),
            64,
        );
        assert_eq!(buffer, "0.055 ");
        edit_buffer(
            &mut buffer,
            &KeyEvent::new(KeyCode::Char('x'), KeyModifiers::ALT),
            64,
        );
        assert_eq!(buffer, "0.055 ");
        edit_buffer(
            &mut buffer,
            &KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL),
            64,
        );
        assert_eq!(buffer, "");
        edit_buffer(
            &mut buffer,
            &KeyEvent::new(KeyCode::Char('7'), KeyModifiers::NONE),
            64,
        );
        assert_eq!(buffer, "7");
    }
}
