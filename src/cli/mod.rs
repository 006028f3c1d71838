//! Command-line interface: argument parsing (clap) and the batch commands.
//!
//! The commands are a stable contract others script against: `simulate`,
//! `bifurcate`, `continue`, `curves`, `basins`, `map`, `merge`, `stiffness`,
//! `fe`, `fe3d`, `presets`, `reproduce` and `tui` (docs/cli.md). Output goes
//! to stdout (or `--output FILE`, written atomically) as `table`, `csv` or
//! `json`; `--svg FILE` writes a figure (all of it in [`output`]).

mod basins;
mod bifurcate;
mod blame;
mod continuation;
mod continuation_figure;
mod curves;
mod fe;
mod fe3d;
mod fe3d_fit;
pub(crate) mod figures;
mod map;
mod map_output;
mod map_progress;
mod map_svg;
mod merge;
mod output;
mod presets;
mod progress;
mod reproduce;
mod simulate;
mod stiffness;
mod tooth_figure;

use std::fmt;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use gearscope::diagnose::{explain, passes};
use gearscope::numfmt::clean;
use gearscope::physical::{Model, ModelError};
use gearscope::preset::{Preset, line_of_key};

pub use output::{OutputArgs, Sink};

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
        /// Walk a lesson (a file, a built-in or a saved lesson's name):
        /// n / p step through it, i shows its text.
        #[arg(long)]
        lesson: Option<String>,
        /// Leave the mouse to the terminal (text selection) instead of
        /// clicking sliders, map cells and diagram columns.
        #[arg(long)]
        no_mouse: bool,
    },
    /// Simulate one operating point: regime, Poincaré map, spectrum, trace.
    Simulate(simulate::SimulateArgs),
    /// Sweep one parameter and record the Poincaré x of each value.
    Bifurcate(bifurcate::BifurcateArgs),
    /// Continue a periodic orbit in one parameter: folds, period doublings, grazing.
    Continue(continuation::ContinueArgs),
    /// Curves of folds, period doublings and grazings in two parameters.
    Curves(curves::CurvesArgs),
    /// Basins of attraction on the phase plane, attractors and their basin fractions (also along a parameter).
    Basins(basins::BasinsArgs),
    /// A two-parameter regime map (rows of continuations), shardable and resumable.
    Map(map::MapArgs),
    /// Merge the parts of a sharded regime map into the whole map.
    Merge(merge::MergeArgs),
    /// Compute the time-varying mesh stiffness of the preset's gear pair.
    Stiffness(stiffness::StiffnessArgs),
    /// 2-D finite-element check of one member's tooth + body compliance beside the real-tooth PEM.
    Fe(fe::FeArgs),
    /// 3-D finite-element check of the worm pair's helical gear beside the PEM.
    Fe3d(fe3d::Fe3dArgs),
    /// Reproduce the source's four parameter studies: figures and a claims report.
    Reproduce(reproduce::ReproduceArgs),
    /// List the built-in presets, or print one.
    Presets {
        #[command(subcommand)]
        action: Option<presets::PresetsAction>,
    },
    /// Serve the explorer over SSH: every student their own, nothing else reachable.
    #[cfg(feature = "serve")]
    Serve(crate::serve::ServeArgs),
    /// Serve the explorer over SSH (this build has no server: build with --features serve).
    #[cfg(not(feature = "serve"))]
    Serve {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
        args: Vec<String>,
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
    // Where the result goes: --format, --output, --svg.
    #[command(flatten)]
    pub out: OutputArgs,
    /// The command's stiffness cache: the check of the preset and the
    /// command's own model share one computation.
    #[arg(skip)]
    pub cache: std::sync::Arc<gearscope::physical::StiffnessCache>,
}

impl Common {
    /// The model of `preset`, its stiffness from the command's cache.
    pub fn model(&self, preset: &Preset) -> Result<Model, ModelError> {
        Model::from_preset_cached(preset, Default::default(), Some(&self.cache))
    }

