//! 3-D linear elasticity on a transverse P2 triangle mesh ([`crate::gear_mesh::Mesh`])
//! extruded along z in layers, each plane of nodes rotated about the z axis by
//! θ(z) = twist·z (a helical sweep: twist = tan β / r for helix angle β at
//! radius r, i.e. tan β_b / r_b), into quadratic 15-node wedges (serendipity
//! prisms). Assembled straight into a compressed lower-triangular matrix
//! (clamped dofs eliminated) and factorised once with faer's sparse Cholesky;
//! every load case is one right-hand side of that factorisation.
//!
//! Conventions: mm, N, MPa; displacements in mm per the applied load.
//! Node numbering: full planes k = 0..=L (the layer interfaces, at `planes[k]`)
//! carry every 2-D node, id = k·n2 + i; the mid plane of layer l carries the
//! 2-D vertices only, id = (L + 1)·n2 + l·nv + i. Wedge node order: bottom
//! corners 0–2, top corners 3–5, bottom mid-edges 6–8 (edges 01, 12, 20), top
//! mid-edges 9–11, mid-height nodes 12–14 above corners 0–2. Local
//! coordinates: barycentric (L0, L1, L2) of the triangle, ζ ∈ [−1, 1] from the
//! bottom to the top plane. Dof order: (u_x, u_y, u_z) per free node.

use crate::gear_mesh::Mesh;
use faer::Side;
use faer::prelude::Solve;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use rayon::prelude::*;

/// An extruded wedge mesh.
#[derive(Debug, Clone)]
pub struct Solid {
    /// Node coordinates (x, y, z), mm.
    pub nodes: Vec<[f64; 3]>,
    /// Wedges, 15 nodes each (order in the module docs).
    pub wedges: Vec<[usize; 15]>,
    /// The 2-D mesh that was extruded.
    pub base: Mesh,
    /// 2-D nodes per full plane.
    pub n2: usize,
    /// 2-D vertices (the nodes of a mid plane).
    pub nv: usize,
    /// z of the layer interfaces, increasing.
    pub planes: Vec<f64>,
    /// Rotation per mm of z, rad/mm.
    pub twist: f64,
}

/// Rotate (x, y) by angle a about the origin.
pub fn rotate(p: [f64; 2], a: f64) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// Extrude `m` over the layer interfaces `planes` (increasing z) with
/// `twist` rad/mm.
pub fn extrude(m: &Mesh, planes: &[f64], twist: f64) -> Result<Solid, String> {
    if planes.len() < 2
        || planes
            .windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err("layer planes must be at least two increasing z values".into());
    }
    let nv = m
        .triangles
        .iter()
        .flat_map(|t| t[..3].iter())
        .max()
        .map_or(0, |&v| v + 1);
    if m.triangles.iter().any(|t| t[3..].iter().any(|&k| k < nv)) {
        return Err("2-D mesh: vertices must be numbered before mid-side nodes".into());
    }
    let (n2, nl) = (m.nodes.len(), planes.len() - 1);
    let at = |p: [f64; 2], z: f64| {
        let q = rotate(p, twist * z);
        [q[0], q[1], z]
    };
    let mut nodes = Vec::with_capacity((nl + 1) * n2 + nl * nv);
    for &z in planes {
        nodes.extend(m.nodes.iter().map(|&p| at(p, z)));
    }
    for l in 0..nl {
        let z = 0.5 * (planes[l] + planes[l + 1]);
        nodes.extend(m.nodes[..nv].iter().map(|&p| at(p, z)));
    }
    let mut wedges = Vec::with_capacity(nl * m.triangles.len());
    for l in 0..nl {
        let (b, t, mid) = (l * n2, (l + 1) * n2, (nl + 1) * n2 + l * nv);
        for tr in &m.triangles {
            wedges.push([
                b + tr[0],
                b + tr[1],
                b + tr[2],
                t + tr[0],
                t + tr[1],
                t + tr[2],
                b + tr[3],
                b + tr[4],
                b + tr[5],
                t + tr[3],
                t + tr[4],
                t + tr[5],
                mid + tr[0],
                mid + tr[1],
                mid + tr[2],
            ]);
        }
    }
    Ok(Solid {
        nodes,
        wedges,
        base: m.clone(),
        n2,
        nv,
        planes: planes.to_vec(),
        twist,
    })
}

