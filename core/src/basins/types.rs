//! The attractors a basin computation finds, shared by the classification
//! of one initial condition ([`super::classify`]) and the grid
//! ([`super::grid`]).
//!
//! Conventions: states `[x, v]` at mesh phase 0 (τ = 0 mod T), in the
//! dimensionless units of the equation (docs/model.md §5); distances are
//! the max-norm scaled by `max(|x|, |v|, 1)` as in shooting's residual.

use serde::Serialize;

use crate::orbit::floquet::Complex;

/// How an attractor was identified.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AttractorKind {
    /// A stable periodic orbit, converged by shooting.
    Periodic,
    /// A bounded set the trajectory keeps recurring to without a period up
    /// to `max_period` (chaotic, or periodic of a longer period).
    Aperiodic,
}

/// One attractor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Attractor {
    /// Index in the result (the label of its cells).
    pub id: usize,
    /// How it was identified.
    pub kind: AttractorKind,
    /// Minimal period in mesh periods (periodic only).
    pub period: Option<usize>,
    /// Its points on the section: the orbit's `p` stroboscopic points
    /// (periodic, exact), or the recorded points of the first trajectory
    /// that found it (aperiodic).
    pub points: Vec<[f64; 2]>,
    /// Floquet multipliers `[re, im]` (periodic only).
    pub multipliers: Option<[Complex; 2]>,
    /// Recurrence cells `[i, j]` it visits (aperiodic only; cell size
    /// [`super::BasinSpec::recurrence_cell`]).
    #[serde(skip)]
    pub cells: Vec<[i64; 2]>,
    /// Initial conditions that reach it.
    pub count: usize,
    /// `count / N`.
    pub fraction: f64,
    /// Standard error of the fraction, `√(f(1 − f)/N)`.
    pub uncertainty: f64,
}

/// Scaled max-norm distance of two states.
pub fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = (a[0] - b[0]).abs().max((a[1] - b[1]).abs());
    d / a[0].abs().max(a[1].abs()).max(1.0)
}

/// Smallest distance from `y` to a point of `points`.
pub fn nearest(points: &[[f64; 2]], y: [f64; 2]) -> f64 {
    points
        .iter()
        .map(|q| distance(*q, y))
        .fold(f64::INFINITY, f64::min)
}

/// The recurrence cell of `y` for cells of size `h = [h_x, h_v]`.
pub fn cell(y: [f64; 2], h: [f64; 2]) -> [i64; 2] {
    [(y[0] / h[0]).floor() as i64, (y[1] / h[1]).floor() as i64]
}

/// What one initial condition reached.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A known attractor (its index).
    Known(usize),
    /// A stable periodic orbit found by this trajectory.
    Periodic {
        /// Minimal period.
        period: usize,
        /// Its stroboscopic points (the last is the phase-0 point).
        points: Vec<[f64; 2]>,
        /// Multipliers.
        multipliers: [Complex; 2],
    },
    /// A recurrent set without a period up to `max_period`.
    Aperiodic {
        /// Recorded points.
        points: Vec<[f64; 2]>,
        /// Cells visited while recording (sorted, unique).
        cells: Vec<[i64; 2]>,
    },
    /// Neither within the budget of mesh periods.
    Unsettled,
    /// The trajectory grew without bound or the solver failed.
    Diverged,
}
