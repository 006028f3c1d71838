//! `gearscope presets`: list the built-in and saved presets and lessons,
//! print a preset as TOML, list the keys, or check presets against their
//! `[expect]` claims (`presets check`: exit 1 with a table when one fails).

use std::io::Write;

use clap::Subcommand;
use gearscope::catalog::{self, Entry};
use gearscope::check::{Checked, check};
use gearscope::preset::{Preset, builtin_names, keys};
use gearscope::simulate::Control;

use super::{CliError, Sink, load_preset};

#[derive(Debug, Subcommand)]
pub enum PresetsAction {
    /// Print a built-in preset as TOML.
    Show {
        /// Built-in preset name.
        name: String,
    },
    /// List every preset key with its type, unit and allowed range.
    Keys,
    /// Simulate presets and compare each with its [expect] table (regime,
    /// period, impact, λ1, K, hysteresis); exit 1 when a claim fails.
    Check {
        /// Preset files or names (default: every built-in preset).
        presets: Vec<String>,
    },
}

pub fn run(action: Option<PresetsAction>) -> Result<(), CliError> {
    let mut out = Sink::new(None);
    match action {
        None => {
            let presets = catalog::presets(gearscope::config::presets_dir().as_deref());
            let lessons = catalog::lessons(gearscope::config::lessons_dir().as_deref());
            list(&mut out, "presets", &presets)?;
            writeln!(out)?;
            list(&mut out, "lessons", &lessons)?;
        }
        Some(PresetsAction::Keys) => {
            for k in keys() {
                writeln!(out, "{:<36} {:<58} {}", k.path, k.allowed(), k.help)?;
            }
        }
        Some(PresetsAction::Show { name }) => {
            let text = match Preset::builtin_text(&name) {
                Some(t) => t,
                None => {
                    return Err(CliError::input(Preset::builtin(&name).err().map_or_else(
                        || format!("no built-in preset '{name}'"),
                        |e| e.to_string(),
                    )));
                }
            };
            out.write_all(text.as_bytes())?;
        }
        Some(PresetsAction::Check { presets }) => return check_presets(out, &presets),
    }
    out.finish()
}

/// One section of the listing: built-ins, then saved ones marked `(saved)`.
fn list(out: &mut Sink, what: &str, entries: &[Entry]) -> std::io::Result<()> {
    writeln!(out, "{what}:")?;
    let width = entries.iter().map(|e| e.name.len()).max().unwrap_or(0);
    for e in entries {
        let mark = if e.source.is_user() { " (saved)" } else { "" };
        writeln!(out, "  {:width$}  {}{mark}", e.name, e.description)?;
    }
    Ok(())
}

/// The check table: one row per claim; a preset without claims is listed
/// as such; exit 1 when any claim fails.
fn check_presets(mut out: Sink, specs: &[String]) -> Result<(), CliError> {
    let names: Vec<String> = if specs.is_empty() {
        builtin_names().into_iter().map(String::from).collect()
    } else {
        specs.to_vec()
    };
    writeln!(
        out,
        "{:<24} {:<11} {:<26} {:<30} result",
        "preset", "claim", "expected", "found"
    )?;
    let (mut failed, mut total) = (0, 0);
    for spec in &names {
        let preset = load_preset(spec)?;
        let checked = check(&preset, &Control::default()).map_err(CliError::failure)?;
        failed += checked.claims.iter().filter(|c| !c.holds).count();
        total += checked.claims.len();
        rows(&mut out, &preset.name, &checked)?;
    }
    if failed == 0 {
        writeln!(out, "all {total} claims of {} presets hold", names.len())?;
        return out.finish();
    }
    out.finish()?;
    Err(CliError::failure(format!(
        "{failed} of {total} claims do not hold (table above)"
    )))
}

fn rows(out: &mut Sink, name: &str, checked: &Checked) -> std::io::Result<()> {
    if checked.claims.is_empty() {
        let label = checked.simulation.regime.label();
        return writeln!(
            out,
            "{name:<24} {:<11} {:<26} {label:<30} no claims",
            "—", "—"
        );
    }
    for c in &checked.claims {
        let result = if c.holds { "ok" } else { "MISMATCH" };
        writeln!(
            out,
            "{name:<24} {:<11} {:<26} {:<30} {result}",
            c.what, c.expected, c.found
        )?;
    }
    Ok(())
}
