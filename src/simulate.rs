//! One simulation of the dimensionless gear equation: transient, recording,
//! Poincaré map, spectrum, Lyapunov exponents and the regime label.
//!
//! Conventions:
//! - Time is the dimensionless τ; one mesh period is `T = 2π/ω`. Recording
//!   starts at `τ_0 = transient_periods · T` and the Poincaré points are the
//!   states at `τ_0 + k·T`, `k = 1..=recorded_periods`, each an exact step end
//!   of the solver (a stop time, not an interpolation).
//! - The trace holds the last `trace_periods` periods, sampled
//!   `samples_per_period` times per period on the solver's dense output.
//! - The spectrum is of x over all recorded periods (Hann window), frequency in
//!   multiples of the mesh frequency.
//! - Lyapunov exponents are per unit τ, from the 2×2 variational matrix
//!   integrated alongside and re-orthonormalised every period; their sum is
//!   checked against the trace identity λ1 + λ2 = −2ζc.

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use crate::analysis::{
    ImpactClass, LyapunovAccumulator, Regime, RegimeEvidence, Spectrum, amplitude_spectrum,
    classify, converging_period, detect_period, impact_class, lyapunov_threshold, zero_one_k_tol,
};
use crate::model::{DimensionlessParams, ParamError};
use crate::ode::{GearOde, GearTangentOde};
use crate::preset::Preset;
use crate::solver::{
    Control as SolverControl, Dopri5, SampleGrid, SolverError, SolverOptions, SolverStats,
};

/// What to integrate and record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationSettings {
    /// Relative tolerance of the solver.
    pub rtol: f64,
    /// Absolute tolerance of the solver.
    pub atol: f64,
    /// Mesh periods discarded before recording (a minimum: extended to five
    /// decay times 1/(ζc) when that is longer).
    pub transient_periods: usize,
    /// Mesh periods recorded.
    pub recorded_periods: usize,
    /// Mesh periods kept in the trace (≤ recorded).
    pub trace_periods: usize,
    /// Dense-output samples per mesh period.
    pub samples_per_period: usize,
    /// Initial state [x, x′]; `None` starts at the loaded static equilibrium.
    pub initial: Option<[f64; 2]>,
    /// Integrate the variational equation for the Lyapunov exponents.
    pub lyapunov: bool,
    /// Largest period looked for in the Poincaré points.
    pub max_period: usize,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            rtol: 1e-8,
            atol: 1e-10,
            transient_periods: 300,
            recorded_periods: 512,
            trace_periods: 20,
            samples_per_period: 32,
            initial: None,
            lyapunov: true,
            max_period: 32,
        }
    }
}

impl SimulationSettings {
    /// The settings of a preset's `[solver]` table.
    pub fn from_preset(preset: &Preset) -> Self {
        let s = &preset.solver;
        SimulationSettings {
            rtol: s.rtol,
            atol: s.atol,
            transient_periods: s.transient_periods.max(0) as usize,
            recorded_periods: s.recorded_periods.max(1) as usize,
            trace_periods: s.trace_periods.max(1) as usize,
            samples_per_period: s.samples_per_period.max(8) as usize,
            ..SimulationSettings::default()
        }
    }
}

/// The time trace (last periods), uniformly sampled.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Trace {
    /// τ of each sample.
    pub tau: Vec<f64>,
    /// x of each sample.
    pub x: Vec<f64>,
    /// x′ of each sample.
    pub v: Vec<f64>,
}

/// Everything one simulation produces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Simulation {
    /// The parameters simulated.
    pub params: DimensionlessParams,
    /// The regime label and its evidence.
    pub regime: Regime,
    /// Stroboscopic points [x, x′] at the mesh period.
    pub poincare: Vec<[f64; 2]>,
    /// The last periods of the response.
    pub trace: Trace,
    /// Amplitude spectrum of x.
    pub spectrum: Spectrum,
    /// Both Lyapunov exponents (λ1 ≥ λ2), per unit τ, when computed.
    pub lyapunov_exponents: Option<[f64; 2]>,
    /// Minimum and maximum of x over the recording.
    pub x_range: [f64; 2],
    /// Solver counters, transient and recording together.
    pub stats: SolverStats,
    /// State at the end, to seed a continuation.
    pub final_state: [f64; 2],
    /// Mesh periods of transient actually discarded (the setting, or five
    /// decay times 1/(ζc) when that is longer).
    pub transient_periods: usize,
    /// Things the user should know about this run.
    pub warnings: Vec<String>,
}

/// Upper bound of the automatic transient extension, mesh periods.
pub const MAX_TRANSIENT: usize = 100_000;

