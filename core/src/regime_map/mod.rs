//! Two-parameter regime maps: a grid over two preset keys `x` × `y`, each row
//! (one `y` value) a continuation along `x` — a [`crate::bifurcation`] sweep
//! — so that every cell starts from its neighbour's final state.
//!
//! # Conventions
//!
//! * Axis values are those of [`crate::bifurcation::values`]: ascending,
//!   `lo + (hi − lo)·i/(n − 1)` with the last one exactly `hi`; a `y` axis of
//!   one value holds `from` (which must equal `to`). `ix`, `iy` index these
//!   ascending values.
//! * Row `iy` is one unbroken sweep of `x` at `y = y[iy]` with
//!   `parallel = false`; `up` runs ascending x from the static equilibrium,
//!   `down` descending, `both` each of them. So a `1 × N` map is exactly
//!   `bifurcate --sequential` over the same line, and coexisting attractors
//!   show as cells whose `up` and `down` verdicts differ.
//! * Cell order within a row is the sweep's (all `up` cells ascending, then
//!   all `down` cells descending); rows are in ascending `iy`.
//! * Rows are independent tasks: they run in parallel (a greedy schedule over
//!   the rayon pool), and a row's cells do not depend on which thread, shard
//!   or process computed it — the map is the same on any number of cores and
//!   when assembled from shards ([`part`]).
//! * Per cell: the regime verdict and its evidence (period, λ1 per unit τ,
//!   0–1 test K, impact class, dead-zone time fraction) and the mean of the
//!   Poincaré x values. Nothing else is kept, so memory grows with the number
//!   of cells only.

pub mod hash;
pub mod part;

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::analysis::{ImpactClass, RegimeKind};
use crate::bifurcation::{self, Direction, SweepControl, SweepError, SweepPoint, SweepSpec, sweep};
use crate::model::StiffnessCache;
use crate::preset::{KeyKind, Preset, PresetError, key_spec};

pub use crate::sweep_axis::MAX_AXIS;

/// Which axis a message is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AxisName {
    /// The continuation axis.
    X,
    /// The row axis.
    Y,
}

impl std::fmt::Display for AxisName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            AxisName::X => "x",
            AxisName::Y => "y",
        })
    }
}

/// One axis of a map: a numeric preset key and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Dotted preset key.
    pub key: String,
    /// First value of the range as given.
    pub from: f64,
    /// Last value of the range as given.
    pub to: f64,
    /// Number of values.
    pub n: usize,
}

impl Axis {
    /// The axis values, ascending.
    pub fn values(&self) -> Vec<f64> {
        if self.n == 1 {
            vec![self.from]
        } else {
            bifurcation::values(self.from, self.to, self.n)
        }
    }
}

/// The direction(s) of the row continuations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Branch {
    /// Ascending x.
    Up,
    /// Descending x.
    Down,
    /// Both, each its own continuation.
    Both,
}

impl Branch {
    /// `up`, `down` or `both`.
    pub fn as_str(self) -> &'static str {
        self.direction().as_str()
    }

    /// The sweep direction.
    pub fn direction(self) -> Direction {
        match self {
            Branch::Up => Direction::Up,
            Branch::Down => Direction::Down,
            Branch::Both => Direction::Both,
        }
    }

    /// Cells per x value (2 for `both`).
    pub fn multiplicity(self) -> usize {
        if self == Branch::Both { 2 } else { 1 }
    }
}

/// What to map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapSpec {
    /// The continuation axis.
    pub x: Axis,
    /// The row axis.
    pub y: Axis,
    /// Row direction(s).
    pub direction: Branch,
}

impl MapSpec {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.y.n
    }

    /// Number of cells (x values × y values × directions).
    pub fn cells(&self) -> usize {
        self.x.n * self.y.n * self.direction.multiplicity()
    }
}

