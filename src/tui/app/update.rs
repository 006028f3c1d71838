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
use crate::tui::dialogs::save::SaveDialog;
use crate::tui::dialogs::{Dialog, Outcome};
use crate::tui::keys::{self, Action};
use crate::tui::map::MapKey;
use crate::tui::note;
use crate::tui::presets::PresetSource;
use crate::tui::sliders::{self, table};
use crate::tui::sweep::{direction_label, next_direction};

impl App {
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
            Msg::Sim(m) => {
                self.dirty |= self.sim.apply(m);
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
        }
    }

    /// After the preset or the focus changed: what to recompute.
    pub(super) fn after_change(&mut self, preset_changed: bool) -> Vec<Effect> {
        let mut out = Vec::new();
        if preset_changed {
            out.push(self.resimulate());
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

    fn load(&mut self, preset: Preset, source: PresetSource) -> Vec<Effect> {
        self.reset_to = preset.clone();
        self.preset = preset;
        self.origin = source.label();
        self.source = Some(source);
        self.note(note::info(format!("opened {}", self.origin)));
        self.after_change(true)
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
                self.origin = PresetSource::File(path.clone()).label();
                self.source = Some(PresetSource::File(path.clone()));
                self.note(note::info(format!("saved {}", path.display())));
            }
            Err(e) => self.note(note::error(format!("save failed: {e}"))),
        }
        Vec::new()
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
            Action::Back if self.view == View::Bifurcation => self.close_bifurcation(),
            Action::Back | Action::Quit | Action::ForceQuit => {
                self.quit = true;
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
                self.note(note::info(format!("markers: {}", MARKERS[self.marker].1)));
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
        match continuation::job_for(&self.sim, def, self.value(self.focus), &self.preset) {
            Ok(job) => {
                let (start, shown) = self.cont.start(job, def.label);
                self.note(shown);
                effects.push(Effect::Cont(start));
            }
            Err(e) => self.note(note::error(e)),
        }
        effects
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