/// Why a simulation stopped without a result.
#[derive(Debug, thiserror::Error)]
pub enum SimulationError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A setting is out of range.
    #[error("simulation setting {field} = {value} is not allowed: expected {allowed}")]
    Setting {
        /// Setting name.
        field: &'static str,
        /// Value given.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The response grows without bound (parametric instability, no damping).
    #[error(
        "the response grows without bound (|x| = {x:.3e} at τ = {tau:.6e}, more than {bound:.1e}): \
         parametric instability; add damping (zeta) or reduce the stiffness fluctuation (k1)"
    )]
    Unbounded {
        /// τ where the bound was passed.
        tau: f64,
        /// |x| there.
        x: f64,
        /// The bound.
        bound: f64,
    },
    /// The solver stopped (step-size underflow, step limit, non-finite state, cancelled).
    #[error(transparent)]
    Solver(#[from] SolverError),
}

impl SimulationError {
    /// Whether the run was cancelled (not a failure).
    pub fn is_cancelled(&self) -> bool {
        matches!(self, SimulationError::Solver(SolverError::Cancelled { .. }))
    }
}

/// Cancellation flag and progress callback for long runs.
#[derive(Default)]
pub struct Control<'a> {
    /// Set to true to stop as soon as possible.
    pub cancel: Option<&'a AtomicBool>,
    /// Called with the fraction done, in [0, 1].
    pub progress: Option<&'a (dyn Fn(f64) + Sync)>,
}

/// Run one simulation.
pub fn simulate(
    params: &DimensionlessParams,
    settings: &SimulationSettings,
    control: &Control,
) -> Result<Simulation, SimulationError> {
    params.validate()?;
    check_settings(settings)?;
    let p = *params;
    let period = p.period();
    let spp = settings.samples_per_period;
    // At least five decay times 1/(ζc) of transient (MODEL.md §3), capped.
    let decay_periods = if p.zeta > 0.0 {
        (5.0 / (p.zeta * p.c * period))
            .ceil()
            .min(MAX_TRANSIENT as f64) as usize
    } else {
        0
    };
    let n_tr = settings.transient_periods.max(decay_periods);
    let transient_extended = n_tr > settings.transient_periods;
    let n_rec = settings.recorded_periods;
    let n_trace = settings.trace_periods.min(n_rec);
    let total = (n_tr + n_rec) as f64;
    let options = SolverOptions {
        rtol: settings.rtol,
        atol: settings.atol,
        ..SolverOptions::default()
    };
    let y0 = settings.initial.unwrap_or([p.backlash + p.fn_ / p.c, 0.0]);
    // Far beyond any bounded response of this forcing: the static load, the
    // clearance and the excitation amplitude, times 1e8.
    let bound = 1e8 * (1.0 + p.backlash + p.fn_.abs() / p.c + p.fe * p.omega * p.omega.max(1.0));
    let check = |tau: f64, y: &[f64]| {
        if y[0].abs() > bound || y[1].abs() > bound * p.omega.max(1.0) {
            Err(SimulationError::Unbounded {
                tau,
                x: y[0].abs(),
                bound,
            })
        } else {
            Ok(())
        }
    };
    let report = |k: usize| {
        if let Some(f) = control.progress {
            f(k as f64 / total);
        }
    };

    // Transient: the plain 2-state system.
    let mut solver = Dopri5::new(GearOde { p }, 0.0, y0, options)?;
    let mut ctl = SolverControl {
        cancel: control.cancel,
        progress: None,
    };
    let chunk = (n_tr / 20).max(1);
    let mut k = 0;
    while k < n_tr {
        let next = (k + chunk).min(n_tr);
        solver.advance_to(next as f64 * period, None, |_, _| {}, &mut ctl)?;
        k = next;
        check(solver.t(), solver.y())?;
        report(k);
    }
    let mut stats = solver.stats();
    let tau0 = solver.t();
    let start = *solver.y();

    // Recording: with the tangent matrix when Lyapunov exponents are wanted.
    let mut rec = Dopri5::new(
        GearTangentOde { p },
        tau0,
        [start[0], start[1], 1.0, 0.0, 0.0, 1.0],
        options,
    )?;
    let mut lyap = LyapunovAccumulator::new();
    let mut poincare = Vec::with_capacity(n_rec);
    let mut xs = Vec::with_capacity(n_rec * spp);
    let mut trace = Trace::default();
    let trace_from = n_rec - n_trace;
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut in_gap = 0usize;
    // Located crossings of x = +β_b (0) and x = −β_b (1) while recording.
    let mut crossings = [0u64; 2];
    let dt = period / spp as f64;
    // Renormalise the tangent basis often enough that the contracting
    // direction (e^{−2ζc·Δτ} at most) stays far above the tolerance floor:
    // at most e^{−8} between renormalisations.
    let renorm = if settings.lyapunov {
        ((2.0 * p.zeta * p.c * period / 8.0).ceil() as usize).clamp(1, 1 << 20)
    } else {
        1
    };
    for k in 0..n_rec {
        let t_start = tau0 + k as f64 * period;
        let t_end = tau0 + (k + 1) as f64 * period;
        let keep_trace = k >= trace_from;
        for j in 1..=renorm {
            let t_sub = if j == renorm {
                t_end
            } else {
                t_start + period * j as f64 / renorm as f64
            };
            rec.advance_to_with_events(
                t_sub,
                Some(SampleGrid {
                    first: t_start + dt,
                    step: dt,
                }),
                |t, y| {
                    xs.push(y[0]);
                    xmin = xmin.min(y[0]);
                    xmax = xmax.max(y[0]);
                    if y[0].abs() <= p.backlash {
                        in_gap += 1;
                    }
                    if keep_trace {
                        trace.tau.push(t);
                        trace.x.push(y[0]);
                        trace.v.push(y[1]);
                    }
                },
                |_, k, _| crossings[k.min(1)] += 1,
                &mut ctl,
            )?;
            if settings.lyapunov {
                let y = *rec.y();
                let phi = [[y[2], y[4]], [y[3], y[5]]];
                let q = lyap.push(phi, period / renorm as f64);
                rec.set_state(t_sub, [y[0], y[1], q[0][0], q[1][0], q[0][1], q[1][1]])?;
            }
        }
        let y = *rec.y();
        check(t_end, &y)?;
        poincare.push([y[0], y[1]]);
        if k % 32 == 31 {
            report(n_tr + k + 1);
        }
    }
    let rs = rec.stats();
    stats.steps += rs.steps;
    stats.rejected_steps += rs.rejected_steps;
    stats.rhs_evaluations += rs.rhs_evaluations;
    stats.events += rs.events;
    let fin = *rec.y();

    let exponents = if settings.lyapunov {
        lyap.exponents()
    } else {
        None
    };
    let mut warnings = Vec::new();
    if settings.lyapunov && exponents.is_none() {
        warnings.push(match lyap.error() {
            Some(e) => format!("Lyapunov exponents not available: {e}"),
            None => "Lyapunov exponents not available".to_string(),
        });
    }
    if transient_extended {
        warnings.push(format!(
            "transient extended from {} to {n_tr} mesh periods (5 decay times 1/(ζc) of the damping)",
            settings.transient_periods
        ));
    }
    if p.zeta == 0.0 {
        warnings.push(
            "ζ = 0: nothing decays, the recorded motion depends on transient_periods and the start"
                .into(),
        );
    }
    let scale_tol = (1e3 * settings.rtol).max(1e-9);
    let evidence = RegimeEvidence {
        period: detect_period(&poincare, settings.max_period, scale_tol),
        converging: converging_period(&poincare, settings.max_period),
        lyapunov: exponents.map(|e| e[0]),
        lyapunov_sum: exponents.map(|e| e[0] + e[1]),
        zero_one_k: zero_one_k_tol(
            &poincare.iter().map(|q| q[0]).collect::<Vec<_>>(),
            scale_tol,
        ),
        impact: impact(xmin, xmax, p.backlash, crossings),
        dead_zone_fraction: in_gap as f64 / xs.len().max(1) as f64,
    };
    let regime = classify(&evidence, lyapunov_threshold(p.zeta, p.c));
    let spectrum = amplitude_spectrum(&xs, spp);
    report(n_tr + n_rec);
    Ok(Simulation {
        params: p,
        regime,
        poincare,
        trace,
        spectrum,
        lyapunov_exponents: exponents,
        x_range: [xmin, xmax],
        stats,
        final_state: [fin[0], fin[1]],
        transient_periods: n_tr,
        warnings,
    })
}

