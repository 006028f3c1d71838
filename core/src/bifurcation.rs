//! Bifurcation sweeps: one preset key stepped over a range, each value seeded
//! from the previous value's final state (continuation), up, down or both.
//!
//! Conventions:
//! - `key` is any numeric preset key (`operating.speed_rpm`,
//!   `dimensionless.omega`, …); values are `from + i (to − from)/(steps − 1)`.
//! - `up` runs from the smaller to the larger value, `down` the reverse; `both`
//!   runs each direction on its own continuation, so hysteresis shows up as
//!   different branches.
//! - Work is split over the rayon pool: with `both`, the two directions run in
//!   parallel, each one unbroken continuation; a single direction (unless
//!   `parallel` is false: `--sequential`) is cut into contiguous segments of
//!   [`SEGMENT`] values, each a continuation of its own that starts from the
//!   static equilibrium. The segmentation depends only on the number of
//!   values, so results are the same on any number of cores. The points are returned in
//!   sweep order (all `up` points ascending, then all `down` points descending).

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::Regime;
use crate::model::{Model, ModelError, StiffnessCache};
use crate::preset::{KeyKind, Preset, PresetError, key_spec};
use crate::simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};
use crate::stiffness::quadrature::Guard;

/// Values per continuation segment of a single-direction parallel sweep.
pub const SEGMENT: usize = 20;

pub use crate::sweep_axis::{Direction, MAX_STEPS};

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Dotted preset key.
    pub key: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 2).
    pub steps: usize,
    /// Direction(s).
    pub direction: Direction,
    /// Split a single-direction sweep over the thread pool.
    pub parallel: bool,
}

/// One value of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Parameter value.
    pub value: f64,
    /// `up` or `down`.
    pub direction: Direction,
    /// Regime at this value.
    pub regime: Regime,
    /// x of the Poincaré points.
    pub poincare_x: Vec<f64>,
}

/// A finished sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// The swept key.
    pub param: String,
    /// Points in sweep order.
    pub points: Vec<SweepPoint>,
    /// Total accepted solver steps.
    pub steps: u64,
    /// Total right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Things the user should know (integer values rounded, …).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// Why a sweep failed.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The key or a value is not allowed.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// `steps` too small.
    #[error("--steps = {0} is not allowed: expected an integer in [2, 100000]")]
    Steps(usize),
    /// The key is not a number.
    #[error("--param {0} is not a numeric preset key")]
    NotNumeric(String),
    /// The preset's `[dimensionless]` table overrides the only parameter the
    /// key derives.
    #[error(
        "--param {key} does not reach the equation of this preset: its [dimensionless] {parameter} = {value} overrides what {key} derives; sweep dimensionless.{parameter} instead, or remove the override"
    )]
    Overridden {
        /// Key.
        key: String,
        /// The overriding parameter.
        parameter: &'static str,
        /// Its value.
        value: f64,
    },
    /// The physical model could not be built.
    #[error("{key} = {value}: {source}")]
    Model {
        /// Key.
        key: String,
        /// Value.
        value: f64,
        /// Cause.
        #[source]
        source: ModelError,
    },
    /// A simulation failed.
    #[error("{key} = {value}: {source}")]
    Simulation {
        /// Key.
        key: String,
        /// Value.
        value: f64,
        /// Cause.
        #[source]
        source: SimulationError,
    },
}

impl SweepError {
    /// Whether the sweep was cancelled.
    pub fn is_cancelled(&self) -> bool {
        matches!(self, SweepError::Simulation { source, .. } if source.is_cancelled())
    }
}

/// The values of a sweep, ascending.
pub fn values(from: f64, to: f64, steps: usize) -> Vec<f64> {
    let (lo, hi) = if from <= to { (from, to) } else { (to, from) };
    (0..steps)
        .map(|i| {
            if i + 1 == steps {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (steps - 1) as f64
            }
        })
        .collect()
}

