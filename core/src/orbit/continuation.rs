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
//! * A branch ends when λ leaves `[min(from, to), max(from, to)]`, after
//!   `max_points`, when the corrector fails at the smallest step, or when the
//!   family refuses a value; the reason is recorded and the points so far kept.

use std::sync::atomic::{AtomicBool, Ordering};

use serde::Serialize;

use crate::analysis::ImpactClass;
use crate::orbit::family::{FamilyError, PresetFamily};
use crate::orbit::floquet::{
    Complex, eigenvalues, eigenvector, flip_test, fold_test, modulus, torus_test,
};
use crate::orbit::shooting::{
    MAX_PERIOD, PeriodicOrbit, ShootingError, ShootingOptions, find_orbit, stroboscopic_map,
};
use crate::orbit::turning::{crossings, kind, nearest, turning_points, x_range};

/// Continuation settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuationSettings {
    /// First parameter value (the start).
    pub from: f64,
    /// Parameter value to continue toward.
    pub to: f64,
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
            period: 1,
            start: None,
            transient_periods: 300,
            ds: 0.01,
            ds_min: 1e-7,
            ds_max: 0.02,
            max_points: 3000,
            switch_branches: true,
            max_branches: 16,
            locate_tol: 1e-9,
            shooting: ShootingOptions::default(),
        }
    }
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

/// Most Newton iterations of the corrector. Long orbits with large
/// multipliers (|μ| ~ 10³, period 16 in the chaotic region) stall at a
/// residual a few times the tolerance (the integration error of P^p
/// amplified by |μ|): more iterations do not help there, and the branch ends
/// saying so.
const CORRECTOR_ITERATIONS: usize = 12;

/// A corrected point on a branch, with the data of the step.
#[derive(Debug, Clone)]
struct Solved {
    /// `(x, v, s)`.
    u: [f64; 3],
    point: BranchPoint,
    /// Unit tangent.
    t: [f64; 3],
    iterations: usize,
    steps: u64,
}

/// The orbit data at `u`, `F(u)`, `∂F/∂(x, v, s)` and the solver steps taken.
type Evaluation = (PeriodicOrbit, [f64; 2], [[f64; 3]; 2], u64);

/// What the corrector needs: the family, the scaling and the shooting options.
struct Problem<'a> {
    family: &'a PresetFamily,
    from: f64,
    scale: f64,
    period: usize,
    opts: ShootingOptions,
    cancel: Option<&'a AtomicBool>,
}

/// Why a corrector failed.
#[derive(Debug)]
enum StepFailure {
    /// Newton did not converge (try a shorter step).
    Newton(String),
    /// The family refused λ.
    Family(FamilyError),
    /// Cancelled.
    Cancelled,
}

impl From<ShootingError> for StepFailure {
    fn from(e: ShootingError) -> Self {
        match e {
            ShootingError::Solver(crate::solver::SolverError::Cancelled { .. }) => {
                StepFailure::Cancelled
            }
            e => StepFailure::Newton(e.to_string()),
        }
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    dot(d, d).sqrt()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Solve the 3×3 system `a z = b` (Gaussian elimination, partial pivoting).
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for c in 0..3 {
        let piv = (c..3).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..3 {
            let f = a[r][c] / a[c][c];
            let pivot_row = a[c];
            for (x, y) in a[r].iter_mut().zip(pivot_row).skip(c) {
                *x -= f * y;
            }
            b[r] -= f * b[c];
        }
    }
    let mut z = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|k| a[r][k] * z[k]).sum();
        z[r] = (b[r] - s) / a[r][r];
    }
    z.iter().all(|v| v.is_finite()).then_some(z)
}

