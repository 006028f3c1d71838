//! The export's background job: a new folder, then the view's files (see
//! the module docs of [`super`]). The charts' figure is the CLI's, of the
//! preset simulated again in full (the screen keeps a thinned copy); the
//! bifurcation figure is drawn from the sweep on screen.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use gearscope::atomic_write::write_atomic;
use gearscope::physical::StiffnessCache;
use gearscope::simulate::{Control, SimulationSettings, simulate};

use super::{ExportJob, ExportReport, ExportView, folder_stem, stamp};
use crate::tui::job::{JobCtx, Task, cached_model};

/// The folder exports go into: `$GEARSCOPE_EXPORT_DIR`, else the working
/// directory.
pub fn export_base() -> Result<PathBuf, String> {
    match std::env::var_os("GEARSCOPE_EXPORT_DIR") {
        Some(d) if !d.is_empty() => Ok(PathBuf::from(d)),
        _ => std::env::current_dir().map_err(|e| format!("the working directory: {e}")),
    }
}

/// A new folder `<base>/<stem>-<stamp>` (`-2`, `-3`, … when taken).
fn new_folder(base: &Path, stem: &str, stamp: &str) -> Result<PathBuf, String> {
    for n in 1..100 {
        let name = if n == 1 {
            format!("{stem}-{stamp}")
        } else {
            format!("{stem}-{stamp}-{n}")
        };
        let dir = base.join(name);
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(format!("cannot create {}: {e}", dir.display())),
        }
    }
    Err(format!("{}: too many exports this second", base.display()))
}

/// Rows as CSV text, with a header.
fn csv_text(header: &[&str], rows: impl Iterator<Item = Vec<String>>) -> Result<String, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(|e| e.to_string())?;
    for r in rows {
        w.write_record(&r).map_err(|e| e.to_string())?;
    }
    let bytes = w.into_inner().map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}

/// A number as the CSV files write it (shortest round-trip; empty when missing).
fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// A file to write: its name in the export folder and its bytes.
pub type NamedFile = (String, Vec<u8>);

/// The files of an export, and why a PNG is missing (if it is).
#[derive(Debug, Default)]
pub struct Files {
    /// (name, bytes), in the order written.
    pub files: Vec<NamedFile>,
    /// Why the figure has no PNG: this build or this system cannot render one.
    pub no_png: Option<String>,
}

impl Files {
    /// The figure `text` as `<stem>.svg` and, when it renders, `<stem>.png`.
    fn figure(&mut self, stem: &str, text: String) {
        let png = gearscope::png::svg_to_png(&text);
        self.files.push((format!("{stem}.svg"), text.into_bytes()));
        match png {
            Ok(png) => self.files.push((format!("{stem}.png"), png)),
            Err(e) => self.no_png = Some(e.to_string()),
        }
    }

    fn push(&mut self, name: &str, text: String) {
        self.files.push((name.to_string(), text.into_bytes()));
    }
}

