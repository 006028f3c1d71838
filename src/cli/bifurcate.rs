//! `gearscope bifurcate`: sweep one preset key, up, down or both, and record
//! the Poincaré x and the regime of each value.

use std::io::Write;
use std::time::Instant;

use clap::{Args, ValueEnum};
use gearscope::bifurcation::{Direction, Sweep, SweepSpec, sweep};
use gearscope::preset::Preset;
use serde::Serialize;

use super::output::{self, Csv, Render, field, opt_field};
use super::progress::{COUNT_TEMPLATE, terminal_bar, with_bar};
use super::{CliError, Common, figures, opt};

/// The key a sweep or a continuation varies, and its range (`bifurcate`
/// and `continue` share them).
#[derive(Debug, Args)]
pub struct ParamRange {
    /// The preset key to vary, e.g. `operating.speed_rpm` or `dimensionless.omega`.
    #[arg(long, value_name = "KEY")]
    pub param: String,
    /// First value.
    #[arg(long, allow_negative_numbers = true)]
    pub from: f64,
    /// Last value (a continued branch ends where it leaves [from, to]).
    #[arg(long, allow_negative_numbers = true)]
    pub to: f64,
}

#[derive(Debug, Args)]
pub struct BifurcateArgs {
    #[command(flatten)]
    pub range: ParamRange,
    /// Number of values, in [2, 100000].
    #[arg(long, default_value_t = 100, allow_negative_numbers = true)]
    pub steps: i64,
    /// Sweep direction.
    #[arg(long, value_enum, default_value_t = DirectionArg::Up)]
    pub direction: DirectionArg,
    /// One continuation per direction, on one thread (no parallel segments).
    #[arg(long)]
    pub sequential: bool,
    #[command(flatten)]
    pub common: Common,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DirectionArg {
    Up,
    Down,
    Both,
}

impl From<DirectionArg> for Direction {
    fn from(d: DirectionArg) -> Self {
        match d {
            DirectionArg::Up => Direction::Up,
            DirectionArg::Down => Direction::Down,
            DirectionArg::Both => Direction::Both,
        }
    }
}

#[derive(Serialize)]
struct Report<'a> {
    param: &'a str,
    points: &'a [gearscope::bifurcation::SweepPoint],
    steps: u64,
    rhs_evaluations: u64,
    seconds: f64,
}

pub fn run(args: &BifurcateArgs) -> Result<(), CliError> {
    let max = gearscope::bifurcation::MAX_STEPS as i64;
    if !(2..=max).contains(&args.steps) {
        return Err(CliError::input(format!(
            "--steps = {} is not allowed: expected an integer in [2, {max}]",
            args.steps
        )));
    }
    let steps = args.steps as usize;
    let preset = args.common.preset()?;
    let spec = SweepSpec {
        key: args.range.param.clone(),
        from: args.range.from,
        to: args.range.to,
        steps,
        direction: args.direction.into(),
        parallel: !args.sequential,
    };
    if !(args.range.from.is_finite() && args.range.to.is_finite()) {
        return Err(CliError::input("--from and --to must be finite numbers"));
    }
    super::progress::check_sweep_budget(
        &preset,
        &args.range.param,
        [args.range.from, args.range.to],
    )?;
    let start = Instant::now();
    let sw = run_sweep(&preset, &spec, &args.range.param)?;
    for note in &sw.notes {
        let _ = writeln!(std::io::stderr(), "gearscope: note: {note}");
    }
    let seconds = start.elapsed().as_secs_f64();
    let result = SweepResult {
        sweep: &sw,
        seconds,
    };
    args.common
        .out
        .emit(&result, || figures::bifurcation(&sw, &preset.name, None))
}

/// A finished sweep as the command prints it.
struct SweepResult<'a> {
    sweep: &'a Sweep,
    seconds: f64,
}

impl Render for SweepResult<'_> {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write_table(out, self.sweep, self.seconds)
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        write_csv(out, self.sweep)
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        let sw = self.sweep;
        output::json(
            out,
            &Report {
                param: &sw.param,
                points: &sw.points,
                steps: sw.steps,
                rhs_evaluations: sw.rhs_evaluations,
                seconds: self.seconds,
            },
        )
    }
}

fn write_table(out: &mut dyn Write, sw: &Sweep, seconds: f64) -> std::io::Result<()> {
    writeln!(
        out,
        "{:>14}  {:<4}  {:<15}  {:>6}  {:>10}  {:>6}  {:>8}  distinct x",
        sw.param.rsplit('.').next().unwrap_or(&sw.param),
        "dir",
        "regime",
        "period",
        "lambda1",
        "K",
        "impact"
    )?;
    for p in &sw.points {
        let r = &p.regime;
        writeln!(
            out,
            "{:>14}  {:<4}  {:<15}  {:>6}  {:>10}  {:>6}  {:>8}  {}",
            super::num(p.value, 6),
            p.direction.as_str(),
            r.kind.as_str(),
            r.evidence.period.map_or("—".to_string(), |v| v.to_string()),
            opt(r.evidence.lyapunov, 3),
            opt(r.evidence.zero_one_k, 2),
            r.evidence.impact.as_str(),
            distinct(&p.poincare_x)
        )?;
    }
    writeln!(
        out,
        "{} points, {} steps, {} rhs evaluations, {:.2} s",
        sw.points.len(),
        sw.steps,
        sw.rhs_evaluations,
        seconds
    )
}

/// Number of distinct Poincaré x values (relative tolerance 1e-5 of the spread).
fn distinct(xs: &[f64]) -> usize {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let spread = v.last().zip(v.first()).map_or(0.0, |(a, b)| a - b);
    let tol = 1e-5
        * spread
            .max(v.iter().fold(0.0f64, |m, x| m.max(x.abs())))
            .max(1e-12);
    let mut n = 0;
    let mut last = f64::NEG_INFINITY;
    for x in v {
        if x - last > tol {
            n += 1;
            last = x;
        }
    }
    n
}

/// The sweep, with a progress bar on a terminal.
fn run_sweep(preset: &Preset, spec: &SweepSpec, param: &str) -> Result<Sweep, CliError> {
    let total = (spec.steps
        * if spec.direction == Direction::Both {
            2
        } else {
            1
        }) as u64;
    let bar = terminal_bar(total, COUNT_TEMPLATE, format!("sweeping {param}"));
    let result = with_bar(bar, |control| sweep(preset, spec, control));
    result.map_err(|e| match e {
        gearscope::bifurcation::SweepError::Simulation { .. } => CliError::failure(e),
        other => CliError::input(other),
    })
}

/// One CSV row per Poincaré point.
fn write_csv(out: &mut Csv<'_>, sw: &Sweep) -> Result<(), CliError> {
    out.row([
        "value",
        "direction",
        "regime",
        "period",
        "lyapunov",
        "zero_one_k",
        "poincare_x",
    ])?;
    for p in &sw.points {
        let e = &p.regime.evidence;
        let (period, l, k) = (
            opt_field(e.period),
            opt_field(e.lyapunov),
            opt_field(e.zero_one_k),
        );
        for x in &p.poincare_x {
            out.row([
                field(p.value),
                p.direction.as_str().to_string(),
                p.regime.kind.as_str().to_string(),
                period.clone(),
                l.clone(),
                k.clone(),
                field(*x),
            ])?;
        }
    }
    Ok(())
}
