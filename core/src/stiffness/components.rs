//! Stiffness components of one tooth pair: Hertz contact, tooth bending, shear,
//! axial compression (improved potential energy method) and fillet foundation.
//!
//! Units and conventions:
//! - Tooth compliances are returned **dimensionless**, as `E·L·(1/k)`: divide by
//!   `E [Pa] · L [m]` to get a compliance in m/N (see [`to_stiffness`]). This
//!   keeps every formula free of unit factors and makes the 1/(E L) scaling
//!   explicit (tested).
//! - Angles in radians; lengths entering ratios (radii, heights) in mm.
//! - Tooth model (Tian 2004; Wu, Zuo & Parey 2008): a cantilever on the base
//!   circle, parametrised by the angle α of the base-circle tangent point; the
//!   contact point is at α = −α1, the base circle at α = α2. When the root circle
//!   lies below the base circle a constant-section block (half-thickness
//!   r_b sin α2) is added between r_f and r_b; when it lies above, the integral
//!   starts at α5 = α2 − √(r_f²/r_b² − 1) and there is no block.
//! - Hertz stiffnesses are returned in N/m directly (they need E* and L anyway).

use super::quadrature::{REL_TOL, WorkBudget, integrate};
use super::terms::{Term, Terms};
use super::tooth::{ToothKind, ToothProfile};

/// Dimensionless compliances `E·L/k` of one tooth (bending, shear, axial).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ToothCompliance {
    /// Bending.
    pub bending: f64,
    /// Shear.
    pub shear: f64,
    /// Axial compression.
    pub axial: f64,
}

impl ToothCompliance {
    fn add(self, o: ToothCompliance) -> ToothCompliance {
        ToothCompliance {
            bending: self.bending + o.bending,
            shear: self.shear + o.shear,
            axial: self.axial + o.axial,
        }
    }
}

/// Convert a dimensionless compliance `E·L/k` to a stiffness in N/m
/// (E in MPa, L in mm). The integrals are strictly positive; a non-positive
/// compliance (impossible in practice) maps to `f64::MAX`, never to ∞ or NaN.
pub fn to_stiffness(compliance: f64, e_mpa: f64, width_mm: f64) -> f64 {
    let el = e_mpa * 1e6 * width_mm * 1e-3; // N/m
    if compliance > 0.0 {
        el / compliance
    } else {
        f64::MAX
    }
}

/// Effective modulus E* with 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2 (same unit as E).
pub fn effective_modulus(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2)
}

/// Hertz line-contact stiffness, Yang & Sun (1985) generalised to two
/// materials: k_h = π L E*/2 (N/m for E* in MPa, L in mm). For one material it
/// is πEL/[4(1−ν²)].
pub fn hertz_yang_sun(e_star_mpa: f64, length_mm: f64) -> f64 {
    std::f64::consts::PI * e_star_mpa * 1e6 * length_mm * 1e-3 / 2.0
}

/// The source's literal reading, k_h = π L E*/8 (a quarter of Yang–Sun).
pub fn hertz_source(e_star_mpa: f64, length_mm: f64) -> f64 {
    hertz_yang_sun(e_star_mpa, length_mm) / 4.0
}

/// Hertz elliptical point contact (Hamrock & Brewe 1983 approximations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointContact {
    /// Semi-major axis a, mm (along the direction of the smaller relative curvature).
    pub semi_major_mm: f64,
    /// Semi-minor axis b, mm.
    pub semi_minor_mm: f64,
    /// Approach δ, mm.
    pub approach_mm: f64,
    /// Tangent stiffness dF/dδ = 3F/(2δ), N/m.
    pub stiffness: f64,
}

/// Point contact of two bodies whose relative curvature has principal values
/// `kappa_max ≥ kappa_min > 0` (1/mm), loaded by `load_n` (N), with E* in MPa.
/// Hamrock–Brewe: α_r = R_y/R_x, k = α_r^{2/π}, Ɛ = 1 + (π/2−1)/α_r,
/// F = π/2 + (π/2−1) ln α_r, 1/R = 1/R_x + 1/R_y, E' = 2E*;
/// a = (6k²ƐWR/(πE'))^{1/3}, b = (6ƐWR/(πkE'))^{1/3},
/// δ = F[(9/(2ƐR))(W/(πkE'))²]^{1/3}. Exact for circular contact.
pub fn hertz_point(load_n: f64, kappa_max: f64, kappa_min: f64, e_star_mpa: f64) -> PointContact {
    use std::f64::consts::{FRAC_PI_2, PI};
    let rx = 1.0 / kappa_max;
    let ry = 1.0 / kappa_min.max(1e-12 * kappa_max);
    let ar = (ry / rx).max(1.0);
    let k = ar.powf(2.0 / PI);
    let e_int = 1.0 + (FRAC_PI_2 - 1.0) / ar;
    let f_int = FRAC_PI_2 + (FRAC_PI_2 - 1.0) * ar.ln();
    let r = 1.0 / (kappa_max + 1.0 / ry);
    let ep = 2.0 * e_star_mpa;
    let w = load_n.max(0.0);
    let a = (6.0 * k * k * e_int * w * r / (PI * ep)).cbrt();
    let b = (6.0 * e_int * w * r / (PI * k * ep)).cbrt();
    let delta = f_int * ((9.0 / (2.0 * e_int * r)) * (w / (PI * k * ep)).powi(2)).cbrt();
    let stiffness = if delta > 0.0 {
        1.5 * w / delta * 1e3
    } else {
        0.0
    };
    PointContact {
        semi_major_mm: a,
        semi_minor_mm: b,
        approach_mm: delta,
        stiffness,
    }
}

