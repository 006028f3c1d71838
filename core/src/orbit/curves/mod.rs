//! Curves of bifurcations in two parameters: the folds (LP), period
//! doublings (PD) and grazings (GR) of periodic orbits continued over a
//! rectangle of two preset keys, and the codimension-two points where they
//! meet or end (docs/model.md §10, "Curves in two parameters").
//!
//! # Method
//!
//! 1. **Seeds.** One-parameter continuations along `x` at a few `y`
//!    ([`seeds`]) locate special points; each is a point of a curve.
//! 2. **Curves.** From every seed not already on a computed curve, the
//!    extended system ([`extended`]: multiple shooting plus a minimally
//!    augmented defining function for LP and PD, the grazing condition for
//!    GR) is continued both ways by pseudo-arclength ([`trace`]) until the
//!    curve leaves the rectangle (it lands exactly on the edge), closes, or
//!    stops with a stated reason. Every point is a converged solution.
//! 3. **Codimension two.** Test functions along each curve ([`codim2`])
//!    locate cusps, fold–flip and 1:2 points and the non-smooth points where
//!    a fold or flip curve meets a grazing curve.
//! 4. **Neimark–Sacker.** With damping, `det M = e^{−2ζc·pT} < 1`
//!    (Liouville) for every orbit, so a complex pair has `|μ| < 1` and no NS
//!    curve exists; a request for NS gets that reason, computed at the
//!    rectangle's corners, instead of a search.
//!
//! Conventions: scaled parameters `(s_x, s_y) ∈ [0, 1]²` ([`plane`]);
//! curves are in the order of their seeds (seed lines ascending in `y`,
//! each line's special points in the order the continuation found them);
//! the result does not depend on the core count.

pub mod codim2;
pub mod extended;
pub mod plane;
mod seeds;
mod trace;
pub mod types;

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use crate::orbit::continuation::SpecialKind;
use crate::orbit::floquet::Complex;
use crate::orbit::shooting::{MAX_PERIOD, ShootingOptions};
use crate::orbit::step_failure::StepFailure;
use crate::preset::Preset;

pub use codim2::Codim2Kind;
pub use plane::Plane;
pub use types::{CurveError, CurveSpec};

use extended::Extended;
use seeds::Seed;
use trace::{State, Step, StepSize, dist4, dot4, reduced};

/// Allowed number of seed lines.
pub const SEEDS: [usize; 2] = [1, 64];
/// Allowed points per curve.
pub const MAX_POINTS: [usize; 2] = [4, 100_000];

/// One converged point of a curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvePoint {
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// Floquet multipliers `[re, im]` of the orbit there.
    pub multipliers: [Complex; 2],
    /// The orbit's phase-0 point `[x, v]`.
    pub state: [f64; 2],
}

/// One curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    /// LP, PD or GR.
    pub kind: SpecialKind,
    /// Period of the orbit, mesh periods.
    pub period: usize,
    /// Points in curve order.
    pub points: Vec<CurvePoint>,
    /// Why each end of the curve is where it is (first end, last end).
    pub ends: [String; 2],
    /// The seed `(x, y)` the curve was computed from.
    pub seed: [f64; 2],
}

/// A codimension-two point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Codim2 {
    /// Kind.
    pub kind: Codim2Kind,
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// Period of the orbit.
    pub period: usize,
    /// Index of the curve it was found on.
    pub curve: usize,
}

/// The result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveSet {
    /// What was asked.
    pub spec: CurveSpec,
    /// The curves.
    pub curves: Vec<Curve>,
    /// The codimension-two points.
    pub codim2: Vec<Codim2>,
    /// Statements about what was not found and why (NS, lines without seeds).
    pub notes: Vec<String>,
    /// Seeds found by the one-parameter continuations, and how many of them
    /// lay on a curve already computed.
    pub seeds: [usize; 2],
    /// Accepted solver steps.
    pub solver_steps: u64,
}

/// Progress of a curve computation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Progress {
    /// Seed lines finished.
    pub lines: usize,
    /// Curves finished.
    pub curves: usize,
    /// Curve points computed.
    pub points: usize,
}

