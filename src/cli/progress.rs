//! Progress bars of the CLI's runs, and one simulation from the CLI: the
//! work budget and the memory of the records checked up front, and a
//! progress bar on a terminal when the run is estimated to take more than
//! about a second. A refusal over the budget names first the `--set` keys
//! that put the run there (those whose preset value would make it fit).

use std::io::IsTerminal;

use gearscope::budget;
use gearscope::physical::Model;
use gearscope::simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};
use indicatif::{ProgressBar, ProgressStyle};

use super::{CliError, Common};
use gearscope::numfmt::msg_num;
use gearscope::preset::Preset;

/// The most memory a simulation's records and output may be estimated to
/// take, bytes (4 GiB).
pub const MAX_RECORD_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

/// Bytes per recorded sample: x (8), its spectrum (complex FFT buffer and
/// amplitude, 24) and the spectrum's output text (40).
const BYTES_PER_RECORDED: f64 = 72.0;
/// Bytes per trace sample: τ, x, x′ (24) and their output text (60).
const BYTES_PER_TRACED: f64 = 84.0;

/// An up-front estimate of the memory of one simulation's records and their
/// output, bytes (an order of magnitude: 5.4 GB were measured for the 6.4 GB
/// this gives at 10⁴ recorded and traced periods of 4096 samples).
pub fn record_bytes(s: &SimulationSettings) -> f64 {
    let spp = s.samples_per_period as f64;
    let recorded = s.recorded_periods as f64 * spp;
    let traced = s.trace_periods.min(s.recorded_periods) as f64 * spp;
    recorded * BYTES_PER_RECORDED + traced * BYTES_PER_TRACED
}

/// Refuse a simulation whose records would not fit in [`MAX_RECORD_BYTES`],
/// naming the keys that size them.
pub fn check_memory(s: &SimulationSettings) -> Result<(), CliError> {
    let bytes = record_bytes(s);
    if bytes <= MAX_RECORD_BYTES {
        return Ok(());
    }
    let gb = |b: f64| format!("{} GB", gearscope::numfmt::sig(b / 1e9, 2));
    Err(CliError::Input(format!(
        "this simulation would hold about {} of samples (solver.recorded_periods = {} and solver.trace_periods = {} at solver.samples_per_period = {}), above the memory limit of {}: lower one of these keys",
        gb(bytes),
        s.recorded_periods,
        s.trace_periods,
        s.samples_per_period,
        gb(MAX_RECORD_BYTES)
    )))
}

/// The estimated solver steps of one simulation of `p` (the trace cut to one
/// period when `sweep`), or `None` when `p` has no model.
fn steps_of(common: &Common, p: &Preset, sweep: bool) -> Option<f64> {
    let model = common.model(p).ok()?;
    let mut settings = SimulationSettings::from_preset(p);
    if sweep {
        settings.trace_periods = 1;
    }
    Some(budget::estimate(&model.params, &settings).steps)
}

/// An over-budget refusal of `p`, led by the `--set` keys without which
/// (the preset's own value, or none) the run would fit; `sweep` is the swept
/// key and value the refusal is at.
fn over_budget(
    common: &Common,
    p: &Preset,
    sweep: Option<(&str, f64)>,
    e: &budget::OverBudget,
) -> String {
    let mut blamed: Vec<String> = Vec::new();
    let base = super::load_preset(&common.preset).ok();
    for k in common.set_keys() {
        let Some(base) = &base else { break };
        if blamed.iter().any(|b| b.starts_with(&format!("{k} ="))) {
            continue;
        }
        // The preset with every other assignment (and the swept value).
        let mut q = base.clone();
        let mut others = common
            .set
            .iter()
            .filter(|a| a.split_once('=').is_none_or(|(key, _)| key.trim() != k));
        let applied = others.try_fold((), |(), a| q.apply_assignment(a));
        if applied.is_err() || sweep.is_some_and(|(key, v)| q.set_f64(key, v).is_err()) {
            continue;
        }
        if steps_of(common, &q, sweep.is_some()).is_some_and(|s| s <= q.solver.max_steps as f64) {
            let shown = |x: &Preset| x.get_f64(&k).map_or("none".into(), msg_num);
            blamed.push(format!(
                "{k} = {} (the preset has {})",
                shown(p),
                shown(base)
            ));
        }
    }
    if blamed.is_empty() {
        e.to_string()
    } else {
        format!("{} makes the run too long: {e}", blamed.join(" and "))
    }
}

