//! The 3-D FE check of the crossed (worm–helical) pair's gear: the whole
//! helical gear ([`crate::gear_mesh`]'s transverse P2 mesh with the real tooth,
//! extruded along its helix into 15-node wedges, [`crate::solid`]) clamped at
//! the bore, loaded at points of the path of contact by the Hertz ellipse the
//! potential energy method uses there, and compared with the PEM's gear
//! compliance (bending + shear + axial + foundation, no Hertz).
//!
//! Conventions: mm, N, MPa; compliances in µm/N (whole gear, not per mm).
//! Gear frame: axis z, face from z = 0 to b; loaded tooth = tooth 0 of the
//! transverse mesh (centre line +y at z = 0), right flank; each transverse
//! section at z is the z = 0 section rotated by θ(z) = z tan β / r (β, r the
//! reference helix angle and radius: the lead 2π r / tan β; equivalently
//! tan β_b / r_b). The pitch point of the path sits at mid-face; a contact at
//! path position s (mm along the common normal from the start of contact, as in
//! [`gearscope_core::stiffness::cycle`]) lies on the fixed line of action n̂ through the
//! pitch point: transverse roll length ρ_t = ρ_t,pitch − (s − s_pitch) cos β_b,
//! axial z = b/2 + (s − s_pitch) n̂_z. Load: a unit resultant along n̂ (the flank
//! normal, into the tooth), distributed as the semi-ellipsoidal Hertz pressure
//! of the PEM's contact ellipse (pair load `load_n / pairs in contact`, the
//! same relative curvature) over the flank faces. Measure: the displacement
//! along n̂ of the tooth centre-line point of the contact's transverse section
//! at the contact's centre-line coordinate (the 2-D check's measure; it leaves
//! out the local indentation, which the Hertz term covers). One tooth loaded
//! at a time: the single-tooth compliance the PEM sums per pair.

use crate::gear_mesh as mesh;
use crate::solid::{self, Solid};
use crate::{Clamp, FeError, on_flank};
use gearscope_core::gear::{GearPair, PairKind};
use gearscope_core::stiffness::components::hertz_point;
use gearscope_core::stiffness::geometry::{Derived, derive};
use gearscope_core::stiffness::tooth::{Cutter, ToothProfile};
use gearscope_core::stiffness::{MeshSettings, MeshStiffness, PairContact};
use std::collections::HashMap;

/// Discretisation of the 3-D check.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SolidSettings {
    /// Boundary spacing on the loaded tooth, fraction of the transverse module.
    pub h_over_module: f64,
    /// Layer thickness in the loaded zone, fraction of the transverse module.
    pub dz_over_module: f64,
    /// Growth ratio of the layers from the loaded zone to the faces.
    pub growth: f64,
}

impl Default for SolidSettings {
    fn default() -> Self {
        SolidSettings {
            h_over_module: 0.1,
            dz_over_module: 0.5,
            growth: 1.6,
        }
    }
}

/// One contact position of the check.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SolidPosition {
    /// Path position s, mm from the start of contact.
    pub s_mm: f64,
    /// Tooth pairs in contact at this position (the load is shared equally).
    pub pairs: usize,
    /// Transverse contact radius on the gear, mm.
    pub radius_mm: f64,
    /// Axial position of the contact, mm from the face z = 0.
    pub z_mm: f64,
    /// Semi-axes of the Hertz ellipse, mm.
    pub semi_axes_mm: [f64; 2],
    /// FE compliance along the common normal, µm/N.
    pub fe_um_per_n: f64,
}

/// The result of [`helical_gear`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SolidCheck {
    /// Per position.
    pub positions: Vec<SolidPosition>,
    /// Free degrees of freedom.
    pub dofs: usize,
    /// Wedges.
    pub wedges: usize,
    /// Layers along the face.
    pub layers: usize,
    /// Stored nonzeros of the lower triangle of K.
    pub nnz: usize,
    /// Boundary spacing on the loaded tooth, mm.
    pub h_mm: f64,
    /// Layer thickness in the loaded zone, mm.
    pub dz_mm: f64,
}

/// `n` path positions (s, pairs in contact) taken from the PEM's own curve
/// (so the PEM is evaluated exactly there): the contacts closest to
/// s = g (i + ½)/n.
pub fn path_positions(pem: &MeshStiffness, n: usize) -> Vec<(f64, usize)> {
    let g = pem.geometry.path_of_contact_mm;
    (0..n)
        .filter_map(|i| {
            let target = g * (i as f64 + 0.5) / n as f64;
            pem.curve
                .iter()
                .flat_map(|c| c.pairs.iter().map(move |p| (p.path_mm, c.pairs.len())))
                .min_by(|a, b| (a.0 - target).abs().total_cmp(&(b.0 - target).abs()))
        })
        .collect()
}

