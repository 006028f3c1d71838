//! The simulation feature: the live response of the current operating point,
//! recomputed in the background after every change (latest wins), and its
//! panels, one file each: the trace, the Poincaré section (or phase plane),
//! the spectrum, the regime panel and the physics line.

pub mod physics;
pub mod poincare;
pub mod regime;
pub mod spectrum;
pub mod trace;
pub mod view_model;
pub mod worker;

use gearscope::preset::Preset;

use super::job::{Command, Job, JobMsg};
use view_model::Response;

/// The simulation's job state: the shown response and the newest run.
pub type SimState = Job<Response>;

/// What the simulation worker posts: progress fractions, then the response.
pub type SimMsg = JobMsg<f64, Box<Response>>;

/// One simulation to run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimJob {
    /// The preset to simulate.
    pub preset: Preset,
}

/// Simulate `preset` (latest wins): the command for the runtime.
pub fn resimulate(sim: &mut SimState, preset: &Preset) -> Command<SimJob> {
    sim.start(SimJob {
        preset: preset.clone(),
    })
}
