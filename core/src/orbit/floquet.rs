//! Floquet multipliers of a 2×2 monodromy matrix, their exponents and the
//! stability verdict of the periodic orbit.
//!
//! Conventions: the monodromy matrix `M = ∂P^p/∂(x, v)` is row-major
//! (`m[i][j] = ∂(P^p)_i/∂y_j`, `y = [x, v]`); multipliers are complex numbers
//! `[re, im]` ordered by decreasing modulus; exponents are `ln|μ|/(p·T)` per
//! unit of dimensionless time τ, so they compare directly with the Lyapunov
//! exponents of [`crate::simulate`].

use serde::Serialize;

/// A complex number `re + i·im` (serialised as `[re, im]`).
pub type Complex = [f64; 2];

/// Multipliers, exponents and stability of a periodic orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Floquet {
    /// Eigenvalues of the monodromy matrix, `|μ0| ≥ |μ1|`.
    pub multipliers: [Complex; 2],
    /// `ln|μ_i| / (p·T)`, per unit τ, same order.
    pub exponents: [f64; 2],
    /// All `|μ| < 1`.
    pub stable: bool,
}

/// `|z|`.
pub fn modulus(z: Complex) -> f64 {
    z[0].hypot(z[1])
}

/// Eigenvalues of the 2×2 matrix `m`, `|μ0| ≥ |μ1|`. The real pair uses the
/// cancellation-free form `μ0 = (tr ± √disc)/2` (sign of `tr`), `μ1 = det/μ0`,
/// so a strongly contracting direction keeps its relative accuracy.
pub fn eigenvalues(m: [[f64; 2]; 2]) -> [Complex; 2] {
    eigenvalues_with_det(m, m[0][0] * m[1][1] - m[0][1] * m[1][0])
}

/// [`eigenvalues`] of `m` with its determinant given (the product of the
/// segments' determinants under multiple shooting, accurate where the
/// product's entries are large).
pub fn eigenvalues_with_det(m: [[f64; 2]; 2], det: f64) -> [Complex; 2] {
    let tr = m[0][0] + m[1][1];
    let disc = 0.25 * tr * tr - det;
    if disc >= 0.0 {
        let mu0 = 0.5 * tr + (disc.sqrt()).copysign(tr);
        let mu1 = if mu0 != 0.0 { det / mu0 } else { 0.0 };
        [[mu0, 0.0], [mu1, 0.0]]
    } else {
        let im = (-disc).sqrt();
        [[0.5 * tr, im], [0.5 * tr, -im]]
    }
}

/// Floquet data of the monodromy `m` of an orbit of `period_tau = p·T`.
pub fn floquet(m: [[f64; 2]; 2], period_tau: f64) -> Floquet {
    from_multipliers(eigenvalues(m), period_tau)
}

/// [`floquet`] with the determinant given (see [`eigenvalues_with_det`]).
pub fn floquet_with_det(m: [[f64; 2]; 2], det: f64, period_tau: f64) -> Floquet {
    from_multipliers(eigenvalues_with_det(m, det), period_tau)
}

fn from_multipliers(mu: [Complex; 2], period_tau: f64) -> Floquet {
    let ex = |z: Complex| modulus(z).ln() / period_tau;
    Floquet {
        multipliers: mu,
        exponents: [ex(mu[0]), ex(mu[1])],
        stable: modulus(mu[0]) < 1.0,
    }
}

/// Fold test function `det(M − I) = (1 − μ0)(1 − μ1)`: zero at μ = +1.
pub fn fold_test(m: [[f64; 2]; 2]) -> f64 {
    (m[0][0] - 1.0) * (m[1][1] - 1.0) - m[0][1] * m[1][0]
}

/// Period-doubling test function `det(M + I) = (1 + μ0)(1 + μ1)`: zero at μ = −1.
pub fn flip_test(m: [[f64; 2]; 2]) -> f64 {
    (m[0][0] + 1.0) * (m[1][1] + 1.0) - m[0][1] * m[1][0]
}

/// Neimark–Sacker test function `det M − 1` (the product of a complex pair is
/// `|μ|²`); `None` while the multipliers are real. By Liouville's formula
/// `det M = e^{−2ζc·pT}`, so with damping it never reaches 0 in this model.
pub fn torus_test(m: [[f64; 2]; 2]) -> Option<f64> {
    let mu = eigenvalues(m);
    (mu[0][1] != 0.0).then(|| m[0][0] * m[1][1] - m[0][1] * m[1][0] - 1.0)
}

/// Unit eigenvector of `m` for the real eigenvalue `mu`.
pub fn eigenvector(m: [[f64; 2]; 2], mu: f64) -> [f64; 2] {
    // Rows of M − μI are orthogonal to the eigenvector; use the larger one.
    let r0 = [m[0][0] - mu, m[0][1]];
    let r1 = [m[1][0], m[1][1] - mu];
    let r = if r0[0].hypot(r0[1]) >= r1[0].hypot(r1[1]) {
        r0
    } else {
        r1
    };
    let (a, b) = (-r[1], r[0]);
    let n = a.hypot(b);
    if n == 0.0 { [1.0, 0.0] } else { [a / n, b / n] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_real_complex_and_tests() {
        let m = [[2.0, 1.0], [0.0, -0.5]];
        let mu = eigenvalues(m);
        assert_eq!(mu, [[2.0, 0.0], [-0.5, 0.0]]);
        assert!((fold_test(m) - (1.0 - 2.0) * 1.5).abs() < 1e-15);
        assert!((flip_test(m) - 3.0 * 0.5).abs() < 1e-15);
        assert!(torus_test(m).is_none());
        let e = eigenvector(m, -0.5);
        let me = [
            m[0][0] * e[0] + m[0][1] * e[1],
            m[1][0] * e[0] + m[1][1] * e[1],
        ];
        assert!((me[0] + 0.5 * e[0]).abs() < 1e-15 && (me[1] + 0.5 * e[1]).abs() < 1e-15);
        // rotation scaled by 0.9: complex pair of modulus 0.9
        let (c, s) = (0.9 * 0.3f64.cos(), 0.9 * 0.3f64.sin());
        let f = floquet([[c, -s], [s, c]], 2.0);
        assert!((modulus(f.multipliers[0]) - 0.9).abs() < 1e-15);
        assert!((f.exponents[0] - 0.9f64.ln() / 2.0).abs() < 1e-15 && f.stable);
        assert!((torus_test([[c, -s], [s, c]]).unwrap() - (0.81 - 1.0)).abs() < 1e-15);
        // strongly contracting direction keeps its relative accuracy
        let mu = eigenvalues([[1.0, 0.0], [0.0, 1e-30]]);
        assert!((mu[1][0] - 1e-30).abs() < 1e-45);
    }
}