/// Cancellation flag, progress callback and stiffness cache of a sweep.
#[derive(Default)]
pub struct SweepControl<'a> {
    /// Set to true to stop as soon as possible.
    pub cancel: Option<&'a AtomicBool>,
    /// Called with the fraction of values done, in [0, 1].
    pub progress: Option<&'a (dyn Fn(f64) + Sync)>,
    /// Mesh stiffnesses to reuse across the models of the sweep's values (and
    /// across sweeps: a map's rows); a sweep without one keeps its own.
    pub stiffness: Option<&'a StiffnessCache>,
}

impl<'a> From<&Control<'a>> for SweepControl<'a> {
    /// A sweep with the cancel flag and progress of a simulation's control,
    /// and a stiffness cache of its own.
    fn from(c: &Control<'a>) -> Self {
        SweepControl {
            cancel: c.cancel,
            progress: c.progress,
            stiffness: None,
        }
    }
}

/// Points, accepted steps and RHS evaluations of one continuation segment.
type SegmentResult = Result<(Vec<SweepPoint>, u64, u64), SweepError>;

/// Run a sweep of `spec` on `preset`.
pub fn sweep(
    preset: &Preset,
    spec: &SweepSpec,
    control: &SweepControl,
) -> Result<Sweep, SweepError> {
    sweep_with(preset, spec, true, control)
}

/// [`sweep`] with the simulations' early stop on periodic orbits on or off
/// ([`SimulationSettings::early_stop`]; off = the full brute-force record).
pub fn sweep_with(
    preset: &Preset,
    spec: &SweepSpec,
    early_stop: bool,
    control: &SweepControl,
) -> Result<Sweep, SweepError> {
    let (vals, note) = checked_values(preset, spec)?;
    let jobs = segments(&vals, spec);
    let own_cache = StiffnessCache::new();
    let runner = SegmentRunner {
        preset,
        spec,
        early_stop,
        control,
        cache: control.stiffness.unwrap_or(&own_cache),
        done: AtomicUsize::new(0),
        total: jobs.iter().map(|(_, v)| v.len()).sum::<usize>() as f64,
    };
    let results = run_greedy(&jobs, |job| runner.run(job));
    let mut sweep = Sweep {
        param: spec.key.clone(),
        points: Vec::with_capacity(runner.total as usize),
        steps: 0,
        rhs_evaluations: 0,
        notes: note.into_iter().collect(),
    };
    for r in results {
        let (pts, s, e) = r?;
        sweep.points.extend(pts);
        sweep.steps += s;
        sweep.rhs_evaluations += e;
    }
    Ok(sweep)
}

/// The values of a sweep (integer keys rounded, with a note), after checking
/// the step count, that the key is numeric and that both ends are accepted.
fn checked_values(
    preset: &Preset,
    spec: &SweepSpec,
) -> Result<(Vec<f64>, Option<String>), SweepError> {
    if spec.steps < 2 || spec.steps > MAX_STEPS {
        return Err(SweepError::Steps(spec.steps));
    }
    match key_spec(&spec.key).map(|k| k.kind) {
        Some(KeyKind::Float(_)) | Some(KeyKind::Int(_)) => {}
        Some(_) => return Err(SweepError::NotNumeric(spec.key.clone())),
        None => {
            // Let `set` produce the unknown-key error with the allowed keys.
            preset.clone().set(&spec.key, &spec.from.to_string())?;
            return Err(SweepError::NotNumeric(spec.key.clone()));
        }
    }
    let (vals, note) =
        crate::preset::sweep_values(&spec.key, values(spec.from, spec.to, spec.steps));
    for v in [vals[0], vals[vals.len() - 1]] {
        preset.clone().set_f64(&spec.key, v)?;
    }
    if let Some((parameter, value)) = crate::orbit::family::overriding(preset, &spec.key) {
        return Err(SweepError::Overridden {
            key: spec.key.clone(),
            parameter,
            value,
        });
    }
    Ok((vals, note))
}

