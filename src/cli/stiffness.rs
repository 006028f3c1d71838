//! `gearscope stiffness`: the time-varying mesh stiffness of the preset's pair
//! (improved potential energy method), its Fourier fit, the breakdown by
//! component and member, the ISO 6336-1 Method B cross-check, and the change
//! when slices and positions are doubled.

use std::io::Write;

use clap::Args;
use gearscope::physical::{compute_stiffness, hertz_name, mesh_settings};
use gearscope::stiffness::{
    Components, MeshStiffness, SectionKind, ToothModel, normal_force_from_gear_torque,
};
use serde::Serialize;

use super::output::{self, Csv, Render, field};
use super::{CliError, Common, figures, num};

#[derive(Debug, Args)]
pub struct StiffnessArgs {
    #[command(flatten)]
    pub common: Common,
    /// Skip the convergence check (recomputing with 2× slices and 2× positions).
    #[arg(long)]
    pub no_convergence: bool,
    /// Tooth of the potential energy method, overriding the preset's
    /// `mesh.tooth_model`: `fillet` (the real tooth: involute + trochoidal
    /// fillet, the FE-fitted foundation at the fillet–root junction; the
    /// default) or `block` (base-circle cantilever + rectangular block).
    #[arg(long, value_parser = ["block", "fillet"])]
    pub tooth_model: Option<String>,
}

/// Relative change of the summary when the discretisation is doubled.
#[derive(Debug, Serialize)]
struct Convergence {
    slices: usize,
    positions: usize,
    km_relative_change: f64,
    k1_change: f64,
    phi_change: f64,
    single_tooth_relative_change: f64,
    double_tooth_relative_change: f64,
}

#[derive(Serialize)]
struct Report<'a> {
    preset: &'a str,
    #[serde(flatten)]
    stiffness: &'a MeshStiffness,
    convergence: Option<&'a Convergence>,
}

fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 { a - b } else { (a - b) / b }
}

pub fn run(args: &StiffnessArgs) -> Result<(), CliError> {
    let preset = args.common.preset_geometry()?;
    let pair = preset.gear_pair();
    let load = normal_force_from_gear_torque(&pair, preset.operating.torque_nm);
    let mut settings = mesh_settings(&preset, load);
    if let Some(t) = &args.tooth_model {
        settings.tooth_model = if t == "fillet" {
            ToothModel::Fillet
        } else {
            ToothModel::Block
        };
    }
    // The preset's own tooth is what the preset check computed: take it from
    // the command's cache; a tooth chosen by the flag is computed here.
    let ms = if settings.tooth_model != preset.mesh.tooth_model {
        let ms = super::progress::with_spinner("computing the mesh stiffness", || {
            compute_stiffness(&pair, &settings, Default::default())
        })
        .map_err(CliError::input)?;
        std::sync::Arc::new(ms)
    } else {
        args.common
            .cache
            .stiffness(&preset, Default::default())
            .map_err(CliError::input)?
    };
    let conv = if args.no_convergence {
        None
    } else {
        Some(convergence(&pair, &settings, &ms)?)
    };
    let result = StiffnessResult {
        name: &preset.name,
        ms: &ms,
        conv: conv.as_ref(),
    };
    args.common
        .out
        .emit(&result, || figures::stiffness(&ms, &preset.name))
}

/// The stiffness as the command prints it.
struct StiffnessResult<'a> {
    name: &'a str,
    ms: &'a MeshStiffness,
    conv: Option<&'a Convergence>,
}

impl Render for StiffnessResult<'_> {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write_table(out, self.name, self.ms, self.conv)
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        write_csv(out, self.ms)
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        output::json(
            out,
            &Report {
                preset: self.name,
                stiffness: self.ms,
                convergence: self.conv,
            },
        )
    }
}

fn pct(v: f64) -> String {
    format!("{:5.1} %", 100.0 * v)
}

