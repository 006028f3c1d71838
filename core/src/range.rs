//! A numeric range with inclusive or open bounds, shown as `[min, max]`,
//! `(min, max]`, …: the allowed values of a preset key or a dimensionless
//! parameter. Printed bounds have at most 6 significant digits and a closed
//! bound is rounded inward, so the printed bound is itself allowed.

use std::fmt;

use crate::numfmt::msg_num;

/// A numeric range; the bounds are inclusive unless marked open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// The lower bound itself is not allowed.
    pub min_open: bool,
    /// The upper bound itself is not allowed.
    pub max_open: bool,
}

impl Range {
    /// `[min, max]`.
    pub const fn closed(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_open: false,
            max_open: false,
        }
    }
    /// `(min, max]`.
    pub const fn left_open(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_open: true,
            max_open: false,
        }
    }
    /// `[min, max)`.
    pub const fn right_open(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_open: false,
            max_open: true,
        }
    }
    /// `(min, max)`.
    pub const fn open(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_open: true,
            max_open: true,
        }
    }

    /// Whether `v` is finite and inside the range.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.min_open {
                v > self.min
            } else {
                v >= self.min
            })
            && (if self.max_open {
                v < self.max
            } else {
                v <= self.max
            })
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}{}, {}{}",
            if self.min_open { '(' } else { '[' },
            bound(self.min, !self.min_open, 1.0),
            bound(self.max, !self.max_open, -1.0),
            if self.max_open { ')' } else { ']' }
        )
    }
}

/// A range bound for messages with at most 6 significant digits. A closed
/// bound is rounded inward (`toward` = +1 for a minimum, −1 for a maximum),
/// so that the printed bound is itself allowed (2π prints as 6.28318).
fn bound(v: f64, closed: bool, toward: f64) -> String {
    let text = msg_num(v);
    let back: f64 = text.parse().unwrap_or(v);
    if !closed || back == v || (back - v) * toward > 0.0 || !v.is_finite() {
        return text;
    }
    let unit = 10f64.powi(v.abs().log10().floor() as i32 - 5);
    let mut inner = if toward > 0.0 {
        (v / unit).ceil() * unit
    } else {
        (v / unit).floor() * unit
    };
    for _ in 0..4 {
        let t = msg_num(inner);
        let b: f64 = t.parse().unwrap_or(inner);
        if (b - v) * toward >= 0.0 {
            return t;
        }
        inner += toward * unit;
    }
    text
}
