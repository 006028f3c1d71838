//! ISO 6336-1:2019 Method B mesh stiffness (the cross-check of the
//! potential-energy result).
//!
//! Units: stiffness per unit face width in N/(mm·µm) (1 N/(mm·µm) = 1e9 N/m per
//! metre of width); loads per width in N/mm; angles in radians.
//!
//! q′ = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1 + C6 x2 + C7 x2/z_n2 + C8 x1² + C9 x2²,
//! c′_th = 1/q′, c′ = c′_th C_M C_R C_B cos β · [(F_t/b)/100]^0.25 (only when
//! F_t/b < 100 N/mm) · E/E_st (E = 2E1E2/(E1+E2), E_st = 206 000 MPa),
//! C_B = [1 + 0.5(1.2 − h_fP/m_n)][1 − 0.02(20° − α_Pn)], C_M = 0.8,
//! c_γα = c′(0.75 ε_α + 0.25), c_γβ = 0.85 c_γα. ISO excludes crossed axes:
//! there the result is an order-of-magnitude check only (`applicable = false`).

use serde::Serialize;

const C: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];
/// Reference modulus of steel in ISO 6336, MPa.
pub const E_STEEL: f64 = 206_000.0;

/// Inputs of Method B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso6336Input {
    /// Virtual teeth of member 1 and 2.
    pub zn: [f64; 2],
    /// Profile shifts.
    pub x: [f64; 2],
    /// Reference helix angle, rad.
    pub beta: f64,
    /// Basic rack dedendum h_fP/m_n.
    pub h_fp: f64,
    /// Basic rack pressure angle α_Pn, degrees.
    pub alpha_pn_deg: f64,
    /// Tangential load per face width F_t/b, N/mm (K_A = 1).
    pub load_per_width: f64,
    /// Transverse contact ratio.
    pub eps_alpha: f64,
    /// Young's moduli, MPa.
    pub e: [f64; 2],
    /// Face width, mm.
    pub face_width_mm: f64,
    /// Gear-blank factor C_R (1 for solid blanks).
    pub c_r: f64,
    /// Whether ISO 6336 applies (parallel axes).
    pub applicable: bool,
}

/// Method-B results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Iso6336 {
    /// q′, mm·µm/N.
    pub q_prime: f64,
    /// Theoretical single stiffness c′_th (steel), N/(mm·µm).
    pub c_prime_th: f64,
    /// Single stiffness c′ (all factors incl. material), N/(mm·µm).
    pub c_prime: f64,
    /// Mesh stiffness c_γα, N/(mm·µm).
    pub c_gamma_alpha: f64,
    /// Mesh stiffness c_γβ, N/(mm·µm).
    pub c_gamma_beta: f64,
    /// C_M.
    pub c_m: f64,
    /// C_R.
    pub c_r: f64,
    /// C_B.
    pub c_b: f64,
    /// Low-load factor [(F_t/b)/100]^0.25 (1 at ≥ 100 N/mm).
    pub low_load_factor: f64,
    /// F_t/b used, N/mm.
    pub load_per_width_n_per_mm: f64,
    /// E/E_st.
    pub material_factor: f64,
    /// c′·b, N/m.
    pub single_stiffness_n_per_m: f64,
    /// c_γα·b, N/m (compare with k_m).
    pub mesh_stiffness_n_per_m: f64,
    /// Face width used, mm.
    pub face_width_mm: f64,
    /// False for crossed axes (outside ISO 6336's scope).
    pub applicable: bool,
}

