//! Analysis of simulated time series: spectra, period detection, Lyapunov
//! exponents, the 0–1 test for chaos, and regime classification
//! (docs/model.md §8).
//!
//! Everything here is a pure function of its inputs (or, for
//! [`LyapunovAccumulator`], of the sequence of pushes): no solver, no I/O, no
//! global state, and no panics on degenerate input (empty, too short or
//! non-finite series give an empty result or `None`).
//!
//! | module | input | output |
//! |---|---|---|
//! | [`spectrum`] | `x(τ)` sampled `samples_per_period` per mesh period | one-sided Hann amplitude spectrum, frequency in mesh orders |
//! | [`period`] | Poincaré points `(x, v)` | smallest period `p ≤ max_period` |
//! | [`lyapunov`] | 2×2 tangent matrices, one per interval | `[λ1, λ2]` per unit τ |
//! | [`zero_one`] | stroboscopic series `x_k` | Gottwald–Melbourne `K ∈ [−1, 1]` |
//! | [`regime`] | the above as [`RegimeEvidence`] | [`Regime`] (label + evidence + reason), [`ImpactClass`] |
//!
//! Units: dimensionless, as in docs/model.md §1 (displacement in `b_c`, time τ =
//! ω_n t). Rates (Lyapunov exponents, the threshold δ) are per unit τ.

pub mod lyapunov;
pub mod period;
pub mod regime;
pub mod spectrum;
pub mod zero_one;

pub use lyapunov::{LyapunovAccumulator, LyapunovError};
pub use period::{converging_period, detect_period};
pub use regime::{
    ImpactClass, Regime, RegimeEvidence, RegimeKind, classify, impact_class, impact_with_crossings,
    lyapunov_threshold,
};
pub use spectrum::{Spectrum, amplitude_spectrum};
pub use zero_one::{zero_one_k, zero_one_k_tol};