/// Half tooth angle on the base circle, α2 = π/(2z) + 2x tan α0 / z + inv α0
/// (z may be a virtual, non-integer tooth count).
pub fn alpha2(z: f64, alpha0: f64, x: f64) -> f64 {
    std::f64::consts::PI / (2.0 * z) + 2.0 * x * alpha0.tan() / z + (alpha0.tan() - alpha0)
}

/// α1 = tan α_r − α2 for a contact at radius r (α_r = arccos(r_b/r)).
pub fn alpha1(r_b: f64, r: f64, alpha2: f64) -> f64 {
    let c = (r_b / r).clamp(-1.0, 1.0);
    c.acos().tan() - alpha2
}

/// The base-circle cantilever integrals from α = `lower` (= −α1) to `upper`
/// (α2, or α5 when the root lies above the base circle).
pub fn involute_integrals(
    work: &WorkBudget<'_>,
    alpha1: f64,
    alpha2: f64,
    upper: f64,
    nu: f64,
) -> ToothCompliance {
    let (s1, c1) = alpha1.sin_cos();
    let v = integrate(
        work,
        |a: f64| {
            let p = alpha2 - a;
            let (sa, ca) = a.sin_cos();
            let d = sa + p * ca;
            let m = 1.0 + c1 * (p * sa - ca);
            let pc = p * ca;
            [
                3.0 * m * m * pc / (2.0 * d * d * d),
                1.2 * (1.0 + nu) * pc * c1 * c1 / d,
                pc * s1 * s1 / (2.0 * d),
            ]
        },
        -alpha1,
        upper,
        REL_TOL,
    );
    ToothCompliance {
        bending: v[0],
        shear: v[1],
        axial: v[2],
    }
}

/// Block between the root circle r_f and the base circle r_b (r_f < r_b),
/// half-thickness r_b sin α2, α3 = arcsin(r_b sin α2 / r_f):
/// bending [(1 − (r_f/r_b) cos α1 cos α3)³ − (1 − cos α1 cos α2)³]/(2 cos α1 sin³α2),
/// shear 1.2(1+ν) cos²α1 (cos α2 − (r_f/r_b) cos α3)/sin α2,
/// axial sin²α1 (cos α2 − (r_f/r_b) cos α3)/(2 sin α2) — all × 1/(E L).
/// The ratio r_f/r_b carries the 1/r_b that one public code forgets.
pub fn block_terms(r_b: f64, r_f: f64, alpha1: f64, alpha2: f64, nu: f64) -> ToothCompliance {
    if r_f >= r_b {
        return ToothCompliance::default();
    }
    let ratio = r_f / r_b;
    let a3 = (alpha2.sin() / ratio).clamp(-1.0, 1.0).asin();
    let (s1, c1) = alpha1.sin_cos();
    let (s2, c2) = alpha2.sin_cos();
    let uf = 1.0 - ratio * c1 * a3.cos();
    let ub = 1.0 - c1 * c2;
    let len = c2 - ratio * a3.cos();
    ToothCompliance {
        bending: (uf.powi(3) - ub.powi(3)) / (2.0 * c1 * s2.powi(3)),
        shear: 1.2 * (1.0 + nu) * c1 * c1 * len / s2,
        axial: s1 * s1 * len / (2.0 * s2),
    }
}

/// Full tooth compliance of an involute tooth (cantilever + block or α5 start).
pub fn involute_tooth(
    work: &WorkBudget<'_>,
    r_b: f64,
    r_f: f64,
    alpha1: f64,
    alpha2: f64,
    nu: f64,
) -> ToothCompliance {
    if r_f <= r_b {
        involute_integrals(work, alpha1, alpha2, alpha2, nu)
            .add(block_terms(r_b, r_f, alpha1, alpha2, nu))
    } else {
        let a5 = alpha2 - ((r_f / r_b).powi(2) - 1.0).sqrt();
        if -alpha1 >= a5 {
            return ToothCompliance::default();
        }
        involute_integrals(work, alpha1, alpha2, a5, nu)
    }
}

