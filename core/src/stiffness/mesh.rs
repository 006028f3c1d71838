//! Mesh model: slicing, contact along the path, the stiffness curve over one
//! mesh cycle, its Fourier fit and the component breakdown.
//!
//! Units: s (position along the path of contact) in mm from the start of
//! contact (driven tip); stiffness in N/m; `position` in fractions of a cycle.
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
//!
//! Fourier: k_m = mean over the M samples; a_n, b_n = (2/M) Σ k cos/sin(2πn·pos);
//! amplitude_n = √(a_n²+b_n²)/k_m, phase φ_n = atan2(−b_n, a_n).

use super::components::{self as c, ToothCompliance};
use super::geometry::{self, Derived, SectionGeometry, SectionKind};
use super::iso6336::{self, Iso6336, Iso6336Input};
use super::quadrature::WorkBudget;
use super::{GeometryError, HertzModel, LoadWidth, MeshSettings, ToothModel, load_width};
use crate::gear::{GearPair, PairKind};
use serde::Serialize;
use std::f64::consts::PI;

/// One harmonic of the stiffness curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Harmonic {
    /// Order (multiple of the mesh frequency).
    pub order: usize,
    /// Amplitude relative to k_m.
    pub amplitude: f64,
    /// Phase φ_n, rad: k ≈ k_m[1 + Σ amplitude cos(2π n pos + φ_n)].
    pub phase: f64,
}

/// One tooth pair in contact at a position.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairContact {
    /// Contact position on the path (central contacting slice), mm from the start.
    pub path_mm: f64,
    /// Contact radius on member 1 in its evaluation section, mm.
    pub radius_1: f64,
    /// Contact radius on member 2 in its evaluation section, mm.
    pub radius_2: f64,
    /// Slices in contact.
    pub slices_in_contact: usize,
    /// Loaded width on member 2 (sum over contacting slices), mm.
    pub loaded_width_mm: f64,
    /// Width over which the gear's fillet foundation carries the load, mm:
    /// the loaded width, except under [`super::LoadWidth::Effective`].
    pub foundation_width_mm: f64,
    /// Hertz stiffness (sum over slices), N/m.
    pub hertz: f64,
    /// Bending, member 1, N/m.
    pub bending_1: f64,
    /// Shear, member 1, N/m.
    pub shear_1: f64,
    /// Axial compression, member 1, N/m.
    pub axial_1: f64,
    /// Fillet foundation, member 1, N/m.
    pub foundation_1: f64,
    /// Bending, member 2, N/m.
    pub bending_2: f64,
    /// Shear, member 2, N/m.
    pub shear_2: f64,
    /// Axial compression, member 2, N/m.
    pub axial_2: f64,
    /// Fillet foundation, member 2, N/m.
    pub foundation_2: f64,
    /// Pair stiffness (slices in parallel, each a series chain), N/m.
    pub k: f64,
}

/// One sample of the curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Fraction of the mesh cycle in [0, 1).
    pub position: f64,
    /// Total mesh stiffness, N/m.
    pub k: f64,
    /// Pairs in contact.
    pub pairs: Vec<PairContact>,
}

/// Mean share of each component in the pair compliance, averaged over every
/// (position, pair) sample; the nine shares sum to 1.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Breakdown {
    /// Hertz.
    pub hertz: f64,
    /// Bending 1.
    pub bending_1: f64,
    /// Shear 1.
    pub shear_1: f64,
    /// Axial 1.
    pub axial_1: f64,
    /// Foundation 1.
    pub foundation_1: f64,
    /// Bending 2.
    pub bending_2: f64,
    /// Shear 2.
    pub shear_2: f64,
    /// Axial 2.
    pub axial_2: f64,
    /// Foundation 2.
    pub foundation_2: f64,
    /// Member 1 total (bending + shear + axial + foundation).
    pub member_1: f64,
    /// Member 2 total.
    pub member_2: f64,
}

/// The result of [`super::mesh_stiffness`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshStiffness {
    /// Mean mesh stiffness k_m, N/m.
    pub km: f64,
    /// First-harmonic amplitude relative to k_m.
    pub k1: f64,
    /// First-harmonic phase φ, rad.
    pub phi: f64,
    /// Orders 1..=8.
    pub harmonics: Vec<Harmonic>,
    /// ε_α.
    pub contact_ratio: f64,
    /// ε_β.
    pub overlap_ratio: f64,
    /// Mean k over positions with exactly one pair in contact, N/m (0 if none; warned).
    pub single_tooth: f64,
    /// Mean k over positions with exactly two pairs, N/m (0 if none; warned).
    pub double_tooth: f64,
    /// Minimum of k over the cycle, N/m.
    pub k_min: f64,
    /// Maximum of k over the cycle, N/m.
    pub k_max: f64,
    /// Mean number of pairs in contact.
    pub mean_pairs: f64,
    /// ISO 6336-1 Method B.
    pub iso6336: Iso6336,
    /// Settings used.
    pub settings: MeshSettings,
    /// Geometry.
    pub geometry: PairGeometry,
    /// Mean compliance shares.
    pub breakdown: Breakdown,
    /// The curve (M points).
    pub curve: Vec<CurvePoint>,
    /// Warnings (fit ranges, fallbacks).
    pub warnings: Vec<String>,
}

pub use super::geometry::PairGeometry;

/// Compliance data of one member at one contact.
struct MemberContact {
    tooth: ToothCompliance,
    foundation: f64,
    radius: f64,
    height_above_root: f64,
}

