//! `gearscope reproduce`: the source's four parameter studies (docs/model.md §14),
//! their figures and the Markdown claims report; `--calibrate` scans the
//! attached inertia (as ω at 1000 rpm) and scores each candidate.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use gearscope::bifurcation::Sweep;
use gearscope::preset::Preset;
use gearscope::reproduce::{
    self, CalibrationRow, ReportInfo, Reproduction, Resolution, calibration_markdown,
    default_candidates, evaluate, report_markdown, score_candidate,
};
use gearscope::simulate::{Control, Simulation};

use super::progress::{COUNT_TEMPLATE, terminal_bar, with_bar};
use super::{CliError, figures, output::write_atomic};

/// Poincaré points per value kept in the bifurcation figures (the last ones).
const FIGURE_POINTS_PER_VALUE: usize = 128;
/// Highest frequency (mesh orders) drawn in the spectra of the named points.
const FIGURE_MAX_ORDER: f64 = 4.0;

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Directory for REPRODUCTION.md and figures/ (CALIBRATION.md with --calibrate).
    #[arg(long, value_name = "DIR", default_value = "reproduction")]
    pub output: PathBuf,
    /// Reduced resolution (the test's): faster, coarser diagrams.
    #[arg(long)]
    pub quick: bool,
    /// Scan the attached inertia (ω at 1000 rpm 0.30 … 2.00) and print the
    /// score of each candidate instead of writing the report.
    #[arg(long)]
    pub calibrate: bool,
    /// Base preset file or built-in name.
    #[arg(long, default_value = "default")]
    pub preset: String,
}

pub fn run(args: &ReproduceArgs) -> Result<(), CliError> {
    let base = Preset::load(&args.preset).map_err(CliError::input)?;
    if args.calibrate {
        calibrate(args, &base)
    } else {
        report(args, &base)
    }
}

fn command_line(args: &ReproduceArgs, calibrate: bool) -> String {
    let mut c = String::from("gearscope reproduce");
    if calibrate {
        c.push_str(" --calibrate");
    }
    if args.quick {
        c.push_str(" --quick");
    }
    if args.preset != "default" {
        c.push_str(&format!(" --preset {}", args.preset));
    }
    // Not the output folder: the report is the same wherever it is written
    // (and its wall time goes to stderr), so it regenerates byte for byte.
    c
}

fn report(args: &ReproduceArgs, base: &Preset) -> Result<(), CliError> {
    let res = if args.quick {
        Resolution::REDUCED
    } else {
        Resolution::FULL
    };
    let total = res.simulations() as u64;
    let pb = terminal_bar(
        total,
        COUNT_TEMPLATE,
        format!("reproducing ({} resolution)", res.name),
    );
    let result = with_bar(pb, |control| reproduce::run(base, &res, control));
    let r = result.map_err(CliError::failure)?;
    let claims = evaluate(&r);
    let dir = &args.output;
    write_figures(&r, dir)?;
    let info = ReportInfo {
        command: command_line(args, false),
        calibration_command: "gearscope reproduce --calibrate".into(),
        calibration_file: dir.join("CALIBRATION.md").is_file(),
    };
    let md = report_markdown(&r, &claims, &info);
    write_atomic(&dir.join("REPRODUCTION.md"), md.as_bytes())?;
    let matched = claims.iter().filter(|c| c.matches).count();
    let mut err = std::io::stderr().lock();
    writeln!(
        err,
        "{matched}/{} claims match; wrote {} ({:.1} s)",
        claims.len(),
        dir.join("REPRODUCTION.md").display(),
        r.seconds
    )?;
    for c in &claims {
        writeln!(
            err,
            "  {:<4} {:<5} {}",
            c.id,
            if c.matches { "match" } else { "no" },
            c.claim
        )?;
    }
    Ok(())
}

fn thinned(sw: &Sweep) -> Sweep {
    let mut s = sw.clone();
    for p in &mut s.points {
        let n = p.poincare_x.len();
        if n > FIGURE_POINTS_PER_VALUE {
            p.poincare_x.drain(..n - FIGURE_POINTS_PER_VALUE);
        }
    }
    s
}

fn trimmed(sim: &Simulation) -> Simulation {
    let mut s = sim.clone();
    let keep = s
        .spectrum
        .frequency
        .iter()
        .take_while(|f| **f <= FIGURE_MAX_ORDER)
        .count();
    s.spectrum.frequency.truncate(keep);
    s.spectrum.amplitude.truncate(keep);
    s
}

fn write_figures(r: &Reproduction, dir: &Path) -> Result<(), CliError> {
    for st in &r.studies {
        let svg = figures::bifurcation(&thinned(&st.sweep), st.study.title, None);
        write_atomic(&dir.join(st.study.figure_file()), svg.as_bytes())?;
    }
    for pr in &r.points {
        let svg = figures::simulation(&trimmed(&pr.simulation), pr.point.preset);
        write_atomic(&dir.join(pr.point.figure_file()), svg.as_bytes())?;
    }
    Ok(())
}

fn calibrate(args: &ReproduceArgs, base: &Preset) -> Result<(), CliError> {
    let res = Resolution::REDUCED;
    let candidates = default_candidates();
    let pb = terminal_bar(
        candidates.len() as u64,
        COUNT_TEMPLATE,
        "calibrating the inertia".into(),
    );
    let mut rows: Vec<CalibrationRow> = Vec::new();
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "omega_1000  driver_kg_m2  driven_kg_m2  score  matched"
    )?;
    for (i, &w) in candidates.iter().enumerate() {
        let row = score_candidate(base, w, &res, &Control::default()).map_err(CliError::failure)?;
        let line = format!(
            "{:>10.2}  {:>12.4e}  {:>12.4e}  {:>2}/{:<2}  {}",
            row.omega_1000,
            row.driver_kg_m2,
            row.driven_kg_m2,
            row.score,
            row.total,
            row.matched.join(",")
        );
        match &pb {
            Some(b) => {
                b.suspend(|| writeln!(out, "{line}"))?;
                b.set_position(i as u64 + 1);
            }
            None => writeln!(out, "{line}")?,
        }
        rows.push(row);
    }
    if let Some(b) = &pb {
        b.finish_and_clear();
    }
    let md = calibration_markdown(&rows, &res, &command_line(args, true));
    write_atomic(&args.output.join("CALIBRATION.md"), md.as_bytes())?;
    if let Some(best) = reproduce::best(&rows) {
        writeln!(
            out,
            "chosen: omega_1000 = {:.2} (driver {:.4e}, driven {:.4e} kg·m²), {}/{} claims; wrote {}",
            best.omega_1000,
            best.driver_kg_m2,
            best.driven_kg_m2,
            best.score,
            best.total,
            args.output.join("CALIBRATION.md").display()
        )?;
    }
    Ok(())
}