impl Problem<'_> {
    fn lambda(&self, s: f64) -> f64 {
        self.from + self.scale * s
    }

    /// `F(u)`, `∂F/∂(x, v, s)` and the orbit data at `u`.
    fn evaluate(&self, u: [f64; 3]) -> Result<Evaluation, StepFailure> {
        if self.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(StepFailure::Cancelled);
        }
        let lam = self.lambda(u[2]);
        let p = self.family.params(lam).map_err(StepFailure::Family)?;
        let y = [u[0], u[1]];
        let map = stroboscopic_map(&p, y, self.period, &self.opts, self.cancel)?;
        let ds = 1e-7;
        let p2 = self
            .family
            .params(self.lambda(u[2] + ds))
            .map_err(StepFailure::Family)?;
        let map2 = stroboscopic_map(&p2, y, self.period, &self.opts, self.cancel)?;
        let f = [map.y[0] - y[0], map.y[1] - y[1]];
        let m = map.monodromy;
        let fs = [(map2.y[0] - map.y[0]) / ds, (map2.y[1] - map.y[1]) / ds];
        let jac = [
            [m[0][0] - 1.0, m[0][1], fs[0]],
            [m[1][0], m[1][1] - 1.0, fs[1]],
        ];
        let steps = map.stats.steps + map2.stats.steps;
        let floquet = crate::orbit::floquet::floquet(m, self.period as f64 * p.period());
        let orbit = PeriodicOrbit {
            period: self.period,
            y,
            points: map.points,
            monodromy: m,
            floquet,
            impact: crate::simulate::impact(
                map.x_range[0],
                map.x_range[1],
                p.backlash,
                map.crossings,
            ),
            crossings: map.crossings,
            x_range: map.x_range,
            residual: crate::orbit::shooting::residual(y, map.y),
            iterations: 0,
            stats: map.stats,
        };
        Ok((orbit, f, jac, steps))
    }

    /// The branch point of `orbit` at `s`, its contact data from the exact
    /// turning points ([`super::turning`]), not from the solver's steps.
    fn exact_point(&self, orbit: &PeriodicOrbit, s: f64) -> Result<BranchPoint, StepFailure> {
        let lam = self.lambda(s);
        let p = self.family.params(lam).map_err(StepFailure::Family)?;
        let turning = turning_points(&p, orbit.y, self.period, &self.opts, self.cancel)?;
        let mut point = to_point(orbit, lam);
        if let Some(r) = x_range(&turning) {
            point.x_range = r;
        }
        point.crossings = crossings(&turning, p.backlash);
        // Phases in (0, 1] of the orbit, comparable across values of ω.
        let period_tau = self.period as f64 * p.period();
        let turning = turning
            .into_iter()
            .map(|[t, x]| [t / period_tau, x])
            .collect();
        point.impact = crate::simulate::impact(
            point.x_range[0],
            point.x_range[1],
            p.backlash,
            point.crossings,
        );
        point.turning = turning;
        Ok(point)
    }

    /// Newton on `F(u) = 0`, `t·(u − u_pred) = 0`.
    fn correct(
        &self,
        u_pred: [f64; 3],
        t: [f64; 3],
        t_prev: [f64; 3],
    ) -> Result<Solved, StepFailure> {
        let mut u = u_pred;
        let mut steps = 0;
        let mut residual = f64::NAN;
        for it in 0..CORRECTOR_ITERATIONS {
            let (orbit, f, jac, st) = self.evaluate(u)?;
            steps += st;
            residual = orbit.residual;
            let g = dot(t, [u[0] - u_pred[0], u[1] - u_pred[1], u[2] - u_pred[2]]);
            if orbit.residual <= self.opts.tol && g.abs() <= 1e-10 {
                let mut tn = unit(cross(jac[0], jac[1]));
                if dot(tn, t_prev) < 0.0 {
                    tn = [-tn[0], -tn[1], -tn[2]];
                }
                let point = self.exact_point(&orbit, u[2])?;
                return Ok(Solved {
                    u,
                    point,
                    t: tn,
                    iterations: it,
                    steps,
                });
            }
            let a = [jac[0], jac[1], t];
            let d = solve3(a, [-f[0], -f[1], -g])
                .ok_or_else(|| StepFailure::Newton("singular corrector Jacobian".into()))?;
            let size = d[0].abs().max(d[1].abs()).max(d[2].abs());
            if !size.is_finite() || size > 0.5 {
                return Err(StepFailure::Newton(format!(
                    "corrector step {size:.3e} too large"
                )));
            }
            u = [u[0] + d[0], u[1] + d[1], u[2] + d[2]];
        }
        Err(StepFailure::Newton(format!(
            "the corrector did not converge in {CORRECTOR_ITERATIONS} iterations: residual {residual:.1e}, tolerance {:.0e}",
            self.opts.tol
        )))
    }
}

