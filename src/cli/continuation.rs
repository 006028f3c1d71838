//! `gearscope continue`: pseudo-arclength continuation of a periodic orbit in
//! one preset key, with its folds, period doublings, Neimark–Sacker and
//! grazing points (docs/model.md §10).

use std::io::Write;
use std::time::Instant;

use clap::Args;
use gearscope::orbit::{
    Cascade, Continuation, ContinuationError, ContinuationSettings, PresetFamily, cascade,
    continuation,
};
use serde::Serialize;

use super::bifurcate::ParamRange;
use super::output::{self, Csv, Render, field};
use super::{CliError, Common, continuation_figure};

#[derive(Debug, Args)]
pub struct ContinueArgs {
    // The key, the start value and the value to continue toward.
    #[command(flatten)]
    pub range: ParamRange,
    /// Period of the starting orbit, mesh periods, in [1, 128].
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub period: i64,
    /// Starting guess `x,v` (default: a transient from the static equilibrium).
    #[arg(long, value_name = "X,V", allow_negative_numbers = true)]
    pub start: Option<String>,
    /// Largest step in scaled arclength (the parameter scaled by |to − from|).
    #[arg(long, default_value_t = 0.02)]
    pub ds_max: f64,
    /// Most points per branch.
    #[arg(long, default_value_t = 3000)]
    pub max_points: usize,
    /// Do not switch onto the doubled branch at period doublings.
    #[arg(long)]
    pub no_switch: bool,
    #[command(flatten)]
    pub common: Common,
}

#[derive(Serialize)]
struct Report<'a> {
    #[serde(flatten)]
    result: &'a Continuation,
    /// The period-doubling cascade, when it has at least one interval ratio.
    #[serde(skip_serializing_if = "Option::is_none")]
    cascade: Option<Cascade>,
    seconds: f64,
}

/// The cascade of `c` when it has three PDs or more (an interval ratio).
fn cascade_of(c: &Continuation) -> Option<Cascade> {
    Some(cascade(c)).filter(|k| !k.ratios.is_empty())
}

fn parse_start(s: &str) -> Result<[f64; 2], CliError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || {
        CliError::input(format!(
            "--start = {s} is not allowed: expected two finite numbers x,v (e.g. --start 1.1,0)"
        ))
    };
    if parts.len() != 2 {
        return Err(bad());
    }
    let x: f64 = parts[0].parse().map_err(|_| bad())?;
    let v: f64 = parts[1].parse().map_err(|_| bad())?;
    if !(x.is_finite() && v.is_finite()) {
        return Err(bad());
    }
    Ok([x, v])
}

fn settings(args: &ContinueArgs) -> Result<ContinuationSettings, CliError> {
    if !(args.range.from.is_finite() && args.range.to.is_finite())
        || args.range.from == args.range.to
    {
        return Err(CliError::input(
            "--from and --to must be finite numbers and differ",
        ));
    }
    let max = gearscope::orbit::MAX_PERIOD as i64;
    if !(1..=max).contains(&args.period) {
        return Err(CliError::input(format!(
            "--period = {} is not allowed: expected an integer in [1, {max}]",
            args.period
        )));
    }
    let d = ContinuationSettings::default();
    if !(args.ds_max > d.ds_min && args.ds_max <= 0.5) {
        return Err(CliError::input(format!(
            "--ds-max = {} is not allowed: expected a number in ({}, 0.5]",
            gearscope::numfmt::msg_num(args.ds_max),
            gearscope::numfmt::msg_num(d.ds_min)
        )));
    }
    if args.max_points < 2 {
        return Err(CliError::input(format!(
            "--max-points = {} is not allowed: expected an integer >= 2",
            args.max_points
        )));
    }
    Ok(ContinuationSettings {
        from: args.range.from,
        to: args.range.to,
        period: args.period as usize,
        start: args.start.as_deref().map(parse_start).transpose()?,
        ds: d.ds.min(args.ds_max),
        ds_max: args.ds_max,
        max_points: args.max_points,
        switch_branches: !args.no_switch,
        ..d
    })
}

pub fn run(args: &ContinueArgs) -> Result<(), CliError> {
    let preset = args.common.preset()?;
    let s = settings(args)?;
    let family = PresetFamily::new(&preset, &args.range.param).map_err(CliError::input)?;
    // Both ends must be values the schema accepts.
    for (flag, v) in [("--from", s.from), ("--to", s.to)] {
        family
            .check_range(v)
            .map_err(|e| CliError::Input(format!("{flag}: {e}")))?;
    }
    // Each point is a few simulations' worth of shooting: both ends within
    // the simulation work budget, as for a bifurcation sweep.
    super::progress::check_sweep_budget(&args.common, &preset, &args.range.param, [s.from, s.to])?;
    let start = Instant::now();
    // A long continuation (at ζ = 0 the start alone takes tens of seconds)
    // shows a spinner with the elapsed time on a terminal.
    let what = format!("continuing the orbit in {}", args.range.param);
    let run = || continuation(&family, &s, None);
    let result = match super::progress::with_spinner(&what, run) {
        Ok(c) => c,
        Err(ContinuationError::Cancelled(c)) => *c,
        Err(e @ ContinuationError::Setting { .. }) => return Err(CliError::input(e)),
        Err(e @ ContinuationError::Family(_)) => return Err(CliError::input(e)),
        Err(e) => return Err(CliError::failure(e)),
    };
    let seconds = start.elapsed().as_secs_f64();
    if let Some(note) = &result.note {
        eprintln!("gearscope continue: note: {note}");
    }
    let shown = ContinueResult {
        result: &result,
        seconds,
    };
    args.common.out.emit(&shown, || {
        continuation_figure::figure(&result, &preset.name)
    })
}

