//! Multiple shooting: the segments of a period-`p` orbit, how many there are
//! (from the size of the orbit's largest Floquet multiplier), and the
//! integration of one segment from its own node with its monodromy block.
//!
//! # Conventions
//!
//! * A period-`p` orbit lives on `τ ∈ [0, pT]`, `T = 2π/ω`. Its `m` segments
//!   end at grid times [`Bound`]: `k·T + T·i/q` (`k` whole mesh periods,
//!   `i/q` of the next one). `q = 1` when the segments are whole mesh periods
//!   (`m ≤ p`); a strongly unstable short orbit has `q > 1` sub-segments per
//!   mesh period (`m = p·q`). Segment `j` runs from `bounds[j]` to
//!   `bounds[j + 1]`, the last one ending at `pT ≡ 0`.
//! * The number of segments: `m = ⌈ln|μ₀| / ln G⌉` (at least 1) with
//!   `G =` [`SEGMENT_GROWTH`], so that each segment stretches a perturbation
//!   by at most about `G`. The error the solver commits inside a segment is
//!   amplified only by that segment's growth, so Newton's residual floor is
//!   `rtol · G` instead of `rtol · |μ₀|` for single shooting (`m = 1`).
//! * Inside a segment the tangent flow `Φ` is reset to the identity at the
//!   same per-period grid as [`super::shooting::stroboscopic_map`] (more
//!   often under strong damping), so one segment over `[0, pT]` is exactly
//!   the single-shooting map.

use std::sync::atomic::AtomicBool;

use crate::dimensionless::DimensionlessParams;
use crate::equation::GearTangentOde;
use crate::orbit::shooting::{ShootingError, ShootingOptions, mat_mul};
use crate::solver::{Dopri5, SampleGrid, SolverStats, StepControl};

/// Largest stretch of one segment before it is split (see the module docs).
pub const SEGMENT_GROWTH: f64 = 10.0;

/// Most segments of one orbit.
pub const MAX_SEGMENTS: usize = 1024;

/// Samples per mesh period used to find the extreme displacements.
const SAMPLES_PER_PERIOD: usize = 64;

/// A segment end: `k·T + T·i/q`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bound {
    /// Whole mesh periods.
    pub k: usize,
    /// Sub-period index, `0 ≤ i < q`.
    pub i: usize,
}

/// The segments of a period-`p` orbit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Segments {
    /// Period of the orbit, mesh periods.
    pub period: usize,
    /// Sub-segments per mesh period.
    pub q: usize,
    /// Segment starts, ascending, `bounds[0] = (0, 0)`.
    pub starts: Vec<Bound>,
}

impl Segments {
    /// One segment: single shooting of `P^p`.
    pub fn single(period: usize) -> Self {
        Segments {
            period,
            q: 1,
            starts: vec![Bound { k: 0, i: 0 }],
        }
    }

    /// The segments of a period-`p` orbit whose largest multiplier has
    /// modulus `growth` (see the module docs).
    pub fn for_growth(period: usize, growth: f64) -> Self {
        let m = if growth.is_finite() && growth > SEGMENT_GROWTH {
            ((growth.ln() / SEGMENT_GROWTH.ln()).ceil() as usize).clamp(1, MAX_SEGMENTS)
        } else if growth.is_finite() {
            1
        } else {
            MAX_SEGMENTS
        };
        Self::with_count(period, m)
    }

    /// `m` segments: whole mesh periods spread evenly when `m ≤ p`,
    /// otherwise `⌈m/p⌉` equal sub-segments of every mesh period.
    pub fn with_count(period: usize, m: usize) -> Self {
        let p = period.max(1);
        let m = m.clamp(1, MAX_SEGMENTS.max(p));
        if m <= p {
            let starts = (0..m)
                .map(|j| Bound {
                    k: (j * p + m / 2) / m,
                    i: 0,
                })
                .collect();
            return Segments {
                period: p,
                q: 1,
                starts,
            };
        }
        let q = m.div_ceil(p);
        let starts = (0..p)
            .flat_map(|k| (0..q).map(move |i| Bound { k, i }))
            .collect();
        Segments {
            period: p,
            q,
            starts,
        }
    }

    /// Number of segments.
    pub fn count(&self) -> usize {
        self.starts.len()
    }