/// One member at a contact with the real tooth (`ToothModel::Fillet`, see
/// [`c::member_compliance`]); the contact is kept on the active flank (above
/// the form radius, below the tip).
fn member_at_fillet(
    work: &WorkBudget<'_>,
    sec: &SectionGeometry,
    rho: f64,
    y_rack: f64,
    nu: f64,
) -> MemberContact {
    let p = &sec.tooth;
    let (r, radius) = if sec.kind == SectionKind::Rack {
        let y = y_rack.clamp(p.form_radius_mm, p.tip_radius_mm);
        (y, sec.pitch_radius_mm + y)
    } else {
        let rb = p.base_radius_mm;
        let rho_tip = (p.tip_radius_mm.powi(2) - rb * rb).sqrt();
        let r = (rb * rb + rho.clamp(1e-9, rho_tip).powi(2))
            .sqrt()
            .max(p.form_radius_mm);
        (r, r)
    };
    let mc = c::member_compliance(work, p, r, nu, sec.h_f, sec.theta_f_fillet_rad);
    MemberContact {
        tooth: mc.tooth,
        foundation: mc.foundation,
        radius,
        height_above_root: r - p.root_radius_mm,
    }
}

fn member_at(
    work: &WorkBudget<'_>,
    sec: &SectionGeometry,
    rho: f64,
    y_rack: f64,
    nu: f64,
) -> MemberContact {
    if sec.kind == SectionKind::Rack {
        let an = sec.pressure_angle_deg.to_radians();
        let t = an.tan();
        let y_tip = sec.tip_radius_mm - sec.pitch_radius_mm;
        let y = y_rack.clamp(sec.rack_root_mm + 1e-9, y_tip);
        let h0 = sec.rack_half_thickness_mm;
        let tooth = c::rack_tooth(work, y, sec.rack_root_mm, h0, an, nu);
        let hc = h0 - y * t;
        let yi = y - hc * t;
        let uf = yi - sec.rack_root_mm;
        let sf = 2.0 * (h0 - sec.rack_root_mm * t);
        MemberContact {
            tooth,
            foundation: c::foundation(an, uf, sf, sec.h_f, sec.theta_f_used_rad),
            radius: sec.pitch_radius_mm + y,
            height_above_root: y - sec.rack_root_mm,
        }
    } else {
        let rb = sec.base_radius_mm;
        let rho_tip = (sec.tip_radius_mm.powi(2) - rb * rb).sqrt();
        let rho = rho.clamp(1e-9, rho_tip);
        let r = (rb * rb + rho * rho).sqrt();
        let a2 = sec.alpha2_rad;
        let a1 = rho / rb - a2;
        let rf = sec.root_radius_mm;
        let tooth = c::involute_tooth(work, rb, rf, a1, a2, nu);
        let uf = rb / a1.cos() - rf;
        let sf = 2.0 * rf * sec.theta_f_rad;
        MemberContact {
            tooth,
            foundation: c::foundation(a1, uf, sf, sec.h_f, sec.theta_f_used_rad),
            radius: r,
            height_above_root: r - rf,
        }
    }
}

/// The nine component stiffnesses of one contact (N/m), in series.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Components {
    /// Hertz.
    pub hertz: f64,
    /// Bending, shear, axial, foundation of member 1.
    pub member_1: [f64; 4],
    /// Bending, shear, axial, foundation of member 2.
    pub member_2: [f64; 4],
}

impl Components {
    /// `m`: per member, (contact, E, (tooth width, foundation width)).
    fn of(kh: f64, m: [(&MemberContact, f64, (f64, f64)); 2]) -> Components {
        let k = |mc: &MemberContact, e: f64, (wt, wf): (f64, f64)| {
            [
                c::to_stiffness(mc.tooth.bending, e, wt),
                c::to_stiffness(mc.tooth.shear, e, wt),
                c::to_stiffness(mc.tooth.axial, e, wt),
                c::to_stiffness(mc.foundation, e, wf),
            ]
        };
        Components {
            hertz: kh,
            member_1: k(m[0].0, m[0].1, m[0].2),
            member_2: k(m[1].0, m[1].1, m[1].2),
        }
    }

    /// All nine values, Hertz first.
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        std::iter::once(self.hertz)
            .chain(self.member_1.iter().copied())
            .chain(self.member_2.iter().copied())
    }

    /// Series stiffness 1/Σ(1/k).
    fn series(&self) -> f64 {
        1.0 / self.values().map(|k| 1.0 / k).sum::<f64>()
    }

    fn add(&mut self, o: &Components) {
        self.hertz += o.hertz;
        for i in 0..4 {
            self.member_1[i] += o.member_1[i];
            self.member_2[i] += o.member_2[i];
        }
    }
}

impl PairContact {
    /// The gear's (member 2) compliances without Hertz, µm/N: (bending +
    /// shear + axial, foundation).
    pub fn gear_compliance_parts(&self) -> (f64, f64) {
        (
            1e6 * (1.0 / self.bending_2 + 1.0 / self.shear_2 + 1.0 / self.axial_2),
            1e6 / self.foundation_2,
        )
    }

    /// The component stiffnesses of this pair.
    pub fn components(&self) -> Components {
        Components {
            hertz: self.hertz,
            member_1: [
                self.bending_1,
                self.shear_1,
                self.axial_1,
                self.foundation_1,
            ],
            member_2: [
                self.bending_2,
                self.shear_2,
                self.axial_2,
                self.foundation_2,
            ],
        }
    }
}

struct Ctx<'a> {
    d: &'a Derived,
    e: [f64; 2],
    nu: [f64; 2],
    e_star: f64,
    settings: &'a MeshSettings,
    work: &'a WorkBudget<'a>,
}