/// Impact class from the sampled range of x and the located crossings: a
/// crossing of −β_b means back-flank contact even when no sample saw it.
fn impact(xmin: f64, xmax: f64, backlash: f64, crossings: [u64; 2]) -> ImpactClass {
    if backlash == 0.0 {
        return impact_class(xmin, xmax, backlash);
    }
    let front = xmax > backlash || crossings[0] > 0;
    let back = xmin < -backlash || crossings[1] > 0;
    let gap = xmin <= backlash && xmax >= -backlash || crossings.iter().any(|&c| c > 0);
    match (front, back) {
        (true, true) => ImpactClass::DoubleSided,
        _ if gap => ImpactClass::SingleSided,
        _ => ImpactClass::None,
    }
}

fn check_settings(s: &SimulationSettings) -> Result<(), SimulationError> {
    let bad = |field, value: String, allowed| {
        Err(SimulationError::Setting {
            field,
            value,
            allowed,
        })
    };
    // The one rtol range (the preset schema's).
    if !crate::preset::RTOL_RANGE.contains(s.rtol) {
        return bad("rtol", s.rtol.to_string(), "[1e-13, 1e-2]");
    }
    if !(s.atol.is_finite() && s.atol > 0.0 && s.atol <= 1e-2) {
        return bad("atol", s.atol.to_string(), "(0, 1e-2]");
    }
    if s.recorded_periods < 1 {
        return bad("recorded_periods", s.recorded_periods.to_string(), ">= 1");
    }
    if s.samples_per_period < 4 {
        return bad(
            "samples_per_period",
            s.samples_per_period.to_string(),
            ">= 4",
        );
    }
    if let Some(y) = s.initial
        && !(y[0].is_finite() && y[1].is_finite())
    {
        return bad("initial", format!("{y:?}"), "finite numbers");
    }
    Ok(())
}
