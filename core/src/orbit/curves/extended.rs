//! The extended systems whose solutions are the curves: multiple shooting
//! `F(Y; x, y) = 0` for a period-`p` orbit plus one defining function `g`
//! of the bifurcation, with their Jacobian.
//!
//! # Conventions
//!
//! * Unknowns `z = (y_0, …, y_{m−1}, s_x, s_y)` (two per node, then the
//!   scaled parameters of [`super::plane::Plane`]); equations `F` (two per
//!   segment, [`crate::orbit::multishoot`]) and `g`.
//! * Fold (LP) and flip (PD): the minimally augmented system (Govaerts 2000;
//!   Kuznetsov 2004, §10.2; the defining systems of MatCont). With `A` the
//!   node Jacobian (corner `−I` for LP, `+I` for PD, singular exactly at
//!   μ = +1 resp. −1), solve the bordered systems
//!   `[[A, b], [cᵀ, 0]] [v; g] = [0; 1]` and `[[Aᵀ, c], [bᵀ, 0]] [w; g] = [0; 1]`;
//!   `g = 0` on the curve, regular there, and `∂g/∂z = −wᵀ (∂A/∂z) v`.
//!   `A` depends on node `y_j` only through its block `M_j`, so the node
//!   gradient needs `∂M_j/∂y_j` (forward differences of the tangent flow
//!   from every node shifted at once, two integrations) and the parameter
//!   gradient `∂M_j/∂s` (the integrations that give `∂F/∂s` anyway). The
//!   borders `b`, `c` are the left and right null vectors of the last point.
//! * Grazing (GR): `g = x_e − σβ_b`, the tracked extremum `x_e` of the
//!   orbit (a turning point, [`crate::orbit::turning`], of the kind and
//!   phase of the last point) minus the contact level `σβ_b`, `σ = ±1`
//!   (di Bernardo et al. 2008, ch. 7: the grazing condition of a
//!   piecewise-smooth flow; here the field is continuous and the dead zone
//!   piecewise linear). `x_e` is smooth in the unknowns; its gradient is a
//!   forward difference (node of the segment holding the extremum and the
//!   two parameters), and `β_b` may itself depend on a parameter.
//! * Forward-difference steps: `1e-7` in `s`, `1e-6` in a node.

use std::sync::atomic::AtomicBool;

use crate::dimensionless::DimensionlessParams;
use crate::orbit::continuation::SpecialKind;
use crate::orbit::linalg::{norm, solve, transpose};
use crate::orbit::multishoot::{Shot, shoot};
use crate::orbit::segments::{SegmentMap, Segments};
use crate::orbit::shooting::{PeriodicOrbit, ShootingOptions};
use crate::orbit::turning::segment_extrema;

use super::plane::Plane;
use crate::orbit::step_failure::StepFailure;

/// Forward-difference step in a scaled parameter.
const DS: f64 = 1e-7;
/// Forward-difference step in a node component.
const DY: f64 = 1e-6;

/// The grazing extremum followed along a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Graze {
    /// Phase of the extremum in the orbit, τ/(pT) in (0, 1].
    pub phase: f64,
    /// `+1` for a maximum of x, `−1` for a minimum.
    pub kind: f64,
    /// `+1` for the contact `x = +β_b`, `−1` for `x = −β_b`.
    pub side: f64,
}

/// What the defining function of a curve needs besides the unknowns.
#[derive(Debug, Clone, PartialEq)]
pub enum Defining {
    /// LP or PD: the borders `b` (column) and `c` (row), length `2m`.
    Bordered {
        flip: bool,
        b: Vec<f64>,
        c: Vec<f64>,
    },
    /// Grazing: the extremum followed.
    Grazing(Graze),
}

/// The extended system of one curve.
pub(super) struct Extended<'a> {
    pub(super) plane: &'a Plane,
    pub(super) kind: SpecialKind,
    pub(super) opts: ShootingOptions,
    pub(super) cancel: Option<&'a AtomicBool>,
}

/// The extended system evaluated at `z`.
pub(super) struct Evaluation {
    /// `(F, g)`, `2m + 1` entries.
    pub(super) f: Vec<f64>,
    /// `∂(F, g)/∂z`, `2m + 1` rows of `2m + 2`.
    pub(super) jac: Vec<Vec<f64>>,
    /// The orbit at `z`.
    pub(super) orbit: PeriodicOrbit,
    /// The segments integrated at `z`.
    pub(super) shot: Shot,
    /// Right and left null vectors of `A` (LP, PD; empty for GR).
    pub(super) v: Vec<f64>,
    pub(super) w: Vec<f64>,
    /// The defining function.
    pub(super) g: f64,
    /// The grazing extremum at `z` (GR).
    pub(super) graze: Option<Graze>,
    /// Accepted solver steps.
    pub(super) steps: u64,
}

