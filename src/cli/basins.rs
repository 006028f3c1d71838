//! `gearscope basins`: basins of attraction on the phase plane at mesh
//! phase 0, the attractors with their basin fractions, and (with
//! `--param`) the attractors and fractions continued along a parameter
//! (docs/model.md §10, "Basins of attraction").

use std::io::Write;
use std::time::Instant;

use clap::Args;
use gearscope::basins::{
    AttractorKind, BasinContinuation, BasinControl, BasinResult, BasinSpec, basins, basins_along,
};
use gearscope::orbit::PresetFamily;
use gearscope::plot::{Color, Figure, PALETTE, Panel, Series, Style};
use serde::Serialize;

use super::map_progress::Progress;
use super::output::{self, Csv, Render, field};
use super::{CliError, Common};

#[derive(Debug, Args)]
pub struct BasinsArgs {
    /// Initial x (dimensionless) as FROM:TO:N.
    #[arg(long, value_name = "FROM:TO:N", allow_hyphen_values = true)]
    pub x0: String,
    /// Initial v (dimensionless) as FROM:TO:M.
    #[arg(long, value_name = "FROM:TO:M", allow_hyphen_values = true)]
    pub v0: String,
    /// Budget of mesh periods per initial condition.
    #[arg(long, default_value_t = 600)]
    pub max_periods: usize,
    /// Longest period recognised as periodic.
    #[arg(long, default_value_t = 16)]
    pub max_period: usize,
    /// Continue attractors and fractions along this key (with --values).
    #[arg(long, value_name = "KEY", requires = "values")]
    pub param: Option<String>,
    /// Values of --param as FROM:TO:K.
    #[arg(
        long,
        value_name = "FROM:TO:K",
        requires = "param",
        allow_hyphen_values = true
    )]
    pub values: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

/// Parse `FROM:TO:N` for `flag`.
fn parse_axis(flag: &str, s: &str) -> Result<(f64, f64, usize), CliError> {
    let bad = || {
        CliError::Input(format!(
            "{flag} {s}: expected FROM:TO:N with two numbers and a count, e.g. -1:1:50"
        ))
    };
    let parts: Vec<&str> = s.split(':').map(str::trim).collect();
    let [a, b, n] = parts[..] else {
        return Err(bad());
    };
    Ok((
        a.parse().map_err(|_| bad())?,
        b.parse().map_err(|_| bad())?,
        n.parse().map_err(|_| bad())?,
    ))
}

pub fn run(args: &BasinsArgs) -> Result<(), CliError> {
    let preset = args.common.preset()?;
    let mut spec = BasinSpec::new(parse_axis("--x0", &args.x0)?, parse_axis("--v0", &args.v0)?);
    spec.max_periods = args.max_periods;
    spec.max_period = args.max_period;
    gearscope::basins::validate(&spec).map_err(CliError::input)?;
    spec.max_steps = preset.solver.max_steps.max(0) as u64;
    let start = Instant::now();
    let (Some(key), Some(values)) = (&args.param, &args.values) else {
        let params = args.common.model(&preset).map_err(CliError::input)?.params;
        let r = with_progress(spec.count(), |c| basins(&params, &spec, c))?;
        let shown = Shown::One(&r, start.elapsed().as_secs_f64());
        return args
            .common
            .out
            .emit(&shown, || basin_figure(&r, &preset.name));
    };
    let family = PresetFamily::new(&preset, key).map_err(CliError::input)?;
    let (a, b, k) = parse_axis("--values", values)?;
    if !((1..=200).contains(&k) && a.is_finite() && b.is_finite()) {
        return Err(CliError::Input(format!(
            "--values {values}: expected FROM:TO:K with finite values and K in [1, 200]"
        )));
    }
    let values = BasinSpec::values((a, b, k));
    for v in &values {
        family
            .check_range(*v)
            .map_err(|e| CliError::Input(format!("--values: {e}")))?;
    }
    let total = spec.count() * values.len();
    let r = with_progress(total, |c| basins_along(&family, &values, &spec, c))?;
    let shown = Shown::Along(&r, start.elapsed().as_secs_f64());
    args.common
        .out
        .emit(&shown, || along_figure(&r, &preset.name))
}