/// The PEM's tooth pair at path position `s` (None if its curve has no
/// contact there).
pub fn pem_pair(pem: &MeshStiffness, s: f64) -> Option<&PairContact> {
    pem.curve
        .iter()
        .flat_map(|c| c.pairs.iter())
        .find(|p| (p.path_mm - s).abs() < 1e-9)
}

/// The PEM's gear (member 2) compliance at path position `s`, µm/N: the
/// series sum of its bending, shear, axial and foundation stiffnesses (no
/// Hertz). The tooth terms scale as 1/(E·`loaded_width_mm`), the foundation
/// as 1/(E·`foundation_width_mm`).
pub fn pem_gear(pem: &MeshStiffness, s: f64) -> Option<f64> {
    pem_pair(pem, s).map(|p| {
        let (tooth, foundation) = p.gear_compliance_parts();
        tooth + foundation
    })
}

/// The gear's real transverse tooth (the transverse rack: coefficients scaled
/// by m_n/m_t, the tip rounding taken as the circle ρ* m_n, as in the PEM's
/// transverse sections).
pub fn transverse_tooth(pair: &GearPair) -> Result<ToothProfile, FeError> {
    let m = &pair.driven;
    let tf = &pair.tooth_form;
    let b = m.helix_angle_deg.to_radians();
    let an = m.pressure_angle_deg.to_radians();
    let mt = m.module_mm / b.cos();
    let k = m.module_mm / mt;
    let cutter = Cutter {
        module_mm: mt,
        alpha: (an.tan() / b.cos()).atan(),
        addendum: tf.addendum_coefficient * k,
        dedendum: tf.dedendum_coefficient * k,
        tip_radius: tf.tip_radius_coefficient * k,
        shift: m.profile_shift * k,
    };
    ToothProfile::gear(m.teeth as f64, &cutter, "driven").map_err(|e| FeError::Numerics {
        member: "driven".into(),
        what: e.to_string(),
    })
}

/// Layer interfaces over [0, b]: spacing `dz` over [lo, hi], growing by
/// `growth` toward both faces.
fn layer_planes(b: f64, lo: f64, hi: f64, dz: f64, growth: f64) -> Vec<f64> {
    let (lo, hi) = (lo.max(0.0), hi.min(b));
    let n_mid = ((hi - lo) / dz).ceil().max(1.0) as usize;
    let side = |len: f64| {
        // Steps dz·gᵏ until the side is covered, rescaled to fit exactly.
        let mut steps = Vec::new();
        let (mut h, mut sum) = (dz * growth, 0.0);
        while sum + 0.5 * h < len {
            steps.push(h);
            sum += h;
            h *= growth;
        }
        let f = if sum > 0.0 { len / sum } else { 0.0 };
        steps.iter().map(|s| s * f).collect::<Vec<f64>>()
    };
    let mut z = vec![lo];
    for st in side(lo) {
        z.push(z.last().copied().unwrap_or(lo) - st);
    }
    z.reverse();
    for i in 1..=n_mid {
        z.push(lo + (hi - lo) * i as f64 / n_mid as f64);
    }
    for st in side(b - hi) {
        z.push(z.last().copied().unwrap_or(hi) + st);
    }
    if let Some(f) = z.first_mut() {
        *f = 0.0;
    }
    if let Some(l) = z.last_mut() {
        *l = b;
    }
    z
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    a.map(|v| v / n)
}

/// Flank point (3-D), unit normal into the tooth and the tooth centre-line
/// measure point of the contact at transverse radius r and axial z.
fn flank_frame(p: &ToothProfile, twist: f64, r: f64, z: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let th = twist * z;
    let at = |r: f64| {
        let (x, h, _) = p.contact(r);
        solid::rotate([h, x], th)
    };
    let c = at(r);
    let dr = 1e-6 * p.module_mm;
    let (a, b) = (at(r + dr), at(r - dr));
    let tr = [a[0] - b[0], a[1] - b[1], 0.0];
    let tz = [-twist * c[1], twist * c[0], 1.0];
    let mut n = unit(cross(tr, tz));
    let (_, _, a1) = p.contact(r);
    let d2 = solid::rotate([-a1.cos(), -a1.sin()], th);
    if n[0] * d2[0] + n[1] * d2[1] < 0.0 {
        n = n.map(|v| -v);
    }
    let (xc, _, _) = p.contact(r);
    let m = solid::rotate([0.0, xc], th);
    ([c[0], c[1], z], n, [m[0], m[1], z])
}

