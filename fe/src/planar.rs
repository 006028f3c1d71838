//! 2-D linear-elastic finite-element check of one member's tooth + body
//! compliance: the whole gear (all teeth) clamped at the bore, quadratic (P2)
//! triangles ([`crate::gear_mesh`]), one sparse Cholesky factorisation (faer)
//! shared by every load case.
//!
//! Conventions: mm, N, MPa; face width 1 mm (compliances in µm·mm/N, i.e. µm
//! per N for 1 mm of face). Loaded tooth = tooth 0, centre line along +y, load
//! on its right flank (x > 0) at flank radius r: a 1 N resultant along the line
//! of action, pushing into the tooth, spread over the flank nodes within a
//! half-width a of the contact with elliptic (Hertzian) weights. Measure: the
//! displacement along the line of action of the tooth centre-line point at the
//! contact's centre-line coordinate x_c (this leaves out the local indentation,
//! which the Hertz term covers) — the `fe_cl` measure of the project's
//! reference FE.

use crate::gear_mesh as mesh;
use faer::Side;
use faer::prelude::Solve;
use faer::sparse::{SparseColMat, Triplet};
use gearscope_core::stiffness::tooth::ToothProfile;

/// Plane stress or plane strain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Plane {
    /// σ_zz = 0 (thin gear).
    Stress,
    /// ε_zz = 0 (wide gear).
    Strain,
}

/// FE failure, naming the member and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeError {
    /// The bore does not fit inside the root circle.
    #[error("{member}.bore_radius_mm = {bore_mm} must be in (0, root radius {root_mm:.4} mm)")]
    Bore {
        /// Member.
        member: String,
        /// Bore radius.
        bore_mm: f64,
        /// Root radius.
        root_mm: f64,
    },
    /// The mesh is too coarse to resolve the fillet.
    #[error(
        "{member}: mesh spacing {h_mm:.4} mm does not resolve the fillet (needs <= {max_mm:.4} mm)"
    )]
    TooCoarse {
        /// Member.
        member: String,
        /// Spacing.
        h_mm: f64,
        /// Largest allowed.
        max_mm: f64,
    },
    /// Too many teeth for meshing the whole gear.
    #[error(
        "{member}.teeth = {teeth} is outside the FE check's range [1, {max}] (the whole gear is meshed)"
    )]
    Teeth {
        /// Member.
        member: String,
        /// Teeth of the (virtual) spur gear.
        teeth: f64,
        /// Largest allowed.
        max: u32,
    },
    /// Meshing or factorisation failed.
    #[error("{member}: {what}")]
    Numerics {
        /// Member.
        member: String,
        /// What failed.
        what: String,
    },
}

/// Elasticity matrix D (Voigt, engineering shear strain).
fn elasticity(e: f64, nu: f64, plane: Plane) -> [[f64; 3]; 3] {
    let (e, nu) = match plane {
        Plane::Stress => (e, nu),
        Plane::Strain => (e / (1.0 - nu * nu), nu / (1.0 - nu)),
    };
    let c = e / (1.0 - nu * nu);
    [
        [c, c * nu, 0.0],
        [c * nu, c, 0.0],
        [0.0, 0.0, c * (1.0 - nu) / 2.0],
    ]
}

/// P2 shape functions and their barycentric derivatives at L = (l0, l1, l2).
fn p2(l: [f64; 3]) -> ([f64; 6], [[f64; 3]; 6]) {
    let [a, b, c] = l;
    let n = [
        a * (2.0 * a - 1.0),
        b * (2.0 * b - 1.0),
        c * (2.0 * c - 1.0),
        4.0 * a * b,
        4.0 * b * c,
        4.0 * c * a,
    ];
    let d = [
        [4.0 * a - 1.0, 0.0, 0.0],
        [0.0, 4.0 * b - 1.0, 0.0],
        [0.0, 0.0, 4.0 * c - 1.0],
        [4.0 * b, 4.0 * a, 0.0],
        [0.0, 4.0 * c, 4.0 * b],
        [4.0 * c, 0.0, 4.0 * a],
    ];
    (n, d)
}

/// Element stiffness (12×12, dofs [u0, v0, u1, v1, …]) of a straight-sided
/// P2 triangle, 3-point rule (exact for the degree-2 integrand).
fn element(x: &[[f64; 2]; 3], d: &[[f64; 3]; 3]) -> [[f64; 12]; 12] {
    let det = (x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[2][0] - x[0][0]) * (x[1][1] - x[0][1]);
    let area = 0.5 * det.abs();
    // ∇L_i = (y_j − y_k, x_k − x_j)/det.
    let g = |i: usize| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        [(x[j][1] - x[k][1]) / det, (x[k][0] - x[j][0]) / det]
    };
    let gl = [g(0), g(1), g(2)];
    let mut ke = [[0.0; 12]; 12];
    for q in [
        [2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0],
        [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
        [1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0],
    ] {
        let (_, dl) = p2(q);
        let mut b = [[0.0; 12]; 3];
        for (a, dla) in dl.iter().enumerate() {
            let dx: f64 = (0..3).map(|i| dla[i] * gl[i][0]).sum();
            let dy: f64 = (0..3).map(|i| dla[i] * gl[i][1]).sum();
            b[0][2 * a] = dx;
            b[1][2 * a + 1] = dy;
            b[2][2 * a] = dy;
            b[2][2 * a + 1] = dx;
        }
        let w = area / 3.0;
        for i in 0..12 {
            let db: [f64; 3] = std::array::from_fn(|r| (0..3).map(|s| d[r][s] * b[s][i]).sum());
            for j in 0..12 {
                ke[j][i] += w * (0..3).map(|r| b[r][j] * db[r]).sum::<f64>();
            }
        }
    }
    ke
}

