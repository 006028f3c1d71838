//! The attractor one initial condition reaches: the stroboscopic map is
//! iterated from it until the trajectory
//! 1. comes back to within [`DETECT`] of itself after `q ≤ max_period`
//!    mesh periods, and shooting from there converges to a stable period-`q`
//!    orbit (the attractor, exact);
//! 2. stays within [`CAPTURE`] of a known periodic attractor for a whole
//!    period of it, or in cells of a known aperiodic one for
//!    [`CAPTURE_STEPS`] iterates;
//! 3. lands in an already visited recurrence cell `recurrences` times in a
//!    row (Attractors.jl's recurrence criterion, Datseris & Wagemakers 2022)
//!    and then, over [`RECORD`] further iterates, neither converges to a
//!    periodic orbit nor contracts toward one: an aperiodic attractor; or
//! 4. diverges, or the budget of `max_periods` mesh periods ends: unsettled,
//!    never guessed.
//!
//! Conventions as in [`super::types`]; one iterate is one mesh period
//! `T = 2π/ω` of the dimensionless equation from phase 0.

use std::collections::{BTreeSet, HashSet, VecDeque};
use std::sync::atomic::AtomicBool;

use crate::dimensionless::DimensionlessParams;
use crate::equation::GearOde;
use crate::orbit::shooting::{ShootingOptions, find_orbit};
use crate::solver::{Dopri5, SolverError, SolverOptions, StepControl};

use super::BasinSpec;
use super::types::{Attractor, AttractorKind, Outcome, cell, distance, nearest};

/// Recurrence distance after `q` periods that starts a shooting refinement.
pub const DETECT: f64 = 1e-5;
/// Distance to a known periodic attractor that counts as captured.
pub const CAPTURE: f64 = 1e-4;
/// Iterates in a known aperiodic attractor's cells that count as captured.
pub const CAPTURE_STEPS: usize = 32;
/// Iterates recorded once the recurrence criterion holds.
pub const RECORD: usize = 256;
/// |x| or |v| beyond which a trajectory has diverged.
const DIVERGED: f64 = 1e6;

/// Classifies initial conditions on one equation.
pub(crate) struct Classifier<'a> {
    pub p: DimensionlessParams,
    pub spec: &'a BasinSpec,
    pub known: &'a [Attractor],
    pub cancel: Option<&'a AtomicBool>,
}

/// Cancelled from outside.
#[derive(Debug)]
pub(crate) struct Cancelled;

/// The points and recurrence cells recorded once the criterion holds.
type Record = (Vec<[f64; 2]>, BTreeSet<[i64; 2]>);

/// A trajectory on the section, with what the tests need.
struct Walk {
    /// Latest point first, at most `max_period + 1`.
    hist: VecDeque<[f64; 2]>,
    visited: HashSet<[i64; 2]>,
    in_a_row: usize,
    /// Recorded points and cells once the recurrence criterion holds.
    record: Option<Record>,
    /// (known attractor, iterates near it so far).
    near: Option<(usize, usize)>,
    /// Iterate of the last failed shooting refinement.
    last_try: Option<usize>,
}

