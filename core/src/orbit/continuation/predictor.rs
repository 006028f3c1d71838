//! One predictor–corrector step along a branch, its step-size halving, and
//! the last step that lands exactly on an end of the parameter range.

use super::corrector::{Problem, Solved, StepFailure, reduced};
use super::types::{BranchPoint, ContinuationSettings};
use crate::orbit::floquet::modulus;
use crate::orbit::linalg::{axpy, dist, dot};

/// The outcome of one predictor–corrector step.
pub(super) enum Step {
    /// A new point.
    Accepted(Box<Solved>),
    /// The last point, exactly on an end of the range, the step length that
    /// reached it and why the branch ends there.
    Last(Box<Solved>, f64, String),
    /// The step was halved; try again.
    Retry,
    /// The branch ends, for this reason.
    End(String),
    /// Cancelled.
    Cancelled,
}

/// Halve the step; below `ds_min` the branch ends, stopped at `value` for `why`.
pub(super) fn halve(
    prob: &Problem,
    s: &ContinuationSettings,
    ds: &mut f64,
    value: f64,
    why: &str,
) -> Step {
    *ds *= 0.5;
    if *ds < s.ds_min {
        Step::End(format!(
            "stopped at {} = {value}: {why} (at the smallest step {:e})",
            prob.family.key(),
            s.ds_min
        ))
    } else {
        Step::Retry
    }
}

/// One predictor–corrector step of size `ds` from `cur`; halves `ds` on
/// failure. A step that would leave the range ([`ContinuationSettings::range`])
/// lands exactly on its end.
pub(super) fn step(prob: &Problem, s: &ContinuationSettings, cur: &Solved, ds: &mut f64) -> Step {
    let (lo, hi) = s.range();
    let z_pred = axpy(&cur.ms.z, *ds, &cur.ms.tz);
    let pred = reduced(&z_pred);
    let lam_pred = prob.lambda(pred[2]);
    let edge = |lam: f64| if lam > hi { hi } else { lo };
    if lam_pred < lo || lam_pred > hi {
        return land(prob, s, cur, ds, edge(lam_pred));
    }
    let value = cur.point.value;
    let next = match prob.correct(z_pred, &cur.ms.segments, cur.t, cur.t) {
        Ok(n) => n,
        Err(StepFailure::Cancelled) => return Step::Cancelled,
        Err(StepFailure::Newton(m)) => {
            let mu = modulus(cur.point.multipliers[0]);
            let why = format!("{m} (largest multiplier |μ| = {mu:.3e} at the last point)");
            return halve(prob, s, ds, value, &why);
        }
        Err(StepFailure::Family(e)) => {
            let why = format!("the branch leaves the parameter range: {e}");
            return halve(prob, s, ds, value, &why);
        }
    };
    // A point of half the period is another branch (where a doubled branch
    // really meets its parent, at a PD of the parent, the fold test of the
    // doubled orbit vanishes and the special points say so first).
    if half_period_gap(&next.point, prob.period) < 1e-7 {
        let why = format!(
            "the corrector converged onto the period-{} orbit",
            prob.period / 2
        );
        return halve(prob, s, ds, value, &why);
    }
    // A corrector that wandered far from the predictor, or a tangent that
    // turned sharply, may have jumped to another branch: shorter step.
    if dist(next.u, pred) > 0.5 * *ds + 1e-9 || dot(next.t, cur.t) < 0.9 {
        return halve(prob, s, ds, value, "the branch turns too sharply");
    }
    if next.point.value < lo || next.point.value > hi {
        return land(prob, s, cur, ds, edge(next.point.value));
    }
    Step::Accepted(Box::new(next))
}

/// The last point of the branch, exactly at `λ = edge` (an end of the
/// range): the predictor where the tangent reaches `edge`, corrected with λ
/// held there. On failure the step is halved, so the branch approaches the
/// end with shorter steps and tries again.
pub(super) fn land(
    prob: &Problem,
    s: &ContinuationSettings,
    cur: &Solved,
    ds: &mut f64,
    edge: f64,
) -> Step {
    let (lo, hi) = s.range();
    let key = prob.family.key();
    let value = cur.point.value;
    let s_edge = (edge - prob.from) / prob.scale;
    let sigma = (s_edge - cur.u[2]) / cur.t[2];
    if !(sigma.is_finite() && sigma >= 0.0 && sigma <= 1.5 * *ds) {
        return halve(
            prob,
            s,
            ds,
            value,
            &format!("the branch does not reach {edge}"),
        );
    }
    let mut z_pred = axpy(&cur.ms.z, sigma, &cur.ms.tz);
    if let Some(last) = z_pred.last_mut() {
        *last = s_edge;
    }
    let pred = reduced(&z_pred);
    let which = if edge == s.from { "start" } else { "end" };
    match prob.correct(z_pred, &cur.ms.segments, [0.0, 0.0, 1.0], cur.t) {
        Ok(n) if dist(n.u, pred) <= 0.5 * sigma.max(*ds) + 1e-9 && dot(n.t, cur.t) >= 0.9 => {
            let reason = format!("reached {key} = {edge}, the {which} of the range [{lo}, {hi}]");
            Step::Last(Box::new(n), sigma, reason)
        }
        Err(StepFailure::Cancelled) => Step::Cancelled,
        _ => halve(
            prob,
            s,
            ds,
            value,
            &format!("the corrector could not land on {edge}"),
        ),
    }
}

/// Corrected point at step `sigma` from `cur` along its tangent.
pub(super) fn at_step(prob: &Problem, cur: &Solved, sigma: f64) -> Result<Solved, StepFailure> {
    let z = axpy(&cur.ms.z, sigma, &cur.ms.tz);
    prob.correct(z, &cur.ms.segments, cur.t, cur.t)
}

/// `|x(pT/2) − x(0)|` of a point of an even-period branch (∞ for odd periods):
/// 0 when the orbit is really of half the period.
pub(super) fn half_period_gap(p: &BranchPoint, period: usize) -> f64 {
    if period % 2 != 0 {
        return f64::INFINITY;
    }
    p.poincare_x.get(period / 2 - 1).map_or(f64::INFINITY, |x| {
        (x - p.y[0]).abs() / p.y[0].abs().max(1.0)
    })
}
