//! The continuation driver: the start (transient, Newton, minimal period),
//! the first tangent, and the queue of branches, each continued until it
//! ends, its special points located and its doubled branches queued.

use std::sync::atomic::AtomicBool;

use super::corrector::{Nodes, Problem, Solved, StepFailure, arc_row, tangent};
use super::predictor::{Step, step};
use super::run::BranchRun;
use super::special::detect;
use super::switching::Seed;
use super::types::{Branch, Continuation, ContinuationError, ContinuationSettings};
use crate::orbit::family::PresetFamily;
use crate::orbit::floquet::modulus;
use crate::orbit::linalg::{dist, dot};
use crate::orbit::multishoot::nodes_on;
use crate::orbit::segments::Segments;
use crate::orbit::shooting::{MAX_PERIOD, PeriodicOrbit, ShootingOptions, find_orbit};

/// Continue periodic orbits of `family` from `settings.from` toward `settings.to`.
pub fn continuation(
    family: &PresetFamily,
    settings: &ContinuationSettings,
    cancel: Option<&AtomicBool>,
) -> Result<Continuation, ContinuationError> {
    check_settings(settings)?;
    let s = settings;
    let p0 = family.params(s.from)?;
    let start_err = |source| ContinuationError::Start {
        key: family.key().to_string(),
        value: s.from,
        period: s.period,
        source,
    };
    let guess = match s.start {
        Some(y) => y,
        None => {
            crate::orbit::settle::settle(&p0, s.transient_periods, cancel).map_err(start_err)?
        }
    };
    let orbit = find_orbit(&p0, guess, s.period, &s.shooting, cancel).map_err(start_err)?;
    let (orbit, note) = minimal_start(&p0, orbit, &s.shooting, cancel, family.key(), s.from);
    let period = orbit.period;
    let first = match first_point(&problem(family, s, period, cancel), &orbit, s) {
        Ok(f) => f,
        Err(StepFailure::Cancelled) => {
            return Err(ContinuationError::Cancelled(Box::new(empty(family, s))));
        }
        Err(StepFailure::Family(e)) => return Err(e.into()),
        Err(StepFailure::Newton(message)) => {
            return Err(ContinuationError::Tangent {
                key: family.key().to_string(),
                value: s.from,
                message,
            });
        }
    };
    let mut out = empty(family, s);
    out.solver_steps = orbit.stats.steps;
    out.start_period = period;
    out.note = note;
    let mut queue = std::collections::VecDeque::from([Seed {
        period,
        parent: None,
        origin: None,
        first,
    }]);
    while let Some(seed) = queue.pop_front() {
        if out.branches.len() >= s.max_branches {
            break;
        }
        let index = out.branches.len();
        let run = run_branch(family, s, cancel, seed, index);
        out.solver_steps += run.steps;
        out.branches.push(run.branch);
        out.special.extend(run.special);
        if run.cancelled {
            return Err(ContinuationError::Cancelled(Box::new(out)));
        }
        queue.extend(run.seeds);
    }
    Ok(out)
}

/// The first branch point at the orbit, with the tangent pointing toward `to`.
pub(super) fn first_point(
    prob: &Problem,
    orbit: &PeriodicOrbit,
    s: &ContinuationSettings,
) -> Result<Solved, StepFailure> {
    let u0 = [orbit.y[0], orbit.y[1], 0.0];
    let mut z0: Vec<f64> = orbit.nodes.iter().flatten().copied().collect();
    z0.push(0.0);
    let ev = prob.evaluate(&z0, &orbit.segments)?;
    let toward = [0.0, 0.0, (s.to - s.from).signum()];
    let (t, tz) = tangent(&ev.jac, &arc_row([0.0, 0.0, 1.0], z0.len()), toward)?;
    Ok(Solved {
        u: u0,
        point: prob.exact_point(&ev.orbit, 0.0)?,
        t,
        iterations: 0,
        steps: ev.steps,
        ms: Nodes::of(&ev, z0, tz),
    })
}

