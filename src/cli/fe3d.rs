//! `gearscope fe3d`: the 3-D finite-element check of the crossed (worm–helical)
//! pair's gear — the whole helical gear extruded along its helix into
//! quadratic wedges, clamped at the bore, loaded at N points of the path of
//! contact by the PEM's own Hertz ellipse — beside the PEM's gear compliance
//! (bending + shear + axial + foundation, no Hertz), solved twice — clamped at
//! the bore (the gear) and at the root circle (the tooth alone; the difference
//! is the body's part) — and the PEM beside it: its tooth and foundation
//! parts and its total under each loaded-width model, with the degrees of
//! freedom, the time and the peak resident memory.

use std::io::Write;
use std::time::Instant;

use clap::Args;
use gearscope::fe::Clamp;
use gearscope::fe::FeError;
use gearscope::fe::solid_gear::{
    MAX_MEMORY_BYTES, SolidPosition, SolidSettings, helical_gear_clamped, path_positions, pem_gear,
    pem_pair,
};
use gearscope::physical::mesh_settings;
use gearscope::stiffness::{
    LoadWidth, MeshSettings, MeshStiffness, mesh_stiffness, normal_force_from_gear_torque,
    setting_word,
};
use serde::Serialize;

use super::output::{self, Csv, Render, field};
use super::{CliError, Common, num};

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
    /// The most memory the 3-D stiffness and its Cholesky factor may take,
    /// GB (estimated from the mesh before either is allocated; the default
    /// run takes about 2 GB).
    #[arg(long, value_name = "GB", default_value_t = MAX_MEMORY_BYTES / 1e9)]
    pub max_memory: f64,
    /// Instead: fit the effective loaded width to the cached 3-D FE tables of
    /// `--input` (e.g. tests/data/fe3d: `default.csv` and `fit-*.toml`/`.csv`
    /// are fitted, `holdout-*` only checked) and print the Rust table of
    /// `load_width::FITTED` with each variant's deviations.
    #[arg(long, conflicts_with_all = ["positions", "h", "dz", "preset", "set", "svg", "format"])]
    pub fit_width: bool,
    /// The directory read by --fit-width.
    #[arg(long, requires = "fit_width")]
    pub input: Option<std::path::PathBuf>,
    /// With --fit-width: print instead the Rust table of the 3-D FE grid
    /// (`stiffness::trust::GRID`: each table's gear and its PEM/FE − 1 range
    /// under the default body), from which `stiffness` takes its band.
    #[arg(long, requires = "fit_width", conflicts_with = "body_model")]
    pub trust_table: bool,
    /// With --fit-width: print instead one CSV row per cached FE point (the
    /// gear's place on the grid, its height, and the FE's and the PEM's
    /// tooth and body compliances under the body model and its table in
    /// use), to tabulate where the error is.
    #[arg(long, requires = "fit_width", conflicts_with = "trust_table")]
    pub parts_table: bool,
    /// Body model of the PEM's effective width (and of `--fit-width`):
    /// `fitted` (the default) or `torsion` (docs/model.md §11).
    #[arg(long, value_parser = super::stiffness::BODY_MODELS)]
    pub body_model: Option<String>,
}

/// Allowed `--h` and `--dz` (fractions of the module): finer runs into
/// millions of unknowns, coarser does not resolve the tooth.
const H_RANGE: (f64, f64) = (0.05, 0.25);
const DZ_RANGE: (f64, f64) = (0.05, 1.0);

/// The loaded-width models, in the order of the table's last columns.
const WIDTHS: [(LoadWidth, &str); 4] = [
    (LoadWidth::Effective, "effective"),
    (LoadWidth::Dispersed, "dispersed"),
    (LoadWidth::Ellipse, "ellipse"),
    (LoadWidth::FullFace, "full-face"),
];

/// One position as printed. Compliances in µm/N.
#[derive(Debug, Serialize)]
struct Row {
    s_mm: f64,
    pairs: usize,
    radius_mm: f64,
    z_mm: f64,
    semi_axes_mm: [f64; 2],
    /// Clamped at the bore: the gear's compliance.
    fe_um_per_n: f64,
    /// Clamped at the root circle: the tooth alone.
    fe_tooth_um_per_n: f64,
    /// The difference: the body's (the foundation's) part.
    fe_body_um_per_n: f64,
    /// The PEM with the preset's tooth model and loaded width.
    pem_um_per_n: f64,
    /// Its bending + shear + axial part.
    pem_tooth_um_per_n: f64,
    /// Its foundation part.
    pem_foundation_um_per_n: f64,
    /// Its widths (tooth terms, foundation), mm.
    pem_widths_mm: [f64; 2],
    /// The PEM (preset's tooth model) under each loaded-width model, in [`WIDTHS`] order.
    pem_by_load_width_um_per_n: [f64; 4],
}