/// Refuse a simulation of `p` (the model `model` of it) over its work budget
/// `solver.max_steps` or the memory limit, naming the keys to change.
pub fn check_simulation(
    common: &Common,
    p: &Preset,
    model: &Model,
    settings: &SimulationSettings,
) -> Result<(), CliError> {
    check_memory(settings)?;
    budget::check(&model.params, settings, p.solver.max_steps)
        .map(|_| ())
        .map_err(|e| CliError::Input(over_budget(common, p, None, &e)))
}

/// Estimated seconds above which a progress bar is shown.
const SHOW_AFTER_S: f64 = 1.0;

/// Bar of a run counted in items (a sweep's values, the reproduction's runs).
pub const COUNT_TEMPLATE: &str = "{spinner} {msg} [{bar:40}] {pos}/{len} {elapsed} (eta {eta})";

/// An indicatif bar of `total` steps drawn with `template` and `msg` when
/// stderr is a terminal; `None` otherwise.
pub fn terminal_bar(total: u64, template: &str, msg: String) -> Option<ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(total);
        b.set_style(
            ProgressStyle::with_template(template)
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        b.set_message(msg);
        b
    })
}

/// Run `f` with a [`Control`] whose progress (the fraction done) moves `bar`
/// over its length; the bar is cleared afterwards.
pub fn with_bar<T>(bar: Option<ProgressBar>, f: impl FnOnce(&Control) -> T) -> T {
    let progress = |x: f64| {
        if let Some(b) = &bar {
            let len = b.length().unwrap_or(0) as f64;
            b.set_position((x.clamp(0.0, 1.0) * len).round() as u64);
        }
    };
    let control = Control {
        cancel: None,
        progress: Some(&progress),
    };
    let result = f(&control);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    result
}

/// Run `model` with `settings` within `max_steps` estimated solver steps;
/// bad parameters and an over-budget run are input errors.
pub fn run_simulation(
    model: &Model,
    settings: &SimulationSettings,
    max_steps: i64,
) -> Result<Simulation, CliError> {
    let estimate = budget::check(&model.params, settings, max_steps).map_err(CliError::input)?;
    let bar = (estimate.seconds > SHOW_AFTER_S)
        .then(|| {
            terminal_bar(
                1000,
                "{spinner} simulating [{bar:40}] {percent}% {elapsed} (eta {eta})",
                String::new(),
            )
        })
        .flatten();
    let result = with_bar(bar, |control| simulate(&model.params, settings, control));
    result.map_err(|e| match e {
        SimulationError::Param(_) | SimulationError::Setting { .. } => CliError::input(e),
        other => CliError::failure(other),
    })
}

/// Refuse a sweep one of whose end points is over the work budget (each
/// value is one simulation; the ends bound the sweep's slowest point for the
/// usual monotone keys such as speed and damping). Returns the estimated
/// steps of each end that has a model.
pub fn check_sweep_budget(
    common: &Common,
    preset: &Preset,
    key: &str,
    ends: [f64; 2],
) -> Result<Vec<f64>, CliError> {
    let mut steps = Vec::new();
    for v in ends {
        let mut p = preset.clone();
        if p.set_f64(key, v).is_err() {
            continue; // The sweep itself reports a bad value.
        }
        let Ok(model) = common.model(&p) else {
            continue;
        };
        let mut settings = SimulationSettings::from_preset(&p);
        settings.trace_periods = 1;
        let e = budget::check(&model.params, &settings, p.solver.max_steps).map_err(|e| {
            CliError::Input(format!(
                "at {key} = {}: {}",
                msg_num(v),
                over_budget(common, &p, Some((key, v)), &e)
            ))
        })?;
        steps.push(e.steps);
    }
    Ok(steps)
}

/// Run `work` with a spinner and the elapsed time on stderr when it is a
/// terminal and the work lasts longer than about a second (the stiffness
/// curve and the FE check report no fraction done; the spinner shows that
/// they are running and for how long).
pub fn with_spinner<T>(what: &str, work: impl FnOnce() -> T) -> T {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};
    if !std::io::stderr().is_terminal() {
        return work();
    }
    let done = AtomicBool::new(false);
    std::thread::scope(|scope| {
        scope.spawn(|| {
            let start = Instant::now();
            // Quick runs print nothing.
            while start.elapsed().as_secs_f64() < SHOW_AFTER_S {
                if done.load(Ordering::Relaxed) {
                    return;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            let bar = ProgressBar::new_spinner().with_elapsed(start.elapsed());
            bar.set_style(
                ProgressStyle::with_template("{spinner} {msg} {elapsed}")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            bar.set_message(what.to_string());
            bar.enable_steady_tick(Duration::from_millis(120));
            while !done.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(50));
            }
            bar.finish_and_clear();
        });
        let out = work();
        done.store(true, Ordering::Relaxed);
        out
    })
}
