//! `gearscope merge PART...`: join the parts of a sharded regime map (the
//! JSON files of `gearscope map --shard K/N`) into the whole map, refusing
//! parts of different maps, conflicting rows and an incomplete set.

use std::path::PathBuf;

use clap::Args;
use gearscope::regime_map::part::{MapDocument, merge};

use super::CliError;
use super::output::OutputArgs;

/// The parts and the outputs; the preset and the map's parameters come from
/// the parts, so merge takes no `--preset` or `--set`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The parts (JSON files written by `gearscope map --shard K/N --format json`).
    #[arg(value_name = "PART", required = true)]
    pub parts: Vec<PathBuf>,
    // The merged map's format, file and heat map.
    #[command(flatten)]
    pub out: OutputArgs,
}

pub fn run(args: &MergeArgs) -> Result<(), CliError> {
    args.out.check(&args.parts)?;
    for (i, p) in args.parts.iter().enumerate() {
        if args.parts[..i].contains(p) {
            return Err(CliError::Input(format!(
                "part {} is given twice",
                super::clean(&p.display().to_string())
            )));
        }
    }
    let mut docs = Vec::with_capacity(args.parts.len());
    for p in &args.parts {
        let name = p.display().to_string();
        let text = std::fs::read_to_string(p)
            .map_err(|e| CliError::Input(format!("{name}: cannot read the part: {e}")))?;
        docs.push((
            name.clone(),
            MapDocument::parse(&text, &name).map_err(CliError::input)?,
        ));
    }
    let doc = merge(docs).map_err(CliError::input)?;
    super::map_output::write(&doc, &args.out)
}