fn write_table(
    out: &mut dyn Write,
    name: &str,
    ms: &MeshStiffness,
    conv: Option<&Convergence>,
) -> std::io::Result<()> {
    write_settings(out, name, ms)?;
    write_members(out, ms)?;
    write_summary(out, ms)?;
    write_shares_and_iso(out, ms)?;
    if let Some(c) = conv {
        writeln!(
            out,
            "2x slices/positions ({} / {}): km {:+.2e} rel, k1 {:+.2e}, phi {:+.2e} rad, single {:+.2e} rel, double {:+.2e} rel",
            c.slices,
            c.positions,
            c.km_relative_change,
            c.k1_change,
            c.phi_change,
            c.single_tooth_relative_change,
            c.double_tooth_relative_change
        )?;
    }
    for w in &ms.warnings {
        writeln!(out, "warning             {w}")?;
    }
    Ok(())
}

/// The preset, the mesh settings and, for the real tooth, its form.
fn write_settings(out: &mut dyn Write, name: &str, ms: &MeshStiffness) -> std::io::Result<()> {
    let g = &ms.geometry;
    let s = &ms.settings;
    writeln!(out, "preset              {name} ({})", g.kind.as_str())?;
    writeln!(
        out,
        "settings            hertz {}, {} slices, {} positions, worm {:?}, load width {:?}, load {} N",
        hertz_name(s.hertz),
        s.slices,
        s.positions,
        s.worm_model,
        s.load_width,
        num(s.load_n, 4)
    )?;
    if s.tooth_model == ToothModel::Fillet {
        writeln!(
            out,
            "tooth model         fillet (involute + trochoidal fillet, FE-fitted foundation at the fillet–root junction; rack heights from the pitch line)"
        )?;
        for (label, m) in [("driver", &g.driver), ("driven", &g.driven)] {
            let t = &m.section.tooth;
            writeln!(
                out,
                "  {label:<18}{} {} mm  theta_f {} rad  S_f/2 {} mm{}",
                if m.section.kind == SectionKind::Rack {
                    "form height"
                } else {
                    "r_form"
                },
                num(t.form_radius_mm, 5),
                num(t.fillet_root_half_angle_rad, 5),
                num(t.root_half_width_mm, 5),
                if t.undercut { "  (undercut)" } else { "" }
            )?;
        }
    }
    Ok(())
}

/// Each member's geometry.
fn write_members(out: &mut dyn Write, ms: &MeshStiffness) -> std::io::Result<()> {
    let g = &ms.geometry;
    for (label, m) in [("driver", &g.driver), ("driven", &g.driven)] {
        writeln!(
            out,
            "{label:<20}z {}  m_t {} mm  alpha_t {} deg  r {}  r_b {}  r_a {}  r_f {} mm  beta_b {} deg  z_n {}",
            m.teeth,
            num(m.transverse_module_mm, 5),
            num(m.transverse_pressure_angle_deg, 5),
            num(m.pitch_radius_mm, 5),
            num(m.base_radius_mm, 5),
            num(m.tip_radius_mm, 5),
            num(m.root_radius_mm, 5),
            num(m.base_helix_angle_deg, 5),
            num(m.virtual_teeth, 4)
        )?;
    }
    Ok(())
}

/// Contact ratio, the Fourier fit, the zones and the harmonics.
fn write_summary(out: &mut dyn Write, ms: &MeshStiffness) -> std::io::Result<()> {
    let g = &ms.geometry;
    let exact = g.contact_ratio_crossed_exact.map_or(String::new(), |e| {
        format!(" (exact crossed-axes geometry {})", num(e, 5))
    });
    writeln!(
        out,
        "contact ratio       {}{exact}  overlap {}",
        num(ms.contact_ratio, 6),
        num(ms.overlap_ratio, 4)
    )?;
    writeln!(
        out,
        "mesh stiffness      km {} N/m   k1/km {}   phi {} rad",
        num(ms.km, 5),
        num(ms.k1, 4),
        num(ms.phi, 4)
    )?;
    writeln!(
        out,
        "zones               single-tooth {} N/m   double-tooth {} N/m   min {}  max {}",
        num(ms.single_tooth, 5),
        num(ms.double_tooth, 5),
        num(ms.k_min, 5),
        num(ms.k_max, 5)
    )?;
    let h: Vec<String> = ms
        .harmonics
        .iter()
        .map(|h| format!("{}: {} @ {}", h.order, num(h.amplitude, 3), num(h.phase, 3)))
        .collect();
    writeln!(out, "harmonics (rel)     {}", h.join("  "))
}

