//! Pseudo-arclength continuation of periodic orbits in one parameter, with
//! detection and location of folds (LP), period doublings (PD), Neimark–Sacker
//! points (NS) and grazing, and branch switching at a PD onto the doubled orbit.
//!
//! # Conventions
//!
//! * Unknowns `u = (x, v, s)` with the scaled parameter `s = (λ − from)/L`,
//!   `L = |to − from|`; arclength, steps and tangents are measured in `u`.
//! * Equations: `F(u) = P^p(x, v; λ) − (x, v) = 0` ([`super::shooting`]) plus
//!   the pseudo-arclength condition `t·(u − u_pred) = 0` of the corrector.
//!   `∂F/∂(x, v) = M − I` is exact (tangent flow); `∂F/∂s` is a forward
//!   difference with step `1e-7` in `s`.
//! * Test functions along the branch, evaluated at every point:
//!   `det(M − I)` (LP: a real multiplier through +1), `det(M + I)` (PD: through
//!   −1), `det M − 1` while the pair is complex (NS), and the number of contact
//!   crossings per orbit (grazing: it changes where the orbit touches
//!   `x = ±β_b` tangentially). A sign (count) change between two points is
//!   located by the secant (bisection) method on the step length from the
//!   earlier point, to `locate_tol · L` in λ.
//! * A PD of a period-`p` branch with `2p ≤` [`MAX_PERIOD`] starts a branch of
//!   period `2p` (when `switch_branches`): predictor `u* + ds₀ (e, 0)` with
//!   `e` the eigenvector of μ = −1, corrected on `P^{2p}`.
//! * A branch ends when λ leaves `[min(from, to), max(from, to)]` (or the
//!   wider `bounds`, so that a start inside a range follows a fold back past
//!   `from` to the other end), after
//!   `max_points`, when the corrector fails at the smallest step, or when the
//!   family refuses a value; the reason is recorded and the points so far kept.
//!
//! One concept per file: `types` the settings and results, `corrector` the
//! shooting equations and Newton's method on them, `predictor` one step
//! along the branch and how it ends at the range, `special` the test
//! functions and the location of special points, `switching` the start of
//! the doubled branch at a PD, `driver` the branches in order, `cascade`
//! the chain of PDs with its interval ratios.

mod cascade;
mod corrector;
mod driver;
mod predictor;
mod run;
mod special;
mod switching;
mod types;

pub use cascade::{Cascade, CascadeStep, cascade};
pub use driver::continuation;
pub use types::{
    Branch, BranchPoint, Continuation, ContinuationError, ContinuationSettings, SpecialKind,
    SpecialPoint,
};
