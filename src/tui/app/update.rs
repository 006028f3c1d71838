//! The shell's `update`: each message goes to the feature it belongs to
//! (a job's message to its feature's state, a key to the modal dialog or
//! view that has it, else through the key table to an action), and what
//! the features return — commands for their jobs, status messages — becomes
//! the model's effects and status line. The orchestration between features
//! (a change of the preset recomputes the simulation, re-sweeps a stale
//! bifurcation view, drops a stale continuation) lives here and only here.

use std::path::PathBuf;

use crossterm::event::{KeyCode, KeyEvent};
use gearscope::preset::{Preset, builtin_names};

use super::{App, Effect, MARKERS, Msg, View};
use crate::tui::continuation;
use crate::tui::dialogs::edit::EditDialog;
use crate::tui::dialogs::open::OpenDialog;
use crate::tui::dialogs::range::{RangeDialog, RangeFor};
use crate::tui::dialogs::save::SaveDialog;
use crate::tui::dialogs::{Dialog, Outcome};
use crate::tui::export::{ExportJob, ExportView};
use crate::tui::fmt::fmt_num;
use crate::tui::keys::{self, Action};
use crate::tui::map::MapKey;
use crate::tui::note;
use crate::tui::presets::PresetEntry;
use crate::tui::sliders::{self, table};
use crate::tui::sweep::{Window, direction_label, next_direction, validate_window};
use gearscope::catalog::Source;
use gearscope::lesson::LoadedStep;

