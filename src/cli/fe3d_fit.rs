//! `gearscope fe3d --fit-width --input DIR`: the effective loaded width
//! (`stiffness::load_width::FITTED`) fitted to the cached 3-D FE tables of DIR
//! (`contrib/fe3d-grid.sh` writes them): the source pair (`default.csv`, the
//! built-in preset) and every `fit-NAME.toml` beside its `fit-NAME.csv` are
//! fitted; `holdout-NAME`, `rim-NAME` and `grid-NAME` (the wider grid of
//! issue 22) pairs are only checked. Prints the
//! Rust table and, per variant, the range of PEM/FE − 1 under the fit and
//! under the table in use; with `--trust-table`, instead the Rust table of
//! `stiffness::trust::GRID` (each variant's place and its range under the
//! default body's table).

use std::io::Write;
use std::path::{Path, PathBuf};

use gearscope::fe::width_fit::WidthPoint;
use gearscope::physical::mesh_settings;
use gearscope::preset::Preset;
use gearscope::stiffness::BodyModel;
use gearscope::stiffness::load_width::{FITTED, TORSION_FIT, WidthLaw};
use gearscope::stiffness::trust::GridPoint;
use gearscope::stiffness::{gear_width_sample, geometry, normal_force_from_gear_torque};

use super::fe3d::Fe3dArgs;
use super::output::read_csv;
use super::{CliError, Sink};

/// One variant: its name, whether it is fitted, where it sits on the
/// grid's axes, and its points.
struct Variant {
    name: String,
    fitted: bool,
    at: GridPoint,
    points: Vec<WidthPoint>,
}

/// One row of a cached table: s (mm), pairs, and the FE's whole, tooth and
/// body compliances (µm/N).
type Row = (f64, usize, [f64; 3]);

/// The rows of a `gearscope fe3d --format csv` table (read through the `csv`
/// crate): s ≥ 0 mm, pairs a whole number 1–4, the FE compliance > 0 µm/N
/// and its tooth and body parts ≥ 0, at least one row (blank lines skipped).
fn read_table(path: &Path) -> Result<Vec<Row>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let table = read_csv(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let (head, records) = (table.head, table.rows);
    let col = |k: &str| {
        head.iter()
            .position(|h| h == k)
            .ok_or_else(|| format!("{}: no column {k}", path.display()))
    };
    let (s, p, fe) = (col("s_mm")?, col("pairs")?, col("fe_um_per_n")?);
    let (tooth, body) = (col("fe_tooth_um_per_n")?, col("fe_body_um_per_n")?);
    let rows = records
        .iter()
        .map(|(line, v)| {
            let at = |c: usize, name: &str, ok: &dyn Fn(f64) -> bool, allowed: &str| {
                let x = v
                    .get(c)
                    .and_then(|x| x.parse::<f64>().ok())
                    .ok_or_else(|| {
                        format!("{} line {line}: {name} is not a number", path.display())
                    })?;
                if x.is_finite() && ok(x) {
                    Ok(x)
                } else {
                    Err(format!(
                        "{} line {line}: {name} = {} (allowed: {allowed})",
                        path.display(),
                        gearscope::numfmt::msg_num(x)
                    ))
                }
            };
            let whole = |x: f64| x.fract() == 0.0 && (1.0..=4.0).contains(&x);
            let part = |c: usize, name: &str| at(c, name, &|x| x > 0.0, "> 0 µm/N");
            Ok((
                at(s, "s_mm", &|x| x >= 0.0, "≥ 0 mm")?,
                at(p, "pairs", &whole, "a whole number 1–4")? as usize,
                [
                    part(fe, "fe_um_per_n")?,
                    part(tooth, "fe_tooth_um_per_n")?,
                    part(body, "fe_body_um_per_n")?,
                ],
            ))
        })
        .collect::<Result<Vec<_>, String>>()?;
    if rows.is_empty() {
        return Err(format!("{}: no rows", path.display()));
    }
    Ok(rows)
}