/// One load case: contact point, direction, measure point and the Hertz
/// ellipse (centre, unit major-axis direction, semi-axes a ≥ b).
struct Case {
    c: [f64; 3],
    n: [f64; 3],
    measure: [f64; 3],
    major: [f64; 3],
    ab: [f64; 2],
    radius: f64,
}

/// The load cases at the positions: kinematics of the contact on the real
/// gear and the PEM's contact ellipse there.
fn cases(
    d: &Derived,
    pair: &GearPair,
    settings: &MeshSettings,
    p: &ToothProfile,
    twist: f64,
    at: &[(f64, usize)],
) -> Vec<Case> {
    let b = pair.driven.face_width_mm;
    let rb = p.base_radius_mm;
    let rho_pitch = (p.pitch_radius_mm.powi(2) - rb * rb).sqrt();
    let (_, n0, _) = flank_frame(p, twist, p.pitch_radius_mm, 0.0);
    let cos_bb = (1.0 - n0[2] * n0[2]).sqrt();
    let inv_e = |m: &gearscope_core::gear::Member| {
        (1.0 - m.material.poisson_ratio.powi(2)) / m.material.youngs_modulus_mpa
    };
    let e_star = 1.0 / (inv_e(&pair.driver) + inv_e(&pair.driven));
    at.iter()
        .map(|&(s, pairs)| {
            let ds = s - d.s_pitch;
            let rho_t = rho_pitch - ds * cos_bb;
            let r = (rb * rb + rho_t * rho_t)
                .sqrt()
                .clamp(p.form_radius_mm, p.tip_radius_mm);
            let z = 0.5 * b + ds * n0[2];
            let (c, n, measure) = flank_frame(p, twist, r, z);
            // Relative curvature in the tangent plane, basis (profile e2, generator g2).
            let k1 = 1.0 / (d.rho1_pitch + ds).max(1e-6);
            let k2 = 1.0 / (d.rho2_start - s).max(1e-6);
            let cp = (d.beta_b[0].tan() * d.beta_b[1].tan()).clamp(-1.0, 1.0);
            let sp = (1.0 - cp * cp).sqrt();
            let (kxx, kxy, kyy) = (k2 + k1 * cp * cp, k1 * cp * sp, k1 * sp * sp);
            let half_diff = ((kxx - kyy).powi(2) / 4.0 + kxy * kxy).sqrt();
            let mean = 0.5 * (kxx + kyy);
            // Direction of the smaller curvature = the ellipse's major axis.
            let phi = 0.5 * (2.0 * kxy).atan2(kxx - kyy) + std::f64::consts::FRAC_PI_2;
            let hp = hertz_point(
                settings.load_n / pairs.max(1) as f64,
                mean + half_diff,
                (mean - half_diff).max(1e-12),
                e_star,
            );
            let g2 = unit([-n[2] * n[0], -n[2] * n[1], 1.0 - n[2] * n[2]]);
            let e2 = cross(n, g2);
            let major = std::array::from_fn(|i| phi.cos() * e2[i] + phi.sin() * g2[i]);
            Case {
                c,
                n,
                measure,
                major,
                ab: [hp.semi_major_mm, hp.semi_minor_mm],
                radius: r,
            }
        })
        .collect()
}

/// The loaded flank's lateral faces: (wedge, local edge) over every 2-D
/// boundary edge of tooth 0's right involute flank, in every layer.
fn flank_faces(s: &Solid, p: &ToothProfile) -> Vec<(usize, usize)> {
    let m = &s.base;
    let mut count: HashMap<(usize, usize), usize> = HashMap::new();
    for t in &m.triangles {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut edges = Vec::new();
    for (ti, t) in m.triangles.iter().enumerate() {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            if count[&(a.min(b), a.max(b))] == 1
                && on_flank(p, m.nodes[a])
                && on_flank(p, m.nodes[b])
            {
                edges.push((ti, i));
            }
        }
    }
    let nt = m.triangles.len();
    (0..s.planes.len() - 1)
        .flat_map(|l| edges.iter().map(move |&(ti, i)| (l * nt + ti, i)))
        .collect()
}

