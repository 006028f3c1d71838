//! The effective loaded widths of a point-contact (crossed-pair) tooth: one
//! width for the tooth's own terms (bending, shear, axial) and one for the
//! body's (the fillet foundation), fitted to the built-in 3-D finite elements
//! (`gearscope_fe::solid_gear`); docs/model.md §11 ("The effective loaded width") says why two and how fitted.
//!
//! Conventions: lengths in mm. Inputs are those of one member at one contact:
//! the normal-section whole depth `H` (tip minus root of the section tooth),
//! the contact's height above the root `h`, the width `w_e` of the Hertz
//! ellipse projected on the tooth's generator (the source's Δ_b), the normal
//! module `m_n`, the face width `b`, the contact's axial position `z` from the
//! face z = 0, tan β_b and the bore radius `r_bore`. Each PEM compliance per unit width is divided by
//! its width (compliance = C'/w), as for the one-width models.
//!
//! The tooth: a cantilever plate spreads a point load over a width that grows
//! with the ellipse and the plate's depth and shrinks as the load nears the
//! clamped root,
//!   w_T = max((a_H·H + a_e·w_e)·tanh(a_h·h/H), w_e/2).
//! The body: the rim under the tooth as a string on an elastic foundation
//! along the face (a Pasternak foundation: the Green's function of
//! ℓ² u'' − u = −δ with free faces, u' = 0 at z = 0, b), loaded at the root
//! point below the contact, z_f = z − a_z·h·tan β_b (the helical tooth carries
//! the load down along its normal), with a decay length that saturates with
//! the face width measured in modules and shortens toward the root the more,
//! the larger the bore,
//!   ℓ = ℓ_∞·m_n·(1 − exp(−(b/(λ·m_n))²))·exp(−a_b·(r_bore/m_n)·(1 − h/H)),
//!   w_F = ℓ·sinh(b/ℓ) / (cosh(z_f/ℓ)·cosh((b − z_f)/ℓ)).
//! w_F → 2ℓ for a load far from both faces of a wide gear. The fit covers
//! faces of 5–20 m_n ([`FITTED_FACE_MODULES`]) and bores up to 20 m_n; below
//! 5 m_n the foundation keeps the fraction of the face it has at 5 m_n. Both
//! widths are capped at the tooth length.

/// The fitted coefficients: the output of `gearscope fe3d --fit-width --input
/// tests/data/fe3d` (least squares on the gear compliance of the source pair
/// and the 21 `fit-*` variants; docs/model.md §11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WidthLaw {
    /// a_H: tooth width per whole depth.
    pub per_depth: f64,
    /// a_e: tooth width per ellipse width.
    pub per_ellipse: f64,
    /// a_h: the root's narrowing, per h/H.
    pub root_rate: f64,
    /// ℓ_∞: the body's decay length of a wide face, in normal modules.
    pub decay_modules: f64,
    /// λ: the face width (in modules) over which ℓ saturates.
    pub saturation_modules: f64,
    /// a_z: the axial shift of the body's load point, per h·tan β_b.
    pub root_shift: f64,
    /// a_b: the shortening of ℓ toward the root, per bore radius in modules.
    pub bore_rate: f64,
}

/// The coefficients gearscope uses.
pub const FITTED: WidthLaw = WidthLaw {
    per_depth: 1.1,
    per_ellipse: 0.571,
    root_rate: 2.63,
    decay_modules: 5.28,
    saturation_modules: 5.32,
    root_shift: 0.537,
    bore_rate: 0.0236,
};

/// The coefficients of [`super::BodyModel::Torsion`]: the same law with the
/// body from mechanics ([`WidthLaw::widths_with_torsion`]: the annulus's
/// torsion over its own decay length, the web's bending), fitted by parts
/// (the tooth against the root-clamped FE, the body against the rest); the
/// output of `gearscope fe3d --fit-width --body-model torsion --input
/// tests/data/fe3d`.
pub const TORSION_FIT: WidthLaw = WidthLaw {
    per_depth: 1.14,
    per_ellipse: 0.464,
    root_rate: 3.25,
    decay_modules: 4.11,
    saturation_modules: 3.76,
    root_shift: 1.35,
    bore_rate: 0.0203,
};

/// One member at one contact (module docs for the symbols).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WidthInputs {
    /// H, mm.
    pub whole_depth: f64,
    /// h, mm (clamped to [0, H]).
    pub height_above_root: f64,
    /// w_e, mm.
    pub ellipse_width: f64,
    /// m_n, mm.
    pub normal_module: f64,
    /// b, mm.
    pub face_width: f64,
    /// z, mm from the face z = 0.
    pub axial_position: f64,
    /// tan β_b.
    pub tan_base_helix: f64,
    /// The tooth length b/cos β, mm: the cap of both widths.
    pub tooth_length: f64,
    /// r_bore, mm.
    pub bore_radius: f64,
    /// r_f, the transverse root radius (the annulus's outer radius), mm.
    pub root_radius: f64,
}