fn to_point(o: &PeriodicOrbit, value: f64) -> BranchPoint {
    BranchPoint {
        value,
        y: o.y,
        multipliers: o.floquet.multipliers,
        exponents: o.floquet.exponents,
        stable: o.floquet.stable,
        impact: o.impact,
        crossings: o.crossings,
        x_range: o.x_range,
        poincare_x: o.points.iter().map(|q| q[0]).collect(),
        label: None,
        turning: Vec::new(),
        monodromy: o.monodromy,
    }
}

/// Test-function values of a point, in [`SpecialKind`] order (grazing = crossings).
fn tests_of(p: &BranchPoint) -> [Option<f64>; 3] {
    let m = p.monodromy;
    [Some(fold_test(m)), Some(flip_test(m)), torus_test(m)]
}

const KINDS: [SpecialKind; 3] = [
    SpecialKind::Fold,
    SpecialKind::PeriodDoubling,
    SpecialKind::NeimarkSacker,
];

/// A branch to be continued: its first point and tangent.
struct Seed {
    period: usize,
    parent: Option<usize>,
    origin: Option<f64>,
    first: Solved,
}

/// What one branch produced.
struct BranchRun {
    branch: Branch,
    special: Vec<SpecialPoint>,
    seeds: Vec<Seed>,
    steps: u64,
    cancelled: bool,
    /// The seed's point and tangent (to recognise a closed branch).
    first: ([f64; 3], [f64; 3]),
    /// The branch was switched onto at a PD (it may rejoin its parent).
    doubled: bool,
}

/// Continue periodic orbits of `family` from `settings.from` toward `settings.to`.
pub fn continuation(
    family: &PresetFamily,
    settings: &ContinuationSettings,
    cancel: Option<&AtomicBool>,
) -> Result<Continuation, ContinuationError> {
    check_settings(settings)?;
    let s = settings;
    let p0 = family.params(s.from)?;
    let start_err = |source| ContinuationError::Start {
        key: family.key().to_string(),
        value: s.from,
        period: s.period,
        source,
    };
    let guess = match s.start {
        Some(y) => y,
        None => {
            crate::orbit::settle::settle(&p0, s.transient_periods, cancel).map_err(start_err)?
        }
    };
    let orbit = find_orbit(&p0, guess, s.period, &s.shooting, cancel).map_err(start_err)?;
    let (orbit, note) = minimal_start(&p0, orbit, &s.shooting, cancel, family.key(), s.from);
    let period = orbit.period;
    let first = match first_point(&problem(family, s, period, cancel), &orbit, s) {
        Ok(f) => f,
        Err(StepFailure::Cancelled) => {
            return Err(ContinuationError::Cancelled(Box::new(empty(family, s))));
        }
        Err(StepFailure::Family(e)) => return Err(e.into()),
        Err(StepFailure::Newton(message)) => {
            return Err(ContinuationError::Tangent {
                key: family.key().to_string(),
                value: s.from,
                message,
            });
        }
    };
    let mut out = empty(family, s);
    out.solver_steps = orbit.stats.steps;
    out.start_period = period;
    out.note = note;
    let mut queue = std::collections::VecDeque::from([Seed {
        period,
        parent: None,
        origin: None,
        first,
    }]);
    while let Some(seed) = queue.pop_front() {
        if out.branches.len() >= s.max_branches {
            break;
        }
        let index = out.branches.len();
        let run = run_branch(family, s, cancel, seed, index);
        out.solver_steps += run.steps;
        out.branches.push(run.branch);
        out.special.extend(run.special);
        if run.cancelled {
            return Err(ContinuationError::Cancelled(Box::new(out)));
        }
        queue.extend(run.seeds);
    }
    Ok(out)
}

