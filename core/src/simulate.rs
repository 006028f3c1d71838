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
//! - Early stop ([`SimulationSettings::early_stop`], on by default;
//!   docs/model.md §10): after 100 recorded periods (then 200, 400, …) the
//!   Poincaré points are checked for a period `p` (repeating, or still
//!   converging); shooting ([`crate::orbit`]) then solves `P^p(y) = y` from
//!   the last point (residual ≤ 1e-10), and if the orbit is stable, of minimal
//!   period `p` and the record sits on it (or approaches it), recording stops
//!   there, and the reported exponents are the orbit's exact Floquet
//!   exponents `ln|μ|/(pT)` ([`Simulation::orbit`] has the multipliers).
//!   Otherwise the record stops as settled chaos when it has no period, λ1 is
//!   above 4δ over each quarter of it and the 0–1 test K ≥ 0.9. The transient
//!   ends early at a chunk end on a confirmed stable period-`p` orbit, and the
//!   record after it is integrated without the tangent matrix. Quasi-periodic,
//!   unsettled and marginally chaotic points keep the full record.
//!
//! Stages: `Plan` (lengths, tolerances, bound) → `run_transient` →
//! `record` (period by period, with the checkpoints) → `finish` (evidence,
//! label, warnings).

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use crate::analysis::period::CONVERGING_RATIO;
use crate::analysis::{
    ImpactClass, LyapunovAccumulator, Regime, RegimeEvidence, Spectrum, amplitude_spectrum,
    classify, converging_period, detect_period, impact_class, lyapunov_threshold, zero_one_k_tol,
};
use crate::dimensionless::{DimensionlessParams, ParamError};
use crate::equation::{GearOde, GearTangentOde};
use crate::orbit::shooting::{PeriodicOrbit, ShootingOptions, find_orbit};
use crate::range::Range;
use crate::solver::{
    Dopri5, OdeSystem, SampleGrid, SolverError, SolverOptions, SolverStats, StepControl,
};

/// The allowed relative tolerance of the solver (the one range: the preset's
/// `solver.rtol` key has it too).
pub const RTOL_RANGE: Range = Range::closed(1e-13, 1e-2);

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
    /// Stop the transient and the recording early: on a stable period-`p`
    /// orbit confirmed by shooting (residual ≤ 1e-10; the Lyapunov exponents
    /// are then the orbit's Floquet exponents), or on settled chaos (see the
    /// module docs).
    pub early_stop: bool,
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
            early_stop: true,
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
    /// decay times 1/(ζc) when that is longer; fewer when the early stop found
    /// the state on a stable periodic orbit before).
    pub transient_periods: usize,
    /// Things the user should know about this run.
    pub warnings: Vec<String>,
    /// The periodic orbit confirmed by shooting when the recording stopped
    /// early (its Floquet multipliers and exponents), else `None`.
    pub orbit: Option<PeriodicOrbit>,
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

/// Cancellation flag, progress callback and stiffness cache of long runs.
#[derive(Default)]
pub struct Control<'a> {
    /// Set to true to stop as soon as possible.
    pub cancel: Option<&'a AtomicBool>,
    /// Called with the fraction done, in [0, 1].
    pub progress: Option<&'a (dyn Fn(f64) + Sync)>,
    /// Mesh stiffnesses to reuse across the models a run builds (a sweep's
    /// values, a map's rows); a sweep without one keeps its own.
    pub stiffness: Option<&'a crate::physical::StiffnessCache>,
}

/// Run one simulation: plan, transient, recording (stopped early on a
/// confirmed periodic orbit), then the evidence and the regime label.
pub fn simulate(
    params: &DimensionlessParams,
    settings: &SimulationSettings,
    control: &Control,
) -> Result<Simulation, SimulationError> {
    params.validate()?;
    check_settings(settings)?;
    let plan = Plan::new(params, settings);
    let (start, transient_stats, transient_run) = run_transient(&plan, control)?;
    let rec = record(&plan, start, transient_run, control)?;
    plan.report(control, plan.n_tr + plan.n_rec);
    Ok(finish(&plan, rec, transient_stats))
}