/// One gear contact for the fit (`gearscope_fe::width_fit`): the law's inputs
/// and the gear's compliances per unit width, µm/N·mm (from
/// [`super::gear_width_sample`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WidthSample {
    /// The law's inputs.
    pub inputs: WidthInputs,
    /// Bending + shear + axial per unit width.
    pub tooth_um_mm: f64,
    /// Foundation per unit width.
    pub foundation_um_mm: f64,
    /// The fraction of the foundation that is the annulus's torsion
    /// ([`super::components::annulus_torsion`]).
    pub torsion_share: f64,
    /// The web's bending over the foundation's E·L/k, 1/mm (see
    /// [`WidthLaw::widths_with_torsion`]).
    pub web_per_foundation: f64,
}

impl WidthSample {
    /// The gear's compliance under `law`, µm/N.
    pub fn compliance(&self, law: &WidthLaw) -> f64 {
        let (wt, wf) = law.widths(&self.inputs);
        self.tooth_um_mm / wt + self.foundation_um_mm / wf
    }

    /// The gear's compliance under `law` and the body model, µm/N.
    pub fn compliance_under(&self, law: &WidthLaw, body: super::BodyModel) -> f64 {
        let (tooth, body) = self.parts_under(law, body);
        tooth + body
    }

    /// The gear's (tooth, body) compliances under `law` and the body model,
    /// µm/N: what the 3-D FE clamped at the root circle, and bore-clamped
    /// minus root-clamped, measure.
    pub fn parts_under(&self, law: &WidthLaw, body: super::BodyModel) -> (f64, f64) {
        let (wt, wf) = match body {
            super::BodyModel::Fitted => law.widths(&self.inputs),
            super::BodyModel::Torsion => {
                law.widths_with_torsion(&self.inputs, self.torsion_share, self.web_per_foundation)
            }
        };
        (self.tooth_um_mm / wt, self.foundation_um_mm / wf)
    }
}

impl WidthLaw {
    /// The coefficients' names, in declaration order.
    pub const NAMES: [&'static str; 7] = [
        "per_depth",
        "per_ellipse",
        "root_rate",
        "decay_modules",
        "saturation_modules",
        "root_shift",
        "bore_rate",
    ];

    /// The seven coefficients in declaration order.
    pub fn to_array(&self) -> [f64; 7] {
        [
            self.per_depth,
            self.per_ellipse,
            self.root_rate,
            self.decay_modules,
            self.saturation_modules,
            self.root_shift,
            self.bore_rate,
        ]
    }

    /// The law of seven coefficients in declaration order.
    pub fn from_array(c: [f64; 7]) -> WidthLaw {
        WidthLaw {
            per_depth: c[0],
            per_ellipse: c[1],
            root_rate: c[2],
            decay_modules: c[3],
            saturation_modules: c[4],
            root_shift: c[5],
            bore_rate: c[6],
        }
    }

    /// (w_T, w_F), mm: the widths of the tooth's terms and of the foundation.
    pub fn widths(&self, x: &WidthInputs) -> (f64, f64) {
        let depth = x.whole_depth.max(1e-9);
        let h = x.height_above_root.min(depth).max(0.0);
        let w_t = (self.per_depth * depth + self.per_ellipse * x.ellipse_width)
            * (self.root_rate * h / depth).tanh();
        // Floor: half the ellipse (below every fitted point, w_T ≥ 0.8 w_e there),
        // so a contact at the root cannot divide by zero.
        let w_t = w_t.max(0.5 * x.ellipse_width);
        (
            cap(w_t, x.tooth_length),
            cap(self.foundation_width(x, h, depth), x.tooth_length),
        )
    }

