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
//!   matrix, see [`crate::GearTangentOde`]). `rtol`/`atol` bound the *local* error per step;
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
//!
//! The folder holds one concept per file: [`system`] the ODE trait,
//! [`options`] settings, counters and errors, `tableau` the Dormand–Prince
//! coefficients and one trial step, `control` the step-size controller,
//! `events` the location of switching-function crossings, `dense` the
//! continuous extension and the samples served from it, `driver` the
//! integration loop.

mod control;
mod dense;
mod driver;
mod events;
pub mod options;
mod step_loop;
pub mod system;
mod tableau;
#[cfg(test)]
mod tests;
#[cfg(test)]
pub(crate) mod tests_support;

pub use options::{
    EventRestart, PROGRESS_EVERY, SampleGrid, SolverError, SolverOptions, SolverStats, StepControl,
};
pub use system::{MAX_EVENTS, OdeSystem, Stage};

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
