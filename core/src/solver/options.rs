//! The solver's settings ([`SolverOptions`]), work counters
//! ([`SolverStats`]), errors ([`SolverError`]), sample grids, cancellation
//! and progress ([`StepControl`]).

use std::sync::atomic::AtomicBool;

use serde::Serialize;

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