    /// (w_T, w_B), mm, under [`super::BodyModel::Torsion`]: the body's width
    /// w_B = 1/(t/w_R + (1 − t)/w_F) for a foundation whose fraction `t` is
    /// the annulus's torsion and the rest local (over the string's w_F). The
    /// annulus's rotation spreads along the face as a string of its own
    /// decay length ([`torsion_decay`]): w_R is that string's width at the
    /// root point, in tooth length (× L/b); the whole tooth length for a
    /// solid or small-bore body, a few rim thicknesses for a thin rim. The
    /// web's bending, an absolute compliance E·δ_W (1/mm, [`super::web`]),
    /// adds `web_per_foundation` = E·δ_W/(E·L/k)_F to 1/w_B.
    pub fn widths_with_torsion(
        &self,
        x: &WidthInputs,
        torsion_share: f64,
        web_per_foundation: f64,
    ) -> (f64, f64) {
        let (w_t, w_f) = self.widths(x);
        let t = torsion_share.clamp(0.0, 1.0);
        let length = x.tooth_length.max(1e-9);
        let b = x.face_width.max(1e-9);
        let w_r = match torsion_decay(x.root_radius, x.bore_radius) {
            Some(ell) => {
                let h = x.height_above_root.min(x.whole_depth).max(0.0);
                let z = (x.axial_position - self.root_shift * h * x.tan_base_helix).clamp(0.0, b);
                cap(string_width(ell, b, z) * length / b, length)
            }
            None => length,
        };
        let inverse = t / w_r + (1.0 - t) / w_f + web_per_foundation.max(0.0);
        (w_t, cap(1.0 / inverse, length))
    }

    /// w_F, mm. Below the fitted faces (b < [`FITTED_FACE_MODULES`].0 · m_n)
    /// the law is evaluated at that edge and scaled with b: the foundation
    /// keeps the fraction of the face it carries there, so w_F → 0 like b
    /// (as `full-face` does), not like b² as the bare law would.
    fn foundation_width(&self, x: &WidthInputs, h: f64, depth: f64) -> f64 {
        let m = x.normal_module.max(1e-9);
        let b_min = FITTED_FACE_MODULES.0 * m;
        let (b, scale) = if x.face_width < b_min {
            (b_min, x.face_width.max(0.0) / b_min)
        } else {
            (x.face_width, 1.0)
        };
        let z_c = x.axial_position * b / x.face_width.max(1e-12);
        let saturated = 1.0 - (-(b / (self.saturation_modules * m)).powi(2)).exp();
        let toward_root = (-self.bore_rate * (x.bore_radius / m) * (1.0 - h / depth)).exp();
        let ell = (self.decay_modules * m * saturated * toward_root).max(1e-9);
        let z = (z_c - self.root_shift * h * x.tan_base_helix)
            .min(b)
            .max(0.0);
        scale * string_width(ell, b, z)
    }
}

/// The axial decay length of the annulus's rotation, mm (`None` for a solid
/// body: no bore, no decay). The rotation φ(ρ, z) of the annulus r_bore ≤ ρ
/// ≤ r_f under a torque at its rim, with the plane solution's radial shape
/// g(ρ) = (1/r_bore² − 1/ρ²)/(1/r_bore² − 1/r_f²) (Ritz): the in-plane shear
/// gives the rim a torsional spring 4πG/(1/r_bore² − 1/r_f²) per unit face,
/// the axial shear a string of stiffness 2πG ∫ ρ³ g² dρ, so
///   ℓ_R² = r_f² I/(2(h² − 1)),  I = (h⁴ − 1)/4 − (h² − 1) + ln h,  h = r_f/r_bore.
/// ℓ_R ≈ s/√3 for a thin rim of thickness s, ≈ 2 r_f for h = 6.
pub fn torsion_decay(root_radius: f64, bore_radius: f64) -> Option<f64> {
    if bore_radius <= 0.0 || root_radius <= bore_radius {
        return None;
    }
    let h = root_radius / bore_radius;
    let h2 = h * h;
    let i = (h2 * h2 - 1.0) / 4.0 - (h2 - 1.0) + h.ln();
    Some((root_radius * root_radius * i.max(0.0) / (2.0 * (h2 - 1.0))).sqrt())
}

/// The width under its cap (the tooth length), floored at 1e-9 mm; min then
/// max, not clamp, so a degenerate tooth length never panics.
fn cap(w: f64, length: f64) -> f64 {
    w.min(length).max(1e-9)
}

/// The face widths the law was fitted over, in normal modules (docs/model.md
/// §11): 5–20 m_n; outside, `stiffness` warns.
pub const FITTED_FACE_MODULES: (f64, f64) = (5.0, 20.0);
/// The largest bore the law was fitted with, in normal modules.
pub const FITTED_BORE_MODULES: f64 = 20.0;

