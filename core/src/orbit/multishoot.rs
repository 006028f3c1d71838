//! Multiple shooting of a period-`p` orbit: every segment
//! ([`super::segments`]) integrated from its own node, the residuals
//! `F_j = φ_j(y_j) − y_{j+1}` (cyclic, `y_m = y_0`), their block-cyclic
//! Jacobian, and Newton's method on them.
//!
//! # Conventions
//!
//! * Unknowns `Y = (y_0, …, y_{m−1})`, two per node, in segment order; for
//!   `m = 1` this is single shooting, `F = P^p(y) − y`, and every number is
//!   the one single shooting computes.
//! * The node Jacobian `A = ∂F/∂Y` has `M_j` at block `(j, j)` and `−I` at
//!   `(j, j + 1)` (`(m−1, 0)` for the last row). It is singular exactly when
//!   the orbit has a multiplier `+1`; with the corner block `+I` instead
//!   (`flip = true`) exactly when it has `−1` (`v_{j+1} = M_j v_j`,
//!   `v_0 = ∓M v_0`).
//! * The scaled residual is `max_j ‖F_j‖∞ / max(1, ‖y_{j+1}‖∞)`.

use std::sync::atomic::AtomicBool;

use crate::analysis::impact_with_crossings as impact;
use crate::dimensionless::DimensionlessParams;
use crate::orbit::floquet::{floquet, floquet_with_det};
use crate::orbit::linalg::solve;
use crate::orbit::segments::{Bound, SegmentMap, Segments, segment_map};
use crate::orbit::shooting::{PeriodicOrbit, ShootingError, ShootingOptions, mat_mul, residual};
use crate::orbit::shooting_options::damped_newton;
use crate::solver::SolverStats;

/// The segments of one orbit integrated from their nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Shot {
    /// The segments.
    pub segments: Segments,
    /// The nodes `y_j`.
    pub nodes: Vec<[f64; 2]>,
    /// Each segment's end state, monodromy block and contact data.
    pub maps: Vec<SegmentMap>,
}

pub(crate) fn add_stats(a: &mut SolverStats, b: SolverStats) {
    a.steps += b.steps;
    a.rejected_steps += b.rejected_steps;
    a.rhs_evaluations += b.rhs_evaluations;
    a.events += b.events;
}

/// Integrate every segment of `segments` from its node.
pub fn shoot(
    p: &DimensionlessParams,
    segments: &Segments,
    nodes: &[[f64; 2]],
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<Shot, ShootingError> {
    let maps = (0..segments.count())
        .map(|j| segment_map(p, segments, j, nodes[j], opts, cancel))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Shot {
        segments: segments.clone(),
        nodes: nodes.to_vec(),
        maps,
    })
}

impl Shot {
    /// Number of segments.
    pub fn count(&self) -> usize {
        self.maps.len()
    }

    /// The node after segment `j` (cyclic).
    fn next(&self, j: usize) -> [f64; 2] {
        self.nodes[(j + 1) % self.count()]
    }

    /// `F_j = φ_j(y_j) − y_{j+1}`, two entries per segment.
    pub fn residuals(&self) -> Vec<f64> {
        (0..self.count())
            .flat_map(|j| {
                let (y, n) = (self.maps[j].y, self.next(j));
                [y[0] - n[0], y[1] - n[1]]
            })
            .collect()
    }

    /// The scaled residual (see the module docs).
    pub fn residual(&self) -> f64 {
        (0..self.count())
            .map(|j| residual(self.next(j), self.maps[j].y))
            .fold(0.0, f64::max)
    }

    /// The monodromy `M = M_{m−1} ⋯ M_0` of the whole orbit.
    pub fn monodromy(&self) -> [[f64; 2]; 2] {
        let mut m = self.maps[0].monodromy;
        for s in &self.maps[1..] {
            m = mat_mul(s.monodromy, m);
        }
        m
    }

    /// Solver work of all segments.
    pub fn stats(&self) -> SolverStats {
        let mut st = SolverStats::default();
        for s in &self.maps {
            add_stats(&mut st, s.stats);
        }
        st
    }