/// One cell: one (x, y, direction) and its regime evidence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Index of x (ascending).
    pub ix: usize,
    /// Index of y (ascending).
    pub iy: usize,
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// `up` or `down`.
    pub direction: Branch,
    /// Regime verdict.
    pub regime: RegimeKind,
    /// Detected period of the Poincaré points, mesh periods.
    pub period: Option<usize>,
    /// Largest Lyapunov exponent, per unit τ.
    pub lyapunov: Option<f64>,
    /// 0–1 test K.
    pub zero_one_k: Option<f64>,
    /// Which flanks the motion touches.
    pub impact: ImpactClass,
    /// Fraction of the recorded time inside the dead zone.
    pub dead_zone_fraction: f64,
    /// Mean of the Poincaré x values (None if there were none).
    pub poincare_x_mean: Option<f64>,
}

/// Solver work of one row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RowStats {
    /// Row index.
    pub iy: usize,
    /// Accepted solver steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
}

/// One computed row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Work done.
    pub stats: RowStats,
    /// Cells in sweep order.
    pub cells: Vec<Cell>,
}

/// Why a map could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// A key or value the preset refuses.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// The key is not a number.
    #[error("{axis} axis: {key} is not a numeric preset key")]
    NotNumeric {
        /// Axis.
        axis: AxisName,
        /// Key.
        key: String,
    },
    /// The preset's `[dimensionless]` table overrides the only parameter the
    /// axis key derives.
    #[error(
        "{axis} axis: {key} does not reach the equation of this preset: its [dimensionless] {parameter} = {value} overrides what {key} derives; map dimensionless.{parameter} instead, or remove the override"
    )]
    Overridden {
        /// Axis.
        axis: AxisName,
        /// Key.
        key: String,
        /// The overriding parameter.
        parameter: &'static str,
        /// Its value.
        value: f64,
    },
    /// Both axes on one key.
    #[error("the x and y axes are both {key}: choose two different keys")]
    SameKey {
        /// Key.
        key: String,
    },
    /// Two keys that set the same parameter of the equation.
    #[error(
        "the x axis {x} and the y axis {y} both set the dimensionless parameter {parameter} (dimensionless.{parameter} overrides the value the other key derives): choose two independent keys"
    )]
    SameParameter {
        /// x key.
        x: String,
        /// y key.
        y: String,
        /// The parameter both set.
        parameter: &'static str,
    },
    /// Number of values out of range.
    #[error(
        "{axis} axis ({key}): the number of values {n} is not allowed: expected an integer in [{min}, {max}]"
    )]
    Size {
        /// Axis.
        axis: AxisName,
        /// Key.
        key: String,
        /// Given number.
        n: i64,
        /// Smallest allowed.
        min: usize,
        /// Largest allowed.
        max: usize,
    },
    /// A range bound is not finite.
    #[error("{axis} axis ({key}): the range {from}:{to} must have finite bounds")]
    NotFinite {
        /// Axis.
        axis: AxisName,
        /// Key.
        key: String,
        /// First bound.
        from: f64,
        /// Second bound.
        to: f64,
    },
    /// An empty range (`from = to` with several values, or one value with `from ≠ to`).
    #[error(
        "{axis} axis ({key}): the range {from}:{to} with {n} values is empty: expected from ≠ to for several values, from = to for one"
    )]
    EmptyRange {
        /// Axis.
        axis: AxisName,
        /// Key.
        key: String,
        /// First bound.
        from: f64,
        /// Second bound.
        to: f64,
        /// Number of values.
        n: usize,
    },
    /// A value of an integer key that is not an integer.
    #[error(
        "{axis} axis ({key}): the value {value} is not an integer (choose a range with integer steps)"
    )]
    NotInteger {
        /// Axis.
        axis: AxisName,
        /// Key.
        key: String,
        /// Offending value.
        value: f64,
    },
    /// A row failed.
    #[error("row {iy} ({key} = {y}): {source}")]
    Row {
        /// Row index.
        iy: usize,
        /// y key.
        key: String,
        /// y value.
        y: f64,
        /// Cause.
        #[source]
        source: Box<SweepError>,
    },
    /// The computation was cancelled.
    #[error("cancelled")]
    Cancelled,
}

impl MapError {
    /// Whether the computation was cancelled.
    pub fn is_cancelled(&self) -> bool {
        match self {
            MapError::Cancelled => true,
            MapError::Row { source, .. } => source.is_cancelled(),
            _ => false,
        }
    }

    /// Whether this is a failure of the computation (not of the input).
    pub fn is_computation(&self) -> bool {
        matches!(self, MapError::Row { .. } | MapError::Cancelled)
    }
}