/// `cur` on the segments its largest multiplier calls for, when that is
/// more than it has (the count only grows along a branch): nodes from its
/// states at whole mesh periods (integrated on into a period for
/// sub-period nodes), the tangent from the Jacobian there.
fn renode(prob: &Problem, cur: &Solved) -> Result<Option<Solved>, StepFailure> {
    let growth = modulus(cur.point.multipliers[0]);
    let seg = Segments::for_growth(prob.period, growth);
    if seg.count() <= cur.ms.segments.count() {
        return Ok(None);
    }
    let p = prob
        .family
        .params(cur.point.value)
        .map_err(StepFailure::Family)?;
    let nodes = nodes_on(&p, &seg, &cur.ms.points, &prob.opts, prob.cancel)?;
    let mut z: Vec<f64> = nodes.iter().flatten().copied().collect();
    z.push(cur.u[2]);
    let ev = prob.evaluate(&z, &seg)?;
    let (t, tz) = tangent(&ev.jac, &arc_row(cur.t, z.len()), cur.t)?;
    let ms = Nodes::of(&ev, z, tz);
    Ok(Some(Solved {
        t,
        steps: cur.steps + ev.steps,
        ms,
        ..cur.clone()
    }))
}

/// The orbit at its minimal period: a solution of `P^p(y) = y` that is a
/// fixed point of `P^d` for a divisor `d < p` (confirmed by Newton on `P^d`)
/// is continued as the period-`d` orbit, so that its special points are
/// labelled from the multipliers of `P^d` (a fold of `P` is also a zero of
/// `det(DP^{2} − I)` and would pass for a period doubling). The note says so.
pub(super) fn minimal_start(
    p: &crate::dimensionless::DimensionlessParams,
    orbit: PeriodicOrbit,
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
    key: &str,
    value: f64,
) -> (PeriodicOrbit, Option<String>) {
    let n = orbit.period;
    for d in (1..n).filter(|d| n % d == 0) {
        let gap = crate::orbit::shooting::residual(orbit.y, orbit.points[d - 1]);
        if gap > 1e-6 {
            continue;
        }
        let Ok(o) = find_orbit(p, orbit.y, d, opts, cancel) else {
            continue;
        };
        if crate::orbit::shooting::residual(orbit.y, o.y) <= 1e-7 {
            let note = format!(
                "the period-{n} start at {key} = {value} converged onto an orbit of minimal period {d} (|P^{d}(y) − y| = {gap:.1e}): continued at period {d}"
            );
            return (o, Some(note));
        }
    }
    (orbit, None)
}

pub(super) fn empty(family: &PresetFamily, s: &ContinuationSettings) -> Continuation {
    Continuation {
        key: family.key().to_string(),
        settings: s.clone(),
        branches: Vec::new(),
        special: Vec::new(),
        solver_steps: 0,
        start_period: s.period,
        note: None,
    }
}

pub(super) fn check_settings(s: &ContinuationSettings) -> Result<(), ContinuationError> {
    let bad = |field, value: String, allowed| {
        Err(ContinuationError::Setting {
            field,
            value,
            allowed,
        })
    };
    if !(s.from.is_finite() && s.to.is_finite() && s.from != s.to) {
        return bad(
            "to",
            format!("{} (from {})", s.to, s.from),
            "a finite value other than from",
        );
    }
    if let Some(b) = s.bounds
        && !(b[0].is_finite() && b[1].is_finite())
    {
        return bad("bounds", format!("{b:?}"), "two finite parameter values");
    }
    if !(1..=MAX_PERIOD).contains(&s.period) {
        return bad("period", s.period.to_string(), "an integer in [1, 128]");
    }
    if let Some(y) = s.start
        && !(y[0].is_finite() && y[1].is_finite())
    {
        return bad("start", format!("{y:?}"), "two finite numbers x,v");
    }
    if !(s.ds_min > 0.0 && s.ds_min <= s.ds && s.ds <= s.ds_max && s.ds_max <= 0.5) {
        return bad("ds", s.ds.to_string(), "0 < ds_min <= ds <= ds_max <= 0.5");
    }
    if s.max_points < 2 || s.max_branches < 1 {
        return bad(
            "max_points",
            s.max_points.to_string(),
            ">= 2 (and max_branches >= 1)",
        );
    }
    Ok(())
}