/// The first branch point at the orbit, with the tangent pointing toward `to`.
fn first_point(
    prob: &Problem,
    orbit: &PeriodicOrbit,
    s: &ContinuationSettings,
) -> Result<Solved, StepFailure> {
    let u0 = [orbit.y[0], orbit.y[1], 0.0];
    let (o, _, jac, steps) = prob.evaluate(u0)?;
    let mut t = unit(cross(jac[0], jac[1]));
    if t[2] * (s.to - s.from) < 0.0 {
        t = [-t[0], -t[1], -t[2]];
    }
    Ok(Solved {
        u: u0,
        point: prob.exact_point(&o, 0.0)?,
        t,
        iterations: 0,
        steps,
    })
}

/// The orbit at its minimal period: a solution of `P^p(y) = y` that is a
/// fixed point of `P^d` for a divisor `d < p` (confirmed by Newton on `P^d`)
/// is continued as the period-`d` orbit, so that its special points are
/// labelled from the multipliers of `P^d` (a fold of `P` is also a zero of
/// `det(DP^{2} − I)` and would pass for a period doubling). The note says so.
fn minimal_start(
    p: &crate::dimensionless::DimensionlessParams,
    orbit: PeriodicOrbit,
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
    key: &str,
    value: f64,
) -> (PeriodicOrbit, Option<String>) {
    let n = orbit.period;
    for d in (1..n).filter(|d| n % d == 0) {
        let gap = crate::orbit::shooting::residual(orbit.y, orbit.points[d - 1]);
        if gap > 1e-6 {
            continue;
        }
        let Ok(o) = find_orbit(p, orbit.y, d, opts, cancel) else {
            continue;
        };
        if crate::orbit::shooting::residual(orbit.y, o.y) <= 1e-7 {
            let note = format!(
                "the period-{n} start at {key} = {value} converged onto an orbit of minimal period {d} (|P^{d}(y) − y| = {gap:.1e}): continued at period {d}"
            );
            return (o, Some(note));
        }
    }
    (orbit, None)
}

fn empty(family: &PresetFamily, s: &ContinuationSettings) -> Continuation {
    Continuation {
        key: family.key().to_string(),
        settings: s.clone(),
        branches: Vec::new(),
        special: Vec::new(),
        solver_steps: 0,
        start_period: s.period,
        note: None,
    }
}

fn check_settings(s: &ContinuationSettings) -> Result<(), ContinuationError> {
    let bad = |field, value: String, allowed| {
        Err(ContinuationError::Setting {
            field,
            value,
            allowed,
        })
    };
    if !(s.from.is_finite() && s.to.is_finite() && s.from != s.to) {
        return bad(
            "to",
            format!("{} (from {})", s.to, s.from),
            "a finite value other than from",
        );
    }
    if !(1..=MAX_PERIOD).contains(&s.period) {
        return bad("period", s.period.to_string(), "an integer in [1, 32]");
    }
    if let Some(y) = s.start
        && !(y[0].is_finite() && y[1].is_finite())
    {
        return bad("start", format!("{y:?}"), "two finite numbers x,v");
    }
    if !(s.ds_min > 0.0 && s.ds_min <= s.ds && s.ds <= s.ds_max && s.ds_max <= 0.5) {
        return bad("ds", s.ds.to_string(), "0 < ds_min <= ds <= ds_max <= 0.5");
    }
    if s.max_points < 2 || s.max_branches < 1 {
        return bad(
            "max_points",
            s.max_points.to_string(),
            ">= 2 (and max_branches >= 1)",
        );
    }
    Ok(())
}

fn problem<'a>(
    family: &'a PresetFamily,
    s: &ContinuationSettings,
    period: usize,
    cancel: Option<&'a AtomicBool>,
) -> Problem<'a> {
    Problem {
        family,
        from: s.from,
        scale: (s.to - s.from).abs(),
        period,
        opts: s.shooting,
        cancel,
    }
}