/// Bending, shear and axial compliance of the real tooth `p` loaded at the
/// flank point of radius `r` (rack: height), integrated along the centre line
/// from the contact down to the fillet–root junction (Chaari et al. 2009's
/// beam over the real section): with the load line crossing the centre line
/// at x_L = x_c − h_c tan α1,
/// bending ∫ 3 cos²α1 (x_L − x)²/(2 h³) dx, shear ∫ 1.2(1+ν) cos²α1/h dx,
/// axial ∫ sin²α1/(2h) dx (all × 1/(E L)).
pub fn real_tooth(
    work: &WorkBudget<'_>,
    p: &ToothProfile,
    r: f64,
    nu: f64,
) -> (ToothCompliance, f64) {
    let (xc, hc, a1) = p.contact(r);
    let xl = xc - hc * a1.tan();
    let (s1, c1) = a1.sin_cos();
    let v = p.integrate_section(work, r, |x, h| {
        [
            1.5 * c1 * c1 * (xl - x).powi(2) / (h * h * h),
            1.2 * (1.0 + nu) * c1 * c1 / h,
            s1 * s1 / (2.0 * h),
        ]
    });
    (
        ToothCompliance {
            bending: v[0],
            shear: v[1],
            axial: v[2],
        },
        xl,
    )
}

/// A member's terms from its tooth's compliances and its foundation's (all
/// dimensionless `E·L/k`): the one place that says which formula is which
/// [`Term`].
pub fn member_terms(tooth: ToothCompliance, foundation: f64) -> Terms {
    Terms::from_fn(|t| match t {
        Term::Bending => tooth.bending,
        Term::Shear => tooth.shear,
        Term::Axial => tooth.axial,
        Term::Foundation => foundation,
    })
}

/// Where the load of a real-tooth contact at flank radius `r` (rack: height)
/// meets the tooth's root: α1, the load line's crossing of the centre line
/// above the root circle u_L/S_f, the contact's centre-line coordinate above
/// it u_c/S_f, with S_f the root chord (2 r_f θ_f; rack: 2 u_c).
pub fn root_lever(p: &ToothProfile, r: f64) -> (f64, f64, f64) {
    let (xc, hc, a1) = p.contact(r);
    let xl = xc - hc * a1.tan();
    let sf = match p.kind {
        ToothKind::Rack => 2.0 * p.root_half_width_mm,
        ToothKind::Gear => 2.0 * p.root_radius_mm * p.fillet_root_half_angle_rad,
    };
    (
        a1,
        (xl - p.root_radius_mm) / sf,
        (xc - p.root_radius_mm) / sf,
    )
}

/// The member compliance of the real tooth at flank radius `r` (rack:
/// height), dimensionless `E·L/k` per term: [`real_tooth`] with the FE-fitted
/// root correction ([`root_correction`], in the shear term) plus the
/// FE-fitted fillet foundation [`fitted_foundation`]. `h_f` = r_f/r_bore and
/// `theta_f` (the fillet–root junction's half angle) are clamped to the fit's
/// box ([`FIT_HF`], [`FIT_THETA`]).
pub fn member_compliance(
    work: &WorkBudget<'_>,
    p: &ToothProfile,
    r: f64,
    nu: f64,
    h_f: f64,
    theta_f: f64,
) -> Terms {
    let (mut tooth, _) = real_tooth(work, p, r, nu);
    let (a1, q_l, q_c) = root_lever(p, r);
    let (h_f, theta_f) = (
        h_f.clamp(FIT_HF.0, FIT_HF.1),
        theta_f.clamp(FIT_THETA.0, FIT_THETA.1),
    );
    // The correction is negative; it never takes more than 90 % of the shear.
    tooth.shear = (tooth.shear + root_correction(&FILLET_FIT, a1, theta_f)).max(0.1 * tooth.shear);
    member_terms(
        tooth,
        fitted_foundation(&FILLET_FIT, a1, q_l, q_c, h_f, theta_f),
    )
}

/// The part of the body's compliance that is the torsion of the annulus
/// between the bore (clamped) and the root circle (dimensionless, × 1/(E L)),
/// for a real gear tooth at flank radius `r`: the load's moment about the
/// axis, F·r_b, twists a plane annulus (inner radius a = r_f/h_f, outer r_f)
/// by φ = F r_b (1/a² − 1/r_f²)/(4π G L) (the shear flow τ = T/(2π ρ² L) of
/// an annulus in torsion, from the equilibrium of each ring), and the rotation moves
/// the centre-line point at x_c along the load direction (angle α1 to the
/// centre line's normal) by φ·x_c cos α1:
///   E L δ/F = (1 + ν)/(2π) · (h_f² − 1) · r_b x_c cos α1 / r_f².
/// Zero for a rack (no axis). `h_f` as the foundation uses it.
pub fn annulus_torsion(p: &ToothProfile, r: f64, nu: f64, h_f: f64) -> f64 {
    if p.kind == ToothKind::Rack {
        return 0.0;
    }
    let (xc, _, a1) = p.contact(r);
    let rf = p.root_radius_mm;
    (1.0 + nu) / (2.0 * std::f64::consts::PI)
        * (h_f * h_f - 1.0).max(0.0)
        * p.base_radius_mm
        * xc
        * a1.cos()
        / (rf * rf)
}