/// Run `f` with a progress report in initial conditions on stderr.
fn with_progress<T>(
    total: usize,
    f: impl FnOnce(&BasinControl) -> Result<T, gearscope::basins::BasinError>,
) -> Result<T, CliError> {
    let progress = Progress::start(total as u64, "initial conditions");
    let tick = |_| progress.inc();
    let control = BasinControl {
        cancel: None,
        progress: Some(&tick),
    };
    let out = f(&control);
    progress.finish();
    out.map_err(|e| match e {
        gearscope::basins::BasinError::Cancelled => CliError::failure(e),
        e => CliError::input(e),
    })
}

enum Shown<'a> {
    One(&'a BasinResult, f64),
    Along(&'a BasinContinuation, f64),
}

#[derive(Serialize)]
struct Report<'a, T: Serialize> {
    #[serde(flatten)]
    result: &'a T,
    seconds: f64,
}

fn kind(k: AttractorKind) -> &'static str {
    match k {
        AttractorKind::Periodic => "periodic",
        AttractorKind::Aperiodic => "aperiodic",
    }
}

fn share(f: f64, u: f64) -> String {
    format!("{} ± {}", super::num(f, 4), super::num(u, 2))
}

impl Render for Shown<'_> {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        match *self {
            Shown::One(r, s) => write_one(out, r, s),
            Shown::Along(r, s) => write_along(out, r, s),
        }
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        match *self {
            Shown::One(r, _) => {
                out.row(["x0", "v0", "attractor"])?;
                for (j, row) in r.labels.iter().enumerate() {
                    for (i, l) in row.iter().enumerate() {
                        out.row([field(r.x0[i]), field(r.v0[j]), l.to_string()])?;
                    }
                }
            }
            Shown::Along(r, _) => {
                out.row(["value", "id", "kind", "period", "fraction", "uncertainty"])?;
                for st in &r.steps {
                    for a in &st.attractors {
                        out.row([
                            field(st.value),
                            a.id.to_string(),
                            kind(a.kind).to_string(),
                            a.period.map_or(String::new(), |p| p.to_string()),
                            field(a.fraction),
                            field(a.uncertainty),
                        ])?;
                    }
                }
            }
        }
        Ok(())
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        match *self {
            Shown::One(result, seconds) => output::json(out, &Report { result, seconds }),
            Shown::Along(result, seconds) => output::json(out, &Report { result, seconds }),
        }
    }
}

fn write_one(out: &mut dyn Write, r: &BasinResult, seconds: f64) -> std::io::Result<()> {
    let n = r.spec.count();
    writeln!(
        out,
        "{n} initial conditions, {} attractors",
        r.attractors.len()
    )?;
    for a in &r.attractors {
        let y = a.points[a.points.len() - 1];
        let what = match a.period {
            Some(p) => format!("periodic, period {p}"),
            None => format!("aperiodic ({} points recorded)", a.points.len()),
        };
        let mu = a.multipliers.map_or(String::new(), |m| {
            format!(
                ", |mu| = {}, {}",
                super::num(m[0][0].hypot(m[0][1]), 5),
                super::num(m[1][0].hypot(m[1][1]), 5)
            )
        });
        writeln!(
            out,
            "attractor {}: {what}, at x = {}, v = {}{mu}: basin fraction {} ({} cells)",
            a.id,
            super::num(y[0], 8),
            super::num(y[1], 8),
            share(a.fraction, a.uncertainty),
            a.count
        )?;
    }
    for (what, s) in [("unsettled", r.unsettled), ("diverged", r.diverged)] {
        if s.count > 0 {
            writeln!(
                out,
                "{what}: {} ({} cells)",
                share(s.fraction, s.uncertainty),
                s.count
            )?;
        }
    }
    writeln!(out, "{} solver steps, {seconds:.2} s", r.solver_steps)
}