/// Continue one branch from its seed until it ends.
fn run_branch(
    family: &PresetFamily,
    s: &ContinuationSettings,
    cancel: Option<&AtomicBool>,
    seed: Seed,
    index: usize,
) -> BranchRun {
    let prob = problem(family, s, seed.period, cancel);
    let mut run = BranchRun {
        branch: Branch {
            index,
            period: seed.period,
            parent: seed.parent,
            origin: seed.origin,
            points: vec![seed.first.point.clone()],
            end: String::new(),
        },
        special: Vec::new(),
        seeds: Vec::new(),
        steps: seed.first.steps,
        cancelled: false,
        first: (seed.first.u, seed.first.t),
        doubled: seed.parent.is_some(),
    };
    let mut cur = seed.first;
    let mut ds = s.ds;
    run.branch.end = loop {
        if run.branch.points.len() >= s.max_points {
            break format!(
                "stopped at {} = {}: {} points computed (the limit max_points)",
                family.key(),
                cur.point.value,
                s.max_points
            );
        }
        let (next, sigma, last) = match step(&prob, s, &cur, &mut ds) {
            Step::Accepted(n) => (*n, ds, None),
            Step::Last(n, sigma, reason) => (*n, sigma, Some(reason)),
            Step::Retry => continue,
            Step::End(reason) => break reason,
            Step::Cancelled => {
                run.cancelled = true;
                break "cancelled".into();
            }
        };
        run.steps += next.steps;
        if let Some(reason) = accept(&prob, s, &cur, &next, sigma, &mut run) {
            break reason;
        }
        if let Some(reason) = last {
            break reason;
        }
        if next.iterations <= 2 {
            ds = (ds * 1.5).min(s.ds_max);
        } else if next.iterations >= 5 {
            ds = (ds * 0.6).max(s.ds_min);
        }
        cur = next;
    };
    run
}

/// Detect special points between `cur` and `next` (a step `sigma`), then add
/// `next` to the branch; `Some(reason)` when the branch ends there.
fn accept(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    next: &Solved,
    sigma: f64,
    run: &mut BranchRun,
) -> Option<String> {
    match detect(prob, s, cur, next, sigma, run) {
        Err(()) => {
            run.cancelled = true;
            return Some("cancelled".into());
        }
        Ok(Some(reason)) => return Some(reason),
        Ok(None) => {}
    }
    let (key, lam) = (prob.family.key(), next.point.value);
    if run.doubled && half_period_gap(&next.point, prob.period) < 1e-7 {
        let half = prob.period / 2;
        return Some(format!("rejoined the period-{half} orbit ({key} = {lam})"));
    }
    run.branch.points.push(next.point.clone());
    if run.branch.points.len() > 5
        && dist(next.u, run.first.0) < sigma.max(1e-4)
        && dot(next.t, run.first.1) > 0.0
    {
        return Some(format!(
            "the branch closed on itself (an isola) at {key} = {lam}"
        ));
    }
    None
}

/// The outcome of one predictor–corrector step.
enum Step {
    /// A new point.
    Accepted(Box<Solved>),
    /// The last point, exactly on an end of the range, the step length that
    /// reached it and why the branch ends there.
    Last(Box<Solved>, f64, String),
    /// The step was halved; try again.
    Retry,
    /// The branch ends, for this reason.
    End(String),
    /// Cancelled.
    Cancelled,
}

/// Halve the step; below `ds_min` the branch ends, stopped at `value` for `why`.
fn halve(prob: &Problem, s: &ContinuationSettings, ds: &mut f64, value: f64, why: &str) -> Step {
    *ds *= 0.5;
    if *ds < s.ds_min {
        Step::End(format!(
            "stopped at {} = {value}: {why} (at the smallest step {:e})",
            prob.family.key(),
            s.ds_min
        ))
    } else {
        Step::Retry
    }
}