/// How a computation reports and stops.
#[derive(Clone, Copy, Default)]
pub struct CurveControl<'a> {
    /// Set to stop early.
    pub cancel: Option<&'a AtomicBool>,
    /// Called with the progress after every line, point and curve.
    pub progress: Option<&'a (dyn Fn(Progress) + Sync)>,
}

/// Check a request before any work: keys, ranges, settings.
pub fn validate(preset: &Preset, spec: &CurveSpec) -> Result<Plane, CurveError> {
    let plane = Plane::new(preset, &spec.x, spec.x_range, &spec.y, spec.y_range)?;
    let bad = |flag, value: String, allowed: String| {
        Err(CurveError::Setting {
            flag,
            value,
            allowed,
        })
    };
    if spec.kinds.is_empty() {
        return Err(CurveError::NoKinds);
    }
    if !(SEEDS[0]..=SEEDS[1]).contains(&spec.seeds) {
        return bad(
            "--seeds",
            spec.seeds.to_string(),
            format!("an integer in [{}, {}]", SEEDS[0], SEEDS[1]),
        );
    }
    if !(1..=MAX_PERIOD).contains(&spec.max_period) {
        return bad(
            "--max-period",
            spec.max_period.to_string(),
            format!("an integer in [1, {MAX_PERIOD}]"),
        );
    }
    if !(MAX_POINTS[0]..=MAX_POINTS[1]).contains(&spec.max_points) {
        let allowed = format!("an integer in [{}, {}]", MAX_POINTS[0], MAX_POINTS[1]);
        return bad("--max-points", spec.max_points.to_string(), allowed);
    }
    if !(spec.ds_max > 1e-6 && spec.ds_max <= 0.2) {
        return bad(
            "--ds-max",
            spec.ds_max.to_string(),
            "a number in (1e-6, 0.2]".into(),
        );
    }
    Ok(plane)
}

/// Solver steps per mesh period of the tangent system at the shooting
/// tolerance, at the scaled point `s` (the work estimate's rate, [`crate::budget`]).
fn steps_per_period(plane: &Plane, s: [f64; 2]) -> Result<f64, CurveError> {
    let p = plane.params(s).map_err(|source| CurveError::Key {
        flag: "--x",
        source,
    })?;
    Ok(crate::step_budget::steps_per_period(
        &p,
        ShootingOptions::default().rtol,
    ))
}

/// Integrations of one orbit per point of a seed branch (corrector
/// iterations × the map and its parameter difference, and the turning
/// points) and per point of a curve (the map, two parameter and two node
/// differences, the turning points, the cusp coefficient), calibrated on the
/// built-in presets (docs/model.md §10).
const PER_BRANCH_POINT: f64 = 7.0;
const PER_CURVE_POINT: f64 = 20.0;

/// An up-front estimate of the solver steps of `spec`: the seed lines'
/// continuations (a branch per period up to `max_period`, about `1.5/ds_max`
/// points each) and the curves (as many per kind as periods, each at most
/// `max_points`), at the largest per-period rate of the rectangle's corners.
pub fn estimate(plane: &Plane, spec: &CurveSpec) -> Result<f64, CurveError> {
    let mut rate: f64 = 0.0;
    for s in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]] {
        rate = rate.max(steps_per_period(plane, s)?);
    }
    let periods = (spec.max_period as f64).log2().floor() + 1.0;
    let mean_period = (2.0 * spec.max_period as f64 - 1.0) / periods;
    let per_branch = 1.5 / spec.ds_max * PER_BRANCH_POINT * mean_period * rate;
    let lines = spec.seeds as f64 * periods * per_branch;
    let kinds = spec
        .kinds
        .iter()
        .filter(|k| **k != SpecialKind::NeimarkSacker)
        .count() as f64;
    let curve_points = (spec.max_points as f64).min(3.0 / spec.ds_max);
    let curves = kinds * periods * curve_points * PER_CURVE_POINT * mean_period * rate;
    Ok(lines + curves)
}

