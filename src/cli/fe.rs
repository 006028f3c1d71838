//! `gearscope fe`: the built-in 2-D finite-element check of one member's
//! tooth + body compliance beside the real-tooth potential energy method, at
//! N contact radii from the form radius to the tip, on the mesh and on the
//! mesh refined once (h → h/2). A helical member is taken as its
//! normal-section virtual spur gear (z_n rounded to whole teeth), the worm as
//! its normal-section virtual spur gear too.

use std::io::Write;

use clap::Args;
use gearscope::fe::{FeError, Plane, compliance};
use gearscope::stiffness::components::member_compliance;
use gearscope::stiffness::tooth::{Cutter, ToothProfile};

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
}

/// The validation grid's FE table: z, x, r_f/r_bore, r, FE compliance (µm·mm/N).
fn run_grid(args: &FeArgs) -> Result<(), CliError> {
    use gearscope::fe::grid;
    let mut out = Sink::new(args.common.output.as_deref());
    writeln!(out, "teeth,shift,bore_ratio,r_mm,fe_um_mm_per_n")?;
    for c in grid::cases() {
        let p = grid::tooth(&c).map_err(CliError::input)?;
        let radii = grid::path_radii(&p, 15);
        let bore = p.root_radius_mm / c.bore_ratio;
        let h = args.h * p.module_mm;
        let fe = compliance(
            "driven",
            &p,
            bore,
            grid::E_MPA,
            grid::NU,
            Plane::Stress,
            &radii,
            h,
        )
        .map_err(CliError::input)?;
        for (r, f) in radii.iter().zip(&fe.compliance) {
            writeln!(
                out,
                "{},{},{},{r:.10},{f:.10}",
                c.teeth, c.shift, c.bore_ratio
            )?;
        }
    }
    out.finish()?;
    Ok(())
}

pub fn run(args: &FeArgs) -> Result<(), CliError> {
    if args.grid {
        return run_grid(args);
    }
    let preset = args.common.preset()?;
    let pair = preset.gear_pair();
    let m = if args.member == "driver" {
        &pair.driver
    } else {
        &pair.driven
    };
    let tf = pair.tooth_form;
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
    let p = ToothProfile::gear(zn, &cutter, &args.member).map_err(CliError::input)?;
    // Bore of the virtual gear: the same ratio r_f/r_bore as the real member.
    let real_rf = m.teeth as f64 * m.module_mm / b.cos() / 2.0
        - (tf.dedendum_coefficient - m.profile_shift) * m.module_mm;
    let bore = m.bore_radius_mm * p.root_radius_mm / real_rf;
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
    let fe_err = |e: FeError| CliError::input(e);
    let coarse = compliance(&args.member, &p, bore, e, nu, plane, &radii, h).map_err(fe_err)?;
    let fine = compliance(&args.member, &p, bore, e, nu, plane, &radii, h / 2.0).map_err(fe_err)?;
    let e_pem = match plane {
        Plane::Stress => e,
        Plane::Strain => e / (1.0 - nu * nu),
    };
    let hf = if bore > 0.0 {
        p.root_radius_mm / bore
    } else {
        7.0
    };
    let mut out = Sink::new(args.common.output.as_deref());
    writeln!(
        out,
        "preset {} member {} (virtual spur z {}, m {} mm, bore {} mm, {} plane, h {} mm: {} dofs; h/2: {} dofs)",
        preset.name,
        args.member,
        zn,
        num(m.module_mm, 4),
        num(bore, 5),
        args.plane,
        num(h, 4),
        coarse.dofs,
        fine.dofs
    )?;
    writeln!(
        out,
        "{:>10} {:>12} {:>12} {:>12} {:>9}",
        "r (mm)", "FE h", "FE h/2", "PEM", "PEM/FE-1"
    )?;
    for (i, &r) in radii.iter().enumerate() {
        let pem =
            member_compliance(&p, r, nu, hf, p.fillet_root_half_angle_rad).total() * 1e3 / e_pem;
        writeln!(
            out,
            "{:>10.4} {:>12.6} {:>12.6} {:>12.6} {:>8.2}%",
            r,
            coarse.compliance[i],
            fine.compliance[i],
            pem,
            100.0 * (pem / fine.compliance[i] - 1.0)
        )?;
    }
    writeln!(
        out,
        "compliance in µm·mm/N (µm per N for 1 mm of face width), no Hertz term"
    )?;
    out.finish()?;
    Ok(())
}
