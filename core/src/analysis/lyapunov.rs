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
//! * **QR.** `phi = Q R` by a 2×2 Householder QR (`householder_qr`) with
//!   `diag(R) > 0` (`Q` is then unique). `ln R₁₁` and `ln R₂₂` accumulate;
//!   `Q` becomes the new basis. It is, operation for operation, the QR of
//!   nalgebra 0.34 (`Matrix2::qr`, `q()`, `r()`) that this module used before,
//!   so every exponent stays the same to the last bit.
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
    basis: Mat2,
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

/// A row-major 2×2 matrix: `m[r][c]`.
type Mat2 = [[f64; 2]; 2];

const IDENTITY: Mat2 = [[1.0, 0.0], [0.0, 1.0]];

/// `a · b`, each entry `a[r][0]·b[0][c] + a[r][1]·b[1][c]`.
fn mul(a: &Mat2, b: &Mat2) -> Mat2 {
    let entry = |r: usize, c: usize| a[r][0] * b[0][c] + a[r][1] * b[1][c];
    [[entry(0, 0), entry(0, 1)], [entry(1, 0), entry(1, 1)]]
}

/// `Σ aᵢ bᵢ`, summed from +0 in index order (nalgebra's dot product of a
/// view of dynamic length; the leading +0 turns a −0 sum into +0).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (x, y) in a.iter().zip(b) {
        sum += x * y;
    }
    sum
}

/// Turns `x` into the unit axis of the Householder reflection that maps it
/// onto its first coordinate axis; returns the signed norm `−sign(x₀)·|x|` the
/// reflection leaves in the first entry, and whether the axis is non-zero
/// (nalgebra's `householder::reflection_axis_mut`).
fn reflection_axis(x: &mut [f64]) -> (f64, bool) {
    let sq_norm = dot(x, x);
    let norm = sq_norm.sqrt();
    let (modulus, sign) = if x[0] >= 0.0 {
        (x[0], 1.0)
    } else {
        (-x[0], -1.0)
    };
    let signed_norm = sign * norm;
    let factor = (sq_norm + modulus * norm) * 2.0;
    x[0] += signed_norm;
    if factor == 0.0 {
        return (signed_norm, false);
    }
    let scale = factor.sqrt();
    x.iter_mut().for_each(|v| *v /= scale);
    // A second normalisation, as nalgebra does, so the axis is unit to round-off.
    let length = dot(x, x).sqrt();
    x.iter_mut().for_each(|v| *v /= length);
    (-signed_norm, true)
}

/// `y ← sign · (I − 2 v vᵀ) y` for the unit axis `v` (nalgebra's
/// `Reflection::reflect_with_sign` with a zero bias, on one column).
fn reflect(axis: &[f64], y: &mut [f64], sign: f64) {
    let factor = dot(axis, y) * (sign * -2.0);
    for (yi, vi) in y.iter_mut().zip(axis) {
        *yi = factor * vi + sign * *yi;
    }
}

/// `m = Q R` with `Q` orthogonal and `R` upper triangular with `R₁₁, R₂₂ ≥ 0`;
/// returns `Q` (row-major) and `[R₁₁, R₂₂]`. Two Householder reflections,
/// the arithmetic of nalgebra 0.34's `QR::new`, `q()` and `r()`.
fn householder_qr(m: &Mat2) -> (Mat2, [f64; 2]) {
    // The columns of m: the first becomes the first axis, the second holds
    // R₁₂ and then the second (one-entry) axis.
    let mut first = [m[0][0], m[1][0]];
    let mut second = [m[0][1], m[1][1]];
    let (d0, nonzero) = reflection_axis(&mut first);
    if nonzero {
        reflect(&first, &mut second, d0.signum());
    }
    let (d1, _) = reflection_axis(&mut second[1..]);
    // Q = H₀ H₁ applied to the identity, the last reflection first.
    let mut q_cols = [[1.0, 0.0], [0.0, 1.0]];
    reflect(&second[1..], &mut q_cols[1][1..], d1.signum());
    for col in &mut q_cols {
        reflect(&first, col, d0.signum());
    }
    let q = [[q_cols[0][0], q_cols[1][0]], [q_cols[0][1], q_cols[1][1]]];
    (q, [d0.abs(), d1.abs()])
}