impl App {
    /// Apply one message; returns the effects for the runtime.
    pub fn update(&mut self, msg: Msg) -> Vec<Effect> {
        match msg {
            Msg::Key(key) => {
                self.dirty = true;
                let mut out = self.key(key);
                // Whatever the key did to the map, its curves follow.
                out.extend(self.map.sync_curves().map(Effect::Curves));
                out
            }
            Msg::Resize | Msg::Suspend(_) => {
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
            Msg::Sim(m) => {
                self.dirty |= self.sim.apply(m);
                let mut out = self.fill_if_chaotic();
                if self.pending_continue && !self.sim.running && self.sim.result.is_some() {
                    self.pending_continue = false;
                    out.extend(self.toggle_continuation());
                }
                // The basins' window is the new response's extent: once it
                // is in, the grid follows it (same point, same window,
                // however the point was reached).
                if self.basins.open && !self.sim.running && self.sim.result.is_some() {
                    let grid = self.basin_grid();
                    out.extend(self.basins.refresh(&self.preset, grid).map(Effect::Basins));
                }
                out
            }
            Msg::Dense(m) => {
                self.dirty |= self.dense.update(m);
                Vec::new()
            }
            Msg::Export(m) => {
                if self.export.apply(m) && !self.export.running {
                    self.dirty = true;
                    let shown = match (&self.export.error, &self.export.result) {
                        (Some(e), _) => note::error(format!("export failed: {e}")),
                        (None, Some(r)) => note::info(format!(
                            "exported to {}: {}{}",
                            r.dir.display(),
                            r.files.join(", "),
                            r.no_png
                                .as_ref()
                                .map_or(String::new(), |e| format!(" (no PNG: {e})"))
                        )),
                        (None, None) => note::info("export cancelled"),
                    };
                    self.note(shown);
                }
                Vec::new()
            }
            Msg::Sweep(m) => {
                self.dirty |= self.sweep.update(m);
                Vec::new()
            }
            Msg::Map(m) => {
                self.dirty |= self.map.update(m);
                Vec::new()
            }
            Msg::Curves(m) => {
                self.curves_update(m);
                Vec::new()
            }
            Msg::Basins(m) => {
                self.dirty |= self.basins.update(m);
                Vec::new()
            }
            Msg::Cont(m) => {
                let (changed, shown) = self.cont.update(m);
                if let Some(n) = shown {
                    self.note(n);
                }
                self.dirty |= changed;
                Vec::new()
            }
            Msg::PresetList(entries) => self.preset_list(entries),
            Msg::Loaded(result) => self.loaded(*result),
            Msg::Saved(result) => self.saved(result),
            Msg::StepLoaded(result) => self.step_loaded(*result),
        }
    }

    /// After the preset or the focus changed: what to recompute.
    pub(super) fn after_change(&mut self, preset_changed: bool) -> Vec<Effect> {
        let mut out = Vec::new();
        if preset_changed {
            out.extend(self.dense.drop_section().map(Effect::Dense));
            out.push(self.resimulate());
            let grid = self.basin_grid();
            out.extend(self.basins.refresh(&self.preset, grid).map(Effect::Basins));
        }
        if self.view == View::Bifurcation
            && !self.sweep.is_current(self.focused().key, &self.preset)
        {
            out.push(Effect::Sweep(
                self.sweep.start(self.focused(), &self.preset),
            ));
        }
        out.extend(self.cont.after_change(&self.preset).map(Effect::Cont));
        out
    }

    /// Once the current point's result is in and chaotic, fill its
    /// Poincaré section densely in the background (once per point).
    fn fill_if_chaotic(&mut self) -> Vec<Effect> {
        let Some(r) = self.sim.result.as_ref().filter(|_| !self.sim.running) else {
            return Vec::new();
        };
        let chaotic = r.regime.kind == gearscope::analysis::RegimeKind::Chaotic;
        if !chaotic
            || self.sim.result_gen != self.sim.gen_
            || self.dense.basis.as_ref() == Some(&self.preset)
        {
            return Vec::new();
        }
        let start = r.final_state;
        vec![Effect::Dense(self.dense.start(&self.preset, start))]
    }

    /// Set slider `i` to `v` (clamped to the schema range).
    pub(super) fn set_slider(&mut self, i: usize, v: f64) -> Vec<Effect> {
        let (changed, shown) = sliders::set(&mut self.preset, i, v);
        self.message = shown;
        if changed {
            self.after_change(true)
        } else {
            Vec::new()
        }
    }

    /// One fine or coarse step of the focused slider.
    pub(super) fn step(&mut self, coarse: bool, up: bool) -> Vec<Effect> {
        let next = sliders::stepped(self.focused(), self.value(self.focus), coarse, up);
        self.set_slider(self.focus, next)
    }

    /// Focus slider `i` (a new sweep when the bifurcation view is open).
    pub(super) fn focus_slider(&mut self, i: usize) -> Vec<Effect> {
        if self.focus == i {
            return Vec::new();
        }
        self.focus = i;
        self.after_change(false)
    }

    fn load(&mut self, preset: Preset, source: Source) -> Vec<Effect> {
        let explore = preset.explore.clone();
        self.reset_to = preset.clone();
        self.preset = preset;
        self.origin = source.label();
        self.source = Some(source);
        self.pending_continue = false;
        self.note(note::info(format!("opened {}", self.origin)));
        let mut out = self.after_change(true);
        out.extend(self.apply_explore(&explore));
        out
    }

    /// A lesson step arrived: its preset, view and text.
    fn step_loaded(&mut self, result: Result<LoadedStep, String>) -> Vec<Effect> {
        self.dirty = true;
        match result {
            Ok(step) => {
                if let Some(l) = &mut self.lesson {
                    l.number = step.number;
                    l.title = step.title.clone();
                    l.text = step.text.clone();
                }
                self.info = true;
                let out = self.load(step.preset, step.source);
                self.note(note::info(format!(
                    "step {} of {}: {}",
                    step.number, step.count, step.title
                )));
                out
            }
            Err(e) => {
                self.note(note::error(e));
                Vec::new()
            }
        }
    }

    /// `n`/`p` in a lesson: the next or previous step.
    fn next_step(&mut self, forward: bool) -> Vec<Effect> {
        let Some(l) = &self.lesson else {
            return Vec::new();
        };
        match l.neighbour(forward) {
            Some(number) => vec![Effect::LoadStep {
                lesson: l.lesson.clone(),
                number,
            }],
            None => {
                let at = if forward { "the last" } else { "the first" };
                self.info = true;
                self.note(note::info(format!("this is {at} step of the lesson")));
                Vec::new()
            }
        }
    }

    fn loaded(&mut self, result: Result<(Preset, Source), String>) -> Vec<Effect> {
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
                self.note(note::error(e));
                Vec::new()
            }
        }
    }

    fn saved(&mut self, result: Result<PathBuf, String>) -> Vec<Effect> {
        self.dirty = true;
        match result {
            Ok(path) => {
                self.reset_to = self.preset.clone();
                self.origin = Source::File(path.clone()).label();
                self.source = Some(Source::File(path.clone()));
                self.note(note::info(format!("saved {}", path.display())));
            }
            Err(e) => self.note(note::error(format!("save failed: {e}"))),
        }
        Vec::new()
    }

    /// A message of the map's curves job: a failure is also said in the
    /// status line, whole (the overlay's line may cut it).
    fn curves_update(&mut self, m: crate::tui::map::curves::CurvesMsg) {
        if self.map.curves.update(m) {
            self.dirty = true;
            if let Some(e) = self
                .map
                .curves
                .job
                .error
                .clone()
                .filter(|_| !self.map.curves.job.running)
            {
                self.note(note::error(format!("map curves: {e}")));
            }
        }
    }

    /// `B`: open the basins view on the current point (its grid over the
    /// current response's phase plane), or close it, cancelling its grid.
    fn toggle_basins(&mut self) -> Vec<Effect> {
        let cmd = if self.basins.open {
            self.basins.close()
        } else {
            let grid = self.basin_grid();
            self.basins.open(&self.preset, grid)
        };
        cmd.map(Effect::Basins).into_iter().collect()
    }

    /// The basins grid of the current point: the phase plane's extent of
    /// its response (a window around the origin before there is one).
    fn basin_grid(&self) -> gearscope::basins::BasinSpec {
        let extent = |f: fn(&(f64, f64)) -> f64| {
            self.sim.result.as_ref().map_or([f64::NAN; 2], |r| {
                r.phase
                    .iter()
                    .map(f)
                    .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], v| {
                        [lo.min(v), hi.max(v)]
                    })
            })
        };
        crate::tui::basins::grid(extent(|p| p.0), extent(|p| p.1))
    }

    /// Back from the bifurcation view to the charts, cancelling a running
    /// sweep and continuation.
    fn close_bifurcation(&mut self) -> Vec<Effect> {
        self.view = View::Charts;
        let mut out: Vec<Effect> = self.sweep.close().map(Effect::Sweep).into_iter().collect();
        out.extend(self.cancel_continuation());
        out
    }

    fn cancel_continuation(&mut self) -> Vec<Effect> {
        let Some((cancel, shown)) = self.cont.cancel() else {
            return Vec::new();
        };
        self.note(shown);
        vec![Effect::Cont(cancel)]
    }

    fn key(&mut self, key: KeyEvent) -> Vec<Effect> {
        if keys::is_force_quit(&key) {
            self.quit = true;
            return Vec::new();
        }
        if self.help {
            self.help_key(key);
            return Vec::new();
        }
        if let Some(dialog) = self.dialog.take() {
            return self.dialog_key(dialog, key);
        }
        if self.map.open.is_some() {
            // The keys the map view shares with the main screen's table.
            if let Some(
                a @ (Action::Zoom
                | Action::Unzoom
                | Action::Range
                | Action::Info
                | Action::Export
                | Action::Curves),
            ) = keys::action_for(&key)
            {
                return self.act(a);
            }
            return self.map_key(key);
        }
        match keys::action_for(&key) {
            Some(action) => self.act(action),
            None => {
                self.dirty = false;
                Vec::new()
            }
        }
    }

    /// A key in the help: `g` switches keys and glossary, the arrows and
    /// pages scroll the glossary, any other key closes (q still quits).
    fn help_key(&mut self, key: KeyEvent) {
        const PAGE: u16 = 10;
        let scroll = |by: i32, g: u16| (i32::from(g) + by).clamp(0, 500) as u16;
        match (key.code, self.glossary) {
            (KeyCode::Char('g'), None) => self.glossary = Some(0),
            (KeyCode::Char('g'), Some(_)) => self.glossary = None,
            (KeyCode::Down | KeyCode::Char('j'), Some(g)) => self.glossary = Some(scroll(1, g)),
            (KeyCode::Up | KeyCode::Char('k'), Some(g)) => self.glossary = Some(scroll(-1, g)),
            (KeyCode::PageDown | KeyCode::Char(' '), Some(g)) => {
                self.glossary = Some(scroll(i32::from(PAGE), g))
            }
            (KeyCode::PageUp, Some(g)) => self.glossary = Some(scroll(-i32::from(PAGE), g)),
            _ => {
                self.help = false;
                self.glossary = None;
                if key.code == KeyCode::Char('q') {
                    self.quit = true;
                }
            }
        }
    }

    /// A key for the open map view.
    fn map_key(&mut self, key: KeyEvent) -> Vec<Effect> {
        match self.map.key(key, &self.preset) {
            MapKey::Ignored => {
                self.dirty = false;
                Vec::new()
            }
            MapKey::Moved => Vec::new(),
            MapKey::Quit => {
                self.quit = true;
                Vec::new()
            }
            MapKey::Jobs(jobs) => jobs.into_iter().map(Effect::Map).collect(),
            MapKey::Load(point) => self.load_point(point),
        }
    }

    /// Load a map cell's point into its two sliders, focusing the x one.
    pub(super) fn load_point(&mut self, [(xi, x), (yi, y)]: [(usize, f64); 2]) -> Vec<Effect> {
        let mut fx = self.set_slider(xi, x);
        fx.extend(self.set_slider(yi, y));
        self.focus = xi;
        fx
    }

    /// Perform one action of the key table.
    fn act(&mut self, action: Action) -> Vec<Effect> {
        let n = table().len();
        match action {
            Action::Back if self.cont.job.running => self.cancel_continuation(),
            Action::Back if self.info => {
                self.info = false;
                Vec::new()
            }
            Action::Back if self.basins.open => self
                .basins
                .close()
                .map(Effect::Basins)
                .into_iter()
                .collect(),
            Action::Back if self.view == View::Bifurcation => self.close_bifurcation(),
            Action::Back | Action::Quit | Action::ForceQuit => {
                self.quit = true;
                Vec::new()
            }
            Action::Basins => self.toggle_basins(),
            Action::Curves => {
                if self.map.open.is_some() {
                    self.map.toggle_curves();
                } else {
                    self.note(note::info(
                        "C draws the bifurcation curves over the map: open it with M",
                    ));
                }
                Vec::new()
            }
            Action::Map => self
                .map
                .open(self.focus, &self.preset)
                .into_iter()
                .map(Effect::Map)
                .collect(),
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
            Action::Continue => self.toggle_continuation(),
            Action::Save => {
                let d = SaveDialog::new(self.save_name(), self.preset.description.clone());
                self.dialog = Some(Dialog::Save(d));
                Vec::new()
            }
            Action::Open => {
                // Open at once: keys typed before the list arrives go to it.
                self.dialog = Some(Dialog::Open(OpenDialog::loading()));
                vec![Effect::ListPresets]
            }
            Action::Reset => self.reset(),
            Action::NextPreset if self.lesson.is_some() => self.next_step(true),
            Action::PrevPreset if self.lesson.is_some() => self.next_step(false),
            Action::NextPreset => self.next_builtin(true),
            Action::PrevPreset => self.next_builtin(false),
            Action::Markers => {
                self.marker = (self.marker + 1) % MARKERS.len();
                self.note(note::info(format!("markers: {}", MARKERS[self.marker].1)));
                Vec::new()
            }
            Action::PhasePlane => {
                self.phase_plane = !self.phase_plane;
                Vec::new()
            }
            Action::Help => {
                self.help = true;
                self.glossary = None;
                Vec::new()
            }
            Action::Info => {
                self.info = !self.info;
                Vec::new()
            }
            Action::Zoom => self.zoom(),
            Action::Unzoom => self.unzoom(),
            Action::Range => self.range_dialog(),
            Action::Export => self.start_export(),
        }
    }

    fn toggle_bifurcation(&mut self) -> Vec<Effect> {
        match self.view {
            View::Charts => {
                self.view = View::Bifurcation;
                if self.sweep.is_current(self.focused().key, &self.preset) {
                    Vec::new()
                } else {
                    vec![Effect::Sweep(
                        self.sweep.start(self.focused(), &self.preset),
                    )]
                }
            }
            View::Bifurcation => self.close_bifurcation(),
        }
    }

    /// The `c` key: cancel the running continuation of the focused
    /// parameter, else start one from the current orbit (which replaces a
    /// job of another parameter), opening the bifurcation view.
    fn toggle_continuation(&mut self) -> Vec<Effect> {
        if self.cont.job.running && self.current_cont().is_some() {
            return self.cancel_continuation();
        }
        let mut effects = Vec::new();
        if self.view != View::Bifurcation {
            effects.extend(self.toggle_bifurcation());
        }
        let def = self.focused();
        let w = self.sweep.window_for(def);
        let range = (w.from, w.to);
        match continuation::job_for(&self.sim, def, self.value(self.focus), range, &self.preset) {
            Ok(job) => {
                let (start, shown) = self.cont.start(job, def.label);
                self.note(shown);
                effects.push(Effect::Cont(start));
            }
            Err(e) => self.note(note::error(e)),
        }
        effects
    }

    /// `E`: export the view on screen (the map, the bifurcation diagram or
    /// the charts) in the background.
    fn start_export(&mut self) -> Vec<Effect> {
        let view = if let Some(m) = &self.map.open {
            ExportView::Map {
                cells: m.cells.iter().flatten().cloned().collect(),
                keys: [m.spec.x.key.clone(), m.spec.y.key.clone()],
            }
        } else if self.view == View::Bifurcation {
            let Some(v) = self
                .sweep
                .job
                .result
                .as_ref()
                .filter(|v| v.key == self.focused().key)
            else {
                self.note(note::error("nothing to export yet: the sweep is not done"));
                return Vec::new();
            };
            ExportView::Bifurcation {
                sweep: v.full.clone(),
                value: self.value(self.focus),
            }
        } else {
            ExportView::Charts {
                dense: self.dense.points_for(&self.preset).map(<[_]>::to_vec),
            }
        };
        let name = if self.preset.name.is_empty() {
            self.origin.clone()
        } else {
            self.preset.name.clone()
        };
        self.note(note::info("exporting…"));
        let job = ExportJob {
            preset: self.preset.clone(),
            name,
            view,
            base: None,
        };
        vec![Effect::Export(self.export.start(job))]
    }

    /// `z`: zoom the map around its cursor, or the bifurcation view around
    /// the current value; a new sweep at full resolution.
    fn zoom(&mut self) -> Vec<Effect> {
        if self.map.open.is_some() {
            return self
                .map
                .zoom(&self.preset)
                .into_iter()
                .map(Effect::Map)
                .collect();
        }
        if self.view != View::Bifurcation {
            self.note(note::info(
                "z zooms the bifurcation view (b) or the map (M)",
            ));
            return Vec::new();
        }
        let def = self.focused();
        let w = self.sweep.window_for(def).zoomed(self.value(self.focus));
        self.set_sweep_window(w, true)
    }

    /// Sweep the focused parameter over `w` (validated here), on the zoom
    /// stack when `zoom`.
    pub(super) fn set_sweep_window(&mut self, w: Window, zoom: bool) -> Vec<Effect> {
        let def = self.focused();
        match validate_window(&self.preset, def.key, w) {
            Ok(w) => {
                self.sweep.set_window(def, w, zoom);
                self.note(note::info(format!(
                    "{} from {} to {}, {} values",
                    def.label,
                    fmt_num(w.from),
                    fmt_num(w.to),
                    w.steps
                )));
                self.after_change(false)
            }
            Err(e) => {
                self.note(note::error(e));
                Vec::new()
            }
        }
    }

    /// `Z`: back to the window before the last zoom.
    fn unzoom(&mut self) -> Vec<Effect> {
        if self.map.open.is_some() {
            let jobs = self.map.unzoom(&self.preset);
            if jobs.is_empty() {
                self.note(note::info("the map is not zoomed"));
            }
            return jobs.into_iter().map(Effect::Map).collect();
        }
        if self.view == View::Bifurcation && self.sweep.unzoom(self.focused()) {
            return self.after_change(false);
        }
        self.note(note::info("nothing to zoom back from"));
        Vec::new()
    }

    /// `R`: the range dialog of the map or the bifurcation view.
    fn range_dialog(&mut self) -> Vec<Effect> {
        let (target, prompt, now) = if let Some(now) = self.map.window_text() {
            (
                RangeFor::Map,
                "x from, x to, y from, y to [, x cells, y cells]".to_string(),
                now,
            )
        } else if self.view == View::Bifurcation {
            let def = self.focused();
            let w = self.sweep.window_for(def);
            (
                RangeFor::Sweep,
                if def.unit().is_empty() {
                    format!("{}: from, to [, values]", def.label)
                } else {
                    format!("{} [{}]: from, to [, values]", def.label, def.unit())
                },
                format!("{} {} {}", w.from, w.to, w.steps),
            )
        } else {
            self.note(note::info(
                "R types the range of the bifurcation view (b) or the map (M)",
            ));
            return Vec::new();
        };
        self.dialog = Some(Dialog::Range(RangeDialog::new(target, prompt, now)));
        Vec::new()
    }

    /// The typed range: set it, or refuse it in the dialog.
    fn submit_range(&mut self, mut d: RangeDialog, nums: Vec<f64>) -> Vec<Effect> {
        let result = match d.target {
            RangeFor::Map => self
                .map
                .set_window(&nums, &self.preset)
                .map(|jobs| jobs.into_iter().map(Effect::Map).collect()),
            RangeFor::Sweep => {
                let def = self.focused();
                let steps = match nums.get(2) {
                    None => Ok(self.sweep.window_for(def).steps),
                    Some(&n) if n.fract() == 0.0 && (0.0..=1e9).contains(&n) => Ok(n as usize),
                    Some(n) => Err(format!(
                        "{n} values is not allowed: expected a whole number"
                    )),
                };
                steps
                    .and_then(|steps| {
                        validate_window(
                            &self.preset,
                            def.key,
                            Window {
                                from: nums[0],
                                to: nums[1],
                                steps,
                            },
                        )
                    })
                    .map(|w| self.set_sweep_window(w, true))
            }
        };
        result.unwrap_or_else(|e| {
            self.note(note::error(e.clone()));
            d.refuse(e);
            self.dialog = Some(Dialog::Range(d));
            Vec::new()
        })
    }

    fn cycle_direction(&mut self) -> Vec<Effect> {
        self.sweep.direction = next_direction(self.sweep.direction);
        let what = direction_label(self.sweep.direction);
        match self.view {
            View::Bifurcation => {
                self.note(note::info(format!("sweep direction: {what}")));
                self.after_change(false)
            }
            View::Charts => {
                self.note(note::info(format!(
                    "sweep direction: {what} (b opens the bifurcation view)"
                )));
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
            self.note(note::info("already at the preset's values"));
            return Vec::new();
        }
        self.preset = self.reset_to.clone();
        self.note(note::info(format!("reset to {}", self.origin)));
        self.after_change(true)
    }

    fn next_builtin(&mut self, forward: bool) -> Vec<Effect> {
        self.info = true;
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
            Ok(p) => self.load(p, Source::Builtin(name.to_string())),
            Err(e) => {
                self.note(note::error(e.to_string()));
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
                    self.note(note::error(e));
                    self.dialog = Some(Dialog::Edit(d));
                    Vec::new()
                }
            },
            Dialog::Save(mut d) => match d.key(&key) {
                Outcome::Submit((name, description)) => {
                    self.preset.name = name.clone();
                    self.preset.description = description;
                    let preset = self.preset.clone();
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
            Dialog::Range(mut d) => match d.key(&key) {
                Outcome::Submit(nums) => self.submit_range(d, nums),
                Outcome::Cancel => Vec::new(),
                Outcome::Stay | Outcome::Refused(_) => {
                    self.dialog = Some(Dialog::Range(d));
                    Vec::new()
                }
            },
        }
    }

    /// Set the typed value; a refusal (the schema's range) keeps the dialog.
    fn submit_value(&mut self, mut d: EditDialog, v: f64) -> Vec<Effect> {
        match sliders::set_exact(&mut self.preset, d.index, v) {
            Ok(shown) => {
                self.focus = d.index;
                self.note(shown);
                self.after_change(true)
            }
            Err(e) => {
                self.note(note::error(e.clone()));
                d.refuse(e);
                self.dialog = Some(Dialog::Edit(d));
                Vec::new()
            }
        }
    }

    /// Act on what the open dialog made of a key (or of its pending keys).
    fn open_outcome(&mut self, d: OpenDialog, outcome: Outcome<Source>) -> Vec<Effect> {
        match outcome {
            Outcome::Submit(Source::Builtin(name)) => self.load_builtin(&name),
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
    fn preset_list(&mut self, entries: Vec<PresetEntry>) -> Vec<Effect> {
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
