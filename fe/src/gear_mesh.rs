//! Triangle mesh of one whole spur gear (all teeth, bore hole) for the 2-D FE
//! check: the boundary is the real tooth outline ([`ToothProfile`]) repeated
//! z times with the root arcs between teeth and the bore circle; spade's
//! constrained Delaunay refinement (angle limit 25°) fills it, graded by the
//! boundary spacing: fine on the loaded tooth (tooth 0, centre line along +y)
//! and both its fillets, medium on its neighbours, coarse elsewhere.
//! Then every edge gets a mid-side node (quadratic P2 triangles, straight sides).
//!
//! Units: mm. Node order of a triangle: vertices 0, 1, 2 counter-clockwise,
//! then the mid-side nodes of edges 01, 12, 20.

use gearscope_core::stiffness::tooth::ToothProfile;
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};
use std::collections::HashMap;
use std::f64::consts::PI;

/// A P2 triangle mesh.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Node coordinates (x, y), mm.
    pub nodes: Vec<[f64; 2]>,
    /// Triangles: 3 vertices then 3 mid-side nodes.
    pub triangles: Vec<[usize; 6]>,
    /// Nodes on the bore (clamped).
    pub clamped: Vec<usize>,
    /// Smallest boundary spacing used, mm.
    pub h_min: f64,
}

/// Resample a polyline by arc length with spacing from `size(point)`.
fn resample(poly: &[[f64; 2]], size: &dyn Fn([f64; 2]) -> f64) -> Vec<[f64; 2]> {
    let mut cum = vec![0.0];
    for w in poly.windows(2) {
        let d = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        cum.push(cum.last().copied().unwrap_or(0.0) + d);
    }
    let total = *cum.last().unwrap_or(&0.0);
    let at = |s: f64| {
        let i = cum.partition_point(|&c| c <= s).clamp(1, poly.len() - 1);
        let f = ((s - cum[i - 1]) / (cum[i] - cum[i - 1]).max(1e-300)).clamp(0.0, 1.0);
        [
            poly[i - 1][0] + f * (poly[i][0] - poly[i - 1][0]),
            poly[i - 1][1] + f * (poly[i][1] - poly[i - 1][1]),
        ]
    };
    let mut out = vec![poly[0]];
    let mut s = 0.0;
    loop {
        let h = size(at(s)).max(1e-6);
        if s + 1.5 * h >= total {
            break;
        }
        s += h;
        out.push(at(s));
    }
    out
}

fn rot(p: [f64; 2], a: f64) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// The outer boundary of the gear, counter-clockwise, dense (unresampled).
fn outline(p: &ToothProfile) -> Vec<[f64; 2]> {
    let z = p.teeth.round() as usize;
    let flank = p.flank_outline(120);
    let pitch = 2.0 * PI / z as f64;
    let (rf, ra) = (p.root_radius_mm, p.tip_radius_mm);
    let (tf, ta) = (p.fillet_root_half_angle_rad, p.involute_half_angle(ra));
    let mut pts = Vec::new();
    for i in 0..z {
        let g = i as f64 * pitch;
        // Right flank (x > 0 of the tooth frame) root → tip, then the tip arc,
        // the left flank tip → root and the root arc to the next tooth.
        pts.extend(flank.iter().map(|&(x, h)| rot([h, x], g)));
        for k in 1..20 {
            let a = -ta + 2.0 * ta * k as f64 / 20.0;
            pts.push(rot([-ra * a.sin(), ra * a.cos()], g));
        }
        pts.extend(flank.iter().rev().map(|&(x, h)| rot([-h, x], g)));
        for k in 1..40 {
            let a = tf + (pitch - 2.0 * tf) * k as f64 / 40.0;
            pts.push(rot([-rf * a.sin(), rf * a.cos()], g));
        }
    }
    pts
}