/// The nodes of `z`.
pub(super) fn nodes_of(z: &[f64]) -> Vec<[f64; 2]> {
    z[..z.len() - 2].chunks(2).map(|c| [c[0], c[1]]).collect()
}

/// The scaled parameters of `z`.
pub(super) fn params_of(z: &[f64]) -> [f64; 2] {
    [z[z.len() - 2], z[z.len() - 1]]
}

/// `wᵀ (ΔM / h) v` summed over segments for two shots `a` (at the point)
/// and `b` (perturbed).
fn sandwich(w: &[f64], v: &[f64], a: &[SegmentMap], b: &[SegmentMap], h: f64) -> f64 {
    let mut s = 0.0;
    for (j, (ma, mb)) in a.iter().zip(b).enumerate() {
        for r in 0..2 {
            for c in 0..2 {
                let d = (mb.monodromy[r][c] - ma.monodromy[r][c]) / h;
                s += w[2 * j + r] * d * v[2 * j + c];
            }
        }
    }
    s
}

/// The per-node version of [`sandwich`]: entry `j` is `w_jᵀ (ΔM_j / h) v_j`.
fn sandwich_nodes(w: &[f64], v: &[f64], a: &[SegmentMap], b: &[SegmentMap], h: f64) -> Vec<f64> {
    (0..a.len())
        .map(|j| {
            sandwich(
                &w[2 * j..2 * j + 2],
                &v[2 * j..2 * j + 2],
                &a[j..=j],
                &b[j..=j],
                h,
            )
        })
        .collect()
}

/// Solve the bordered system `[[a, b], [cᵀ, 0]] [x; g] = [0; 1]`.
pub(super) fn bordered(a: &[Vec<f64>], b: &[f64], c: &[f64]) -> Option<(Vec<f64>, f64)> {
    let n = b.len();
    let mut m: Vec<Vec<f64>> = a
        .iter()
        .zip(b)
        .map(|(row, bi)| {
            let mut r = row[..n].to_vec();
            r.push(*bi);
            r
        })
        .collect();
    let mut last = c.to_vec();
    last.push(0.0);
    m.push(last);
    let mut rhs = vec![0.0; n + 1];
    rhs[n] = 1.0;
    let x = solve(m, rhs)?;
    Some((x[..n].to_vec(), x[n]))
}