/// Compute the curves of `spec` on `preset`.
pub fn curves(
    preset: &Preset,
    spec: &CurveSpec,
    control: &CurveControl,
) -> Result<CurveSet, CurveError> {
    let plane = validate(preset, spec)?;
    let progress = std::sync::Mutex::new(Progress::default());
    let report = |f: &dyn Fn(&mut Progress)| {
        if let Ok(mut p) = progress.lock() {
            f(&mut p);
            if let Some(cb) = control.progress {
                cb(*p);
            }
        }
    };
    let smooth: Vec<SpecialKind> = spec
        .kinds
        .iter()
        .copied()
        .filter(|k| *k != SpecialKind::NeimarkSacker)
        .collect();
    let mut notes = Vec::new();
    if spec.kinds.contains(&SpecialKind::NeimarkSacker) {
        notes.push(no_torus_note(&plane)?);
    }
    if smooth
        .iter()
        .any(|k| matches!(k, SpecialKind::Fold | SpecialKind::PeriodDoubling))
    {
        notes.push(
            "fold–flip and 1:2 points need a second multiplier −1 or +1 on a fold or flip curve; with det M = e^{−2ζc·pT} in (0, 1) the other multiplier of a fold is det M > 0 and of a flip −det M > −1, so they cannot occur (their test functions are monitored along the curves)".into(),
        );
    }
    let (seeds, line_notes, mut steps) = if smooth.is_empty() {
        (Vec::new(), Vec::new(), 0)
    } else {
        let spec2 = CurveSpec {
            kinds: smooth,
            ..spec.clone()
        };
        seeds::collect(&plane, &spec2, control.cancel, &|| {
            report(&|p| p.lines += 1)
        })?
    };
    notes.extend(line_notes);
    let mut out = CurveSet {
        spec: spec.clone(),
        curves: Vec::new(),
        codim2: Vec::new(),
        notes,
        seeds: [seeds.len(), 0],
        solver_steps: 0,
    };
    for seed in &seeds {
        if out.curves.iter().any(|c| covers(&plane, c, seed)) {
            out.seeds[1] += 1;
            continue;
        }
        let ext = Extended {
            plane: &plane,
            kind: seed.kind,
            opts: ShootingOptions::default(),
            cancel: control.cancel,
        };
        let on_point = || report(&|p| p.points += 1);
        let index = out.curves.len();
        match ext.curve(seed, spec, index, &on_point) {
            Ok((curve, codim2, st)) => {
                steps += st;
                out.curves.push(curve);
                merge_codim2(&plane, &mut out.codim2, codim2);
                report(&|p| p.curves += 1);
            }
            Err(StepFailure::Cancelled) => return Err(CurveError::Cancelled),
            Err(e) => out.notes.push(format!(
                "the {} seed of period {} at ({}, {}) gave no curve: {}",
                seed.kind.label(),
                seed.period,
                plane.values(seed.s)[0],
                plane.values(seed.s)[1],
                failure_text(&e)
            )),
        }
    }
    out.solver_steps = steps;
    Ok(out)
}

fn failure_text(e: &StepFailure) -> String {
    match e {
        StepFailure::Newton(m) => m.clone(),
        StepFailure::Family(f) => f.to_string(),
        StepFailure::Cancelled => "cancelled".into(),
    }
}

/// Keep one codimension-two point per place (a fold–grazing point is found
/// on the fold curve and on the grazing curve).
fn merge_codim2(plane: &Plane, all: &mut Vec<Codim2>, new: Vec<Codim2>) {
    for q in new {
        let s = plane.scaled([q.x, q.y]);
        let seen = all.iter().any(|a| {
            let t = plane.scaled([a.x, a.y]);
            a.kind == q.kind && (s[0] - t[0]).abs() < 1e-6 && (s[1] - t[1]).abs() < 1e-6
        });
        if !seen {
            all.push(q);
        }
    }
}

