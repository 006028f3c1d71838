//! Pseudo-arclength continuation of one curve of the extended system
//! ([`super::extended`]) across the rectangle: corrector, tangent,
//! predictor, step control and the last step onto the rectangle's edge.
//!
//! Conventions: arclength and tangents are measured in the reduced
//! unknowns `u = (x_0, v_0, s_x, s_y)` (the orbit's phase-0 point and the
//! scaled parameters), as in the one-parameter continuation; the other nodes
//! follow the full tangent. A point is converged when the shooting residual
//! is at most the shooting tolerance, `|g| ≤ 1e-9` and the arclength
//! condition holds to `1e-10`: every point of a curve is a solution, none
//! is interpolated.

use crate::orbit::floquet::{Complex, modulus};
use crate::orbit::linalg::{axpy, bordered_newton_step, null_vector, solve};
use crate::orbit::multishoot::nodes_on;
use crate::orbit::segments::Segments;
use crate::orbit::shooting::PeriodicOrbit;
use crate::orbit::turning::{crossings, segment_extrema};

use super::extended::{Defining, Evaluation, Extended, nodes_of, oriented, params_of};
use crate::orbit::step_failure::StepFailure;

/// Most Newton iterations of the corrector.
const ITERATIONS: usize = 12;
/// Tolerance on the defining function.
pub(super) const G_TOL: f64 = 1e-9;

/// A converged point of a curve and what the next step needs.
#[derive(Debug, Clone)]
pub(super) struct State {
    /// All unknowns `(y_0, …, y_{m−1}, s_x, s_y)`.
    pub(super) z: Vec<f64>,
    /// The full tangent (its reduced part of unit length).
    pub(super) tz: Vec<f64>,
    /// The reduced unit tangent.
    pub(super) t: [f64; 4],
    pub(super) seg: Segments,
    /// The defining function's data for the next point.
    pub(super) def: Defining,
    pub(super) orbit: PeriodicOrbit,
    /// Right and left null vectors (LP, PD).
    pub(super) v: Vec<f64>,
    pub(super) w: Vec<f64>,
    /// Exact turning points `[phase, x, kind]` of the whole orbit.
    pub(super) turning: Vec<[f64; 3]>,
    /// Contact crossings per orbit `[+β_b, −β_b]`.
    pub(super) crossings: [u64; 2],
    pub(super) iterations: usize,
    pub(super) steps: u64,
}

impl State {
    /// The scaled parameters.
    pub(super) fn s(&self) -> [f64; 2] {
        params_of(&self.z)
    }

    /// The multipliers.
    pub(super) fn multipliers(&self) -> [Complex; 2] {
        self.orbit.floquet.multipliers
    }
}

fn unit_vec(x: &[f64]) -> Vec<f64> {
    let n = crate::orbit::linalg::norm(x);
    x.iter().map(|v| v / n).collect()
}

/// The reduced unknowns of `z`.
pub(super) fn reduced(z: &[f64]) -> [f64; 4] {
    let n = z.len();
    [z[0], z[1], z[n - 2], z[n - 1]]
}

fn arc_row(t: [f64; 4], n: usize) -> Vec<f64> {
    let mut row = vec![0.0; n];
    row[0] = t[0];
    row[1] = t[1];
    row[n - 2] = t[2];
    row[n - 1] = t[3];
    row
}

