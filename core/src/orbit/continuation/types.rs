//! The settings and results of a continuation: branches, their points,
//! special points and the errors that keep one from starting.

use serde::Serialize;

use crate::analysis::ImpactClass;
use crate::orbit::family::FamilyError;
use crate::orbit::floquet::Complex;
use crate::orbit::shooting::{MAX_PERIOD, ShootingError, ShootingOptions};

/// Continuation settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuationSettings {
    /// First parameter value (the start).
    pub from: f64,
    /// Parameter value to continue toward.
    pub to: f64,
    /// The interval the branches may run in, when wider than `[from, to]`
    /// (it is widened to contain both): a start inside it follows a branch that
    /// folds back past `from` to the far end. `None`: `[from, to]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bounds: Option<[f64; 2]>,
    /// Period of the starting orbit, mesh periods.
    pub period: usize,
    /// Starting guess `[x, v]`; `None` runs a transient from the static equilibrium.
    pub start: Option<[f64; 2]>,
    /// Mesh periods of the transient before the first Newton solve.
    pub transient_periods: usize,
    /// Initial step in scaled arclength.
    pub ds: f64,
    /// Smallest step before giving up.
    pub ds_min: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Most points per branch.
    pub max_points: usize,
    /// Start the doubled branch at each PD.
    pub switch_branches: bool,
    /// Most branches in all.
    pub max_branches: usize,
    /// Longest period a doubled branch is started at (at most
    /// [`MAX_PERIOD`]; written only when lower).
    #[serde(skip_serializing_if = "is_max_period")]
    pub max_period: usize,
    /// Location tolerance of special points, relative to `L`.
    pub locate_tol: f64,
    /// Shooting settings.
    pub shooting: ShootingOptions,
}

impl Default for ContinuationSettings {
    fn default() -> Self {
        ContinuationSettings {
            from: 0.0,
            to: 1.0,
            bounds: None,
            period: 1,
            start: None,
            transient_periods: 300,
            ds: 0.01,
            ds_min: 1e-7,
            ds_max: 0.02,
            max_points: 3000,
            switch_branches: true,
            max_branches: 16,
            max_period: MAX_PERIOD,
            locate_tol: 1e-9,
            shooting: ShootingOptions::default(),
        }
    }
}

impl ContinuationSettings {
    /// The interval `[lo, hi]` the branches run in: `bounds` when set,
    /// otherwise `[min(from, to), max(from, to)]`.
    pub fn range(&self) -> (f64, f64) {
        let (lo, hi) = (self.from.min(self.to), self.from.max(self.to));
        match self.bounds {
            Some([a, b]) => (lo.min(a.min(b)), hi.max(a.max(b))),
            None => (lo, hi),
        }
    }
}

fn is_max_period(p: &usize) -> bool {
    *p == MAX_PERIOD
}

/// Kind of a special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SpecialKind {
    /// Fold (limit point), μ = +1.
    #[serde(rename = "LP")]
    Fold,
    /// Period doubling (flip), μ = −1.
    #[serde(rename = "PD")]
    PeriodDoubling,
    /// Neimark–Sacker, complex pair on |μ| = 1.
    #[serde(rename = "NS")]
    NeimarkSacker,
    /// Grazing: the orbit touches a contact surface; the impact pattern changes.
    #[serde(rename = "GR")]
    Grazing,
}

impl SpecialKind {
    /// `LP`, `PD`, `NS` or `GR`.
    pub fn label(self) -> &'static str {
        match self {
            SpecialKind::Fold => "LP",
            SpecialKind::PeriodDoubling => "PD",
            SpecialKind::NeimarkSacker => "NS",
            SpecialKind::Grazing => "GR",
        }
    }
}

/// One computed orbit of a branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPoint {
    /// Parameter value λ.
    pub value: f64,
    /// Orbit point at phase 0, `[x, v]`.
    pub y: [f64; 2],
    /// Floquet multipliers `[re, im]`, decreasing modulus.
    pub multipliers: [Complex; 2],
    /// Floquet exponents per unit τ.
    pub exponents: [f64; 2],
    /// All |μ| < 1.
    pub stable: bool,
    /// Impact class of the orbit.
    pub impact: ImpactClass,
    /// Contact crossings per orbit `[+β_b, −β_b]`.
    pub crossings: [u64; 2],
    /// Smallest and largest x on the orbit.
    pub x_range: [f64; 2],
    /// x of the orbit's `p` stroboscopic points.
    pub poincare_x: Vec<f64>,
    /// Special-point label, if this point is one.
    pub label: Option<SpecialKind>,
    /// Turning points `[phase, x]` of the orbit (extrema of x, exact; the
    /// phase τ/(pT) in (0, 1]), from which `crossings`, `x_range` and
    /// `impact` are computed.
    #[serde(skip)]
    pub turning: Vec<[f64; 2]>,
    /// Monodromy matrix (row-major), for the test functions.
    #[serde(skip)]
    pub monodromy: [[f64; 2]; 2],
}

/// A special point, located.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpecialPoint {
    /// Kind.
    pub kind: SpecialKind,
    /// Branch index.
    pub branch: usize,
    /// Period of the branch.
    pub period: usize,
    /// Parameter value.
    pub value: f64,
    /// Orbit point `[x, v]`.
    pub y: [f64; 2],
    /// Multipliers there.
    pub multipliers: [Complex; 2],
    /// Width of the final bracket in λ.
    pub bracket: f64,
}

/// One continued branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Branch {
    /// Index in [`Continuation::branches`].
    pub index: usize,
    /// Period, mesh periods.
    pub period: usize,
    /// Branch it was switched from (at a PD), if any.
    pub parent: Option<usize>,
    /// Parameter value of that PD.
    pub origin: Option<f64>,
    /// Points in continuation order.
    pub points: Vec<BranchPoint>,
    /// Why the branch ended.
    pub end: String,
}

/// The result of a continuation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Continuation {
    /// The continuation parameter.
    pub key: String,
    /// Settings used.
    pub settings: ContinuationSettings,
    /// Branches, the first from the start.
    pub branches: Vec<Branch>,
    /// Special points of all branches, in the order found.
    pub special: Vec<SpecialPoint>,
    /// Accepted solver steps in all.
    pub solver_steps: u64,
    /// Minimal period of the converged starting orbit, the period branch 0
    /// is continued at (it divides `settings.period`).
    pub start_period: usize,
    /// Why the start period differs from the one asked for, if it does.
    pub note: Option<String>,
}

/// Why a continuation could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContinuationError {
    /// The family refuses a value.
    #[error(transparent)]
    Family(#[from] FamilyError),
    /// A setting is out of range.
    #[error("continuation setting {field} = {value} is not allowed: expected {allowed}")]
    Setting {
        /// Setting.
        field: &'static str,
        /// Value given.
        value: String,
        /// Allowed range.
        allowed: &'static str,
    },
    /// No orbit at the start.
    #[error("no period-{period} orbit at {key} = {value}: {source}")]
    Start {
        /// Key.
        key: String,
        /// Value.
        value: f64,
        /// Period sought.
        period: usize,
        /// Cause.
        #[source]
        source: ShootingError,
    },
    /// The first tangent could not be computed.
    #[error("no tangent to the branch at {key} = {value}: {message}")]
    Tangent {
        /// Key.
        key: String,
        /// Value.
        value: f64,
        /// Cause.
        message: String,
    },
    /// Cancelled; the branches so far are kept.
    #[error("continuation cancelled")]
    Cancelled(Box<Continuation>),
}
