//! Command-line interface: argument parsing (clap) and the batch commands.
//!
//! The commands are a stable contract others script against: `simulate`,
//! `bifurcate`, `stiffness`, `presets`, `reproduce` and `tui`. Output goes to
//! stdout (or `--output FILE`, written atomically) as `table`, `csv` or `json`;
//! `--svg FILE` writes a figure.

mod bifurcate;
mod fe;
mod figures;
mod output;
mod presets;
mod reproduce;
mod simulate;
mod stiffness;
mod tooth_figure;

use std::fmt;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use gearscope::preset::Preset;

pub use output::Sink;

/// Mesh stiffness and nonlinear dynamics of a worm + helical gear pair.
#[derive(Debug, Parser)]
#[command(name = "gearscope", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Open the interactive terminal explorer (the default command).
    Tui {
        /// Preset file or built-in name.
        #[arg(long, default_value = "default")]
        preset: String,
    },
    /// Simulate one operating point: regime, Poincaré map, spectrum, trace.
    Simulate(simulate::SimulateArgs),
    /// Sweep one parameter and record the Poincaré x of each value.
    Bifurcate(bifurcate::BifurcateArgs),
    /// Compute the time-varying mesh stiffness of the preset's gear pair.
    Stiffness(stiffness::StiffnessArgs),
    /// 2-D finite-element check of one member's tooth + body compliance beside the real-tooth PEM.
    Fe(fe::FeArgs),
    /// Reproduce the source's four parameter studies: figures and a claims report.
    Reproduce(reproduce::ReproduceArgs),
    /// List the built-in presets, or print one.
    Presets {
        #[command(subcommand)]
        action: Option<presets::PresetsAction>,
    },
}

/// Options shared by the batch commands.
#[derive(Debug, Clone, Args)]
pub struct Common {
    /// Preset file, built-in name (see `gearscope presets`) or saved preset name.
    #[arg(long, default_value = "default")]
    pub preset: String,
    /// Override a preset key, e.g. `--set operating.speed_rpm=3400` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the output to FILE instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Also write a figure as SVG.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

impl Common {
    /// The preset with every `--set` applied.
    pub fn preset(&self) -> Result<Preset, CliError> {
        check_output(self.output.as_deref(), "--output")?;
        check_output(self.svg.as_deref(), "--svg")?;
        let mut p = load_preset(&self.preset)?;
        for a in &self.set {
            p.apply_assignment(a).map_err(CliError::input)?;
        }
        Ok(p)
    }
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable summary.
    Table,
    /// Comma-separated values (the main series).
    Csv,
    /// Everything, as JSON.
    Json,
}

/// An error of the CLI, with its exit code.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: exit code 2.
    Input(String),
    /// A computation failed: exit code 1.
    Failure(String),
    /// Writing the output failed.
    Io(std::io::Error),
}

impl CliError {
    /// Bad input from any displayable error.
    pub fn input(e: impl fmt::Display) -> Self {
        CliError::Input(e.to_string())
    }

    /// A failed computation.
    pub fn failure(e: impl fmt::Display) -> Self {
        CliError::Failure(e.to_string())
    }

    /// Whether this is a closed output pipe (not an error).
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Io(e) if e.kind() == std::io::ErrorKind::BrokenPipe)
    }

    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Failure(_) | CliError::Io(_) => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Failure(m) => f.write_str(&m.replace('\n', " ")),
            CliError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Io(e)
    }
}

/// A clap error as one line: its message and, when clap knows them, the
/// possible values (`--help` has the rest).
pub fn one_line(e: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue};
    let rendered = e.render().to_string();
    // clap's message up to the usage line, joined: a missing argument's
    // names stand on the lines after the first.
    let message = rendered
        .lines()
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("tip:"))
        .collect::<Vec<_>>()
        .join(" ");
    let message = message.trim_start_matches("error: ").to_string();
    let valid = match e.get(ContextKind::ValidValue) {
        Some(ContextValue::Strings(v)) if !v.is_empty() && !message.contains("possible values") => {
            format!("; possible values: {}", v.join(", "))
        }
        _ => String::new(),
    };
    let message = if message.is_empty() {
        "invalid arguments".to_string()
    } else {
        message
    };
    format!("{message}{valid} (see --help)")
}

/// Load `--preset SPEC`: a file, a built-in name, or the name of a saved preset.
pub fn load_preset(spec: &str) -> Result<Preset, CliError> {
    match Preset::load(spec) {
        Err(e @ gearscope::preset::PresetError::UnknownPreset { .. })
            if !spec.contains('/') && !spec.is_empty() =>
        {
            // A preset saved by the explorer, by name.
            let saved = crate::tui::presets_dir().map(|d| d.join(format!("{spec}.toml")));
            match saved {
                Some(path) if path.is_file() => Preset::from_file(&path).map_err(CliError::input),
                _ => Err(CliError::input(e)),
            }
        }
        other => other.map_err(CliError::input),
    }
}

/// Refuse an output path that cannot be written, before any computation.
pub fn check_output(path: Option<&std::path::Path>, flag: &str) -> Result<(), CliError> {
    let Some(path) = path else { return Ok(()) };
    if path.is_dir() {
        return Err(CliError::Input(format!(
            "{flag} {}: is a directory",
            path.display()
        )));
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(CliError::Input(format!(
            "{flag} {}: the directory {} does not exist",
            path.display(),
            dir.display()
        )));
    }
    let probe = dir.join(format!(".gearscope-write-test-{}", std::process::id()));
    match std::fs::File::create(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(CliError::Input(format!(
            "{flag} {}: cannot write there: {e}",
            path.display()
        ))),
    }
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        None => run_tui("default"),
        Some(Command::Tui { preset }) => run_tui(&preset),
        Some(Command::Simulate(a)) => simulate::run(&a),
        Some(Command::Bifurcate(a)) => bifurcate::run(&a),
        Some(Command::Stiffness(a)) => stiffness::run(&a),
        Some(Command::Fe(a)) => fe::run(&a),
        Some(Command::Presets { action }) => presets::run(action),
        Some(Command::Reproduce(a)) => reproduce::run(&a),
    }
}

fn run_tui(preset: &str) -> Result<(), CliError> {
    let preset = load_preset(preset)?;
    crate::tui::run(preset).map_err(|e| CliError::Failure(format!("{e:#}")))
}

/// Format a number for tables: finite values with `digits` significant digits, else "—".
pub fn num(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if (-3..6).contains(&mag) {
        let decimals = (digits as i32 - 1 - mag).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.prec$e}", prec = digits.saturating_sub(1))
    }
}

/// Format an optional number.
pub fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|v| num(v, digits)).unwrap_or_else(|| "—".into())
}
