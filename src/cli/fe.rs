//! `gearscope fe`: the built-in 2-D finite-element check of one member's
//! tooth + body compliance beside the real-tooth potential energy method, at
//! N contact radii from the form radius to the tip, on the mesh and on the
//! mesh refined once (h → h/2). A helical member is taken as its
//! normal-section virtual spur gear (z_n rounded to whole teeth), the worm as
//! its normal-section virtual spur gear too.

use std::io::Write;

use clap::Args;
use gearscope::fe::{FeError, FeResult, Plane, compliance};
use gearscope::stiffness::components::member_compliance;
use gearscope::stiffness::quadrature::WorkBudget;
use gearscope::stiffness::tooth::{Cutter, ToothProfile};

use serde::Serialize;

use super::output::{self, Csv, Render, field};
use super::{CliError, Common, Sink, num};

#[derive(Debug, Args)]
pub struct FeArgs {
    #[command(flatten)]
    pub common: Common,
    /// Member to check.
    #[arg(long, value_parser = ["driver", "driven"], default_value = "driven")]
    pub member: String,
    /// Contact radii, evenly spaced from just above the form radius to the tip.
    #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u32).range(1..=200))]
    pub radii: u32,
    /// Plane stress or plane strain.
    #[arg(long, value_parser = ["stress", "strain"], default_value = "stress")]
    pub plane: String,
    /// Boundary spacing on the loaded tooth as a fraction of the module.
    #[arg(long, default_value_t = 0.05)]
    pub h: f64,
    /// Instead: solve the validation grid (issue 9) and write its CSV table
    /// (regenerates tests/data/fe-grid.csv with `--output`).
    #[arg(long)]
    pub grid: bool,
    /// With --grid: the hold-out grid (not used in the fit; regenerates
    /// tests/data/fe-holdout.csv with `--output`).
    #[arg(long, requires = "grid")]
    pub holdout: bool,
    /// Instead: fit the real tooth's foundation and root correction to a grid
    /// table (`--input`, e.g. tests/data/fe-grid.csv) and print the Rust table
    /// of `components::FILLET_FIT` with the fit's deviations.
    #[arg(long, conflicts_with = "grid")]
    pub fit_foundation: bool,
    /// The grid table read by --fit-foundation.
    #[arg(long, requires = "fit_foundation")]
    pub input: Option<std::path::PathBuf>,
}

/// A validation grid's FE table: z, x, r_f/r_bore, r, FE compliance and the
/// tooth-alone part (µm·mm/N).
fn run_grid(args: &FeArgs) -> Result<(), CliError> {
    use gearscope::fe::validation as grid;
    let cases = if args.holdout {
        grid::holdout_cases()
    } else {
        grid::cases()
    };
    let mut sink = Sink::new(args.common.out.output.as_deref());
    let mut out = Csv::new(&mut sink);
    out.row(grid::TABLE_HEADER.split(','))?;
    for c in cases {
        let (radii, fe, tooth) = grid::solve(&c).map_err(CliError::Input)?;
        for ((r, f), t) in radii.iter().zip(&fe).zip(&tooth) {
            out.row([
                c.teeth.to_string(),
                c.shift.to_string(),
                c.bore_ratio.to_string(),
                format!("{r:.10}"),
                format!("{f:.10}"),
                format!("{t:.10}"),
            ])?;
        }
    }
    out.finish()?;
    sink.finish()
}

/// Fit `components::FILLET_FIT` to a grid table and print it.
fn run_fit(args: &FeArgs) -> Result<(), CliError> {
    use gearscope::fe::{foundation_fit as fit, validation as grid};
    let path = args
        .input
        .as_deref()
        .ok_or_else(|| CliError::Input("--fit-foundation needs --input <grid table CSV>".into()))?;
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("--input {}: {e}", path.display())))?;
    let rows = grid::parse_table(&text)
        .map_err(|e| CliError::Input(format!("--input {}: {e}", path.display())))?;
    let f = fit::fit(&rows).map_err(CliError::Input)?;
    let mut out = Sink::new(args.common.out.output.as_deref());
    write!(out, "{}", fit::rust_source(&f))?;
    let mut worst: f64 = 0.0;
    for (c, lo, hi) in fit::deviations(&rows, &f).map_err(CliError::Input)? {
        writeln!(
            out,
            "// z {:3} x {:+.2} r_f/r_bore {:.1}: PEM/FE - 1 from {:+.2} % to {:+.2} %",
            c.teeth,
            c.shift,
            c.bore_ratio,
            100.0 * lo,
            100.0 * hi
        )?;
        worst = worst.max(lo.abs()).max(hi.abs());
    }
    writeln!(out, "// worst |PEM/FE - 1|: {:.2} %", 100.0 * worst)?;
    out.finish()?;
    Ok(())
}

