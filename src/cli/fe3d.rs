//! `gearscope fe3d`: the 3-D finite-element check of the crossed (worm–helical)
//! pair's gear — the whole helical gear extruded along its helix into
//! quadratic wedges, clamped at the bore, loaded at N points of the path of
//! contact by the PEM's own Hertz ellipse — beside the PEM's gear compliance
//! (bending + shear + axial + foundation, no Hertz) for both tooth models, with
//! the degrees of freedom, the time and the peak resident memory.

use std::io::Write;
use std::time::Instant;

use clap::Args;
use gearscope::fe::solid_gear::{
    SolidCheck, SolidSettings, helical_gear, path_positions, pem_gear, pem_pair,
};
use gearscope::physical::mesh_settings;
use gearscope::stiffness::{ToothModel, mesh_stiffness, normal_force_from_gear_torque};
use serde::Serialize;

use super::{CliError, Common, Format, Sink, num};

#[derive(Debug, Args)]
pub struct Fe3dArgs {
    #[command(flatten)]
    pub common: Common,
    /// Contact positions along the path of contact.
    #[arg(long, default_value_t = 11, value_parser = clap::value_parser!(u32).range(1..=40))]
    pub positions: u32,
    /// Boundary spacing on the loaded tooth, a fraction of the transverse module.
    #[arg(long, default_value_t = SolidSettings::default().h_over_module)]
    pub h: f64,
    /// Layer thickness in the loaded zone, a fraction of the transverse module.
    #[arg(long, default_value_t = SolidSettings::default().dz_over_module)]
    pub dz: f64,
}

/// Allowed `--h` and `--dz` (fractions of the module): finer runs into
/// millions of unknowns, coarser does not resolve the tooth.
const H_RANGE: (f64, f64) = (0.05, 0.25);
const DZ_RANGE: (f64, f64) = (0.05, 1.0);

/// One position as printed.
#[derive(Debug, Serialize)]
struct Row {
    s_mm: f64,
    pairs: usize,
    radius_mm: f64,
    z_mm: f64,
    semi_axes_mm: [f64; 2],
    fe_um_per_n: f64,
    pem_block_um_per_n: f64,
    pem_fillet_um_per_n: f64,
    /// The PEM's loaded width (block), mm.
    pem_width_mm: f64,
    /// The loaded width at which the block PEM would equal the FE, mm.
    fe_implied_width_mm: f64,
}

impl Row {
    /// The columns in output order (pairs as a number).
    fn fields(&self) -> [f64; 11] {
        [
            self.s_mm,
            self.pairs as f64,
            self.radius_mm,
            self.z_mm,
            self.semi_axes_mm[0],
            self.semi_axes_mm[1],
            self.fe_um_per_n,
            self.pem_block_um_per_n,
            self.pem_fillet_um_per_n,
            self.pem_width_mm,
            self.fe_implied_width_mm,
        ]
    }
}

#[derive(Debug, Serialize)]
struct Report {
    preset: String,
    load_width: String,
    load_n: f64,
    dofs: usize,
    wedges: usize,
    layers: usize,
    h_mm: f64,
    dz_mm: f64,
    seconds: f64,
    peak_rss_mb: Option<f64>,
    units: &'static str,
    rows: Vec<Row>,
}

fn check_range(flag: &str, v: f64, (lo, hi): (f64, f64)) -> Result<(), CliError> {
    if v >= lo && v <= hi {
        return Ok(());
    }
    Err(CliError::Input(format!(
        "{flag} {} is out of range (allowed: [{lo}, {hi}], a fraction of the module)",
        gearscope::numfmt::msg_num(v)
    )))
}

/// Peak resident memory of this process, MB (Linux `VmHWM`).
fn peak_rss_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

