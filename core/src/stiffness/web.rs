//! The gear web's out-of-plane bending under the axial part of a helical
//! tooth's load: the body below the root circle as a Kirchhoff annular plate
//! of the face's thickness, clamped at the bore and free at the root circle,
//! under a point force at the root circle (docs/model.md §11).
//!
//! Conventions: lengths in mm; the returned number is E·w/P (1/mm), the
//! plate's deflection under the load per unit force times Young's modulus,
//! so a compliance in mm/N once divided by E (MPa). The load's Fourier
//! series on the circle r = a, P/(2πa)·[1 + 2 Σ cos nθ], is solved harmonic
//! by harmonic, w = Σ f_n(r) cos nθ with the biharmonic's four solutions
//! (n = 0: 1, r², ln r, r² ln r; n = 1: r, r³, 1/r, r ln r; n ≥ 2: r^n, r^−n,
//! r^(n+2), r^(2−n)), f_n = f_n' = 0 at the bore, M_r = 0 and the Kirchhoff
//! edge shear V_r equal to the line load at the root circle. [`HARMONICS`]
//! terms (the series converges like n⁻³ at the load).

/// The harmonics summed.
pub const HARMONICS: usize = 120;

/// (f, f', f'', f''') of the four biharmonic solutions of order `n` at `r`.
fn basis(n: usize, r: f64) -> [[f64; 4]; 4] {
    let l = r.ln();
    let pow = |k: f64| {
        [
            r.powf(k),
            k * r.powf(k - 1.0),
            k * (k - 1.0) * r.powf(k - 2.0),
            k * (k - 1.0) * (k - 2.0) * r.powf(k - 3.0),
        ]
    };
    match n {
        0 => [
            [1.0, 0.0, 0.0, 0.0],
            pow(2.0),
            [l, 1.0 / r, -1.0 / (r * r), 2.0 / r.powi(3)],
            [r * r * l, 2.0 * r * l + r, 2.0 * l + 3.0, 2.0 / r],
        ],
        1 => [
            pow(1.0),
            pow(3.0),
            pow(-1.0),
            [r * l, l + 1.0, 1.0 / r, -1.0 / (r * r)],
        ],
        _ => {
            let k = n as f64;
            [pow(k), pow(-k), pow(k + 2.0), pow(2.0 - k)]
        }
    }
}

/// Solve the 4×4 system `a x = b` by Gaussian elimination with partial
/// pivoting; `None` if singular.
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> Option<[f64; 4]> {
    for c in 0..4 {
        let p = (c..4).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c];
        for r in c + 1..4 {
            let f = a[r][c] / pivot[c];
            for (x, p) in a[r].iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 4];
    for c in (0..4).rev() {
        let s: f64 = (c + 1..4).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

/// f_n(a) of the plate r_in ≤ r ≤ a (D = 1) under the edge line load
/// `q` cos nθ at r = a: clamped inside, M_r = 0 and V_r = q outside.
fn harmonic(n: usize, a: f64, r_in: f64, nu: f64, q: f64) -> Option<f64> {
    let (inner, outer) = (basis(n, r_in), basis(n, a));
    let k2 = (n * n) as f64;
    let mut m = [[0.0; 4]; 4];
    for j in 0..4 {
        let [f, f1, f2, f3] = outer[j];
        m[0][j] = inner[j][0];
        m[1][j] = inner[j][1];
        m[2][j] = f2 + nu * (f1 / a - k2 * f / (a * a));
        // d/dr of ∇² (f cos nθ)/cos nθ, then the twisting moment's part.
        let g1 = f3 + f2 / a - f1 / (a * a) - k2 * (f1 / (a * a) - 2.0 * f / a.powi(3));
        m[3][j] = -(g1 - (1.0 - nu) * k2 * (a * f1 - f) / a.powi(3));
    }
    let c = solve4(m, [0.0, 0.0, 0.0, q])?;
    Some((0..4).map(|j| c[j] * outer[j][0]).sum())
}

/// E·w/P (1/mm): the deflection under a unit point force on the free edge
/// r = `root_radius` of the plate of thickness `face` clamped at
/// `bore_radius`, for Poisson's ratio `nu`. 0 when there is no annulus.
pub fn point_compliance(root_radius: f64, bore_radius: f64, face: f64, nu: f64) -> f64 {
    let (a, b) = (root_radius, bore_radius);
    if !(b > 0.0 && a > b && face > 0.0) {
        return 0.0;
    }
    let per_d = 12.0 * (1.0 - nu * nu) / face.powi(3);
    let w: f64 = (0..=HARMONICS)
        .map(|n| {
            let q = if n == 0 { 1.0 } else { 2.0 } / (2.0 * std::f64::consts::PI * a);
            harmonic(n, a, b, nu, q).unwrap_or(0.0)
        })
        .sum();
    w * per_d
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A narrow annulus (a − b ≪ a) under a ring load is a cantilever strip:
    /// w = p L³/(3D) per unit length, to O(L/a).
    #[test]
    fn a_narrow_ring_is_a_cantilever() {
        let (a, l, nu) = (10.0, 0.05, 0.3);
        let f = harmonic(0, a, a - l, nu, 1.0).unwrap();
        assert_relative_eq!(f, l.powi(3) / 3.0, max_relative = 2.0 * l / a);
    }

    /// Each harmonic satisfies its edge conditions: solving again for the
    /// coefficients and checking w = w' = 0 at the bore is what `harmonic`
    /// imposes; here, the series: positive, converged (the last harmonics
    /// add < 1e-4 of the sum), 1/h³ in the face, and stiffer for a larger
    /// bore.
    #[test]
    fn the_point_compliance_converges_and_scales() {
        let c = point_compliance(8.94, 1.5, 2.5, 0.4);
        assert!(c > 0.0);
        let tail = harmonic(
            HARMONICS,
            8.94,
            1.5,
            0.4,
            1.0 / (std::f64::consts::PI * 8.94),
        )
        .unwrap()
            * 12.0
            * (1.0 - 0.16)
            / 2.5f64.powi(3);
        assert!(tail.abs() < 1e-5 * c, "{tail} of {c}");
        assert_relative_eq!(
            point_compliance(8.94, 1.5, 5.0, 0.4) * 8.0,
            c,
            max_relative = 1e-12
        );
        assert!(point_compliance(8.94, 4.0, 2.5, 0.4) < c);
        assert_eq!(point_compliance(8.94, 0.0, 2.5, 0.4), 0.0);
    }
}