/// The continuation segments, in sweep order. `both`: one unbroken
/// continuation per direction (hysteresis needs it). One direction:
/// contiguous segments of [`SEGMENT`] values, so that the greedy schedule
/// evens out cheap periodic and expensive chaotic stretches; the segmentation
/// does not depend on the number of threads, so neither do the results.
fn segments(vals: &[f64], spec: &SweepSpec) -> Vec<(Direction, Vec<f64>)> {
    let dirs: &[Direction] = match spec.direction {
        Direction::Up => &[Direction::Up],
        Direction::Down => &[Direction::Down],
        Direction::Both => &[Direction::Up, Direction::Down],
    };
    let per_dir = if spec.parallel && dirs.len() == 1 {
        vals.len().div_ceil(SEGMENT).max(1)
    } else {
        1
    };
    let mut jobs = Vec::new();
    for &d in dirs {
        let ordered: Vec<f64> = match d {
            Direction::Down => vals.iter().rev().copied().collect(),
            _ => vals.to_vec(),
        };
        let len = ordered.len().div_ceil(per_dir);
        for chunk in ordered.chunks(len) {
            jobs.push((d, chunk.to_vec()));
        }
    }
    jobs
}

/// Runs one continuation segment: each value starts from the previous
/// value's final state.
struct SegmentRunner<'a> {
    preset: &'a Preset,
    spec: &'a SweepSpec,
    early_stop: bool,
    control: &'a SweepControl<'a>,
    cache: &'a StiffnessCache,
    /// Values done over all segments, for the progress callback.
    done: AtomicUsize,
    total: f64,
}

impl SegmentRunner<'_> {
    fn run(&self, (dir, values): &(Direction, Vec<f64>)) -> SegmentResult {
        let mut out = Vec::with_capacity(values.len());
        let mut state: Option<[f64; 2]> = None;
        let (mut steps, mut rhs) = (0, 0);
        for &value in values {
            let sim = self.point(value, state)?;
            state = Some(sim.final_state);
            steps += sim.stats.steps;
            rhs += sim.stats.rhs_evaluations;
            out.push(SweepPoint {
                value,
                direction: *dir,
                regime: sim.regime,
                poincare_x: sim.poincare.iter().map(|q| q[0]).collect(),
            });
            let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(f) = self.control.progress {
                f(n as f64 / self.total);
            }
        }
        Ok((out, steps, rhs))
    }

    /// The simulation at `value`, started from `state` (the static
    /// equilibrium when `None`).
    fn point(&self, value: f64, state: Option<[f64; 2]>) -> Result<Simulation, SweepError> {
        let key = &self.spec.key;
        let mut p = self.preset.clone();
        p.set_f64(key, value)?;
        let guard = Guard {
            cancel: self.control.cancel,
            ..Guard::default()
        };
        let model = Model::from_preset_cached(&p, guard, Some(self.cache)).map_err(|source| {
            SweepError::Model {
                key: key.clone(),
                value,
                source,
            }
        })?;
        let mut settings = SimulationSettings::from_preset(&p);
        settings.initial = state;
        settings.trace_periods = 1;
        settings.early_stop = self.early_stop;
        let inner = Control {
            cancel: self.control.cancel,
            ..Control::default()
        };
        simulate(&model.params, &settings, &inner).map_err(|source| SweepError::Simulation {
            key: key.clone(),
            value,
            source,
        })
    }
}

/// Run `jobs` on the rayon pool, each worker taking the next job in order: a
/// greedy schedule that keeps both cores busy to the end (rayon's halving
/// split of the list leaves one thread idle when the halves cost
/// differently). The results are in job order.
fn run_greedy(
    jobs: &[(Direction, Vec<f64>)],
    run: impl Fn(&(Direction, Vec<f64>)) -> SegmentResult + Sync,
) -> Vec<SegmentResult> {
    if jobs.len() <= 1 {
        return jobs.iter().map(run).collect();
    }
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<SegmentResult>>> = jobs.iter().map(|_| Mutex::new(None)).collect();
    let workers = rayon::current_num_threads().clamp(1, jobs.len());
    (0..workers).into_par_iter().for_each(|_| {
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= jobs.len() {
                break;
            }
            let r = run(&jobs[i]);
            if let Ok(mut slot) = slots[i].lock() {
                *slot = Some(r);
            }
        }
    });
    slots
        .into_iter()
        .map(|m| {
            m.into_inner()
                .ok()
                .flatten()
                .expect("every segment is run exactly once")
        })
        .collect()
}