/// P2 nodes and triangles of the refined triangulation (excluded faces
/// dropped), and the clamped nodes: those of the constraint edges inside
/// radius `r_clamp` (the bore).
#[allow(clippy::type_complexity)]
fn p2_mesh(
    cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>,
    excluded_faces: &[spade::handles::FixedFaceHandle<spade::handles::InnerTag>],
    r_clamp: f64,
) -> (Vec<[f64; 2]>, Vec<[usize; 6]>, Vec<usize>) {
    let excluded: std::collections::HashSet<_> = excluded_faces.iter().copied().collect();
    let mut nodes: Vec<[f64; 2]> = cdt
        .vertices()
        .map(|v| [v.position().x, v.position().y])
        .collect();
    let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
    let mut triangles = Vec::new();
    for f in cdt.inner_faces() {
        if excluded.contains(&f.fix()) {
            continue;
        }
        let v = f.vertices().map(|v| v.fix().index());
        let mut mk = |a: usize, b: usize| {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                let (pa, pb) = (nodes[a], nodes[b]);
                nodes.push([0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])]);
                nodes.len() - 1
            })
        };
        let (m01, m12, m20) = (mk(v[0], v[1]), mk(v[1], v[2]), mk(v[2], v[0]));
        triangles.push([v[0], v[1], v[2], m01, m12, m20]);
    }
    let mut clamped = Vec::new();
    for e in cdt.undirected_edges() {
        if !cdt.is_constraint_edge(e.fix()) {
            continue;
        }
        let [a, b] = e.vertices().map(|v| v.fix().index());
        let r = |i: usize| nodes[i][0].hypot(nodes[i][1]);
        if r(a) < r_clamp && r(b) < r_clamp {
            clamped.extend([a, b]);
            if let Some(&k) = mid.get(&(a.min(b), a.max(b))) {
                clamped.push(k);
            }
        }
    }
    clamped.sort_unstable();
    clamped.dedup();
    (nodes, triangles, clamped)
}

/// Build the mesh; `h` is the boundary spacing on the loaded tooth, mm.
pub fn gear_mesh(p: &ToothProfile, bore: f64, h: f64) -> Result<Mesh, String> {
    let z = p.teeth.round() as usize;
    let pitch = 2.0 * PI / z as f64;
    let m = p.module_mm;
    let size = |q: [f64; 2]| {
        // Angular distance from the loaded tooth's centre line (+y).
        let ang = q[0].atan2(q[1]).abs();
        let teeth_away = ang / pitch;
        if teeth_away < 0.75 {
            h
        } else if teeth_away < 1.75 {
            (2.0 * h).min(m / 2.0).max(h)
        } else {
            (4.0 * h).max(m / 2.0).min(m)
        }
    };
    let mut outer = outline(p);
    outer.push(outer[0]);
    let outer = resample(&outer, &size);
    let n_bore = ((2.0 * PI * bore / (1.5 * m).min(bore)).ceil() as usize).max(24);
    let bore_pts: Vec<[f64; 2]> = (0..n_bore)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / n_bore as f64;
            [bore * a.cos(), bore * a.sin()]
        })
        .collect();
    let mut verts: Vec<Point2<f64>> = Vec::new();
    let mut edges = Vec::new();
    for ring in [&outer, &bore_pts] {
        let base = verts.len();
        let n = ring.len();
        verts.extend(ring.iter().map(|q| Point2::new(q[0], q[1])));
        edges.extend((0..n).map(|k| [base + k, base + (k + 1) % n]));
    }
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(verts, edges)
        .map_err(|e| format!("triangulation failed: {e:?}"))?;
    // Body elements: area ≤ m² at the default spacing h = 0.05 m, scaled with
    // h² so that h → h/2 refines the whole mesh.
    let area_max = m * m * (h / (0.05 * m)).powi(2);
    let res = cdt.refine(
        RefinementParameters::<f64>::new()
            .exclude_outer_faces(true)
            .with_angle_limit(AngleLimit::from_deg(25.0))
            .with_max_allowed_area(area_max)
            .with_max_additional_vertices(2_000_000),
    );
    if !res.refinement_complete {
        return Err("mesh refinement did not complete".into());
    }
    let (nodes, triangles, clamped) =
        p2_mesh(&cdt, &res.excluded_faces, 0.5 * (bore + p.root_radius_mm));
    Ok(Mesh {
        nodes,
        triangles,
        clamped,
        h_min: h,
    })
}
