//! Branch switching at a period doubling: the first point of the doubled
//! branch, from the eigenvector of μ = −1, corrected on `P^{2p}`.

use super::corrector::{Problem, Solved};
use crate::orbit::floquet::{eigenvalues, eigenvector};
use crate::orbit::linalg::{axpy, dot};
use crate::orbit::segments::Segments;

/// A branch to be continued: its first point and tangent.
pub(super) struct Seed {
    pub(super) period: usize,
    pub(super) parent: Option<usize>,
    pub(super) origin: Option<f64>,
    pub(super) first: Solved,
}

/// The first point of the doubled branch at the PD `pd`, with its tangent.
pub(super) fn switch_at_pd(prob: &Problem, pd: &Solved, parent: usize) -> Option<Seed> {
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
    let (seg, z, tz) = doubled_unknowns(pd, e);
    for ds0 in [1e-3, 3e-3, 1e-2, 3e-2] {
        let pred = axpy(&z, ds0, &tz);
        let Ok(mut sol) = doubled.correct(pred, &seg, t, t) else {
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
            sol.ms.tz.iter_mut().for_each(|x| *x = -*x);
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

/// The segments, unknowns and predictor direction of the doubled orbit at
/// the PD `pd` with flip eigenvector `e`: single shooting of `P^{2p}` when
/// the parent is single-shot (its multipliers there are `μ² ≈ 1`), else the
/// parent's segments twice, with the eigenvector carried along the nodes
/// (`v_{j+1} = M_j v_j`, `v_m = −v_0`) and changing sign on the second copy.
fn doubled_unknowns(pd: &Solved, e: [f64; 2]) -> (Segments, Vec<f64>, Vec<f64>) {
    let ms = &pd.ms;
    let m = ms.segments.count();
    let s = pd.u[2];
    if m == 1 {
        let seg = Segments::single(2 * ms.segments.period);
        return (seg, vec![pd.u[0], pd.u[1], s], vec![e[0], e[1], 0.0]);
    }
    let mut v = vec![e];
    for b in &ms.blocks[..m - 1] {
        let w = v[v.len() - 1];
        v.push([
            b[0][0] * w[0] + b[0][1] * w[1],
            b[1][0] * w[0] + b[1][1] * w[1],
        ]);
    }
    let nodes = &ms.z[..2 * m];
    let mut z: Vec<f64> = nodes.iter().chain(nodes).copied().collect();
    z.push(s);
    let mut tz: Vec<f64> = v.iter().flatten().copied().collect();
    tz.extend(v.iter().flatten().map(|x| -x));
    tz.push(0.0);
    (ms.segments.doubled(), z, tz)
}