/// One predictor–corrector step of size `ds` from `cur`; halves `ds` on
/// failure. A step that would leave `[from, to]` lands exactly on its end.
fn step(prob: &Problem, s: &ContinuationSettings, cur: &Solved, ds: &mut f64) -> Step {
    let (lo, hi) = (s.from.min(s.to), s.from.max(s.to));
    let pred = add(cur.u, *ds, cur.t);
    let lam_pred = prob.lambda(pred[2]);
    let edge = |lam: f64| if lam > hi { hi } else { lo };
    if lam_pred < lo || lam_pred > hi {
        return land(prob, s, cur, ds, edge(lam_pred));
    }
    let value = cur.point.value;
    let next = match prob.correct(pred, cur.t, cur.t) {
        Ok(n) => n,
        Err(StepFailure::Cancelled) => return Step::Cancelled,
        Err(StepFailure::Newton(m)) => {
            let mu = modulus(cur.point.multipliers[0]);
            let why = format!("{m} (largest multiplier |μ| = {mu:.3e} at the last point)");
            return halve(prob, s, ds, value, &why);
        }
        Err(StepFailure::Family(e)) => {
            let why = format!("the branch leaves the parameter range: {e}");
            return halve(prob, s, ds, value, &why);
        }
    };
    // A corrector that wandered far from the predictor, or a tangent that
    // turned sharply, may have jumped to another branch: shorter step.
    if dist(next.u, pred) > 0.5 * *ds + 1e-9 || dot(next.t, cur.t) < 0.9 {
        return halve(prob, s, ds, value, "the branch turns too sharply");
    }
    if next.point.value < lo || next.point.value > hi {
        return land(prob, s, cur, ds, edge(next.point.value));
    }
    Step::Accepted(Box::new(next))
}

/// The last point of the branch, exactly at `λ = edge` (an end of the
/// range): the predictor where the tangent reaches `edge`, corrected with λ
/// held there. On failure the step is halved, so the branch approaches the
/// end with shorter steps and tries again.
fn land(prob: &Problem, s: &ContinuationSettings, cur: &Solved, ds: &mut f64, edge: f64) -> Step {
    let (lo, hi) = (s.from.min(s.to), s.from.max(s.to));
    let key = prob.family.key();
    let value = cur.point.value;
    let s_edge = (edge - prob.from) / prob.scale;
    let sigma = (s_edge - cur.u[2]) / cur.t[2];
    if !(sigma.is_finite() && sigma >= 0.0 && sigma <= 1.5 * *ds) {
        return halve(
            prob,
            s,
            ds,
            value,
            &format!("the branch does not reach {edge}"),
        );
    }
    let mut pred = add(cur.u, sigma, cur.t);
    pred[2] = s_edge;
    let which = if edge == s.to { "end" } else { "start" };
    match prob.correct(pred, [0.0, 0.0, 1.0], cur.t) {
        Ok(n) if dist(n.u, pred) <= 0.5 * sigma.max(*ds) + 1e-9 && dot(n.t, cur.t) >= 0.9 => {
            let reason = format!("reached {key} = {edge}, the {which} of the range [{lo}, {hi}]");
            Step::Last(Box::new(n), sigma, reason)
        }
        Err(StepFailure::Cancelled) => Step::Cancelled,
        _ => halve(
            prob,
            s,
            ds,
            value,
            &format!("the corrector could not land on {edge}"),
        ),
    }
}

fn add(u: [f64; 3], ds: f64, t: [f64; 3]) -> [f64; 3] {
    [u[0] + ds * t[0], u[1] + ds * t[1], u[2] + ds * t[2]]
}