impl<'a> Ctx<'a> {
    fn new(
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
    fn members(&self, s: f64) -> (MemberContact, MemberContact) {
        let (s1, s2) = self.secs();
        let an = self.d.geometry.working_pressure_angle_deg.to_radians();
        let rho1 = self.d.rho1_pitch + (s - self.d.s_pitch);
        let rho2 = self.d.rho2_start - s;
        let y_rack = (s - self.d.s_pitch) * an.sin();
        let at = match self.settings.tooth_model {
            ToothModel::Block => member_at,
            ToothModel::Fillet => member_at_fillet,
        };
        (
            at(self.work, s1, rho1, y_rack, self.nu[0]),
            at(self.work, s2, rho2, 0.0, self.nu[1]),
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
        let ([b1, s1, a1, f1], [b2, s2, a2, f2]) = (sum.member_1, sum.member_2);
        PairContact {
            path_mm: s_mid,
            radius_1: m.0.radius,
            radius_2: m.1.radius,
            slices_in_contact: slices.len(),
            loaded_width_mm: width2.0,
            foundation_width_mm: width2.1,
            hertz: sum.hertz,
            bending_1: b1,
            shear_1: s1,
            axial_1: a1,
            foundation_1: f1,
            bending_2: b2,
            shear_2: s2,
            axial_2: a2,
            foundation_2: f2,
            k,
        }
    }

    /// Parallel pair: tooth pairs in contact at cycle fraction t.
    fn parallel_at(&self, t: f64, warn_point: &mut bool) -> Vec<PairContact> {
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
                slices.push(Components::of(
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
    fn crossed_at(&self, t: f64) -> Vec<PairContact> {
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
    fn contact_ellipse(&self, s: f64, load: f64) -> (c::PointContact, [f64; 2]) {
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
        let one = Components::of(
            kh / n,
            [(&m1, self.e[0], per(w1)), (&m2, self.e[1], per(w2))],
        );
        let slices = vec![one; self.settings.slices];
        self.pair_from_slices(s, &slices, w2, (&m1, &m2))
    }

    /// The [`LoadWidth::Effective`] law's inputs for member `i` (0 worm, 1
    /// gear) at path position `s`. The gear's contact sits on the line of
    /// action through the pitch point at mid-face (the 3-D FE's convention,
    /// `fe::solid_gear`); the worm's, at the middle of its face.
    fn width_inputs(&self, i: usize, s: f64, h: f64, ellipse: f64) -> load_width::WidthInputs {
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

/// The gear (member 2) of a crossed pair at path position `s` with `pairs`
/// tooth pairs sharing the load, as the effective-width fit needs it
/// ([`crate::fe::width_fit`]): the law's inputs and the gear's compliances per
/// unit width, µm/N·mm, of its tooth terms (bending + shear + axial) and of
/// its foundation. The gear's compliance under widths (w_T, w_F) is
/// `tooth / w_T + foundation / w_F`.
pub fn gear_width_sample(
    pair: &GearPair,
    settings: &MeshSettings,
    s: f64,
    pairs: usize,
) -> Result<load_width::WidthSample, GeometryError> {
    check_settings(settings)?;
    if pair.kind != PairKind::WormHelical {
        return Err(GeometryError::NotCrossed {
            field: "pair.kind".into(),
            kind: pair.kind.as_str().into(),
        });
    }
    let work = WorkBudget::unguarded();
    let mut warnings = Vec::new();
    let d = geometry::derive(pair, settings.worm_model, &mut warnings)?;
    let g = d.geometry.path_of_contact_mm;
    if !(0.0..=g).contains(&s) {
        return Err(GeometryError::OutOfRange {
            field: "s_mm".into(),
            value: s,
            allowed: format!("the path of contact, [0, {}] mm", crate::numfmt::msg_num(g)),
        });
    }
    let ctx = Ctx::new(&d, pair, settings, &work);
    let (_, m2) = ctx.members(s);
    let (_, half) = ctx.contact_ellipse(s, settings.load_n / pairs.max(1) as f64);
    let per_mm = |cpl: f64| 1e6 / c::to_stiffness(cpl, ctx.e[1], 1.0);
    Ok(load_width::WidthSample {
        inputs: ctx.width_inputs(1, s, m2.height_above_root, 2.0 * half[1]),
        tooth_um_mm: per_mm(m2.tooth.bending) + per_mm(m2.tooth.shear) + per_mm(m2.tooth.axial),
        foundation_um_mm: per_mm(m2.foundation),
    })
}

fn check_settings(s: &MeshSettings) -> Result<(), GeometryError> {
    let bad = |field: &str, v: f64, allowed: &str| GeometryError::OutOfRange {
        field: field.into(),
        value: v,
        allowed: allowed.into(),
    };
    if s.slices == 0 || s.slices > 10_000 {
        return Err(bad("settings.slices", s.slices as f64, "1..=10000"));
    }
    if s.positions < 8 || s.positions > 1_000_000 {
        return Err(bad("settings.positions", s.positions as f64, "8..=1000000"));
    }
    if !s.load_n.is_finite() {
        return Err(GeometryError::NonFinite {
            field: "settings.load_n".into(),
            value: s.load_n,
        });
    }
    if s.load_n <= 0.0 {
        return Err(bad("settings.load_n", s.load_n, "> 0"));
    }
    Ok(())
}

fn push_unique(w: &mut Vec<String>, s: String) {
    if !w.contains(&s) {
        w.push(s);
    }
}

/// The curve over one mesh cycle (M positions).
fn curve_of(ctx: &Ctx, crossed: bool, warn_point: &mut bool) -> Vec<CurvePoint> {
    let mpos = ctx.settings.positions;
    (0..mpos)
        .map(|i| {
            let t = i as f64 / mpos as f64;
            let pairs = if crossed {
                ctx.crossed_at(t)
            } else {
                ctx.parallel_at(t, warn_point)
            };
            CurvePoint {
                position: t,
                k: pairs.iter().map(|p| p.k).sum(),
                pairs,
            }
        })
        .collect()
}

/// Warnings about the models used (point Hertz on a line contact, the
/// worm's virtual tip).
fn model_warnings(
    d: &Derived,
    settings: &MeshSettings,
    crossed: bool,
    warn_point: bool,
    warnings: &mut Vec<String>,
) {
    if warn_point {
        push_unique(
            warnings,
            "hertz = \"point\" needs a point contact; this parallel pair has line contact, so yang-sun (π L E*/2) was used"
                .into(),
        );
    }
    if crossed && settings.load_width == LoadWidth::Effective {
        effective_width_warnings(d, warnings);
    }
    if !crossed && settings.load_width != LoadWidth::default() {
        let word = super::setting_word(settings.load_width);
        push_unique(
            warnings,
            format!(
                "mesh.load_width = \"{word}\" has no effect on a parallel pair: its line contact is sliced along the face (docs/model.md §3.6)"
            ),
        );
    }
    if crossed && settings.worm_model == super::WormModel::VirtualSpur {
        let s1 = &d.geometry.driver.section;
        let rho_tip = (s1.tip_radius_mm.powi(2) - s1.base_radius_mm.powi(2)).sqrt();
        if d.rho1_pitch + (d.geometry.path_of_contact_mm - d.s_pitch) > rho_tip {
            push_unique(
                warnings,
                "worm virtual spur gear: the rack-based path of contact reaches beyond its virtual tip; contact radius clamped at the tip"
                    .into(),
            );
        }
    }
}

/// The gear's face and bore against the box [`LoadWidth::Effective`] was
/// fitted in (docs/model.md §11).
fn effective_width_warnings(d: &Derived, warnings: &mut Vec<String>) {
    let g = &d.geometry.driven;
    let m = g.normal_module_mm;
    let mut warn = |key: &str, mm: f64, range: String, note: &str| {
        push_unique(
            warnings,
            format!(
                "mesh.load_width = \"effective\": {key} = {} is {} normal modules, outside the {range} its law was fitted over (docs/model.md §11){note}",
                crate::numfmt::msg_num(mm),
                crate::numfmt::sig(mm / m, 3),
            ),
        );
    };
    let (lo, hi) = load_width::FITTED_FACE_MODULES;
    let face = g.face_width_mm / m;
    if face < lo || face > hi {
        let note = if face < lo {
            "; the foundation width is scaled with the face below it"
        } else {
            ""
        };
        warn(
            "driven.face_width_mm",
            g.face_width_mm,
            format!("{lo}–{hi}"),
            note,
        );
    }
    let max_bore = load_width::FITTED_BORE_MODULES;
    if g.bore_radius_mm / m > max_bore {
        warn(
            "driven.bore_radius_mm",
            g.bore_radius_mm,
            format!("0–{max_bore}"),
            "",
        );
    }
}

/// Fourier fit, orders 1..=8.
fn harmonics_of(curve: &[CurvePoint], km: f64) -> Vec<Harmonic> {
    let mpos = curve.len() as f64;
    (1..=8)
        .map(|n| {
            let (mut a, mut b) = (0.0, 0.0);
            for p in curve {
                let (sn, cs) = (2.0 * PI * n as f64 * p.position).sin_cos();
                a += p.k * cs;
                b += p.k * sn;
            }
            a *= 2.0 / mpos;
            b *= 2.0 / mpos;
            Harmonic {
                order: n,
                amplitude: (a * a + b * b).sqrt() / km,
                phase: (-b).atan2(a),
            }
        })
        .collect()
}

/// Mean k over the positions with exactly `np` pairs in contact.
fn zone_mean(curve: &[CurvePoint], np: usize) -> Option<f64> {
    let v: Vec<f64> = curve
        .iter()
        .filter(|p| p.pairs.len() == np)
        .map(|p| p.k)
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Mean compliance shares over all (position, pair) samples.
fn breakdown_of(curve: &[CurvePoint]) -> Breakdown {
    let mut br = Components::default();
    let mut count = 0usize;
    for pc in curve.iter().flat_map(|p| p.pairs.iter()) {
        let ks = pc.components();
        let tot: f64 = ks.values().map(|k| 1.0 / k).sum();
        let share = |k: f64| 1.0 / k / tot;
        br.add(&Components {
            hertz: share(ks.hertz),
            member_1: ks.member_1.map(share),
            member_2: ks.member_2.map(share),
        });
        count += 1;
    }
    let n = count.max(1) as f64;
    let ([b1, s1, a1, f1], [b2, s2, a2, f2]) =
        (br.member_1.map(|v| v / n), br.member_2.map(|v| v / n));
    Breakdown {
        hertz: br.hertz / n,
        bending_1: b1,
        shear_1: s1,
        axial_1: a1,
        foundation_1: f1,
        bending_2: b2,
        shear_2: s2,
        axial_2: a2,
        foundation_2: f2,
        member_1: b1 + s1 + a1 + f1,
        member_2: b2 + s2 + a2 + f2,
    }
}

/// ISO 6336-1 Method B cross-check of the pair.
fn iso_check(
    pair: &GearPair,
    d: &Derived,
    settings: &MeshSettings,
    e: [f64; 2],
    crossed: bool,
) -> Iso6336 {
    let g = &d.geometry;
    let beta2 = pair.driven.helix_angle_deg.to_radians().abs();
    let an = pair.driven.pressure_angle_deg.to_radians();
    let width = if crossed {
        pair.driven.face_width_mm
    } else {
        g.contact_width_mm
    };
    iso6336::method_b(&Iso6336Input {
        zn: [g.driver.virtual_teeth, g.driven.virtual_teeth],
        x: [pair.driver.profile_shift, pair.driven.profile_shift],
        beta: beta2,
        h_fp: pair.tooth_form.dedendum_coefficient,
        alpha_pn_deg: pair.driven.pressure_angle_deg,
        load_per_width: settings.load_n * an.cos() * beta2.cos() / width,
        eps_alpha: g.contact_ratio,
        e,
        face_width_mm: width,
        c_r: 1.0,
        applicable: !crossed,
    })
}

pub(crate) fn compute(
    pair: &GearPair,
    settings: &MeshSettings,
    work: &WorkBudget<'_>,
) -> Result<MeshStiffness, GeometryError> {
    check_settings(settings)?;
    let mut warnings = Vec::new();
    let d = geometry::derive(pair, settings.worm_model, &mut warnings)?;
    let ctx = Ctx::new(&d, pair, settings, work);
    let crossed = pair.kind == PairKind::WormHelical;
    let mut warn_point = false;
    let curve = curve_of(&ctx, crossed, &mut warn_point);
    model_warnings(&d, settings, crossed, warn_point, &mut warnings);
    let mpos = curve.len() as f64;
    let km = curve.iter().map(|p| p.k).sum::<f64>() / mpos;
    if !(km.is_finite() && km > 0.0) {
        return Err(GeometryError::OutOfRange {
            field: "mesh_stiffness".into(),
            value: km,
            allowed: "a positive finite mean stiffness".into(),
        });
    }
    let harmonics = harmonics_of(&curve, km);
    let (single, double) = (zone_mean(&curve, 1), zone_mean(&curve, 2));
    if single.is_none() {
        push_unique(
            &mut warnings,
            "no position with exactly one pair in contact: single_tooth = 0".into(),
        );
    }
    if double.is_none() {
        push_unique(
            &mut warnings,
            "no position with exactly two pairs in contact: double_tooth = 0".into(),
        );
    }
    let breakdown = breakdown_of(&curve);
    let iso = iso_check(pair, &d, settings, ctx.e, crossed);
    if crossed {
        push_unique(
            &mut warnings,
            "ISO 6336 excludes crossed axes: the Method B values are an order-of-magnitude check only".into(),
        );
    }
    let kmin = curve.iter().map(|p| p.k).fold(f64::INFINITY, f64::min);
    let kmax = curve.iter().map(|p| p.k).fold(0.0, f64::max);
    let mean_pairs = curve.iter().map(|p| p.pairs.len() as f64).sum::<f64>() / mpos;
    let g = &d.geometry;
    Ok(MeshStiffness {
        km,
        k1: harmonics[0].amplitude,
        phi: harmonics[0].phase,
        harmonics,
        contact_ratio: g.contact_ratio,
        overlap_ratio: g.overlap_ratio,
        single_tooth: single.unwrap_or(0.0),
        double_tooth: double.unwrap_or(0.0),
        k_min: kmin,
        k_max: kmax,
        mean_pairs,
        iso6336: iso,
        settings: settings.clone(),
        geometry: d.geometry,
        breakdown,
        curve,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::super::{WormModel, mesh_stiffness, normal_force_from_gear_torque};
    use super::*;
    use crate::gear::{Material, Member, ToothForm};
    use approx::assert_relative_eq;

    fn steel() -> Material {
        Material {
            youngs_modulus_mpa: 2.09e5,
            poisson_ratio: 0.269,
            density_g_cm3: 7.85,
        }
    }
    fn peek() -> Material {
        Material {
            youngs_modulus_mpa: 3.8e3,
            poisson_ratio: 0.4,
            density_g_cm3: 1.30,
        }
    }

    /// The source pair (Table 1). Bores: worm 0.5 mm, gear 1.5 mm (test choice).
    pub(crate) fn source_pair() -> GearPair {
        GearPair {
            kind: PairKind::WormHelical,
            driver: Member {
                module_mm: 0.3,
                pressure_angle_deg: 20.0,
                teeth: 3,
                face_width_mm: 4.3,
                helix_angle_deg: 75.0,
                profile_shift: 0.0,
                bore_radius_mm: 0.5,
                material: steel(),
            },
            driven: Member {
                module_mm: 0.3,
                pressure_angle_deg: 20.0,
                teeth: 30,
                face_width_mm: 2.5,
                helix_angle_deg: 15.0,
                profile_shift: 0.0,
                bore_radius_mm: 1.5,
                material: peek(),
            },
            tooth_form: ToothForm::default(),
        }
    }

    pub(crate) fn spur_pair() -> GearPair {
        let m = Member {
            module_mm: 2.0,
            pressure_angle_deg: 20.0,
            teeth: 20,
            face_width_mm: 20.0,
            helix_angle_deg: 0.0,
            profile_shift: 0.0,
            bore_radius_mm: 10.0,
            material: Material {
                youngs_modulus_mpa: 2.06e5,
                poisson_ratio: 0.3,
                density_g_cm3: 7.85,
            },
        };
        GearPair {
            kind: PairKind::Spur,
            driver: m.clone(),
            driven: m,
            tooth_form: ToothForm::default(),
        }
    }

    fn helical_pair() -> GearPair {
        let mut p = spur_pair();
        p.kind = PairKind::Helical;
        p.driver.helix_angle_deg = 15.0;
        p.driven.helix_angle_deg = -15.0;
        p.driver.teeth = 19;
        p.driven.teeth = 41;
        p.driven.bore_radius_mm = 20.0;
        p
    }

    fn all_finite(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Null => false,
            serde_json::Value::Array(a) => a.iter().all(all_finite),
            serde_json::Value::Object(o) => o.iter().all(|(k, v)| {
                k == "h_f_raw" || k == "contact_ratio_crossed_exact" || all_finite(v)
            }),
            _ => true,
        }
    }

    #[test]
    fn source_pair_geometry_matches_model_md() {
        let r = mesh_stiffness(&source_pair(), &MeshSettings::default()).unwrap();
        let g = &r.geometry.driven;
        assert_relative_eq!(g.transverse_module_mm, 0.31058, max_relative = 2e-5);
        assert_relative_eq!(g.transverse_pressure_angle_deg, 20.647, max_relative = 2e-5);
        assert_relative_eq!(g.pitch_radius_mm, 4.6587, max_relative = 2e-5);
        assert_relative_eq!(g.base_radius_mm, 4.3595, max_relative = 2e-5);
        assert_relative_eq!(g.tip_radius_mm, 4.9587, max_relative = 2e-5);
        assert_relative_eq!(g.root_radius_mm, 4.2837, max_relative = 2e-5);
        assert!(g.root_below_base);
        assert_relative_eq!(g.base_helix_angle_deg, 14.076, max_relative = 2e-5);
        assert_relative_eq!(g.virtual_teeth, 33.01, max_relative = 1e-4);
        assert_relative_eq!(r.geometry.driver.virtual_teeth, 65.8, max_relative = 1e-3);
        assert_relative_eq!(r.geometry.shaft_angle_deg, 90.0);
        // Worm as a rack in the gear's normal section: ε ≈ 1.83 (source: 1.85).
        assert_relative_eq!(r.contact_ratio, 1.8276, max_relative = 1e-4);
        let exact = r.geometry.contact_ratio_crossed_exact.unwrap();
        assert!(exact > 1.78 && exact < 1.81, "{exact}");
        assert_eq!(r.overlap_ratio, 0.0);
    }

    #[test]
    fn source_pair_stiffness() {
        let r = mesh_stiffness(&source_pair(), &MeshSettings::default()).unwrap();
        assert!(r.contact_ratio > 1.82 && r.contact_ratio < 1.86);
        // k_m of order 1e6 N/m (ISO ≈ 1.3e6 N/m at 2.5 mm is an order-of-magnitude check).
        assert!(r.km > 3e5 && r.km < 3e6, "km = {}", r.km);
        assert!(
            r.curve
                .iter()
                .all(|p| !p.pairs.is_empty() && p.pairs.len() <= 2)
        );
        assert!(r.mean_pairs > 1.0 && r.mean_pairs <= 2.0);
        assert_relative_eq!(
            r.mean_pairs,
            r.contact_ratio,
            max_relative = 2.0 / r.settings.positions as f64
        );
        assert!(r.single_tooth > 0.0 && r.single_tooth < r.double_tooth);
        assert!(r.k1 > 0.0 && r.k1 < 1.0);
        assert_eq!(r.harmonics.len(), 8);
        // The steel worm's compliance is 1/49.4 of the PEEK gear's (docs/model.md §3.3).
        let ratio = r.breakdown.member_1 / r.breakdown.member_2;
        assert!(ratio > 1.0 / 100.0 && ratio < 1.0 / 25.0, "{ratio}");
        let total = r.breakdown.hertz + r.breakdown.member_1 + r.breakdown.member_2;
        assert_relative_eq!(total, 1.0, max_relative = 1e-12);
        assert!(!r.iso6336.applicable);
        assert!(
            r.iso6336.single_stiffness_n_per_m > 1e5 && r.iso6336.single_stiffness_n_per_m < 1e7
        );
        assert!(all_finite(&serde_json::to_value(&r).unwrap()));
        // The default source load from T = 0.059 N·m on the gear.
        assert_relative_eq!(
            normal_force_from_gear_torque(&source_pair(), 0.059),
            13.95,
            max_relative = 1e-3
        );
    }

    #[test]
    fn convergence_in_positions_and_slices() {
        let base = MeshSettings::default();
        for p in [source_pair(), helical_pair()] {
            let r1 = mesh_stiffness(&p, &base).unwrap();
            let r2 = mesh_stiffness(
                &p,
                &MeshSettings {
                    positions: 2 * base.positions,
                    ..base.clone()
                },
            )
            .unwrap();
            let r3 = mesh_stiffness(
                &p,
                &MeshSettings {
                    slices: 2 * base.slices,
                    ..base.clone()
                },
            )
            .unwrap();
            let dm = (r2.km / r1.km - 1.0).abs();
            let dn = (r3.km / r1.km - 1.0).abs();
            println!(
                "{:?}: M→2M Δkm {dm:.2e} Δk1 {:.2e}; N→2N Δkm {dn:.2e} Δk1 {:.2e}",
                p.kind,
                r2.k1 - r1.k1,
                r3.k1 - r1.k1
            );
            assert!(dm < 2e-3, "M→2M {dm}");
            assert!(dn < 2e-3, "N→2N {dn}");
            assert!((r2.k1 - r1.k1).abs() < 0.01 && (r3.k1 - r1.k1).abs() < 0.01);
        }
    }

    #[test]
    fn spur_pair_contact_ratio_and_iso_range() {
        let p = spur_pair();
        let r = mesh_stiffness(&p, &MeshSettings::default()).unwrap();
        let g = &r.geometry;
        let (m, a) = (2.0_f64, 20f64.to_radians());
        let (ra, rb) = (22.0_f64, 20.0 * a.cos());
        let closed = (2.0 * (ra * ra - rb * rb).sqrt() - 40.0 * a.sin()) / (PI * m * a.cos());
        assert!((r.contact_ratio - closed).abs() < 1e-9);
        assert_relative_eq!(g.centre_distance_mm, 40.0, max_relative = 1e-12);
        assert_relative_eq!(
            r.mean_pairs,
            r.contact_ratio,
            max_relative = 2.0 / r.settings.positions as f64
        );
        // k_m per unit width in N/(mm·µm): 1 N/(mm·µm) = 1e9 N/m².
        let per_width = r.km / (20e-3 * 1e9);
        println!(
            "spur km per width {per_width:.3} N/(mm·µm), single {:.3}",
            r.single_tooth / 20e6
        );
        // ISO 6336's c_γα of this pair is 16.3 N/(mm·µm); the block tooth gives
        // 16.2, the FE-checked real tooth (the default) 21.1 (docs/model.md §13).
        assert!((14.0..=23.0).contains(&per_width), "{per_width}");
        assert!(r.iso6336.applicable);
        assert_relative_eq!(
            r.iso6336.c_prime_th,
            1.0 / (0.04723 + 0.15551 / 20.0 + 0.25791 / 20.0),
            max_relative = 1e-12
        );
        // Symmetric pair: both members carry the same mean compliance share.
        assert_relative_eq!(
            r.breakdown.member_1,
            r.breakdown.member_2,
            max_relative = 1e-2
        );
        assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    }

    #[test]
    fn working_centre_distance_from_profile_shift() {
        let mut p = spur_pair();
        p.driver.profile_shift = 0.3;
        p.driven.profile_shift = 0.2;
        let r = mesh_stiffness(&p, &MeshSettings::default()).unwrap();
        let at = 20f64.to_radians();
        let aw = r.geometry.working_pressure_angle_deg.to_radians();
        assert_relative_eq!(
            geometry::inv(aw),
            geometry::inv(at) + 2.0 * at.tan() * 0.5 / 40.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            r.geometry.centre_distance_mm,
            40.0 * at.cos() / aw.cos(),
            max_relative = 1e-12
        );
        assert!(r.geometry.centre_distance_mm > 40.0);
    }

    #[test]
    fn helical_pair_overlap_and_mean_pairs() {
        let r = mesh_stiffness(&helical_pair(), &MeshSettings::default()).unwrap();
        assert_relative_eq!(
            r.overlap_ratio,
            20.0 * 15f64.to_radians().sin() / (PI * 2.0),
            max_relative = 1e-12
        );
        // Slice centres span (1 − 1/N) of the face, hence ε_α + ε_β(1 − 1/N).
        let n = r.settings.slices as f64;
        assert_relative_eq!(
            r.mean_pairs,
            r.contact_ratio + r.overlap_ratio * (1.0 - 1.0 / n),
            max_relative = 4.0 / r.settings.positions as f64
        );
        // Helical slicing smooths the curve: a much smaller k1 than the spur pair.
        let spur = mesh_stiffness(&spur_pair(), &MeshSettings::default()).unwrap();
        assert!(r.k1 < 0.5 * spur.k1, "{} vs {}", r.k1, spur.k1);
    }

    #[test]
    fn hertz_models_and_scaling() {
        let p = spur_pair();
        let ys = mesh_stiffness(&p, &MeshSettings::default()).unwrap();
        let src = mesh_stiffness(
            &p,
            &MeshSettings {
                hertz: HertzModel::Source,
                ..Default::default()
            },
        )
        .unwrap();
        assert_relative_eq!(
            src.curve[3].pairs[0].hertz,
            ys.curve[3].pairs[0].hertz / 4.0,
            max_relative = 1e-12
        );
        assert!(src.km < ys.km);
        let pt = mesh_stiffness(
            &p,
            &MeshSettings {
                hertz: HertzModel::Point,
                ..Default::default()
            },
        )
        .unwrap();
        assert_relative_eq!(pt.km, ys.km, max_relative = 1e-12);
        assert_eq!(pt.warnings.len(), 1);
        // Width scales k linearly; E of both members scales k linearly.
        let mut wide = p.clone();
        wide.driver.face_width_mm = 40.0;
        wide.driven.face_width_mm = 40.0;
        let rw = mesh_stiffness(&wide, &MeshSettings::default()).unwrap();
        assert_relative_eq!(rw.km, 2.0 * ys.km, max_relative = 1e-10);
        let mut stiff = p.clone();
        stiff.driver.material.youngs_modulus_mpa *= 3.0;
        stiff.driven.material.youngs_modulus_mpa *= 3.0;
        let rs = mesh_stiffness(&stiff, &MeshSettings::default()).unwrap();
        assert_relative_eq!(rs.km, 3.0 * ys.km, max_relative = 1e-10);
        // Point Hertz on the crossed pair is load dependent (stiffer at higher load).
        let s = source_pair();
        let lo = mesh_stiffness(
            &s,
            &MeshSettings {
                hertz: HertzModel::Point,
                ..Default::default()
            },
        )
        .unwrap();
        let hi = mesh_stiffness(
            &s,
            &MeshSettings {
                hertz: HertzModel::Point,
                load_n: 100.0,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(hi.curve[0].pairs[0].hertz > lo.curve[0].pairs[0].hertz);
        assert_eq!(
            serde_json::to_string(&HertzModel::YangSun).unwrap(),
            "\"yang-sun\""
        );
        assert_eq!(
            serde_json::to_string(&HertzModel::Source).unwrap(),
            "\"source\""
        );
        assert_eq!(
            serde_json::to_string(&HertzModel::Point).unwrap(),
            "\"point\""
        );
        assert_eq!(
            serde_json::to_string(&WormModel::VirtualSpur).unwrap(),
            "\"virtual-spur\""
        );
    }

    #[test]
    fn worm_and_width_models() {
        let s = source_pair();
        let rack = mesh_stiffness(&s, &MeshSettings::default()).unwrap();
        let vs = mesh_stiffness(
            &s,
            &MeshSettings {
                worm_model: WormModel::VirtualSpur,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(
            (vs.km / rack.km - 1.0).abs() < 0.05,
            "{} {}",
            vs.km,
            rack.km
        );
        let el = mesh_stiffness(
            &s,
            &MeshSettings {
                load_width: LoadWidth::Ellipse,
                ..Default::default()
            },
        )
        .unwrap();
        let ff = mesh_stiffness(
            &s,
            &MeshSettings {
                load_width: LoadWidth::FullFace,
                ..Default::default()
            },
        )
        .unwrap();
        let dispersed = mesh_stiffness(
            &s,
            &MeshSettings {
                load_width: LoadWidth::Dispersed,
                ..Default::default()
            },
        )
        .unwrap();
        // The default (effective) and dispersed widths lie between the bare
        // ellipse and the whole face.
        assert!(el.km < rack.km && rack.km < ff.km);
        assert!(el.km < dispersed.km && dispersed.km < ff.km);
        println!(
            "worm virtual-spur km {:.4e}; width ellipse {:.4e} effective {:.4e} dispersed {:.4e} full {:.4e}",
            vs.km, el.km, rack.km, dispersed.km, ff.km
        );
    }

    fn err_field(p: &GearPair, s: &MeshSettings) -> GeometryError {
        mesh_stiffness(p, s).unwrap_err()
    }

    fn field_of(e: &GeometryError) -> &str {
        match e {
            GeometryError::NonFinite { field, .. }
            | GeometryError::OutOfRange { field, .. }
            | GeometryError::Undercut { field, .. }
            | GeometryError::BoreTooLarge { field, .. }
            | GeometryError::ContactRatio { field, .. }
            | GeometryError::ShaftAngle { field, .. }
            | GeometryError::Mismatch { field, .. }
            | GeometryError::Interference { field, .. }
            | GeometryError::NotCrossed { field, .. } => field,
        }
    }

    #[test]
    fn bad_geometries_give_the_right_error() {
        let d = MeshSettings::default();
        let mut p = spur_pair();
        p.driver.teeth = -5;
        let e = err_field(&p, &d);
        assert!(
            matches!(e, GeometryError::OutOfRange { .. }) && field_of(&e) == "driver.teeth",
            "{e}"
        );
        let mut p = spur_pair();
        p.driven.teeth = 0;
        assert_eq!(field_of(&err_field(&p, &d)), "driven.teeth");
        let mut p = spur_pair();
        p.driver.teeth = 12;
        let e = err_field(&p, &d);
        assert!(
            matches!(e, GeometryError::Undercut { teeth: 12, .. })
                && field_of(&e) == "driver.teeth",
            "{e}"
        );
        p.driver.profile_shift = 0.5; // enough shift removes the undercut
        assert!(mesh_stiffness(&p, &d).is_ok());
        let mut p = spur_pair();
        p.tooth_form.addendum_coefficient = 0.4;
        assert!(matches!(
            err_field(&p, &d),
            GeometryError::ContactRatio { .. }
        ));
        let mut p = spur_pair();
        p.kind = PairKind::Helical;
        p.driver.helix_angle_deg = 90.0;
        p.driven.helix_angle_deg = 90.0;
        let e = err_field(&p, &d);
        assert!(
            matches!(e, GeometryError::OutOfRange { .. })
                && field_of(&e) == "driver.helix_angle_deg"
        );
        let mut p = spur_pair();
        p.driven.face_width_mm = 0.0;
        assert_eq!(field_of(&err_field(&p, &d)), "driven.face_width_mm");
        let mut p = spur_pair();
        p.driver.module_mm = -2.0;
        assert_eq!(field_of(&err_field(&p, &d)), "driver.module_mm");
        let mut p = spur_pair();
        p.driven.bore_radius_mm = 17.5;
        let e = err_field(&p, &d);
        assert!(
            matches!(e, GeometryError::BoreTooLarge { .. })
                && field_of(&e) == "driven.bore_radius_mm"
        );
        let mut p = spur_pair();
        p.driver.profile_shift = f64::NAN;
        let e = err_field(&p, &d);
        assert!(
            matches!(e, GeometryError::NonFinite { .. }) && field_of(&e) == "driver.profile_shift"
        );
        let mut p = source_pair();
        p.driven.helix_angle_deg = 20.0;
        let e = err_field(&p, &d);
        assert!(
            matches!(e, GeometryError::ShaftAngle { .. })
                && field_of(&e) == "driven.helix_angle_deg",
            "{e}"
        );
        let mut p = spur_pair();
        p.driven.module_mm = 2.5;
        assert!(matches!(err_field(&p, &d), GeometryError::Mismatch { .. }));
        let mut p = spur_pair();
        p.driven.helix_angle_deg = 10.0;
        assert_eq!(field_of(&err_field(&p, &d)), "driven.helix_angle_deg");
        let p = spur_pair();
        let e = err_field(
            &p,
            &MeshSettings {
                slices: 0,
                ..Default::default()
            },
        );
        assert_eq!(field_of(&e), "settings.slices");
        let e = err_field(
            &p,
            &MeshSettings {
                load_n: f64::INFINITY,
                ..Default::default()
            },
        );
        assert_eq!(field_of(&e), "settings.load_n");
        // Messages name field, value and range.
        let msg = GeometryError::OutOfRange {
            field: "driver.teeth".into(),
            value: -5.0,
            allowed: ">= 1".into(),
        }
        .to_string();
        assert!(msg.contains("driver.teeth") && msg.contains("-5") && msg.contains(">= 1"));
    }

    #[test]
    fn fillet_range_warnings() {
        let mut p = spur_pair();
        p.driver.bore_radius_mm = 0.0; // solid shaft: h_f = ∞ → clamped to 7 with a warning
        let r = mesh_stiffness(&p, &MeshSettings::default()).unwrap();
        assert!(
            r.warnings
                .iter()
                .any(|w| w.contains("driver") && w.contains("h_f")),
            "{:?}",
            r.warnings
        );
        assert_eq!(r.geometry.driver.section.h_f, 7.0);
        assert!(all_finite(&serde_json::to_value(&r).unwrap()));
    }

    #[test]
    fn fourier_fit_reconstructs_the_curve_mean_and_phase() {
        let r = mesh_stiffness(&spur_pair(), &MeshSettings::default()).unwrap();
        // Reconstruct with 8 harmonics; the L2 residual is much smaller than the raw variation.
        let mut res = 0.0;
        let mut var = 0.0;
        for p in &r.curve {
            let mut k = r.km;
            for h in &r.harmonics {
                k += r.km * h.amplitude * (2.0 * PI * h.order as f64 * p.position + h.phase).cos();
            }
            res += (p.k - k).powi(2);
            var += (p.k - r.km).powi(2);
        }
        assert!(res < 0.1 * var, "{res} {var}");
        // A square wave of duty (ε−1): single/double means bound k_m.
        assert!(r.single_tooth < r.km && r.km < r.double_tooth);
    }

    #[test]
    fn fillet_tooth_model_runs_on_every_pair_kind() {
        let fillet = MeshSettings {
            tooth_model: ToothModel::Fillet,
            ..Default::default()
        };
        for p in [spur_pair(), helical_pair(), source_pair()] {
            let block_settings = MeshSettings {
                tooth_model: ToothModel::Block,
                ..Default::default()
            };
            let block = mesh_stiffness(&p, &block_settings).unwrap();
            let real = mesh_stiffness(&p, &fillet).unwrap();
            println!(
                "{:?}: km block {:.4e} fillet {:.4e}",
                p.kind, block.km, real.km
            );
            assert!(all_finite(&serde_json::to_value(&real).unwrap()));
            // Same Hertz term, same contact pattern; the tooth differs by tens of per cent at most.
            assert_relative_eq!(real.mean_pairs, block.mean_pairs, max_relative = 1e-12);
            assert!((real.km / block.km - 1.0).abs() < 0.5);
            let total = real.breakdown.hertz + real.breakdown.member_1 + real.breakdown.member_2;
            assert_relative_eq!(total, 1.0, max_relative = 1e-12);
        }
        // The components struct reproduces the reported pair stiffness.
        let r = mesh_stiffness(&spur_pair(), &fillet).unwrap();
        let pc = &r.curve[0].pairs[0];
        assert_relative_eq!(pc.components().series(), pc.k, max_relative = 1e-9);
    }
}
