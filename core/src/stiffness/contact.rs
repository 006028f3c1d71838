//! The tooth pairs in contact at one position of the mesh cycle and their
//! component stiffnesses ([`Components`]).
//!
//! Units: s (position along the path of contact) in mm from the start of
//! contact (driven tip); stiffness in N/m; E in MPa; widths in mm.
//!
//! **Parallel pairs** (spur/helical): the face width b = min(b1, b2) is cut into
//! N slices of width Δb = b/N; slice j (centre z_j) of tooth pair n sees its
//! contact at s = (t + n) p_b − z_j tan β_b (the helix phase shift
//! Δθ = z_j tan β_b / r_b expressed along the path) and contributes while
//! 0 ≤ s < g. Each slice is a spur tooth pair of width Δb in series (Hertz with
//! the contact-line length Δb/cos β_b); slices add in parallel.
//!
//! **Crossed worm–gear pair**: one contact point per tooth pair, at s = (t+n) p_bn.
//! Hertz curvatures are the involute-helicoid principal radii (the normal roll
//! lengths ρ1, ρ2 along the line of action), the flank generators crossing at
//! cos ψ = tan β_b1 tan β_b2 (Σ = 90°). The pair load is `load_n / pairs` (equal
//! sharing). The contact ellipse (Hamrock–Brewe) gives the Hertz length 2a for
//! the line models, the tangent stiffness for `point`, and — through
//! [`LoadWidth`] — the loaded tooth width Δb_i of each member. All N slices of a
//! point contact sit at the same contact point, so N does not change the
//! result for this pair (it is kept for the parallel case).

use super::components as c;
use super::geometry::{Derived, SectionGeometry};
use super::member::MemberContact;
use super::quadrature::WorkBudget;
use super::results::PairContact;
use super::terms::Components;
use super::{HertzModel, LoadWidth, MeshSettings, load_width};
use crate::gear::GearPair;

/// The components of one contact (N/m) in series: `kh` the Hertz stiffness,
/// `m` per member (contact, E, (tooth width, body width)).
fn components_of(kh: f64, m: [(&MemberContact, f64, (f64, f64)); 2]) -> Components {
    Components {
        hertz: kh,
        members: m.map(|(mc, e, w)| mc.stiffness(e, w)),
    }
}

/// One stiffness computation: the pair's geometry, moduli, settings and work bound.
pub(super) struct Ctx<'a> {
    pub d: &'a Derived,
    /// Young's moduli of both members, MPa.
    pub e: [f64; 2],
    nu: [f64; 2],
    e_star: f64,
    pub settings: &'a MeshSettings,
    work: &'a WorkBudget<'a>,
}

impl<'a> Ctx<'a> {
    pub fn new(
        d: &'a Derived,
        pair: &GearPair,
        settings: &'a MeshSettings,
        work: &'a WorkBudget<'a>,
    ) -> Self {
        let (m1, m2) = (&pair.driver.material, &pair.driven.material);
        Ctx {
            d,
            e: [m1.youngs_modulus_mpa, m2.youngs_modulus_mpa],
            nu: [m1.poisson_ratio, m2.poisson_ratio],
            e_star: c::effective_modulus(
                m1.youngs_modulus_mpa,
                m1.poisson_ratio,
                m2.youngs_modulus_mpa,
                m2.poisson_ratio,
            ),
            settings,
            work,
        }
    }

    fn secs(&self) -> (&SectionGeometry, &SectionGeometry) {
        (
            &self.d.geometry.driver.section,
            &self.d.geometry.driven.section,
        )
    }

    /// Both members at path position s.
    pub fn members(&self, s: f64) -> (MemberContact, MemberContact) {
        let (s1, s2) = self.secs();
        let an = self.d.geometry.working_pressure_angle_deg.to_radians();
        let rho1 = self.d.rho1_pitch + (s - self.d.s_pitch);
        let rho2 = self.d.rho2_start - s;
        let y_rack = (s - self.d.s_pitch) * an.sin();
        let model = self.settings.tooth_model;
        (
            MemberContact::at(model, self.work, s1, (rho1, y_rack), self.nu[0]),
            MemberContact::at(model, self.work, s2, (rho2, 0.0), self.nu[1]),
        )
    }