    /// The keys of the `--set` assignments, in order.
    pub fn set_keys(&self) -> Vec<String> {
        self.set
            .iter()
            .filter_map(|a| a.split_once('=').map(|(k, _)| k.trim().to_string()))
            .collect()
    }

    /// The preset with every `--set` applied, checked through the model (the
    /// stiffness goes to the command's cache, so its own model costs nothing
    /// more): a refusal names the key the user set and a range of it that
    /// passes.
    pub fn preset(&self) -> Result<Preset, CliError> {
        self.checked(true)
    }

    /// [`Common::preset`] for commands that need only the gear pair (the
    /// stiffness): the dimensionless parameters are not checked.
    pub fn preset_geometry(&self) -> Result<Preset, CliError> {
        self.checked(false)
    }

    fn checked(&self, dynamics: bool) -> Result<Preset, CliError> {
        self.out.check(&[])?;
        let mut p = load_preset(&self.preset)?;
        let mut set = Vec::new();
        for a in &self.set {
            p.apply_assignment(a).map_err(CliError::input)?;
            if let Some((k, _)) = a.split_once('=') {
                set.push(k.trim().to_string());
            }
        }
        match progress::with_spinner("computing the mesh stiffness", || self.model(&p)) {
            Err(ModelError::Param { .. }) if !dynamics => {}
            Err(e) => return Err(CliError::Input(self.refusal(&p, &e, &set))),
            Ok(_) => {}
        }
        Ok(p)
    }

    /// A model refusal in the user's terms; for a preset file with no
    /// `--set`, led by the file and the line of the key blamed: of the keys
    /// the error depends on that the file writes differently from its
    /// reference built-in, the first whose reverting alone passes.
    fn refusal(&self, p: &Preset, e: &ModelError, set: &[String]) -> String {
        if !set.is_empty() {
            return explain(p, e, set);
        }
        let about = gearscope::diagnose::keys_of(e);
        let keep = |k: &str| about.is_empty() || about.iter().any(|a| a == k);
        let Some(blame) = blame::file_keys_that_fix(&self.preset, p, keep, passes) else {
            return explain(p, e, set);
        };
        if let (Some(k), Some((lead, at))) = (blame.keys.first(), blame.lead(p)) {
            let message = explain(p, e, std::slice::from_ref(&k.key));
            let rest = message
                .strip_prefix(&format!("{} = ", k.key))
                .and_then(|m| m.split_once(" is refused: "))
                .map_or(message.clone(), |(_, r)| format!("{lead} is refused: {r}"));
            return format!("{at}: {rest}{}", blame.others());
        }
        // No key of the file alone: the line of the first key it is about.
        let text = std::fs::read_to_string(&self.preset).unwrap_or_default();
        let line = about.iter().find_map(|k| line_of_key(&text, k));
        let message = explain(p, e, set);
        match line {
            Some(l) => format!("{}:{l}: {message}", blame.file),
            None => format!("{}: {message}", blame.file),
        }
    }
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
            let saved = gearscope::config::presets_dir().map(|d| d.join(format!("{spec}.toml")));
            match saved {
                Some(path) if path.is_file() => Preset::from_file(&path).map_err(CliError::input),
                _ => Err(CliError::input(e)),
            }
        }
        other => other.map_err(CliError::input),
    }
}

/// Refuse two of the outputs `outs` (flag, path) that name the same file, or
/// one naming one of the command's `inputs` (one write would clobber the
/// other, or the input).
pub fn check_distinct(
    outs: &[(&str, Option<&std::path::Path>)],
    inputs: &[PathBuf],
) -> Result<(), CliError> {
    let same = |a: &std::path::Path, b: &std::path::Path| {
        a == b
            || matches!(
                (std::fs::canonicalize(a), std::fs::canonicalize(b)),
                (Ok(x), Ok(y)) if x == y
            )
    };
    let outs = outs.iter().filter_map(|(f, p)| {
        // stdout and character devices are written in place, never
        // replaced: naming one twice clobbers nothing.
        p.filter(|p| {
            !output::is_stdout(p)
                && !matches!(
                    gearscope::atomic_write::target(p),
                    Ok(gearscope::atomic_write::Target::CharDevice)
                )
        })
        .map(|p| (*f, p))
    });
    let outs: Vec<_> = outs.collect();
    for (i, (fa, a)) in outs.iter().enumerate() {
        if let Some((fb, _)) = outs[i + 1..].iter().find(|(_, b)| same(a, b)) {
            return Err(CliError::Input(format!(
                "{fa} and {fb} name the same file {}",
                clean(&a.display().to_string())
            )));
        }
    }
    for (flag, o) in &outs {
        if let Some(i) = inputs.iter().find(|i| same(o, i)) {
            return Err(CliError::Input(format!(
                "{flag} {} is one of the inputs: choose another file",
                clean(&i.display().to_string())
            )));
        }
    }
    Ok(())
}