    /// The node Jacobian `∂F/∂Y` (`flip`: the corner block `+I`), rows of
    /// `2m` entries, followed by `extra` zero columns.
    pub fn node_jacobian(&self, flip: bool, extra: usize) -> Vec<Vec<f64>> {
        let m = self.count();
        let n = 2 * m;
        let mut rows = vec![vec![0.0; n + extra]; n];
        for j in 0..m {
            let b = self.maps[j].monodromy;
            let next = (j + 1) % m;
            for r in 0..2 {
                rows[2 * j + r][2 * j] = b[r][0];
                rows[2 * j + r][2 * j + 1] = b[r][1];
                if flip && next == 0 {
                    rows[2 * j + r][2 * next + r] += 1.0;
                } else {
                    rows[2 * j + r][2 * next + r] -= 1.0;
                }
            }
        }
        rows
    }

    /// The orbit these segments describe, with its Floquet data, contact
    /// data and the states at every mesh period.
    pub fn orbit(&self, p: &DimensionlessParams) -> PeriodicOrbit {
        let period = self.segments.period;
        let m = self.monodromy();
        let period_tau = period as f64 * p.period();
        let floquet = if self.count() == 1 {
            floquet(m, period_tau)
        } else {
            floquet_with_det(m, self.maps.iter().map(|s| s.det).product(), period_tau)
        };
        let mut crossings = [0u64; 2];
        let mut x_range = [f64::INFINITY, f64::NEG_INFINITY];
        for s in &self.maps {
            crossings[0] += s.crossings[0];
            crossings[1] += s.crossings[1];
            x_range = [x_range[0].min(s.x_range[0]), x_range[1].max(s.x_range[1])];
        }
        PeriodicOrbit {
            period,
            y: self.nodes[0],
            points: self.maps.iter().flat_map(|s| s.points.clone()).collect(),
            monodromy: m,
            floquet,
            impact: impact(x_range[0], x_range[1], p.backlash, crossings),
            crossings,
            x_range,
            residual: self.residual(),
            iterations: 0,
            stats: self.stats(),
            segments: self.segments.clone(),
            nodes: self.nodes.clone(),
        }
    }
}

