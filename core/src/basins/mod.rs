//! Basins of attraction on the phase plane at mesh phase 0: for each
//! initial condition `(x0, v0)` of a grid, the attractor its trajectory
//! reaches, the attractors (periodic ones exact by shooting, aperiodic
//! ones by recurrence), the basin fractions with their statistical
//! uncertainty, and the continuation of attractors and fractions along a
//! parameter (docs/model.md §10, "Basins of attraction").
//!
//! # Method (after Attractors.jl, Datseris & Wagemakers 2022)
//!
//! * [`classify`]: one trajectory of the stroboscopic map, tested at every
//!   iterate for convergence to a periodic orbit (then refined by Newton on
//!   `P^q(y) = y` and kept only when stable), capture by an attractor found
//!   before, and the recurrence criterion on cells of size
//!   `recurrence_cell` (then recorded: aperiodic unless it still contracts).
//!   A trajectory that does none of these within `max_periods` mesh periods
//!   is *unsettled*; one that leaves every bounded region is *diverged*.
//!   The whole computation stops with [`BasinError::Budget`] once its solver
//!   steps exceed `max_steps`.
//! * [`grid`]: a first pass over every fourth initial condition in each
//!   direction finds the attractors; the second pass classifies the rest
//!   with them known. Outcomes are merged in grid order (periodic orbits of
//!   one period within `1e-6` of each other are one attractor; aperiodic
//!   sets sharing a recurrence cell are one), so the result does not depend
//!   on the core count.
//! * Fractions `f = n/N` over the `N` initial conditions with the standard
//!   error `√(f(1 − f)/N)` of the binomial count; unsettled and diverged
//!   cells are fractions of their own, so all fractions sum to 1.
//! * [`along`]: basins at each value of a parameter; each attractor is
//!   matched to the nearest one of the previous value (Hausdorff distance of
//!   their section points, greedily in increasing distance), so an
//!   attractor keeps its id along the parameter; unmatched ones get new ids.
//!
//! Conventions: states `[x, v]` in the equation's dimensionless units;
//! `labels[j][i]` is the attractor id of `(x0[i], v0[j])` (rows ascending
//! in `v0`), `-1` unsettled, `-2` diverged.

pub mod along;
mod classify;
pub mod grid;
pub mod types;

use serde::Serialize;

use crate::orbit::shooting::MAX_PERIOD;

pub use along::{BasinContinuation, BasinStep, Tracked, basins_along};
pub use classify::{CAPTURE, DETECT, RECORD};
pub use grid::{BasinControl, BasinProgress, BasinResult, Share, basins};
pub use types::{Attractor, AttractorKind};

/// Label of an unsettled initial condition.
pub const UNSETTLED: i32 = -1;
/// Label of a diverged one.
pub const DIVERGED: i32 = -2;

/// What to compute.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasinSpec {
    /// `x0` from, to and the number of values.
    pub x0: (f64, f64, usize),
    /// `v0` from, to and the number of values.
    pub v0: (f64, f64, usize),
    /// Budget of mesh periods per initial condition.
    pub max_periods: usize,
    /// Longest period recognised as periodic.
    pub max_period: usize,
    /// Recurrence cell size `[h_x, h_v]`.
    pub recurrence_cell: [f64; 2],
    /// Visits of already visited cells in a row for the recurrence criterion.
    pub recurrences: usize,
    /// Work budget in accepted solver steps (the preset's `solver.max_steps`):
    /// no initial condition is started once the steps so far exceed it, so
    /// the work is at most this plus one budget of `max_periods` per thread.
    pub max_steps: u64,
}

/// Allowed grid sizes per axis.
pub const GRID: [usize; 2] = [1, 1000];
/// Allowed budgets of mesh periods per initial condition.
pub const MAX_PERIODS: [usize; 2] = [16, 1_000_000];