/// Check an axis: numeric key, size, finite and non-empty range, every value
/// accepted by the preset.
fn check_axis(preset: &Preset, axis: &Axis, name: AxisName, n: i64) -> Result<(), MapError> {
    let min = if name == AxisName::X { 2 } else { 1 };
    let kind = match key_spec(&axis.key).map(|k| k.kind) {
        Some(k @ (KeyKind::Float(_) | KeyKind::Int(_))) => k,
        Some(_) => {
            return Err(MapError::NotNumeric {
                axis: name,
                key: axis.key.clone(),
            });
        }
        None => {
            // `set` names the unknown key and the allowed ones.
            preset.clone().set(&axis.key, "0")?;
            return Err(MapError::NotNumeric {
                axis: name,
                key: axis.key.clone(),
            });
        }
    };
    if n < min as i64 || n > MAX_AXIS as i64 {
        return Err(MapError::Size {
            axis: name,
            key: axis.key.clone(),
            n,
            min,
            max: MAX_AXIS,
        });
    }
    if !(axis.from.is_finite() && axis.to.is_finite()) {
        return Err(MapError::NotFinite {
            axis: name,
            key: axis.key.clone(),
            from: axis.from,
            to: axis.to,
        });
    }
    if (axis.n > 1) == (axis.from == axis.to) {
        return Err(MapError::EmptyRange {
            axis: name,
            key: axis.key.clone(),
            from: axis.from,
            to: axis.to,
            n: axis.n,
        });
    }
    let values = axis.values();
    if let KeyKind::Int(_) = kind
        && let Some(&value) = values.iter().find(|v| v.fract() != 0.0)
    {
        return Err(MapError::NotInteger {
            axis: name,
            key: axis.key.clone(),
            value,
        });
    }
    for v in [values[0], values[values.len() - 1]] {
        preset.clone().set_f64(&axis.key, v)?;
    }
    if let Some((parameter, value)) = crate::orbit::family::overriding(preset, &axis.key) {
        return Err(MapError::Overridden {
            axis: name,
            key: axis.key.clone(),
            parameter,
            value,
        });
    }
    Ok(())
}

/// Check a map before computing it. `nx`, `ny` are the requested sizes as
/// given (possibly negative), checked before they are used as `usize`.
pub fn validate(preset: &Preset, spec: &MapSpec, nx: i64, ny: i64) -> Result<(), MapError> {
    check_axis(preset, &spec.x, AxisName::X, nx)?;
    check_axis(preset, &spec.y, AxisName::Y, ny)?;
    if spec.x.key == spec.y.key {
        return Err(MapError::SameKey {
            key: spec.x.key.clone(),
        });
    }
    if let Some(parameter) = crate::orbit::family::shared_parameter(&spec.x.key, &spec.y.key) {
        return Err(MapError::SameParameter {
            x: spec.x.key.clone(),
            y: spec.y.key.clone(),
            parameter,
        });
    }
    Ok(())
}

/// The cells of one row from its sweep points.
fn row_cells(points: Vec<SweepPoint>, nx: usize, iy: usize, y: f64) -> Vec<Cell> {
    let mut up_seen = 0;
    points
        .into_iter()
        .enumerate()
        .map(|(i, p)| {
            let (direction, ix) = match p.direction {
                Direction::Down => (Branch::Down, nx - 1 - (i - up_seen)),
                _ => {
                    up_seen += 1;
                    (Branch::Up, i)
                }
            };
            let xs: Vec<f64> = p
                .poincare_x
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            let r = p.regime;
            Cell {
                ix,
                iy,
                x: p.value,
                y,
                direction,
                regime: r.kind,
                period: r.evidence.period,
                lyapunov: r.evidence.lyapunov.filter(|v| v.is_finite()),
                zero_one_k: r.evidence.zero_one_k.filter(|v| v.is_finite()),
                impact: r.evidence.impact,
                dead_zone_fraction: r.evidence.dead_zone_fraction,
                poincare_x_mean: (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64),
            }
        })
        .collect()
}

