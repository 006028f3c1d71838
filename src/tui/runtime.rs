//! The explorer's effects, performed: two latest-wins workers (the live
//! response and the bifurcation sweep), the preset list, loading and saving.
//! Answers go back to the UI thread's inbox as [`Msg`]s.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::Sender;
use std::time::Instant;

use gearscope::bifurcation::{Direction, SweepControl, SweepSpec, sweep};
use gearscope::budget;
use gearscope::physical::{Model, StiffnessCache};
use gearscope::preset::{Preset, builtin_names};
use gearscope::simulate::{Control, SimulationSettings, simulate};
use gearscope::stiffness::quadrature::Guard;

use super::app::{Effect, Msg, PresetSource};
use super::data::{Physics, Response, SweepView};
use super::worker::Worker;

/// `<config dir>/gearscope/presets`, or `$GEARSCOPE_CONFIG_DIR/presets`.
pub fn presets_dir() -> Option<PathBuf> {
    presets_dir_in(std::env::var_os("GEARSCOPE_CONFIG_DIR"))
}

/// The presets folder for a given `GEARSCOPE_CONFIG_DIR` value.
pub fn presets_dir_in(config_override: Option<std::ffi::OsString>) -> Option<PathBuf> {
    let base = match config_override {
        Some(d) if !d.is_empty() => PathBuf::from(d),
        _ => dirs::config_dir()?.join("gearscope"),
    };
    Some(base.join("presets"))
}

/// Built-in presets, then the saved `*.toml` files of `dir` by name.
pub fn list_presets(dir: Option<&std::path::Path>) -> Vec<PresetSource> {
    let mut out: Vec<PresetSource> = builtin_names()
        .into_iter()
        .map(|n| PresetSource::Builtin(n.to_string()))
        .collect();
    if let Some(dir) = dir
        && let Ok(rd) = std::fs::read_dir(dir)
    {
        let mut files: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
            .collect();
        files.sort();
        out.extend(files.into_iter().map(PresetSource::File));
    }
    out
}

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    let what = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".into());
    format!("internal error (panic): {what}")
}

