//! Attractors and basin fractions continued along a parameter: basins at
//! each value, each attractor matched to one of the previous value by the
//! Hausdorff distance of their section points (greedy, smallest first, as
//! Attractors.jl's global continuation matches by distance), so ids persist
//! along the parameter (conventions in [`super`]).

use serde::Serialize;

use crate::orbit::family::PresetFamily;

use super::grid::{BasinControl, BasinResult, Share, basins};
use super::types::{Attractor, AttractorKind, nearest};
use super::{BasinError, BasinSpec};

/// One attractor at one parameter value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tracked {
    /// Id along the parameter.
    pub id: usize,
    /// How it was identified.
    pub kind: AttractorKind,
    /// Period (periodic only).
    pub period: Option<usize>,
    /// Basin fraction.
    pub fraction: f64,
    /// Its standard error.
    pub uncertainty: f64,
    /// Mean of its section points.
    pub centroid: [f64; 2],
}

/// The basins at one parameter value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasinStep {
    /// Parameter value.
    pub value: f64,
    /// Its attractors.
    pub attractors: Vec<Tracked>,
    /// Unsettled share.
    pub unsettled: Share,
    /// Diverged share.
    pub diverged: Share,
}

/// Attractors and fractions along a parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasinContinuation {
    /// The parameter.
    pub key: String,
    /// One step per value, in the order given.
    pub steps: Vec<BasinStep>,
    /// Number of distinct ids.
    pub ids: usize,
    /// Accepted solver steps.
    pub solver_steps: u64,
}

/// `max(sup_a d(a, B), sup_b d(b, A))` of two point sets.
pub fn hausdorff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let one = |p: &[[f64; 2]], q: &[[f64; 2]]| p.iter().map(|y| nearest(q, *y)).fold(0.0, f64::max);
    one(a, b).max(one(b, a))
}

/// Ids for `new` given the previous value's attractors `old` (with their
/// ids): greedy matching by increasing Hausdorff distance; unmatched new
/// attractors get `next`, `next + 1`, …
pub fn match_ids(old: &[(usize, &Attractor)], new: &[Attractor], next: &mut usize) -> Vec<usize> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, (_, a)) in old.iter().enumerate() {
        for (j, b) in new.iter().enumerate() {
            pairs.push((hausdorff(&a.points, &b.points), i, j));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut ids: Vec<Option<usize>> = vec![None; new.len()];
    let mut used = vec![false; old.len()];
    for (_, i, j) in pairs {
        if !used[i] && ids[j].is_none() {
            used[i] = true;
            ids[j] = Some(old[i].0);
        }
    }
    ids.into_iter()
        .map(|id| {
            id.unwrap_or_else(|| {
                *next += 1;
                *next - 1
            })
        })
        .collect()
}

/// Basins of `spec` at each of `values` of `family`'s key.
pub fn basins_along(
    family: &PresetFamily,
    values: &[f64],
    spec: &BasinSpec,
    control: &BasinControl,
) -> Result<BasinContinuation, BasinError> {
    let mut out = BasinContinuation {
        key: family.key().to_string(),
        steps: Vec::new(),
        ids: 0,
        solver_steps: 0,
    };
    let mut prev: Option<(BasinResult, Vec<usize>)> = None;
    for &v in values {
        let r = basins(&family.params(v)?, spec, control)?;
        let ids = match &prev {
            None => {
                out.ids = r.attractors.len();
                (0..r.attractors.len()).collect()
            }
            Some((pr, pids)) => {
                let old: Vec<(usize, &Attractor)> =
                    pids.iter().copied().zip(pr.attractors.iter()).collect();
                match_ids(&old, &r.attractors, &mut out.ids)
            }
        };
        out.solver_steps += r.solver_steps;
        out.steps.push(BasinStep {
            value: v,
            attractors: r
                .attractors
                .iter()
                .zip(&ids)
                .map(|(a, &id)| tracked(a, id))
                .collect(),
            unsettled: r.unsettled,
            diverged: r.diverged,
        });
        prev = Some((r, ids));
    }
    Ok(out)
}

fn tracked(a: &Attractor, id: usize) -> Tracked {
    let n = a.points.len().max(1) as f64;
    let c = a
        .points
        .iter()
        .fold([0.0, 0.0], |s, p| [s[0] + p[0] / n, s[1] + p[1] / n]);
    Tracked {
        id,
        kind: a.kind,
        period: a.period,
        fraction: a.fraction,
        uncertainty: a.uncertainty,
        centroid: c,
    }
}