/// What one simulation integrates: lengths, tolerances, bounds.
struct Plan<'a> {
    p: DimensionlessParams,
    settings: &'a SimulationSettings,
    period: f64,
    /// Transient periods (the setting, or five decay times).
    n_tr: usize,
    n_rec: usize,
    n_trace: usize,
    options: SolverOptions,
    /// |x| beyond which the response counts as unbounded.
    bound: f64,
}

impl<'a> Plan<'a> {
    fn new(params: &DimensionlessParams, settings: &'a SimulationSettings) -> Self {
        let p = *params;
        let period = p.period();
        // At least five decay times 1/(ζc) of transient (docs/model.md §8.1), capped.
        let decay_periods = if p.zeta > 0.0 {
            (5.0 / (p.zeta * p.c * period))
                .ceil()
                .min(MAX_TRANSIENT as f64) as usize
        } else {
            0
        };
        let n_rec = settings.recorded_periods;
        Plan {
            p,
            settings,
            period,
            n_tr: settings.transient_periods.max(decay_periods),
            n_rec,
            n_trace: settings.trace_periods.min(n_rec),
            options: SolverOptions {
                rtol: settings.rtol,
                atol: settings.atol,
                ..SolverOptions::default()
            },
            // Far beyond any bounded response of this forcing: the static load,
            // the clearance and the excitation amplitude, times 1e8.
            bound: 1e8 * (1.0 + p.backlash + p.fn_.abs() / p.c + p.fe * p.omega * p.omega.max(1.0)),
        }
    }

    fn check(&self, tau: f64, y: &[f64]) -> Result<(), SimulationError> {
        if y[0].abs() > self.bound || y[1].abs() > self.bound * self.p.omega.max(1.0) {
            Err(SimulationError::Unbounded {
                tau,
                x: y[0].abs(),
                bound: self.bound,
            })
        } else {
            Ok(())
        }
    }

    fn report(&self, control: &Control, k: usize) {
        if let Some(f) = control.progress {
            f(k as f64 / (self.n_tr + self.n_rec) as f64);
        }
    }
}

/// Transient: the plain 2-state system from the start state; returns the
/// state at its end, the solver counters and the mesh periods run. With the
/// early stop, the stroboscopic points of the transient (dense output at
/// `τ = k·T`) are kept, and the transient ends at a chunk end where they
/// repeat with a period `p` and shooting confirms a stable period-`p` orbit
/// through the chunk-end state (the rest of the transient would only approach
/// it further). The samples do not change the steps taken.
fn run_transient(
    plan: &Plan,
    control: &Control,
) -> Result<([f64; 2], SolverStats, usize), SimulationError> {
    let p = plan.p;
    let y0 = plan
        .settings
        .initial
        .unwrap_or([p.backlash + p.fn_ / p.c, 0.0]);
    let mut solver = Dopri5::new(GearOde { p }, 0.0, y0, plan.options)?;
    let mut ctl = StepControl {
        cancel: control.cancel,
        progress: None,
    };
    let early = plan.settings.early_stop;
    let grid = early.then_some(SampleGrid {
        first: plan.period,
        step: plan.period,
    });
    let keep = STROBE_WINDOWS[STROBE_WINDOWS.len() - 1];
    let mut strobe: std::collections::VecDeque<[f64; 2]> =
        std::collections::VecDeque::with_capacity(keep + 1);
    let chunk = (plan.n_tr / 20).max(1);
    let mut k = 0;
    while k < plan.n_tr {
        let next = (k + chunk).min(plan.n_tr);
        solver.advance_to(
            next as f64 * plan.period,
            grid,
            |_, y| {
                if strobe.len() == keep {
                    strobe.pop_front();
                }
                strobe.push_back([y[0], y[1]]);
            },
            &mut ctl,
        )?;
        k = next;
        plan.check(solver.t(), solver.y())?;
        plan.report(control, k);
        if early
            && k < plan.n_tr
            && on_periodic_orbit(plan, strobe.make_contiguous(), *solver.y(), control)
        {
            break;
        }
    }
    Ok((*solver.y(), solver.stats(), k))
}