/// Test functions between `cur` and `next` (one step `ds`): locate every sign
/// change (and impact-pattern change), label it, and seed doubled branches.
fn detect(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    next: &Solved,
    ds: f64,
    run: &mut BranchRun,
) -> Result<Option<String>, ()> {
    let (a, b) = (tests_of(&cur.point), tests_of(&next.point));
    for i in 0..3 {
        let (Some(ta), Some(tb)) = (a[i], b[i]) else {
            continue;
        };
        if ta.signum() == tb.signum() || ta == 0.0 {
            continue;
        }
        let found = match locate(prob, s, cur, ds, |p| tests_of(p)[i].unwrap_or(f64::NAN), ta) {
            Ok(f) => f,
            Err(StepFailure::Cancelled) => return Err(()),
            Err(_) => continue,
        };
        if KINDS[i] == SpecialKind::Fold && half_period_gap(&found.0.point, prob.period) < 1e-3 {
            // det(M − I) of a doubled orbit vanishes where it meets the
            // period-p/2 orbit again (the pitchfork of P^p at the parent's PD).
            return Ok(Some(format!(
                "rejoined the period-{} orbit at its period doubling ({} = {})",
                prob.period / 2,
                prob.family.key(),
                found.0.point.value
            )));
        }
        record(prob, s, found, KINDS[i], run);
    }
    if cur.point.crossings != next.point.crossings {
        match locate_grazing(prob, s, cur, next, ds) {
            Ok(Some(found)) => record(prob, s, found, SpecialKind::Grazing, run),
            Err(StepFailure::Cancelled) => return Err(()),
            _ => {}
        }
    }
    Ok(None)
}

/// `|x(pT/2) − x(0)|` of a point of an even-period branch (∞ for odd periods):
/// 0 when the orbit is really of half the period.
fn half_period_gap(p: &BranchPoint, period: usize) -> f64 {
    if period % 2 != 0 {
        return f64::INFINITY;
    }
    p.poincare_x.get(period / 2 - 1).map_or(f64::INFINITY, |x| {
        (x - p.y[0]).abs() / p.y[0].abs().max(1.0)
    })
}

/// Store a located special point on the branch and seed the doubled branch at a PD.
fn record(
    prob: &Problem,
    s: &ContinuationSettings,
    found: (Solved, f64),
    kind: SpecialKind,
    run: &mut BranchRun,
) {
    let (sol, bracket) = found;
    let duplicate = run.special.iter().any(|q| {
        // The same point again (possibly another phase of the same orbit).
        q.kind == kind && (q.value - sol.point.value).abs() <= 1e-7 * prob.scale
    });
    if duplicate {
        return;
    }
    let mut point = sol.point.clone();
    point.label = Some(kind);
    run.special.push(SpecialPoint {
        kind,
        branch: run.branch.index,
        period: prob.period,
        value: point.value,
        y: point.y,
        multipliers: point.multipliers,
        bracket,
    });
    run.branch.points.push(point);
    if kind == SpecialKind::PeriodDoubling && s.switch_branches && 2 * prob.period <= MAX_PERIOD {
        if let Some(seed) = switch_at_pd(prob, &sol, run.branch.index) {
            run.seeds.push(seed);
        }
    }
}

/// Corrected point at step `sigma` from `cur` along its tangent.
fn at_step(prob: &Problem, cur: &Solved, sigma: f64) -> Result<Solved, StepFailure> {
    prob.correct(add(cur.u, sigma, cur.t), cur.t, cur.t)
}