/// Shape functions of the 15-node wedge and their derivatives with respect to
/// (ξ1 = L1, ξ2 = L2, ζ), with L0 = 1 − L1 − L2.
pub fn shape(xi: [f64; 2], zeta: f64) -> ([f64; 15], [[f64; 3]; 15]) {
    let l = [1.0 - xi[0] - xi[1], xi[0], xi[1]];
    let q = 1.0 - zeta * zeta;
    let mut n = [0.0; 15];
    // Derivatives with respect to (L0, L1, L2, ζ), chained below.
    let mut d = [[0.0; 4]; 15];
    for i in 0..3 {
        let li = l[i];
        for (k, s) in [(i, -1.0), (i + 3, 1.0)] {
            let f = 1.0 + s * zeta;
            n[k] = 0.5 * li * (2.0 * li - 1.0) * f - 0.5 * li * q;
            d[k][i] = 0.5 * (4.0 * li - 1.0) * f - 0.5 * q;
            d[k][3] = 0.5 * s * li * (2.0 * li - 1.0) + li * zeta;
        }
        let j = (i + 1) % 3;
        for (k, s) in [(6 + i, -1.0), (9 + i, 1.0)] {
            let f = 1.0 + s * zeta;
            n[k] = 2.0 * li * l[j] * f;
            d[k][i] = 2.0 * l[j] * f;
            d[k][j] = 2.0 * li * f;
            d[k][3] = 2.0 * s * li * l[j];
        }
        n[12 + i] = li * q;
        d[12 + i][i] = q;
        d[12 + i][3] = -2.0 * li * zeta;
    }
    let dn = d.map(|r| [r[1] - r[0], r[2] - r[0], r[3]]);
    (n, dn)
}

/// Quadrature on the reference wedge: the 6-point degree-4 triangle rule
/// (Dunavant) × 3-point Gauss in ζ; weights sum to the reference volume 1.
fn quadrature() -> Vec<([f64; 2], f64, f64)> {
    let (a, b) = (0.445_948_490_915_965, 0.091_576_213_509_771);
    let (wa, wb) = (0.223_381_589_678_011 / 2.0, 0.109_951_743_655_322 / 2.0);
    let tri = [
        ([a, a], wa),
        ([1.0 - 2.0 * a, a], wa),
        ([a, 1.0 - 2.0 * a], wa),
        ([b, b], wb),
        ([1.0 - 2.0 * b, b], wb),
        ([b, 1.0 - 2.0 * b], wb),
    ];
    let g = (0.6f64).sqrt();
    let line = [(-g, 5.0 / 9.0), (0.0, 8.0 / 9.0), (g, 5.0 / 9.0)];
    let mut out = Vec::with_capacity(18);
    for (xi, wt) in tri {
        for (z, wz) in line {
            out.push((xi, z, wt * wz));
        }
    }
    out
}

/// Jacobian ∂x/∂(ξ1, ξ2, ζ) (rows: x, y, z) at a point of wedge `x`.
fn jacobian(x: &[[f64; 3]; 15], dn: &[[f64; 3]; 15]) -> [[f64; 3]; 3] {
    let mut j = [[0.0; 3]; 3];
    for (xa, da) in x.iter().zip(dn) {
        for r in 0..3 {
            for c in 0..3 {
                j[r][c] += xa[r] * da[c];
            }
        }
    }
    j
}

/// Determinant and inverse of a 3×3 matrix.
fn invert(j: &[[f64; 3]; 3]) -> (f64, [[f64; 3]; 3]) {
    let c = |r: usize, s: usize| {
        let (r1, r2, s1, s2) = ((r + 1) % 3, (r + 2) % 3, (s + 1) % 3, (s + 2) % 3);
        j[r1][s1] * j[r2][s2] - j[r1][s2] * j[r2][s1]
    };
    let det = j[0][0] * c(0, 0) + j[0][1] * c(0, 1) + j[0][2] * c(0, 2);
    let mut inv = [[0.0; 3]; 3];
    for (r, row) in inv.iter_mut().enumerate() {
        for (s, v) in row.iter_mut().enumerate() {
            *v = c(s, r) / det;
        }
    }
    (det, inv)
}

