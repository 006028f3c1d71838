//! Basins on a grid of initial conditions: two passes of [`Classifier`]
//! (every fourth initial condition per axis, then the rest with the
//! attractors of the first known), outcomes merged in grid order into
//! deduplicated attractors, and the fractions (conventions in [`super`]).

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::dimensionless::DimensionlessParams;

use super::classify::{Cancelled, Classifier};
use super::types::{Attractor, AttractorKind, Outcome, nearest};
use super::{BasinError, BasinSpec, DIVERGED, UNSETTLED, validate};

/// Periodic outcomes of one period closer than this are one attractor.
const SAME: f64 = 1e-6;
/// Stride of the first pass.
const STRIDE: usize = 4;

/// A share of the initial conditions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Share {
    /// Initial conditions.
    pub count: usize,
    /// `count / N`.
    pub fraction: f64,
    /// `√(f(1 − f)/N)`.
    pub uncertainty: f64,
}

impl Share {
    fn of(count: usize, n: usize) -> Self {
        let f = count as f64 / n.max(1) as f64;
        Share {
            count,
            fraction: f,
            uncertainty: (f * (1.0 - f) / n.max(1) as f64).sqrt(),
        }
    }
}

/// The basins of one equation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasinResult {
    /// What was asked.
    pub spec: BasinSpec,
    /// Grid values of `x0`.
    pub x0: Vec<f64>,
    /// Grid values of `v0`.
    pub v0: Vec<f64>,
    /// `labels[j][i]` for `(x0[i], v0[j])`: attractor id, `-1` unsettled, `-2` diverged.
    pub labels: Vec<Vec<i32>>,
    /// The attractors in the order found, with their basin fractions.
    pub attractors: Vec<Attractor>,
    /// Initial conditions that did not settle within the budget.
    pub unsettled: Share,
    /// Initial conditions whose trajectory diverged.
    pub diverged: Share,
    /// Accepted solver steps.
    pub solver_steps: u64,
}

/// Progress: initial conditions classified so far, of all.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BasinProgress {
    /// Classified.
    pub done: usize,
    /// All.
    pub total: usize,
}

/// How a computation reports and stops.
#[derive(Clone, Copy, Default)]
pub struct BasinControl<'a> {
    /// Set to stop early.
    pub cancel: Option<&'a AtomicBool>,
    /// Called (from worker threads) with the progress.
    pub progress: Option<&'a (dyn Fn(BasinProgress) + Sync)>,
}

/// Why a pass stopped.
enum Stop {
    Cancelled,
    Budget,
}

/// The basins of `spec` on the equation `p`.
pub fn basins(
    p: &DimensionlessParams,
    spec: &BasinSpec,
    control: &BasinControl,
) -> Result<BasinResult, BasinError> {
    validate(spec)?;
    p.validate()
        .map_err(|e| BasinError::Params(e.to_string()))?;
    let (xs, vs) = (BasinSpec::values(spec.x0), BasinSpec::values(spec.v0));
    let n = xs.len() * vs.len();
    let coarse = |k: &usize| (k % xs.len()) % STRIDE == 0 && (k / xs.len()) % STRIDE == 0;
    let first: Vec<usize> = (0..n).filter(coarse).collect();
    let rest: Vec<usize> = (0..n).filter(|k| !coarse(k)).collect();
    let done = AtomicUsize::new(0);
    let used = AtomicU64::new(0);
    let mut labels = vec![UNSETTLED; n];
    let mut attractors: Vec<Attractor> = Vec::new();
    let mut steps = 0;
    for pass in [first, rest] {
        let known = attractors.clone();
        let c = Classifier {
            p: *p,
            spec,
            known: &known,
            cancel: control.cancel,
        };
        let outcomes: Result<Vec<(Outcome, u64)>, Stop> = pass
            .par_iter()
            .map(|&k| {
                if used.load(Ordering::Relaxed) > spec.max_steps {
                    return Err(Stop::Budget);
                }
                let out = c.classify([xs[k % xs.len()], vs[k / xs.len()]]);
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(cb) = control.progress {
                    cb(BasinProgress { done: d, total: n });
                }
                let (o, s) = out.map_err(|_: Cancelled| Stop::Cancelled)?;
                used.fetch_add(s, Ordering::Relaxed);
                Ok((o, s))
            })
            .collect();
        let outcomes = outcomes.map_err(|e| match e {
            Stop::Cancelled => BasinError::Cancelled,
            Stop::Budget => BasinError::Budget {
                steps: used.load(Ordering::Relaxed),
                done: done.load(Ordering::Relaxed),
                cells: n,
                budget: spec.max_steps,
            },
        })?;
        for (&k, (o, s)) in pass.iter().zip(outcomes) {
            steps += s;
            labels[k] = merge(&mut attractors, o);
        }
    }
    let count = |l: i32| labels.iter().filter(|&&v| v == l).count();
    for a in &mut attractors {
        let s = Share::of(count(a.id as i32), n);
        (a.count, a.fraction, a.uncertainty) = (s.count, s.fraction, s.uncertainty);
    }
    Ok(BasinResult {
        spec: spec.clone(),
        unsettled: Share::of(count(UNSETTLED), n),
        diverged: Share::of(count(DIVERGED), n),
        labels: labels.chunks(xs.len()).map(<[i32]>::to_vec).collect(),
        x0: xs,
        v0: vs,
        attractors,
        solver_steps: steps,
    })
}

/// The label of outcome `o`, adding a new attractor when it is one.
fn merge(all: &mut Vec<Attractor>, o: Outcome) -> i32 {
    let id = match o {
        Outcome::Known(i) => return i as i32,
        Outcome::Unsettled => return UNSETTLED,
        Outcome::Diverged => return DIVERGED,
        Outcome::Periodic {
            period,
            points,
            multipliers,
        } => {
            let y = points[points.len() - 1];
            let seen = all.iter().position(|a| {
                a.kind == AttractorKind::Periodic
                    && a.period == Some(period)
                    && nearest(&a.points, y) < SAME
            });
            if let Some(i) = seen {
                return i as i32;
            }
            let mut a = empty(all.len(), AttractorKind::Periodic, points);
            a.period = Some(period);
            a.multipliers = Some(multipliers);
            a
        }
        Outcome::Aperiodic { points, cells } => {
            let seen = all.iter().position(|a| {
                a.kind == AttractorKind::Aperiodic
                    && cells.iter().any(|c| a.cells.binary_search(c).is_ok())
            });
            if let Some(i) = seen {
                return i as i32;
            }
            let mut a = empty(all.len(), AttractorKind::Aperiodic, points);
            a.cells = cells;
            a
        }
    };
    all.push(id);
    (all.len() - 1) as i32
}

fn empty(id: usize, kind: AttractorKind, points: Vec<[f64; 2]>) -> Attractor {
    Attractor {
        id,
        kind,
        period: None,
        points,
        multipliers: None,
        cells: Vec::new(),
        count: 0,
        fraction: 0.0,
        uncertainty: 0.0,
    }
}