    /// The end of segment `j` (the start of `j + 1`; `(p, 0)` for the last).
    pub fn end(&self, j: usize) -> Bound {
        self.starts.get(j + 1).copied().unwrap_or(Bound {
            k: self.period,
            i: 0,
        })
    }

    /// The time of `b` for the mesh period `period_tau`.
    pub fn time(&self, b: Bound, period_tau: f64) -> f64 {
        if b.i == 0 {
            b.k as f64 * period_tau
        } else {
            b.k as f64 * period_tau + period_tau * b.i as f64 / self.q as f64
        }
    }

    /// The same segments over twice the period (a doubled orbit).
    pub fn doubled(&self) -> Self {
        let mut starts = self.starts.clone();
        starts.extend(self.starts.iter().map(|b| Bound {
            k: b.k + self.period,
            i: b.i,
        }));
        Segments {
            period: 2 * self.period,
            q: self.q,
            starts,
        }
    }

    /// Index of the segment holding time `tau` (in `[0, pT)`).
    pub fn holding(&self, tau: f64, period_tau: f64) -> usize {
        (0..self.count())
            .rev()
            .find(|&j| self.time(self.starts[j], period_tau) <= tau)
            .unwrap_or(0)
    }
}

/// One segment of the map and its tangent from a node.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentMap {
    /// The state at the segment's end.
    pub y: [f64; 2],
    /// The states at each whole mesh period inside the segment (its end
    /// included when it is one).
    pub points: Vec<[f64; 2]>,
    /// `∂y_end/∂y_node`, row-major.
    pub monodromy: [[f64; 2]; 2],
    /// `det` of the monodromy as the product of the pieces' determinants
    /// (keeps its relative accuracy when the entries are large).
    pub det: f64,
    /// Located crossings of `x = +β_b` and `x = −β_b`.
    pub crossings: [u64; 2],
    /// Smallest and largest sampled x.
    pub x_range: [f64; 2],
    /// Solver work.
    pub stats: SolverStats,
}

/// The stop times of mesh period `k` inside `(lo, hi]` (fractions of the
/// period as `(numerator, denominator)`): the `pieces` resets of `Φ` and the
/// `q` segment grid, merged, ascending.
fn stops(pieces: usize, q: usize, lo: (usize, usize), hi: (usize, usize)) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = (1..=pieces).map(|j| (j, pieces)).collect();
    if q > 1 {
        out.extend((1..q).map(|i| (i, q)));
        out.sort_by(|a, b| (a.0 * b.1).cmp(&(b.0 * a.1)));
        out.dedup_by(|a, b| a.0 * b.1 == b.0 * a.1);
    }
    let after = |f: &(usize, usize), g: (usize, usize)| f.0 * g.1 > g.0 * f.1;
    let not_after = |f: &(usize, usize), g: (usize, usize)| f.0 * g.1 <= g.0 * f.1;
    out.retain(|f| after(f, lo) && not_after(f, hi));
    out
}