/// Windows of transient stroboscopic points (the most recent ones) tried for
/// a period, shortest first: a window of `w` points can show `p ≤ w/4`.
const STROBE_WINDOWS: [usize; 4] = [16, 32, 64, 128];

/// The latest transient stroboscopic points `strobe` repeat with a period `p`
/// (over the shortest window that shows one) and `y`, the state at the chunk
/// end, lies on a stable orbit of minimal period `p` confirmed by a short
/// Newton solve.
fn on_periodic_orbit(plan: &Plan, strobe: &[[f64; 2]], y: [f64; 2], control: &Control) -> bool {
    let tol = (1e3 * plan.settings.rtol).max(1e-9);
    let max_p = plan
        .settings
        .max_period
        .min(crate::orbit::shooting::MAX_PERIOD);
    let Some(period) = STROBE_WINDOWS
        .iter()
        .take_while(|&&w| w <= strobe.len())
        .find_map(|&w| detect_period(&strobe[strobe.len() - w..], max_p.min(w / 4), tol))
    else {
        return false;
    };
    let opts = ShootingOptions {
        max_iterations: 6,
        ..ShootingOptions::default()
    };
    let scale = y[0].abs().max(y[1].abs()).max(1.0);
    find_orbit(&plan.p, y, period, &opts, control.cancel).is_ok_and(|o| {
        o.floquet.stable
            && (o.y[0] - y[0]).abs().max((o.y[1] - y[1]).abs()) <= tol * scale
            && o.minimal_period(1e-8) == period
    })
}

/// Everything the recording collects.
struct Recording {
    poincare: Vec<[f64; 2]>,
    xs: Vec<f64>,
    trace: Trace,
    /// Index in `trace` where each recorded period starts.
    trace_starts: Vec<usize>,
    xmin: f64,
    xmax: f64,
    in_gap: usize,
    /// Located crossings of x = +β_b (0) and x = −β_b (1).
    crossings: [u64; 2],
    lyap: LyapunovAccumulator,
    /// λ1 · τ accumulated up to the end of each recorded period (with the
    /// Lyapunov exponents), for the chaos test of the early stop.
    growth: Vec<f64>,
    stats: SolverStats,
    final_state: [f64; 2],
    orbit: Option<PeriodicOrbit>,
    /// Transient periods actually run.
    transient_periods: usize,
}

/// Recording: with the tangent matrix when Lyapunov exponents are wanted,
/// stopped at a checkpoint once a periodic orbit is confirmed or the chaos is
/// settled. When the transient already ended on a confirmed stable orbit,
/// the record is first taken without the tangent matrix (the exponents will
/// be the orbit's Floquet exponents); should its first checkpoint not confirm
/// the orbit, it is taken again from the same start with the tangent matrix.
fn record(
    plan: &Plan,
    start: [f64; 2],
    transient_run: usize,
    control: &Control,
) -> Result<Recording, SimulationError> {
    let (p, period) = (plan.p, plan.period);
    let tau0 = transient_run as f64 * period;
    let first = FIRST_CHECKPOINT.max(plan.n_trace);
    if plan.settings.early_stop && transient_run < plan.n_tr && first < plan.n_rec {
        let plain = Dopri5::new(GearOde { p }, tau0, start, plan.options)?;
        let r0 = new_recording(plan, start, transient_run);
        let r = record_with(plan, plain, r0, false, control)?;
        if r.orbit.is_some() {
            return Ok(r);
        }
    }
    let solver = Dopri5::new(
        GearTangentOde { p },
        tau0,
        GearTangentOde::initial(start[0], start[1]),
        plan.options,
    )?;
    let r = new_recording(plan, start, transient_run);
    record_with(plan, solver, r, plan.settings.lyapunov, control)
}