/// Illinois (regula falsi) on the step length for a zero of `test` in `(0, ds)`.
fn locate(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    ds: f64,
    test: impl Fn(&BranchPoint) -> f64,
    t0: f64,
) -> Result<(Solved, f64), StepFailure> {
    let (mut a, mut fa, mut sa) = (0.0, t0, cur.clone());
    let mut b = ds;
    let mut sb = at_step(prob, cur, b)?;
    let mut fb = test(&sb.point);
    let mut side = 0i8;
    for _ in 0..60 {
        let width = (sb.point.value - sa.point.value).abs();
        if width <= s.locate_tol * prob.scale && (b - a) <= 1e-7 {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let sc = at_step(prob, cur, c)?;
        let fc = test(&sc.point);
        if fc.signum() == fb.signum() {
            (b, fb, sb) = (c, fc, sc);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            (a, fa, sa) = (c, fc, sc);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    let width = (sb.point.value - sa.point.value).abs();
    Ok(if fa.abs() < fb.abs() {
        (sa, width)
    } else {
        (sb, width)
    })
}

/// Locate the grazing between `cur` and `next` (a step `ds`), whose contact
/// crossings differ. When exactly one turning point moved across `±β_b`, it
/// is followed (same kind, nearest phase) and `x_i − level`, a smooth
/// function of the step, is solved by [`locate`]: the grazing is where the
/// extremum equals `±β_b`, to the location tolerance. Otherwise: bisection
/// on the change of the crossing counts.
fn locate_grazing(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    next: &Solved,
    ds: f64,
) -> Result<Option<(Solved, f64)>, StepFailure> {
    let beta = prob
        .family
        .params(cur.point.value)
        .map_err(StepFailure::Family)?
        .backlash;
    if let Some((phase, k, level)) = grazing_turn(&cur.point, &next.point, beta) {
        let test =
            |p: &BranchPoint| nearest(&p.turning, phase, k, 1.0).map_or(f64::NAN, |x| x - level);
        let t0 = test(&cur.point);
        if t0 * test(&next.point) < 0.0 {
            return locate(prob, s, cur, ds, test, t0).map(Some);
        }
    }
    let (mut a, mut b) = (0.0, ds);
    let (mut sa, mut sb) = (cur.clone(), next.clone());
    for _ in 0..50 {
        if (sb.point.value - sa.point.value).abs() <= s.locate_tol * prob.scale || b - a <= 1e-9 {
            break;
        }
        let c = 0.5 * (a + b);
        let sc = at_step(prob, cur, c)?;
        if sc.point.crossings == cur.point.crossings {
            (a, sa) = (c, sc);
        } else {
            (b, sb) = (c, sc);
        }
    }
    let width = (sb.point.value - sa.point.value).abs();
    Ok(Some((sb, width)))
}

/// The one turning point of `a` (phase, kind, level) whose match in `b` lies
/// on the other side of `+β_b` or `−β_b`; `None` when there is not exactly one.
fn grazing_turn(a: &BranchPoint, b: &BranchPoint, beta: f64) -> Option<(f64, f64, f64)> {
    let mut found = Vec::new();
    for (i, q) in a.turning.iter().enumerate() {
        let k = kind(&a.turning, i);
        let Some(xb) = nearest(&b.turning, q[0], k, 1.0) else {
            continue;
        };
        for level in [beta, -beta] {
            if (q[1] - level) * (xb - level) < 0.0 {
                found.push((q[0], k, level));
            }
        }
    }
    (found.len() == 1).then(|| found[0])
}

/// The first point of the doubled branch at the PD `pd`, with its tangent.
fn switch_at_pd(prob: &Problem, pd: &Solved, parent: usize) -> Option<Seed> {
    let m = pd.point.monodromy;
    let mu = eigenvalues(m);
    let mu_flip = if (mu[0][0] + 1.0).abs() < (mu[1][0] + 1.0).abs() {
        mu[0][0]
    } else {
        mu[1][0]
    };
    let e = eigenvector(m, mu_flip);
    let doubled = Problem {
        family: prob.family,
        from: prob.from,
        scale: prob.scale,
        period: 2 * prob.period,
        opts: prob.opts,
        cancel: prob.cancel,
    };
    let t = [e[0], e[1], 0.0];
    for ds0 in [1e-3, 3e-3, 1e-2, 3e-2] {
        let pred = add(pd.u, ds0, t);
        let Ok(mut sol) = doubled.correct(pred, t, t) else {
            continue;
        };
        // Not the period-p orbit again: P^p moves the point.
        let n = sol.point.poincare_x.len();
        let half = sol.point.poincare_x[n / 2 - 1];
        if (half - sol.point.y[0]).abs() < 0.1 * ds0 * e[0].abs().max(1e-3) {
            continue;
        }
        let away = [sol.u[0] - pd.u[0], sol.u[1] - pd.u[1], sol.u[2] - pd.u[2]];
        if dot(sol.t, away) < 0.0 {
            sol.t = [-sol.t[0], -sol.t[1], -sol.t[2]];
        }
        return Some(Seed {
            period: doubled.period,
            parent: Some(parent),
            origin: Some(pd.point.value),
            first: sol,
        });
    }
    None
}