pub(super) fn problem<'a>(
    family: &'a PresetFamily,
    s: &ContinuationSettings,
    period: usize,
    cancel: Option<&'a AtomicBool>,
) -> Problem<'a> {
    Problem {
        family,
        from: s.from,
        scale: (s.to - s.from).abs(),
        period,
        opts: s.shooting,
        cancel,
    }
}

/// Continue one branch from its seed until it ends.
pub(super) fn run_branch(
    family: &PresetFamily,
    s: &ContinuationSettings,
    cancel: Option<&AtomicBool>,
    seed: Seed,
    index: usize,
) -> BranchRun {
    let prob = problem(family, s, seed.period, cancel);
    let mut run = BranchRun {
        branch: Branch {
            index,
            period: seed.period,
            parent: seed.parent,
            origin: seed.origin,
            points: vec![seed.first.point.clone()],
            end: String::new(),
        },
        special: Vec::new(),
        seeds: Vec::new(),
        steps: seed.first.steps,
        cancelled: false,
        first: (seed.first.u, seed.first.t),
        reach: 0.0,
    };
    let mut cur = seed.first;
    let mut ds = s.ds;
    run.branch.end = loop {
        match renode(&prob, &cur) {
            Ok(Some(n)) => {
                run.steps += n.steps - cur.steps;
                cur = n;
            }
            Err(StepFailure::Cancelled) => {
                run.cancelled = true;
                break "cancelled".into();
            }
            // The point keeps its segments; the step itself will say if they fail.
            Ok(None) | Err(_) => {}
        }
        if run.branch.points.len() >= s.max_points {
            break format!(
                "stopped at {} = {}: {} points computed (the limit max_points)",
                family.key(),
                cur.point.value,
                s.max_points
            );
        }
        let (next, sigma, last) = match step(&prob, s, &cur, &mut ds) {
            Step::Accepted(n) => (*n, ds, None),
            Step::Last(n, sigma, reason) => (*n, sigma, Some(reason)),
            Step::Retry => continue,
            Step::End(reason) => break reason,
            Step::Cancelled => {
                run.cancelled = true;
                break "cancelled".into();
            }
        };
        run.steps += next.steps;
        if let Some(reason) = accept(&prob, s, &cur, &next, sigma, &mut run) {
            break reason;
        }
        if let Some(reason) = last {
            break reason;
        }
        if next.iterations <= 2 {
            ds = (ds * 1.5).min(s.ds_max);
        } else if next.iterations >= 5 {
            ds = (ds * 0.6).max(s.ds_min);
        }
        cur = next;
    };
    run
}

/// Detect special points between `cur` and `next` (a step `sigma`), then add
/// `next` to the branch; `Some(reason)` when the branch ends there.
pub(super) fn accept(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    next: &Solved,
    sigma: f64,
    run: &mut BranchRun,
) -> Option<String> {
    match detect(prob, s, cur, next, sigma, run) {
        Err(()) => {
            run.cancelled = true;
            return Some("cancelled".into());
        }
        Ok(Some(reason)) => return Some(reason),
        Ok(None) => {}
    }
    let (key, lam) = (prob.family.key(), next.point.value);
    run.branch.points.push(next.point.clone());
    let gap = dist(next.u, run.first.0);
    run.reach = run.reach.max(gap);
    // Closed: back at the seed (within the step, or 1e-4 but at most a tenth
    // of the way the branch went: the loops of a deep cascade are small),
    // in the same direction, after having left it.
    let near = sigma.max(1e-4f64.min(0.1 * run.reach));
    if run.branch.points.len() > 5
        && gap < near
        && run.reach > 4.0 * near
        && dot(next.t, run.first.1) > 0.0
    {
        return Some(format!(
            "the branch closed on itself (an isola) at {key} = {lam}"
        ));
    }
    None
}