/// Element stiffness (45×45, dofs 3a + i) of an isotropic wedge with Lamé
/// constants λ, μ: K[3a+i][3b+j] = ∫ λ ∂_i N_a ∂_j N_b + μ ∂_j N_a ∂_i N_b
/// + μ δ_ij ∇N_a·∇N_b. Errors on a non-positive Jacobian.
fn element(x: &[[f64; 3]; 15], lam: f64, mu: f64) -> Result<Box<[[f64; 45]; 45]>, String> {
    let mut k = Box::new([[0.0; 45]; 45]);
    for (xi, zeta, w) in quadrature() {
        let (_, dn) = shape(xi, zeta);
        let (det, inv) = invert(&jacobian(x, &dn));
        if det.is_nan() || det <= 0.0 {
            return Err(format!("inverted wedge (Jacobian {det:.3e})"));
        }
        // Physical gradients: ∇N = J⁻ᵀ ∇_ξ N.
        let g: [[f64; 3]; 15] = std::array::from_fn(|a| {
            std::array::from_fn(|i| (0..3).map(|r| inv[r][i] * dn[a][r]).sum())
        });
        let wd = w * det;
        for a in 0..15 {
            for b in 0..15 {
                let dot = g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2];
                for i in 0..3 {
                    for j in 0..3 {
                        let mut v = lam * g[a][i] * g[b][j] + mu * g[a][j] * g[b][i];
                        if i == j {
                            v += mu * dot;
                        }
                        k[3 * a + i][3 * b + j] += wd * v;
                    }
                }
            }
        }
    }
    Ok(k)
}

/// Volume of the mesh (Σ ∫ det J), mm³.
pub fn volume(s: &Solid) -> f64 {
    s.wedges
        .iter()
        .map(|w| {
            let x = w.map(|i| s.nodes[i]);
            quadrature()
                .iter()
                .map(|(xi, z, wt)| wt * invert(&jacobian(&x, &shape(*xi, *z).1)).0)
                .sum::<f64>()
        })
        .sum()
}

/// The factorised stiffness of a constrained solid.
pub struct Factor {
    llt: faer::sparse::linalg::solvers::Llt<usize, f64>,
    /// Dof 3·node + c → free-dof index (`usize::MAX` if fixed).
    pub map: Vec<usize>,
    /// Free dofs.
    pub dofs: usize,
    /// Stored nonzeros of the lower triangle of K.
    pub nnz: usize,
}

impl Factor {
    /// Solve K u = f for every column of `rhs` in place.
    pub fn solve(&self, rhs: &mut faer::Mat<f64>) {
        self.llt.solve_in_place(rhs.as_mut());
    }
}

/// For each node a, the nodes b ≥ a sharing a wedge with it, sorted (a first).
fn neighbours(s: &Solid) -> Vec<Vec<u32>> {
    let mut nb: Vec<Vec<u32>> = vec![Vec::new(); s.nodes.len()];
    for w in &s.wedges {
        for &a in w {
            nb[a].extend(w.iter().filter(|&&b| b >= a).map(|&b| b as u32));
        }
    }
    nb.par_iter_mut().for_each(|v| {
        v.sort_unstable();
        v.dedup();
    });
    nb
}

/// CSC structure of the lower triangle over the free dofs (numbered in node
/// order, so every column's rows come out sorted).
fn structure(nb: &[Vec<u32>], map: &[usize]) -> (Vec<usize>, Vec<usize>) {
    let mut col_ptr = vec![0];
    let mut rows = Vec::new();
    for (a, list) in nb.iter().enumerate() {
        for c in 0..3 {
            if map[3 * a + c] == usize::MAX {
                continue;
            }
            rows.extend(
                (c..3)
                    .map(|cc| map[3 * a + cc])
                    .filter(|&r| r != usize::MAX),
            );
            for &b in list.iter().filter(|&&b| b as usize != a) {
                let b = b as usize;
                rows.extend(
                    (0..3)
                        .map(|cc| map[3 * b + cc])
                        .filter(|&r| r != usize::MAX),
                );
            }
            col_ptr.push(rows.len());
        }
    }
    (col_ptr, rows)
}

