//! One simulation from the CLI: the work budget checked up front, and a
//! progress bar on a terminal when the run is estimated to take more than
//! about a second.

use std::io::IsTerminal;

use gearscope::budget;
use gearscope::physical::Model;
use gearscope::simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};
use indicatif::{ProgressBar, ProgressStyle};

use super::CliError;

/// Estimated seconds above which a progress bar is shown.
const SHOW_AFTER_S: f64 = 1.0;

/// Run `model` with `settings` within `max_steps` estimated solver steps;
/// bad parameters and an over-budget run are input errors.
pub fn run_simulation(
    model: &Model,
    settings: &SimulationSettings,
    max_steps: i64,
) -> Result<Simulation, CliError> {
    let estimate = budget::check(&model.params, settings, max_steps).map_err(CliError::input)?;
    let bar = (std::io::stderr().is_terminal() && estimate.seconds > SHOW_AFTER_S).then(|| {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} simulating [{bar:40}] {percent}% {elapsed} (eta {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b
    });
    let progress = |f: f64| {
        if let Some(b) = &bar {
            b.set_position((f.clamp(0.0, 1.0) * 1000.0).round() as u64);
        }
    };
    let control = Control {
        cancel: None,
        progress: Some(&progress),
    };
    let result = simulate(&model.params, settings, &control);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    result.map_err(|e| match e {
        SimulationError::Param(_) | SimulationError::Setting { .. } => CliError::input(e),
        other => CliError::failure(other),
    })
}