/// Barycentric coordinates of p in the straight triangle x.
fn barycentric(x: &[[f64; 2]; 3], p: [f64; 2]) -> [f64; 3] {
    let det = (x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[2][0] - x[0][0]) * (x[1][1] - x[0][1]);
    let l1 =
        ((p[0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[2][0] - x[0][0]) * (p[1] - x[0][1])) / det;
    let l2 =
        ((x[1][0] - x[0][0]) * (p[1] - x[0][1]) - (p[0] - x[0][0]) * (x[1][1] - x[0][1])) / det;
    [1.0 - l1 - l2, l1, l2]
}

/// Lower-triangle triplets of the global stiffness (clamped dofs removed;
/// `map` = node → free-node index or `usize::MAX`).
fn assemble(m: &mesh::Mesh, map: &[usize], d: &[[f64; 3]; 3]) -> Vec<Triplet<usize, usize, f64>> {
    let mut trip = Vec::with_capacity(m.triangles.len() * 78);
    for t in &m.triangles {
        let x = [m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]];
        let ke = element(&x, d);
        for a in 0..12 {
            let ga = map[t[a / 2]];
            if ga == usize::MAX {
                continue;
            }
            for b in 0..12 {
                let gb = map[t[b / 2]];
                if gb == usize::MAX {
                    continue;
                }
                let (r, c) = (2 * ga + a % 2, 2 * gb + b % 2);
                if r >= c {
                    trip.push(Triplet::new(r, c, ke[a][b]));
                }
            }
        }
    }
    trip
}

/// FE compliance (µm·mm/N) at each contact radius of `radii`.
pub struct FeResult {
    /// Compliance per radius, µm·mm/N.
    pub compliance: Vec<f64>,
    /// Degrees of freedom.
    pub dofs: usize,
    /// Triangles.
    pub triangles: usize,
}

/// Most teeth of a gear the FE check meshes whole.
pub const MAX_TEETH: u32 = 300;

/// The coarsest boundary spacing (mm) that resolves the fillet:
/// max(ρ, 0.05 m)/1.5.
pub fn max_spacing(p: &ToothProfile) -> f64 {
    p.cutter_tip_radius_mm.max(0.05 * p.module_mm) / 1.5
}

/// What is held fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clamp {
    /// The bore circle (tooth + body: the gear's compliance).
    Bore,
    /// Every node inside or on the root circle (the tooth alone, the
    /// `fe_tooth_cl` measure of the reference FE); the body part of the
    /// compliance is the difference from [`Clamp::Bore`].
    RootCircle,
}

/// Solve the whole-gear problem for unit loads at `radii` (flank radii of
/// tooth 0's involute). `h` is the boundary spacing on the loaded tooth (mm).
#[allow(clippy::too_many_arguments)]
pub fn compliance(
    member: &str,
    p: &ToothProfile,
    bore: f64,
    e: f64,
    nu: f64,
    plane: Plane,
    radii: &[f64],
    h: f64,
) -> Result<FeResult, FeError> {
    compliance_clamped(member, p, bore, (e, nu, plane), radii, h, Clamp::Bore)
}

