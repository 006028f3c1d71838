//! `gearscope curves`: curves of folds, period doublings and grazings of
//! periodic orbits in two preset keys, with their codimension-two points
//! (docs/model.md §10, "Curves in two parameters").

use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use clap::Args;
use gearscope::orbit::SpecialKind;
use gearscope::orbit::curves::{
    CurveControl, CurveError, CurveSet, CurveSpec, Progress, curves, estimate, validate,
};
use gearscope::plot::{Figure, PALETTE, Panel, Series, Style};
use serde::Serialize;

use super::output::{self, Csv, Render, field};
use super::{CliError, Common};

#[derive(Debug, Args)]
pub struct CurvesArgs {
    /// The key along x, e.g. `operating.error_amplitude` or `dimensionless.omega`.
    #[arg(long, value_name = "KEY")]
    pub x: String,
    /// x range as FROM:TO.
    #[arg(long, value_name = "FROM:TO", allow_hyphen_values = true)]
    pub x_range: String,
    /// The key along y.
    #[arg(long, value_name = "KEY")]
    pub y: String,
    /// y range as FROM:TO.
    #[arg(long, value_name = "FROM:TO", allow_hyphen_values = true)]
    pub y_range: String,
    /// Kinds of curves, comma separated: lp, pd, ns, grazing.
    #[arg(long, default_value = "lp,pd,grazing")]
    pub kinds: String,
    /// Number of seed lines (one-parameter continuations along x).
    #[arg(long, default_value_t = 3)]
    pub seeds: usize,
    /// Longest period of the orbits whose curves are followed.
    #[arg(long, default_value_t = 8)]
    pub max_period: usize,
    /// Most points per curve.
    #[arg(long, default_value_t = 400)]
    pub max_points: usize,
    #[command(flatten)]
    pub common: Common,
}

/// Parse `FROM:TO` for `flag`.
pub fn parse_pair(flag: &str, s: &str) -> Result<[f64; 2], CliError> {
    let bad = || {
        CliError::Input(format!(
            "{flag} {s}: expected FROM:TO with two numbers, e.g. 0.6:1.0"
        ))
    };
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let a: f64 = a.trim().parse().map_err(|_| bad())?;
    let b: f64 = b.trim().parse().map_err(|_| bad())?;
    Ok([a, b])
}

/// Parse `--kinds`.
pub fn parse_kinds(s: &str) -> Result<Vec<SpecialKind>, CliError> {
    let mut out = Vec::new();
    for w in s.split(',').map(str::trim).filter(|w| !w.is_empty()) {
        let k = match w.to_ascii_lowercase().as_str() {
            "lp" | "fold" => SpecialKind::Fold,
            "pd" | "flip" => SpecialKind::PeriodDoubling,
            "ns" => SpecialKind::NeimarkSacker,
            "gr" | "grazing" => SpecialKind::Grazing,
            _ => {
                return Err(CliError::Input(format!(
                    "--kinds {s}: {w} is not a kind: expected some of lp, pd, ns, grazing"
                )));
            }
        };
        if !out.contains(&k) {
            out.push(k);
        }
    }
    Ok(out)
}

/// The spec of `args`.
fn spec(args: &CurvesArgs) -> Result<CurveSpec, CliError> {
    let mut s = CurveSpec::new(
        &args.x,
        parse_pair("--x-range", &args.x_range)?,
        &args.y,
        parse_pair("--y-range", &args.y_range)?,
    );
    s.kinds = parse_kinds(&args.kinds)?;
    s.seeds = args.seeds;
    s.max_period = args.max_period;
    s.max_points = args.max_points;
    Ok(s)
}

fn input(e: CurveError) -> CliError {
    match e {
        CurveError::Cancelled => CliError::failure(e),
        e => CliError::input(e),
    }
}

/// Refuse work estimated above the preset's budget, naming what to change.
pub fn check_budget(preset: &gearscope::preset::Preset, spec: &CurveSpec) -> Result<(), CliError> {
    let plane = validate(preset, spec).map_err(input)?;
    let steps = estimate(&plane, spec).map_err(input)?;
    let budget = preset.solver.max_steps;
    if steps > budget as f64 {
        return Err(CliError::Input(format!(
            "these curves would take about {} solver steps, above the work budget of {budget} steps (solver.max_steps): lower --seeds ({}) or --max-period ({}) or --max-points ({}), or raise solver.max_steps to {}",
            gearscope::numfmt::sig(steps, 2),
            spec.seeds,
            spec.max_period,
            spec.max_points,
            gearscope::numfmt::sig(steps * 1.2, 2)
        )));
    }
    Ok(())
}

pub fn run(args: &CurvesArgs) -> Result<(), CliError> {
    let preset = args.common.preset()?;
    let spec = spec(args)?;
    check_budget(&preset, &spec)?;
    let start = Instant::now();
    let result =
        with_progress("curves", |control| curves(&preset, &spec, control)).map_err(input)?;
    let seconds = start.elapsed().as_secs_f64();
    let shown = CurvesResult {
        result: &result,
        seconds,
    };
    args.common
        .out
        .emit(&shown, || figure(&result, &preset.name))
}

