//! The corrector: the shooting equations `P^p(x, v; λ) − (x, v) = 0` with
//! their Jacobian at a point of the scaled unknowns `u = (x, v, s)`, and
//! Newton's method on them with the pseudo-arclength condition.

use std::sync::atomic::{AtomicBool, Ordering};

use super::types::BranchPoint;
use crate::orbit::family::PresetFamily;
use crate::orbit::linalg::{bordered_newton_step, cross, dot, norm, null_vector, unit};
use crate::orbit::multishoot::{Shot, shoot};
use crate::orbit::segments::Segments;
use crate::orbit::shooting::{PeriodicOrbit, ShootingOptions};
pub(super) use crate::orbit::step_failure::StepFailure;
use crate::orbit::turning::{crossings, segment_turning_points, x_range};

/// Most Newton iterations of the corrector. Long orbits with large
/// multipliers stall at a residual a few times the tolerance under single
/// shooting (the integration error of P^p amplified by |μ|); multiple
/// shooting ([`crate::orbit::segments`]) keeps each segment's amplification
/// near [`crate::orbit::segments::SEGMENT_GROWTH`].
pub(super) const CORRECTOR_ITERATIONS: usize = 12;

/// A corrected point on a branch, with the data of the step.
#[derive(Debug, Clone)]
pub(super) struct Solved {
    /// `(x, v, s)`: the orbit's phase-0 point and the scaled parameter.
    pub(super) u: [f64; 3],
    pub(super) point: BranchPoint,
    /// Unit tangent in `(x, v, s)`.
    pub(super) t: [f64; 3],
    pub(super) iterations: usize,
    pub(super) steps: u64,
    /// All unknowns and their tangent under multiple shooting.
    pub(super) ms: Nodes,
}

/// The unknowns of multiple shooting at a branch point: the segments,
/// `z = (y_0, …, y_{m−1}, s)`, the tangent `tz` (its `(x, v, s)` part is the
/// point's unit tangent) and each segment's monodromy block. For `m = 1`,
/// `z = u` and `tz = t`.
#[derive(Debug, Clone)]
pub(super) struct Nodes {
    pub(super) segments: Segments,
    pub(super) z: Vec<f64>,
    pub(super) tz: Vec<f64>,
    pub(super) blocks: Vec<[[f64; 2]; 2]>,
    /// The orbit's states at every whole mesh period (the last is `y_0`).
    pub(super) points: Vec<[f64; 2]>,
}

impl Nodes {
    /// The unknowns `z` with tangent `tz` of the evaluation `ev` at `z`.
    pub(super) fn of(ev: &Evaluation, z: Vec<f64>, tz: Vec<f64>) -> Self {
        Nodes {
            segments: ev.shot.segments.clone(),
            z,
            tz,
            blocks: ev.shot.maps.iter().map(|m| m.monodromy).collect(),
            points: ev.orbit.points.clone(),
        }
    }
}

/// The `(x, v, s)` part of the unknowns `z = (y_0, …, s)`.
pub(super) fn reduced(z: &[f64]) -> [f64; 3] {
    [z[0], z[1], z[z.len() - 1]]
}

/// The row of the pseudo-arclength condition for the unit tangent `t` in
/// `(x, v, s)`, over the `n` unknowns `z`.
pub(super) fn arc_row(t: [f64; 3], n: usize) -> Vec<f64> {
    let mut row = vec![0.0; n];
    row[0] = t[0];
    row[1] = t[1];
    row[n - 1] = t[2];
    row
}

/// The orbit data at `z`, `F(z)`, `∂F/∂z`, the shot and the solver steps.
pub(super) struct Evaluation {
    pub(super) orbit: PeriodicOrbit,
    pub(super) f: Vec<f64>,
    pub(super) jac: Vec<Vec<f64>>,
    pub(super) shot: Shot,
    pub(super) steps: u64,
}

/// What the corrector needs: the family, the scaling and the shooting options.
pub(super) struct Problem<'a> {
    pub(super) family: &'a PresetFamily,
    pub(super) from: f64,
    pub(super) scale: f64,
    pub(super) period: usize,
    pub(super) opts: ShootingOptions,
    pub(super) cancel: Option<&'a AtomicBool>,
}

/// The nodes `y_j` of the unknowns `z`.
pub(super) fn nodes_of(z: &[f64]) -> Vec<[f64; 2]> {
    z[..z.len() - 1].chunks(2).map(|c| [c[0], c[1]]).collect()
}