/// [`compliance`] with a choice of what is clamped; `material` = (E, ν, plane).
pub fn compliance_clamped(
    member: &str,
    p: &ToothProfile,
    bore: f64,
    material: (f64, f64, Plane),
    radii: &[f64],
    h: f64,
    clamp: Clamp,
) -> Result<FeResult, FeError> {
    let (e, nu, plane) = material;
    if !(bore > 0.0 && bore < p.root_radius_mm) {
        return Err(FeError::Bore {
            member: member.into(),
            bore_mm: bore,
            root_mm: p.root_radius_mm,
        });
    }
    if !(p.teeth >= 1.0 && p.teeth <= MAX_TEETH as f64) {
        return Err(FeError::Teeth {
            member: member.into(),
            teeth: p.teeth,
            max: MAX_TEETH,
        });
    }
    let max_h = max_spacing(p);
    if !(h > 0.0 && h <= max_h) {
        return Err(FeError::TooCoarse {
            member: member.into(),
            h_mm: h,
            max_mm: max_h,
        });
    }
    let num = |what: String| FeError::Numerics {
        member: member.into(),
        what,
    };
    let m = mesh::gear_mesh(p, bore, h).map_err(num)?;
    // Dof numbering without the clamped nodes.
    let mut map = vec![usize::MAX; m.nodes.len()];
    let mut n = 0;
    let mut clamped: std::collections::HashSet<usize> = m.clamped.iter().copied().collect();
    if clamp == Clamp::RootCircle {
        let rf = p.root_radius_mm * (1.0 + 1e-9);
        clamped.extend((0..m.nodes.len()).filter(|&i| m.nodes[i][0].hypot(m.nodes[i][1]) <= rf));
    }
    for (i, slot) in map.iter_mut().enumerate() {
        if !clamped.contains(&i) {
            *slot = n;
            n += 1;
        }
    }
    let trip = assemble(&m, &map, &elasticity(e, nu, plane));
    let k = SparseColMat::<usize, f64>::try_new_from_triplets(2 * n, 2 * n, &trip)
        .map_err(|e| num(format!("sparse assembly: {e:?}")))?;
    let llt = k
        .sp_cholesky(Side::Lower)
        .map_err(|e| num(format!("Cholesky factorisation: {e:?}")))?;
    let (mut rhs, measure) = loads(member, p, &m, &map, 2 * n, radii, h)?;
    llt.solve_in_place(rhs.as_mut());
    let out = measure
        .iter()
        .enumerate()
        .map(|(col, (pt, dir))| {
            displacement(&m, &map, &rhs, col, *pt)
                .map(|u| 1e3 * (u[0] * dir[0] + u[1] * dir[1]))
                .ok_or_else(|| num("measure point outside the mesh".into()))
        })
        .collect::<Result<Vec<f64>, FeError>>()?;
    Ok(FeResult {
        compliance: out,
        dofs: 2 * n,
        triangles: m.triangles.len(),
    })
}

/// Displacement (u_x, u_y) of solution column `col` at point `pt` (P2 interpolation).
fn displacement(
    m: &mesh::Mesh,
    map: &[usize],
    u: &faer::Mat<f64>,
    col: usize,
    pt: [f64; 2],
) -> Option<[f64; 2]> {
    let corners = |t: &[usize; 6]| [m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]];
    let t = m
        .triangles
        .iter()
        .find(|t| barycentric(&corners(t), pt).iter().all(|&v| v >= -1e-12))?;
    let (nsh, _) = p2(barycentric(&corners(t), pt));
    let mut out = [0.0; 2];
    for (a, &na) in nsh.iter().enumerate() {
        let g = map[t[a]];
        if g != usize::MAX {
            out[0] += na * u[(2 * g, col)];
            out[1] += na * u[(2 * g + 1, col)];
        }
    }
    Some(out)
}

/// Load vectors (one column per radius) and the measure point and direction
/// of each.
#[allow(clippy::type_complexity)]
fn loads(
    member: &str,
    p: &ToothProfile,
    m: &mesh::Mesh,
    map: &[usize],
    ndof: usize,
    radii: &[f64],
    h: f64,
) -> Result<(faer::Mat<f64>, Vec<([f64; 2], [f64; 2])>), FeError> {
    let mut rhs = faer::Mat::<f64>::zeros(ndof, radii.len());
    let mut measure = Vec::new();
    for (col, &r) in radii.iter().enumerate() {
        let (xc, hc, a1) = p.contact(r);
        let dir = [-a1.cos(), -a1.sin()];
        let c = [hc, xc];
        // Flank nodes near the contact, elliptic weights.
        let half = load_half_width(p, h);
        let mut w = Vec::new();
        for (i, q) in m.nodes.iter().enumerate() {
            let dist = (q[0] - c[0]).hypot(q[1] - c[1]);
            if dist < half && map[i] != usize::MAX && on_flank(p, *q) {
                w.push((i, (1.0 - (dist / half).powi(2)).sqrt()));
            }
        }
        let tot: f64 = w.iter().map(|x| x.1).sum();
        if tot <= 0.0 {
            return Err(FeError::TooCoarse {
                member: member.into(),
                h_mm: h,
                max_mm: half,
            });
        }
        for (i, wi) in w {
            let g = map[i];
            rhs[(2 * g, col)] += dir[0] * wi / tot;
            rhs[(2 * g + 1, col)] += dir[1] * wi / tot;
        }
        measure.push(([0.0, xc], dir));
    }
    Ok((rhs, measure))
}

/// Half-width of the load's elliptic pressure along the flank, mm: 0.05 m,
/// or 1.6 h where the mesh is coarser (at least three flank nodes).
pub fn load_half_width(p: &ToothProfile, h: f64) -> f64 {
    (0.05 * p.module_mm).max(1.6 * h)
}

/// Whether q lies on tooth 0's right involute flank (within round-off of the mesh).
pub(crate) fn on_flank(p: &ToothProfile, q: [f64; 2]) -> bool {
    let r = q[0].hypot(q[1]);
    if r < p.form_radius_mm || r > p.tip_radius_mm || q[0] <= 0.0 {
        return false;
    }
    let psi = q[0].atan2(q[1]);
    (psi - p.involute_half_angle(r)).abs() * r < 1e-3 * p.module_mm
}