/// A finished continuation as the command prints it.
struct ContinueResult<'a> {
    result: &'a Continuation,
    seconds: f64,
}

impl Render for ContinueResult<'_> {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write_table(out, self.result, self.seconds)
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        write_csv(out, self.result)
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        output::json(
            out,
            &Report {
                result: self.result,
                cascade: cascade_of(self.result),
                seconds: self.seconds,
            },
        )
    }
}

fn mods(m: &[[f64; 2]; 2]) -> [f64; 2] {
    [m[0][0].hypot(m[0][1]), m[1][0].hypot(m[1][1])]
}

/// The table's stability word: "neutral" when a multiplier's modulus reads
/// 1 as printed (the point sits at a bifurcation: LP, PD or NS), else
/// "yes" / "no" from the exact moduli.
fn stability(stable: bool, moduli: [f64; 2]) -> &'static str {
    let one = |m: f64| super::num(m, 5).parse::<f64>() == Ok(1.0);
    match (moduli.into_iter().any(one), stable) {
        (true, _) => "neutral",
        (false, true) => "yes",
        (false, false) => "no",
    }
}

fn write_csv(out: &mut Csv<'_>, c: &Continuation) -> Result<(), CliError> {
    out.row([
        "branch", "period", "value", "x", "v", "mu1_re", "mu1_im", "mu2_re", "mu2_im", "stable",
        "impact", "label",
    ])?;
    for b in &c.branches {
        for p in &b.points {
            let m = p.multipliers;
            out.row([
                b.index.to_string(),
                b.period.to_string(),
                field(p.value),
                field(p.y[0]),
                field(p.y[1]),
                field(m[0][0]),
                field(m[0][1]),
                field(m[1][0]),
                field(m[1][1]),
                p.stable.to_string(),
                p.impact.as_str().to_string(),
                p.label.map_or("", |l| l.label()).to_string(),
            ])?;
        }
    }
    Ok(())
}

fn write_table(out: &mut dyn Write, c: &Continuation, seconds: f64) -> std::io::Result<()> {
    let key = c.key.rsplit('.').next().unwrap_or(&c.key);
    for b in &c.branches {
        let parent = b
            .parent
            .map_or(String::new(), |p| format!(" (from branch {p})"));
        writeln!(
            out,
            "branch {}: period {}{parent}, {} points",
            b.index,
            b.period,
            b.points.len()
        )?;
        writeln!(
            out,
            "{:>14}  {:>12}  {:>12}  {:>10}  {:>10}  {:<8}  {:<12}  label",
            key, "x", "v", "|mu1|", "|mu2|", "stable", "impact"
        )?;
        for p in &b.points {
            let m = mods(&p.multipliers);
            writeln!(
                out,
                "{:>14}  {:>12}  {:>12}  {:>10}  {:>10}  {:<8}  {:<12}  {}",
                super::num(p.value, 8),
                super::num(p.y[0], 7),
                super::num(p.y[1], 7),
                super::num(m[0], 5),
                super::num(m[1], 5),
                stability(p.stable, m),
                p.impact.as_str(),
                p.label.map_or("", |l| l.label())
            )?;
        }
        writeln!(out, "  end: {}", b.end)?;
    }
    if let Some(note) = &c.note {
        writeln!(out, "note: {note}")?;
    }
    if c.special.is_empty() {
        writeln!(out, "no special points")?;
    } else {
        writeln!(out, "special points:")?;
    }
    for s in &c.special {
        let m = mods(&s.multipliers);
        writeln!(
            out,
            "  {} on branch {} (period {}) at {} = {} (x = {}, |mu| = {}, {})",
            s.kind.label(),
            s.branch,
            s.period,
            key,
            super::num(s.value, 10),
            super::num(s.y[0], 7),
            super::num(m[0], 5),
            super::num(m[1], 5)
        )?;
    }
    if let Some(k) = cascade_of(c) {
        write_cascade(out, &k, key)?;
    }
    let plural =
        |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    writeln!(
        out,
        "{}, {}, {} solver steps, {seconds:.2} s",
        plural(c.branches.len(), "branch", "branches"),
        plural(c.special.len(), "special point", "special points"),
        c.solver_steps
    )
}

/// The cascade's PDs with the intervals between them and their ratios.
fn write_cascade(out: &mut dyn Write, k: &Cascade, key: &str) -> std::io::Result<()> {
    writeln!(
        out,
        "period-doubling cascade (interval ratios tend to Feigenbaum's 4.669):"
    )?;
    for (i, s) in k.steps.iter().enumerate() {
        let interval = i
            .checked_sub(1)
            .and_then(|j| k.intervals.get(j))
            .map_or(String::new(), |d| {
                format!(", interval {}", super::num(*d, 6))
            });
        let ratio = i
            .checked_sub(2)
            .and_then(|j| k.ratios.get(j))
            .map_or(String::new(), |r| format!(", ratio {}", super::num(*r, 5)));
        writeln!(
            out,
            "  {} -> {} at {key} = {}{interval}{ratio}",
            s.period,
            2 * s.period,
            super::num(s.value, 10)
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::stability;

    #[test]
    fn a_multiplier_on_the_unit_circle_as_printed_is_neutral_not_stable() {
        // The LP of the jump-hysteresis continuation: |μ1| = 1.00000 printed.
        assert_eq!(stability(true, [0.999_999_7, 0.468_41]), "neutral");
        assert_eq!(stability(false, [1.000_004, 0.411_72]), "neutral");
        assert_eq!(stability(true, [0.849_52, 0.551_35]), "yes");
        assert_eq!(stability(false, [1.4228, 0.328_79]), "no");
        // Just off the circle at the printed precision.
        assert_eq!(stability(true, [0.999_99, 0.5]), "yes");
    }
}