/// Compute row `iy` of the map. `on_cell` is called after each cell.
pub fn compute_row(
    preset: &Preset,
    spec: &MapSpec,
    iy: usize,
    cancel: Option<&AtomicBool>,
    stiffness: &StiffnessCache,
    on_cell: &(dyn Fn(f64) + Sync),
) -> Result<Row, MapError> {
    let y = spec.y.values()[iy];
    let row_err = |source: SweepError| MapError::Row {
        iy,
        key: spec.y.key.clone(),
        y,
        source: Box::new(source),
    };
    let mut p = preset.clone();
    p.set_f64(&spec.y.key, y)
        .map_err(|e| row_err(SweepError::Preset(e)))?;
    let sweep_spec = SweepSpec {
        key: spec.x.key.clone(),
        from: spec.x.from,
        to: spec.x.to,
        steps: spec.x.n,
        direction: spec.direction.direction(),
        parallel: false,
    };
    let control = SweepControl {
        cancel,
        progress: Some(on_cell),
        stiffness: Some(stiffness),
    };
    let sw = sweep(&p, &sweep_spec, &control).map_err(row_err)?;
    Ok(Row {
        stats: RowStats {
            iy,
            steps: sw.steps,
            rhs_evaluations: sw.rhs_evaluations,
        },
        cells: row_cells(sw.points, spec.x.n, iy, y),
    })
}

/// How a map computation reports and stops.
#[derive(Clone, Copy, Default)]
pub struct MapControl<'a> {
    /// Set to stop early (the rows in flight end with [`MapError::Cancelled`]).
    pub cancel: Option<&'a AtomicBool>,
    /// Called after every cell.
    pub on_cell: Option<&'a (dyn Fn() + Sync)>,
    /// Called with every finished row, in completion order.
    pub on_row: Option<&'a (dyn Fn(&Row) + Sync)>,
    /// Mesh stiffnesses shared by the rows (a map without one keeps its own).
    pub stiffness: Option<&'a StiffnessCache>,
}

/// Compute the rows `rows` of the map in parallel and return them in
/// ascending `iy`. Workers take the next row in the order given (a greedy
/// schedule: cheap periodic rows and expensive chaotic rows even out). On
/// the first error no new row is started and that error is returned.
pub fn compute_rows(
    preset: &Preset,
    spec: &MapSpec,
    rows: &[usize],
    control: &MapControl,
) -> Result<Vec<Row>, MapError> {
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let done: Mutex<Vec<Row>> = Mutex::new(Vec::with_capacity(rows.len()));
    let first_error: Mutex<Option<MapError>> = Mutex::new(None);
    let on_cell = |_: f64| {
        if let Some(f) = control.on_cell {
            f();
        }
    };
    let own_cache = StiffnessCache::new();
    let cache = control.stiffness.unwrap_or(&own_cache);
    let workers = rayon::current_num_threads().clamp(1, rows.len().max(1));
    (0..workers).into_par_iter().for_each(|_| {
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= rows.len() || failed.load(Ordering::Relaxed) {
                break;
            }
            if control.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                failed.store(true, Ordering::Relaxed);
                record(&first_error, MapError::Cancelled);
                break;
            }
            match compute_row(preset, spec, rows[i], control.cancel, cache, &on_cell) {
                Ok(row) => {
                    if let Some(f) = control.on_row {
                        f(&row);
                    }
                    if let Ok(mut d) = done.lock() {
                        d.push(row);
                    }
                }
                Err(e) => {
                    failed.store(true, Ordering::Relaxed);
                    let e = if e.is_cancelled() {
                        MapError::Cancelled
                    } else {
                        e
                    };
                    record(&first_error, e);
                }
            }
        }
    });
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut rows = done.into_inner().unwrap_or_default();
    rows.sort_by_key(|r| r.stats.iy);
    Ok(rows)
}

/// Keep the first error.
fn record(slot: &Mutex<Option<MapError>>, e: MapError) {
    if let Ok(mut s) = slot.lock()
        && s.is_none()
    {
        *s = Some(e);
    }
}

/// The rows of shard `k` of `n` (0-based): every `n`-th row from `k`, so that
/// every shard gets a share of each part of the y range.
pub fn shard_rows(rows: usize, k: usize, n: usize) -> Vec<usize> {
    (k..rows).step_by(n.max(1)).collect()
}
