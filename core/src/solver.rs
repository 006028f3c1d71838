//! Dormand–Prince 5(4) ODE solver with dense output, stop times and event location.
//!
//! This is the integrator behind every trajectory gearscope computes (docs/model.md §7).
//! It is our own because no Rust ODE crate locates events.
//!
//! # Conventions
//!
//! * **Method.** The Dormand–Prince 5(4) pair with FSAL (6 new right-hand side
//!   evaluations per step), the solution is propagated with the 5th-order
//!   weights (local extrapolation), exactly as Hairer's `DOPRI5`.
//! * **Tolerances and error norm.** A step is accepted when
//!   `err = sqrt( (1/N) Σ_i ( e_i / (atol + rtol·max(|y0_i|, |y1_i|)) )² ) ≤ 1`,
//!   where `e_i` is the difference of the embedded 4th- and 5th-order solutions,
//!   `y0` the state at the step start and `y1` at its end. Every component of the
//!   state enters the norm (for the tangent system this includes the fundamental
//!   matrix, see [`crate::equation`]). `rtol`/`atol` bound the *local* error per step;
//!   the global error is typically a small multiple of them.
//! * **Step control.** Hairer's PI controller: safety 0.9, step ratio in
//!   `[0.2, 10]` (at most 1 right after a rejection), `β = 0.04`,
//!   `expo1 = 0.2 − 0.75 β`. Hairer's initial step guess when
//!   [`SolverOptions::h_init`] is `None`.
//! * **Step ends.** A *step end* is a point where the solver holds a 5th-order
//!   state (not an interpolated one, except at an event, see below). The target
//!   `t_end` of [`Dopri5::advance_to`] is always a step end, hit exactly
//!   (`t() == t_end` bitwise afterwards): steps are clamped to it, never
//!   interpolated. Use it for stroboscopic (Poincaré) instants. Sample times in
//!   between are served from Shampine's continuous extension (Hairer's
//!   `CONTD5`, 4th order inside the step, exact at the step ends).
//! * **Events.** A system may expose up to [`MAX_EVENTS`] switching functions
//!   `g_k(t, y)` (kinks of the vector field). After each trial step the solver
//!   checks for a sign change of every `g_k` between the step start and end. A
//!   value exactly 0 at the step start means "just crossed" and is not a new
//!   event. A crossing is located on the dense output (Illinois method, to
//!   about `1e-13` relative in `t`) and made a step end: the step is *retaken*
//!   with `h = t_event − t`, so no accepted step has a kink inside it and the
//!   method keeps its full order (measured: fixed-step order 4.9 with retakes,
//!   1.4 when the kinked step is simply cut at the root with its own dense
//!   output, ~4 when stepping across). The dense value at the root is used,
//!   with the derivative recomputed there (one extra evaluation), only where
//!   it is accurate: when the retaken step passed the error test but still
//!   straddles the crossing by a little, or when the root lies so near the
//!   step start that the end-point error is damped away (`θ²·err ≤ 1e-3`, the
//!   dense output's dependence on the step end is O(θ²)). A root within
//!   rounding of the step start means the start already is on the new side.
//!   After an event the step size proposed before it is tried again. Every
//!   located crossing is counted once and reported to the `on_event` callback
//!   of [`Dopri5::advance_to_with_events`].
//! * **Modes.** Every stage of a step is evaluated with
//!   [`OdeSystem::rhs_in_mode`] and the *mode* of the step start (the side of
//!   each switching surface it starts on; right after a crossing, the side
//!   being entered). A system whose field *jumps* across a surface (the
//!   tangent system: `Φ′ = J Φ` with J discontinuous) freezes that part per
//!   step, so it is smooth inside every step, including trial steps that
//!   cross and steps that end on the surface within rounding (state-based
//!   switching there made the error estimate O(h·jump): ~6 retakes and ~19
//!   rejected trials per event on the default preset). Such systems set
//!   [`OdeSystem::MODE_LOCKED`]; the solver then recomputes the step-start
//!   derivative in the new mode after every crossing (one evaluation) and
//!   retries a trial that turns out to start on the new side.
//! * **Statistics** ([`SolverStats`]): `steps` accepted steps, `rejected_steps`
//!   discarded trial steps (failed error test, non-finite trial, or retaken
//!   because an event lay inside), `rhs_evaluations` calls of
//!   [`OdeSystem::rhs`] (including initial-step guesses and FSAL refreshes),
//!   `events` located crossings. They accumulate over the solver's lifetime.
//! * **Failure.** The solver never returns NaN: on trouble it stops with a
//!   [`SolverError`] and keeps the last good state.
//!
//! The hot path allocates nothing: states are fixed-size arrays `[f64; N]`
//! and the system is a generic parameter (no `dyn`).

// Stage loops index several arrays by component: ranges are the clear form.
#![allow(clippy::needless_range_loop)]

use std::sync::atomic::{AtomicBool, Ordering};

use serde::Serialize;

/// Maximum number of switching functions a system can expose.
pub const MAX_EVENTS: usize = 4;

/// An ODE `y′ = f(t, y)` with a fixed-size state of `N` components.
pub trait OdeSystem<const N: usize> {
    /// Evaluate the right-hand side `dydt = f(t, y)`.
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);

    /// Number of switching functions (≤ [`MAX_EVENTS`]); 0 disables events.
    fn event_count(&self) -> usize {
        0
    }

    /// Evaluate the switching functions `g[0..event_count()]` at `(t, y)`.
    fn events(&self, _t: f64, _y: &[f64; N], _g: &mut [f64; MAX_EVENTS]) {}

    /// `true` when [`Self::rhs_in_mode`] freezes a part of the field that is
    /// discontinuous across a switching surface (the solver then recomputes
    /// the step-start derivative in the new mode after each crossing).
    const MODE_LOCKED: bool = false;

    /// The right-hand side with the discrete mode frozen for the current step:
    /// `mode[k]` is the sign of `g_k` on the side the step starts on (the side
    /// being entered right after a crossing), 0 when unknown (then decide from
    /// `y`). The solver evaluates every stage of a step with the mode of its
    /// start, so a field that *jumps* across `g_k = 0` (not just kinks) is
    /// smooth inside each step. Default: [`Self::rhs`].
    #[inline]
    fn rhs_in_mode(&self, t: f64, y: &[f64; N], _mode: &[f64; MAX_EVENTS], dydt: &mut [f64; N]) {
        self.rhs(t, y, dydt);
    }

    /// Work shared by the stages of one step from `t0` (for the gear
    /// equation: `sin ωt0, cos ωt0`), passed to [`Self::rhs_stage`]. Default: none.
    #[inline]
    fn step_anchor(&self, _t0: f64) -> [f64; 2] {
        [0.0; 2]
    }

    /// The right-hand side at the stage time `t = t0 + dt` of a step from
    /// `t0` with that step's [`Self::step_anchor`], in `mode` (`t` as the
    /// solver computes it, `dt` the stage's offset). Default:
    /// [`Self::rhs_in_mode`] at `t`.
    #[inline]
    fn rhs_stage(&self, _anchor: &[f64; 2], _dt: f64, t: f64, st: Stage<N>) {
        self.rhs_in_mode(t, st.y, st.mode, st.dydt);
    }
}

