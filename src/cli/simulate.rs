//! `gearscope simulate`: one operating point — regime with its evidence,
//! Poincaré map, spectrum and time trace, as table, CSV or JSON, plus an SVG.

use std::io::Write;

use clap::{Args, ValueEnum};
use gearscope::physical::Model;
use gearscope::simulate::{Simulation, SimulationSettings};
use serde::Serialize;

use super::output::{self, Csv, Format, Render, field};
use super::{CliError, Common, figures, num, opt};

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub common: Common,
    /// Which series `--format csv` writes (default: trace).
    #[arg(long, value_enum)]
    pub data: Option<CsvData>,
}

/// The series of the CSV output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CsvData {
    /// tau,x,v of the last periods.
    Trace,
    /// x,v of the Poincaré points.
    Poincare,
    /// frequency,amplitude.
    Spectrum,
}

#[derive(Serialize)]
struct Report<'a> {
    preset: &'a str,
    dimensionless: &'a gearscope::dimensionless::DimensionlessParams,
    derived: &'a gearscope::physical::PhysicalQuantities,
    regime: &'a gearscope::analysis::Regime,
    lyapunov_exponents: Option<[f64; 2]>,
    x_range: [f64; 2],
    poincare: &'a [[f64; 2]],
    trace: &'a gearscope::simulate::Trace,
    spectrum: &'a gearscope::analysis::Spectrum,
    stats: &'a gearscope::solver::SolverStats,
    settings: &'a SimulationSettings,
    warnings: &'a [String],
}

/// One simulated point as the command prints it.
struct SimulateResult<'a> {
    name: &'a str,
    model: &'a Model,
    sim: &'a Simulation,
    settings: &'a SimulationSettings,
    warnings: &'a [String],
    data: CsvData,
}

impl Render for SimulateResult<'_> {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write_table(out, self.name, self.model, self.sim, self.warnings)
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        let sim = self.sim;
        match self.data {
            CsvData::Trace => {
                out.row(["tau", "x", "v"])?;
                let t = &sim.trace;
                for i in 0..t.tau.len() {
                    out.row([field(t.tau[i]), field(t.x[i]), field(t.v[i])])?;
                }
            }
            CsvData::Poincare => {
                out.row(["x", "v"])?;
                for q in &sim.poincare {
                    out.row([field(q[0]), field(q[1])])?;
                }
            }
            CsvData::Spectrum => {
                out.row(["frequency", "amplitude"])?;
                for (f, a) in sim.spectrum.frequency.iter().zip(&sim.spectrum.amplitude) {
                    out.row([field(*f), field(*a)])?;
                }
            }
        }
        Ok(())
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        let sim = self.sim;
        output::json(
            out,
            &Report {
                preset: self.name,
                dimensionless: &sim.params,
                derived: &self.model.derived,
                regime: &sim.regime,
                lyapunov_exponents: sim.lyapunov_exponents,
                x_range: sim.x_range,
                poincare: &sim.poincare,
                trace: &sim.trace,
                spectrum: &sim.spectrum,
                stats: &sim.stats,
                settings: self.settings,
                warnings: self.warnings,
            },
        )
    }
}

pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    if args.data.is_some() && args.common.out.format != Format::Csv {
        return Err(CliError::input(
            "--data selects the series of --format csv; add --format csv",
        ));
    }
    let preset = args.common.preset()?;
    let model = args.common.model(&preset).map_err(CliError::input)?;
    let settings = SimulationSettings::from_preset(&preset);
    let sim = super::progress::run_simulation(&model, &settings, preset.solver.max_steps)?;
    let warnings: Vec<String> = model
        .warnings
        .iter()
        .chain(&sim.warnings)
        .cloned()
        .collect();
    let result = SimulateResult {
        name: &preset.name,
        model: &model,
        sim: &sim,
        settings: &settings,
        warnings: &warnings,
        data: args.data.unwrap_or(CsvData::Trace),
    };
    args.common
        .out
        .emit(&result, || figures::simulation(&sim, &preset.name))
}

fn write_table(
    out: &mut dyn Write,
    name: &str,
    model: &Model,
    sim: &Simulation,
    warnings: &[String],
) -> std::io::Result<()> {
    let p = &sim.params;
    let d = &model.derived;
    let r = &sim.regime;
    writeln!(out, "preset            {name}")?;
    writeln!(
        out,
        "dimensionless     zeta {}  c {}  k1 {}  phi {}  fn {}  fe {}  omega {}  backlash {}",
        num(p.zeta, 4),
        num(p.c, 5),
        num(p.k1, 4),
        num(p.phi, 4),
        num(p.fn_, 4),
        num(p.fe, 4),
        num(p.omega, 5),
        num(p.backlash, 4)
    )?;
    writeln!(
        out,
        "physical          km {} N/m ({})  m_e {} kg  omega_n {} rad/s  mesh {} Hz",
        num(d.km_n_per_m, 5),
        d.stiffness_source,
        num(d.equivalent_mass_kg, 4),
        num(d.natural_frequency_rad_s, 5),
        num(d.mesh_frequency_hz, 5)
    )?;
    let period = r
        .evidence
        .period
        .map_or_else(|| "—".to_string(), |p| p.to_string());
    writeln!(
        out,
        "regime            {}  (period {period})",
        r.kind.as_str()
    )?;
    writeln!(out, "evidence          {}", r.reason)?;
    writeln!(
        out,
        "lyapunov          l1 {}  l1+l2 {} (expected -2*zeta*c = {})  0-1 K {}",
        opt(r.evidence.lyapunov, 4),
        opt(r.evidence.lyapunov_sum, 6),
        num(-2.0 * p.zeta * p.c, 6),
        opt(r.evidence.zero_one_k, 3)
    )?;
    writeln!(
        out,
        "impact            {}  dead-zone time fraction {}  x in [{}, {}]",
        r.evidence.impact.as_str(),
        num(r.evidence.dead_zone_fraction, 3),
        num(sim.x_range[0], 5),
        num(sim.x_range[1], 5)
    )?;
    let peaks = spectrum_peaks(sim, 4);
    writeln!(out, "spectrum peaks    {peaks}")?;
    let n = sim.poincare.len();
    let shown: Vec<String> = sim.poincare[n.saturating_sub(4)..]
        .iter()
        .map(|q| format!("({}, {})", num(q[0], 6), num(q[1], 6)))
        .collect();
    writeln!(out, "poincare (last)   {}  of {n}", shown.join(" "))?;
    let s = &sim.stats;
    writeln!(
        out,
        "solver            {} steps, {} rejected, {} rhs evaluations, {} events",
        s.steps, s.rejected_steps, s.rhs_evaluations, s.events
    )?;
    for w in warnings {
        writeln!(out, "warning           {w}")?;
    }
    Ok(())
}

/// The `n` largest local maxima of the spectrum as "f×mesh: A" text.
pub fn spectrum_peaks(sim: &Simulation, n: usize) -> String {
    let a = &sim.spectrum.amplitude;
    let f = &sim.spectrum.frequency;
    let mut peaks: Vec<(f64, f64)> = (1..a.len().saturating_sub(1))
        .filter(|&i| a[i] > a[i - 1] && a[i] >= a[i + 1])
        .map(|i| (f[i], a[i]))
        .collect();
    peaks.sort_by(|x, y| y.1.total_cmp(&x.1));
    peaks.truncate(n);
    if peaks.is_empty() {
        return "—".into();
    }
    peaks
        .iter()
        .map(|(f, a)| format!("{}x: {}", num(*f, 3), num(*a, 3)))
        .collect::<Vec<_>>()
        .join("  ")
}
