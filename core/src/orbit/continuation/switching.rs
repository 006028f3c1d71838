//! Branch switching at a period doubling: the first point of the doubled
//! branch, from the eigenvector of μ = −1, corrected on `P^{2p}`.

use super::corrector::{Problem, Solved, add, dot};
use crate::orbit::floquet::{eigenvalues, eigenvector};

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