/// State, mode and output of one stage evaluation ([`OdeSystem::rhs_stage`]).
pub struct Stage<'a, const N: usize> {
    /// The stage state.
    pub y: &'a [f64; N],
    /// The mode of the step (see [`OdeSystem::rhs_in_mode`]).
    pub mode: &'a [f64; MAX_EVENTS],
    /// The derivative, written.
    pub dydt: &'a mut [f64; N],
}

/// Solver settings. See the module docs for the meaning of the tolerances.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolverOptions {
    /// Relative tolerance, in `[1e-14, 1]`.
    pub rtol: f64,
    /// Absolute tolerance, in `[0, 1e10]` (finite).
    pub atol: f64,
    /// First trial step; `None` uses Hairer's initial step guess.
    pub h_init: Option<f64>,
    /// Largest step, `> 0` (may be `f64::INFINITY`).
    pub h_max: f64,
    /// Most trial steps (accepted + rejected) in one [`Dopri5::advance_to`] call, `≥ 1`.
    pub max_steps: u64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_init: None,
            h_max: f64::INFINITY,
            max_steps: 100_000_000,
        }
    }
}

impl SolverOptions {
    /// Check every field; the error names the field, its value and the allowed range.
    pub fn validate(&self) -> Result<(), SolverError> {
        let bad = |field, value, range| {
            Err(SolverError::InvalidOption {
                field,
                value,
                range,
            })
        };
        if !(self.rtol >= 1e-14 && self.rtol <= 1.0) {
            return bad("rtol", self.rtol, "[1e-14, 1]");
        }
        if !(self.atol >= 0.0 && self.atol <= 1e10) {
            return bad("atol", self.atol, "[0, 1e10]");
        }
        if let Some(h) = self.h_init {
            if !(h > 0.0 && h.is_finite()) {
                return bad("h_init", h, "(0, inf) or None");
            }
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad("h_max", self.h_max, "(0, inf]");
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0, "[1, 2^64)");
        }
        Ok(())
    }
}

/// Work counters, accumulated over the solver's lifetime (see module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Discarded trial steps (error test, non-finite trial, event retake).
    pub rejected_steps: u64,
    /// Calls of [`OdeSystem::rhs`].
    pub rhs_evaluations: u64,
    /// Located switching-function crossings.
    pub events: u64,
}

/// Why the solver stopped. The state is left at the last accepted step end.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// The step size fell below the resolution of `t` (singularity or stiffness).
    #[error("step size underflow at t = {t} (h = {h})")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// Step size that was too small.
        h: f64,
    },
    /// `max_steps` trial steps were taken in one call.
    #[error("step limit reached at t = {t} after {steps} steps")]
    StepLimit {
        /// Time reached.
        t: f64,
        /// Trial steps taken in the call.
        steps: u64,
    },
    /// The right-hand side produced a non-finite value that step reduction did not cure.
    #[error("non-finite state or derivative at t = {t}")]
    NonFinite {
        /// Time reached.
        t: f64,
    },
    /// The cancel flag was raised.
    #[error("cancelled at t = {t}")]
    Cancelled {
        /// Time reached.
        t: f64,
    },
    /// An option or argument is outside its allowed range.
    #[error("solver option {field} = {value} is outside the allowed range {range}")]
    InvalidOption {
        /// Field name.
        field: &'static str,
        /// Offending value.
        value: f64,
        /// Allowed range, human readable.
        range: &'static str,
    },
}

/// Uniform sample times `first + j·step` (`j = 0, 1, …`); those in `(t, t_end]` are reported.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampleGrid {
    /// First sample time of the grid.
    pub first: f64,
    /// Spacing, `> 0`.
    pub step: f64,
}

/// Cancellation and progress reporting for [`Dopri5::advance_to`].
#[derive(Default)]
pub struct StepControl<'a> {
    /// Checked (Relaxed) before every trial step; `true` stops with [`SolverError::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
    /// Called with the current `t` every [`PROGRESS_EVERY`] accepted steps.
    pub progress: Option<&'a mut dyn FnMut(f64)>,
}

/// Accepted steps between two progress calls.
pub const PROGRESS_EVERY: u64 = 256;

/// How a located crossing is turned into a step end (exposed for measurement).
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventRestart {
    /// Retake the step up to the crossing (default; keeps order 5).
    Retake,
    /// Accept any step that passes the error test and cut it at the crossing
    /// with the dense output; steps that fail are rejected as usual.
    Dense,
}