pub(super) fn dot4(a: [f64; 4], b: [f64; 4]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(super) fn dist4(a: [f64; 4], b: [f64; 4]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The unit tangent at `ev`: the null vector of its Jacobian, bordered by
/// `row`, reduced part of unit length, oriented along `t_prev`.
pub(super) fn tangent(
    ev: &Evaluation,
    row: &[f64],
    t_prev: [f64; 4],
) -> Result<([f64; 4], Vec<f64>), StepFailure> {
    let z = null_vector(&ev.jac, row)
        .ok_or_else(|| StepFailure::Newton("no tangent: singular bordered Jacobian".into()))?;
    let r = reduced(&z);
    let n = dot4(r, r).sqrt();
    let sign = if dot4(r, t_prev) < 0.0 { -1.0 } else { 1.0 };
    let tz: Vec<f64> = z.iter().map(|x| sign * x / n).collect();
    Ok((reduced(&tz), tz))
}

impl Extended<'_> {
    /// Newton on the extended system and `t·(u − u_pred) = 0` from `z_pred`.
    pub(super) fn correct(
        &self,
        z_pred: Vec<f64>,
        seg: &Segments,
        def: &Defining,
        t: [f64; 4],
        t_prev: [f64; 4],
    ) -> Result<State, StepFailure> {
        let u_pred = reduced(&z_pred);
        let row = arc_row(t, z_pred.len());
        let mut z = z_pred;
        let mut steps = 0;
        let mut last = (f64::NAN, f64::NAN);
        for it in 0..ITERATIONS {
            let ev = self.evaluate(&z, seg, def)?;
            steps += ev.steps;
            let u = reduced(&z);
            let arc: f64 = (0..4).map(|i| t[i] * (u[i] - u_pred[i])).sum();
            last = (ev.orbit.residual, ev.g);
            if ev.orbit.residual <= self.opts.tol && ev.g.abs() <= G_TOL && arc.abs() <= 1e-10 {
                let (tn, tz) = tangent(&ev, &row, t_prev)?;
                return self.state(ev, z, tz, tn, it, steps);
            }
            let d = bordered_newton_step(ev.jac, &row, &ev.f, arc, "extended")
                .map_err(StepFailure::Newton)?;
            z.iter_mut().zip(&d).for_each(|(x, dx)| *x += dx);
        }
        Err(StepFailure::Newton(format!(
            "the corrector did not converge in {ITERATIONS} iterations: shooting residual {:.1e}, defining function {:.1e}",
            last.0, last.1
        )))
    }

    /// The state of a converged evaluation, with its exact turning points
    /// and the defining data for the next point (borders from the null
    /// vectors, the grazing extremum where it now is).
    fn state(
        &self,
        ev: Evaluation,
        z: Vec<f64>,
        tz: Vec<f64>,
        t: [f64; 4],
        iterations: usize,
        steps: u64,
    ) -> Result<State, StepFailure> {
        let p = self
            .plane
            .params(params_of(&z))
            .map_err(StepFailure::Family)?;
        let seg = ev.shot.segments.clone();
        let period_tau = seg.period as f64 * p.period();
        let mut turning = Vec::new();
        for (j, y) in nodes_of(&z).iter().enumerate() {
            let e = segment_extrema(&p, &seg, j, *y, &self.opts, self.cancel)?;
            turning.extend(e.into_iter().map(|[t, x, k]| [t / period_tau, x, k]));
        }
        let tp: Vec<[f64; 2]> = turning.iter().map(|q| [q[0], q[1]]).collect();
        let def = match (&ev.graze, ev.v.is_empty()) {
            (Some(g), _) => Defining::Grazing(*g),
            // The bordered systems give cᵀv = bᵀw = 1, so the unit null
            // vectors keep their orientation from point to point.
            (None, false) => Defining::Bordered {
                flip: self.kind == crate::orbit::continuation::SpecialKind::PeriodDoubling,
                b: unit_vec(&ev.w),
                c: unit_vec(&ev.v),
            },
            (None, true) => return Err(StepFailure::Newton("no defining data".into())),
        };
        Ok(State {
            z,
            tz,
            t,
            seg,
            def,
            crossings: crossings(&tp, p.backlash),
            orbit: ev.orbit,
            v: ev.v,
            w: ev.w,
            turning,
            iterations,
            steps,
        })
    }

    /// `cur` on the segments its largest multiplier calls for, when that is
    /// more than it has (the count only grows along a curve).
    pub(super) fn renode(&self, cur: &State) -> Result<Option<State>, StepFailure> {
        let seg = Segments::for_growth(cur.seg.period, modulus(cur.multipliers()[0]));
        if seg.count() <= cur.seg.count() {
            return Ok(None);
        }
        let p = self.plane.params(cur.s()).map_err(StepFailure::Family)?;
        let nodes = nodes_on(&p, &seg, &cur.orbit.points, &self.opts, self.cancel)?;
        let mut z: Vec<f64> = nodes.iter().flatten().copied().collect();
        z.extend(cur.s());
        let def = match &cur.def {
            Defining::Bordered { flip, .. } => self.initial_borders(&z, &seg, *flip)?,
            g => g.clone(),
        };
        let ev = self.evaluate(&z, &seg, &def)?;
        let (t, tz) = tangent(&ev, &arc_row(cur.t, z.len()), cur.t)?;
        let steps = cur.steps + ev.steps;
        self.state(ev, z, tz, t, 0, steps).map(Some)
    }

    /// Borders for the bordered defining function at `z`: approximate
    /// null vectors of `A` and `Aᵀ` by two steps of inverse iteration.
    pub(super) fn initial_borders(
        &self,
        z: &[f64],
        seg: &Segments,
        flip: bool,
    ) -> Result<Defining, StepFailure> {
        let p = self
            .plane
            .params(params_of(z))
            .map_err(StepFailure::Family)?;
        let shot = crate::orbit::multishoot::shoot(&p, seg, &nodes_of(z), &self.opts, self.cancel)?;
        let a = shot.node_jacobian(flip, 0);
        let at = crate::orbit::linalg::transpose(&a);
        let n = a.len();
        let inverse = |m: &Vec<Vec<f64>>| -> Result<Vec<f64>, StepFailure> {
            let mut x: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
            for _ in 0..2 {
                let y = solve(m.clone(), x.clone()).unwrap_or_else(|| x.clone());
                x = oriented(y, &x);
            }
            Ok(x)
        };
        Ok(Defining::Bordered {
            flip,
            b: inverse(&at)?,
            c: inverse(&a)?,
        })
    }
}

/// How a trace step ended.
pub(super) enum Step {
    Accepted(Box<State>),
    /// The last point, on the rectangle's edge, the step length that
    /// reached it and which edge.
    Edge(Box<State>, f64, String),
    Retry,
    End(String),
    Cancelled,
}

/// Step settings of a trace.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepSize {
    pub(super) ds: f64,
    pub(super) min: f64,
    pub(super) max: f64,
}

