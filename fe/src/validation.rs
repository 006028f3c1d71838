//! The validation grids of issue 9 for the real-tooth PEM against the built-in
//! FE: standard steel spur gears (m 2 mm, 20°, h_a* 1, h_f* 1.25, ρ* 0.38,
//! E 206 GPa, ν 0.3, plane stress, 1 mm face).
//! - The **fit grid** ([`cases`]): z ∈ {17, 20, 25, 40, 60, 100},
//!   r_f/r_bore ∈ {1.5, 3, 6}, x ∈ {−0.3, 0, +0.5} (54 gears); the fillet
//!   foundation of the PEM is fitted on it ([`crate::foundation_fit`]).
//! - The **hold-out grid** ([`holdout_cases`]): z ∈ {30, 80},
//!   r_f/r_bore ∈ {2, 4.5}, x ∈ {−0.15, +0.2} (8 gears), used only to validate.
//!
//! Each gear is solved at [`RADII`] contact radii on the path of contact with
//! an identical mate, from its start of contact (or the form radius if that is
//! higher) to the tip less the load's half-width (the FE's elliptic pressure
//! must lie on the flank), with the boundary spacing [`H_MODULES`]·m.

use gearscope_core::stiffness::geometry::{inv, inv_inverse};
use gearscope_core::stiffness::tooth::{Cutter, ToothProfile};

/// One gear of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridCase {
    /// Teeth.
    pub teeth: u32,
    /// Profile shift.
    pub shift: f64,
    /// r_f / r_bore.
    pub bore_ratio: f64,
}

/// Young's modulus of the grid, MPa.
pub const E_MPA: f64 = 206_000.0;
/// Poisson ratio of the grid.
pub const NU: f64 = 0.3;
/// Contact radii per gear.
pub const RADII: usize = 15;
/// Boundary spacing on the loaded tooth, in modules.
pub const H_MODULES: f64 = 0.05;

fn product(teeth: &[u32], shifts: &[f64], ratios: &[f64]) -> Vec<GridCase> {
    let mut v = Vec::new();
    for &teeth in teeth {
        for &shift in shifts {
            for &bore_ratio in ratios {
                v.push(GridCase {
                    teeth,
                    shift,
                    bore_ratio,
                });
            }
        }
    }
    v
}

/// Every case of the fit grid.
pub fn cases() -> Vec<GridCase> {
    product(
        &[17, 20, 25, 40, 60, 100],
        &[-0.3, 0.0, 0.5],
        &[1.5, 3.0, 6.0],
    )
}

/// Every case of the hold-out grid (not used in the fit).
pub fn holdout_cases() -> Vec<GridCase> {
    product(&[30, 80], &[-0.15, 0.2], &[2.0, 4.5])
}

/// The tooth of a case.
pub fn tooth(c: &GridCase) -> Result<ToothProfile, gearscope_core::stiffness::GeometryError> {
    ToothProfile::gear(
        c.teeth as f64,
        &Cutter {
            module_mm: 2.0,
            alpha: 20f64.to_radians(),
            addendum: 1.0,
            dedendum: 1.25,
            tip_radius: 0.38,
            shift: c.shift,
        },
        "driven",
    )
}

/// `n` contact radii on the path with an identical mate, the last one the
/// load's half-width (at spacing `h`, mm) below the tip along the flank.
pub fn path_radii(p: &ToothProfile, n: usize, h: f64) -> Vec<f64> {
    let a = p.pressure_angle_rad;
    let z = p.teeth;
    let aw = inv_inverse(inv(a) + 2.0 * p.profile_shift * a.tan() / z);
    let centre = 2.0 * p.pitch_radius_mm * a.cos() / aw.cos();
    let rb = p.base_radius_mm;
    let rho_tip = (p.tip_radius_mm.powi(2) - rb * rb).sqrt();
    let rho0 = (centre * aw.sin() - rho_tip).max(0.0);
    let r0 = (rb * rb + rho0 * rho0).sqrt().max(p.form_radius_mm);
    // dr = ds cos α_r along the involute.
    let r1 = p.tip_radius_mm - crate::load_half_width(p, h) * rb / p.tip_radius_mm;
    (0..n)
        .map(|i| r0 + (r1 - r0) * i as f64 / (n - 1).max(1) as f64)
        .collect()
}

/// Radii (mm), compliance clamped at the bore and compliance of the tooth
/// alone clamped at the root circle (µm·mm/N), one per radius.
pub type CaseSolution = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The FE of one case at its path radii.
pub fn solve(c: &GridCase) -> Result<CaseSolution, String> {
    use crate::{Clamp, Plane, compliance_clamped};
    let p = tooth(c).map_err(|e| e.to_string())?;
    let h = H_MODULES * p.module_mm;
    let radii = path_radii(&p, RADII, h);
    let bore = p.root_radius_mm / c.bore_ratio;
    let mat = (E_MPA, NU, Plane::Stress);
    let run = |clamp| {
        compliance_clamped("driven", &p, bore, mat, &radii, h, clamp)
            .map(|f| f.compliance)
            .map_err(|e| e.to_string())
    };
    let total = run(Clamp::Bore)?;
    let tooth_only = run(Clamp::RootCircle)?;
    Ok((radii, total, tooth_only))
}

/// One row of a cached grid table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridRow {
    /// The gear.
    pub case: GridCase,
    /// Contact radius, mm.
    pub r_mm: f64,
    /// FE compliance clamped at the bore, µm·mm/N.
    pub fe: f64,
    /// FE compliance of the tooth alone (root circle clamped), µm·mm/N.
    pub fe_tooth: f64,
}

/// The header of a grid table.
pub const TABLE_HEADER: &str = "teeth,shift,bore_ratio,r_mm,fe_um_mm_per_n,fe_tooth_um_mm_per_n";

/// Parse a grid table (the CSV of `gearscope fe --grid`); errors name the line.
pub fn parse_table(text: &str) -> Result<Vec<GridRow>, String> {
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some(TABLE_HEADER) {
        return Err(format!("the first line must be `{TABLE_HEADER}`"));
    }
    lines
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let v: Vec<f64> = l
                .split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| format!("line {}: {e}", i + 2))?;
            if v.len() != 6 || v.iter().any(|x| !x.is_finite()) || v[0] < 1.0 {
                return Err(format!("line {}: expected 6 finite numbers", i + 2));
            }
            Ok(GridRow {
                case: GridCase {
                    teeth: v[0] as u32,
                    shift: v[1],
                    bore_ratio: v[2],
                },
                r_mm: v[3],
                fe: v[4],
                fe_tooth: v[5],
            })
        })
        .collect()
}