/// An empty recording starting from `start` after `transient_run` periods.
fn new_recording(plan: &Plan, start: [f64; 2], transient_run: usize) -> Recording {
    let n_rec = plan.n_rec;
    Recording {
        poincare: Vec::with_capacity(n_rec),
        xs: Vec::with_capacity(n_rec * plan.settings.samples_per_period),
        trace: Trace::default(),
        trace_starts: Vec::with_capacity(n_rec),
        xmin: f64::INFINITY,
        xmax: f64::NEG_INFINITY,
        in_gap: 0,
        crossings: [0; 2],
        lyap: LyapunovAccumulator::new(),
        growth: Vec::with_capacity(n_rec),
        stats: SolverStats::default(),
        final_state: start,
        orbit: None,
        transient_periods: transient_run,
    }
}

/// The recording loop on `solver` (`tangent`: it carries the tangent matrix
/// and the Lyapunov exponents are accumulated; without it the loop ends at
/// the first checkpoint that does not confirm an orbit).
fn record_with<S: OdeSystem<N>, const N: usize>(
    plan: &Plan,
    mut solver: Dopri5<S, N>,
    mut r: Recording,
    tangent: bool,
    control: &Control,
) -> Result<Recording, SimulationError> {
    let (period, n_rec) = (plan.period, plan.n_rec);
    let tau0 = r.transient_periods as f64 * period;
    let mut ctl = StepControl {
        cancel: control.cancel,
        progress: None,
    };
    let mut checkpoint = FIRST_CHECKPOINT.max(plan.n_trace);
    for k in 0..n_rec {
        record_period(plan, &mut solver, &mut r, (tau0, k, tangent), &mut ctl)?;
        if k % 32 == 31 {
            plan.report(control, plan.n_tr + k + 1);
        }
        if plan.settings.early_stop && k + 1 == checkpoint && checkpoint < n_rec {
            checkpoint *= 2;
            if let Some(orbit) = confirm_orbit(plan, &r.poincare, control) {
                r.orbit = Some(orbit);
                break;
            }
            if !tangent || chaos_settled(plan, &r) {
                break;
            }
        }
    }
    r.stats = solver.stats();
    let fin = solver.y();
    r.final_state = [fin[0], fin[1]];
    // The trace holds the last `n_trace` recorded periods.
    let from = r.trace_starts[r.trace_starts.len().saturating_sub(plan.n_trace)];
    for v in [&mut r.trace.tau, &mut r.trace.x, &mut r.trace.v] {
        v.drain(..from);
    }
    Ok(r)
}

/// Recorded periods before the first check for a periodic orbit (doubling
/// after): enough Poincaré points for the 0–1 test to stay defined.
const FIRST_CHECKPOINT: usize = crate::analysis::zero_one::MIN_LEN;

