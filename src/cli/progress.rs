//! Progress bars of the CLI's runs, and one simulation from the CLI: the
//! work budget checked up front, and a progress bar on a terminal when the
//! run is estimated to take more than about a second.

use std::io::IsTerminal;

use gearscope::budget;
use gearscope::physical::Model;
use gearscope::simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};
use indicatif::{ProgressBar, ProgressStyle};

use super::CliError;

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
/// usual monotone keys such as speed and damping).
pub fn check_sweep_budget(
    preset: &gearscope::preset::Preset,
    key: &str,
    ends: [f64; 2],
) -> Result<(), CliError> {
    for v in ends {
        let mut p = preset.clone();
        if p.set_f64(key, v).is_err() {
            continue; // The sweep itself reports a bad value.
        }
        let Ok(model) = Model::from_preset(&p) else {
            continue;
        };
        let mut settings = SimulationSettings::from_preset(&p);
        settings.trace_periods = 1;
        budget::check(&model.params, &settings, p.solver.max_steps).map_err(|e| {
            CliError::Input(format!("at {key} = {}: {e}", gearscope::numfmt::msg_num(v)))
        })?;
    }
    Ok(())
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