/// The files of `job`, the full simulation run with `cache` and cancelled
/// by `cancel`; `Ok(None)` when cancelled.
pub fn files(
    job: &ExportJob,
    cache: &StiffnessCache,
    cancel: &AtomicBool,
) -> Result<Option<Files>, String> {
    let mut out = Files::default();
    match &job.view {
        ExportView::Charts { dense } => {
            let Some(model) = cached_model(&job.preset, cache, cancel)? else {
                return Ok(None);
            };
            let settings = SimulationSettings::from_preset(&job.preset);
            let control = Control {
                cancel: Some(cancel),
                progress: None,
            };
            let sim = match simulate(&model.params, &settings, &control) {
                Ok(s) => s,
                Err(e) if e.is_cancelled() => return Ok(None),
                Err(e) => return Err(e.to_string()),
            };
            out.figure(
                "simulation",
                crate::cli::figures::simulation(&sim, &job.name),
            );
            let period = sim.params.period();
            let t = &sim.trace;
            let trace = csv_text(
                &["tau_periods", "x", "v"],
                t.tau
                    .iter()
                    .zip(&t.x)
                    .zip(&t.v)
                    .map(|((a, x), v)| vec![num(a / period), num(*x), num(*v)]),
            )?;
            out.push("trace.csv", trace);
            let points: Vec<(f64, f64)> = match dense {
                Some(d) => d.clone(),
                None => sim.poincare.iter().map(|p| (p[0], p[1])).collect(),
            };
            let poincare = csv_text(
                &["x", "v"],
                points.iter().map(|(x, v)| vec![num(*x), num(*v)]),
            )?;
            out.push("poincare.csv", poincare);
            let s = &sim.spectrum;
            let spectrum = csv_text(
                &["f_over_fmesh", "amplitude"],
                s.frequency
                    .iter()
                    .zip(&s.amplitude)
                    .map(|(f, a)| vec![num(*f), num(*a)]),
            )?;
            out.push("spectrum.csv", spectrum);
        }
        ExportView::Bifurcation { sweep, value } => {
            let fig = crate::cli::figures::bifurcation(sweep, &job.name, Some(*value));
            out.figure("bifurcation", fig);
            let rows = sweep.points.iter().flat_map(|p| {
                p.poincare_x.iter().map(move |x| {
                    vec![
                        p.direction.as_str().to_string(),
                        num(p.value),
                        p.regime.kind.as_str().to_string(),
                        p.regime
                            .evidence
                            .period
                            .map_or(String::new(), |n| n.to_string()),
                        num(*x),
                    ]
                })
            });
            let text = csv_text(
                &["direction", "value", "regime", "period", "poincare_x"],
                rows,
            )?;
            out.push("bifurcation.csv", text);
        }
        ExportView::Map { cells, keys } => {
            let header = [
                keys[0].as_str(),
                keys[1].as_str(),
                "regime",
                "period",
                "lyapunov",
                "zero_one_k",
                "impact",
                "dead_zone_fraction",
            ];
            let opt = |v: Option<f64>| v.map_or(String::new(), num);
            let rows = cells.iter().map(|c| {
                vec![
                    num(c.x),
                    num(c.y),
                    c.regime.as_str().to_string(),
                    c.period.map_or(String::new(), |p| p.to_string()),
                    opt(c.lyapunov),
                    opt(c.zero_one_k),
                    c.impact.as_str().to_string(),
                    num(c.dead_zone_fraction),
                ]
            });
            out.push("map.csv", csv_text(&header, rows)?);
        }
    }
    let mut preset = job.preset.clone();
    preset.name = job.name.clone();
    out.push("preset.toml", preset.to_toml_string());
    Ok(Some(out))
}

/// Write `job` into a new folder under `base` named with `secs` (Unix time).
pub fn export(
    job: &ExportJob,
    base: &Path,
    secs: u64,
    cache: &StiffnessCache,
    cancel: &AtomicBool,
) -> Result<Option<ExportReport>, String> {
    let Some(Files { files, no_png }) = files(job, cache, cancel)? else {
        return Ok(None);
    };
    let dir = new_folder(base, &folder_stem(&job.name), &stamp(secs))?;
    let mut names = Vec::new();
    for (name, bytes) in files {
        let path = dir.join(&name);
        write_atomic(&path, &bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        names.push(name);
    }
    Ok(Some(ExportReport {
        dir,
        files: names,
        no_png,
    }))
}

impl Task for ExportJob {
    type Update = f64;
    type Output = Box<ExportReport>;
    const THREAD: &'static str = "gearscope-export";

    fn run(&self, ctx: &JobCtx<'_, f64>) -> Result<Option<Box<ExportReport>>, String> {
        let base = match &self.base {
            Some(b) => b.clone(),
            None => export_base()?,
        };
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        export(self, &base, secs, ctx.cache, ctx.cancel).map(|r| r.map(Box::new))
    }
}