/// The unit tangent at a converged point: the null vector of `jac` (the
/// cross product of its rows for single shooting), its `(x, v, s)` part of
/// unit length, oriented along `t_prev`; `row` borders the system under
/// multiple shooting. Returns `(t, tz)`.
pub(super) fn tangent(
    jac: &[Vec<f64>],
    row: &[f64],
    t_prev: [f64; 3],
) -> Result<([f64; 3], Vec<f64>), StepFailure> {
    let singular = || StepFailure::Newton("no tangent: singular bordered Jacobian".into());
    let (mut t, mut tz) = if jac.len() == 2 {
        let r = |i: usize| [jac[i][0], jac[i][1], jac[i][2]];
        let t = unit(cross(r(0), r(1)));
        (t, t.to_vec())
    } else {
        let z = null_vector(jac, row).ok_or_else(singular)?;
        let n = norm(&reduced(&z));
        let tz: Vec<f64> = z.iter().map(|x| x / n).collect();
        (reduced(&tz), tz)
    };
    if dot(t, t_prev) < 0.0 {
        t = [-t[0], -t[1], -t[2]];
        tz.iter_mut().for_each(|x| *x = -*x);
    }
    Ok((t, tz))
}

impl Problem<'_> {
    pub(super) fn lambda(&self, s: f64) -> f64 {
        self.from + self.scale * s
    }

    /// `F(z)`, `∂F/∂z` and the orbit data at `z = (y_0, …, y_{m−1}, s)`
    /// on the segments `seg` (`∂F/∂s` a forward difference in `s`).
    pub(super) fn evaluate(&self, z: &[f64], seg: &Segments) -> Result<Evaluation, StepFailure> {
        if self.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(StepFailure::Cancelled);
        }
        let s = z[z.len() - 1];
        let p = self
            .family
            .params(self.lambda(s))
            .map_err(StepFailure::Family)?;
        let nodes = nodes_of(z);
        let shot = shoot(&p, seg, &nodes, &self.opts, self.cancel)?;
        let ds = 1e-7;
        let p2 = self
            .family
            .params(self.lambda(s + ds))
            .map_err(StepFailure::Family)?;
        let shot2 = shoot(&p2, seg, &nodes, &self.opts, self.cancel)?;
        let f = shot.residuals();
        let mut jac = shot.node_jacobian(false, 1);
        for (j, (a, b)) in shot.maps.iter().zip(&shot2.maps).enumerate() {
            jac[2 * j][2 * seg.count()] = (b.y[0] - a.y[0]) / ds;
            jac[2 * j + 1][2 * seg.count()] = (b.y[1] - a.y[1]) / ds;
        }
        let steps = shot.stats().steps + shot2.stats().steps;
        let orbit = shot.orbit(&p);
        Ok(Evaluation {
            orbit,
            f,
            jac,
            shot,
            steps,
        })
    }

    /// The branch point of `orbit` at `s`, its contact data from the exact
    /// turning points ([`crate::orbit::turning`]) of every segment, not from
    /// the solver's steps.
    pub(super) fn exact_point(
        &self,
        orbit: &PeriodicOrbit,
        s: f64,
    ) -> Result<BranchPoint, StepFailure> {
        let lam = self.lambda(s);
        let p = self.family.params(lam).map_err(StepFailure::Family)?;
        let seg = &orbit.segments;
        let mut turning = Vec::new();
        for (j, y) in orbit.nodes.iter().enumerate() {
            turning.extend(segment_turning_points(
                &p,
                seg,
                j,
                *y,
                &self.opts,
                self.cancel,
            )?);
        }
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

    /// Newton on `F(z) = 0`, `t·(u − u_pred) = 0` (`u` the `(x, v, s)` part
    /// of `z`) from the predictor `z_pred` on the segments `seg`.
    pub(super) fn correct(
        &self,
        z_pred: Vec<f64>,
        seg: &Segments,
        t: [f64; 3],
        t_prev: [f64; 3],
    ) -> Result<Solved, StepFailure> {
        let u_pred = reduced(&z_pred);
        let row = arc_row(t, z_pred.len());
        let mut z = z_pred;
        let mut steps = 0;
        let mut residual = f64::NAN;
        for it in 0..CORRECTOR_ITERATIONS {
            let ev = self.evaluate(&z, seg)?;
            steps += ev.steps;
            residual = ev.orbit.residual;
            let u = reduced(&z);
            let g = dot(t, [u[0] - u_pred[0], u[1] - u_pred[1], u[2] - u_pred[2]]);
            if ev.orbit.residual <= self.opts.tol && g.abs() <= 1e-10 {
                let (tn, tz) = tangent(&ev.jac, &row, t_prev)?;
                let point = self.exact_point(&ev.orbit, u[2])?;
                let ms = Nodes::of(&ev, z, tz);
                return Ok(Solved {
                    u,
                    point,
                    t: tn,
                    iterations: it,
                    steps,
                    ms,
                });
            }
            let d = bordered_newton_step(ev.jac, &row, &ev.f, g, "corrector")
                .map_err(StepFailure::Newton)?;
            z.iter_mut().zip(&d).for_each(|(x, dx)| *x += dx);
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