/// Refuse an output path that cannot be written, before any computation:
/// `-` is stdout; an existing path must be a regular file or a character
/// device (written in place); the directory must exist and be writable.
pub fn check_output(path: Option<&std::path::Path>, flag: &str) -> Result<(), CliError> {
    use gearscope::atomic_write::{Target, target};
    let Some(path) = path.filter(|p| !output::is_stdout(p)) else {
        return Ok(());
    };
    let shown = clean(&path.display().to_string());
    match target(path) {
        Err(e) => return Err(CliError::Input(format!("{flag} {}", clean(&e.to_string())))),
        Ok(Target::CharDevice) => return Ok(()),
        Ok(_) => {}
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(CliError::Input(format!(
            "{flag} {shown}: the directory {} does not exist",
            clean(&dir.display().to_string())
        )));
    }
    match tempfile::Builder::new()
        .prefix(".gearscope-write-test.")
        .tempfile_in(dir)
    {
        Ok(_) => Ok(()),
        Err(e) => Err(CliError::Input(format!(
            "{flag} {shown}: cannot write there: {e}"
        ))),
    }
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        None => run_tui("default", None, true),
        Some(Command::Tui {
            preset,
            lesson,
            no_mouse,
        }) => run_tui(&preset, lesson.as_deref(), !no_mouse),
        Some(Command::Simulate(a)) => simulate::run(&a),
        Some(Command::Bifurcate(a)) => bifurcate::run(&a),
        Some(Command::Continue(a)) => continuation::run(&a),
        Some(Command::Curves(a)) => curves::run(&a),
        Some(Command::Basins(a)) => basins::run(&a),
        Some(Command::Stiffness(a)) => stiffness::run(&a),
        Some(Command::Map(a)) => map::run(&a),
        Some(Command::Merge(a)) => merge::run(&a),
        Some(Command::Fe(a)) => fe::run(&a),
        Some(Command::Fe3d(a)) => fe3d::run(&a),
        Some(Command::Presets { action }) => presets::run(action),
        Some(Command::Reproduce(a)) => reproduce::run(&a),
        #[cfg(feature = "serve")]
        Some(Command::Serve(a)) => {
            crate::serve::run(&a).map_err(|e| CliError::Input(format!("serve: {e:#}")))
        }
        #[cfg(not(feature = "serve"))]
        Some(Command::Serve { .. }) => Err(CliError::Input(
            "serve: this gearscope was built without the SSH server; \
             build it with `cargo build --release --features serve`"
                .into(),
        )),
    }
}

fn run_tui(preset: &str, lesson: Option<&str>, mouse: bool) -> Result<(), CliError> {
    let preset = load_preset(preset)?;
    let lesson = lesson
        .map(|spec| {
            gearscope::lesson::Lesson::load(spec, gearscope::config::lessons_dir().as_deref())
        })
        .transpose()
        .map_err(CliError::input)?;
    crate::tui::run(preset, lesson, mouse).map_err(|e| CliError::Failure(format!("{e:#}")))
}

/// Format a number for tables: finite values with `digits` significant digits, else "—".
pub fn num(v: f64, digits: usize) -> String {
    gearscope::numfmt::table(v, digits)
}

/// Format an optional number.
pub fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|v| num(v, digits)).unwrap_or_else(|| "—".into())
}
