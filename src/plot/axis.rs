//! Axes: data-to-pixel mapping, the data extent of a panel, ranges padded
//! when they have no width.

use super::*;

/// `(min, max)` in data units.
pub(super) type Range = (f64, f64);

/// An axis mapping data to pixels.
#[derive(Debug, Clone, Copy)]
pub(super) struct Axis {
    /// Range in axis units (log10 of the value for a log axis).
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) log: bool,
    /// Pixel positions of `lo` and `hi`.
    pub(super) p_lo: f64,
    pub(super) p_hi: f64,
}

impl Axis {
    /// The pixel of a data value, `None` if not drawable on this axis.
    pub(super) fn px(&self, v: f64) -> Option<f64> {
        let u = if self.log {
            if v <= 0.0 {
                return None;
            }
            v.log10()
        } else {
            v
        };
        if !u.is_finite() {
            return None;
        }
        let p = self.p_lo + (u - self.lo) / (self.hi - self.lo) * (self.p_hi - self.p_lo);
        Some(p.clamp(-PX_LIMIT, PX_LIMIT))
    }
}

/// Pads a zero-width (or numerically zero-width) range; swaps a reversed one.
pub(super) fn pad_range(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let mid = 0.5 * (lo + hi);
    if hi - lo <= mid.abs() * 1e-12 || hi - lo < f64::MIN_POSITIVE {
        let d = if mid != 0.0 { mid.abs() * 0.1 } else { 1.0 };
        (mid - d, mid + d)
    } else {
        (lo, hi)
    }
}

pub(super) fn valid_range(r: Option<(f64, f64)>) -> Option<(f64, f64)> {
    r.filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| pad_range(a, b))
}

/// Data extent of the drawable points of a panel: `(x range, y range)`.
/// y only counts points within `x_window` when one is given.
pub(super) fn data_extent(
    panel: &Panel,
    x_window: Option<(f64, f64)>,
) -> (Option<Range>, Option<Range>) {
    let mut xr: Option<Range> = None;
    let mut yr: Option<Range> = None;
    let grow = |r: &mut Option<Range>, v: f64| {
        *r = Some(match *r {
            None => (v, v),
            Some((a, b)) => (a.min(v), b.max(v)),
        });
    };
    for s in &panel.series {
        for &(x, y) in &s.points {
            if !x.is_finite() || !y.is_finite() || (panel.log_y && y <= 0.0) {
                continue;
            }
            grow(&mut xr, x);
            if x_window.is_none_or(|(a, b)| x >= a && x <= b) {
                grow(&mut yr, y);
            }
        }
    }
    (xr, yr)
}
