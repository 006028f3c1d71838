//! The settings, errors and small matrix helpers of shooting, shared by
//! single shooting ([`super::shooting`]), the segments of one orbit
//! ([`super::segments`]) and multiple shooting ([`super::multishoot`]), so
//! that none of them depends on another for them.
//!
//! Conventions: 2×2 matrices row-major; residuals in the scaled max-norm
//! `‖·‖∞ / max(1, ‖y‖∞)` of the shooting's convergence test.

use serde::Serialize;

use crate::dimensionless::ParamError;
use crate::solver::{SolverError, SolverOptions};

/// Largest period `p` (in mesh periods) of an orbit: the longest period the
/// analysis can report from its default record (512 points, 4 repeats).
pub const MAX_PERIOD: usize = 128;

/// Solver and Newton settings of the shooting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShootingOptions {
    /// Relative tolerance of the solver.
    pub rtol: f64,
    /// Absolute tolerance of the solver.
    pub atol: f64,
    /// Newton tolerance on the scaled residual.
    pub tol: f64,
    /// Most Newton iterations.
    pub max_iterations: usize,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        ShootingOptions {
            rtol: 1e-11,
            atol: 1e-13,
            tol: 1e-10,
            max_iterations: 40,
        }
    }
}

impl ShootingOptions {
    /// The solver's settings for the shooting's integrations: these
    /// tolerances, the rest the solver's defaults.
    pub fn solver(&self) -> SolverOptions {
        SolverOptions {
            rtol: self.rtol,
            atol: self.atol,
            ..SolverOptions::default()
        }
    }
}

/// Why no orbit was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShootingError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The period is not in `[1, MAX_PERIOD]`.
    #[error("period {period} is not allowed: expected an integer in [1, {MAX_PERIOD}]")]
    Period {
        /// Requested period.
        period: usize,
    },
    /// Newton did not reach the tolerance.
    #[error(
        "Newton's method did not converge to a period-{period} orbit: residual {residual:.3e} after {iterations} iterations (no orbit near the start)"
    )]
    NoConvergence {
        /// Period sought.
        period: usize,
        /// Iterations taken.
        iterations: usize,
        /// Last scaled residual.
        residual: f64,
    },
    /// `M − I` is singular: a fold (μ = 1) or a non-isolated orbit.
    #[error("the Jacobian M − I is singular (det = {det:.3e}): a multiplier is +1 here")]
    Singular {
        /// det(M − I).
        det: f64,
    },
    /// The trajectory left every bounded region.
    #[error("the trajectory grows without bound (|x| = {x:.3e})")]
    Unbounded {
        /// |x| reached.
        x: f64,
    },
    /// The solver stopped.
    #[error(transparent)]
    Solver(#[from] SolverError),
}

/// `a · b` for 2×2 row-major matrices.
pub fn mat_mul(a: [[f64; 2]; 2], b: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

/// Scaled max-norm residual of `P^p(y) − y`.
pub fn residual(y: [f64; 2], py: [f64; 2]) -> f64 {
    let r = (py[0] - y[0]).abs().max((py[1] - y[1]).abs());
    r / y[0].abs().max(y[1].abs()).max(1.0)
}

/// Newton's method damped by halving, shared by single and multiple shooting:
/// from `start` (a state and its scaled residual), while the residual is over
/// `opts.tol` and at most `opts.max_iterations` times, take the `direction`
/// of the state and try `trial(state, direction, λ)` for λ = 1, ½, ¼, … until
/// its residual is smaller (or λ < 10⁻³); an unbounded trial halves λ too
/// while λ > 10⁻³. Returns the converged state, its residual and the
/// iterations taken, or [`ShootingError::NoConvergence`] for `period`.
pub(crate) fn damped_newton<S, D>(
    start: (S, f64),
    period: usize,
    opts: &ShootingOptions,
    mut direction: impl FnMut(&S) -> Result<D, ShootingError>,
    mut trial: impl FnMut(&S, &D, f64) -> Result<(S, f64), ShootingError>,
) -> Result<(S, f64, usize), ShootingError> {
    let (mut state, mut res) = start;
    for it in 0..=opts.max_iterations {
        if res <= opts.tol {
            return Ok((state, res, it));
        }
        if it == opts.max_iterations {
            break;
        }
        let d = direction(&state)?;
        let mut lambda = 1.0;
        loop {
            match trial(&state, &d, lambda) {
                Ok((next, rt)) if rt < res || lambda < 1e-3 => {
                    state = next;
                    res = rt;
                    break;
                }
                Ok(_) => {}
                Err(ShootingError::Unbounded { .. }) if lambda > 1e-3 => {}
                Err(e) => return Err(e),
            }
            lambda *= 0.5;
        }
    }
    Err(ShootingError::NoConvergence {
        period,
        iterations: opts.max_iterations,
        residual: res,
    })
}