/// Consistent nodal loads of the Hertz pressure of `case` (unit resultant
/// along n̂) into column `col` of `rhs`; 8×8 Gauss points per face.
fn load_case(
    s: &Solid,
    map: &[usize],
    faces: &[(usize, usize)],
    case: &Case,
    rhs: &mut faer::Mat<f64>,
    col: usize,
) -> Result<(), String> {
    let (gx, gw) = gauss8();
    let minor = cross(case.n, case.major);
    let [a, b] = case.ab;
    let mut acc: Vec<(usize, f64)> = Vec::new();
    let mut total = 0.0;
    for &(w, i) in faces {
        for (ti, wt) in gx.iter().zip(&gw) {
            for (zi, wz) in gx.iter().zip(&gw) {
                let (nsh, pos, area) = solid::lateral_point(s, w, i, 0.5 * (1.0 + ti), *zi);
                let dvec = [pos[0] - case.c[0], pos[1] - case.c[1], pos[2] - case.c[2]];
                let (u, v) = (dot(dvec, case.major) / a, dot(dvec, minor) / b);
                let q = 1.0 - u * u - v * v;
                if q <= 0.0 {
                    continue;
                }
                let wq = 0.5 * wt * wz * q.sqrt() * dot(area, area).sqrt();
                total += wq;
                for (k, &na) in nsh.iter().enumerate() {
                    acc.push((s.wedges[w][k], wq * na));
                }
            }
        }
    }
    if total.is_nan() || total <= 0.0 {
        return Err("the contact ellipse misses the loaded flank (mesh too coarse)".into());
    }
    for (node, f) in acc {
        for c in 0..3 {
            let g = map[3 * node + c];
            if g != usize::MAX {
                rhs[(g, col)] += case.n[c] * f / total;
            }
        }
    }
    Ok(())
}