/// Run `f` with a control that prints a progress line every few seconds on
/// stderr (lines, curves, points so far).
pub fn with_progress<T>(what: &str, f: impl FnOnce(&CurveControl) -> T) -> T {
    let (lines, curves_done, points) = (
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        AtomicUsize::new(0),
    );
    let report = |p: Progress| {
        lines.store(p.lines, Ordering::Relaxed);
        curves_done.store(p.curves, Ordering::Relaxed);
        points.store(p.points, Ordering::Relaxed);
    };
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        scope.spawn(|| {
            let start = Instant::now();
            let mut last = start;
            while !done.load(Ordering::Relaxed) {
                std::thread::sleep(std::time::Duration::from_millis(100));
                if last.elapsed() >= super::map_progress::PLAIN_EVERY {
                    last = Instant::now();
                    eprintln!(
                        "gearscope {what}: {} seed lines, {} curves, {} curve points, {:.0} s",
                        lines.load(Ordering::Relaxed),
                        curves_done.load(Ordering::Relaxed),
                        points.load(Ordering::Relaxed),
                        start.elapsed().as_secs_f64()
                    );
                }
            }
        });
        let control = CurveControl {
            cancel: None,
            progress: Some(&report),
        };
        let out = f(&control);
        done.store(true, Ordering::Relaxed);
        out
    })
}

#[derive(Serialize)]
struct Report<'a> {
    #[serde(flatten)]
    result: &'a CurveSet,
    seconds: f64,
}

struct CurvesResult<'a> {
    result: &'a CurveSet,
    seconds: f64,
}

impl Render for CurvesResult<'_> {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write_table(out, self.result, self.seconds)
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        out.row([
            "curve", "kind", "period", "x", "y", "mu1_re", "mu1_im", "mu2_re", "mu2_im",
        ])?;
        for (i, c) in self.result.curves.iter().enumerate() {
            for p in &c.points {
                let m = p.multipliers;
                out.row([
                    i.to_string(),
                    c.kind.label().to_string(),
                    c.period.to_string(),
                    field(p.x),
                    field(p.y),
                    field(m[0][0]),
                    field(m[0][1]),
                    field(m[1][0]),
                    field(m[1][1]),
                ])?;
            }
        }
        Ok(())
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        output::json(
            out,
            &Report {
                result: self.result,
                seconds: self.seconds,
            },
        )
    }
}

fn write_table(out: &mut dyn Write, c: &CurveSet, seconds: f64) -> std::io::Result<()> {
    write_curves(out, c, Some(seconds))
}

/// The curves as `map --curves` lists them after its map (no wall time).
pub fn write_curve_lines(out: &mut dyn Write, c: &CurveSet) -> std::io::Result<()> {
    write_curves(out, c, None)
}

/// Each curve with its ends, the codimension-two points, the notes and a
/// summary (with the wall time when given).
fn write_curves(out: &mut dyn Write, c: &CurveSet, seconds: Option<f64>) -> std::io::Result<()> {
    let (xk, yk) = (&c.spec.x, &c.spec.y);
    for (i, cv) in c.curves.iter().enumerate() {
        let n = cv.points.len();
        writeln!(
            out,
            "curve {i}: {} of period {}, {n} points, seed ({}, {})",
            cv.kind.label(),
            cv.period,
            super::num(cv.seed[0], 8),
            super::num(cv.seed[1], 8)
        )?;
        if let (Some(a), Some(b)) = (cv.points.first(), cv.points.last()) {
            writeln!(
                out,
                "  from {xk} = {}, {yk} = {} ({})",
                super::num(a.x, 8),
                super::num(a.y, 8),
                cv.ends[0]
            )?;
            writeln!(
                out,
                "  to   {xk} = {}, {yk} = {} ({})",
                super::num(b.x, 8),
                super::num(b.y, 8),
                cv.ends[1]
            )?;
        }
    }
    if c.curves.is_empty() {
        writeln!(out, "no curves")?;
    }
    for q in &c.codim2 {
        writeln!(
            out,
            "{} ({}) of period {} on curve {} at {xk} = {}, {yk} = {}",
            q.kind.label(),
            serde_json::to_value(q.kind)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default(),
            q.period,
            q.curve,
            super::num(q.x, 10),
            super::num(q.y, 10)
        )?;
    }
    for n in &c.notes {
        writeln!(out, "note: {n}")?;
    }
    let time = seconds.map_or(String::new(), |t| format!(", {t:.2} s"));
    writeln!(
        out,
        "{} curves, {} codimension-two points, {} seeds ({} on curves already found), {} solver steps{time}",
        c.curves.len(),
        c.codim2.len(),
        c.seeds[0],
        c.seeds[1],
        c.solver_steps
    )
}

/// The curves in the (x, y) plane: one colour per kind, codimension-two
/// points marked and labelled.
pub fn figure(c: &CurveSet, name: &str) -> String {
    let mut panel = Panel::new(
        format!("Bifurcation curves of periodic orbits ({name})"),
        c.spec.x.as_str(),
        c.spec.y.as_str(),
    );
    panel.x_range = Some((c.spec.x_range[0], c.spec.x_range[1]));
    panel.y_range = Some((c.spec.y_range[0], c.spec.y_range[1]));
    for cv in &c.curves {
        let color = match cv.kind {
            SpecialKind::Fold => PALETTE[0],
            SpecialKind::PeriodDoubling => PALETTE[1],
            _ => PALETTE[2],
        };
        let pts = cv.points.iter().map(|p| (p.x, p.y)).collect();
        let label = format!("{} period {}", cv.kind.label(), cv.period);
        panel
            .series
            .push(Series::line(label, pts).with_color(color));
    }
    if !c.codim2.is_empty() {
        let pts = c.codim2.iter().map(|q| (q.x, q.y)).collect();
        panel.series.push(
            Series::scatter("codimension two", pts)
                .with_color(PALETTE[7])
                .with_style(Style::Scatter { radius: 4.0 }),
        );
    }
    Figure {
        title: format!("{name}: curves in {} × {}", c.spec.x, c.spec.y),
        columns: 1,
        panels: vec![panel],
        panel_width: 760.0,
        panel_height: 560.0,
    }
    .to_svg()
}