/// The thin rim's layer prefactor κ₀ of [`rim_factor`], κ = κ₀ (1 − ν)²/(1 − 2ν):
/// set on one 3-D FE gear (60 teeth, m_n 0.3 mm, PEEK, a rim of 2 m_n on a
/// rigid bore: `tests/data/fe3d/rim-z60-s2.csv`, the body's PEM/FE − 1
/// averaging zero over its heights; κ = 0.945 at ν = 0.4, the earlier
/// ν-free constant 0.95); the other thin rims of the grid are the check.
pub const RIM_LAYER: f64 = 0.525;

/// The factor on the body's local (non-torsion) compliance of a rim thinner
/// than the fit's box (h_f = r_f/r_bore < [`FIT_HF`].0) on a rigid bore: the
/// rim as an elastic layer of thickness s = r_f (1 − 1/h_f) under the root
/// chord S_f = 2 r_f θ_f, whose stiffness adds to the thick body's (a layer
/// bonded to a rigid base is a spring M S_f/s, M = E(1 − ν)/((1 + ν)(1 − 2ν))
/// the constrained (oedometric) modulus, in parallel with the plane-strain
/// footing ∝ E/(1 − ν²)), so
///   C(s) ∝ s/(s + κ S_f),  κ = κ₀ M(1 − ν²)/E = κ₀ (1 − ν)²/(1 − 2ν),
///   factor = C(s)/C(s at h_f = 1.5):
/// 1 at the box edge, 0 for a rim of no thickness, monotone and smooth in
/// between; the nearly incompressible layer (ν → ½) is the stiffer. 1 for a
/// solid shaft (`None`) and inside the box. ν is taken ≤ 0.49.
pub fn rim_factor(h_f: Option<f64>, theta_f: f64, nu: f64) -> f64 {
    let Some(h) = h_f else { return 1.0 };
    if h >= FIT_HF.0 {
        return 1.0;
    }
    let nu = nu.clamp(0.0, 0.49);
    let kappa = RIM_LAYER * (1.0 - nu).powi(2) / (1.0 - 2.0 * nu);
    let x = |h: f64| (1.0 - 1.0 / h.max(1.0)) / (2.0 * theta_f.max(1e-6));
    let c = |x: f64| x / (x + kappa);
    c(x(h)) / c(x(FIT_HF.0))
}

/// The factor on [`annulus_torsion`] (evaluated at the box edge h_f = 1.5)
/// that gives it at the real rim of a thinner body: (h_f² − 1)/(1.5² − 1),
/// the closed form holding for any annulus (1 inside the box and for a
/// solid shaft, 0 for a rim of no thickness).
pub fn rim_torsion_factor(h_f: Option<f64>) -> f64 {
    match h_f {
        Some(h) if h < FIT_HF.0 => (h * h - 1.0).max(0.0) / (FIT_HF.0 * FIT_HF.0 - 1.0),
        _ => 1.0,
    }
}

/// Coefficients of the real tooth's FE-fitted foundation and root correction
/// (see [`fitted_foundation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoundationFit {
    /// Rows L*, M*, P*, R* over the basis [`fit_basis`].
    pub body: [[f64; 6]; 4],
    /// Root correction c0 + c1 θ_f (× cos²α1).
    pub tooth: [f64; 2],
}

/// The basis of every fitted coefficient, Sainsot et al.'s (2004):
/// [1/θ_f², h_f², h_f/θ_f, 1/θ_f, h_f, 1].
pub fn fit_basis(h_f: f64, theta_f: f64) -> [f64; 6] {
    [
        1.0 / (theta_f * theta_f),
        h_f * h_f,
        h_f / theta_f,
        1.0 / theta_f,
        h_f,
        1.0,
    ]
}

/// The load terms of the fitted foundation, [cos²α1 q_L q_c,
/// cos²α1 (q_L + q_c)/2, cos²α1, sin²α1], multiplying L*, M*, P*, R*.
pub fn foundation_terms(alpha1: f64, q_l: f64, q_c: f64) -> [f64; 4] {
    let (s, c) = alpha1.sin_cos();
    [c * c * q_l * q_c, c * c * 0.5 * (q_l + q_c), c * c, s * s]
}