/// The allowed `--h`, in modules: finer runs into millions of unknowns.
const H_RANGE: (f64, f64) = (0.01, 0.5);

pub fn run(args: &FeArgs) -> Result<(), CliError> {
    if !(args.h >= H_RANGE.0 && args.h <= H_RANGE.1) {
        return Err(CliError::Input(format!(
            "--h {} is out of range (allowed: [{}, {}] modules)",
            gearscope::numfmt::msg_num(args.h),
            H_RANGE.0,
            H_RANGE.1
        )));
    }
    if args.grid {
        return run_grid(args);
    }
    if args.fit_foundation {
        return run_fit(args);
    }
    let report = check(args)?;
    args.common.out.emit_without_figure(&report)
}

impl Render for FeReport {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write_table(out, self)
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        out.row(["r_mm", "fe_h", "fe_h2", "pem", "pem_over_fe_minus_1"])?;
        for row in &self.rows {
            out.row(
                [
                    row.r_mm,
                    row.fe_h,
                    row.fe_h2,
                    row.pem,
                    row.pem_over_fe_minus_1,
                ]
                .map(field),
            )?;
        }
        Ok(())
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        output::json(out, self)
    }
}

/// The FE check of the preset's member at h and h/2 beside the PEM.
fn check(args: &FeArgs) -> Result<FeReport, CliError> {
    let preset = args.common.preset()?;
    let pair = preset.gear_pair();
    let m = if args.member == "driver" {
        &pair.driver
    } else {
        &pair.driven
    };
    let (zn, p, bore) = virtual_spur(m, &pair.tooth_form, &args.member)?;
    let plane = if args.plane == "strain" {
        Plane::Strain
    } else {
        Plane::Stress
    };
    let n = args.radii as usize;
    let (r0, r1) = (p.form_radius_mm, p.tip_radius_mm);
    let radii: Vec<f64> = (0..n)
        .map(|i| r0 + (r1 - r0) * (i as f64 + 0.5) / n as f64)
        .collect();
    let (e, nu) = (m.material.youngs_modulus_mpa, m.material.poisson_ratio);
    let h = args.h * m.module_mm;
    let max_h = gearscope::fe::max_spacing(&p) / m.module_mm;
    if args.h > max_h {
        return Err(CliError::Input(format!(
            "--h {} modules does not resolve the {} fillet (allowed: [{}, {}] modules)",
            gearscope::numfmt::msg_num(args.h),
            args.member,
            H_RANGE.0,
            num(max_h, 4)
        )));
    }
    warn_outside_fit(&args.member, &p, bore);
    let (coarse, fine) =
        super::progress::with_spinner("solving the finite elements (h, h/2)", || {
            Ok::<_, FeError>((
                compliance(&args.member, &p, bore, e, nu, plane, &radii, h)?,
                compliance(&args.member, &p, bore, e, nu, plane, &radii, h / 2.0)?,
            ))
        })
        .map_err(CliError::input)?;
    let rows = pem_rows(&p, bore, (e, nu), plane, &radii, &coarse, &fine);
    Ok(FeReport {
        preset: preset.name.clone(),
        member: args.member.clone(),
        virtual_teeth: zn,
        module_mm: m.module_mm,
        bore_radius_mm: bore,
        plane: args.plane.clone(),
        h_mm: h,
        dofs: [coarse.dofs, fine.dofs],
        units: "compliance in µm·mm/N (µm per N for 1 mm of face width), no Hertz term",
        rows,
    })
}

/// The rows of the report: FE at h and h/2 beside the PEM member compliance
/// (µm·mm/N, the FE's plane: E/(1 − ν²) in plane strain).
fn pem_rows(
    p: &ToothProfile,
    bore: f64,
    (e, nu): (f64, f64),
    plane: Plane,
    radii: &[f64],
    coarse: &FeResult,
    fine: &FeResult,
) -> Vec<FeRow> {
    let e_pem = match plane {
        Plane::Stress => e,
        Plane::Strain => e / (1.0 - nu * nu),
    };
    let hf = if bore > 0.0 {
        p.root_radius_mm / bore
    } else {
        7.0
    };
    radii
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            let pem = member_compliance(
                &WorkBudget::unguarded(),
                p,
                r,
                nu,
                hf,
                p.fillet_root_half_angle_rad,
            )
            .total()
                * 1e3
                / e_pem;
            FeRow {
                r_mm: r,
                fe_h: coarse.compliance[i],
                fe_h2: fine.compliance[i],
                pem,
                pem_over_fe_minus_1: pem / fine.compliance[i] - 1.0,
            }
        })
        .collect()
}

