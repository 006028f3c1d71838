//! The sweep feature: the bifurcation diagram of the focused parameter —
//! Poincaré x against the parameter over its explore range, up, down or both
//! ways (hysteresis) — computed in the background (latest wins) and drawn by
//! [`panel`] with the continuation's overlay over it.
//!
//! A sweep stays valid while only its own parameter moves: moving the swept
//! slider moves the diagram's marker, any other change sweeps again.
//!
//! The swept window is the slider's explore range at [`SWEEP_STEPS`] values
//! until it is zoomed (`z`: a quarter of the window around the current
//! value, `Z` back: a stack), dragged with the mouse, typed (a range and a
//! number of values, validated against the key's range) or set by a lesson
//! or a preset; each new window sweeps again at full resolution.

pub mod panel;
pub mod view_model;
pub mod worker;

use gearscope::bifurcation::Direction;
use gearscope::preset::Preset;

use super::job::{Command, Job, JobMsg};
use super::presets::same_except;
use super::sliders::SliderDef;
use view_model::SweepView;
use worker::SweepJob;

/// Sweep resolution of the bifurcation view.
pub const SWEEP_STEPS: usize = 60;

/// Most values a typed sweep window may have (bounds the work of one sweep).
pub const MAX_STEPS: usize = 1000;

/// Each `z` narrows the window to this fraction of its width.
pub const ZOOM: f64 = 0.25;

/// A swept window: `steps` values from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values.
    pub steps: usize,
}

impl Window {
    /// The slider's explore range (inside the key's range) at [`SWEEP_STEPS`].
    pub fn explore(def: &SliderDef) -> Self {
        let (from, to) = crate::tui::sliders::swept(def);
        Window {
            from,
            to,
            steps: SWEEP_STEPS,
        }
    }

    /// The window a quarter as wide around `centre` (the middle when
    /// `centre` is outside), inside this one, at the same resolution.
    pub fn zoomed(&self, centre: f64) -> Self {
        let half = 0.5 * ZOOM * (self.to - self.from);
        let c = if centre.is_finite() && centre >= self.from && centre <= self.to {
            centre
        } else {
            0.5 * (self.from + self.to)
        };
        let from = (c - half).max(self.from);
        let to = (from + 2.0 * half).min(self.to);
        Window {
            from: to - 2.0 * half,
            to,
            steps: self.steps,
        }
    }
}

/// Check a window for `key` typed by the user or read from a file: both ends
/// valid values of the key (the registry's message names the key, the
/// value and the range), `from < to`, 2 to [`MAX_STEPS`] values.
pub fn validate_window(preset: &Preset, key: &str, w: Window) -> Result<Window, String> {
    let mut probe = preset.clone();
    for v in [w.from, w.to] {
        probe.set_f64(key, v).map_err(|e| e.to_string())?;
    }
    if w.from >= w.to {
        return Err(format!(
            "{key}: the window must go up: from {} is not below to {}",
            w.from, w.to
        ));
    }
    if !(2..=MAX_STEPS).contains(&w.steps) {
        return Err(format!(
            "{key}: {} values is not allowed: expected 2 to {MAX_STEPS}",
            w.steps
        ));
    }
    Ok(w)
}

/// What the sweep worker posts: progress fractions, then the sweep.
pub type SweepMsg = JobMsg<f64, Box<SweepView>>;

/// The background bifurcation sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepState {
    /// The job and the newest finished sweep.
    pub job: Job<SweepView>,
    /// Key, base preset, direction and window of the running or shown sweep.
    pub basis: Option<(String, Preset, Direction, Window)>,
    /// Direction(s) of the next sweep (`d`).
    pub direction: Direction,
    /// The window set for a key (zoomed, typed, from a lesson); other keys
    /// sweep their explore range.
    pub window: Option<(String, Window)>,
    /// The windows zoomed out of (`Z` returns to the last), for the same key.
    pub zooms: Vec<Option<Window>>,
}

impl Default for SweepState {
    fn default() -> Self {
        SweepState {
            job: Job::default(),
            basis: None,
            direction: Direction::Up,
            window: None,
            zooms: Vec::new(),
        }
    }
}

impl SweepState {
    /// Whether the shown (or running) sweep still fits `preset` with `key`
    /// focused.
    pub fn is_current(&self, key: &str, preset: &Preset) -> bool {
        match &self.basis {
            Some((k, base, dir, w)) if k == key && *dir == self.direction => {
                let cur = self.window_of(key).or_else(|| {
                    crate::tui::sliders::table()
                        .iter()
                        .find(|d| d.key == key)
                        .map(Window::explore)
                });
                cur == Some(*w) && same_except(base, preset, key)
            }
            _ => false,
        }
    }

    /// The window set for `key`, if any.
    fn window_of(&self, key: &str) -> Option<Window> {
        self.window
            .as_ref()
            .filter(|(k, _)| k == key)
            .map(|(_, w)| *w)
    }

    /// The window `def` is swept over: the one set for it, else its
    /// explore range.
    pub fn window_for(&self, def: &SliderDef) -> Window {
        self.window_of(def.key)
            .unwrap_or_else(|| Window::explore(def))
    }

    /// Set the window of `def` (validated by the caller), remembering the
    /// one before for `Z` when `zoom`.
    pub fn set_window(&mut self, def: &SliderDef, w: Window, zoom: bool) {
        if self.window.as_ref().is_none_or(|(k, _)| k != def.key) {
            self.zooms.clear();
        }
        if zoom {
            self.zooms.push(self.window_of(def.key));
        }
        self.window = Some((def.key.to_string(), w));
    }

    /// Back to the window before the last zoom; `false` when there is none.
    pub fn unzoom(&mut self, def: &SliderDef) -> bool {
        if self.window.as_ref().is_none_or(|(k, _)| k != def.key) {
            return false;
        }
        match self.zooms.pop() {
            Some(Some(w)) => self.window = Some((def.key.to_string(), w)),
            Some(None) => self.window = None,
            None => return false,
        }
        true
    }

    /// Sweep `def` of `preset` over its window.
    pub fn start(&mut self, def: &SliderDef, preset: &Preset) -> Command<SweepJob> {
        self.job.error = None;
        let w = self.window_for(def);
        self.basis = Some((def.key.to_string(), preset.clone(), self.direction, w));
        self.job.start(SweepJob {
            preset: preset.clone(),
            key: def.key.to_string(),
            from: w.from,
            to: w.to,
            steps: w.steps,
            direction: self.direction,
        })
    }

    /// The view closed: cancel a running sweep (its result is dropped).
    pub fn close(&mut self) -> Option<Command<SweepJob>> {
        let cancel = self.job.cancel()?;
        self.basis = None;
        Some(cancel)
    }

    /// Apply a worker message; returns whether anything changed.
    pub fn update(&mut self, msg: SweepMsg) -> bool {
        self.job.apply(msg)
    }
}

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