/// Sainsot-type fillet foundation fitted against the built-in FE's body part
/// (dimensionless, × 1/(E L)):
/// cos²α1 {L* q_L q_c + M* (q_L + q_c)/2 + P*} + R* sin²α1,
/// with q_L = u_L/S_f (the load line's crossing of the centre line, Sainsot's
/// u_f/S_f) and q_c = u_c/S_f (the centre-line point where the FE measures).
/// With q_c = q_L and R* = P* Q* it is Sainsot's form exactly; the product
/// q_L q_c is the work of the root rotation (caused by the moment at u_L) on
/// the measured point's lever u_c.
pub fn fitted_foundation(
    fit: &FoundationFit,
    alpha1: f64,
    q_l: f64,
    q_c: f64,
    h_f: f64,
    theta_f: f64,
) -> f64 {
    let phi = fit_basis(h_f, theta_f);
    let terms = foundation_terms(alpha1, q_l, q_c);
    terms
        .iter()
        .zip(&fit.body)
        .map(|(t, row)| t * row.iter().zip(&phi).map(|(a, b)| a * b).sum::<f64>())
        .sum()
}

/// The beam's root correction (dimensionless, negative): cos²α1 (c0 + c1 θ_f),
/// fitted against the built-in FE's tooth part (every node inside the root
/// circle clamped). The beam over the real section, clamped at the root chord,
/// is too compliant by this load-height independent amount.
pub fn root_correction(fit: &FoundationFit, alpha1: f64, theta_f: f64) -> f64 {
    alpha1.cos().powi(2) * (fit.tooth[0] + fit.tooth[1] * theta_f)
}

/// The fit of `gearscope fe --fit-foundation --input tests/data/fe-grid.csv`
/// (generated by `gearscope_fe::foundation_fit::rust_source`; the test
/// `fitted_table_is_the_fit_of_the_cached_grid` re-fits and compares).
pub const FILLET_FIT: FoundationFit = FoundationFit {
    body: [
        [
            8.0421686036e-3,
            -8.8999052374e-3,
            -2.9086497944e-2,
            -3.0154611336e-1,
            7.7631000924e-1,
            9.1628238168e0,
        ],
        [
            -2.1638922524e-3,
            6.9205486164e-2,
            -2.5603966830e-2,
            1.4281321795e-1,
            4.3481357985e-1,
            -6.9292403386e-1,
        ],
        [
            -8.0942815558e-4,
            1.3564043651e-1,
            -1.7982946706e-3,
            7.3577543515e-2,
            7.7262323968e-1,
            -1.3516570372e-1,
        ],
        [
            -1.3822377630e-3,
            -9.4787081312e-2,
            2.4565797356e-2,
            4.0362409582e-2,
            5.5768630282e-1,
            -1.4244702656e0,
        ],
    ],
    tooth: [-3.1365690939e-1, -5.2154672755e-1],
};

/// Validity box of [`FILLET_FIT`] in h_f = r_f/r_bore (the fit grid's).
pub const FIT_HF: (f64, f64) = (1.5, 6.0);
/// Validity box of [`FILLET_FIT`] in θ_f, rad (the fit grid's, rounded out).
pub const FIT_THETA: (f64, f64) = (0.03, 0.19);

/// Straight-sided rack tooth (the worm thread in its normal section) loaded at
/// height `y_c` above the pitch line; `y_root` < `y_c` is the root line,
/// `h0` the half thickness on the pitch line, α the flank angle:
/// h(y) = h0 − y tan α, M(y) = F[(y_c − y) cos α − h_c sin α];
/// bending ∫ M²/(F²·(2/3)h³) dy, shear ∫ 1.2(1+ν) cos²α/h dy, axial ∫ sin²α/(2h) dy.
pub fn rack_tooth(
    work: &WorkBudget<'_>,
    y_c: f64,
    y_root: f64,
    h0: f64,
    alpha: f64,
    nu: f64,
) -> ToothCompliance {
    let (sa, ca) = alpha.sin_cos();
    let t = alpha.tan();
    let hc = h0 - y_c * t;
    let v = integrate(
        work,
        |y: f64| {
            let h = h0 - y * t;
            let m = (y_c - y) * ca - hc * sa;
            [
                1.5 * m * m / (h * h * h),
                1.2 * (1.0 + nu) * ca * ca / h,
                sa * sa / (2.0 * h),
            ]
        },
        y_root,
        y_c,
        REL_TOL,
    );
    ToothCompliance {
        bending: v[0],
        shear: v[1],
        axial: v[2],
    }
}

/// Sainsot, Velex & Duverger (2004) coefficient table rows (A, B, C, D, E, F)
/// for L*, M*, P*, Q*.
const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Validity box of the Sainsot fit.
pub const SAINSOT_HF: (f64, f64) = (1.4, 7.0);
/// Validity box of the Sainsot fit (θ_f, rad).
pub const SAINSOT_THETA: (f64, f64) = (0.01, 0.12);