/// Assemble the stiffness of `s` (Young's modulus e, Poisson ν) with the dofs
/// `fixed[3·node + c]` held at zero, and factorise it.
pub fn factor(s: &Solid, fixed: &[bool], e: f64, nu: f64) -> Result<Factor, String> {
    let (lam, mu) = (
        e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
        e / (2.0 * (1.0 + nu)),
    );
    let mut map = vec![usize::MAX; 3 * s.nodes.len()];
    let mut n = 0;
    for (slot, _) in map.iter_mut().zip(fixed).filter(|(_, f)| !**f) {
        *slot = n;
        n += 1;
    }
    let (col_ptr, rows) = structure(&neighbours(s), &map);
    let mut val = vec![0.0; rows.len()];
    for chunk in s.wedges.chunks(4096) {
        let ks: Vec<Result<Box<[[f64; 45]; 45]>, String>> = chunk
            .par_iter()
            .map(|w| element(&w.map(|i| s.nodes[i]), lam, mu))
            .collect();
        for (w, ke) in chunk.iter().zip(ks) {
            scatter(w, &*ke?, &map, &col_ptr, &rows, &mut val);
        }
    }
    let nnz = rows.len();
    let sym = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
    let k = SparseColMatRef::new(sym.as_ref(), &val);
    let llt = k
        .sp_cholesky(Side::Lower)
        .map_err(|e| format!("Cholesky factorisation: {e:?}"))?;
    Ok(Factor {
        llt,
        map,
        dofs: n,
        nnz,
    })
}

/// Add one element matrix into the lower-triangular values.
fn scatter(
    w: &[usize; 15],
    ke: &[[f64; 45]; 45],
    map: &[usize],
    col_ptr: &[usize],
    rows: &[usize],
    val: &mut [f64],
) {
    for (p, &np) in w.iter().enumerate() {
        for c in 0..3 {
            let col = map[3 * np + c];
            if col == usize::MAX {
                continue;
            }
            let (lo, hi) = (col_ptr[col], col_ptr[col + 1]);
            for (q, &nq) in w.iter().enumerate() {
                for cc in 0..3 {
                    let row = map[3 * nq + cc];
                    if row == usize::MAX || row < col {
                        continue;
                    }
                    if let Ok(k) = rows[lo..hi].binary_search(&row) {
                        val[lo + k] += ke[3 * q + cc][3 * p + c];
                    }
                }
            }
        }
    }
}