impl Row {
    /// The columns of the CSV, in order.
    fn fields(&self) -> Vec<f64> {
        let mut v = vec![
            self.s_mm,
            self.pairs as f64,
            self.radius_mm,
            self.z_mm,
            self.semi_axes_mm[0],
            self.semi_axes_mm[1],
            self.fe_um_per_n,
            self.fe_tooth_um_per_n,
            self.fe_body_um_per_n,
            self.pem_um_per_n,
            self.pem_tooth_um_per_n,
            self.pem_foundation_um_per_n,
            self.pem_widths_mm[0],
            self.pem_widths_mm[1],
        ];
        v.extend(self.pem_by_load_width_um_per_n);
        v
    }
}

const CSV_HEADER: &str = "s_mm,pairs,radius_mm,z_mm,semi_major_mm,semi_minor_mm,fe_um_per_n,fe_tooth_um_per_n,fe_body_um_per_n,pem_um_per_n,pem_tooth_um_per_n,pem_foundation_um_per_n,pem_tooth_width_mm,pem_foundation_width_mm,pem_effective_um_per_n,pem_dispersed_um_per_n,pem_ellipse_um_per_n,pem_full_face_um_per_n";

#[derive(Debug, Serialize)]
struct Report {
    preset: String,
    tooth_model: String,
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
    load_widths: [&'static str; 4],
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

/// Allowed `--max-memory`, GB.
const MAX_MEMORY_RANGE: (f64, f64) = (0.01, 1e6);

/// Refuse a `--max-memory` outside [`MAX_MEMORY_RANGE`].
fn check_memory_flag(gb: f64) -> Result<(), CliError> {
    let (lo, hi) = MAX_MEMORY_RANGE;
    if gb.is_finite() && (lo..=hi).contains(&gb) {
        return Ok(());
    }
    Err(CliError::Input(format!(
        "--max-memory {} is out of range (allowed: [{lo}, {hi}] GB)",
        gearscope::numfmt::msg_num(gb)
    )))
}

/// An FE error as the CLI's: over the memory limit, the flags to change.
fn memory_refusal(args: &Fe3dArgs, e: FeError) -> CliError {
    let FeError::Memory { bytes, .. } = e else {
        return CliError::input(e);
    };
    let need = bytes / 1e9;
    CliError::Input(format!(
        "{e} (--max-memory {}): coarsen the mesh (--h {} or --dz {} larger) or raise --max-memory to {} to run it anyway",
        gearscope::numfmt::msg_num(args.max_memory),
        gearscope::numfmt::msg_num(args.h),
        gearscope::numfmt::msg_num(args.dz),
        gearscope::numfmt::sig(need * 1.2, 2)
    ))
}

/// Peak resident memory of this process, MB (Linux `VmHWM`).
fn peak_rss_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

pub fn run(args: &Fe3dArgs) -> Result<(), CliError> {
    if args.fit_width {
        return super::fe3d_fit::run(args);
    }
    check_range("--h", args.h, H_RANGE)?;
    check_range("--dz", args.dz, DZ_RANGE)?;
    check_memory_flag(args.max_memory)?;
    let preset = args.common.preset_geometry()?;
    let pair = preset.gear_pair();
    let load = normal_force_from_gear_torque(&pair, preset.operating.torque_nm);
    let mut settings = mesh_settings(&preset, load);
    settings.positions = settings.positions.max(720);
    settings.body_model = super::stiffness::body_model(args.body_model.as_deref());
    let pem_of = |lw: LoadWidth| {
        let s = MeshSettings {
            load_width: lw,
            ..settings.clone()
        };
        mesh_stiffness(&pair, &s).map_err(CliError::input)
    };
    // The preset's own width first: the FE (and its memory check) needs only it.
    let pem = pem_of(settings.load_width)?;
    let at = path_positions(&pem, args.positions as usize);
    let fe = SolidSettings {
        h_over_module: args.h,
        dz_over_module: args.dz,
        max_memory_bytes: args.max_memory * 1e9,
        ..SolidSettings::default()
    };
    let t0 = Instant::now();
    let solve = |clamp| helical_gear_clamped(&pair, &settings, &fe, &at, clamp);
    let (bore, root) = super::progress::with_spinner("solving the 3-D finite elements", || {
        Ok::<_, gearscope::fe::FeError>((solve(Clamp::Bore)?, solve(Clamp::RootCircle)?))
    })
    .map_err(|e| memory_refusal(args, e))?;
    let seconds = t0.elapsed().as_secs_f64();
    let by_width = WIDTHS
        .iter()
        .map(|&(lw, _)| {
            if lw == settings.load_width {
                Ok(pem.clone())
            } else {
                pem_of(lw)
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let rows = bore
        .positions
        .iter()
        .zip(&root.positions)
        .map(|(p, t)| row(p, t, &pem, &by_width))
        .collect();
    let report = Report {
        preset: preset.name.clone(),
        tooth_model: setting_word(settings.tooth_model),
        load_width: setting_word(settings.load_width),
        load_n: settings.load_n,
        dofs: bore.dofs,
        wedges: bore.wedges,
        layers: bore.layers,
        h_mm: bore.h_mm,
        dz_mm: bore.dz_mm,
        seconds,
        peak_rss_mb: peak_rss_mb(),
        units: "compliance of the gear along the common normal in µm/N (whole gear), no Hertz term",
        load_widths: WIDTHS.map(|(_, w)| w),
        rows,
    };
    args.common.out.emit_without_figure(&report)
}

/// One printed row from the bore- and root-clamped FE and the PEM curves.
fn row(p: &SolidPosition, t: &SolidPosition, pem: &MeshStiffness, by: &[MeshStiffness]) -> Row {
    let pc = pem_pair(pem, p.s_mm);
    let (tooth, foundation) = pc.map_or((f64::NAN, f64::NAN), |c| c.gear_compliance_parts());
    Row {
        s_mm: p.s_mm,
        pairs: p.pairs,
        radius_mm: p.radius_mm,
        z_mm: p.z_mm,
        semi_axes_mm: p.semi_axes_mm,
        fe_um_per_n: p.fe_um_per_n,
        fe_tooth_um_per_n: t.fe_um_per_n,
        fe_body_um_per_n: p.fe_um_per_n - t.fe_um_per_n,
        pem_um_per_n: pem_gear(pem, p.s_mm).unwrap_or(f64::NAN),
        pem_tooth_um_per_n: tooth,
        pem_foundation_um_per_n: foundation,
        pem_widths_mm: pc.map_or([f64::NAN; 2], |c| {
            [c.loaded_width_mm, c.foundation_width_mm]
        }),
        pem_by_load_width_um_per_n: std::array::from_fn(|i| {
            by.get(i)
                .and_then(|m| pem_gear(m, p.s_mm))
                .unwrap_or(f64::NAN)
        }),
    }
}

impl Render for Report {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write_table(out, self)
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        out.row(CSV_HEADER.split(','))?;
        for row in &self.rows {
            out.row(row.fields().into_iter().map(field))?;
        }
        Ok(())
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        output::json(out, self)
    }
}

fn pct(pem: f64, fe: f64) -> String {
    if pem.is_finite() && fe.is_finite() && fe != 0.0 {
        format!("{:+.1}%", 100.0 * (pem / fe - 1.0))
    } else {
        "—".into()
    }
}

fn write_table(out: &mut dyn Write, r: &Report) -> std::io::Result<()> {
    writeln!(
        out,
        "preset {} gear (3-D FE, 15-node wedges: {} dofs, {} wedges, {} layers, h {} mm, dz {} mm; {} s for both clamps, peak memory {} MB)",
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
        "load {} N per mesh; PEM: tooth model {}, loaded width {}",
        num(r.load_n, 4),
        r.tooth_model,
        r.load_width
    )?;
    writeln!(
        out,
        "{:>7} {:>5} {:>7} {:>7} {:>8} {:>8} {:>8} {:>8} {:>7} {:>7} {:>7} | {:>9} {:>9} {:>9} {:>9}",
        "s (mm)",
        "pairs",
        "r (mm)",
        "z (mm)",
        "FE",
        "tooth",
        "body",
        "PEM",
        "vs FE",
        "tooth",
        "body",
        r.load_widths[0],
        r.load_widths[1],
        r.load_widths[2],
        r.load_widths[3],
    )?;
    for row in &r.rows {
        let by = row
            .pem_by_load_width_um_per_n
            .map(|c| pct(c, row.fe_um_per_n));
        writeln!(
            out,
            "{:>7.4} {:>5} {:>7.4} {:>7.4} {:>8.5} {:>8.5} {:>8.5} {:>8.5} {:>7} {:>7} {:>7} | {:>9} {:>9} {:>9} {:>9}",
            row.s_mm,
            row.pairs,
            row.radius_mm,
            row.z_mm,
            row.fe_um_per_n,
            row.fe_tooth_um_per_n,
            row.fe_body_um_per_n,
            row.pem_um_per_n,
            pct(row.pem_um_per_n, row.fe_um_per_n),
            pct(row.pem_tooth_um_per_n, row.fe_tooth_um_per_n),
            pct(row.pem_foundation_um_per_n, row.fe_body_um_per_n),
            by[0],
            by[1],
            by[2],
            by[3],
        )?;
    }
    writeln!(out, "{}", r.units)?;
    writeln!(
        out,
        "FE clamped at the bore (the gear) and at the root circle (tooth); body = the difference, against the PEM's foundation term"
    )?;
    writeln!(
        out,
        "right: PEM vs FE under each loaded-width model (the preset's tooth model)"
    )
}