impl LyapunovAccumulator {
    /// Fresh accumulator: basis = identity, no time accumulated.
    pub fn new() -> Self {
        Self {
            basis: IDENTITY,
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
        self.basis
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
        let (q, diag) = householder_qr(&phi);
        if diag.iter().any(|d| *d == 0.0 || !d.is_finite()) {
            self.error = Some(LyapunovError::Singular { step, r: diag });
            return self.basis();
        }
        for (growth, d) in self.log_growth.iter_mut().zip(diag) {
            *growth += d.ln();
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
        let phi = mul(&propagator, &self.basis);
        self.push(phi, dt)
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
    fn run(acc: &mut LyapunovAccumulator, prop: Mat2, dt: f64, steps: usize) {
        for _ in 0..steps {
            let phi = mul(&prop, &acc.basis());
            acc.push(phi, dt);
        }
    }

    fn diag(a: f64, b: f64) -> Mat2 {
        [[a, 0.0], [0.0, b]]
    }

    fn transpose(m: &Mat2) -> Mat2 {
        [[m[0][0], m[1][0]], [m[0][1], m[1][1]]]
    }

    fn trace(m: &Mat2) -> f64 {
        m[0][0] + m[1][1]
    }

    fn inverse(m: &Mat2) -> Mat2 {
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        [
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ]
    }

    fn similar(s: &Mat2, d: &Mat2) -> Mat2 {
        mul(&mul(s, d), &inverse(s))
    }

    /// `exp(a t)` in closed form (Cayley–Hamilton): with `μ = tr a / 2` and
    /// `δ = μ² − det a`, `e^{μt} (c I + s (a − μ I))` where `c, s` are
    /// `cos νt, sin νt / ν` (`ν² = −δ`) or `cosh νt, sinh νt / ν` (`ν² = δ`).
    fn exp_scaled(a: &Mat2, t: f64) -> Mat2 {
        let mu = trace(a) / 2.0;
        let delta = mu * mu - (a[0][0] * a[1][1] - a[0][1] * a[1][0]);
        let nu = delta.abs().sqrt();
        let (c, s) = if delta < 0.0 {
            ((nu * t).cos(), (nu * t).sin() / nu)
        } else if delta > 0.0 {
            ((nu * t).cosh(), (nu * t).sinh() / nu)
        } else {
            (1.0, t)
        };
        let g = (mu * t).exp();
        let entry = |r: usize, k: usize| {
            let id = if r == k { 1.0 } else { 0.0 };
            g * (c * id + s * (a[r][k] - mu * id))
        };
        [[entry(0, 0), entry(0, 1)], [entry(1, 0), entry(1, 1)]]
    }

    fn assert_close(a: &Mat2, b: &Mat2, epsilon: f64) {
        for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
            assert_abs_diff_eq!(x, y, epsilon = epsilon);
        }
    }

    #[test]
    fn qr_reconstructs_the_matrix_with_a_positive_diagonal() {
        let cases: [Mat2; 5] = [
            [[2.0, -1.0], [0.5, 3.0]],
            [[-2.0, 1.0], [-0.5, -3.0]],
            [[0.0, 1.0], [1.0, 0.0]],
            [[1e-8, 4.0], [-3.0, 1e8]],
            [[1.0, 2.0], [2.0, 4.0 + 1e-9]],
        ];
        for m in cases {
            let (q, d) = householder_qr(&m);
            assert!(d[0] > 0.0 && d[1] > 0.0, "{m:?}: {d:?}");
            assert_close(&mul(&transpose(&q), &q), &IDENTITY, 1e-15);
            // R = Qᵀ m is upper triangular with the returned diagonal.
            let r = mul(&transpose(&q), &m);
            let scale = m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
            assert!(r[1][0].abs() <= 1e-15 * scale, "{m:?}: {r:?}");
            assert_abs_diff_eq!(r[0][0], d[0], epsilon = 1e-15 * scale);
            assert_abs_diff_eq!(r[1][1], d[1], epsilon = 1e-15 * scale);
        }
    }

    #[test]
    fn diagonal_system_is_exact() {
        let dt = 0.5;
        let prop = diag((-0.1f64 * dt).exp(), (-0.7f64 * dt).exp());
        let mut acc = LyapunovAccumulator::new();
        run(&mut acc, prop, dt, 1000);
        let [l1, l2] = acc.exponents().unwrap();
        assert_abs_diff_eq!(l1, -0.1, epsilon = 1e-10);
        assert_abs_diff_eq!(l2, -0.7, epsilon = 1e-10);
        assert_abs_diff_eq!(acc.total_time(), 500.0, epsilon = 1e-9);
        assert_eq!(acc.steps(), 1000);
        // Ordering does not depend on which column grows faster.
        let prop = diag((0.2f64 * dt).exp(), (0.9f64 * dt).exp());
        let mut acc = LyapunovAccumulator::new();
        run(&mut acc, prop, dt, 100);
        let [l1, l2] = acc.exponents().unwrap();
        assert_abs_diff_eq!(l1, 0.9, epsilon = 1e-10);
        assert_abs_diff_eq!(l2, 0.2, epsilon = 1e-10);
    }

    #[test]
    fn complex_pair_gives_equal_exponents() {
        let (a, b, dt) = (-0.15f64, 1.3f64, 0.7f64);
        let gen_ = [[a, -b], [b, a]];
        let prop = exp_scaled(&gen_, dt);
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
        let s = [[1.0, 0.6], [0.3, 1.0]];
        let (l1, l2, dt) = (-0.05f64, -0.8f64, 0.25f64);
        let a = similar(&s, &diag(l1, l2));
        let prop = similar(&s, &diag((l1 * dt).exp(), (l2 * dt).exp()));
        assert_close(&exp_scaled(&a, dt), &prop, 1e-13);
        let mut acc = LyapunovAccumulator::new();
        run(&mut acc, prop, dt, 400); // T = 100
        let e_t = acc.exponents().unwrap();
        run(&mut acc, prop, dt, 400); // 2T
        let e_2t = acc.exponents().unwrap();
        assert_abs_diff_eq!(2.0 * e_2t[0] - e_t[0], l1, epsilon = 1e-10);
        assert_abs_diff_eq!(2.0 * e_2t[1] - e_t[1], l2, epsilon = 1e-10);
        // Trace identity at every stage.
        assert_abs_diff_eq!(acc.exponent_sum().unwrap(), trace(&a), epsilon = 1e-12);
        assert!((e_2t[0] - l1).abs() < 2.0 / acc.total_time());
    }

    #[test]
    fn gear_linear_limit_and_trace_identity() {
        // docs/model.md §13: c = 2, ζ = 0.05 → λ1 = λ2 = −ζc = −0.1, λ1 + λ2 = −2ζc.
        let (c, zeta) = (2.0f64, 0.05f64);
        let a = [[0.0, 1.0], [-c, -2.0 * zeta * c]];
        let dt = std::f64::consts::TAU / 1.0; // one mesh period at ω = 1
        let prop = exp_scaled(&a, dt);
        let mut acc = LyapunovAccumulator::new();
        for k in 0..20_000 {
            let q = acc.push_propagator(prop, dt);
            if k % 1000 == 0 {
                assert_abs_diff_eq!(
                    acc.exponent_sum().unwrap(),
                    -2.0 * zeta * c,
                    epsilon = 1e-12
                );
                assert_close(&mul(&transpose(&q), &q), &IDENTITY, 1e-14);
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