/// 8-point Gauss–Legendre nodes and weights on [−1, 1] (Golub–Welsch by
/// Newton on the Legendre polynomial).
fn gauss8() -> ([f64; 8], [f64; 8]) {
    let n = 8;
    let (mut x, mut w) = ([0.0; 8], [0.0; 8]);
    for i in 0..n {
        let mut t = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..50 {
            let (mut p0, mut p1) = (1.0, t);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * t * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (t * p1 - p0) / (t * t - 1.0);
            let step = p1 / dp;
            t -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        x[i] = t;
        w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
    }
    (x, w)
}

/// The boundary spacing h (mm) on the loaded tooth, after checking the bore
/// and that h resolves the fillet (the 2-D check's bounds).
fn checked_spacing(p: &ToothProfile, bore: f64, h_over_module: f64) -> Result<f64, FeError> {
    if !(bore > 0.0 && bore < p.root_radius_mm) {
        return Err(FeError::Bore {
            member: "driven".into(),
            bore_mm: bore,
            root_mm: p.root_radius_mm,
        });
    }
    let h = h_over_module * p.module_mm;
    let max_h = p.cutter_tip_radius_mm.max(0.05 * p.module_mm) / 1.5;
    if !(h > 0.0 && h <= max_h) {
        return Err(FeError::TooCoarse {
            member: "driven".into(),
            h_mm: h,
            max_mm: max_h,
        });
    }
    Ok(h)
}

/// Every load case's contact on the face [0, b]: a face narrower than the
/// path's axial travel has no gear under some contacts.
fn on_face(cs: &[Case], at: &[(f64, usize)], b: f64) -> Result<(), String> {
    match cs
        .iter()
        .zip(at)
        .find(|(c, _)| !(0.0..=b).contains(&c.c[2]))
    {
        Some((c, &(s, _))) => Err(format!(
            "the contact at s = {} mm lies at z = {} mm, off the face [0, {}] (driven.face_width_mm): the face is narrower than the path's axial travel",
            gearscope_core::numfmt::msg_num(s),
            gearscope_core::numfmt::msg_num(c.c[2]),
            gearscope_core::numfmt::msg_num(b)
        )),
        None => Ok(()),
    }
}

/// The transverse nodes held by `clamp`: the bore's, or every node on or
/// inside the root circle.
fn held_nodes(m2: &mesh::Mesh, p: &ToothProfile, clamp: Clamp) -> Vec<usize> {
    match clamp {
        Clamp::Bore => m2.clamped.clone(),
        Clamp::RootCircle => {
            let rf = p.root_radius_mm * (1.0 + 1e-9);
            (0..m2.nodes.len())
                .filter(|&i| m2.nodes[i][0].hypot(m2.nodes[i][1]) <= rf)
                .collect()
        }
    }
}

/// Solve the 3-D check of the crossed pair's gear at the path positions `at`
/// (from [`path_positions`]), clamped at the bore.
pub fn helical_gear(
    pair: &GearPair,
    settings: &MeshSettings,
    fe: &SolidSettings,
    at: &[(f64, usize)],
) -> Result<SolidCheck, FeError> {
    helical_gear_clamped(pair, settings, fe, at, Clamp::Bore)
}

/// [`helical_gear`] with a choice of what is held: [`Clamp::RootCircle`]
/// fixes every node on or inside the root circle, through the whole face, so
/// the result is the tooth alone; the bore result minus it is the body's part
/// (the fillet foundation's), as in the 2-D check.
pub fn helical_gear_clamped(
    pair: &GearPair,
    settings: &MeshSettings,
    fe: &SolidSettings,
    at: &[(f64, usize)],
    clamp: Clamp,
) -> Result<SolidCheck, FeError> {
    let num = |what: String| FeError::Numerics {
        member: "driven".into(),
        what,
    };
    if pair.kind != PairKind::WormHelical {
        return Err(num(format!(
            "pair.kind = {}: the 3-D check is for the crossed pair (allowed: worm-helical)",
            pair.kind.as_str()
        )));
    }
    let mut warnings = Vec::new();
    let d = derive(pair, settings.worm_model, &mut warnings).map_err(|e| num(e.to_string()))?;
    let p = transverse_tooth(pair)?;
    let m = &pair.driven;
    let bore = m.bore_radius_mm;
    let h = checked_spacing(&p, bore, fe.h_over_module)?;
    let twist = m.helix_angle_deg.to_radians().tan() / p.pitch_radius_mm;
    let cs = cases(&d, pair, settings, &p, twist, at);
    on_face(&cs, at, m.face_width_mm).map_err(num)?;
    let reach = cs.iter().map(|c| c.ab[0]).fold(0.0, f64::max) + p.module_mm;
    let zs = cs.iter().map(|c| c.c[2]);
    let lo = zs.clone().fold(f64::INFINITY, f64::min) - reach;
    let hi = zs.fold(f64::NEG_INFINITY, f64::max) + reach;
    let dz = fe.dz_over_module * p.module_mm;
    let planes = layer_planes(m.face_width_mm, lo, hi, dz, fe.growth);
    let m2 = mesh::gear_mesh(&p, bore, h).map_err(num)?;
    let s = solid::extrude(&m2, &planes, twist).map_err(num)?;
    let nl = planes.len() - 1;
    let clamped = solid::fix_lines(&s, &held_nodes(&m2, &p, clamp), [true; 3]);
    let f = solid::factor(
        &s,
        &clamped,
        m.material.youngs_modulus_mpa,
        m.material.poisson_ratio,
    )
    .map_err(num)?;
    let faces = flank_faces(&s, &p);
    let mut rhs = faer::Mat::<f64>::zeros(f.dofs, cs.len());
    for (col, case) in cs.iter().enumerate() {
        load_case(&s, &f.map, &faces, case, &mut rhs, col).map_err(num)?;
    }
    f.solve(&mut rhs);
    let positions = cs
        .iter()
        .zip(at)
        .enumerate()
        .map(|(col, (case, &(s_mm, pairs)))| {
            let u = solid::displacement(&s, &f, &rhs, col, case.measure)
                .ok_or_else(|| num("measure point outside the mesh".into()))?;
            Ok(SolidPosition {
                s_mm,
                pairs,
                radius_mm: case.radius,
                z_mm: case.c[2],
                semi_axes_mm: case.ab,
                fe_um_per_n: 1e3 * dot(u, case.n),
            })
        })
        .collect::<Result<Vec<_>, FeError>>()?;
    Ok(SolidCheck {
        positions,
        dofs: f.dofs,
        wedges: s.wedges.len(),
        layers: nl,
        nnz: f.nnz,
        h_mm: h,
        dz_mm: dz,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Plane, compliance};
    use gearscope_core::stiffness::tooth::Cutter;

    /// The normal of the swept flank is the involute helicoid's: its axial
    /// component is sin β_b = sin β cos α_n at every radius and section.
    #[test]
    fn swept_flank_normal_has_the_base_helix_angle() {
        let pair = gearscope_core::preset::Preset::builtin("default")
            .unwrap()
            .gear_pair();
        let p = transverse_tooth(&pair).unwrap();
        let m = &pair.driven;
        let (b, an) = (
            m.helix_angle_deg.to_radians(),
            m.pressure_angle_deg.to_radians(),
        );
        let twist = b.tan() / p.pitch_radius_mm;
        for (r, z) in [
            (p.form_radius_mm + 0.01, 0.0),
            (p.pitch_radius_mm, 1.3),
            (p.tip_radius_mm - 0.01, 2.5),
        ] {
            let (_, n, _) = flank_frame(&p, twist, r, z);
            assert!(
                (n[2].abs() - b.sin() * an.cos()).abs() < 1e-7,
                "r {r}: n_z {}",
                n[2]
            );
        }
    }

    /// A zero-helix gear extruded over 1 mm with u_z = 0 on both faces and a
    /// z-uniform line load is in plane strain: the 3-D FE must reproduce the
    /// 2-D FE (same transverse mesh, same nodal load weights) to round-off.
    #[test]
    fn zero_helix_plane_strain_equals_the_2d_fe() {
        let cutter = Cutter {
            module_mm: 2.0,
            alpha: 20f64.to_radians(),
            addendum: 1.0,
            dedendum: 1.25,
            tip_radius: 0.38,
            shift: 0.0,
        };
        let p = ToothProfile::gear(20.0, &cutter, "driven").unwrap();
        let (bore, h, e, nu) = (0.5 * p.root_radius_mm, 0.3, 206_000.0, 0.3);
        let r = 0.5 * (p.form_radius_mm + p.tip_radius_mm);
        let fe2 = compliance("driven", &p, bore, e, nu, Plane::Strain, &[r], h).unwrap();
        let m = mesh::gear_mesh(&p, bore, h).unwrap();
        let s = solid::extrude(&m, &[0.0, 0.5, 1.0], 0.0).unwrap();
        let mut fixed = solid::fix_lines(&s, &m.clamped, [true; 3]);
        for k in [0, 2] {
            for i in 0..s.n2 {
                fixed[3 * (k * s.n2 + i) + 2] = true;
            }
        }
        let f = solid::factor(&s, &fixed, e, nu).unwrap();
        // The 2-D check's load: elliptic weights on the flank nodes near the contact.
        let (xc, hc, a1) = p.contact(r);
        let half = (0.05 * p.module_mm).max(1.6 * h);
        let dir = [-a1.cos(), -a1.sin(), 0.0];
        let mut w: Vec<(usize, f64)> = Vec::new();
        for (i, q) in m.nodes.iter().enumerate() {
            let dist = (q[0] - hc).hypot(q[1] - xc);
            if dist < half && !m.clamped.contains(&i) && on_flank(&p, *q) {
                w.push((i, (1.0 - (dist / half).powi(2)).sqrt()));
            }
        }
        let tot: f64 = w.iter().map(|x| x.1).sum();
        let mut rhs = faer::Mat::<f64>::zeros(f.dofs, 1);
        let g = (0.6f64).sqrt();
        for (i, wi) in w {
            // A line load along z through node i, consistent in every layer.
            let (ti, k) = m
                .triangles
                .iter()
                .enumerate()
                .find_map(|(ti, t)| t.iter().position(|&v| v == i).map(|k| (ti, k)))
                .unwrap();
            let xi = [
                [0.0, 0.0],
                [1.0, 0.0],
                [0.0, 1.0],
                [0.5, 0.0],
                [0.5, 0.5],
                [0.0, 0.5],
            ][k];
            for l in 0..2 {
                let wedge = s.wedges[l * m.triangles.len() + ti];
                for (z, wz) in [(-g, 5.0 / 9.0), (0.0, 8.0 / 9.0), (g, 5.0 / 9.0)] {
                    let (n, _) = solid::shape(xi, z);
                    for (a, &node) in wedge.iter().enumerate() {
                        for (c, dc) in dir.iter().enumerate() {
                            let dof = f.map[3 * node + c];
                            if dof != usize::MAX {
                                rhs[(dof, 0)] += wi / tot * n[a] * dc * wz * 0.25;
                            }
                        }
                    }
                }
            }
        }
        f.solve(&mut rhs);
        let u = solid::displacement(&s, &f, &rhs, 0, [0.0, xc, 0.5]).unwrap();
        let fe3 = 1e3 * dot(u, dir);
        let rel = fe3 / fe2.compliance[0] - 1.0;
        assert!(
            rel.abs() < 1e-8,
            "3-D {fe3} vs 2-D {} ({rel:+.2e})",
            fe2.compliance[0]
        );
    }
}