    fn pair_from_slices(
        &self,
        s_mid: f64,
        slices: &[Components],
        width2: (f64, f64),
        m: (&MemberContact, &MemberContact),
    ) -> PairContact {
        let mut sum = Components::default();
        let mut k = 0.0;
        for sl in slices {
            sum.add(sl);
            k += sl.series();
        }
        PairContact {
            path_mm: s_mid,
            radius_1: m.0.radius,
            radius_2: m.1.radius,
            slices_in_contact: slices.len(),
            loaded_width_mm: width2.0,
            foundation_width_mm: width2.1,
            components: sum,
            k,
        }
    }

    /// Parallel pair: tooth pairs in contact at cycle fraction t.
    pub fn parallel_at(&self, t: f64, warn_point: &mut bool) -> Vec<PairContact> {
        let g = &self.d.geometry;
        let n_sl = self.settings.slices;
        let dw = g.contact_width_mm / n_sl as f64;
        let pb = g.base_pitch_mm;
        let len = g.path_of_contact_mm;
        let shift = self.d.shift_per_mm;
        let span = g.contact_width_mm * shift;
        let n_lo = -((span / pb).ceil() as i64) - 1;
        let n_hi = (len / pb).ceil() as i64 + 1;
        let l_contact = dw / self.d.beta_b[1].cos();
        let kh = match self.settings.hertz {
            HertzModel::YangSun => c::hertz_yang_sun(self.e_star, l_contact),
            HertzModel::Source => c::hertz_source(self.e_star, l_contact),
            HertzModel::Point => {
                *warn_point = true;
                c::hertz_yang_sun(self.e_star, l_contact)
            }
        };
        let mut out = Vec::new();
        for n in n_lo..=n_hi {
            let mut slices = Vec::new();
            let mut mid: Option<(f64, MemberContact, MemberContact, f64)> = None;
            for j in 0..n_sl {
                let zj = (j as f64 + 0.5) * dw;
                let s = (t + n as f64) * pb - zj * shift;
                if !(0.0..len).contains(&s) {
                    continue;
                }
                let (m1, m2) = self.members(s);
                slices.push(components_of(
                    kh,
                    [(&m1, self.e[0], (dw, dw)), (&m2, self.e[1], (dw, dw))],
                ));
                let dist = (zj - 0.5 * g.contact_width_mm).abs();
                if mid.as_ref().is_none_or(|m| dist < m.3) {
                    mid = Some((s, m1, m2, dist));
                }
            }
            if let Some((s, m1, m2, _)) = mid {
                let w = slices.len() as f64 * dw;
                out.push(self.pair_from_slices(s, &slices, (w, w), (&m1, &m2)));
            }
        }
        out.sort_by(|a, b| a.path_mm.total_cmp(&b.path_mm));
        out
    }

    /// Crossed pair: one contact point per tooth pair.
    pub fn crossed_at(&self, t: f64) -> Vec<PairContact> {
        let g = &self.d.geometry;
        let pb = g.base_pitch_mm;
        let len = g.path_of_contact_mm;
        let mut ss = Vec::new();
        for n in -1..=((len / pb).ceil() as i64 + 1) {
            let s = (t + n as f64) * pb;
            if (0.0..len).contains(&s) {
                ss.push(s);
            }
        }
        let load = self.settings.load_n / ss.len().max(1) as f64;
        ss.iter().map(|&s| self.crossed_pair(s, load)).collect()
    }

