//! The sweep's view model: a chart-ready copy of a finished bifurcation
//! sweep, its Poincaré x points grouped by branch (up, down) and by regime
//! kind ([`REGIME_KINDS`] order), at most 64 per parameter value.

use gearscope::analysis::RegimeKind;
use gearscope::bifurcation::{Direction, Sweep};

/// The regime kinds in legend order (the bifurcation view keeps one point
/// list per kind, indexed by [`kind_index`]).
pub const REGIME_KINDS: [RegimeKind; 4] = [
    RegimeKind::Periodic,
    RegimeKind::QuasiPeriodic,
    RegimeKind::Chaotic,
    RegimeKind::Unresolved,
];

/// The position of `k` in [`REGIME_KINDS`].
pub fn kind_index(k: RegimeKind) -> usize {
    match k {
        RegimeKind::Periodic => 0,
        RegimeKind::QuasiPeriodic => 1,
        RegimeKind::Chaotic => 2,
        RegimeKind::Unresolved => 3,
    }
}

/// A finished bifurcation sweep, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepView {
    /// Dotted key swept.
    pub key: String,
    /// Swept range.
    pub from: f64,
    /// Swept range.
    pub to: f64,
    /// The direction(s) swept.
    pub direction: Direction,
    /// (value, Poincaré x) points of the upward sweep, one list per
    /// [`REGIME_KINDS`] entry.
    pub up: [Vec<(f64, f64)>; 4],
    /// The same for the downward sweep.
    pub down: [Vec<(f64, f64)>; 4],
    /// Number of parameter values (per direction).
    pub values: usize,
}

impl SweepView {
    /// Chart-ready copy of a sweep.
    pub fn from_sweep(s: &Sweep, from: f64, to: f64, direction: Direction) -> Self {
        let mut up: [Vec<(f64, f64)>; 4] = Default::default();
        let mut down: [Vec<(f64, f64)>; 4] = Default::default();
        let (mut n_up, mut n_down) = (0, 0);
        for p in &s.points {
            let i = kind_index(p.regime.kind);
            let branch = if p.direction == Direction::Down {
                n_down += 1;
                &mut down
            } else {
                n_up += 1;
                &mut up
            };
            // At most 64 points per value: enough to see the structure.
            let n = p.poincare_x.len();
            let skip = n.saturating_sub(64);
            branch[i].extend(
                p.poincare_x[skip..]
                    .iter()
                    .filter(|x| x.is_finite())
                    .map(|x| (p.value, *x)),
            );
        }
        SweepView {
            key: s.param.clone(),
            from,
            to,
            direction,
            up,
            down,
            values: n_up.max(n_down),
        }
    }

    /// Every point of both branches.
    pub fn points(&self) -> impl Iterator<Item = &(f64, f64)> {
        self.up.iter().chain(&self.down).flatten()
    }
}
