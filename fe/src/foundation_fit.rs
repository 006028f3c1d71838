//! Least-squares fit of the real tooth's fillet foundation and root
//! correction ([`gearscope_core::stiffness::components::FoundationFit`]) against the
//! built-in FE over the fit grid ([`crate::validation::cases`]), in two separate
//! stages, each against its own FE measure:
//! 1. **Body**: the FE's body part (compliance clamped at the bore minus the
//!    tooth alone clamped at the root circle) by the Sainsot-type form of
//!    [`fitted_foundation`]: 24 unknowns (L*, M*, P*, R* over Sainsot's six
//!    basis functions of h_f and θ_f).
//! 2. **Tooth**: the FE's tooth part minus the beam over the real section
//!    ([`real_tooth`]) by cos²α1 (c0 + c1 θ_f).
//!
//! Each residual is divided by the FE's total compliance at that radius (the
//! fit minimises the relative error of the sum, the quantity the PEM is
//! judged by), and the columns are scaled to unit norm before the
//! column-pivoted QR solve (faer). Units: the dimensionless E·L/k of
//! `components` (FE µm·mm/N × E [MPa] / 1e3).

use crate::validation::{self as grid, GridRow};
use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use gearscope_core::stiffness::components::{
    FoundationFit, fit_basis, fitted_foundation, foundation_terms, real_tooth, root_lever,
};
use gearscope_core::stiffness::quadrature::WorkBudget;

/// Column-scaled least squares min |A x − b| (rows of `a` all of equal length).
fn lstsq(a: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let (m, n) = (a.len(), a.first().map_or(0, Vec::len));
    let scale: Vec<f64> = (0..n)
        .map(|j| {
            let s = a.iter().map(|r| r[j] * r[j]).sum::<f64>().sqrt();
            if s > 0.0 { s } else { 1.0 }
        })
        .collect();
    let am = Mat::<f64>::from_fn(m, n, |i, j| a[i][j] / scale[j]);
    let bm = Mat::<f64>::from_fn(m, 1, |i, _| b[i]);
    let x = am.col_piv_qr().solve_lstsq(&bm);
    (0..n).map(|j| x[(j, 0)] / scale[j]).collect()
}

/// One row prepared for the fit: the load lever, the beam's tooth part and
/// the FE's parts, all dimensionless.
struct Prepared {
    a1: f64,
    q_l: f64,
    q_c: f64,
    h_f: f64,
    theta_f: f64,
    beam: f64,
    fe: f64,
    fe_tooth: f64,
}

fn prepare(rows: &[GridRow]) -> Result<Vec<Prepared>, String> {
    let to_el = grid::E_MPA / 1e3;
    rows.iter()
        .map(|row| {
            let p = grid::tooth(&row.case).map_err(|e| e.to_string())?;
            let (t, _) = real_tooth(&WorkBudget::unguarded(), &p, row.r_mm, grid::NU);
            let (a1, q_l, q_c) = root_lever(&p, row.r_mm);
            Ok(Prepared {
                a1,
                q_l,
                q_c,
                h_f: row.case.bore_ratio,
                theta_f: p.fillet_root_half_angle_rad,
                beam: t.bending + t.shear + t.axial,
                fe: row.fe * to_el,
                fe_tooth: row.fe_tooth * to_el,
            })
        })
        .collect()
}

/// Fit both stages on `rows` (a fit-grid table).
pub fn fit(rows: &[GridRow]) -> Result<FoundationFit, String> {
    let prep = prepare(rows)?;
    if prep.len() < 30 {
        return Err(format!("{} rows are too few for 26 unknowns", prep.len()));
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for q in &prep {
        let phi = fit_basis(q.h_f, q.theta_f);
        let t = foundation_terms(q.a1, q.q_l, q.q_c);
        a.push(
            t.iter()
                .flat_map(|ti| phi.iter().map(move |f| ti * f / q.fe))
                .collect(),
        );
        b.push((q.fe - q.fe_tooth) / q.fe);
    }
    let x = lstsq(&a, &b);
    let mut body = [[0.0; 6]; 4];
    for (k, v) in x.iter().enumerate() {
        body[k / 6][k % 6] = *v;
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for q in &prep {
        let c2 = q.a1.cos().powi(2);
        a.push(vec![c2 / q.fe, c2 * q.theta_f / q.fe]);
        b.push((q.fe_tooth - q.beam) / q.fe);
    }
    let y = lstsq(&a, &b);
    Ok(FoundationFit {
        body,
        tooth: [y[0], y[1]],
    })
}

/// The fit as Rust source for `components::FILLET_FIT` (as rustfmt lays it out).
pub fn rust_source(f: &FoundationFit) -> String {
    let mut s =
        String::from("pub const FILLET_FIT: FoundationFit = FoundationFit {\n    body: [\n");
    for row in &f.body {
        s.push_str("        [\n");
        for x in row {
            s.push_str(&format!("            {x:.10e},\n"));
        }
        s.push_str("        ],\n");
    }
    s.push_str(&format!(
        "    ],\n    tooth: [{:.10e}, {:.10e}],\n}};\n",
        f.tooth[0], f.tooth[1]
    ));
    s
}

/// Worst and signed range of PEM/FE − 1 per case of `rows` with the fit `f`
/// (the PEM as [`gearscope_core::stiffness::components::member_compliance`] computes it
/// when `f` is `FILLET_FIT`): (case, lowest, highest).
pub fn deviations(
    rows: &[GridRow],
    f: &FoundationFit,
) -> Result<Vec<(grid::GridCase, f64, f64)>, String> {
    let prep = prepare(rows)?;
    let mut out: Vec<(grid::GridCase, f64, f64)> = Vec::new();
    for (row, q) in rows.iter().zip(&prep) {
        let corr = gearscope_core::stiffness::components::root_correction(f, q.a1, q.theta_f);
        let found = fitted_foundation(f, q.a1, q.q_l, q.q_c, q.h_f, q.theta_f);
        let d = (q.beam + corr + found) / q.fe - 1.0;
        match out.last_mut() {
            Some(last) if last.0 == row.case => {
                last.1 = last.1.min(d);
                last.2 = last.2.max(d);
            }
            _ => out.push((row.case, d, d)),
        }
    }
    Ok(out)
}