    /// The Hertz point contact at path position `s` under `load` and the half
    /// extents of its ellipse along each member's generator.
    pub fn contact_ellipse(&self, s: f64, load: f64) -> (c::PointContact, [f64; 2]) {
        // Hertz curvature of the involute helicoids (principal radii = normal roll lengths).
        let rho1 = (self.d.rho1_pitch + (s - self.d.s_pitch)).max(1e-6);
        let rho2 = (self.d.rho2_start - s).max(1e-6);
        let (k1, k2) = (1.0 / rho1, 1.0 / rho2);
        let cpsi = (self.d.beta_b[0].tan() * self.d.beta_b[1].tan()).clamp(-1.0, 1.0);
        let spsi = (1.0 - cpsi * cpsi).sqrt();
        // K = k2 e2e2ᵀ + k1 e1e1ᵀ, e2 = (1, 0), e1 = (cos ψ, sin ψ).
        let (k11, k12, k22) = (k2 + k1 * cpsi * cpsi, k1 * cpsi * spsi, k1 * spsi * spsi);
        let tr = k11 + k22;
        let disc = ((k11 - k22).powi(2) / 4.0 + k12 * k12).sqrt();
        let (lmax, lmin) = (tr / 2.0 + disc, (tr / 2.0 - disc).max(1e-12));
        // Major axis along the eigenvector of λ_min.
        let (mx, my) = if k12.abs() > 1e-15 {
            (k12, lmin - k11)
        } else if k11 <= k22 {
            (1.0, 0.0)
        } else {
            (0.0, 1.0)
        };
        let nrm = (mx * mx + my * my).sqrt();
        let (mx, my) = (mx / nrm, my / nrm);
        let pc = c::hertz_point(load, lmax, lmin, self.e_star);
        let extent = |gx: f64, gy: f64| {
            let pm = gx * mx + gy * my;
            let pn = -gx * my + gy * mx;
            (pc.semi_major_mm.powi(2) * pm * pm + pc.semi_minor_mm.powi(2) * pn * pn).sqrt()
        };
        // Generators: g2 ⟂ e2, g1 ⟂ e1.
        (pc, [extent(-spsi, cpsi), extent(0.0, 1.0)])
    }

    /// The tooth lengths b/cos β of both members, mm.
    fn tooth_lengths(&self) -> [f64; 2] {
        let g = &self.d.geometry;
        [&g.driver, &g.driven].map(|m| m.face_width_mm / m.helix_angle_deg.to_radians().cos())
    }

    fn crossed_pair(&self, s: f64, load: f64) -> PairContact {
        let (m1, m2) = self.members(s);
        let (pc, half) = self.contact_ellipse(s, load);
        let hts = [m1.height_above_root, m2.height_above_root];
        let lengths = self.tooth_lengths();
        let w = |i: usize| match self.settings.load_width {
            LoadWidth::Ellipse => {
                let w = (2.0 * half[i]).min(lengths[i]);
                (w, w)
            }
            LoadWidth::Dispersed => {
                let w = (2.0 * half[i] + 2.0 * hts[i]).min(lengths[i]);
                (w, w)
            }
            LoadWidth::FullFace => (lengths[i], lengths[i]),
            LoadWidth::Effective => {
                load_width::FITTED.widths(&self.width_inputs(i, s, hts[i], 2.0 * half[i]))
            }
        };
        let (w1, w2) = (w(0), w(1));
        let l_h = 2.0 * pc.semi_major_mm;
        let kh = match self.settings.hertz {
            HertzModel::YangSun => c::hertz_yang_sun(self.e_star, l_h),
            HertzModel::Source => c::hertz_source(self.e_star, l_h),
            HertzModel::Point => pc.stiffness,
        };
        let n = self.settings.slices as f64;
        let per = |(t, f): (f64, f64)| (t / n, f / n);
        let one = components_of(
            kh / n,
            [(&m1, self.e[0], per(w1)), (&m2, self.e[1], per(w2))],
        );
        let slices = vec![one; self.settings.slices];
        self.pair_from_slices(s, &slices, w2, (&m1, &m2))
    }

    /// The [`LoadWidth::Effective`] law's inputs for member `i` (0 worm, 1
    /// gear) at path position `s`. The gear's contact sits on the line of
    /// action through the pitch point at mid-face (the 3-D FE's convention,
    /// `gearscope_fe::solid_gear`); the worm's, at the middle of its face.
    pub fn width_inputs(&self, i: usize, s: f64, h: f64, ellipse: f64) -> load_width::WidthInputs {
        let g = &self.d.geometry;
        let m = if i == 0 { &g.driver } else { &g.driven };
        let tooth = &m.section.tooth;
        let bb = self.d.beta_b[i];
        let length = self.tooth_lengths()[i];
        let z = if i == 0 {
            0.5 * m.face_width_mm
        } else {
            0.5 * m.face_width_mm - (s - self.d.s_pitch) * bb.sin()
        };
        load_width::WidthInputs {
            whole_depth: tooth.tip_radius_mm - tooth.root_radius_mm,
            height_above_root: h,
            ellipse_width: ellipse.min(length),
            normal_module: m.normal_module_mm,
            face_width: m.face_width_mm,
            axial_position: z,
            tan_base_helix: bb.tan(),
            tooth_length: length,
            bore_radius: m.bore_radius_mm,
        }
    }
}
