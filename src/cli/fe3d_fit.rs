//! `gearscope fe3d --fit-width --input DIR`: the effective loaded width
//! (`stiffness::load_width::FITTED`) fitted to the cached 3-D FE tables of DIR
//! (`contrib/fe3d-grid.sh` writes them): the source pair (`default.csv`, the
//! built-in preset) and every `fit-NAME.toml` beside its `fit-NAME.csv` are
//! fitted; `holdout-NAME` pairs are only checked. Prints the Rust table and,
//! per variant, the range of PEM/FE − 1 under the fit and under the table in use.

use std::io::Write;
use std::path::{Path, PathBuf};

use gearscope::fe::width_fit::{self, WidthPoint};
use gearscope::physical::mesh_settings;
use gearscope::preset::Preset;
use gearscope::stiffness::load_width::{FITTED, WidthLaw};
use gearscope::stiffness::{gear_width_sample, normal_force_from_gear_torque};

use super::fe3d::Fe3dArgs;
use super::output::read_csv;
use super::{CliError, Sink};

/// One variant: its name, whether it is fitted, and its points.
struct Variant {
    name: String,
    fitted: bool,
    points: Vec<WidthPoint>,
}

/// (s, pairs, FE) of a `gearscope fe3d --format csv` table (read through
/// the `csv` crate): s ≥ 0 mm, pairs a whole number 1–4, FE > 0 µm/N, at
/// least one row (blank lines skipped).
fn read_table(path: &Path) -> Result<Vec<(f64, usize, f64)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let table = read_csv(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let (head, records) = (table.head, table.rows);
    let col = |k: &str| {
        head.iter()
            .position(|h| h == k)
            .ok_or_else(|| format!("{}: no column {k}", path.display()))
    };
    let (s, p, fe) = (col("s_mm")?, col("pairs")?, col("fe_um_per_n")?);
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
            Ok((
                at(s, "s_mm", &|x| x >= 0.0, "≥ 0 mm")?,
                at(p, "pairs", &whole, "a whole number 1–4")? as usize,
                at(fe, "fe_um_per_n", &|x| x > 0.0, "> 0 µm/N")?,
            ))
        })
        .collect::<Result<Vec<_>, String>>()?;
    if rows.is_empty() {
        return Err(format!("{}: no rows", path.display()));
    }
    Ok(rows)
}

/// The points of one variant: the PEM's gear at each FE row.
fn variant(name: &str, preset: &Preset, table: &Path, fitted: bool) -> Result<Variant, String> {
    let pair = preset.gear_pair();
    let load = normal_force_from_gear_torque(&pair, preset.operating.torque_nm);
    let settings = mesh_settings(preset, load);
    let points = read_table(table)?
        .into_iter()
        .map(|(s, pairs, fe)| {
            let sample = gear_width_sample(&pair, &settings, s, pairs)
                .map_err(|e| format!("{name}: {e}"))?;
            Ok(WidthPoint {
                sample,
                fe_um_per_n: fe,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Variant {
        name: name.into(),
        fitted,
        points,
    })
}

/// Every variant of `dir`, the source pair first, then by name.
fn variants(dir: &Path) -> Result<Vec<Variant>, String> {
    let builtin = Preset::builtin("default").map_err(|e| e.to_string())?;
    let mut out = vec![variant(
        "default",
        &builtin,
        &dir.join("default.csv"),
        true,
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
        if !fitted && !name.starts_with("holdout-") {
            continue;
        }
        let preset = Preset::load(&toml.to_string_lossy()).map_err(|e| e.to_string())?;
        out.push(variant(
            &name,
            &preset,
            &toml.with_extension("csv"),
            fitted,
        )?);
    }
    Ok(out)
}

/// The Rust source of `FITTED` for `law`, three significant digits.
fn rust_source(law: &WidthLaw) -> String {
    let mut s = String::from("pub const FITTED: WidthLaw = WidthLaw {\n");
    for (n, v) in WidthLaw::NAMES.iter().zip(law.to_array()) {
        let mut lit = gearscope::numfmt::sig(v, 3);
        if !lit.contains(['.', 'e']) {
            lit.push_str(".0");
        }
        s.push_str(&format!("    {n}: {lit},\n"));
    }
    s.push_str("};\n");
    s
}

fn range(points: &[WidthPoint], law: &WidthLaw) -> (f64, f64) {
    points
        .iter()
        .map(|p| p.error(law))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
            (lo.min(e), hi.max(e))
        })
}

pub fn run(args: &Fe3dArgs) -> Result<(), CliError> {
    let dir = args.input.as_deref().ok_or_else(|| {
        CliError::Input("--fit-width needs --input <directory of 3-D FE tables>".into())
    })?;
    let all =
        variants(dir).map_err(|e| CliError::Input(format!("--input {}: {e}", dir.display())))?;
    let points: Vec<WidthPoint> = all
        .iter()
        .filter(|v| v.fitted)
        .flat_map(|v| v.points.iter().copied())
        .collect();
    let fit = width_fit::fit(&points, &FITTED)
        .ok_or_else(|| CliError::Input("the width fit did not converge".into()))?;
    let mut out = Sink::new(args.common.out.output.as_deref());
    write!(out, "{}", rust_source(&fit.law))?;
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
        let (lo, hi) = range(&v.points, &fit.law);
        let (ulo, uhi) = range(&v.points, &FITTED);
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
