//! The explorer's runtime: everything that performs. [`Runtime`] performs
//! the model's [`Effect`]s — one latest-wins job runner per background
//! feature ([`jobs::JobRunner`]), the preset list, loading and saving — and
//! answers into the UI thread's inbox as [`Msg`]s. The event loop
//! ([`event_loop`]), the local terminal ([`terminal`]), its input
//! ([`input`]) and signals ([`signals`]) live beside it.
//!
//! Nothing here is global: a runtime is made per explorer (its inbox, its
//! workers, its presets folder), so several explorers can run in one process.
//! Served explorers compute on one shared, fairly scheduled pool ([`super::pool`]);
//! the local explorer's workers compute on their own threads and rayon's pool.

pub mod event_loop;
pub mod input;
pub mod jobs;
pub mod save;
pub mod signals;
pub mod terminal;
pub mod worker;

use std::path::PathBuf;
use std::sync::mpsc::Sender;

use gearscope::preset::Preset;

use super::app::{Effect, Msg};
use super::basins::BasinsJob;
use super::continuation::ContJob;
use super::dense::DenseJob;
use super::export::ExportJob;
use super::job::Command;
use super::map::curves::CurvesJob;
use super::map::worker::MapJob;
use super::pool::PoolHandle;
use super::presets::PresetEntry;
use super::simulation::SimJob;
use super::sweep::worker::SweepJob;
use gearscope::catalog::Source;
use jobs::JobRunner;

/// The saved presets' folder (`gearscope::config`).
pub fn presets_dir() -> Option<PathBuf> {
    gearscope::config::presets_dir()
}

/// Built-in presets, then the saved `*.toml` files of `dir` by name, each
/// with its description (or why a file cannot be opened): the core's
/// [`gearscope::catalog::presets`].
pub fn list_presets(dir: Option<&std::path::Path>) -> Vec<PresetEntry> {
    gearscope::catalog::presets(dir)
        .into_iter()
        .map(|e| PresetEntry {
            source: e.source,
            description: e.description,
        })
        .collect()
}

/// The real effects: job runners, the presets folder, files.
pub struct Runtime {
    tx: Sender<Msg>,
    sim: JobRunner<SimJob>,
    sweep: JobRunner<SweepJob>,
    map: JobRunner<MapJob>,
    curves: JobRunner<CurvesJob>,
    basins: JobRunner<BasinsJob>,
    cont: JobRunner<ContJob>,
    dense: JobRunner<DenseJob>,
    export: JobRunner<ExportJob>,
    presets_dir: Option<PathBuf>,
    export_dir: Option<PathBuf>,
}

impl Runtime {
    /// Job runners that answer into `tx`; saved presets live in `presets_dir`.
    pub fn new(tx: Sender<Msg>, presets_dir: Option<PathBuf>) -> Self {
        Self::build(tx, presets_dir, None)
    }

    /// A served explorer's runtime: its jobs compute on the shared pool
    /// (`pool`), each kind still latest-wins on its own worker.
    #[cfg(feature = "serve")]
    pub fn pooled(tx: Sender<Msg>, presets_dir: Option<PathBuf>, pool: PoolHandle) -> Self {
        Self::build(tx, presets_dir, Some(pool))
    }

    fn build(tx: Sender<Msg>, presets_dir: Option<PathBuf>, pool: Option<PoolHandle>) -> Self {
        let p = || pool.clone();
        Runtime {
            sim: JobRunner::spawn(tx.clone(), Msg::Sim, p()),
            sweep: JobRunner::spawn(tx.clone(), Msg::Sweep, p()),
            map: JobRunner::spawn(tx.clone(), Msg::Map, p()),
            curves: JobRunner::spawn(tx.clone(), Msg::Curves, p()),
            basins: JobRunner::spawn(tx.clone(), Msg::Basins, p()),
            cont: JobRunner::spawn(tx.clone(), Msg::Cont, p()),
            dense: JobRunner::spawn(tx.clone(), Msg::Dense, p()),
            export: JobRunner::spawn(tx.clone(), Msg::Export, p()),
            tx,
            presets_dir,
            export_dir: None,
        }
    }

