//! The shape of a sweep that presets and lessons may state (and the sweeps
//! and maps obey): its direction and the bounds on its number of values. A
//! leaf, so the preset layer can validate `[explore]` without depending on
//! the sweeps themselves.

use serde::{Deserialize, Serialize};

/// Largest number of values of one sweep.
pub const MAX_STEPS: usize = 100_000;

/// Sweep direction (in presets and lessons: `up`, `down`, `both`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Increasing parameter.
    Up,
    /// Decreasing parameter.
    Down,
    /// Both, each its own continuation.
    Both,
}

impl Direction {
    /// `up`, `down` or `both`.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
            Direction::Both => "both",
        }
    }
}

/// Largest number of values on one axis of a regime map.
pub const MAX_AXIS: usize = 10_000;
