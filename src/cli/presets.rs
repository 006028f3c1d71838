//! `gearscope presets`: list the built-in presets, or print one as TOML.

use std::io::Write;

use clap::Subcommand;
use gearscope::preset::{BUILTIN, Preset, keys};

use super::{CliError, Sink};

#[derive(Debug, Subcommand)]
pub enum PresetsAction {
    /// Print a built-in preset as TOML.
    Show {
        /// Built-in preset name.
        name: String,
    },
    /// List every preset key with its type, unit and allowed range.
    Keys,
}

pub fn run(action: Option<PresetsAction>) -> Result<(), CliError> {
    let mut out = Sink::new(None);
    match action {
        None => {
            let width = BUILTIN.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
            for (name, _) in BUILTIN {
                let p = Preset::builtin(name).map_err(CliError::failure)?;
                writeln!(out, "{name:width$}  {}", p.description)?;
            }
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
    }
    out.finish()
}