    /// Exports go into `dir` (a served session's own folder) instead of
    /// `$GEARSCOPE_EXPORT_DIR` or the working directory.
    #[cfg(feature = "serve")]
    pub fn with_export_dir(mut self, dir: PathBuf) -> Self {
        self.export_dir = Some(dir);
        self
    }

    /// Perform one effect.
    pub fn perform(&mut self, effect: Effect) {
        match effect {
            Effect::Sim(c) => self.sim.perform(c),
            Effect::Sweep(c) => self.sweep.perform(c),
            Effect::Map(c) => self.map.perform(c),
            Effect::Curves(c) => self.curves.perform(c),
            Effect::Basins(c) => self.basins.perform(c),
            Effect::Cont(c) => self.cont.perform(c),
            Effect::Dense(c) => self.dense.perform(c),
            Effect::Export(Command::Start { gen_, mut job }) => {
                if let Some(dir) = &self.export_dir {
                    job.base = Some(dir.clone());
                }
                self.export.perform(Command::Start { gen_, job })
            }
            Effect::Export(c) => self.export.perform(c),
            Effect::ListPresets => {
                let list = list_presets(self.presets_dir.as_deref());
                let _ = self.tx.send(Msg::PresetList(list));
            }
            Effect::Load(source) => {
                let result = Preset::open(&source);
                let result = result.map(|p| (p, source)).map_err(|e| e.to_string());
                let _ = self.tx.send(Msg::Loaded(Box::new(result)));
            }
            Effect::LoadStep { lesson, number } => {
                let result = lesson
                    .load_step(number, self.presets_dir.as_deref())
                    .map_err(|e| e.to_string());
                let _ = self.tx.send(Msg::StepLoaded(Box::new(result)));
            }
            Effect::Save {
                name,
                preset,
                template,
            } => {
                let result = self.save(&name, &preset, template.as_ref());
                let _ = self.tx.send(Msg::Saved(result));
            }
        }
    }

    /// Write `<presets dir>/<name>.toml`, laid out like the file already
    /// there, else like the preset's source.
    fn save(
        &self,
        name: &str,
        preset: &Preset,
        template: Option<&Source>,
    ) -> Result<PathBuf, String> {
        let Some(dir) = &self.presets_dir else {
            return Err(
                "no configuration directory on this system; set GEARSCOPE_CONFIG_DIR".into(),
            );
        };
        let path = dir.join(format!("{name}.toml"));
        let text = std::fs::read_to_string(&path)
            .ok()
            .or_else(|| match template {
                Some(Source::File(p)) => std::fs::read_to_string(p).ok(),
                Some(Source::Builtin(n)) => Preset::builtin_text(n).map(str::to_owned),
                None => None,
            });
        save::save_preset(preset, &path, text.as_deref())
            .map(|()| path.clone())
            .map_err(|e| format!("{}: {e}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saving_over_a_file_keeps_its_comments_and_order() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("lab.toml");
        let mut text = Preset::builtin_text("default").unwrap().to_string();
        text.insert_str(0, "# lab notes: keep me\n");
        text = text.replace("[operating]", "[operating]\n# rig value");
        std::fs::write(&path, &text).unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        let mut rt = Runtime::new(tx, Some(dir.path().to_path_buf()));
        let mut preset = Preset::from_file(&path).unwrap();
        preset.set("operating.backlash_mm", "0.61").unwrap();
        rt.perform(Effect::Save {
            name: "lab".into(),
            preset: Box::new(preset.clone()),
            template: None,
        });
        assert_eq!(rx.recv().unwrap(), Msg::Saved(Ok(path.clone())));
        let saved = std::fs::read_to_string(&path).unwrap();
        assert!(saved.starts_with("# lab notes: keep me\n"), "{saved}");
        assert!(saved.contains("[operating]\n# rig value\n"), "{saved}");
        assert!(saved.contains("backlash_mm = 0.61"), "{saved}");
        assert_eq!(Preset::from_file(&path).unwrap(), preset);
        // The same lines in the same order, but for the changed value.
        let changed: Vec<(&str, &str)> = text
            .lines()
            .zip(saved.lines())
            .filter(|(a, b)| a != b)
            .collect();
        assert_eq!(changed.len(), 1, "{changed:?}");
        assert!(
            changed[0].1.starts_with("backlash_mm = 0.61"),
            "{changed:?}"
        );
    }
}
