//! Test functions along a branch and the location of special points: LP,
//! PD and NS by Illinois on the step length, grazing by the turning point
//! that moved across `±β_b`; a located PD seeds the doubled branch.

use super::corrector::{Problem, Solved, StepFailure};
use super::predictor::{at_step, half_period_gap};
use super::run::BranchRun;
use super::switching::switch_at_pd;
use super::types::{BranchPoint, ContinuationSettings, SpecialKind, SpecialPoint};
use crate::orbit::floquet::{flip_test, fold_test, torus_test};
use crate::orbit::locate::{Bracket, illinois};
use crate::orbit::shooting::MAX_PERIOD;
use crate::orbit::turning::{kind, nearest};

/// Test-function values of a point, in [`SpecialKind`] order (grazing = crossings).
pub(super) fn tests_of(p: &BranchPoint) -> [Option<f64>; 3] {
    let m = p.monodromy;
    [Some(fold_test(m)), Some(flip_test(m)), torus_test(m)]
}

pub(super) const KINDS: [SpecialKind; 3] = [
    SpecialKind::Fold,
    SpecialKind::PeriodDoubling,
    SpecialKind::NeimarkSacker,
];

/// Test functions between `cur` and `next` (one step `ds`): locate every sign
/// change (and impact-pattern change), label it, and seed doubled branches.
pub(super) fn detect(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    next: &Solved,
    ds: f64,
    run: &mut BranchRun,
) -> Result<Option<String>, ()> {
    let (a, b) = (tests_of(&cur.point), tests_of(&next.point));
    for i in 0..3 {
        let (Some(ta), Some(tb)) = (a[i], b[i]) else {
            continue;
        };
        if ta.signum() == tb.signum() || ta == 0.0 {
            continue;
        }
        let found = match locate(prob, s, cur, ds, |p| tests_of(p)[i].unwrap_or(f64::NAN), ta) {
            Ok(f) => f,
            Err(StepFailure::Cancelled) => return Err(()),
            Err(_) => continue,
        };
        if KINDS[i] == SpecialKind::Fold && half_period_gap(&found.0.point, prob.period) < 1e-3 {
            // det(M − I) of a doubled orbit vanishes where it meets the
            // period-p/2 orbit again (the pitchfork of P^p at the parent's PD).
            return Ok(Some(format!(
                "rejoined the period-{} orbit at its period doubling ({} = {})",
                prob.period / 2,
                prob.family.key(),
                found.0.point.value
            )));
        }
        record(prob, s, found, KINDS[i], run);
    }
    if cur.point.crossings != next.point.crossings {
        match locate_grazing(prob, s, cur, next, ds) {
            Ok(Some(found)) => record(prob, s, found, SpecialKind::Grazing, run),
            Err(StepFailure::Cancelled) => return Err(()),
            _ => {}
        }
    }
    Ok(None)
}

/// Store a located special point on the branch and seed the doubled branch at a PD.
pub(super) fn record(
    prob: &Problem,
    s: &ContinuationSettings,
    found: (Solved, f64),
    kind: SpecialKind,
    run: &mut BranchRun,
) {
    let (sol, bracket) = found;
    let duplicate = run.special.iter().any(|q| {
        // The same point again (possibly another phase of the same orbit).
        q.kind == kind && (q.value - sol.point.value).abs() <= 1e-7 * prob.scale
    });
    if duplicate {
        return;
    }
    let mut point = sol.point.clone();
    point.label = Some(kind);
    run.special.push(SpecialPoint {
        kind,
        branch: run.branch.index,
        period: prob.period,
        value: point.value,
        y: point.y,
        multipliers: point.multipliers,
        bracket,
    });
    run.branch.points.push(point);
    if kind == SpecialKind::PeriodDoubling
        && s.switch_branches
        && 2 * prob.period <= MAX_PERIOD.min(s.max_period)
    {
        if let Some(seed) = switch_at_pd(prob, &sol, run.branch.index) {
            run.seeds.push(seed);
        }
    }
}

/// Illinois (regula falsi) on the step length for a zero of `test` in `(0, ds)`.
pub(super) fn locate(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    ds: f64,
    test: impl Fn(&BranchPoint) -> f64,
    t0: f64,
) -> Result<(Solved, f64), StepFailure> {
    let sb = at_step(prob, cur, ds)?;
    let fb = test(&sb.point);
    let br = Bracket {
        a: 0.0,
        fa: t0,
        sa: cur.clone(),
        b: ds,
        fb,
        sb,
    };
    let width = |br: &Bracket<Solved>| (br.sb.point.value - br.sa.point.value).abs();
    let br = illinois(
        br,
        |c| {
            let sc = at_step(prob, cur, c)?;
            let fc = test(&sc.point);
            Ok::<_, StepFailure>((sc, fc))
        },
        |br| width(br) <= s.locate_tol * prob.scale && (br.b - br.a) <= 1e-7,
    )?;
    let w = width(&br);
    Ok((br.best(), w))
}

/// Locate the grazing between `cur` and `next` (a step `ds`), whose contact
/// crossings differ. When exactly one turning point moved across `±β_b`, it
/// is followed (same kind, nearest phase) and `x_i − level`, a smooth
/// function of the step, is solved by [`locate`]: the grazing is where the
/// extremum equals `±β_b`, to the location tolerance. Otherwise: bisection
/// on the change of the crossing counts.
pub(super) fn locate_grazing(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    next: &Solved,
    ds: f64,
) -> Result<Option<(Solved, f64)>, StepFailure> {
    let beta = prob
        .family
        .params(cur.point.value)
        .map_err(StepFailure::Family)?
        .backlash;
    if let Some((phase, k, level)) = grazing_turn(&cur.point, &next.point, beta) {
        let test =
            |p: &BranchPoint| nearest(&p.turning, phase, k, 1.0).map_or(f64::NAN, |x| x - level);
        let t0 = test(&cur.point);
        if t0 * test(&next.point) < 0.0 {
            return locate(prob, s, cur, ds, test, t0).map(Some);
        }
    }
    let (mut a, mut b) = (0.0, ds);
    let (mut sa, mut sb) = (cur.clone(), next.clone());
    for _ in 0..50 {
        if (sb.point.value - sa.point.value).abs() <= s.locate_tol * prob.scale || b - a <= 1e-9 {
            break;
        }
        let c = 0.5 * (a + b);
        let sc = at_step(prob, cur, c)?;
        if sc.point.crossings == cur.point.crossings {
            (a, sa) = (c, sc);
        } else {
            (b, sb) = (c, sc);
        }
    }
    let width = (sb.point.value - sa.point.value).abs();
    Ok(Some((sb, width)))
}

/// The one turning point of `a` (phase, kind, level) whose match in `b` lies
/// on the other side of `+β_b` or `−β_b`; `None` when there is not exactly one.
pub(super) fn grazing_turn(a: &BranchPoint, b: &BranchPoint, beta: f64) -> Option<(f64, f64, f64)> {
    let mut found = Vec::new();
    for (i, q) in a.turning.iter().enumerate() {
        let k = kind(&a.turning, i);
        let Some(xb) = nearest(&b.turning, q[0], k, 1.0) else {
            continue;
        };
        for level in [beta, -beta] {
            if (q[1] - level) * (xb - level) < 0.0 {
                found.push((q[0], k, level));
            }
        }
    }
    (found.len() == 1).then(|| found[0])
}