fn write_along(out: &mut dyn Write, r: &BasinContinuation, seconds: f64) -> std::io::Result<()> {
    let key = r.key.rsplit('.').next().unwrap_or(&r.key);
    for st in &r.steps {
        let mut parts: Vec<String> = st
            .attractors
            .iter()
            .map(|a| {
                let p = a
                    .period
                    .map_or("aperiodic".into(), |p| format!("period {p}"));
                format!("#{} ({p}) {}", a.id, share(a.fraction, a.uncertainty))
            })
            .collect();
        if st.unsettled.count > 0 {
            let u = st.unsettled;
            parts.push(format!("unsettled {}", share(u.fraction, u.uncertainty)));
        }
        writeln!(
            out,
            "{key} = {}: {}",
            super::num(st.value, 8),
            parts.join(", ")
        )?;
    }
    writeln!(
        out,
        "{} attractors along {}, {} solver steps, {seconds:.2} s",
        r.ids, r.key, r.solver_steps
    )
}

/// The colour of attractor `id` (unsettled grey, diverged black).
fn color(id: i32) -> Color {
    match id {
        -1 => Color(0xbb, 0xbb, 0xbb),
        -2 => Color(0, 0, 0),
        i => PALETTE[i as usize % PALETTE.len()],
    }
}

/// The basins as one dot per initial condition, coloured by attractor,
/// with the attractors' section points in black.
pub fn basin_figure(r: &BasinResult, name: &str) -> String {
    let mut panel = Panel::new(format!("Basins of attraction ({name})"), "x0", "v0");
    let radius = (380.0 / r.x0.len().max(r.v0.len()) as f64).clamp(0.5, 6.0);
    let mut ids: Vec<i32> = r.attractors.iter().map(|a| a.id as i32).collect();
    ids.extend([-1, -2]);
    for id in ids {
        let pts: Vec<(f64, f64)> = r
            .labels
            .iter()
            .enumerate()
            .flat_map(|(j, row)| {
                row.iter()
                    .enumerate()
                    .filter(move |(_, l)| **l == id)
                    .map(move |(i, _)| (r.x0[i], r.v0[j]))
            })
            .collect();
        if pts.is_empty() {
            continue;
        }
        let label = match id {
            -1 => "unsettled".to_string(),
            -2 => "diverged".to_string(),
            i => format!("attractor {i}"),
        };
        panel.series.push(
            Series::scatter(label, pts)
                .with_color(color(id))
                .with_style(Style::Scatter { radius }),
        );
    }
    let marks: Vec<(f64, f64)> = r
        .attractors
        .iter()
        .flat_map(|a| a.points.iter().map(|p| (p[0], p[1])))
        .collect();
    panel.series.push(
        Series::scatter("attractor points", marks)
            .with_color(Color(0, 0, 0))
            .with_style(Style::Scatter { radius: 3.0 }),
    );
    Figure {
        title: format!("{name}: basins of attraction at mesh phase 0"),
        columns: 1,
        panels: vec![panel],
        panel_width: 640.0,
        panel_height: 560.0,
    }
    .to_svg()
}

/// Basin fractions against the parameter, one line per attractor id.
pub fn along_figure(r: &BasinContinuation, name: &str) -> String {
    let mut panel = Panel::new(
        format!("Basin fractions along {} ({name})", r.key),
        r.key.as_str(),
        "basin fraction",
    );
    panel.y_range = Some((0.0, 1.0));
    for id in 0..r.ids {
        let pts: Vec<(f64, f64)> = r
            .steps
            .iter()
            .filter_map(|s| {
                let a = s.attractors.iter().find(|a| a.id == id)?;
                Some((s.value, a.fraction))
            })
            .collect();
        panel
            .series
            .push(Series::line(format!("attractor {id}"), pts).with_color(color(id as i32)));
    }
    Figure {
        title: format!("{name}: attractors and basin fractions along {}", r.key),
        columns: 1,
        panels: vec![panel],
        panel_width: 760.0,
        panel_height: 480.0,
    }
    .to_svg()
}