/// Recorded period `k` (from `tau0 + k·T` to `tau0 + (k+1)·T`).
fn record_period<S: OdeSystem<N>, const N: usize>(
    plan: &Plan,
    rec: &mut Dopri5<S, N>,
    r: &mut Recording,
    (tau0, k, tangent): (f64, usize, bool),
    ctl: &mut StepControl,
) -> Result<(), SimulationError> {
    let (p, period) = (plan.p, plan.period);
    let spp = plan.settings.samples_per_period;
    let dt = period / spp as f64;
    // Renormalise the tangent basis often enough that the contracting
    // direction (e^{−2ζc·Δτ} at most) stays far above the tolerance floor:
    // at most e^{−8} between renormalisations.
    let renorm = if tangent {
        ((2.0 * p.zeta * p.c * period / 8.0).ceil() as usize).clamp(1, 1 << 20)
    } else {
        1
    };
    let t_start = tau0 + k as f64 * period;
    let t_end = tau0 + (k + 1) as f64 * period;
    r.trace_starts.push(r.trace.tau.len());
    for j in 1..=renorm {
        let t_sub = if j == renorm {
            t_end
        } else {
            t_start + period * j as f64 / renorm as f64
        };
        let crossings = &mut r.crossings;
        let (xs, trace) = (&mut r.xs, &mut r.trace);
        let (xmin, xmax, in_gap) = (&mut r.xmin, &mut r.xmax, &mut r.in_gap);
        rec.advance_to_with_events(
            t_sub,
            Some(SampleGrid {
                first: t_start + dt,
                step: dt,
            }),
            |t, y| {
                xs.push(y[0]);
                *xmin = xmin.min(y[0]);
                *xmax = xmax.max(y[0]);
                if y[0].abs() <= p.backlash {
                    *in_gap += 1;
                }
                trace.tau.push(t);
                trace.x.push(y[0]);
                trace.v.push(y[1]);
            },
            |_, k, _| crossings[k.min(1)] += 1,
            ctl,
        )?;
        if tangent {
            let mut y = *rec.y();
            let phi = [[y[2], y[4]], [y[3], y[5]]];
            let q = r.lyap.push(phi, period / renorm as f64);
            (y[2], y[3], y[4], y[5]) = (q[0][0], q[1][0], q[0][1], q[1][1]);
            rec.set_state(t_sub, y)?;
        }
    }
    let y = *rec.y();
    plan.check(t_end, &y)?;
    r.poincare.push([y[0], y[1]]);
    if tangent {
        let g = r
            .lyap
            .exponents()
            .map_or(f64::NAN, |e| e[0] * r.lyap.total_time());
        r.growth.push(g);
    }
    Ok(())
}

/// Batches the record is cut into for the chaos test of the early stop.
const CHAOS_BATCHES: usize = 4;
/// λ1 of every batch must exceed this multiple of the threshold δ.
const CHAOS_LAMBDA_MARGIN: f64 = 4.0;
/// The 0–1 test K of the record must reach this (the label needs > 0.5).
const CHAOS_K_MARGIN: f64 = 0.9;

/// The record so far is settled chaos: no period (neither repeating nor
/// converging), λ1 above [`CHAOS_LAMBDA_MARGIN`]·δ over each of
/// [`CHAOS_BATCHES`] consecutive batches of the record (its running estimate
/// and its spread both clearly above the threshold), and the 0–1 test
/// K ≥ [`CHAOS_K_MARGIN`]. The label of the shorter record is then
/// "chaotic" with margin on every criterion.
fn chaos_settled(plan: &Plan, r: &Recording) -> bool {
    let settings = plan.settings;
    let n = r.growth.len();
    if !settings.lyapunov || n < CHAOS_BATCHES || n != r.poincare.len() {
        return false;
    }
    let tol = (1e3 * settings.rtol).max(1e-9);
    let delta = lyapunov_threshold(plan.p.zeta, plan.p.c);
    let batch = n / CHAOS_BATCHES;
    let span = batch as f64 * plan.period;
    let settled = (0..CHAOS_BATCHES).all(|b| {
        let start = if b == 0 { 0.0 } else { r.growth[b * batch - 1] };
        let lam = (r.growth[(b + 1) * batch - 1] - start) / span;
        lam > CHAOS_LAMBDA_MARGIN * delta
    });
    settled
        && detect_period(&r.poincare, settings.max_period, tol).is_none()
        && converging_period(&r.poincare, settings.max_period).is_none()
        && zero_one_k_tol(&r.poincare.iter().map(|q| q[0]).collect::<Vec<_>>(), tol)
            .is_some_and(|k| k >= CHAOS_K_MARGIN)
}