/// Effective width ℓ·sinh(b/ℓ)/(cosh(z/ℓ)·cosh((b−z)/ℓ)) of a string on an
/// elastic foundation of length b with free ends, loaded at z: the load over
/// the deflection under it, per unit foundation stiffness. Written with
/// exponentials of non-positive arguments so a long face cannot overflow.
fn string_width(ell: f64, b: f64, z: f64) -> f64 {
    let (p, q) = (z / ell, (b - z) / ell);
    // sinh(p+q)/(cosh p cosh q) = 2(1 − e^{−2(p+q)}) / ((1 + e^{−2p})(1 + e^{−2q})).
    let num = 2.0 * (1.0 - (-2.0 * (p + q)).exp());
    let den = (1.0 + (-2.0 * p).exp()) * (1.0 + (-2.0 * q).exp());
    ell * num / den
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Closed forms of the string: a centred load gives 2ℓ tanh(b/2ℓ); a
    /// short string (b ≪ ℓ) carries the load over its whole length; a load
    /// at a free end of a long string, over ℓ.
    #[test]
    fn string_width_closed_forms() {
        let (ell, b) = (1.3, 2.5);
        assert_relative_eq!(
            string_width(ell, b, b / 2.0),
            2.0 * ell * (b / (2.0 * ell)).tanh(),
            max_relative = 1e-13
        );
        assert_relative_eq!(string_width(100.0, 0.5, 0.1), 0.5, max_relative = 1e-4);
        assert_relative_eq!(string_width(1.0, 60.0, 0.0), 1.0, max_relative = 1e-12);
        assert_relative_eq!(string_width(1.0, 60.0, 30.0), 2.0, max_relative = 1e-12);
        // Symmetric in z ↔ b − z.
        assert_relative_eq!(string_width(ell, b, 0.4), string_width(ell, b, b - 0.4));
    }

    /// The tooth width falls to its floor w_e/2 at the root and saturates at a_H·H + a_e·w_e
    /// near the tip; both widths are capped at the tooth length.
    #[test]
    fn tooth_width_limits_and_cap() {
        let x = WidthInputs {
            whole_depth: 0.675,
            height_above_root: 0.675,
            ellipse_width: 0.4,
            normal_module: 0.3,
            face_width: 2.5,
            axial_position: 1.25,
            tan_base_helix: 0.25,
            tooth_length: 2.59,
            bore_radius: 1.5,
            root_radius: 4.3,
        };
        let (wt, wf) = FITTED.widths(&x);
        let top = FITTED.per_depth * 0.675 + FITTED.per_ellipse * 0.4;
        assert_relative_eq!(wt, top * FITTED.root_rate.tanh(), max_relative = 1e-12);
        assert!(wf > 0.0 && wf < 2.5, "{wf}");
        let low = FITTED.widths(&WidthInputs {
            height_above_root: 0.0,
            ..x
        });
        assert_relative_eq!(low.0, 0.2);
        let short = FITTED.widths(&WidthInputs {
            tooth_length: 0.3,
            ..x
        });
        assert_eq!(short, (0.3, 0.3));
    }

    /// Below the fitted faces (5 m_n) the foundation width is the law's at
    /// 5 m_n scaled with b: linear in b, continuous at the edge.
    #[test]
    fn narrow_faces_scale_the_foundation_with_the_face() {
        let at = |b: f64| {
            FITTED
                .widths(&WidthInputs {
                    whole_depth: 0.675,
                    height_above_root: 0.4,
                    ellipse_width: 0.4,
                    normal_module: 0.3,
                    face_width: b,
                    axial_position: 0.5 * b,
                    tan_base_helix: 0.25,
                    tooth_length: 100.0,
                    bore_radius: 1.5,
                    root_radius: 4.3,
                })
                .1
        };
        let edge = FITTED_FACE_MODULES.0 * 0.3;
        assert_relative_eq!(at(edge * (1.0 - 1e-12)), at(edge), max_relative = 1e-9);
        assert_relative_eq!(at(0.1 * edge), 0.1 * at(edge), max_relative = 1e-12);
        assert_relative_eq!(at(0.01 * edge), 0.01 * at(edge), max_relative = 1e-12);
        // Within the box the width grows with the face and stays below it.
        let (w4, w6) = (at(4.0), at(6.0));
        assert!(w4 < w6 && w6 < 6.0, "{w4} {w6}");
    }

    /// The annulus's decay length: s/√3 for a thin rim of thickness s (the
    /// leading term of I = 4ε³/3 at h = 1 + ε), a direct evaluation at h = 6,
    /// none for a solid body.
    #[test]
    fn torsion_decay_limits() {
        let rf = 9.0;
        for s in [0.01, 0.05] {
            let ell = torsion_decay(rf, rf - s).unwrap();
            assert_relative_eq!(ell, s / 3f64.sqrt(), max_relative = 2.0 * s / rf);
        }
        let i = (1296.0 - 1.0) / 4.0 - 35.0 + 6f64.ln();
        assert_relative_eq!(
            torsion_decay(rf, 1.5).unwrap(),
            rf * (i / 70.0f64).sqrt(),
            max_relative = 1e-14
        );
        assert_eq!(torsion_decay(rf, 0.0), None);
    }
}
