//! Seeds of the curves: one-parameter continuations along `x` at a few
//! values of `y`, whose located special points (LP, PD, GR) are points of
//! the curves, and the first converged point of a curve at a seed.
//!
//! Conventions: the seed lines are `y_k = y_lo + (k + ½)(y_hi − y_lo)/K`,
//! `k = 0 … K−1`; each continuation starts from the orbit a transient
//! reaches at `x_lo` (else at `x_hi`, continued back) with period-doubled
//! branches up to the requested period. The lines run in parallel; their
//! results are kept in line order, so the seeds do not depend on the core
//! count.

use rayon::prelude::*;

use crate::orbit::continuation::{ContinuationSettings, SpecialKind, continuation};
use crate::orbit::segments::Segments;
use crate::orbit::shooting::find_orbit;
use crate::orbit::turning::segment_extrema;

use super::extended::{Defining, Extended, Graze};
use super::plane::Plane;
use super::trace::State;
use super::{CurveError, CurveSpec};
use crate::orbit::step_failure::StepFailure;

/// A located special point of a one-parameter continuation.
#[derive(Debug, Clone)]
pub(super) struct Seed {
    pub(super) kind: SpecialKind,
    pub(super) period: usize,
    /// Scaled parameters.
    pub(super) s: [f64; 2],
    /// The orbit's phase-0 point.
    pub(super) y: [f64; 2],
}

/// The seed lines' continuations and their special points of the kinds
/// asked for, in line order; notes on lines without a periodic start.
pub(super) fn collect(
    plane: &Plane,
    spec: &CurveSpec,
    cancel: Option<&std::sync::atomic::AtomicBool>,
    on_line: &(dyn Fn() + Sync),
) -> Result<(Vec<Seed>, Vec<String>, u64), CurveError> {
    let lines: Vec<f64> = (0..spec.seeds)
        .map(|k| (k as f64 + 0.5) / spec.seeds as f64)
        .collect();
    let results: Vec<_> = lines
        .par_iter()
        .map(|&sy| {
            let r = line(plane, spec, sy, cancel);
            on_line();
            r
        })
        .collect();
    let (mut seeds, mut notes, mut steps) = (Vec::new(), Vec::new(), 0);
    for r in results {
        match r? {
            Ok((s, st)) => {
                seeds.extend(s);
                steps += st;
            }
            Err(note) => notes.push(note),
        }
    }
    Ok((seeds, notes, steps))
}

/// The continuation along x at the scaled `sy`: its seeds and solver steps,
/// or a note why the line has none.
#[allow(clippy::type_complexity)]
fn line(
    plane: &Plane,
    spec: &CurveSpec,
    sy: f64,
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<Result<(Vec<Seed>, u64), String>, CurveError> {
    let [_, y] = plane.values([0.0, sy]);
    let family = plane.x_family_at(y).map_err(|source| CurveError::Key {
        flag: "--y",
        source,
    })?;
    let mut last = String::new();
    for (from, to) in [(plane.xr[0], plane.xr[1]), (plane.xr[1], plane.xr[0])] {
        let s = ContinuationSettings {
            from,
            to,
            max_period: spec.max_period,
            ds_max: spec.ds_max,
            ..ContinuationSettings::default()
        };
        match continuation(&family, &s, cancel) {
            Ok(c) => {
                let seeds = c
                    .special
                    .iter()
                    .filter(|q| spec.kinds.contains(&q.kind) && q.period <= spec.max_period)
                    .map(|q| Seed {
                        kind: q.kind,
                        period: q.period,
                        s: plane.scaled([q.value, y]),
                        y: q.y,
                    })
                    .collect();
                return Ok(Ok((seeds, c.solver_steps)));
            }
            Err(crate::orbit::continuation::ContinuationError::Cancelled(_)) => {
                return Err(CurveError::Cancelled);
            }
            Err(e) => last = e.to_string(),
        }
    }
    Ok(Err(format!(
        "no seeds on the line {} = {y}: {last}",
        plane.y_key()
    )))
}

impl Extended<'_> {
    /// The first point of the curve through `seed`: the orbit there, the
    /// defining data (borders from its null vectors, or the extremum that
    /// touches `±β_b`), corrected onto the curve at the seed's `y`.
    pub(super) fn seed_state(&self, seed: &Seed) -> Result<State, StepFailure> {
        let p = self.plane.params(seed.s).map_err(StepFailure::Family)?;
        let o = find_orbit(&p, seed.y, seed.period, &self.opts, self.cancel)?;
        let mut z: Vec<f64> = o.nodes.iter().flatten().copied().collect();
        z.extend(seed.s);
        let def = match seed.kind {
            SpecialKind::Grazing => {
                Defining::Grazing(grazing_extremum(self, &o.segments, &o.nodes, seed.s)?)
            }
            k => self.initial_borders(&z, &o.segments, k == SpecialKind::PeriodDoubling)?,
        };
        // Hold y at the seed's line: the corrector puts x on the curve, and
        // its tangent (bordered by the same row) points toward larger y.
        let along_y = [0.0, 0.0, 0.0, 1.0];
        self.correct(z, &o.segments, &def, along_y, along_y)
    }
}

/// The extremum of the orbit nearest to `+β_b` or `−β_b`.
fn grazing_extremum(
    ext: &Extended,
    seg: &Segments,
    nodes: &[[f64; 2]],
    s: [f64; 2],
) -> Result<Graze, StepFailure> {
    let p = ext.plane.params(s).map_err(StepFailure::Family)?;
    let period_tau = seg.period as f64 * p.period();
    let mut best: Option<(f64, Graze)> = None;
    for (j, y) in nodes.iter().enumerate() {
        for [t, x, k] in segment_extrema(&p, seg, j, *y, &ext.opts, ext.cancel)? {
            for side in [1.0, -1.0] {
                let gap = (x - side * p.backlash).abs();
                if best.is_none_or(|b| gap < b.0) {
                    let g = Graze {
                        phase: t / period_tau,
                        kind: k,
                        side,
                    };
                    best = Some((gap, g));
                }
            }
        }
    }
    best.map(|b| b.1)
        .ok_or_else(|| StepFailure::Newton("the orbit has no extremum".into()))
}