/// A stable period-`p` orbit through the last Poincaré point, when the points
/// so far repeat with period `p` and shooting converges there.
fn confirm_orbit(plan: &Plan, poincare: &[[f64; 2]], control: &Control) -> Option<PeriodicOrbit> {
    let tol = (1e3 * plan.settings.rtol).max(1e-9);
    let max_p = plan.settings.max_period;
    let (period, converging) = match detect_period(poincare, max_p, tol) {
        Some(p) => (p, false),
        None => (converging_period(poincare, max_p)?.0, true),
    };
    let last = *poincare.last()?;
    let orbit = find_orbit(
        &plan.p,
        last,
        period,
        &ShootingOptions::default(),
        control.cancel,
    )
    .ok()?;
    // The orbit must be the one the record sits on, stable, and of that period.
    let scale = crate::analysis::period::point_scale(poincare).max(1e-12);
    let dist = |q: [f64; 2]| (orbit.y[0] - q[0]).abs().max((orbit.y[1] - q[1]).abs());
    let d = dist(last);
    // On it to the period tolerance; or, for a record still converging to a
    // period, approaching it: the last point CONVERGING_RATIO times closer
    // than the first recorded point of the same phase.
    let on_it = if converging {
        let first = poincare[(poincare.len() - 1) % period];
        d <= CONVERGING_RATIO * dist(first)
    } else {
        d <= tol * scale.max(1.0)
    };
    (orbit.floquet.stable && on_it && orbit.minimal_period(1e-8) == period).then_some(orbit)
}

/// Evidence, regime label, warnings and the result.
fn finish(plan: &Plan, rec: Recording, transient: SolverStats) -> Simulation {
    let (p, settings) = (plan.p, plan.settings);
    let mut stats = transient;
    stats.steps += rec.stats.steps;
    stats.rejected_steps += rec.stats.rejected_steps;
    stats.rhs_evaluations += rec.stats.rhs_evaluations;
    stats.events += rec.stats.events;
    let exponents = match (&rec.orbit, settings.lyapunov) {
        (Some(o), true) => Some(o.floquet.exponents),
        (None, true) => rec.lyap.exponents(),
        (_, false) => None,
    };
    let warnings = run_warnings(plan, &rec, exponents.is_some());
    let scale_tol = (1e3 * settings.rtol).max(1e-9);
    let poincare = rec.poincare;
    let evidence = RegimeEvidence {
        period: detect_period(&poincare, settings.max_period, scale_tol),
        converging: converging_period(&poincare, settings.max_period),
        lyapunov: exponents.map(|e| e[0]),
        lyapunov_sum: exponents.map(|e| e[0] + e[1]),
        zero_one_k: zero_one_k_tol(
            &poincare.iter().map(|q| q[0]).collect::<Vec<_>>(),
            scale_tol,
        ),
        impact: impact(rec.xmin, rec.xmax, p.backlash, rec.crossings),
        dead_zone_fraction: rec.in_gap as f64 / rec.xs.len().max(1) as f64,
    };
    Simulation {
        params: p,
        regime: classify(&evidence, lyapunov_threshold(p.zeta, p.c)),
        poincare,
        trace: rec.trace,
        spectrum: amplitude_spectrum(&rec.xs, settings.samples_per_period),
        lyapunov_exponents: exponents,
        x_range: [rec.xmin, rec.xmax],
        stats,
        final_state: rec.final_state,
        transient_periods: rec.transient_periods,
        warnings,
        orbit: rec.orbit,
    }
}

fn run_warnings(plan: &Plan, rec: &Recording, have_exponents: bool) -> Vec<String> {
    let settings = plan.settings;
    let mut warnings = Vec::new();
    if settings.lyapunov && !have_exponents {
        warnings.push(match rec.lyap.error() {
            Some(e) => format!("Lyapunov exponents not available: {e}"),
            None => "Lyapunov exponents not available".to_string(),
        });
    }
    if rec.transient_periods > settings.transient_periods {
        warnings.push(format!(
            "transient extended from {} to {} mesh periods (5 decay times 1/(ζc) of the damping)",
            settings.transient_periods, rec.transient_periods
        ));
    }
    if plan.p.zeta == 0.0 {
        warnings.push(
            "ζ = 0: nothing decays, the recorded motion depends on transient_periods and the start"
                .into(),
        );
    }
    warnings
}

/// Impact class from the sampled range of x and the located crossings: a
/// crossing of −β_b means back-flank contact even when no sample saw it.
pub(crate) fn impact(xmin: f64, xmax: f64, backlash: f64, crossings: [u64; 2]) -> ImpactClass {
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
    if !RTOL_RANGE.contains(s.rtol) {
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
