//! The period-doubling cascade of a continuation: the chain of PDs from the
//! starting branch to the deepest doubled branch, with the intervals between
//! consecutive PDs and their ratios (Feigenbaum's δ = 4.669… in the limit).
//!
//! Conventions: `steps` in the order of the chain (period 1 → 2 first);
//! `intervals[k] = |λ_{k+1} − λ_k|`, `ratios[k] = intervals[k] /
//! intervals[k+1]`; parameter values in the continuation's key.

use serde::Serialize;

use super::types::{Continuation, SpecialKind};

/// One PD of the cascade.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CascadeStep {
    /// Period before the doubling.
    pub period: usize,
    /// Parameter value of the PD.
    pub value: f64,
    /// The branch (of period `period`) the PD is on.
    pub branch: usize,
}

/// The cascade with its intervals and ratios.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cascade {
    /// The PDs in order.
    pub steps: Vec<CascadeStep>,
    /// Distances between consecutive PDs.
    pub intervals: Vec<f64>,
    /// Ratios of consecutive intervals.
    pub ratios: Vec<f64>,
}

/// The main cascade of `c`: follow the deepest doubled branch back through
/// its parents to the start, then add the PD on the deepest branch itself
/// (whose doubled branch was not started, e.g. beyond `max_period`).
pub fn cascade(c: &Continuation) -> Cascade {
    let mut steps = Vec::new();
    if let Some(deepest) = c.branches.iter().max_by_key(|b| b.period) {
        let mut b = deepest;
        while let (Some(parent), Some(origin)) = (b.parent, b.origin) {
            steps.push(CascadeStep {
                period: b.period / 2,
                value: origin,
                branch: parent,
            });
            match c.branches.get(parent) {
                Some(p) => b = p,
                None => break,
            }
        }
        steps.reverse();
        let own = c
            .special
            .iter()
            .find(|s| s.branch == deepest.index && s.kind == SpecialKind::PeriodDoubling);
        if let Some(pd) = own {
            steps.push(CascadeStep {
                period: deepest.period,
                value: pd.value,
                branch: deepest.index,
            });
        }
    }
    let intervals: Vec<f64> = steps
        .windows(2)
        .map(|w| (w[1].value - w[0].value).abs())
        .collect();
    let ratios = intervals
        .windows(2)
        .filter(|w| w[1] > 0.0)
        .map(|w| w[0] / w[1])
        .collect();
    Cascade {
        steps,
        intervals,
        ratios,
    }
}