/// X* = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F for the four rows.
pub fn sainsot_coefficients(h_f: f64, theta_f: f64) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (o, r) in out.iter_mut().zip(SAINSOT.iter()) {
        *o = r[0] / (theta_f * theta_f)
            + r[1] * h_f * h_f
            + r[2] * h_f / theta_f
            + r[3] / theta_f
            + r[4] * h_f
            + r[5];
    }
    out
}

/// Fillet-foundation compliance (dimensionless, × 1/(E L)):
/// cos²α1 {L*(u_f/S_f)² + M*(u_f/S_f) + P*(1 + Q* tan²α1)}.
/// `h_f`, `theta_f` must already be inside the validity box (the caller clamps
/// and warns).
pub fn foundation(alpha1: f64, u_f: f64, s_f: f64, h_f: f64, theta_f: f64) -> f64 {
    let [l, m, p, q] = sainsot_coefficients(h_f, theta_f);
    let r = u_f / s_f;
    let c = alpha1.cos();
    c * c * (l * r * r + m * r + p * (1.0 + q * alpha1.tan().powi(2)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    #[test]
    fn hertz_one_material_is_yang_sun() {
        let (e, nu, l) = (2.068e5, 0.3, 20.0);
        let es = effective_modulus(e, nu, e, nu);
        let expect = PI * e * 1e6 * l * 1e-3 / (4.0 * (1.0 - nu * nu));
        assert_relative_eq!(hertz_yang_sun(es, l), expect, max_relative = 1e-14);
        assert_relative_eq!(hertz_source(es, l), expect / 4.0, max_relative = 1e-14);
    }

    #[test]
    fn hertz_two_materials() {
        // Steel / PEEK of the source.
        let es = effective_modulus(2.09e5, 0.269, 3.8e3, 0.4);
        let hand = 1.0 / ((1.0 - 0.269f64.powi(2)) / 2.09e5 + (1.0 - 0.16) / 3.8e3);
        assert_relative_eq!(es, hand, max_relative = 1e-14);
        assert_relative_eq!(es, 4435.0, max_relative = 1e-3);
        // k = π L E*/2 for L = 1 mm: π·4435e6·1e-3/2.
        assert_relative_eq!(
            hertz_yang_sun(es, 1.0),
            PI * es * 1e3 / 2.0,
            max_relative = 1e-14
        );
    }

    #[test]
    fn point_contact_circular_is_exact_hertz() {
        // Two equal spheres R1 = R2 = 10 mm: R_hertz = 5 mm, curvatures 0.2 + ... sum 0.2 each direction.
        let (w, es) = (100.0, 1.0e5);
        let kappa = 1.0 / 10.0 + 1.0 / 10.0;
        let pc = hertz_point(w, kappa, kappa, es);
        let rh = 1.0 / kappa;
        let a = (3.0 * w * rh / (4.0 * es)).cbrt();
        let d = (9.0 * w * w / (16.0 * rh * es * es)).cbrt();
        assert_relative_eq!(pc.semi_major_mm, a, max_relative = 1e-12);
        assert_relative_eq!(pc.semi_minor_mm, a, max_relative = 1e-12);
        assert_relative_eq!(pc.approach_mm, d, max_relative = 1e-12);
        // Tangent stiffness is the derivative of the load-approach law.
        let h = 1e-3;
        let d1 = hertz_point(w * (1.0 + h), kappa, kappa, es).approach_mm;
        let d0 = hertz_point(w * (1.0 - h), kappa, kappa, es).approach_mm;
        let kt = 2.0 * h * w / ((d1 - d0) * 1e-3);
        assert_relative_eq!(pc.stiffness, kt, max_relative = 1e-5);
    }

    #[test]
    fn point_contact_elliptic_load_scaling() {
        let p1 = hertz_point(10.0, 0.7, 0.17, 4435.0);
        let p8 = hertz_point(80.0, 0.7, 0.17, 4435.0);
        assert!(p1.semi_major_mm > p1.semi_minor_mm);
        assert_relative_eq!(p8.approach_mm / p1.approach_mm, 4.0, max_relative = 1e-12);
        assert_relative_eq!(p8.stiffness / p1.stiffness, 2.0, max_relative = 1e-12);
    }

    #[test]
    fn alpha_geometry_hand_values() {
        // z = 20, α0 = 20°, x = 0: α2 = π/40 + inv 20° = 0.0785398 + 0.0149044.
        let a0 = 20f64.to_radians();
        let a2 = alpha2(20.0, a0, 0.0);
        assert_relative_eq!(a2, 0.093_444_2, max_relative = 1e-6);
        // At the pitch circle α_r = α0 so α1 = tan α0 − α2 = 0.3639702 − 0.0934442.
        let r = 20.0;
        let rb = r * a0.cos();
        assert_relative_eq!(alpha1(rb, r, a2), 0.270_526_0, max_relative = 1e-6);
        // At the base circle α1 = −α2.
        assert_relative_eq!(alpha1(rb, rb, a2), -a2, epsilon = 1e-12);
    }

    #[test]
    fn block_terms_match_beam_quadrature() {
        // Constant section h = r_b sin α2 between x = r_f cos α3 and r_b cos α2 along the
        // centreline: bending ∫ 3 r_b²(1 − x cos α1/r_b)²/(2 h³) dx etc. (units: mm cancel).
        let (rb, rf, a1, a2, nu) = (18.79, 17.5, 0.27, 0.0934, 0.3);
        let b = block_terms(rb, rf, a1, a2, nu);
        let h = rb * a2.sin();
        let a3 = (rb * a2.sin() / rf).asin();
        let (x0, x1) = (rf * a3.cos(), rb * a2.cos());
        let q = integrate(
            &WorkBudget::unguarded(),
            |x: f64| {
                let m = rb - x * a1.cos();
                [
                    1.5 * m * m / h.powi(3),
                    1.2 * (1.0 + nu) * a1.cos().powi(2) / h,
                    a1.sin().powi(2) / (2.0 * h),
                ]
            },
            x0,
            x1,
            1e-12,
        );
        assert_relative_eq!(b.bending, q[0], max_relative = 1e-10);
        assert_relative_eq!(b.shear, q[1], max_relative = 1e-10);
        assert_relative_eq!(b.axial, q[2], max_relative = 1e-10);
        // Dimension check: scaling every length by 10 leaves the dimensionless
        // compliances unchanged, so k = E L / c scales with L (and with E).
        let b10 = block_terms(10.0 * rb, 10.0 * rf, a1, a2, nu);
        assert_relative_eq!(b10.shear, b.shear, max_relative = 1e-12);
        assert_relative_eq!(b10.bending, b.bending, max_relative = 1e-12);
        let k1 = to_stiffness(b.shear, 2e5, 20.0);
        assert_relative_eq!(
            to_stiffness(b.shear, 4e5, 20.0),
            2.0 * k1,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            to_stiffness(b.shear, 2e5, 60.0),
            3.0 * k1,
            max_relative = 1e-14
        );
        // No block when the root is above the base circle.
        assert_eq!(
            block_terms(10.0, 10.5, a1, a2, nu),
            ToothCompliance::default()
        );
    }

    #[test]
    fn involute_integrals_converge_and_match_fixed_panels() {
        let (a1, a2, nu) = (0.27, 0.0934, 0.3);
        let c = involute_integrals(&WorkBudget::unguarded(), a1, a2, a2, nu);
        let f = |a: f64| {
            let p = a2 - a;
            let d = a.sin() + p * a.cos();
            let m = 1.0 + a1.cos() * (p * a.sin() - a.cos());
            [3.0 * m * m * p * a.cos() / (2.0 * d.powi(3))]
        };
        let n8 = super::super::quadrature::fixed_panels(&f, -a1, a2, 8)[0];
        let n16 = super::super::quadrature::fixed_panels(&f, -a1, a2, 16)[0];
        assert!(((n8 - n16) / n16).abs() < 1e-10);
        assert_relative_eq!(c.bending, n16, max_relative = 1e-9);
        assert!(c.bending > 0.0 && c.shear > 0.0 && c.axial > 0.0);
    }

    #[test]
    fn rack_shear_axial_closed_form() {
        // ∫ dy/(h0 − y t) = ln(h(y_root)/h(y_c))/t.
        let (h0, al, nu) = (0.4712, 20f64.to_radians(), 0.3);
        let (yc, yr) = (0.5, -1.25);
        let t = al.tan();
        let lnr = ((h0 - yr * t) / (h0 - yc * t)).ln() / t;
        let c = rack_tooth(&WorkBudget::unguarded(), yc, yr, h0, al, nu);
        assert_relative_eq!(
            c.shear,
            1.2 * (1.0 + nu) * al.cos().powi(2) * lnr,
            max_relative = 1e-10
        );
        assert_relative_eq!(c.axial, al.sin().powi(2) * lnr / 2.0, max_relative = 1e-10);
        // Straight beam limit (α → 0): bending = ∫ 1.5 (y_c−y)²/h0³ = 0.5 (y_c−y_r)³/h0³.
        let c0 = rack_tooth(&WorkBudget::unguarded(), yc, yr, h0, 0.0, nu);
        assert_relative_eq!(
            c0.bending,
            0.5 * (yc - yr).powi(3) / h0.powi(3),
            max_relative = 1e-10
        );
    }

    /// The annulus's torsion: zero without a rim (h_f = 1), growing like
    /// h_f² − 1, and the rotation's lever is the load direction's distance
    /// from the axis at the centre-line point, x_c cos α1 = r_b + h_c sin α1
    /// (the load line is tangent to the base circle).
    #[test]
    fn annulus_torsion_scales_with_the_rim_and_the_base_circle() {
        use crate::stiffness::tooth::{Cutter, ToothProfile};
        let cutter = Cutter {
            module_mm: 2.0,
            alpha: 20f64.to_radians(),
            addendum: 1.0,
            dedendum: 1.25,
            tip_radius: 0.38,
            shift: 0.0,
        };
        let p = ToothProfile::gear(40.0, &cutter, "driven").unwrap();
        let nu = 0.3;
        for r in [38.5, 39.5, 40.5, 41.5] {
            assert_eq!(annulus_torsion(&p, r, nu, 1.0), 0.0);
            let t3 = annulus_torsion(&p, r, nu, 3.0);
            assert_relative_eq!(
                annulus_torsion(&p, r, nu, 6.0) / t3,
                35.0 / 8.0,
                max_relative = 1e-12
            );
            let (xc, hc, a1) = p.contact(r);
            let rb = p.base_radius_mm;
            assert_relative_eq!(xc * a1.cos() - hc * a1.sin(), rb, max_relative = 1e-9);
            let rf = p.root_radius_mm;
            let want = (1.0 + nu) / (2.0 * PI) * 8.0 * rb * (rb + hc * a1.sin()) / (rf * rf);
            assert_relative_eq!(t3, want, max_relative = 1e-9);
        }
    }

    /// The rim factor: 1 at and beyond the box edge and for a solid shaft, 0
    /// for a rim of no thickness, increasing in between; a rim of the more
    /// nearly incompressible material is the stiffer, and for a thin rim
    /// (s ≪ κ S_f) it is linear in s, with the slope (x₁.₅ + κ)/(κ x₁.₅).
    /// The torsion's factor: (h_f² − 1)/1.25 below the box, 1 inside.
    #[test]
    fn rim_factor_is_monotone_between_no_rim_and_the_box_edge() {
        assert_eq!(rim_factor(None, 0.05, 0.4), 1.0);
        assert_eq!(rim_factor(Some(2.0), 0.05, 0.4), 1.0);
        assert_relative_eq!(
            rim_factor(Some(FIT_HF.0 - 1e-12), 0.05, 0.4),
            1.0,
            max_relative = 1e-9
        );
        assert_eq!(rim_factor(Some(1.0), 0.05, 0.4), 0.0);
        let mut last = 0.0;
        for i in 1..=50 {
            let f = rim_factor(Some(1.0 + 0.01 * i as f64), 0.05, 0.4);
            assert!(f > last && f <= 1.0, "{i}: {f}");
            let steel = rim_factor(Some(1.0 + 0.01 * i as f64), 0.05, 0.27);
            assert!(steel > f || (i == 50 && steel == f), "{i}: {steel} {f}");
            last = f;
        }
        // Thin: f → x (x₁.₅ + κ)/(κ x₁.₅), x = (1 − 1/h_f)/(2θ_f), κ = κ₀(1 − ν)²/(1 − 2ν).
        let (h, theta) = (1.0 + 1e-9, 0.05);
        let x = |h: f64| (1.0 - 1.0 / h) / (2.0 * theta);
        for nu in [0.27, 0.4] {
            let kappa = RIM_LAYER * (1.0 - nu) * (1.0 - nu) / (1.0 - 2.0 * nu);
            let want = x(h) * (x(FIT_HF.0) + kappa) / (kappa * x(FIT_HF.0));
            assert_relative_eq!(rim_factor(Some(h), theta, nu), want, max_relative = 1e-6);
        }
        assert_eq!(rim_torsion_factor(None), 1.0);
        assert_eq!(rim_torsion_factor(Some(3.0)), 1.0);
        assert_relative_eq!(
            rim_torsion_factor(Some(1.2)),
            0.44 / 1.25,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            rim_torsion_factor(Some(FIT_HF.0 - 1e-12)),
            1.0,
            max_relative = 1e-9
        );
    }

    #[test]
    fn sainsot_hand_value() {
        // h_f = 2, θ_f = 0.1: L* = −5.574e-3 − 7.9944e-3 − 4.603e-3 + 0.047702 + 0.0542 + 6.8045.
        let [l, ..] = sainsot_coefficients(2.0, 0.1);
        assert_relative_eq!(l, 6.888_23, max_relative = 1e-5);
        let kf = foundation(0.0, 0.0, 1.0, 2.0, 0.1);
        let [_, _, p, _] = sainsot_coefficients(2.0, 0.1);
        assert_relative_eq!(kf, p, max_relative = 1e-14);
    }
}