/// The nodes of `segments` along the trajectory from `y0` at τ = 0 (a
/// starting guess for multiple shooting): the states at the segment starts.
pub fn trajectory_nodes(
    p: &DimensionlessParams,
    segments: &Segments,
    y0: [f64; 2],
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<[f64; 2]>, ShootingError> {
    let mut nodes = vec![y0];
    for j in 0..segments.count() - 1 {
        let s = segment_map(p, segments, j, nodes[j], opts, cancel)?;
        nodes.push(s.y);
    }
    Ok(nodes)
}

/// The nodes of `segments` on an orbit whose states at every whole mesh
/// period are `points` (`points[k − 1]` at `kT`, the last at `pT ≡ 0`): a
/// node inside a mesh period is integrated on from the period's start.
pub fn nodes_on(
    p: &DimensionlessParams,
    segments: &Segments,
    points: &[[f64; 2]],
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<[f64; 2]>, ShootingError> {
    let mut nodes = Vec::with_capacity(segments.count());
    for b in &segments.starts {
        let whole = if b.k == 0 {
            points[points.len() - 1]
        } else {
            points[b.k - 1]
        };
        if b.i == 0 {
            nodes.push(whole);
            continue;
        }
        let part = Segments {
            period: segments.period,
            q: segments.q,
            starts: vec![Bound { k: b.k, i: 0 }, *b],
        };
        nodes.push(segment_map(p, &part, 0, whole, opts, cancel)?.y);
    }
    Ok(nodes)
}

/// Newton's method on the multiple-shooting residuals from the nodes
/// `nodes`, damped by halving when a step does not reduce the residual.
/// Returns the converged shot, its residual and the iterations taken.
pub fn newton(
    p: &DimensionlessParams,
    segments: &Segments,
    nodes: Vec<[f64; 2]>,
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
    stats: &mut SolverStats,
) -> Result<(Shot, usize), ShootingError> {
    let shot = shoot(p, segments, &nodes, opts, cancel)?;
    add_stats(stats, shot.stats());
    let res = shot.residual();
    let (shot, _, it) = damped_newton(
        (shot, res),
        segments.period,
        opts,
        |shot| {
            let rhs: Vec<f64> = shot.residuals().iter().map(|r| -r).collect();
            solve(shot.node_jacobian(false, 0), rhs).ok_or(ShootingError::Singular {
                det: crate::orbit::floquet::fold_test(shot.monodromy()),
            })
        },
        |shot, d, lambda| {
            let trial_nodes: Vec<[f64; 2]> = shot
                .nodes
                .iter()
                .enumerate()
                .map(|(j, y)| [y[0] + lambda * d[2 * j], y[1] + lambda * d[2 * j + 1]])
                .collect();
            let trial = shoot(p, segments, &trial_nodes, opts, cancel)?;
            add_stats(stats, trial.stats());
            let rt = trial.residual();
            Ok((trial, rt))
        },
    )?;
    Ok((shot, it))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit::segments::SegmentMap;
    use crate::orbit::shooting::find_orbit;

    fn impacting() -> DimensionlessParams {
        DimensionlessParams {
            zeta: 0.05,
            c: 1.0,
            k1: 0.0,
            phi: 0.0,
            fn_: 0.1,
            fe: 0.05,
            omega: 0.9,
            backlash: 1.0,
        }
    }

    /// Newton on three sub-period segments converges onto the orbit single
    /// shooting finds, with the same multipliers (from a state ten periods
    /// into the transient: across the contact surfaces the linearised step
    /// of every node is a worse model than one integration from `y_0`, so
    /// multiple shooting is for guesses near the orbit, as in continuation).
    #[test]
    fn multiple_shooting_finds_the_single_shooting_orbit() {
        let p = impacting();
        let opts = ShootingOptions::default();
        let guess = crate::orbit::stroboscopic_map(&p, [1.1, 0.0], 10, &opts, None)
            .unwrap()
            .y;
        let single = find_orbit(&p, guess, 1, &opts, None).unwrap();
        let seg = Segments::with_count(1, 3);
        let nodes = trajectory_nodes(&p, &seg, guess, &opts, None).unwrap();
        let mut stats = SolverStats::default();
        let (shot, _) = newton(&p, &seg, nodes, &opts, None, &mut stats).unwrap();
        let o = shot.orbit(&p);
        assert!(o.residual <= opts.tol);
        assert!((o.y[0] - single.y[0]).abs() < 1e-8 && (o.y[1] - single.y[1]).abs() < 1e-8);
        for (a, b) in o.floquet.multipliers.iter().zip(single.floquet.multipliers) {
            assert!((a[0] - b[0]).abs() < 1e-7 && (a[1].abs() - b[1].abs()).abs() < 1e-7);
        }
        assert_eq!(o.crossings, single.crossings);
    }

    fn block_shot(blocks: [[[f64; 2]; 2]; 2]) -> Shot {
        let map = |m: [[f64; 2]; 2]| SegmentMap {
            y: [0.0; 2],
            points: Vec::new(),
            monodromy: m,
            det: 1.0,
            crossings: [0; 2],
            x_range: [0.0; 2],
            stats: SolverStats::default(),
        };
        Shot {
            segments: Segments::with_count(2, 2),
            nodes: vec![[0.0; 2]; 2],
            maps: blocks.iter().map(|m| map(*m)).collect(),
        }
    }

    /// The node Jacobian has the kernel `(e, M_0 e)` exactly when `M e = e`,
    /// and with the flipped corner when `M e = −e`.
    #[test]
    fn node_jacobian_kernels_are_the_multipliers_plus_and_minus_one() {
        let m0 = [[2.0, 1.0], [0.5, 1.5]];
        // M_1 = R M_0^{-1} with R = diag(s, 0.3): M = R has eigenvector e_x for s.
        let inv = [[1.5 / 2.5, -1.0 / 2.5], [-0.5 / 2.5, 2.0 / 2.5]];
        for (s, flip) in [(1.0, false), (-1.0, true)] {
            let r = [[s, 0.0], [0.0, 0.3]];
            let shot = block_shot([m0, mat_mul(r, inv)]);
            let a = shot.node_jacobian(flip, 0);
            let v = [1.0, 0.0, m0[0][0], m0[1][0]];
            for row in &a {
                let av: f64 = row.iter().zip(v).map(|(x, y)| x * y).sum();
                assert!(av.abs() < 1e-14, "{a:?}");
            }
            let wrong = shot.node_jacobian(!flip, 0);
            let av: f64 = wrong[2].iter().zip(v).map(|(x, y)| x * y).sum();
            assert!(av.abs() > 0.5);
        }
    }
}
