//! The step budget of a simulation (`solver.max_steps`, the "work budget" of
//! its messages): an estimate of the solver steps it will take, made before it
//! starts, and the refusal of runs beyond the budget. (Not the quadrature's
//! evaluation budget of the stiffness engine.)
//!
//! Conventions (dimensionless time τ, see [`crate::dimensionless`]):
//! - The run integrates `transient + recorded` mesh periods of `2π/ω` each;
//!   the transient is at least five decay times `1/(ζc)` (as
//!   [`crate::simulate::simulate`] does), capped at
//!   [`crate::simulate::MAX_TRANSIENT`].
//! - Steps per unit τ are the largest of three rates: the oscillation
//!   `√(c(1+k1))` and the mesh forcing `ω`, each resolved with
//!   [`STEPS_PER_CYCLE`] steps per cycle at rtol 1e-8 (scaled by
//!   `(rtol/1e-8)^(−1/5)`, the order of the error estimator), and the
//!   explicit stability limit of Dormand–Prince on the fast damped mode,
//!   `2ζc / 3.3`.
//! - The estimate is an order of magnitude (it ignores impacts), calibrated
//!   on the built-in presets; [`STEPS_PER_SECOND`] turns it into a duration
//!   for messages.

use crate::dimensionless::DimensionlessParams;
use crate::simulate::{MAX_TRANSIENT, SimulationSettings};

/// The default work budget, estimated solver steps (≈ 50 s of work at
/// [`STEPS_PER_SECOND`]; the default pair at 1 rpm, ≈ 5·10⁷ steps, runs).
pub const DEFAULT_MAX_STEPS: i64 = 100_000_000;
/// Solver steps per oscillation cycle at rtol 1e-8 (calibration).
pub const STEPS_PER_CYCLE: f64 = 55.0;
/// Measured throughput of the simulation with the tangent equation, steps/s.
pub const STEPS_PER_SECOND: f64 = 2.0e6;

/// An up-front estimate of one simulation's work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepEstimate {
    /// Mesh periods integrated (transient and recorded).
    pub periods: f64,
    /// Mesh periods of transient.
    pub transient_periods: f64,
    /// Estimated solver steps.
    pub steps: f64,
    /// Estimated wall time at [`STEPS_PER_SECOND`], s.
    pub seconds: f64,
}

/// A run whose estimate exceeds the budget.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "this simulation would take about {} solver steps (≈ {}) over {} mesh periods, above the work budget of {} steps (solver.max_steps); {advice}",
    crate::numfmt::sig(estimate.steps, 3),
    duration(estimate.seconds),
    crate::numfmt::sig(estimate.periods, 3),
    budget
)]
pub struct OverBudget {
    /// The estimate.
    pub estimate: StepEstimate,
    /// The budget, steps.
    pub budget: i64,
    /// What to change, in words naming keys.
    pub advice: String,
}

/// Estimate the work of simulating `params` with `settings`.
pub fn estimate(params: &DimensionlessParams, settings: &SimulationSettings) -> StepEstimate {
    let p = params;
    let period = std::f64::consts::TAU / p.omega;
    let decay = if p.zeta > 0.0 && p.c > 0.0 {
        (5.0 / (p.zeta * p.c * period))
            .ceil()
            .min(MAX_TRANSIENT as f64)
    } else {
        0.0
    };
    let transient = (settings.transient_periods as f64).max(decay);
    let periods = transient + settings.recorded_periods as f64;
    let per_cycle = STEPS_PER_CYCLE * (settings.rtol / 1e-8).powf(-0.2);
    let oscillation = (p.c * (1.0 + p.k1)).max(0.0).sqrt() / std::f64::consts::TAU;
    let forcing = p.omega / std::f64::consts::TAU;
    let stability = 2.0 * p.zeta * p.c / 3.3;
    let rate = (per_cycle * oscillation.max(forcing)).max(stability);
    let steps = periods * period * rate;
    StepEstimate {
        periods,
        transient_periods: transient,
        steps,
        seconds: steps / STEPS_PER_SECOND,
    }
}