impl Extended<'_> {
    fn params(&self, s: [f64; 2]) -> Result<DimensionlessParams, StepFailure> {
        self.plane.params(s).map_err(StepFailure::Family)
    }

    fn shoot(
        &self,
        p: &DimensionlessParams,
        seg: &Segments,
        nodes: &[[f64; 2]],
    ) -> Result<Shot, StepFailure> {
        Ok(shoot(p, seg, nodes, &self.opts, self.cancel)?)
    }

    /// `(F, g)`, the Jacobian and the orbit at `z` on the segments `seg`.
    pub(super) fn evaluate(
        &self,
        z: &[f64],
        seg: &Segments,
        def: &Defining,
    ) -> Result<Evaluation, StepFailure> {
        if self
            .cancel
            .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
        {
            return Err(StepFailure::Cancelled);
        }
        let (nodes, s) = (nodes_of(z), params_of(z));
        let p = self.params(s)?;
        let shot = self.shoot(&p, seg, &nodes)?;
        let shifted = [[s[0] + DS, s[1]], [s[0], s[1] + DS]];
        let (px, py) = (self.params(shifted[0])?, self.params(shifted[1])?);
        let (sx, sy) = (self.shoot(&px, seg, &nodes)?, self.shoot(&py, seg, &nodes)?);
        let m = seg.count();
        let mut jac = shot.node_jacobian(false, 2);
        for j in 0..m {
            for r in 0..2 {
                jac[2 * j + r][2 * m] = (sx.maps[j].y[r] - shot.maps[j].y[r]) / DS;
                jac[2 * j + r][2 * m + 1] = (sy.maps[j].y[r] - shot.maps[j].y[r]) / DS;
            }
        }
        let mut steps = [&shot, &sx, &sy]
            .iter()
            .map(|s| s.stats().steps)
            .sum::<u64>();
        let mut f = shot.residuals();
        let orbit = shot.orbit(&p);
        let (row, g, v, w, graze) = match def {
            Defining::Bordered { flip, b, c } => {
                let (row, g, v, w, st) = self.bordered_row(&p, &shot, [&sx, &sy], *flip, b, c)?;
                steps += st;
                (row, g, v, w, None)
            }
            Defining::Grazing(gz) => {
                let (row, g, gz, st) = self.grazing_row(&shot, &p, s, *gz)?;
                steps += st;
                (row, g, Vec::new(), Vec::new(), Some(gz))
            }
        };
        f.push(g);
        jac.push(row);
        Ok(Evaluation {
            f,
            jac,
            orbit,
            shot,
            v,
            w,
            g,
            graze,
            steps,
        })
    }

    /// The row `∂g/∂z` of a bordered defining function, `g`, `v`, `w` and
    /// the solver steps of the node differences.
    #[allow(clippy::type_complexity)]
    fn bordered_row(
        &self,
        p: &DimensionlessParams,
        shot: &Shot,
        by_param: [&Shot; 2],
        flip: bool,
        b: &[f64],
        c: &[f64],
    ) -> Result<(Vec<f64>, f64, Vec<f64>, Vec<f64>, u64), StepFailure> {
        let singular = || StepFailure::Newton("singular bordered system".into());
        let a = shot.node_jacobian(flip, 0);
        let (v, g) = bordered(&a, b, c).ok_or_else(singular)?;
        let (w, _) = bordered(&transpose(&a), c, b).ok_or_else(singular)?;
        let m = shot.count();
        let mut row = vec![0.0; 2 * m + 2];
        let mut steps = 0;
        for comp in 0..2 {
            let moved: Vec<[f64; 2]> = shot
                .nodes
                .iter()
                .map(|y| {
                    let mut y = *y;
                    y[comp] += DY;
                    y
                })
                .collect();
            let ms = self.shoot(p, &shot.segments, &moved)?;
            steps += ms.stats().steps;
            for (j, d) in sandwich_nodes(&w, &v, &shot.maps, &ms.maps, DY)
                .iter()
                .enumerate()
            {
                row[2 * j + comp] = -d;
            }
        }
        for (k, sp) in by_param.iter().enumerate() {
            row[2 * m + k] = -sandwich(&w, &v, &shot.maps, &sp.maps, DS);
        }
        Ok((row, g, v, w, steps))
    }

    /// The row `∂g/∂z` of the grazing condition, `g`, the extremum found and
    /// the solver steps.
    fn grazing_row(
        &self,
        shot: &Shot,
        p: &DimensionlessParams,
        s: [f64; 2],
        gz: Graze,
    ) -> Result<(Vec<f64>, f64, Graze, u64), StepFailure> {
        let seg = &shot.segments;
        let period_tau = seg.period as f64 * p.period();
        let j = seg.holding(gz.phase * period_tau, period_tau);
        let (x_e, found) = extremum(p, seg, j, shot.nodes[j], gz, &self.opts, self.cancel)?;
        let g = x_e - gz.side * p.backlash;
        let m = shot.count();
        let mut row = vec![0.0; 2 * m + 2];
        for comp in 0..2 {
            let mut y = shot.nodes[j];
            y[comp] += DY;
            let (xe, _) = extremum(p, seg, j, y, found, &self.opts, self.cancel)?;
            row[2 * j + comp] = (xe - x_e) / DY;
        }
        for k in 0..2 {
            let mut sk = s;
            sk[k] += DS;
            let pk = self.params(sk)?;
            let (xe, _) = extremum(&pk, seg, j, shot.nodes[j], found, &self.opts, self.cancel)?;
            row[2 * m + k] = (xe - gz.side * pk.backlash - g) / DS;
        }
        Ok((row, g, found, 0))
    }
}

/// The extremum of segment `j` (from node `y`) of the kind of `gz` nearest
/// its phase: its value and the extremum (phase updated).
pub(super) fn extremum(
    p: &DimensionlessParams,
    seg: &Segments,
    j: usize,
    y: [f64; 2],
    gz: Graze,
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<(f64, Graze), StepFailure> {
    let period_tau = seg.period as f64 * p.period();
    let tp = segment_extrema(p, seg, j, y, opts, cancel)?;
    let gap = |t: f64| {
        let d = (t / period_tau - gz.phase).rem_euclid(1.0);
        d.min(1.0 - d)
    };
    let best = (0..tp.len())
        .filter(|&i| tp[i][2] == gz.kind)
        .min_by(|&a, &b| gap(tp[a][0]).total_cmp(&gap(tp[b][0])))
        .ok_or_else(|| StepFailure::Newton("the grazing extremum disappeared".into()))?;
    Ok((
        tp[best][1],
        Graze {
            phase: tp[best][0] / period_tau,
            ..gz
        },
    ))
}

/// Normalise `x` to unit length with the sign that agrees with `prev`.
pub(super) fn oriented(mut x: Vec<f64>, prev: &[f64]) -> Vec<f64> {
    let n = norm(&x);
    let dot: f64 = x.iter().zip(prev).map(|(a, b)| a * b).sum();
    let s = if dot < 0.0 { -1.0 / n } else { 1.0 / n };
    x.iter_mut().for_each(|v| *v *= s);
    x
}
