//! The sweep feature: the bifurcation diagram of the focused parameter —
//! Poincaré x against the parameter over its explore range, up, down or both
//! ways (hysteresis) — computed in the background (latest wins) and drawn by
//! [`panel`] with the continuation's overlay over it.
//!
//! A sweep stays valid while only its own parameter moves: moving the swept
//! slider moves the diagram's marker, any other change sweeps again.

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

/// What the sweep worker posts: progress fractions, then the sweep.
pub type SweepMsg = JobMsg<f64, Box<SweepView>>;

/// The background bifurcation sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepState {
    /// The job and the newest finished sweep.
    pub job: Job<SweepView>,
    /// Key, base preset and direction of the running or shown sweep.
    pub basis: Option<(String, Preset, Direction)>,
    /// Direction(s) of the next sweep (`d`).
    pub direction: Direction,
}

impl Default for SweepState {
    fn default() -> Self {
        SweepState {
            job: Job::default(),
            basis: None,
            direction: Direction::Up,
        }
    }
}

impl SweepState {
    /// Whether the shown (or running) sweep still fits `preset` with `key`
    /// focused.
    pub fn is_current(&self, key: &str, preset: &Preset) -> bool {
        match &self.basis {
            Some((k, base, dir)) if k == key && *dir == self.direction => {
                same_except(base, preset, key)
            }
            _ => false,
        }
    }

    /// Sweep `def` of `preset` over its explore range.
    pub fn start(&mut self, def: &SliderDef, preset: &Preset) -> Command<SweepJob> {
        self.job.error = None;
        self.basis = Some((def.key.to_string(), preset.clone(), self.direction));
        let (from, to) = crate::tui::sliders::swept(def);
        self.job.start(SweepJob {
            preset: preset.clone(),
            key: def.key.to_string(),
            from,
            to,
            steps: SWEEP_STEPS,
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