/// Solver steps of one mesh period at `rtol`, beyond any transient (the
/// rate of [`estimate`]; curves and basins count their work with it).
pub fn steps_per_period(p: &DimensionlessParams, rtol: f64) -> f64 {
    let settings = |recorded_periods| SimulationSettings {
        rtol,
        transient_periods: 0,
        recorded_periods,
        ..Default::default()
    };
    estimate(p, &settings(2)).steps - estimate(p, &settings(1)).steps
}

/// Refuse a run estimated above `budget` steps, with advice on what to change.
pub fn check(
    params: &DimensionlessParams,
    settings: &SimulationSettings,
    budget: i64,
) -> Result<StepEstimate, OverBudget> {
    let e = estimate(params, settings);
    if e.steps <= budget as f64 {
        return Ok(e);
    }
    let mut advice = Vec::new();
    let slow = params.omega < 0.1;
    if e.transient_periods > settings.transient_periods as f64 {
        advice.push(
            "the transient is five decay times 1/(ζc): more damping (operating.damping_ratio) shortens it"
                .to_string(),
        );
    }
    if slow {
        advice.push(format!(
            "the mesh frequency ratio ω = {} is low (each mesh period holds {} natural oscillations): raise operating.speed_rpm",
            crate::numfmt::msg_num(params.omega),
            crate::numfmt::sig(1.0 / params.omega, 3)
        ));
    }
    if 2.0 * params.zeta * params.c / 3.3
        > STEPS_PER_CYCLE * params.c.sqrt() / std::f64::consts::TAU
    {
        advice.push("the damping is so strong that the explicit solver is limited by stability: lower operating.damping_ratio".to_string());
    }
    advice.push(format!(
        "fewer solver.recorded_periods / solver.transient_periods, or raise solver.max_steps to {} to run it anyway",
        round_up(e.steps * 1.1)
    ));
    Err(OverBudget {
        estimate: e,
        budget,
        advice: advice.join("; "),
    })
}

/// `v` rounded up to two significant digits, as an integer literal.
fn round_up(v: f64) -> i64 {
    let unit = 10f64.powi((v.log10().floor() as i32 - 1).max(0));
    ((v / unit).ceil() * unit) as i64
}

/// A duration in words: "40 s", "3 min", "2.5 h".
pub fn duration(seconds: f64) -> String {
    if seconds < 90.0 {
        format!("{} s", crate::numfmt::sig(seconds.max(0.1), 2))
    } else if seconds < 5400.0 {
        format!("{} min", crate::numfmt::sig(seconds / 60.0, 2))
    } else {
        format!("{} h", crate::numfmt::sig(seconds / 3600.0, 2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(zeta: f64, omega: f64) -> DimensionlessParams {
        DimensionlessParams {
            zeta,
            c: 1.0,
            k1: 0.2,
            phi: 0.0,
            fn_: 0.1,
            fe: 0.0,
            omega,
            backlash: 0.0,
        }
    }

    #[test]
    fn steps_scale_with_the_slowest_mesh_and_the_strongest_damping() {
        let s = SimulationSettings::default();
        let base = estimate(&params(0.1, 1.0), &s);
        // Ten times slower mesh, same number of periods: ten times the τ span
        // at the same oscillation rate.
        let slow = estimate(&params(0.1, 0.1), &s);
        assert!((slow.steps / base.steps - 10.0).abs() < 1e-9 * 10.0);
        // Stability-limited: rate 2ζc/3.3 per unit τ.
        let stiff = estimate(&params(1000.0, 1.0), &s);
        let tau = stiff.periods * std::f64::consts::TAU;
        assert!((stiff.steps / tau - 2000.0 / 3.3).abs() < 1e-9);
    }

    #[test]
    fn over_budget_names_the_budget_key_and_a_duration() {
        let s = SimulationSettings::default();
        let e = check(&params(0.1, 1e-4), &s, 1_000_000).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("solver.max_steps") && msg.contains("operating.speed_rpm"),
            "{msg}"
        );
        assert!(check(&params(0.1, 1.0), &s, DEFAULT_MAX_STEPS).is_ok());
        // The budget the message suggests is an integer literal that admits the run.
        let suggested: i64 = msg
            .split("raise solver.max_steps to ")
            .nth(1)
            .and_then(|t| t.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap();
        assert!(check(&params(0.1, 1e-4), &s, suggested).is_ok());
    }
}