/// The points of one variant: the PEM's gear at each FE row.
fn variant(
    name: &str,
    preset: &Preset,
    (table, fitted): (&Path, bool),
    body: BodyModel,
) -> Result<Variant, String> {
    let pair = preset.gear_pair();
    let load = normal_force_from_gear_torque(&pair, preset.operating.torque_nm);
    let settings = gearscope::stiffness::MeshSettings {
        body_model: body,
        ..mesh_settings(preset, load)
    };
    let points = read_table(table)?
        .into_iter()
        .map(|(s, pairs, [fe, tooth, body])| {
            let sample = gear_width_sample(&pair, &settings, s, pairs)
                .map_err(|e| format!("{name}: {e}"))?;
            Ok(WidthPoint {
                sample,
                fe_um_per_n: fe,
                fe_parts_um_per_n: (tooth, body),
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let d = geometry::derive(&pair, settings.worm_model, &mut Vec::new())
        .map_err(|e| format!("{name}: {e}"))?;
    Ok(Variant {
        name: name.into(),
        fitted,
        at: GridPoint::of(&d.geometry.driven, pair.driven.material.poisson_ratio),
        points,
    })
}

/// Every variant of `dir`, the source pair first, then by name, each gear
/// under the body model `body`.
fn variants(dir: &Path, body: BodyModel) -> Result<Vec<Variant>, String> {
    let builtin = Preset::builtin("default").map_err(|e| e.to_string())?;
    let mut out = vec![variant(
        "default",
        &builtin,
        (&dir.join("default.csv"), true),
        body,
    )?];
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    for toml in files {
        let name = toml
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let fitted = name.starts_with("fit-");
        let checked = ["holdout-", "rim-", "grid-"]
            .iter()
            .any(|p| name.starts_with(p));
        if !fitted && !checked {
            continue;
        }
        let preset = Preset::load(&toml.to_string_lossy()).map_err(|e| e.to_string())?;
        out.push(variant(
            &name,
            &preset,
            (&toml.with_extension("csv"), fitted),
            body,
        )?);
    }
    Ok(out)
}

/// The Rust source of the table `name` for `law`, three significant digits.
#[cfg(feature = "fit")]
fn rust_source(name: &str, law: &WidthLaw) -> String {
    let mut s = format!("pub const {name}: WidthLaw = WidthLaw {{\n");
    for (n, v) in WidthLaw::NAMES.iter().zip(law.to_array()) {
        s.push_str(&format!("    {n}: {},\n", literal(v, 3)));
    }
    s.push_str("};\n");
    s
}

fn range(points: &[WidthPoint], law: &WidthLaw, body: BodyModel) -> (f64, f64) {
    points
        .iter()
        .map(|p| p.error(law, body))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
            (lo.min(e), hi.max(e))
        })
}

/// A number as a Rust f64 literal, `digits` significant digits.
fn literal(v: f64, digits: usize) -> String {
    let mut lit = gearscope::numfmt::sig(v, digits);
    if !lit.contains(['.', 'e']) {
        lit.push_str(".0");
    }
    lit
}

/// The Rust source of `stiffness::trust::GRID`: every variant of `dir`, its
/// place and its range of PEM/FE − 1 under the default body's `FITTED`.
fn trust_table(dir: &Path) -> Result<String, String> {
    let mut s = String::from("pub const GRID: &[GridGear] = &[\n");
    for v in variants(dir, BodyModel::Fitted)? {
        let (lo, hi) = range(&v.points, &FITTED, BodyModel::Fitted);
        let p = &v.at;
        let at = [
            p.teeth,
            p.helix_deg,
            p.face_modules,
            p.rim_modules,
            p.poisson,
        ]
        .map(|x| literal(x, 4));
        s.push_str(&format!(
            "    gear({:?}, {}, [{}], [{}, {}]),\n",
            v.name,
            !v.fitted,
            at.join(", "),
            literal(lo, 3),
            literal(hi, 3)
        ));
    }
    s.push_str("];\n");
    Ok(s)
}

/// One CSV row per point of every variant of `dir` under `body` and its
/// table in use: the gear's place, h/H, and the FE's and the PEM's (tooth,
/// body) compliances, µm/N.
fn parts_table(dir: &Path, body: BodyModel) -> Result<String, String> {
    let law = law_named(body).1;
    let mut s = String::from(
        "name,fitted,teeth,helix_deg,face_modules,rim_modules,poisson,h_over_depth,\
         fe_tooth_um_per_n,fe_body_um_per_n,pem_tooth_um_per_n,pem_body_um_per_n,\
         torsion_share,web_per_foundation,whole_depth_mm,height_mm,ellipse_width_mm,\
         normal_module_mm,face_width_mm,axial_position_mm,tan_base_helix,tooth_length_mm,\
         bore_radius_mm,root_radius_mm,tooth_um_mm_per_n,foundation_um_mm_per_n\n",
    );
    for v in variants(dir, body)? {
        let p = &v.at;
        for w in &v.points {
            let (t, b) = w.sample.parts_under(&law, body);
            let (ft, fb) = w.fe_parts_um_per_n;
            let x = &w.sample.inputs;
            s.push_str(&format!(
                "{},{},{},{},{},{},{},{},{ft},{fb},{t},{b},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                v.name,
                v.fitted,
                p.teeth,
                p.helix_deg,
                p.face_modules,
                p.rim_modules,
                p.poisson,
                x.height_above_root / x.whole_depth,
                w.sample.torsion_share,
                w.sample.web_per_foundation,
                x.whole_depth,
                x.height_above_root,
                x.ellipse_width,
                x.normal_module,
                x.face_width,
                x.axial_position,
                x.tan_base_helix,
                x.tooth_length,
                x.bore_radius,
                x.root_radius,
                w.sample.tooth_um_mm,
                w.sample.foundation_um_mm
            ));
        }
    }
    Ok(s)
}

/// The width table `body` uses, and its name in the source.
fn law_named(body: BodyModel) -> (&'static str, WidthLaw) {
    match body {
        BodyModel::Fitted => ("FITTED", FITTED),
        BodyModel::Torsion => ("TORSION_FIT", TORSION_FIT),
    }
}

pub fn run(args: &Fe3dArgs) -> Result<(), CliError> {
    let dir = args.input.as_deref().ok_or_else(|| {
        CliError::Input("--fit-width needs --input <directory of 3-D FE tables>".into())
    })?;
    if args.parts_table {
        let body = super::stiffness::body_model(args.body_model.as_deref());
        let table = parts_table(dir, body)
            .map_err(|e| CliError::Input(format!("--input {}: {e}", dir.display())))?;
        let mut out = Sink::new(args.common.out.output.as_deref());
        write!(out, "{table}")?;
        out.finish()?;
        return Ok(());
    }
    if args.trust_table {
        let table = trust_table(dir)
            .map_err(|e| CliError::Input(format!("--input {}: {e}", dir.display())))?;
        let mut out = Sink::new(args.common.out.output.as_deref());
        write!(out, "{table}")?;
        out.finish()?;
        return Ok(());
    }
    refit(args, dir)
}

/// The refit without the solver: name the feature that brings it.
#[cfg(not(feature = "fit"))]
fn refit(_: &Fe3dArgs, _: &Path) -> Result<(), CliError> {
    Err(CliError::Input(
        "--fit-width (without --trust-table) refits the width's table with Levenberg–Marquardt, \
         which this build leaves out: build with `--features fit` (cargo build --release --features fit)"
            .into(),
    ))
}

/// Fit the width law to the fitted variants of `dir` and print its table and
/// each variant's range of PEM/FE − 1.
#[cfg(feature = "fit")]
fn refit(args: &Fe3dArgs, dir: &Path) -> Result<(), CliError> {
    let body = super::stiffness::body_model(args.body_model.as_deref());
    let all = variants(dir, body)
        .map_err(|e| CliError::Input(format!("--input {}: {e}", dir.display())))?;
    let points: Vec<WidthPoint> = all
        .iter()
        .filter(|v| v.fitted)
        .flat_map(|v| v.points.iter().copied())
        .collect();
    let (name, in_use) = law_named(body);
    let fit = gearscope::fe::width_fit::fit(&points, &in_use, body)
        .ok_or_else(|| CliError::Input("the width fit did not converge".into()))?;
    let mut out = Sink::new(args.common.out.output.as_deref());
    write!(out, "{}", rust_source(name, &fit.law))?;
    writeln!(
        out,
        "// {} points of {} fitted variants; Levenberg–Marquardt, {} evaluations; rms {:.2} %, worst {:.2} %",
        points.len(),
        all.iter().filter(|v| v.fitted).count(),
        fit.evaluations,
        100.0 * fit.rms,
        100.0 * fit.max_abs
    )?;
    for v in &all {
        let (lo, hi) = range(&v.points, &fit.law, body);
        let (ulo, uhi) = range(&v.points, &in_use, body);
        writeln!(
            out,
            "// {:<20} {:>2} points: PEM/FE - 1 from {:+.2} % to {:+.2} % (the table in use: {:+.2} % to {:+.2} %){}",
            v.name,
            v.points.len(),
            100.0 * lo,
            100.0 * hi,
            100.0 * ulo,
            100.0 * uhi,
            if v.fitted { "" } else { ", not fitted" }
        )?;
    }
    out.finish()?;
    Ok(())
}
