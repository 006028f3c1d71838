//! Lyapunov exponents of a 2-D flow from its tangent (variational) matrices,
//! by repeated QR re-orthonormalisation (Benettin et al. 1980; the standard
//! "continuous-time QR, discrete renormalisation" scheme).
//!
//! # Conventions
//!
//! * **Matrices are row-major**: `m[r][c]` is row `r`, column `c`. Column `c`
//!   is a tangent vector `(δx, δv)`.
//! * **Protocol.** Start from the basis `Q₀ = I` (also returned by
//!   [`LyapunovAccumulator::basis`] before the first push). Over each interval
//!   (normally one mesh period) of length `dt`, integrate the variational
//!   equation *starting from the current basis* and pass the result
//!   `phi = Φ(t+dt, t) · Q` to [`LyapunovAccumulator::push`]; it returns the
//!   next basis. If it is easier to integrate from the identity each time
//!   (i.e. to have the propagator `Φ` itself), use
//!   [`LyapunovAccumulator::push_propagator`], which multiplies by `Q`.
//! * **QR.** `phi = Q R` by nalgebra's Householder QR, with signs fixed so
//!   that `diag(R) > 0` (`Q` is then unique). `ln R₁₁` and `ln R₂₂`
//!   accumulate; `Q` becomes the new basis.
//! * **Output.** [`LyapunovAccumulator::exponents`] returns `[λ1, λ2]` with
//!   `λ1 ≥ λ2`, **per unit of the time variable of `dt`** (for gearscope:
//!   per unit of dimensionless time τ; multiply by `2π/ω` for "per mesh
//!   period"). `λ1 + λ2 = (1/T) ln det Φ` holds to round-off at every step
//!   (for the gear model: `−2ζc`), a useful check of the tangent integration.
//!   The finite-time estimates converge like `O(1/T)`.
//! * **Failure.** A non-finite `phi`, a non-finite or non-positive `dt`, or a
//!   singular `phi` (some `R_ii = 0`) poisons the accumulator: the push is
//!   ignored (the previous basis, always finite, is returned), the cause is
//!   kept in [`LyapunovAccumulator::error`], and `exponents()` returns `None`
//!   from then on (until [`LyapunovAccumulator::reset`]). No NaN ever leaks.

use nalgebra::Matrix2;
use thiserror::Error;

/// Why an accumulator stopped accepting input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LyapunovError {
    /// The tangent matrix contained NaN or ±∞.
    #[error("tangent matrix at push {step} is not finite: {phi:?}")]
    NonFiniteMatrix {
        /// Zero-based index of the offending push.
        step: usize,
        /// The matrix as passed (row-major).
        phi: [[f64; 2]; 2],
    },
    /// The interval length was not a positive finite number.
    #[error("interval length dt = {dt} at push {step} must be finite and > 0")]
    InvalidTimeStep {
        /// Zero-based index of the offending push.
        step: usize,
        /// The interval length as passed.
        dt: f64,
    },
    /// The tangent matrix was singular (a diagonal entry of R vanished).
    #[error("tangent matrix at push {step} is singular (R = {r:?})")]
    Singular {
        /// Zero-based index of the offending push.
        step: usize,
        /// Diagonal of R.
        r: [f64; 2],
    },
}

/// Accumulates `ln R_ii` over successive re-orthonormalisations; see the
/// [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovAccumulator {
    basis: Matrix2<f64>,
    log_growth: [f64; 2],
    time: f64,
    steps: usize,
    error: Option<LyapunovError>,
}

impl Default for LyapunovAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

fn to_matrix(m: [[f64; 2]; 2]) -> Matrix2<f64> {
    Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1])
}