fn halve(ds: &mut StepSize, why: &str) -> Step {
    ds.ds *= 0.5;
    if ds.ds < ds.min {
        Step::End(format!("{why} (at the smallest step {:e})", ds.min))
    } else {
        Step::Retry
    }
}

impl Extended<'_> {
    /// One predictor–corrector step from `cur`; a step that would leave the
    /// rectangle lands on its edge instead.
    pub(super) fn step(&self, cur: &State, ds: &mut StepSize) -> Step {
        let z_pred = axpy(&cur.z, ds.ds, &cur.tz);
        let s = params_of(&z_pred);
        if s.iter().any(|v| !(0.0..=1.0).contains(v)) {
            return self.land(cur, ds);
        }
        let pred = reduced(&z_pred);
        match self.correct(z_pred, &cur.seg, &cur.def, cur.t, cur.t) {
            Ok(n) if dist4(reduced(&n.z), pred) > 0.5 * ds.ds + 1e-9 || dot4(n.t, cur.t) < 0.9 => {
                halve(ds, "the curve turns too sharply")
            }
            Ok(n) if n.s().iter().any(|v| !(0.0..=1.0).contains(v)) => self.land(cur, ds),
            Ok(n) => Step::Accepted(Box::new(n)),
            Err(StepFailure::Cancelled) => Step::Cancelled,
            Err(StepFailure::Newton(m)) => halve(ds, &m),
            Err(StepFailure::Family(e)) => {
                halve(ds, &format!("the curve leaves the parameter range: {e}"))
            }
        }
    }

    /// The last step, onto the edge of the rectangle the tangent reaches
    /// first: the predictor there, corrected with that coordinate held.
    fn land(&self, cur: &State, ds: &mut StepSize) -> Step {
        let s = cur.s();
        let ts = [cur.t[2], cur.t[3]];
        let mut best: Option<(f64, usize, f64)> = None;
        for k in 0..2 {
            for edge in [0.0, 1.0] {
                let sigma = (edge - s[k]) / ts[k];
                if sigma.is_finite() && sigma >= 0.0 && best.is_none_or(|b| sigma < b.0) {
                    best = Some((sigma, k, edge));
                }
            }
        }
        let Some((sigma, k, edge)) = best.filter(|b| b.0 <= 1.5 * ds.ds) else {
            return halve(ds, "the curve does not reach the edge");
        };
        let mut z = axpy(&cur.z, sigma, &cur.tz);
        let n = z.len();
        z[n - 2 + k] = edge;
        let mut t = [0.0; 4];
        t[2 + k] = 1.0;
        let name = self.edge_name(k, edge);
        match self.correct(z, &cur.seg, &cur.def, t, cur.t) {
            Ok(st) if dot4(st.t, cur.t) >= 0.9 => {
                Step::Edge(Box::new(st), sigma, format!("reached the edge {name}"))
            }
            Err(StepFailure::Cancelled) => Step::Cancelled,
            _ => halve(
                ds,
                &format!("the corrector could not land on the edge {name}"),
            ),
        }
    }

    fn edge_name(&self, k: usize, edge: f64) -> String {
        let (key, r) = if k == 0 {
            (self.plane.x_key(), self.plane.xr)
        } else {
            (self.plane.y_key(), self.plane.yr)
        };
        format!("{key} = {}", if edge == 0.0 { r[0] } else { r[1] })
    }
}