impl BasinSpec {
    /// The defaults for a grid: 600 mesh periods per initial condition,
    /// periods up to 16, recurrence cells of 1/40 of the rectangle, 100
    /// recurrences.
    pub fn new(x0: (f64, f64, usize), v0: (f64, f64, usize)) -> Self {
        let h = |r: (f64, f64, usize)| ((r.1 - r.0).abs() / 40.0).max(1e-9);
        BasinSpec {
            x0,
            v0,
            max_periods: 600,
            max_period: 16,
            recurrence_cell: [h(x0), h(v0)],
            recurrences: 100,
            max_steps: crate::step_budget::DEFAULT_MAX_STEPS as u64,
        }
    }

    /// The grid values of an axis.
    pub fn values(r: (f64, f64, usize)) -> Vec<f64> {
        if r.2 == 1 {
            return vec![r.0];
        }
        (0..r.2)
            .map(|i| r.0 + (r.1 - r.0) * i as f64 / (r.2 - 1) as f64)
            .collect()
    }

    /// Number of initial conditions.
    pub fn count(&self) -> usize {
        self.x0.2 * self.v0.2
    }
}

/// Why basins could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BasinError {
    /// A setting outside its range.
    #[error("{flag} = {value} is not allowed: expected {allowed}")]
    Setting {
        /// The flag.
        flag: &'static str,
        /// Value given.
        value: String,
        /// Allowed values.
        allowed: String,
    },
    /// The work went beyond the budget.
    #[error(
        "the basins were stopped after {steps} solver steps with {done} of {cells} initial conditions classified: the work budget is {budget} steps (solver.max_steps); use fewer initial conditions (--x0/--v0) or mesh periods each (--max-periods), or raise solver.max_steps"
    )]
    Budget {
        /// Steps taken.
        steps: u64,
        /// Initial conditions classified.
        done: usize,
        /// All initial conditions.
        cells: usize,
        /// The budget.
        budget: u64,
    },
    /// The parameter family refuses a value.
    #[error(transparent)]
    Family(#[from] crate::orbit::family::FamilyError),
    /// The equation's parameters are invalid.
    #[error("{0}")]
    Params(String),
    /// Cancelled.
    #[error("cancelled")]
    Cancelled,
}

/// Check a request before any work.
pub fn validate(spec: &BasinSpec) -> Result<(), BasinError> {
    let bad = |flag, value: String, allowed: &str| {
        Err(BasinError::Setting {
            flag,
            value,
            allowed: allowed.to_string(),
        })
    };
    for (flag, r) in [("--x0", spec.x0), ("--v0", spec.v0)] {
        let text = format!("{}:{}:{}", r.0, r.1, r.2);
        if !(r.0.is_finite() && r.1.is_finite()) || (r.0 == r.1 && r.2 > 1) {
            return bad(flag, text, "FROM:TO:N with two different finite values");
        }
        if !(GRID[0]..=GRID[1]).contains(&r.2) {
            return bad(flag, text, "N an integer in [1, 1000]");
        }
    }
    if !(MAX_PERIODS[0]..=MAX_PERIODS[1]).contains(&spec.max_periods) {
        let allowed = format!("an integer in [{}, {}]", MAX_PERIODS[0], MAX_PERIODS[1]);
        return bad("--max-periods", spec.max_periods.to_string(), &allowed);
    }
    if !(1..=MAX_PERIOD.min(64)).contains(&spec.max_period) {
        return bad(
            "--max-period",
            spec.max_period.to_string(),
            "an integer in [1, 64]",
        );
    }
    let h = spec.recurrence_cell;
    if !(h[0] > 0.0 && h[1] > 0.0 && h[0].is_finite() && h[1].is_finite()) {
        return bad("recurrence cell", format!("{h:?}"), "two positive sizes");
    }
    if !(1..=100_000).contains(&spec.recurrences) {
        return bad(
            "recurrences",
            spec.recurrences.to_string(),
            "an integer in [1, 100000]",
        );
    }
    Ok(())
}