fn to_array(m: &Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

impl LyapunovAccumulator {
    /// Fresh accumulator: basis = identity, no time accumulated.
    pub fn new() -> Self {
        Self {
            basis: Matrix2::identity(),
            log_growth: [0.0; 2],
            time: 0.0,
            steps: 0,
            error: None,
        }
    }

    /// Back to the state of [`new`](Self::new).
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    /// The current orthonormal basis (row-major; columns are the vectors),
    /// from which the next interval's tangent integration must start.
    pub fn basis(&self) -> [[f64; 2]; 2] {
        to_array(&self.basis)
    }

    /// Accept `phi = Φ(t+dt, t) · Q` (the tangent vectors after one interval,
    /// started from [`basis`](Self::basis)); returns the new basis.
    pub fn push(&mut self, phi: [[f64; 2]; 2], dt: f64) -> [[f64; 2]; 2] {
        if self.error.is_some() {
            return self.basis();
        }
        let step = self.steps;
        if phi.iter().flatten().any(|v| !v.is_finite()) {
            self.error = Some(LyapunovError::NonFiniteMatrix { step, phi });
            return self.basis();
        }
        if !(dt.is_finite() && dt > 0.0) {
            self.error = Some(LyapunovError::InvalidTimeStep { step, dt });
            return self.basis();
        }
        let qr = to_matrix(phi).qr();
        let mut q = qr.q();
        let r = qr.r();
        let diag = [r[(0, 0)], r[(1, 1)]];
        if diag.iter().any(|d| *d == 0.0 || !d.is_finite()) {
            self.error = Some(LyapunovError::Singular { step, r: diag });
            return self.basis();
        }
        for (i, d) in diag.iter().enumerate() {
            if *d < 0.0 {
                q.column_mut(i).neg_mut();
            }
            self.log_growth[i] += d.abs().ln();
        }
        self.basis = q;
        self.time += dt;
        self.steps += 1;
        self.basis()
    }

    /// Like [`push`](Self::push), but takes the propagator `Φ(t+dt, t)`
    /// (tangent integration started from the identity) and multiplies it by
    /// the current basis itself.
    pub fn push_propagator(&mut self, propagator: [[f64; 2]; 2], dt: f64) -> [[f64; 2]; 2] {
        let phi = to_matrix(propagator) * self.basis;
        self.push(to_array(&phi), dt)
    }

    /// `[λ1, λ2]`, `λ1 ≥ λ2`, per unit time; `None` before the first valid
    /// push or after a failure.
    pub fn exponents(&self) -> Option<[f64; 2]> {
        if self.error.is_some() || self.steps == 0 || self.time <= 0.0 {
            return None;
        }
        let a = self.log_growth[0] / self.time;
        let b = self.log_growth[1] / self.time;
        let out = if a >= b { [a, b] } else { [b, a] };
        out.iter().all(|v| v.is_finite()).then_some(out)
    }

    /// `λ1 + λ2` per unit time (`None` as for [`exponents`](Self::exponents)).
    pub fn exponent_sum(&self) -> Option<f64> {
        self.exponents().map(|[a, b]| a + b)
    }

    /// Total accumulated time `Σ dt` of the accepted pushes.
    pub fn total_time(&self) -> f64 {
        self.time
    }

    /// Number of accepted pushes.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The failure that poisoned the accumulator, if any.
    pub fn error(&self) -> Option<&LyapunovError> {
        self.error.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// Run `steps` pushes of `phi(dt)·Q`, returning the accumulator.
    fn run(acc: &mut LyapunovAccumulator, prop: Matrix2<f64>, dt: f64, steps: usize) {
        for _ in 0..steps {
            let phi = prop * to_matrix(acc.basis());
            acc.push(to_array(&phi), dt);
        }
    }

    fn similar(s: Matrix2<f64>, d: Matrix2<f64>) -> Matrix2<f64> {
        s * d * s.try_inverse().unwrap()
    }

    #[test]
    fn diagonal_system_is_exact() {
        let dt = 0.5;
        let prop = Matrix2::new((-0.1f64 * dt).exp(), 0.0, 0.0, (-0.7f64 * dt).exp());
        let mut acc = LyapunovAccumulator::new();
        run(&mut acc, prop, dt, 1000);
        let [l1, l2] = acc.exponents().unwrap();
        assert_abs_diff_eq!(l1, -0.1, epsilon = 1e-10);
        assert_abs_diff_eq!(l2, -0.7, epsilon = 1e-10);
        assert_abs_diff_eq!(acc.total_time(), 500.0, epsilon = 1e-9);
        assert_eq!(acc.steps(), 1000);
        // Ordering does not depend on which column grows faster.
        let prop = Matrix2::new((0.2f64 * dt).exp(), 0.0, 0.0, (0.9f64 * dt).exp());
        let mut acc = LyapunovAccumulator::new();
        run(&mut acc, prop, dt, 100);
        let [l1, l2] = acc.exponents().unwrap();
        assert_abs_diff_eq!(l1, 0.9, epsilon = 1e-10);
        assert_abs_diff_eq!(l2, 0.2, epsilon = 1e-10);
    }

    #[test]
    fn complex_pair_gives_equal_exponents() {
        let (a, b, dt) = (-0.15f64, 1.3f64, 0.7f64);
        let gen_ = Matrix2::new(a, -b, b, a);
        let prop = (gen_ * dt).exp();
        let mut acc = LyapunovAccumulator::new();
        run(&mut acc, prop, dt, 2000);
        let [l1, l2] = acc.exponents().unwrap();
        assert_abs_diff_eq!(l1, a, epsilon = 1e-10);
        assert_abs_diff_eq!(l2, a, epsilon = 1e-10);
    }

    #[test]
    fn non_normal_real_distinct_by_richardson() {
        // A = S diag(-0.05, -0.8) S⁻¹; finite-time error is C/T + O(e^{-0.75 T}),
        // so 2 λ(2T) − λ(T) is exact to round-off.
        let s = Matrix2::new(1.0, 0.6, 0.3, 1.0);
        let (l1, l2, dt) = (-0.05f64, -0.8f64, 0.25f64);
        let a = similar(s, Matrix2::new(l1, 0.0, 0.0, l2));
        let prop = similar(s, Matrix2::new((l1 * dt).exp(), 0.0, 0.0, (l2 * dt).exp()));
        assert_abs_diff_eq!((a * dt).exp(), prop, epsilon = 1e-13);
        let mut acc = LyapunovAccumulator::new();
        run(&mut acc, prop, dt, 400); // T = 100
        let e_t = acc.exponents().unwrap();
        run(&mut acc, prop, dt, 400); // 2T
        let e_2t = acc.exponents().unwrap();
        assert_abs_diff_eq!(2.0 * e_2t[0] - e_t[0], l1, epsilon = 1e-10);
        assert_abs_diff_eq!(2.0 * e_2t[1] - e_t[1], l2, epsilon = 1e-10);
        // Trace identity at every stage.
        assert_abs_diff_eq!(acc.exponent_sum().unwrap(), a.trace(), epsilon = 1e-12);
        assert!((e_2t[0] - l1).abs() < 2.0 / acc.total_time());
    }

    #[test]
    fn gear_linear_limit_and_trace_identity() {
        // docs/model.md §13: c = 2, ζ = 0.05 → λ1 = λ2 = −ζc = −0.1, λ1 + λ2 = −2ζc.
        let (c, zeta) = (2.0f64, 0.05f64);
        let a = Matrix2::new(0.0, 1.0, -c, -2.0 * zeta * c);
        let dt = std::f64::consts::TAU / 1.0; // one mesh period at ω = 1
        let prop = (a * dt).exp();
        let mut acc = LyapunovAccumulator::new();
        for k in 0..20_000 {
            let q = acc.push_propagator(to_array(&prop), dt);
            if k % 1000 == 0 {
                assert_abs_diff_eq!(
                    acc.exponent_sum().unwrap(),
                    -2.0 * zeta * c,
                    epsilon = 1e-12
                );
                let qm = to_matrix(q);
                assert_abs_diff_eq!(qm.transpose() * qm, Matrix2::identity(), epsilon = 1e-14);
            }
        }
        let [l1, l2] = acc.exponents().unwrap();
        let bound = 3.0 / acc.total_time();
        assert!(
            (l1 + 0.1).abs() < bound && (l2 + 0.1).abs() < bound,
            "{l1} {l2}"
        );
        assert!(l1 >= l2);
    }

    #[test]
    fn bad_input_poisons_without_nan() {
        let mut acc = LyapunovAccumulator::new();
        assert_eq!(acc.exponents(), None);
        assert_eq!(acc.total_time(), 0.0);
        acc.push([[2.0, 0.0], [0.0, 0.5]], 1.0);
        assert!(acc.exponents().is_some());
        let q = acc.push([[f64::NAN, 0.0], [0.0, 1.0]], 1.0);
        assert!(q.iter().flatten().all(|v| v.is_finite()));
        assert_eq!(acc.exponents(), None);
        assert_eq!(acc.exponent_sum(), None);
        assert!(matches!(
            acc.error(),
            Some(LyapunovError::NonFiniteMatrix { step: 1, .. })
        ));
        // Further pushes are ignored.
        acc.push([[1.0, 0.0], [0.0, 1.0]], 1.0);
        assert_eq!(acc.steps(), 1);
        assert_eq!(acc.exponents(), None);
        acc.reset();
        assert_eq!(acc, LyapunovAccumulator::new());

        let mut acc = LyapunovAccumulator::new();
        acc.push([[1.0, 0.0], [0.0, 1.0]], 0.0);
        assert!(matches!(
            acc.error(),
            Some(LyapunovError::InvalidTimeStep { .. })
        ));
        assert_eq!(acc.exponents(), None);

        let mut acc = LyapunovAccumulator::new();
        let q = acc.push([[0.0, 0.0], [0.0, 0.0]], 1.0);
        assert!(q.iter().flatten().all(|v| v.is_finite()));
        assert!(matches!(acc.error(), Some(LyapunovError::Singular { .. })));
        assert_eq!(acc.exponents(), None);
        assert!(!acc.error().unwrap().to_string().is_empty());
    }
}