pub fn run(args: &Fe3dArgs) -> Result<(), CliError> {
    check_range("--h", args.h, H_RANGE)?;
    check_range("--dz", args.dz, DZ_RANGE)?;
    let preset = args.common.preset_geometry()?;
    let pair = preset.gear_pair();
    let load = normal_force_from_gear_torque(&pair, preset.operating.torque_nm);
    let settings = mesh_settings(&preset, load);
    let pem_of = |tm: ToothModel| {
        let mut s = settings.clone();
        s.tooth_model = tm;
        s.positions = s.positions.max(720);
        mesh_stiffness(&pair, &s).map_err(CliError::input)
    };
    let (block, fillet) = (pem_of(ToothModel::Block)?, pem_of(ToothModel::Fillet)?);
    let at = path_positions(&block, args.positions as usize);
    let fe = SolidSettings {
        h_over_module: args.h,
        dz_over_module: args.dz,
        ..SolidSettings::default()
    };
    let t0 = Instant::now();
    let check: SolidCheck =
        super::progress::with_spinner("solving the 3-D finite elements", || {
            helical_gear(&pair, &settings, &fe, &at)
        })
        .map_err(CliError::input)?;
    let seconds = t0.elapsed().as_secs_f64();
    let rows = check
        .positions
        .iter()
        .map(|p| {
            let pem_block = pem_gear(&block, p.s_mm).unwrap_or(f64::NAN);
            let width = pem_pair(&block, p.s_mm).map_or(f64::NAN, |c| c.loaded_width_mm);
            Row {
                s_mm: p.s_mm,
                pairs: p.pairs,
                radius_mm: p.radius_mm,
                z_mm: p.z_mm,
                semi_axes_mm: p.semi_axes_mm,
                fe_um_per_n: p.fe_um_per_n,
                pem_block_um_per_n: pem_block,
                pem_fillet_um_per_n: pem_gear(&fillet, p.s_mm).unwrap_or(f64::NAN),
                pem_width_mm: width,
                fe_implied_width_mm: width * pem_block / p.fe_um_per_n,
            }
        })
        .collect();
    let report = Report {
        preset: preset.name.clone(),
        load_width: serde_json::to_value(settings.load_width)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default(),
        load_n: settings.load_n,
        dofs: check.dofs,
        wedges: check.wedges,
        layers: check.layers,
        h_mm: check.h_mm,
        dz_mm: check.dz_mm,
        seconds,
        peak_rss_mb: peak_rss_mb(),
        units: "compliance of the gear along the common normal in µm/N (whole gear), no Hertz term",
        rows,
    };
    let write: fn(&mut Sink, &Report) -> std::io::Result<()> = match args.common.format {
        Format::Json => write_json,
        Format::Csv => write_csv,
        Format::Table => write_table,
    };
    let mut out = Sink::new(args.common.output.as_deref());
    write(&mut out, &report)?;
    out.finish()?;
    Ok(())
}

fn write_json(out: &mut Sink, r: &Report) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(r).unwrap_or_default();
    writeln!(out, "{text}")
}

fn pct(pem: f64, fe: f64) -> String {
    if pem.is_finite() && fe.is_finite() && fe != 0.0 {
        format!("{:+.1}%", 100.0 * (pem / fe - 1.0))
    } else {
        "—".into()
    }
}

fn write_table(out: &mut Sink, r: &Report) -> std::io::Result<()> {
    writeln!(
        out,
        "preset {} gear (3-D FE, 15-node wedges: {} dofs, {} wedges, {} layers, h {} mm, dz {} mm; {} s, peak memory {} MB)",
        r.preset,
        r.dofs,
        r.wedges,
        r.layers,
        num(r.h_mm, 4),
        num(r.dz_mm, 4),
        num(r.seconds, 3),
        r.peak_rss_mb.map_or("—".into(), |m| num(m, 4)),
    )?;
    writeln!(
        out,
        "load {} N per mesh, loaded width of the PEM: {}",
        num(r.load_n, 4),
        r.load_width
    )?;
    writeln!(
        out,
        "{:>8} {:>5} {:>8} {:>7} {:>15} {:>10} {:>10} {:>8} {:>10} {:>8} {:>15}",
        "s (mm)",
        "pairs",
        "r (mm)",
        "z (mm)",
        "ellipse a, b",
        "FE",
        "PEM block",
        "vs FE",
        "PEM fillet",
        "vs FE",
        "width PEM, FE"
    )?;
    for row in &r.rows {
        let [s, pairs, r, z, a, b, fe, pb, pf, wp, wf] = row.fields();
        writeln!(
            out,
            "{s:>8.4} {pairs:>5} {r:>8.4} {z:>7.4} {a:>7.4},{b:>7.4} {fe:>10.5} {pb:>10.5} {:>8} {pf:>10.5} {:>8} {wp:>7.3},{wf:>7.3}",
            pct(pb, fe),
            pct(pf, fe),
        )?;
    }
    writeln!(out, "{}", r.units)?;
    writeln!(
        out,
        "width: the PEM's loaded width (block) and the width at which it would equal the FE, mm"
    )
}

fn write_csv(out: &mut Sink, r: &Report) -> std::io::Result<()> {
    writeln!(
        out,
        "s_mm,pairs,radius_mm,z_mm,semi_major_mm,semi_minor_mm,fe_um_per_n,pem_block_um_per_n,pem_fillet_um_per_n,pem_width_mm,fe_implied_width_mm"
    )?;
    for row in &r.rows {
        let fields = row.fields();
        let line: Vec<String> = fields.iter().map(|v| v.to_string()).collect();
        writeln!(out, "{}", line.join(","))?;
    }
    Ok(())
}