/// The wedge containing `p` and the local coordinates (ξ1, ξ2, ζ) of `p` in
/// it: the layer from z, the triangle from the un-rotated point, then Newton
/// on the in-plane map.
pub fn locate(s: &Solid, p: [f64; 3]) -> Option<(usize, [f64; 2], f64)> {
    let nl = s.planes.len() - 1;
    let l = s.planes.partition_point(|&z| z <= p[2]).clamp(1, nl) - 1;
    let (z0, z1) = (s.planes[l], s.planes[l + 1]);
    if p[2] < z0 - 1e-12 || p[2] > z1 + 1e-12 {
        return None;
    }
    let zeta = (2.0 * p[2] - z0 - z1) / (z1 - z0);
    let q = rotate([p[0], p[1]], -s.twist * p[2]);
    let m = &s.base;
    let bary = |t: &[usize; 6]| {
        let [a, b, c] = [m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]];
        let det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        let l1 = ((q[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (q[1] - a[1])) / det;
        let l2 = ((b[0] - a[0]) * (q[1] - a[1]) - (q[0] - a[0]) * (b[1] - a[1])) / det;
        [l1, l2]
    };
    let (ti, t) = m.triangles.iter().enumerate().find(|(_, t)| {
        let [l1, l2] = bary(t);
        l1 >= -1e-9 && l2 >= -1e-9 && l1 + l2 <= 1.0 + 1e-9
    })?;
    let e = l * m.triangles.len() + ti;
    let x = s.wedges[e].map(|i| s.nodes[i]);
    let mut xi = bary(t);
    for _ in 0..8 {
        let (n, dn) = shape(xi, zeta);
        let j = jacobian(&x, &dn);
        let f: [f64; 2] =
            std::array::from_fn(|r| (0..15).map(|a| n[a] * x[a][r]).sum::<f64>() - p[r]);
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        xi[0] -= (j[1][1] * f[0] - j[0][1] * f[1]) / det;
        xi[1] -= (j[0][0] * f[1] - j[1][0] * f[0]) / det;
    }
    Some((e, xi, zeta))
}

/// Displacement of solution column `col` at `p`.
pub fn displacement(
    s: &Solid,
    f: &Factor,
    u: &faer::Mat<f64>,
    col: usize,
    p: [f64; 3],
) -> Option<[f64; 3]> {
    let (e, xi, zeta) = locate(s, p)?;
    let (n, _) = shape(xi, zeta);
    let mut out = [0.0; 3];
    for (a, &node) in s.wedges[e].iter().enumerate() {
        for (c, o) in out.iter_mut().enumerate() {
            let g = f.map[3 * node + c];
            if g != usize::MAX {
                *o += n[a] * u[(g, col)];
            }
        }
    }
    Some(out)
}

/// A point of the lateral face of wedge `w` over the triangle edge (i, j)
/// (i, j ∈ 0..3, j = i + 1 mod 3) at edge parameter t ∈ [0, 1] (from i to j)
/// and ζ: the shape values, the position and the area element ∂x/∂t × ∂x/∂ζ.
pub fn lateral_point(
    s: &Solid,
    w: usize,
    i: usize,
    t: f64,
    zeta: f64,
) -> ([f64; 15], [f64; 3], [f64; 3]) {
    let mut l = [0.0; 3];
    l[i] = 1.0 - t;
    l[(i + 1) % 3] = t;
    let (n, dn) = shape([l[1], l[2]], zeta);
    let x = s.wedges[w].map(|k| s.nodes[k]);
    let j = jacobian(&x, &dn);
    // d/dt along the edge: ∂/∂L_j − ∂/∂L_i in (ξ1, ξ2) terms.
    let dl: [f64; 2] = match i {
        0 => [1.0, 0.0],
        1 => [-1.0, 1.0],
        _ => [0.0, -1.0],
    };
    let dt: [f64; 3] = std::array::from_fn(|r| j[r][0] * dl[0] + j[r][1] * dl[1]);
    let dz = [j[0][2], j[1][2], j[2][2]];
    let pos = std::array::from_fn(|r| (0..15).map(|a| n[a] * x[a][r]).sum());
    let area = [
        dt[1] * dz[2] - dt[2] * dz[1],
        dt[2] * dz[0] - dt[0] * dz[2],
        dt[0] * dz[1] - dt[1] * dz[0],
    ];
    (n, pos, area)
}

/// The dof mask (3·node + c) fixing components `comp` of every node on the
/// z-lines through the 2-D nodes `nodes2d` (all planes).
pub fn fix_lines(s: &Solid, nodes2d: &[usize], comp: [bool; 3]) -> Vec<bool> {
    let mut fixed = vec![false; 3 * s.nodes.len()];
    let nl = s.planes.len() - 1;
    let mut fix = |node: usize| {
        for (c, &on) in comp.iter().enumerate() {
            fixed[3 * node + c] |= on;
        }
    };
    for &i in nodes2d {
        for k in 0..=nl {
            fix(k * s.n2 + i);
        }
        if i < s.nv {
            for l in 0..nl {
                fix((nl + 1) * s.n2 + l * s.nv + i);
            }
        }
    }
    fixed
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A structured P2 triangle mesh of the rectangle [0, w] × [0, t]
    /// (vertices first, then mid-side nodes).
    pub(crate) fn rectangle(w: f64, t: f64, nx: usize, ny: usize) -> Mesh {
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let mut nodes: Vec<[f64; 2]> = (0..=ny)
            .flat_map(|j| {
                (0..=nx).map(move |i| [w * i as f64 / nx as f64, t * j as f64 / ny as f64])
            })
            .collect();
        let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
        let mut tri = Vec::new();
        let mut corners = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                corners.push([a, b, c]);
                corners.push([a, c, d]);
            }
        }
        for v in corners {
            let mut mk = |a: usize, b: usize| {
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    let (p, q) = (nodes[a], nodes[b]);
                    nodes.push([0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]);
                    nodes.len() - 1
                })
            };
            let (m01, m12, m20) = (mk(v[0], v[1]), mk(v[1], v[2]), mk(v[2], v[0]));
            tri.push([v[0], v[1], v[2], m01, m12, m20]);
        }
        Mesh {
            nodes,
            triangles: tri,
            clamped: Vec::new(),
            h_min: w / nx as f64,
        }
    }

    use std::collections::HashMap;

    #[test]
    fn shape_functions_are_a_partition_of_unity_and_interpolate() {
        let nodes: [([f64; 2], f64); 15] = [
            ([0.0, 0.0], -1.0),
            ([1.0, 0.0], -1.0),
            ([0.0, 1.0], -1.0),
            ([0.0, 0.0], 1.0),
            ([1.0, 0.0], 1.0),
            ([0.0, 1.0], 1.0),
            ([0.5, 0.0], -1.0),
            ([0.5, 0.5], -1.0),
            ([0.0, 0.5], -1.0),
            ([0.5, 0.0], 1.0),
            ([0.5, 0.5], 1.0),
            ([0.0, 0.5], 1.0),
            ([0.0, 0.0], 0.0),
            ([1.0, 0.0], 0.0),
            ([0.0, 1.0], 0.0),
        ];
        for (k, (xi, z)) in nodes.iter().enumerate() {
            let (n, dn) = shape(*xi, *z);
            for (a, na) in n.iter().enumerate() {
                assert!((na - if a == k { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
            for c in 0..3 {
                assert!(dn.iter().map(|d| d[c]).sum::<f64>().abs() < 1e-13);
            }
        }
        // Derivatives against central differences at an interior point.
        let (xi, z, e) = ([0.23, 0.31], 0.4, 1e-6);
        let (_, dn) = shape(xi, z);
        for (a, dna) in dn.iter().enumerate() {
            let fd = [
                (shape([xi[0] + e, xi[1]], z).0[a] - shape([xi[0] - e, xi[1]], z).0[a]) / (2.0 * e),
                (shape([xi[0], xi[1] + e], z).0[a] - shape([xi[0], xi[1] - e], z).0[a]) / (2.0 * e),
                (shape(xi, z + e).0[a] - shape(xi, z - e).0[a]) / (2.0 * e),
            ];
            for c in 0..3 {
                assert!((fd[c] - dna[c]).abs() < 1e-8, "node {a} dir {c}");
            }
        }
    }

    #[test]
    fn twisted_extrusion_keeps_the_volume() {
        let m = rectangle(1.0, 0.5, 4, 2);
        let planes: Vec<f64> = (0..=8).map(|k| 0.3 * k as f64).collect();
        for twist in [0.0, 0.2] {
            let s = extrude(&m, &planes, twist).unwrap();
            let v = volume(&s);
            assert!(
                (v - 0.5 * 2.4).abs() < 1e-4 * 1.2,
                "twist {twist}: volume {v}"
            );
        }
    }

    /// Tip deflection (along y, at the section centroid) of a cantilever of
    /// section w × t and length len along z, clamped at z = 0, loaded by a
    /// uniform shear traction with resultant 1 N on the end face.
    fn cantilever(w: f64, t: f64, len: f64, n: usize, layers: usize, e: f64) -> f64 {
        let m = rectangle(w, t, n, n);
        let planes: Vec<f64> = (0..=layers)
            .map(|k| len * k as f64 / layers as f64)
            .collect();
        let s = extrude(&m, &planes, 0.0).unwrap();
        let mut fixed = vec![false; 3 * s.nodes.len()];
        fixed[..3 * s.n2].iter_mut().for_each(|f| *f = true);
        let f = factor(&s, &fixed, e, 0.0).unwrap();
        let mut rhs = faer::Mat::<f64>::zeros(f.dofs, 1);
        // Uniform traction on a straight P2 triangle: A/3 on each mid-side node.
        let top = layers * s.n2;
        for tr in &m.triangles {
            let [a, b, c] = [m.nodes[tr[0]], m.nodes[tr[1]], m.nodes[tr[2]]];
            let area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
            for &k in &tr[3..] {
                rhs[(f.map[3 * (top + k) + 1], 0)] += area / 3.0 / (w * t);
            }
        }
        f.solve(&mut rhs);
        displacement(&s, &f, &rhs, 0, [0.5 * w, 0.5 * t, len]).unwrap()[1]
    }

    #[test]
    fn cantilever_matches_timoshenko_and_converges() {
        // ν = 0: no anticlastic curvature, the clamp restrains little.
        let (w, t, len, e): (f64, f64, f64, f64) = (1.0, 1.0, 10.0, 1000.0);
        let (i, a, g, kappa) = (w * t.powi(3) / 12.0, w * t, e / 2.0, 5.0 / 6.0);
        let timoshenko = len.powi(3) / (3.0 * e * i) + len / (kappa * g * a);
        let coarse = cantilever(w, t, len, 1, 4, e);
        let fine = cantilever(w, t, len, 3, 12, e);
        let (ec, ef) = (coarse / timoshenko - 1.0, fine / timoshenko - 1.0);
        eprintln!("coarse {coarse} fine {fine} timoshenko {timoshenko} ({ec:+.2e}, {ef:+.2e})");
        assert!(ef.abs() < 1e-3, "fine: {fine} vs {timoshenko} ({ef:+.2e})");
        assert!(
            ef.abs() < ec.abs(),
            "no convergence: {ec:+.2e} -> {ef:+.2e}"
        );
    }
}
