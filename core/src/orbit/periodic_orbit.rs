//! A periodic orbit as shooting returns it: its stroboscopic points, the
//! monodromy matrix, the Floquet data, what it touches and the segments of
//! its multiple shooting (see [`super::shooting`] for the conventions).

use serde::Serialize;

use crate::analysis::ImpactClass;
use crate::orbit::floquet::Floquet;
use crate::orbit::segments::Segments;
use crate::orbit::shooting_options::residual;
use crate::solver::SolverStats;

/// A periodic orbit with its Floquet data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeriodicOrbit {
    /// Period in mesh periods.
    pub period: usize,
    /// The orbit's point at phase 0, `[x, v]`.
    pub y: [f64; 2],
    /// All `p` stroboscopic points of the orbit (the last is `y`).
    pub points: Vec<[f64; 2]>,
    /// Monodromy matrix `∂P^p/∂y` at `y`, row-major.
    pub monodromy: [[f64; 2]; 2],
    /// Multipliers, exponents and stability.
    pub floquet: Floquet,
    /// Which flanks the orbit touches.
    pub impact: ImpactClass,
    /// Contact crossings per orbit, `[+β_b, −β_b]`.
    pub crossings: [u64; 2],
    /// Smallest and largest x on the orbit.
    pub x_range: [f64; 2],
    /// Final scaled residual of Newton.
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Solver work of the whole search.
    pub stats: SolverStats,
    /// The segments of its multiple shooting (one for single shooting).
    #[serde(skip)]
    pub segments: Segments,
    /// The state at each segment's start (`nodes[0] = y`).
    #[serde(skip)]
    pub nodes: Vec<[f64; 2]>,
}

impl PeriodicOrbit {
    /// The smallest `d` dividing the period with `P^d(y) = y` to `tol`
    /// (a period-2 solution of `P^4(y) = y` is a period-2 orbit).
    pub fn minimal_period(&self, tol: f64) -> usize {
        let p = self.period;
        (1..=p)
            .find(|d| p % d == 0 && residual(self.y, self.points[d - 1]) <= tol)
            .unwrap_or(p)
    }
}