/// The compliance shares and the ISO 6336-1 Method B cross-check.
fn write_shares_and_iso(out: &mut dyn Write, ms: &MeshStiffness) -> std::io::Result<()> {
    let b = &ms.breakdown;
    writeln!(out, "compliance shares   hertz {}", pct(b.shares.hertz))?;
    for (i, label) in ["driver", "driven"].into_iter().enumerate() {
        let terms: Vec<String> = b.shares.members[i]
            .iter()
            .map(|(t, v)| format!("{} {}", t.name(), pct(v)))
            .collect();
        writeln!(
            out,
            "  {label:<18}{}  total {}",
            terms.join("  "),
            pct(b.member(i))
        )?;
    }
    let i = &ms.iso6336;
    writeln!(
        out,
        "ISO 6336-1 B        c'_th {}  c' {}  c_gamma_alpha {}  c_gamma_beta {} N/(mm·µm)  -> c'·b {} N/m, c_gamma_alpha·b {} N/m{}",
        num(i.c_prime_th, 5),
        num(i.c_prime, 5),
        num(i.c_gamma_alpha, 5),
        num(i.c_gamma_beta, 5),
        num(i.single_stiffness_n_per_m, 4),
        num(i.mesh_stiffness_n_per_m, 4),
        if i.applicable {
            ""
        } else {
            "  (outside ISO's scope: order of magnitude only)"
        }
    )?;
    Ok(())
}

/// The curve as CSV: one row per mesh position, every component of up to
/// two tooth pairs.
fn write_csv(out: &mut Csv<'_>, ms: &MeshStiffness) -> Result<(), CliError> {
    let names: Vec<String> = Components::names().collect();
    let mut head: Vec<String> = ["position", "k", "pairs"].map(String::from).to_vec();
    for i in 1..=2 {
        head.extend([format!("radius_1_{i}"), format!("radius_2_{i}")]);
        head.extend(names.iter().map(|n| format!("{n}_{i}")));
        head.push(format!("k_{i}"));
    }
    out.row(&head)?;
    for c in &ms.curve {
        let mut row = vec![field(c.position), field(c.k), c.pairs.len().to_string()];
        for i in 0..2 {
            match c.pairs.get(i) {
                Some(p) => {
                    row.extend([field(p.radius_1), field(p.radius_2)]);
                    row.extend(p.components.values().map(field));
                    row.push(field(p.k));
                }
                None => row.extend(std::iter::repeat_n(String::new(), names.len() + 3)),
            }
        }
        out.row(&row)?;
    }
    Ok(())
}

/// The summary's change when the slices and positions are doubled.
fn convergence(
    pair: &gearscope::gear::GearPair,
    settings: &gearscope::stiffness::MeshSettings,
    ms: &MeshStiffness,
) -> Result<Convergence, CliError> {
    let mut fine = settings.clone();
    fine.slices *= 2;
    fine.positions *= 2;
    let f = super::progress::with_spinner("convergence check (2× slices, 2× positions)", || {
        compute_stiffness(pair, &fine, Default::default())
    })
    .map_err(CliError::failure)?;
    Ok(Convergence {
        slices: fine.slices,
        positions: fine.positions,
        km_relative_change: rel(f.km, ms.km),
        k1_change: f.k1 - ms.k1,
        phi_change: f.phi - ms.phi,
        single_tooth_relative_change: rel(f.single_tooth, ms.single_tooth),
        double_tooth_relative_change: rel(f.double_tooth, ms.double_tooth),
    })
}