impl Classifier<'_> {
    /// What `y0` reaches, and the solver steps it took.
    pub(crate) fn classify(&self, y0: [f64; 2]) -> Result<(Outcome, u64), Cancelled> {
        let mut steps = 0;
        let out = self.walk(y0, &mut steps);
        out.map(|o| (o, steps))
    }

    fn walk(&self, y0: [f64; 2], steps: &mut u64) -> Result<Outcome, Cancelled> {
        let period = self.p.period();
        let Ok(mut s) = Dopri5::new(GearOde { p: self.p }, 0.0, y0, SolverOptions::default())
        else {
            return Ok(Outcome::Diverged);
        };
        let mut w = Walk {
            hist: VecDeque::with_capacity(self.spec.max_period + 1),
            visited: HashSet::new(),
            in_a_row: 0,
            record: None,
            near: None,
            last_try: None,
        };
        for k in 1..=self.spec.max_periods {
            let mut ctl = StepControl {
                cancel: self.cancel,
                progress: None,
            };
            let r = s.advance_to(k as f64 * period, None, |_, _| {}, &mut ctl);
            *steps = s.stats().steps;
            match r {
                Ok(()) => {}
                Err(SolverError::Cancelled { .. }) => return Err(Cancelled),
                Err(_) => return Ok(Outcome::Diverged),
            }
            let y = *s.y();
            if !(y[0].abs() < DIVERGED && y[1].abs() < DIVERGED) {
                return Ok(Outcome::Diverged);
            }
            w.hist.push_front(y);
            w.hist.truncate(self.spec.max_period + 1);
            if let Some(i) = self.captured(&mut w, y) {
                return Ok(Outcome::Known(i));
            }
            if let Some(o) = self.periodic(&mut w, k, steps)? {
                return Ok(o);
            }
            if let Some(o) = self.recur(&mut w, y, steps)? {
                return Ok(o);
            }
        }
        Ok(Outcome::Unsettled)
    }

    /// A known attractor that has captured the trajectory.
    fn captured(&self, w: &mut Walk, y: [f64; 2]) -> Option<usize> {
        let h = self.spec.recurrence_cell;
        let here = self.known.iter().position(|a| match a.kind {
            AttractorKind::Periodic => nearest(&a.points, y) < CAPTURE,
            AttractorKind::Aperiodic => a.cells.binary_search(&cell(y, h)).is_ok(),
        });
        let Some(i) = here else {
            w.near = None;
            return None;
        };
        let n = match w.near {
            Some((j, n)) if j == i => n + 1,
            _ => 1,
        };
        w.near = Some((i, n));
        let a = &self.known[i];
        let needed = match a.kind {
            AttractorKind::Periodic => a.period.unwrap_or(1) + 1,
            AttractorKind::Aperiodic => CAPTURE_STEPS,
        };
        (n >= needed).then_some(i)
    }

    /// A stable periodic orbit the trajectory has converged to.
    fn periodic(
        &self,
        w: &mut Walk,
        k: usize,
        steps: &mut u64,
    ) -> Result<Option<Outcome>, Cancelled> {
        if w.last_try.is_some_and(|t| k < t + 8) {
            return Ok(None);
        }
        let y = w.hist[0];
        let Some(q) = (1..w.hist.len()).find(|&q| distance(w.hist[q], y) < DETECT) else {
            return Ok(None);
        };
        let out = self.refine(y, q, steps)?;
        if out.is_none() {
            w.last_try = Some(k);
        }
        Ok(out)
    }

    /// Shooting from `y` with period `q`: the stable orbit near `y`, if any.
    fn refine(&self, y: [f64; 2], q: usize, steps: &mut u64) -> Result<Option<Outcome>, Cancelled> {
        let opts = ShootingOptions::default();
        match find_orbit(&self.p, y, q, &opts, self.cancel) {
            Ok(o) => {
                *steps += o.stats.steps;
                let near = nearest(&o.points, y) < 100.0 * DETECT;
                if !(o.floquet.stable && near) {
                    return Ok(None);
                }
                let m = o.minimal_period(1e-9);
                Ok(Some(Outcome::Periodic {
                    period: m,
                    points: o.points[..m].to_vec(),
                    multipliers: o.floquet.multipliers,
                }))
            }
            Err(crate::orbit::shooting::ShootingError::Solver(SolverError::Cancelled {
                ..
            })) => Err(Cancelled),
            Err(_) => Ok(None),
        }
    }

    /// The recurrence criterion and the recording after it.
    fn recur(
        &self,
        w: &mut Walk,
        y: [f64; 2],
        steps: &mut u64,
    ) -> Result<Option<Outcome>, Cancelled> {
        let c = cell(y, self.spec.recurrence_cell);
        let Some((points, cells)) = w.record.as_mut() else {
            if w.visited.insert(c) {
                w.in_a_row = 0;
            } else {
                w.in_a_row += 1;
            }
            if w.in_a_row >= self.spec.recurrences {
                w.record = Some((Vec::with_capacity(RECORD), BTreeSet::new()));
            }
            return Ok(None);
        };
        points.push(y);
        cells.insert(c);
        if points.len() < RECORD {
            return Ok(None);
        }
        let points = std::mem::take(points);
        let cells: Vec<[i64; 2]> = std::mem::take(cells).into_iter().collect();
        w.record = None;
        w.in_a_row = 0;
        // Still contracting toward a period-q orbit: shoot from the last point.
        if let Some(q) = contracting(&points, self.spec.max_period) {
            if let Some(o) = self.refine(y, q, steps)? {
                return Ok(Some(o));
            }
            return Ok(None);
        }
        Ok(Some(Outcome::Aperiodic { points, cells }))
    }
}

/// The smallest `q ≤ max_period` whose mean recurrence distance
/// `|y_k − y_{k−q}|` over the last quarter of the record is below half of
/// that over the first quarter (a slowly converging periodic orbit, e.g.
/// near a fold where a multiplier is close to 1; on a chaotic set the two
/// means, of 64 distances each, agree).
fn contracting(points: &[[f64; 2]], max_period: usize) -> Option<usize> {
    let n = points.len();
    let quarter = n / 4;
    let mean = |q: usize, range: std::ops::Range<usize>| {
        let len = range.len().max(1) as f64;
        range
            .map(|k| distance(points[k], points[k - q]))
            .sum::<f64>()
            / len
    };
    (1..=max_period.min(quarter)).find(|&q| {
        let first = mean(q, q..q + quarter);
        let last = mean(q, n - quarter..n);
        last < 0.5 * first
    })
}
