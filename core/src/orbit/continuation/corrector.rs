//! The corrector: the shooting equations `P^p(x, v; λ) − (x, v) = 0` with
//! their Jacobian at a point of the scaled unknowns `u = (x, v, s)`, and
//! Newton's method on them with the pseudo-arclength condition.

use std::sync::atomic::{AtomicBool, Ordering};

use super::types::BranchPoint;
use crate::orbit::family::{FamilyError, PresetFamily};
use crate::orbit::shooting::{PeriodicOrbit, ShootingError, ShootingOptions, stroboscopic_map};
use crate::orbit::turning::{crossings, turning_points, x_range};

/// Most Newton iterations of the corrector. Long orbits with large
/// multipliers (|μ| ~ 10³, period 16 in the chaotic region) stall at a
/// residual a few times the tolerance (the integration error of P^p
/// amplified by |μ|): more iterations do not help there, and the branch ends
/// saying so.
pub(super) const CORRECTOR_ITERATIONS: usize = 12;

/// A corrected point on a branch, with the data of the step.
#[derive(Debug, Clone)]
pub(super) struct Solved {
    /// `(x, v, s)`.
    pub(super) u: [f64; 3],
    pub(super) point: BranchPoint,
    /// Unit tangent.
    pub(super) t: [f64; 3],
    pub(super) iterations: usize,
    pub(super) steps: u64,
}

/// The orbit data at `u`, `F(u)`, `∂F/∂(x, v, s)` and the solver steps taken.
pub(super) type Evaluation = (PeriodicOrbit, [f64; 2], [[f64; 3]; 2], u64);

/// What the corrector needs: the family, the scaling and the shooting options.
pub(super) struct Problem<'a> {
    pub(super) family: &'a PresetFamily,
    pub(super) from: f64,
    pub(super) scale: f64,
    pub(super) period: usize,
    pub(super) opts: ShootingOptions,
    pub(super) cancel: Option<&'a AtomicBool>,
}

/// Why a corrector failed.
#[derive(Debug)]
pub(super) enum StepFailure {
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

pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    dot(d, d).sqrt()
}

pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(super) fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

pub(super) fn add(u: [f64; 3], ds: f64, t: [f64; 3]) -> [f64; 3] {
    [u[0] + ds * t[0], u[1] + ds * t[1], u[2] + ds * t[2]]
}

/// Solve the 3×3 system `a z = b` (Gaussian elimination, partial pivoting).
pub(super) fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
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
    pub(super) fn lambda(&self, s: f64) -> f64 {
        self.from + self.scale * s
    }

    /// `F(u)`, `∂F/∂(x, v, s)` and the orbit data at `u`.
    pub(super) fn evaluate(&self, u: [f64; 3]) -> Result<Evaluation, StepFailure> {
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
            impact: crate::analysis::impact_with_crossings(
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
    pub(super) fn exact_point(
        &self,
        orbit: &PeriodicOrbit,
        s: f64,
    ) -> Result<BranchPoint, StepFailure> {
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
        point.impact = crate::analysis::impact_with_crossings(
            point.x_range[0],
            point.x_range[1],
            p.backlash,
            point.crossings,
        );
        point.turning = turning;
        Ok(point)
    }

    /// Newton on `F(u) = 0`, `t·(u − u_pred) = 0`.
    pub(super) fn correct(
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

pub(super) fn to_point(o: &PeriodicOrbit, value: f64) -> BranchPoint {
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