/// Integrate the map and its tangent over segment `j` of `seg` from the node
/// `y0` (see the module docs).
pub fn segment_map(
    p: &DimensionlessParams,
    seg: &Segments,
    j: usize,
    y0: [f64; 2],
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<SegmentMap, ShootingError> {
    let period = p.period();
    let (a, b) = (seg.starts[j], seg.end(j));
    let options = opts.solver();
    let t_start = seg.time(a, period);
    let mut s = Dopri5::new(
        GearTangentOde { p: *p },
        t_start,
        GearTangentOde::initial(y0[0], y0[1]),
        options,
    )?;
    // Φ reset often enough that it shrinks by at most e^{−8} per piece.
    let pieces = ((2.0 * p.zeta * p.c * period / 8.0).ceil() as usize).clamp(1, 1 << 16);
    let bound = 1e8 * (1.0 + p.backlash + p.fn_.abs() / p.c + p.fe * p.omega * p.omega.max(1.0));
    let mut out = SegmentMap {
        y: y0,
        points: Vec::new(),
        monodromy: [[1.0, 0.0], [0.0, 1.0]],
        det: 1.0,
        crossings: [0; 2],
        x_range: [f64::INFINITY, f64::NEG_INFINITY],
        stats: SolverStats::default(),
    };
    let mut ctl = StepControl {
        cancel,
        progress: None,
    };
    let dt = period / SAMPLES_PER_PERIOD as f64;
    let last = if b.i == 0 { b.k } else { b.k + 1 };
    for k in a.k..last {
        let t0 = k as f64 * period;
        let lo = if k == a.k { (a.i, seg.q) } else { (0, 1) };
        let hi = if k == b.k { (b.i, seg.q) } else { (1, 1) };
        for (num, den) in stops(pieces, seg.q, lo, hi) {
            let t1 = if num == den {
                (k + 1) as f64 * period
            } else if den == pieces {
                t0 + period * num as f64 / pieces as f64
            } else {
                seg.time(Bound { k, i: num }, period)
            };
            let (xr, cr) = (&mut out.x_range, &mut out.crossings);
            s.advance_to_with_events(
                t1,
                Some(SampleGrid {
                    first: t0 + dt,
                    step: dt,
                }),
                |_, y| {
                    xr[0] = xr[0].min(y[0]);
                    xr[1] = xr[1].max(y[0]);
                },
                |_, e, _| cr[e.min(1)] += 1,
                &mut ctl,
            )?;
            let y = *s.y();
            if y[0].abs() > bound || !y[0].is_finite() {
                return Err(ShootingError::Unbounded { x: y[0].abs() });
            }
            let phi = [[y[2], y[4]], [y[3], y[5]]];
            out.monodromy = mat_mul(phi, out.monodromy);
            out.det *= phi[0][0] * phi[1][1] - phi[0][1] * phi[1][0];
            s.set_state(t1, GearTangentOde::initial(y[0], y[1]))?;
            if num == den {
                out.points.push([y[0], y[1]]);
            }
        }
    }
    let y = *s.y();
    out.y = [y[0], y[1]];
    out.stats = s.stats();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit::shooting::stroboscopic_map;

    fn impacting() -> DimensionlessParams {
        DimensionlessParams {
            zeta: 0.05,
            c: 1.0,
            k1: 0.2,
            phi: 0.3,
            fn_: 0.1,
            fe: 0.05,
            omega: 0.9,
            backlash: 1.0,
        }
    }

    #[test]
    fn segment_counts_follow_the_growth() {
        assert_eq!(Segments::for_growth(4, 5.0).count(), 1);
        let s = Segments::for_growth(4, 1e3);
        let ks: Vec<usize> = s.starts.iter().map(|b| b.k).collect();
        assert_eq!((s.count(), s.q, ks), (3, 1, vec![0, 1, 3]));
        let s = Segments::for_growth(1, 1e6);
        assert_eq!((s.count(), s.q), (6, 6));
        assert_eq!(s.end(5), Bound { k: 1, i: 0 });
        assert!((s.time(Bound { k: 0, i: 3 }, 2.0) - 1.0).abs() < 1e-15);
        assert_eq!(Segments::for_growth(2, f64::INFINITY).count(), MAX_SEGMENTS);
        let d = Segments::with_count(3, 2).doubled();
        assert_eq!(d.period, 6);
        assert_eq!(d.starts[2], Bound { k: 3, i: 0 });
        assert_eq!(d.holding(3.5 * 2.0, 2.0), 2);
    }

    /// Segments chained end to start are the single-shooting map: the same
    /// end state, the product of the blocks is its monodromy, and the
    /// product of the determinants is Liouville's e^{−2ζc·pT}.
    #[test]
    fn chained_segments_are_the_single_map() {
        let p = impacting();
        let opts = ShootingOptions::default();
        let y0 = [1.2, 0.0];
        let single = stroboscopic_map(&p, y0, 2, &opts, None).unwrap();
        for seg in [Segments::with_count(2, 2), Segments::with_count(2, 6)] {
            let (mut y, mut m, mut det) = (y0, [[1.0, 0.0], [0.0, 1.0]], 1.0);
            let mut points = Vec::new();
            for j in 0..seg.count() {
                let s = segment_map(&p, &seg, j, y, &opts, None).unwrap();
                y = s.y;
                m = mat_mul(s.monodromy, m);
                det *= s.det;
                points.extend(s.points);
            }
            assert_eq!(points.len(), 2);
            for i in 0..2 {
                assert!((y[i] - single.y[i]).abs() < 1e-9, "{y:?} {:?}", single.y);
                for (a, b) in m[i].iter().zip(&single.monodromy[i]) {
                    assert!((a - b).abs() < 1e-8);
                }
            }
            let liouville = (-2.0 * p.zeta * p.c * 2.0 * p.period()).exp();
            assert!((det / liouville - 1.0).abs() < 1e-9, "{det} {liouville}");
        }
    }
}