/// Simulate `preset`; `Ok(None)` when cancelled. The stiffness comes from
/// (and goes to) the worker's `cache`; `cancel` stops the stiffness stage
/// inside its integrals as well as the simulation. A run beyond the preset's
/// work budget (`solver.max_steps`) is refused before it starts.
pub fn compute_response(
    preset: &Preset,
    cache: &StiffnessCache,
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<Option<Response>, String> {
    let guard = Guard {
        cancel: Some(cancel),
        ..Guard::default()
    };
    let model = match Model::from_preset_cached(preset, guard, Some(cache)) {
        Ok(m) => m,
        Err(e) if e.is_cancelled() => return Ok(None),
        Err(e) => return Err(e.to_string()),
    };
    if cancel.load(Ordering::Relaxed) {
        return Ok(None);
    }
    let settings = SimulationSettings::from_preset(preset);
    budget::check(&model.params, &settings, preset.solver.max_steps).map_err(|e| e.to_string())?;
    let control = Control {
        cancel: Some(cancel),
        progress: Some(progress),
    };
    let physics = Physics::from_model(&model);
    match simulate(&model.params, &settings, &control) {
        Ok(sim) => Ok(Some(Response::from_simulation(&sim, Some(physics)))),
        Err(e) if e.is_cancelled() => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

/// Longest transient and recording of one sweep point (keeps a sweep to seconds).
const SWEEP_TRANSIENT: i64 = 200;
const SWEEP_RECORDED: i64 = 128;

/// One bifurcation sweep to run.
pub struct SweepJob {
    preset: Preset,
    key: String,
    from: f64,
    to: f64,
    steps: usize,
    direction: Direction,
}

fn compute_sweep(
    job: &SweepJob,
    cache: &StiffnessCache,
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<Option<SweepView>, String> {
    let mut preset = job.preset.clone();
    preset.solver.transient_periods = preset.solver.transient_periods.min(SWEEP_TRANSIENT);
    preset.solver.recorded_periods = preset.solver.recorded_periods.min(SWEEP_RECORDED);
    let spec = SweepSpec {
        key: job.key.clone(),
        from: job.from,
        to: job.to,
        steps: job.steps,
        direction: job.direction,
        parallel: true,
    };
    let control = SweepControl {
        cancel: Some(cancel),
        progress: Some(progress),
        stiffness: Some(cache),
    };
    match sweep(&preset, &spec, &control) {
        Ok(s) => Ok(Some(SweepView::from_sweep(
            &s,
            job.from,
            job.to,
            job.direction,
        ))),
        Err(e) if e.is_cancelled() => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

/// A progress callback that posts at most ~50 messages per job.
fn progress_poster(tx: Sender<Msg>, make: impl Fn(f64) -> Msg + Sync) -> impl Fn(f64) + Sync {
    let last = AtomicUsize::new(usize::MAX);
    let tx = std::sync::Mutex::new(tx);
    move |f: f64| {
        let step = (f.clamp(0.0, 1.0) * 50.0) as usize;
        if last.swap(step, Ordering::Relaxed) != step
            && let Ok(tx) = tx.lock()
        {
            let _ = tx.send(make(f));
        }
    }
}

fn spawn_sim_worker(tx: Sender<Msg>) -> Worker<Box<Preset>> {
    // The worker's own stiffness cache, kept across its jobs: a slider that
    // moves no geometry reuses the stiffness.
    let cache = StiffnessCache::new();
    Worker::spawn("gearscope-sim", move |gen_, preset: Box<Preset>, cancel| {
        let start = Instant::now();
        let progress = progress_poster(tx.clone(), move |fraction| Msg::SimProgress {
            gen_,
            fraction,
        });
        let out = catch_unwind(AssertUnwindSafe(|| {
            compute_response(&preset, &cache, cancel, &progress)
        }))
        .unwrap_or_else(|p| Err(panic_text(p)));
        let result = match out {
            Ok(Some(r)) => Ok(Box::new(r)),
            Ok(None) => return, // cancelled: a newer job is on its way
            Err(e) => Err(e),
        };
        let _ = tx.send(Msg::SimDone {
            gen_,
            result,
            elapsed_ms: start.elapsed().as_millis(),
        });
    })
}

fn spawn_sweep_worker(tx: Sender<Msg>) -> Worker<SweepJob> {
    let cache = StiffnessCache::new();
    Worker::spawn("gearscope-sweep", move |gen_, job: SweepJob, cancel| {
        let start = Instant::now();
        let progress = progress_poster(tx.clone(), move |fraction| Msg::SweepProgress {
            gen_,
            fraction,
        });
        let out = catch_unwind(AssertUnwindSafe(|| {
            compute_sweep(&job, &cache, cancel, &progress)
        }))
        .unwrap_or_else(|p| Err(panic_text(p)));
        let result = match out {
            Ok(Some(r)) => Ok(Box::new(r)),
            Ok(None) => return,
            Err(e) => Err(e),
        };
        let _ = tx.send(Msg::SweepDone {
            gen_,
            result,
            elapsed_ms: start.elapsed().as_millis(),
        });
    })
}

/// The real effects: workers, the presets folder, files.
pub struct Runtime {
    tx: Sender<Msg>,
    sim: Worker<Box<Preset>>,
    sweeper: Worker<SweepJob>,
    mapper: Worker<super::map_worker::MapJob>,
    cont: Worker<super::continuation::ContJob>,
    presets_dir: Option<PathBuf>,
}

impl Runtime {
    /// Workers that answer into `tx`; saved presets live in `presets_dir`.
    pub fn new(tx: Sender<Msg>, presets_dir: Option<PathBuf>) -> Self {
        Runtime {
            sim: spawn_sim_worker(tx.clone()),
            sweeper: spawn_sweep_worker(tx.clone()),
            mapper: super::map_worker::spawn(tx.clone()),
            cont: super::continuation_worker::spawn(tx.clone()),
            tx,
            presets_dir,
        }
    }

    /// Perform one effect.
    pub fn perform(&mut self, effect: Effect) {
        match effect {
            Effect::Simulate { gen_, preset } => self.sim.submit(gen_, preset),
            Effect::Sweep {
                gen_,
                preset,
                key,
                from,
                to,
                steps,
                direction,
            } => self.sweeper.submit(
                gen_,
                SweepJob {
                    preset: *preset,
                    key,
                    from,
                    to,
                    steps,
                    direction,
                },
            ),
            Effect::CancelSweep => self.sweeper.cancel(),
            Effect::Map {
                gen_,
                preset,
                spec,
                rows,
            } => self.mapper.submit(
                gen_,
                super::map_worker::MapJob {
                    preset: *preset,
                    spec,
                    rows,
                },
            ),
            Effect::CancelMap => self.mapper.cancel(),
            Effect::Continue { gen_, job } => self.cont.submit(gen_, *job),
            Effect::CancelContinue => self.cont.cancel(),
            Effect::ListPresets => {
                let list = list_presets(self.presets_dir.as_deref());
                let _ = self.tx.send(Msg::PresetList(list));
            }
            Effect::Load(source) => {
                let result = match &source {
                    PresetSource::Builtin(n) => Preset::builtin(n),
                    PresetSource::File(p) => Preset::from_file(p),
                };
                let result = result.map(|p| (p, source)).map_err(|e| e.to_string());
                let _ = self.tx.send(Msg::Loaded(Box::new(result)));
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
        template: Option<&PresetSource>,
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
                Some(PresetSource::File(p)) => std::fs::read_to_string(p).ok(),
                Some(PresetSource::Builtin(n)) => Preset::builtin_text(n).map(str::to_owned),
                None => None,
            });
        super::save::save_preset(preset, &path, text.as_deref())
            .map(|()| path.clone())
            .map_err(|e| format!("{}: {e}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_dir_honours_the_override() {
        assert_eq!(
            presets_dir_in(Some("/tmp/gs-test-config".into())).unwrap(),
            PathBuf::from("/tmp/gs-test-config/presets")
        );
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("mine.toml"), "version = 1\n").unwrap();
        std::fs::write(dir.path().join("notes.txt"), "x").unwrap();
        let list = list_presets(Some(dir.path()));
        assert!(list.contains(&PresetSource::Builtin("default".into())));
        assert_eq!(
            list.last(),
            Some(&PresetSource::File(dir.path().join("mine.toml")))
        );
        assert_eq!(list.len(), builtin_names().len() + 1);
    }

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

    #[test]
    fn the_default_preset_computes_a_response() {
        let cancel = AtomicBool::new(false);
        let r = compute_response(&Preset::default(), &StiffnessCache::new(), &cancel, &|_| {})
            .unwrap()
            .unwrap();
        assert!(!r.trace.is_empty() && !r.poincare.is_empty() && !r.spectrum.is_empty());
        cancel.store(true, Ordering::Relaxed);
        assert_eq!(
            compute_response(&Preset::default(), &StiffnessCache::new(), &cancel, &|_| {}),
            Ok(None)
        );
    }
}
