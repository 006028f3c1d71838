//! The layout of one panel inside its cell: both axes, the ticks that fit,
//! the plot area.

use super::*;

/// The plot area of one panel inside its cell: both axes, their ticks and the
/// frame rectangle (cell-local px).
pub(super) struct PanelLayout {
    pub(super) x_axis: Axis,
    pub(super) y_axis: Axis,
    pub(super) x_ticks: Ticks,
    pub(super) y_ticks: Ticks,
    pub(super) left: f64,
    pub(super) top: f64,
    pub(super) plot_w: f64,
    pub(super) plot_h: f64,
}

pub(super) fn no_ticks() -> Ticks {
    Ticks {
        major: Vec::new(),
        minor: Vec::new(),
    }
}

/// The y range in axis units: whole decades (as exponents) on a log panel,
/// otherwise the fixed range or the data padded by 4 % on each side.
pub(super) fn y_axis_range(panel: &Panel, y_data: Option<Range>) -> (f64, f64) {
    if !panel.log_y {
        return valid_range(panel.y_range)
            .or(y_data.map(|(a, b)| {
                let (a, b) = pad_range(a, b);
                let m = 0.04 * (b - a);
                (a - m, b + m)
            }))
            .unwrap_or((0.0, 1.0));
    }
    let fixed = panel
        .y_range
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (a.min(b), a.max(b)));
    let lo = fixed
        .map(|r| r.0)
        .filter(|&v| v > 0.0)
        .or(y_data.map(|r| r.0))
        .unwrap_or(1.0);
    let hi = fixed
        .map(|r| r.1)
        .filter(|&v| v > 0.0 && v > lo)
        .or(y_data.map(|r| r.1).filter(|&v| v >= lo))
        .unwrap_or(lo * 10.0);
    let a = lo.log10().floor();
    let mut b = hi.log10().ceil();
    if b <= a {
        b = a + 1.0;
    }
    (a, b)
}

impl PanelLayout {
    /// Lays out a panel in a `w × h` cell: the vertical layout first, so the
    /// y ticks (and so the width of their labels) are known before the left
    /// margin is.
    pub(super) fn new(
        panel: &Panel,
        w: f64,
        h: f64,
        has_data: bool,
        x: (f64, f64),
        y: (f64, f64),
    ) -> Self {
        let top = if panel.title.is_empty() { 12.0 } else { 30.0 };
        let bottom = if panel.x_label.is_empty() { 28.0 } else { 46.0 };
        let plot_h = (h - top - bottom).max(20.0);
        let y_axis = Axis {
            lo: y.0,
            hi: y.1,
            log: panel.log_y,
            p_lo: top + plot_h,
            p_hi: top,
        };
        let y_ticks = if !has_data {
            no_ticks()
        } else if panel.log_y {
            decade_ticks(&y_axis)
        } else {
            linear_ticks(&y_axis, 40.0, false)
        };
        let widest_y = y_ticks
            .major
            .iter()
            .map(|(_, l)| l.width())
            .fold(0.0, f64::max);
        let left = 10.0 + widest_y + if panel.y_label.is_empty() { 6.0 } else { 24.0 };
        let right = 16.0;
        let plot_w = (w - left - right).max(20.0);
        let x_axis = Axis {
            lo: x.0,
            hi: x.1,
            log: false,
            p_lo: left,
            p_hi: left + plot_w,
        };
        let x_ticks = if has_data {
            linear_ticks(&x_axis, 80.0, true)
        } else {
            no_ticks()
        };
        PanelLayout {
            x_axis,
            y_axis,
            x_ticks,
            y_ticks,
            left,
            top,
            plot_w,
            plot_h,
        }
    }
}