/// Warn (stderr) when the member lies outside the PEM foundation fit's box:
/// the FE column stays exact, the PEM column is extrapolated.
fn warn_outside_fit(member: &str, p: &ToothProfile, bore: f64) {
    use gearscope::stiffness::components::{FIT_HF, FIT_THETA};
    let hf = p.root_radius_mm / bore;
    if hf < FIT_HF.0 {
        eprintln!(
            "warning: {member}: thin rim, r_f/r_bore = {} is below {} (the PEM foundation fit's range [{}, {}]); the PEM column is extrapolated",
            num(hf, 4),
            FIT_HF.0,
            FIT_HF.0,
            FIT_HF.1
        );
    } else if hf > FIT_HF.1 {
        eprintln!(
            "warning: {member}: r_f/r_bore = {} is above the PEM foundation fit's range [{}, {}] (evaluated at {})",
            num(hf, 4),
            FIT_HF.0,
            FIT_HF.1,
            FIT_HF.1
        );
    }
    let th = p.fillet_root_half_angle_rad;
    if !(FIT_THETA.0..=FIT_THETA.1).contains(&th) {
        eprintln!(
            "warning: {member}: theta_f = {} rad is outside the PEM foundation fit's range [{}, {}] rad (evaluated at the nearest end)",
            num(th, 4),
            FIT_THETA.0,
            FIT_THETA.1
        );
    }
}

/// One contact radius of the FE check.
#[derive(Debug, Serialize)]
struct FeRow {
    r_mm: f64,
    /// FE compliance at spacing h, µm·mm/N.
    fe_h: f64,
    /// FE compliance at h/2.
    fe_h2: f64,
    /// The potential energy method's compliance (no Hertz term).
    pem: f64,
    /// PEM / FE(h/2) − 1.
    pem_over_fe_minus_1: f64,
}

/// The FE check of one member, as printed.
#[derive(Debug, Serialize)]
struct FeReport {
    preset: String,
    member: String,
    virtual_teeth: f64,
    module_mm: f64,
    bore_radius_mm: f64,
    plane: String,
    h_mm: f64,
    dofs: [usize; 2],
    units: &'static str,
    rows: Vec<FeRow>,
}

fn write_table(out: &mut dyn Write, r: &FeReport) -> std::io::Result<()> {
    writeln!(
        out,
        "preset {} member {} (virtual spur z {}, m {} mm, bore radius {} mm, {} plane, h {} mm: {} dofs; h/2: {} dofs)",
        r.preset,
        r.member,
        r.virtual_teeth,
        num(r.module_mm, 4),
        num(r.bore_radius_mm, 5),
        r.plane,
        num(r.h_mm, 4),
        r.dofs[0],
        r.dofs[1]
    )?;
    writeln!(
        out,
        "{:>10} {:>12} {:>12} {:>12} {:>9}",
        "r (mm)", "FE h", "FE h/2", "PEM", "PEM/FE-1"
    )?;
    for row in &r.rows {
        writeln!(
            out,
            "{:>10.4} {:>12.6} {:>12.6} {:>12.6} {:>8.2}%",
            row.r_mm,
            row.fe_h,
            row.fe_h2,
            row.pem,
            100.0 * row.pem_over_fe_minus_1
        )?;
    }
    writeln!(out, "{}", r.units)
}

/// The member as its normal-section virtual spur gear (teeth rounded to a
/// whole number), its real tooth, and its bore at the real member's ratio
/// r_f / r_bore.
fn virtual_spur(
    m: &gearscope::gear::Member,
    tf: &gearscope::gear::ToothForm,
    member: &str,
) -> Result<(f64, ToothProfile, f64), CliError> {
    let an = m.pressure_angle_deg.to_radians();
    let b = m.helix_angle_deg.to_radians().abs();
    let bb = (b.sin() * an.cos()).asin();
    let zn = (m.teeth as f64 / (bb.cos().powi(2) * b.cos())).round();
    let cutter = Cutter {
        module_mm: m.module_mm,
        alpha: an,
        addendum: tf.addendum_coefficient,
        dedendum: tf.dedendum_coefficient,
        tip_radius: tf.tip_radius_coefficient,
        shift: m.profile_shift,
    };
    let p = ToothProfile::gear(zn, &cutter, member).map_err(CliError::input)?;
    let real_rf = m.teeth as f64 * m.module_mm / b.cos() / 2.0
        - (tf.dedendum_coefficient - m.profile_shift) * m.module_mm;
    let bore = m.bore_radius_mm * p.root_radius_mm / real_rf;
    Ok((zn, p, bore))
}