/// Whether `seed` lies on `curve`: same kind and period, the curve crosses
/// the seed's line within 1e-3 of the range of it, and the orbit there is
/// the seed's (one of its phases).
fn covers(plane: &Plane, curve: &Curve, seed: &Seed) -> bool {
    if curve.kind != seed.kind || curve.period != seed.period {
        return false;
    }
    let [xs, ys] = plane.values(seed.s);
    let tol = 1e-3 * (plane.xr[1] - plane.xr[0]);
    curve.points.windows(2).any(|w| {
        let (a, b) = (&w[0], &w[1]);
        if (a.y - ys) * (b.y - ys) > 0.0 || a.y == b.y {
            return false;
        }
        let f = (ys - a.y) / (b.y - a.y);
        let x = a.x + f * (b.x - a.x);
        let state = [
            a.state[0] + f * (b.state[0] - a.state[0]),
            a.state[1] + f * (b.state[1] - a.state[1]),
        ];
        (x - xs).abs() <= tol
            && (state[0] - seed.y[0])
                .abs()
                .max((state[1] - seed.y[1]).abs())
                < 1e-2
    })
}

/// Why no Neimark–Sacker curve exists in the rectangle (see the module docs).
fn no_torus_note(plane: &Plane) -> Result<String, CurveError> {
    let mut worst: Option<(f64, [f64; 2])> = None;
    for s in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]] {
        let p = plane.params(s).map_err(|source| CurveError::Key {
            flag: "--x",
            source,
        })?;
        let det = (-2.0 * p.zeta * p.c * p.period()).exp();
        if worst.is_none_or(|w| det > w.0) {
            worst = Some((det, plane.values(s)));
        }
    }
    let (det, at) = worst.unwrap_or((0.0, [0.0, 0.0]));
    Ok(if det < 1.0 {
        format!(
            "no Neimark–Sacker curve: det M = e^{{−2ζc·pT}} ≤ {} < 1 for every orbit in the rectangle (largest for p = 1 at the corner {} = {}, {} = {}), so a complex pair has |μ| = √det M < 1 and never reaches the unit circle",
            crate::numfmt::sig(det, 4),
            plane.x_key(),
            at[0],
            plane.y_key(),
            at[1]
        )
    } else {
        format!(
            "no Neimark–Sacker curve: ζc = 0 at {} = {}, {} = {}, where det M = 1 for every orbit and a complex pair lies on the unit circle everywhere (a degenerate, conservative case, not a curve)",
            plane.x_key(),
            at[0],
            plane.y_key(),
            at[1]
        )
    })
}