/// Evaluate Method B.
pub fn method_b(i: &Iso6336Input) -> Iso6336 {
    let [z1, z2] = i.zn;
    let [x1, x2] = i.x;
    let q = C[0]
        + C[1] / z1
        + C[2] / z2
        + C[3] * x1
        + C[4] * x1 / z1
        + C[5] * x2
        + C[6] * x2 / z2
        + C[7] * x1 * x1
        + C[8] * x2 * x2;
    let c_th = 1.0 / q;
    let c_m = 0.8;
    let c_b = (1.0 + 0.5 * (1.2 - i.h_fp)) * (1.0 - 0.02 * (20.0 - i.alpha_pn_deg));
    let low = if i.load_per_width < 100.0 {
        (i.load_per_width.max(0.0) / 100.0).powf(0.25)
    } else {
        1.0
    };
    let [e1, e2] = i.e;
    let e = 2.0 * e1 * e2 / (e1 + e2);
    let mat = e / E_STEEL;
    // Steel pairs (E within 2 % of E_st) are not rescaled, as in ISO.
    let mat = if (mat - 1.0).abs() < 0.02 { 1.0 } else { mat };
    let cp = c_th * c_m * i.c_r * c_b * i.beta.cos() * low * mat;
    let cga = cp * (0.75 * i.eps_alpha + 0.25);
    Iso6336 {
        q_prime: q,
        c_prime_th: c_th,
        c_prime: cp,
        c_gamma_alpha: cga,
        c_gamma_beta: 0.85 * cga,
        c_m,
        c_r: i.c_r,
        c_b,
        low_load_factor: low,
        load_per_width_n_per_mm: i.load_per_width,
        material_factor: mat,
        single_stiffness_n_per_m: cp * i.face_width_mm * 1e6,
        mesh_stiffness_n_per_m: cga * i.face_width_mm * 1e6,
        face_width_mm: i.face_width_mm,
        applicable: i.applicable,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// ISO/TR 6336-30 example 1 (m_n 8, α_n 20°, z 17/103, x 0.145/0, β 15.8°,
    /// b 100, basic rack D: h_fP* = 1.4, F_t = 127 352 N, steel). ε_α = 1.54909
    /// is the example's transverse contact ratio (its tip diameters are not part
    /// of our inputs; it is implied by c_γα/c′ = 0.75 ε_α + 0.25).
    #[test]
    fn iso_tr_6336_30_example_1() {
        let an = 20f64.to_radians();
        let b = 15.8f64.to_radians();
        let bb = (b.sin() * an.cos()).asin();
        let zn = |z: f64| z / (bb.cos().powi(2) * b.cos());
        let r = method_b(&Iso6336Input {
            zn: [zn(17.0), zn(103.0)],
            x: [0.145, 0.0],
            beta: b,
            h_fp: 1.4,
            alpha_pn_deg: 20.0,
            load_per_width: 127_352.0 / 100.0,
            eps_alpha: 1.54909,
            e: [206_000.0, 206_000.0],
            face_width_mm: 100.0,
            c_r: 1.0,
            applicable: true,
        });
        assert_relative_eq!(zn(17.0), 18.905, max_relative = 1e-4);
        assert_relative_eq!(zn(103.0), 114.543, max_relative = 1e-4);
        assert_relative_eq!(r.c_prime_th, 17.85584, max_relative = 1e-3);
        assert_relative_eq!(r.c_prime, 12.37047, max_relative = 1e-3);
        assert_relative_eq!(r.c_gamma_alpha, 17.46485, max_relative = 1e-3);
        assert_relative_eq!(r.c_gamma_beta, 14.84512, max_relative = 1e-3);
    }

    #[test]
    fn low_load_and_material_factors() {
        let base = Iso6336Input {
            zn: [30.0, 30.0],
            x: [0.0, 0.0],
            beta: 0.0,
            h_fp: 1.25,
            alpha_pn_deg: 20.0,
            load_per_width: 200.0,
            eps_alpha: 1.5,
            e: [206_000.0, 206_000.0],
            face_width_mm: 10.0,
            c_r: 1.0,
            applicable: true,
        };
        let full = method_b(&base);
        let low = method_b(&Iso6336Input {
            load_per_width: 6.25,
            ..base
        });
        assert_relative_eq!(low.c_prime / full.c_prime, 0.5, max_relative = 1e-12);
        let peek = method_b(&Iso6336Input {
            e: [209_000.0, 3_800.0],
            ..base
        });
        let e = 2.0 * 209_000.0 * 3_800.0 / 212_800.0;
        assert_relative_eq!(
            peek.c_prime / full.c_prime,
            e / E_STEEL,
            max_relative = 1e-12
        );
        assert_relative_eq!(full.c_b, 0.975, max_relative = 1e-12);
    }
}