// Dormand–Prince 5(4) tableau.
const C2: f64 = 0.2;
const C3: f64 = 0.3;
const C4: f64 = 0.8;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 0.2;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Shampine's continuous extension (Hairer's CONTD5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Controller constants (Hairer's DOPRI5 defaults).
const SAFE: f64 = 0.9;
const FACC1: f64 = 1.0 / 0.2; // 1/facmin
const FACC2: f64 = 1.0 / 10.0; // 1/facmax
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
/// `ln 1e-4`: the floor of `facold`.
const LN_FACOLD_MIN: f64 = -9.210_340_371_976_184;
/// `β · ln facold` of a fresh controller (`facold = 1e-4`).
const FACOLD0_BETA: f64 = BETA * LN_FACOLD_MIN;

/// Loop state of one [`Dopri5::advance_to_with_events`] call.
struct StepLoop {
    /// Trial steps taken in this call.
    n_trials: u64,
    /// Consecutive trials with a non-finite end.
    n_nonfinite: u32,
    /// Size imposed on the next trial (a retake up to an event, or a retry).
    forced: Option<f64>,
    /// The current trial was aimed at a located crossing.
    targeted: bool,
    /// The controller's proposal before any shortening.
    h_wanted: f64,
}

impl StepLoop {
    /// Set up the next trial after a trial of size `h` that is not accepted as
    /// it stands: a retry in the new mode (same size when it was `short`, i.e.
    /// forced below the controller's proposal), or a retake up to the crossing.
    fn redo(&mut self, end: StepEnd, h: f64, short: bool) {
        match end {
            StepEnd::RetryInNewMode if short => self.forced = Some(h),
            StepEnd::RetakeTo(h_event) => {
                self.forced = Some(h_event);
                self.targeted = true;
            }
            _ => {}
        }
    }
}

/// Where a trial step ends, decided from its switching functions.
enum StepEnd {
    /// A crossing sat at the step start and changed the mode: retry the step.
    RetryInNewMode,
    /// Retake the step with this size, up to the located crossing.
    RetakeTo(f64),
    /// End at `theta` (1 = the full step), with the event `(k, new_sign)` there if any.
    At {
        theta: f64,
        event: Option<(usize, f64)>,
    },
}

/// A bracket `[a, b]` (in theta) of a crossing: `g(a) = fa` on the old side,
/// `g(b) = fb` on the new side (`new_sign`).
struct Bracket {
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    new_sign: f64,
}

/// One trial step: stages, end state, error estimate.
struct Trial<const N: usize> {
    h: f64,
    t1: f64,
    y1: [f64; N],
    k: [[f64; N]; 7],
    err: f64,
}

impl<const N: usize> Trial<N> {
    /// Dense output coefficients (Hairer's `rcont2..5`; `rcont1` is `y0`).
    #[inline]
    fn dense(&self, y0: &[f64; N]) -> [[f64; N]; 4] {
        let h = self.h;
        let k = &self.k;
        let mut r = [[0.0; N]; 4];
        for i in 0..N {
            let ydiff = self.y1[i] - y0[i];
            let bspl = h * k[0][i] - ydiff;
            r[0][i] = ydiff;
            r[1][i] = bspl;
            r[2][i] = ydiff - h * k[6][i] - bspl;
            r[3][i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
        r
    }
}

/// `a` and `b` agree to rounding (a sample time this close to a stop time is that stop time).
#[inline]
fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= 8.0 * f64::EPSILON * a.abs().max(b.abs())
}

#[inline]
fn dense_eval<const N: usize>(y0: &[f64; N], r: &[[f64; N]; 4], theta: f64) -> [f64; N] {
    let th1 = 1.0 - theta;
    let mut y = [0.0; N];
    for i in 0..N {
        y[i] = y0[i] + theta * (r[0][i] + th1 * (r[1][i] + theta * (r[2][i] + th1 * r[3][i])));
    }
    y
}

/// Dormand–Prince 5(4) integrator for a system `S` with `N` state components.
pub struct Dopri5<S, const N: usize> {
    system: S,
    opts: SolverOptions,
    t: f64,
    y: [f64; N],
    /// FSAL: `f(t, y)`.
    f: [f64; N],
    /// Proposed next step size.
    h: f64,
    /// `facold^β` of Hairer's controller (`facold` = the last accepted
    /// error, at least 1e-4), kept as the power: one `ln` and two `exp` per
    /// accepted step instead of two `powf` (docs/model.md §7).
    facold_beta: f64,
    reject: bool,
    stale: bool,
    stats: SolverStats,
    events_enabled: bool,
    restart: EventRestart,
    n_ev: usize,
    /// Switching functions at `(t, y)`.
    g: [f64; MAX_EVENTS],
    /// For `g[k] == 0`: the sign of the side being entered (0 = unknown).
    side: [f64; MAX_EVENTS],
    last_event: Option<(f64, usize)>,
}

impl<S: OdeSystem<N>, const N: usize> Dopri5<S, N> {
    /// A solver at `(t0, y0)`. Fails on invalid options or a non-finite start.
    pub fn new(
        system: S,
        t0: f64,
        y0: [f64; N],
        options: SolverOptions,
    ) -> Result<Self, SolverError> {
        options.validate()?;
        let mut s = Self {
            system,
            opts: options,
            t: t0,
            y: y0,
            f: [0.0; N],
            h: 0.0,
            facold_beta: FACOLD0_BETA.exp(),
            reject: false,
            stale: true,
            stats: SolverStats::default(),
            events_enabled: true,
            restart: EventRestart::Retake,
            n_ev: 0,
            g: [0.0; MAX_EVENTS],
            side: [0.0; MAX_EVENTS],
            last_event: None,
        };
        s.set_state(t0, y0)?;
        Ok(s)
    }

    /// Current time (the last step end).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    /// Work counters.
    pub fn stats(&self) -> SolverStats {
        self.stats
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Mutable access to the system (e.g. to change parameters and continue).
    /// The cached derivative and switching functions are refreshed before the next step.
    pub fn system_mut(&mut self) -> &mut S {
        self.stale = true;
        &mut self.system
    }

    /// The options in force.
    pub fn options(&self) -> &SolverOptions {
        &self.opts
    }

    /// Proposed size of the next step.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Time and index of the most recent located crossing.
    pub fn last_event(&self) -> Option<(f64, usize)> {
        self.last_event
    }

    /// Turn event location on or off (on by default; off = plain DOPRI5).
    pub fn set_events_enabled(&mut self, on: bool) {
        self.events_enabled = on;
        self.stale = true;
    }

    #[doc(hidden)]
    pub fn set_event_restart(&mut self, mode: EventRestart) {
        self.restart = mode;
    }

    /// Move to `(t, y)` (e.g. a renormalised tangent state, or a new start):
    /// recomputes the derivative (FSAL) and the switching functions, keeps
    /// the step-size controller's state (call [`Self::reset_step_size`] for a
    /// fresh initial step guess). A non-finite `t` or `y` is refused and the
    /// solver is left unchanged.
    pub fn set_state(&mut self, t: f64, y: [f64; N]) -> Result<(), SolverError> {
        if !t.is_finite() || y.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NonFinite { t });
        }
        let (t_old, y_old) = (self.t, self.y);
        self.t = t;
        self.y = y;
        if let Err(e) = self.refresh() {
            self.t = t_old;
            self.y = y_old;
            self.stale = true;
            return Err(e);
        }
        if self.h.is_nan() || self.h <= 0.0 {
            self.reset_step_size();
        }
        Ok(())
    }

    /// Forget the step-size history: `h_init`, or Hairer's guess at the current point.
    pub fn reset_step_size(&mut self) {
        self.facold_beta = FACOLD0_BETA.exp();
        self.reject = false;
        self.h = match self.opts.h_init {
            Some(h) => h.min(self.opts.h_max),
            None => self.initial_step(),
        };
    }

    /// Recompute FSAL derivative and switching functions at the current point.
    fn refresh(&mut self) -> Result<(), SolverError> {
        self.n_ev = if self.events_enabled {
            self.system.event_count().min(MAX_EVENTS)
        } else {
            0
        };
        self.g = [0.0; MAX_EVENTS];
        self.side = [0.0; MAX_EVENTS];
        if self.n_ev > 0 {
            self.system.events(self.t, &self.y, &mut self.g);
        }
        self.refresh_derivative();
        if self.f.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        self.stale = false;
        Ok(())
    }

    /// Hairer's initial step guess (`HINIT`, order 5).
    fn initial_step(&mut self) -> f64 {
        let (rtol, atol, hmax) = (self.opts.rtol, self.opts.atol, self.opts.h_max);
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..N {
            let sk = atol + rtol * self.y[i].abs();
            dnf += (self.f[i] / sk).powi(2);
            dny += (self.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(hmax);
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = self.y[i] + h * self.f[i];
        }
        let mut f1 = [0.0; N];
        self.system.rhs(self.t + h, &y1, &mut f1);
        self.stats.rhs_evaluations += 1;
        let mut der2 = 0.0;
        for i in 0..N {
            let sk = atol + rtol * self.y[i].abs();
            der2 += ((f1[i] - self.f[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12.is_finite() && der12 > 1e-15 {
            (0.01 / der12).powf(0.2)
        } else {
            (h * 1e-3).max(1e-6)
        };
        let h = (100.0 * h).min(h1).min(hmax);
        if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6f64.min(hmax)
        }
    }

    /// Stages of one step of size `h` ending at `t1`.
    #[inline]
    fn trial(&self, h: f64, t1: f64) -> Trial<N> {
        let (t, y, sys) = (self.t, &self.y, &self.system);
        let mode = self.mode();
        let mode = &mode;
        let an = sys.step_anchor(t);
        macro_rules! st {
            ($y:expr, $k:expr) => {
                Stage {
                    y: &$y,
                    mode,
                    dydt: &mut $k,
                }
            };
        }
        let mut k = [[0.0; N]; 7];
        k[0] = self.f;
        let mut ys = [0.0; N];
        for i in 0..N {
            ys[i] = y[i] + h * A21 * k[0][i];
        }
        sys.rhs_stage(&an, C2 * h, t + C2 * h, st!(ys, k[1]));
        for i in 0..N {
            ys[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
        }
        sys.rhs_stage(&an, C3 * h, t + C3 * h, st!(ys, k[2]));
        for i in 0..N {
            ys[i] = y[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
        }
        sys.rhs_stage(&an, C4 * h, t + C4 * h, st!(ys, k[3]));
        for i in 0..N {
            ys[i] = y[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
        }
        sys.rhs_stage(&an, C5 * h, t + C5 * h, st!(ys, k[4]));
        for i in 0..N {
            ys[i] = y[i]
                + h * (A61 * k[0][i]
                    + A62 * k[1][i]
                    + A63 * k[2][i]
                    + A64 * k[3][i]
                    + A65 * k[4][i]);
        }
        sys.rhs_stage(&an, t1 - t, t1, st!(ys, k[5]));
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = y[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        sys.rhs_stage(&an, t1 - t, t1, st!(y1, k[6]));
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let mut err = 0.0;
        for i in 0..N {
            let e = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
            let sk = atol + rtol * y[i].abs().max(y1[i].abs());
            err += (e / sk) * (e / sk);
        }
        let mut err = (err / N as f64).sqrt();
        if y1.iter().chain(k[6].iter()).any(|v| !v.is_finite()) {
            err = f64::NAN;
        }
        Trial { h, t1, y1, k, err }
    }

    /// The side of every switching surface the current step starts on (0 = unknown).
    #[inline]
    fn mode(&self) -> [f64; MAX_EVENTS] {
        let mut m = [0.0; MAX_EVENTS];
        for k in 0..self.n_ev {
            m[k] = if self.g[k] != 0.0 {
                self.g[k].signum()
            } else {
                self.side[k]
            };
        }
        m
    }

    /// FSAL derivative at the current point in the current mode.
    fn refresh_derivative(&mut self) {
        let mode = self.mode();
        self.system.rhs_in_mode(self.t, &self.y, &mode, &mut self.f);
        self.stats.rhs_evaluations += 1;
    }

    #[inline]
    fn g_at(&self, t: f64, y: &[f64; N]) -> [f64; MAX_EVENTS] {
        let mut g = [0.0; MAX_EVENTS];
        self.system.events(t, y, &mut g);
        g
    }

    /// Earliest crossing inside `trial`, as `(theta_new_side, k, new_sign)`, after
    /// handling crossings that sit at the step start (returned in `at_start`).
    fn find_crossing(
        &self,
        tr: &Trial<N>,
        g1: &[f64; MAX_EVENTS],
        r: &mut Option<[[f64; N]; 4]>,
        at_start: &mut [f64; MAX_EVENTS],
    ) -> Option<(f64, usize, f64)> {
        let mut best: Option<(f64, usize, f64)> = None;
        let tol_theta = (4.0 * f64::EPSILON * self.t.abs().max(tr.t1.abs()) + 1e-13 * tr.h) / tr.h;
        let tiny = 100.0 * tol_theta;
        for k in 0..self.n_ev {
            let Some(br) = self.bracket(tr, g1, k, r) else {
                continue;
            };
            let rr = *r.get_or_insert_with(|| tr.dense(&self.y));
            let root = if br.fb == 0.0 {
                1.0
            } else {
                self.illinois(tr, &rr, k, &br, tol_theta)
            };
            if root <= tiny && self.g[k] != 0.0 {
                at_start[k] = br.new_sign;
                continue;
            }
            if best.is_none_or(|(th, _, _)| root < th) {
                best = Some((root, k, br.new_sign));
            }
        }
        best
    }

    /// Bracket `[a, b]` in theta of a crossing of switching function `k`
    /// inside the trial, with `sign(g(a))` the old side and `g(b)` on the new
    /// side; `None` when `g_k` does not change side.
    fn bracket(
        &self,
        tr: &Trial<N>,
        g1: &[f64; MAX_EVENTS],
        k: usize,
        r: &mut Option<[[f64; N]; 4]>,
    ) -> Option<Bracket> {
        let (ga, gb) = (self.g[k], g1[k]);
        if ga != 0.0 {
            if gb != 0.0 && gb.signum() == ga.signum() {
                return None;
            }
            return Some(Bracket {
                a: 0.0,
                fa: ga,
                b: 1.0,
                fb: gb,
                new_sign: -ga.signum(),
            });
        }
        let s = self.side[k];
        if s == 0.0 || gb == 0.0 || gb.signum() == s {
            return None;
        }
        // Re-crossing after a crossing at the start: find a point on side s.
        let (t0, y0) = (self.t, &self.y);
        let rr = r.get_or_insert_with(|| tr.dense(y0));
        let mut found = None;
        for j in 1..8 {
            let th = j as f64 / 8.0;
            let gj = self.g_at(t0 + th * tr.h, &dense_eval(y0, rr, th))[k];
            if gj.signum() == s && gj != 0.0 {
                found = Some((th, gj));
            } else if found.is_some() {
                break;
            }
        }
        let (a, fa) = found?;
        Some(Bracket {
            a,
            fa,
            b: 1.0,
            fb: gb,
            new_sign: -s,
        })
    }

    /// Illinois method on the bracket `br` of switching function `k`, on the
    /// dense output `rr`, to `tol_theta`; returns the end on the new side.
    fn illinois(
        &self,
        tr: &Trial<N>,
        rr: &[[f64; N]; 4],
        k: usize,
        br: &Bracket,
        tol_theta: f64,
    ) -> f64 {
        let (t0, y0) = (self.t, &self.y);
        let (mut a, mut fa, mut b, mut fb) = (br.a, br.fa, br.b, br.fb);
        let mut sidec = 0i8;
        for _ in 0..200 {
            if b - a <= tol_theta {
                break;
            }
            let mut c = (a * fb - b * fa) / (fb - fa);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            let gc = self.g_at(t0 + c * tr.h, &dense_eval(y0, rr, c))[k];
            if gc == 0.0 {
                b = c;
                break;
            }
            if gc.signum() == fb.signum() {
                b = c;
                fb = gc;
                if sidec == 1 {
                    fa *= 0.5;
                }
                sidec = 1;
            } else {
                a = c;
                fa = gc;
                if sidec == -1 {
                    fb *= 0.5;
                }
                sidec = -1;
            }
        }
        b
    }

    /// Integrate to exactly `t_end` (a step end), reporting the sample grid
    /// times in `(t, t_end]` to `on_sample` from the dense output.
    #[inline]
    pub fn advance_to(
        &mut self,
        t_end: f64,
        samples: Option<SampleGrid>,
        on_sample: impl FnMut(f64, &[f64; N]),
        control: &mut StepControl,
    ) -> Result<(), SolverError> {
        self.advance_to_with_events(t_end, samples, on_sample, |_, _, _| {}, control)
    }

    /// [`Self::advance_to`], also calling `on_event(t, k, y)` at each located
    /// crossing of switching function `k` (a step end; `y` the state there).
    ///
    /// One pass of the loop is one trial step: budget checks, the step size
    /// ([`Self::plan_step`]), the trial, where it ends given its switching
    /// functions ([`Self::decide_step_end`]), the error test and controller
    /// ([`Self::reject_for_error`], [`Self::accepted_step_size`]), the
    /// samples inside it ([`Self::emit_samples`]) and the move to its end
    /// ([`Self::commit_step`]).
    pub fn advance_to_with_events(
        &mut self,
        t_end: f64,
        samples: Option<SampleGrid>,
        mut on_sample: impl FnMut(f64, &[f64; N]),
        mut on_event: impl FnMut(f64, usize, &[f64; N]),
        control: &mut StepControl,
    ) -> Result<(), SolverError> {
        let Some(mut next_j) = self.begin(t_end, samples)? else {
            return Ok(());
        };
        let mut lp = StepLoop {
            n_trials: 0,
            n_nonfinite: 0,
            forced: None,
            targeted: false,
            h_wanted: self.h,
        };
        loop {
            self.check_budget(control, lp.n_trials)?;
            lp.n_trials += 1;
            let (h, t1, shortened) = self.plan_step(&mut lp, t_end);
            if h.is_nan() || h <= 16.0 * f64::EPSILON * self.t.abs() || t1 <= self.t {
                return Err(SolverError::StepSizeUnderflow { t: self.t, h });
            }
            let tr = self.trial(h, t1);
            self.stats.rhs_evaluations += 6;
            if !tr.err.is_finite() {
                self.reject_non_finite(&mut lp, h)?;
                continue;
            }
            lp.n_nonfinite = 0;
            let mut rcoef: Option<[[f64; N]; 4]> = None;
            let short = shortened && t1 != t_end;
            let Some((end_theta, end_event, g1)) =
                self.trial_end(&tr, &mut lp, &mut rcoef, short, &mut on_event)
            else {
                continue;
            };
            if tr.err > 1.0 && end_theta == 1.0 {
                self.reject_for_error(tr.err, h);
                lp.targeted = false;
                continue;
            }
            let hnew = self.accepted_step_size(tr.err, h, end_theta, lp.h_wanted);
            lp.targeted = false;
            self.stats.steps += 1;
            let (t_new, y_new) = self.step_end_state(&tr, end_theta, &mut rcoef);
            if let Some(sg) = samples {
                let end = (t_new, &y_new, t_end);
                self.emit_samples(sg, &mut next_j, &tr, &mut rcoef, end, &mut on_sample);
            }
            self.commit_step(&tr, t_new, y_new, end_theta, end_event, &g1)?;
            if let Some((k, _)) = end_event {
                self.record_event(t_new, k, &mut on_event);
            }
            let was_short = shortened || end_theta < 1.0;
            self.h = if was_short {
                hnew.max(lp.h_wanted)
            } else {
                hnew
            };
            self.report_progress(control);
            if self.t == t_end {
                return Ok(());
            }
        }
    }

    /// Checks at the start of [`Self::advance_to_with_events`]: a valid
    /// `t_end`, fresh derivative and switching functions; returns the index
    /// of the first sample, or `None` when `t_end` is the current time.
    fn begin(
        &mut self,
        t_end: f64,
        samples: Option<SampleGrid>,
    ) -> Result<Option<f64>, SolverError> {
        if !t_end.is_finite() || t_end < self.t {
            return Err(SolverError::InvalidOption {
                field: "t_end",
                value: t_end,
                range: "[t, inf), finite",
            });
        }
        if self.stale {
            self.refresh()?;
        }
        let next_j = self.first_sample_index(samples)?;
        Ok((t_end != self.t).then_some(next_j))
    }

    /// Where the trial `tr` ends given its switching functions:
    /// `Some((theta, event, g1))` with `g1` the switching functions at the
    /// trial end, or `None` when the trial is redone (set up in `lp`; `short`:
    /// it was forced below the controller's proposal).
    #[allow(clippy::type_complexity)]
    fn trial_end(
        &mut self,
        tr: &Trial<N>,
        lp: &mut StepLoop,
        rcoef: &mut Option<[[f64; N]; 4]>,
        short: bool,
        on_event: &mut impl FnMut(f64, usize, &[f64; N]),
    ) -> Option<(f64, Option<(usize, f64)>, [f64; MAX_EVENTS])> {
        if self.n_ev == 0 {
            return Some((1.0, None, [0.0; MAX_EVENTS]));
        }
        let g1 = self.g_at(tr.t1, &tr.y1);
        match self.decide_step_end(tr, &g1, rcoef, lp.targeted, on_event) {
            StepEnd::At { theta, event } => Some((theta, event, g1)),
            other => {
                lp.redo(other, tr.h, short);
                None
            }
        }
    }

    /// The progress callback, every [`PROGRESS_EVERY`] accepted steps.
    fn report_progress(&self, control: &mut StepControl) {
        if self.stats.steps % PROGRESS_EVERY == 0 {
            if let Some(p) = control.progress.as_mut() {
                p(self.t);
            }
        }
    }

    /// Cancellation and the step limit, checked before every trial step.
    fn check_budget(&self, control: &StepControl, n_trials: u64) -> Result<(), SolverError> {
        if control.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(SolverError::Cancelled { t: self.t });
        }
        if n_trials >= self.opts.max_steps {
            return Err(SolverError::StepLimit {
                t: self.t,
                steps: n_trials,
            });
        }
        Ok(())
    }

    /// Index `j` of the first sample time `first + j·step` after the current `t`.
    fn first_sample_index(&self, samples: Option<SampleGrid>) -> Result<f64, SolverError> {
        let Some(sg) = samples else { return Ok(0.0) };
        if !(sg.step > 0.0 && sg.step.is_finite() && sg.first.is_finite()) {
            return Err(SolverError::InvalidOption {
                field: "samples.step",
                value: sg.step,
                range: "(0, inf), finite first",
            });
        }
        let mut next_j = ((self.t - sg.first) / sg.step).floor().max(-1.0) + 1.0;
        while next_j > 0.0 && sg.first + (next_j - 1.0) * sg.step > self.t {
            next_j -= 1.0;
        }
        while {
            let ts = sg.first + next_j * sg.step;
            ts <= self.t || near(ts, self.t)
        } {
            next_j += 1.0;
        }
        Ok(next_j)
    }

    /// Size and end of the next trial step, and whether it is shorter than the
    /// controller's proposal (a forced retake/retry, or clamped to `t_end`).
    fn plan_step(&self, lp: &mut StepLoop, t_end: f64) -> (f64, f64, bool) {
        let remaining = t_end - self.t;
        match lp.forced.take() {
            Some(h) if h < remaining => (h, self.t + h, true),
            Some(_) => (remaining, t_end, true),
            None => {
                let h = self.h.min(self.opts.h_max);
                lp.h_wanted = h;
                if 1.01 * h >= remaining {
                    (remaining, t_end, remaining < h)
                } else {
                    (h, self.t + h, false)
                }
            }
        }
    }

    /// A trial with a non-finite end: shrink the step; give up after 60 in a row.
    fn reject_non_finite(&mut self, lp: &mut StepLoop, h: f64) -> Result<(), SolverError> {
        self.stats.rejected_steps += 1;
        lp.n_nonfinite += 1;
        if lp.n_nonfinite > 60 {
            return Err(SolverError::NonFinite { t: self.t });
        }
        self.h = 0.2 * h;
        self.reject = true;
        lp.targeted = false;
        Ok(())
    }

    /// Count and report a crossing of switching function `k` at the current point `t`.
    fn record_event(&mut self, t: f64, k: usize, on_event: &mut impl FnMut(f64, usize, &[f64; N])) {
        self.stats.events += 1;
        self.last_event = Some((t, k));
        on_event(t, k, &self.y);
    }

    /// Crossings located within rounding of the step start: the start already
    /// is on the new side (counted and reported as events). Returns whether any.
    fn mark_start_crossings(
        &mut self,
        at_start: &[f64; MAX_EVENTS],
        on_event: &mut impl FnMut(f64, usize, &[f64; N]),
    ) -> bool {
        let mut any = false;
        for k in 0..self.n_ev {
            if at_start[k] != 0.0 {
                self.g[k] = 0.0;
                self.side[k] = at_start[k];
                self.record_event(self.t, k, on_event);
                any = true;
            }
        }
        any
    }

    /// Event handling: where the trial `tr` ends, given its switching functions
    /// `g1` at the trial end (see the module docs, "Events").
    fn decide_step_end(
        &mut self,
        tr: &Trial<N>,
        g1: &[f64; MAX_EVENTS],
        rcoef: &mut Option<[[f64; N]; 4]>,
        targeted: bool,
        on_event: &mut impl FnMut(f64, usize, &[f64; N]),
    ) -> StepEnd {
        let mut at_start = [0.0; MAX_EVENTS];
        let cross = self.find_crossing(tr, g1, rcoef, &mut at_start);
        let mode_changed = self.mark_start_crossings(&at_start, on_event);
        if S::MODE_LOCKED && mode_changed {
            // The trial ran in the old mode: retry the same step in the new one.
            self.refresh_derivative();
            self.stats.rejected_steps += 1;
            return StepEnd::RetryInNewMode;
        }
        let full = StepEnd::At {
            theta: 1.0,
            event: None,
        };
        let Some((theta, k, new_sign)) = cross else {
            return full;
        };
        let (h, err) = (tr.h, tr.err);
        let tiny = 100.0 * (4.0 * f64::EPSILON * tr.t1.abs() + 1e-13 * h) / h;
        if 1.0 - theta <= tiny {
            return StepEnd::At {
                theta: 1.0,
                event: (err <= 1.0).then_some((k, new_sign)),
            };
        }
        // The dense output's error at theta from a wrong step end
        // scales like theta² (Hermite weights of the end data).
        let dense_ok = (targeted && err <= 1.0) || theta * theta * err <= 1e-3;
        let at_event = StepEnd::At {
            theta,
            event: Some((k, new_sign)),
        };
        match self.restart {
            EventRestart::Retake if !dense_ok => {
                self.stats.rejected_steps += 1;
                StepEnd::RetakeTo(theta * h)
            }
            EventRestart::Retake => at_event,
            EventRestart::Dense if err <= 1.0 => at_event,
            EventRestart::Dense => full,
        }
    }

    /// Rejection after a failed error test (Hairer).
    fn reject_for_error(&mut self, err: f64, h: f64) {
        let fac11 = err.powf(EXPO1);
        self.h = h / FACC1.min(fac11 / SAFE);
        self.reject = true;
        self.stats.rejected_steps += 1;
    }

    /// The controller's next step size after an accepted step (whole, or cut
    /// at an event on the dense output).
    fn accepted_step_size(&mut self, err: f64, h: f64, end_theta: f64, h_wanted: f64) -> f64 {
        if end_theta < 1.0 && err > 1.0 {
            // The error estimate belongs to the kinked full trial: no controller
            // update; the step before the kink was acceptable.
            return h_wanted;
        }
        let l = err.ln();
        let fac11 = (EXPO1 * l).exp();
        let fac = (fac11 / self.facold_beta) / SAFE;
        let fac = FACC2.max(FACC1.min(fac));
        let mut hnew = h / fac;
        self.facold_beta = (BETA * l.max(LN_FACOLD_MIN)).exp();
        if self.reject {
            hnew = hnew.min(h);
        }
        self.reject = false;
        hnew
    }

    /// Time and state where the accepted trial ends: its end, or the dense
    /// value at `end_theta < 1`.
    fn step_end_state(
        &self,
        tr: &Trial<N>,
        end_theta: f64,
        rcoef: &mut Option<[[f64; N]; 4]>,
    ) -> (f64, [f64; N]) {
        if end_theta < 1.0 {
            let rr = *rcoef.get_or_insert_with(|| tr.dense(&self.y));
            (
                self.t + end_theta * tr.h,
                dense_eval(&self.y, &rr, end_theta),
            )
        } else {
            (tr.t1, tr.y1)
        }
    }

    /// Report the samples in `(t, t_new]` of the accepted trial (before the
    /// solver moves): `end = (t_new, y_new, t_end)`.
    fn emit_samples(
        &self,
        sg: SampleGrid,
        next_j: &mut f64,
        tr: &Trial<N>,
        rcoef: &mut Option<[[f64; N]; 4]>,
        end: (f64, &[f64; N], f64),
        on_sample: &mut impl FnMut(f64, &[f64; N]),
    ) {
        let (t_new, y_new, t_end) = end;
        let (t0, y0) = (self.t, &self.y);
        loop {
            let ts = sg.first + *next_j * sg.step;
            let at_end = ts == t_new || (t_new == t_end && near(ts, t_end));
            if ts > t_new && !at_end {
                break;
            }
            if at_end {
                on_sample(t_new, y_new);
            } else {
                let rr = *rcoef.get_or_insert_with(|| tr.dense(y0));
                on_sample(ts, &dense_eval(y0, &rr, (ts - t0) / tr.h));
            }
            *next_j += 1.0;
        }
    }

    /// Move to the end of the accepted trial: state, FSAL derivative,
    /// switching functions and, at an event, the side being entered.
    fn commit_step(
        &mut self,
        tr: &Trial<N>,
        t_new: f64,
        y_new: [f64; N],
        end_theta: f64,
        end_event: Option<(usize, f64)>,
        g1: &[f64; MAX_EVENTS],
    ) -> Result<(), SolverError> {
        self.t = t_new;
        self.y = y_new;
        if end_theta < 1.0 {
            self.g = self.g_at(t_new, &y_new);
        } else {
            self.f = tr.k[6];
            self.g = *g1;
        }
        if let Some((k, new_sign)) = end_event {
            if self.g[k] == 0.0 || self.g[k].signum() != new_sign {
                self.g[k] = 0.0;
                self.side[k] = new_sign;
            }
        }
        if end_theta < 1.0 || (S::MODE_LOCKED && end_event.is_some()) {
            // New start point (dense value) or new mode: fresh FSAL derivative.
            self.refresh_derivative();
            if self.f.iter().any(|v| !v.is_finite()) {
                return Err(SolverError::NonFinite { t: t_new });
            }
        }
        Ok(())
    }

    /// Fixed nominal step `h` to `t_end` (tests only, no error control). With
    /// `mode = Some(..)` crossings are made step ends like in `advance_to`:
    /// `Retake` retakes the step up to the located root (at most 4 times, then
    /// takes the dense value), `Dense` cuts the step at the root with the dense output.
    /// Crossing location and the move to the step end are `advance_to`'s own.
    #[cfg(test)]
    pub(crate) fn fixed_run(&mut self, h: f64, t_end: f64, mode: Option<EventRestart>) {
        self.refresh().unwrap();
        if mode.is_none() {
            self.n_ev = 0;
        }
        while self.t < t_end {
            let mut hh = h.min(t_end - self.t);
            let mut retakes = 0;
            loop {
                let t1 = if hh == t_end - self.t {
                    t_end
                } else {
                    self.t + hh
                };
                let tr = self.trial(hh, t1);
                self.stats.rhs_evaluations += 6;
                let g1 = if self.n_ev > 0 {
                    self.g_at(t1, &tr.y1)
                } else {
                    [0.0; MAX_EVENTS]
                };
                let mut theta_end = 1.0;
                let mut event = None;
                let mut rcoef = None;
                if self.n_ev > 0 {
                    let mut at_start = [0.0; MAX_EVENTS];
                    let cross = self.find_crossing(&tr, &g1, &mut rcoef, &mut at_start);
                    self.mark_start_crossings(&at_start, &mut |_, _, _| {});
                    if let Some((theta, k, new_sign)) = cross {
                        if 1.0 - theta > 1e-10 {
                            if mode == Some(EventRestart::Retake) && retakes < 4 {
                                retakes += 1;
                                hh *= theta;
                                continue;
                            }
                            theta_end = theta;
                        }
                        self.stats.events += 1;
                        event = Some((k, new_sign));
                    }
                }
                let (t_new, y_new) = self.step_end_state(&tr, theta_end, &mut rcoef);
                self.commit_step(&tr, t_new, y_new, theta_end, event, &g1)
                    .unwrap();
                break;
            }
        }
    }

    /// Take `n` steps of fixed size `h` without error control or events (tests only).
    #[cfg(test)]
    pub(crate) fn fixed_steps(&mut self, h: f64, n: usize) {
        for _ in 0..n {
            let t1 = self.t + h;
            let tr = self.trial(h, t1);
            self.stats.rhs_evaluations += 6;
            self.t = t1;
            self.y = tr.y1;
            self.f = tr.k[6];
        }
    }
}

#[cfg(test)]
pub(crate) mod tests_support {
    /// Least-squares slope of `(x, y)` points.
    pub(crate) fn fit_slope(pts: &[(f64, f64)]) -> f64 {
        let n = pts.len() as f64;
        let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
        let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        sxy / sxx
    }
}

#[cfg(test)]
mod tests {
    use super::tests_support::fit_slope;
    use super::*;
    use approx::assert_relative_eq;

    /// x″ + 2ζω0 x′ + ω0² x = F cos(Ωt), x(0) = 1, x′(0) = 0: exact solution known.
    struct Forced {
        zeta: f64,
        w0: f64,
        f: f64,
        w: f64,
    }

    impl Forced {
        fn exact(&self, t: f64) -> [f64; 2] {
            let (z, w0, f, w) = (self.zeta, self.w0, self.f, self.w);
            // particular: a cos + b sin
            let den = (w0 * w0 - w * w).powi(2) + (2.0 * z * w0 * w).powi(2);
            let a = f * (w0 * w0 - w * w) / den;
            let b = f * 2.0 * z * w0 * w / den;
            let wd = w0 * (1.0 - z * z).sqrt();
            let s = z * w0;
            // homogeneous e^{-st}(C1 cos wd t + C2 sin wd t) with x(0)=1, x'(0)=0
            let c1 = 1.0 - a;
            let c2 = (0.0 - b * w + s * c1) / wd;
            let e = (-s * t).exp();
            let (cs, sn) = ((wd * t).cos(), (wd * t).sin());
            let x = e * (c1 * cs + c2 * sn) + a * (w * t).cos() + b * (w * t).sin();
            let v = e * (-s * (c1 * cs + c2 * sn) + wd * (-c1 * sn + c2 * cs))
                - a * w * (w * t).sin()
                + b * w * (w * t).cos();
            [x, v]
        }
    }

    impl OdeSystem<2> for Forced {
        fn rhs(&self, t: f64, y: &[f64; 2], d: &mut [f64; 2]) {
            d[0] = y[1];
            d[1] = self.f * (self.w * t).cos()
                - 2.0 * self.zeta * self.w0 * y[1]
                - self.w0 * self.w0 * y[0];
        }
    }

    fn forced() -> Forced {
        Forced {
            zeta: 0.1,
            w0: 1.3,
            f: 0.7,
            w: 0.9,
        }
    }

    fn opts(rtol: f64, atol: f64) -> SolverOptions {
        SolverOptions {
            rtol,
            atol,
            ..Default::default()
        }
    }

    #[test]
    fn exact_solution_check() {
        // the closed form satisfies the ODE (finite differences) and the initial conditions
        let p = forced();
        assert_eq!(p.exact(0.0), [1.0, 0.0]);
        let (t, d) = (2.3, 1e-5);
        let v_fd = (p.exact(t + d)[0] - p.exact(t - d)[0]) / (2.0 * d);
        assert!((v_fd - p.exact(t)[1]).abs() < 1e-8);
    }

    #[test]
    fn fixed_step_order_is_five() {
        let p = forced();
        let t_end = 10.0;
        let ex = p.exact(t_end);
        let mut pts = Vec::new();
        for n in [50usize, 100, 200, 400] {
            let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], SolverOptions::default()).unwrap();
            s.fixed_steps(t_end / n as f64, n);
            let err = (s.y()[0] - ex[0]).abs().max((s.y()[1] - ex[1]).abs());
            pts.push(((t_end / n as f64).ln(), err.ln()));
        }
        let slope = fit_slope(&pts);
        assert!((slope - 5.0).abs() < 0.3, "fixed-step order {slope}");
    }

    #[test]
    fn adaptive_convergence_order_is_five() {
        let p = forced();
        let t_end = 30.0;
        let ex = p.exact(t_end);
        let mut pts = Vec::new();
        for e in 4..=10 {
            let tol = 10f64.powi(-e);
            let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], opts(tol, tol)).unwrap();
            s.advance_to(t_end, None, |_, _| {}, &mut StepControl::default())
                .unwrap();
            let err = ((s.y()[0] - ex[0]).powi(2) + (s.y()[1] - ex[1]).powi(2)).sqrt();
            pts.push(((s.stats().rhs_evaluations as f64).ln(), err.ln()));
            eprintln!("tol {tol:e}: {:?} err {err:e}", s.stats());
        }
        let slope = -fit_slope(&pts);
        eprintln!("adaptive order (error vs RHS evaluations): {slope}");
        assert!((slope - 5.0).abs() < 0.5, "order {slope}");
    }

    #[test]
    fn dense_output_is_accurate_and_samples_are_counted() {
        let p = forced();
        let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], opts(1e-10, 1e-12)).unwrap();
        let mut n = 0;
        let mut worst: f64 = 0.0;
        let mut last_t = 0.0;
        s.advance_to(
            10.0,
            Some(SampleGrid {
                first: 0.0,
                step: 0.01,
            }),
            |t, y| {
                n += 1;
                assert!(t > last_t);
                last_t = t;
                worst = worst.max((y[0] - p.exact(t)[0]).abs());
            },
            &mut StepControl::default(),
        )
        .unwrap();
        // (0, 10] on a 0.01 grid: 1000 points (the last may round to just above 10)
        assert!((999..=1000).contains(&n), "{n}");
        assert!(worst < 1e-8, "dense error {worst}");
        // continuing reports only the new times
        let mut m = 0;
        s.advance_to(
            10.5,
            Some(SampleGrid {
                first: 0.0,
                step: 0.01,
            }),
            |_, _| m += 1,
            &mut StepControl::default(),
        )
        .unwrap();
        assert!((49..=51).contains(&m), "{m}");
        let mut m = 0;
        s.advance_to(
            11.0,
            Some(SampleGrid {
                first: 10.75,
                step: 0.25,
            }),
            |_, _| m += 1,
            &mut StepControl::default(),
        )
        .unwrap();
        assert_eq!(m, 2);
    }

    #[test]
    fn stop_times_are_exact_step_ends() {
        let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], SolverOptions::default()).unwrap();
        let period = std::f64::consts::TAU / 0.9;
        for k in 1..=50 {
            let t_end = k as f64 * period;
            s.advance_to(t_end, None, |_, _| {}, &mut StepControl::default())
                .unwrap();
            assert_eq!(s.t().to_bits(), t_end.to_bits());
        }
        // t_end == t is a no-op, going backwards is refused
        let st = s.stats();
        s.advance_to(s.t(), None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        assert_eq!(s.stats(), st);
        assert!(matches!(
            s.advance_to(1.0, None, |_, _| {}, &mut StepControl::default()),
            Err(SolverError::InvalidOption { field: "t_end", .. })
        ));
        let ex = forced().exact(s.t());
        assert!((s.y()[0] - ex[0]).abs() < 1e-6);
    }

    #[test]
    fn cancel_and_progress() {
        let flag = AtomicBool::new(true);
        let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], SolverOptions::default()).unwrap();
        let mut ctl = StepControl {
            cancel: Some(&flag),
            ..Default::default()
        };
        assert_eq!(
            s.advance_to(10.0, None, |_, _| {}, &mut ctl),
            Err(SolverError::Cancelled { t: 0.0 })
        );
        flag.store(false, Ordering::Relaxed);
        let mut calls = 0;
        let mut prog = |_t: f64| calls += 1;
        let mut ctl = StepControl {
            cancel: Some(&flag),
            progress: Some(&mut prog),
        };
        s.advance_to(2000.0, None, |_, _| {}, &mut ctl).unwrap();
        let expected = s.stats().steps / PROGRESS_EVERY;
        assert_eq!(calls, expected);
        assert!(calls > 0);
    }

    struct Blowup;
    impl OdeSystem<1> for Blowup {
        fn rhs(&self, _t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
            d[0] = y[0] * y[0];
        }
    }

    struct NanRhs;
    impl OdeSystem<1> for NanRhs {
        fn rhs(&self, t: f64, _y: &[f64; 1], d: &mut [f64; 1]) {
            d[0] = if t > 0.5 { f64::NAN } else { 1.0 };
        }
    }

    #[test]
    fn blow_up_and_nan_stop_with_an_error() {
        let mut s = Dopri5::new(Blowup, 0.0, [1.0], SolverOptions::default()).unwrap();
        let r = s.advance_to(2.0, None, |_, _| {}, &mut StepControl::default());
        assert!(r.is_err(), "{r:?}");
        assert!(
            s.t() < 1.0 + 1e-6 && s.y()[0].is_finite() && s.y()[0] > 1e3,
            "{} {:?}",
            s.t(),
            s.y()
        );
        // before the singularity the solution is 1/(1−t)
        let mut s = Dopri5::new(Blowup, 0.0, [1.0], SolverOptions::default()).unwrap();
        s.advance_to(0.9, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        assert_relative_eq!(s.y()[0], 10.0, max_relative = 1e-6);

        let mut s = Dopri5::new(NanRhs, 0.0, [0.0], SolverOptions::default()).unwrap();
        let r = s.advance_to(2.0, None, |_, _| {}, &mut StepControl::default());
        assert!(
            matches!(
                r,
                Err(SolverError::NonFinite { .. }) | Err(SolverError::StepSizeUnderflow { .. })
            ),
            "{r:?}"
        );
        assert!(s.y()[0].is_finite() && s.t() <= 0.5);

        let mut s = Dopri5::new(
            forced(),
            0.0,
            [1.0, 0.0],
            SolverOptions {
                max_steps: 5,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(matches!(
            s.advance_to(100.0, None, |_, _| {}, &mut StepControl::default()),
            Err(SolverError::StepLimit { steps: 5, .. })
        ));
        assert!(matches!(
            Dopri5::new(forced(), 0.0, [f64::NAN, 0.0], SolverOptions::default()),
            Err(SolverError::NonFinite { .. })
        ));
    }

    #[test]
    fn bad_options_are_refused() {
        let cases: [(SolverOptions, &str); 6] = [
            (opts(0.0, 1e-10), "rtol"),
            (opts(f64::NAN, 1e-10), "rtol"),
            (opts(1e-8, -1.0), "atol"),
            (
                SolverOptions {
                    h_init: Some(-1.0),
                    ..Default::default()
                },
                "h_init",
            ),
            (
                SolverOptions {
                    h_max: 0.0,
                    ..Default::default()
                },
                "h_max",
            ),
            (
                SolverOptions {
                    max_steps: 0,
                    ..Default::default()
                },
                "max_steps",
            ),
        ];
        for (o, name) in cases {
            match Dopri5::new(forced(), 0.0, [1.0, 0.0], o) {
                Err(SolverError::InvalidOption { field, range, .. }) => {
                    assert_eq!(field, name);
                    assert!(!range.is_empty());
                }
                other => panic!("{name}: {:?}", other.err()),
            }
        }
        let msg = opts(2.0, 0.0).validate().unwrap_err().to_string();
        assert!(
            msg.contains("rtol") && msg.contains('2') && msg.contains("[1e-14, 1]"),
            "{msg}"
        );
        let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], SolverOptions::default()).unwrap();
        assert!(matches!(
            s.advance_to(
                1.0,
                Some(SampleGrid {
                    first: 0.0,
                    step: 0.0
                }),
                |_, _| {},
                &mut StepControl::default()
            ),
            Err(SolverError::InvalidOption {
                field: "samples.step",
                ..
            })
        ));
    }

    #[test]
    fn system_mut_continuation_refreshes_fsal() {
        // change the forcing mid-run; result must equal a fresh start from the same state
        let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], opts(1e-10, 1e-12)).unwrap();
        s.advance_to(5.0, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        let y5 = *s.y();
        s.system_mut().f = 0.0;
        s.advance_to(10.0, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        let mut fresh =
            Dopri5::new(Forced { f: 0.0, ..forced() }, 5.0, y5, opts(1e-10, 1e-12)).unwrap();
        fresh
            .advance_to(10.0, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        assert!((s.y()[0] - fresh.y()[0]).abs() < 1e-8);
        s.set_state(0.0, [1.0, 0.0]).unwrap();
        assert_eq!(s.t(), 0.0);
    }
}