impl Extended<'_> {
    /// The curve through `seed`, both ways from it, with its
    /// codimension-two points and the solver steps.
    fn curve(
        &self,
        seed: &Seed,
        spec: &CurveSpec,
        index: usize,
        on_point: &dyn Fn(),
    ) -> Result<(Curve, Vec<Codim2>, u64), StepFailure> {
        let start = self.seed_state(seed)?;
        let mut steps = start.steps;
        let mut back_start = start.clone();
        back_start.t = back_start.t.map(|v| -v);
        back_start.tz.iter_mut().for_each(|v| *v = -*v);
        let (back, end0, c0, st0) = self.trace(back_start, spec, index, on_point)?;
        let (fwd, end1, c1, st1) = self.trace(start.clone(), spec, index, on_point)?;
        steps += st0 + st1;
        let mut states: Vec<&State> = back.iter().rev().collect();
        states.push(&start);
        states.extend(fwd.iter());
        let points = states.iter().map(|s| self.point(s)).collect();
        let mut codim2 = c0;
        codim2.extend(c1);
        let curve = Curve {
            kind: seed.kind,
            period: seed.period,
            points,
            ends: [end0, end1],
            seed: self.plane.values(seed.s),
        };
        Ok((curve, codim2, steps))
    }

    fn point(&self, st: &State) -> CurvePoint {
        let [x, y] = self.plane.values(st.s());
        CurvePoint {
            x,
            y,
            multipliers: st.multipliers(),
            state: st.orbit.y,
        }
    }

    /// Continue from `start` along its tangent until the curve ends: the
    /// states after `start`, why it ended, the codimension-two points on
    /// the way and the solver steps.
    #[allow(clippy::type_complexity)]
    fn trace(
        &self,
        start: State,
        spec: &CurveSpec,
        index: usize,
        on_point: &dyn Fn(),
    ) -> Result<(Vec<State>, String, Vec<Codim2>, u64), StepFailure> {
        let mut ds = StepSize {
            ds: 0.01f64.min(spec.ds_max),
            min: 1e-6,
            max: spec.ds_max,
        };
        let (origin, t0) = (reduced(&start.z), start.t);
        let (mut states, mut codim2, mut steps, mut reach) = (Vec::new(), Vec::new(), 0, 0.0f64);
        let mut cur = start;
        let end = loop {
            if states.len() + 1 >= spec.max_points / 2 {
                break format!(
                    "{} points computed (the limit --max-points)",
                    spec.max_points
                );
            }
            if let Some(n) = self.renode(&cur)? {
                steps += n.steps;
                cur = n;
            }
            let (next, sigma, last) = match self.step(&cur, &mut ds) {
                Step::Accepted(n) => (*n, ds.ds, None),
                Step::Edge(n, sigma, why) => (*n, sigma, Some(why)),
                Step::Retry => continue,
                Step::End(why) => break format!("stopped: {why}"),
                Step::Cancelled => return Err(StepFailure::Cancelled),
            };
            steps += next.steps;
            codim2.extend(self.between(&cur, &next, sigma, index)?);
            on_point();
            let gap = dist4(reduced(&next.z), origin);
            reach = reach.max(gap);
            let near = sigma.max(1e-4f64.min(0.1 * reach));
            let closed =
                states.len() > 5 && gap < near && reach > 4.0 * near && dot4(next.t, t0) > 0.0;
            states.push(next);
            if let Some(why) = last {
                break why;
            }
            if closed {
                break "the curve closed on itself".into();
            }
            let it = states.last().map_or(0, |s| s.iterations);
            if it <= 2 {
                ds.ds = (ds.ds * 1.5).min(ds.max);
            } else if it >= 5 {
                ds.ds = (ds.ds * 0.6).max(ds.min);
            }
            cur = states
                .last()
                .cloned()
                .ok_or_else(|| StepFailure::Newton("no point".into()))?;
        };
        Ok((states, end, codim2, steps))
    }

    /// The codimension-two points between two consecutive points.
    fn between(
        &self,
        cur: &State,
        next: &State,
        sigma: f64,
        index: usize,
    ) -> Result<Vec<Codim2>, StepFailure> {
        let mut out = Vec::new();
        let (a, b) = (self.tests(cur)?, self.tests(next)?);
        for ((kind, ta), (_, tb)) in a.iter().zip(&b) {
            if ta.signum() == tb.signum() || *ta == 0.0 {
                continue;
            }
            let i = a.iter().position(|q| q.0 == *kind).unwrap_or(0);
            let test =
                move |e: &Extended, s: &State| -> Result<f64, StepFailure> { Ok(e.tests(s)?[i].1) };
            match self.locate(cur, next, sigma, (*ta, *tb), test) {
                Ok(st) => out.push(self.codim2(*kind, &st, index)),
                Err(StepFailure::Cancelled) => return Err(StepFailure::Cancelled),
                Err(_) => {}
            }
        }
        if self.kind != SpecialKind::Grazing && cur.crossings != next.crossings {
            if let Some((phase, k, level)) = self.moved_extremum(cur, next)? {
                let test = move |_: &Extended, s: &State| -> Result<f64, StepFailure> {
                    codim2::nearest3(&s.turning, phase, k)
                        .map(|x| x - level)
                        .ok_or_else(|| StepFailure::Newton("the extremum disappeared".into()))
                };
                let (ta, tb) = (test(self, cur)?, test(self, next)?);
                if ta * tb < 0.0 {
                    let kind = if self.kind == SpecialKind::Fold {
                        Codim2Kind::FoldGrazing
                    } else {
                        Codim2Kind::FlipGrazing
                    };
                    match self.locate(cur, next, sigma, (ta, tb), test) {
                        Ok(st) => out.push(self.codim2(kind, &st, index)),
                        Err(StepFailure::Cancelled) => return Err(StepFailure::Cancelled),
                        Err(_) => {}
                    }
                }
            }
        }
        Ok(out)
    }

    fn codim2(&self, kind: Codim2Kind, st: &State, curve: usize) -> Codim2 {
        let [x, y] = self.plane.values(st.s());
        Codim2 {
            kind,
            x,
            y,
            period: st.seg.period,
            curve,
        }
    }
}
