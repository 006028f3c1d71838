//! A small, pure SVG chart writer for gearscope figures (`--svg FILE`): line
//! traces, phase planes, scatters (Poincaré sections, bifurcation diagrams) and
//! log-scale spectra, laid out as a grid of panels. It never prints and never
//! touches the file system; [`Figure::to_svg`] returns the document as a
//! `String`.
//!
//! Conventions:
//!
//! - **Units.** Everything is in SVG user units, which render as CSS pixels at
//!   100 % zoom. The origin is the top-left corner, y grows downwards.
//! - **Layout.** A [`Figure`] is a grid of cells `panel_width × panel_height`
//!   with [`Figure::columns`] cells per row, filled row by row, below an
//!   optional figure title strip of [`FIG_TITLE_HEIGHT`] px. Each cell holds a
//!   panel title on top, the y tick labels and y label on the left, the x tick
//!   labels and x label below, and the plot area (frame) in the remaining
//!   space. Ticks follow 1-2-5 steps ([`nice_ticks`]); a log-y panel has ticks
//!   at powers of ten ([`log_ticks`]) with unlabelled minor ticks at 2…9.
//! - **Ranges.** Without an explicit range, x is fitted tightly to the data and
//!   y gets a 4 % margin on each side; a zero-width range (a constant series) is
//!   padded by 10 % of its value (±1 around zero). A log-y range is widened to
//!   whole decades. Series are clipped to the plot area.
//! - **What is dropped.** Points with a NaN or infinite coordinate, and on a
//!   log-y panel points with `y <= 0`; a line is broken at a dropped point.
//!   Points that round to the same 0.1 px as the previously drawn one (or, for
//!   a scatter, any earlier one of the same series) are not repeated. Markers
//!   outside the x range are not drawn. A panel without drawable points shows
//!   its frame and "no data". XML-invalid control characters are removed from
//!   text.
//! - **Output.** Coordinates are rounded to 0.1 px; each series is a single
//!   `<path>` (a scatter uses zero-length round-capped segments as dots), so
//!   50 000 points stay compact. The same figure always gives the same bytes.
//!   Text uses a generic font-family list; nothing here needs fonts.

mod axis;
mod layout;
mod legend;
mod panel;
mod series;
mod svg;
#[cfg(test)]
mod tests;
mod ticks;

use axis::*;
use layout::*;
use legend::*;
use panel::*;
use series::*;
use svg::*;
use ticks::*;

pub use svg::escape_xml;
pub use ticks::{log_ticks, nice_ticks};

/// Height of the figure-title strip, px (only when the title is non-empty).
pub const FIG_TITLE_HEIGHT: f64 = 30.0;

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Color(pub u8, pub u8, pub u8);

impl Color {
    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// The Okabe–Ito colour-blind-safe palette (black last, since axes are dark).
/// Series without an explicit colour take `PALETTE[index % 8]`.
pub const PALETTE: [Color; 8] = [
    Color(0x00, 0x72, 0xB2), // blue
    Color(0xD5, 0x5E, 0x00), // vermillion
    Color(0x00, 0x9E, 0x73), // bluish green
    Color(0xE6, 0x9F, 0x00), // orange
    Color(0xCC, 0x79, 0xA7), // reddish purple
    Color(0x56, 0xB4, 0xE9), // sky blue
    Color(0xF0, 0xE4, 0x42), // yellow
    Color(0x00, 0x00, 0x00), // black
];

/// How a series is drawn. Sizes are in px.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// Straight segments between consecutive points, stroke `width`.
    Line { width: f64 },
    /// A dot of `radius` at every point.
    Scatter { radius: f64 },
    /// A staircase: horizontal to the next x, then vertical (post-step).
    Steps { width: f64 },
}

/// One data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; an empty name keeps the series out of the legend.
    pub name: String,
    pub style: Style,
    /// `None`: `PALETTE[index of the series in its panel % 8]`.
    pub color: Option<Color>,
    /// `(x, y)` in data units.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A 1.5 px line with the palette colour.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            style: Style::Line { width: 1.5 },
            color: None,
            points,
        }
    }

    /// A scatter of 1 px-radius dots with the palette colour.
    pub fn scatter(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            style: Style::Scatter { radius: 1.0 },
            color: None,
            points,
        }
    }

    /// The same series with an explicit colour.
    pub fn with_color(mut self, color: Color) -> Self {
        self.color = Some(color);
        self
    }

    /// The same series with another style.
    pub fn with_style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }
}

/// One chart: axes, series and vertical markers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Logarithmic y axis (decades); points with `y <= 0` are dropped.
    pub log_y: bool,
    /// Fixed x range `(min, max)`; `None` fits the data. A non-finite range is
    /// ignored, a reversed one is swapped.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range, as `x_range`. On a log-y panel a bound `<= 0` is ignored.
    pub y_range: Option<(f64, f64)>,
    /// Vertical dashed marker lines at x with a label (e.g. resonances).
    pub markers_x: Vec<(f64, String)>,
}

impl Panel {
    /// An empty linear panel with the given title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Panel::default()
        }
    }
}

/// A grid of panels.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Figure title above the grid; empty for none.
    pub title: String,
    /// Panels per row (0 is treated as 1).
    pub columns: usize,
    pub panels: Vec<Panel>,
    /// Size of one grid cell, px (clamped to at least 160 × 120).
    pub panel_width: f64,
    pub panel_height: f64,
}

impl Default for Figure {
    /// No title, 2 columns, 480 × 320 px cells.
    fn default() -> Self {
        Figure {
            title: String::new(),
            columns: 2,
            panels: Vec::new(),
            panel_width: 480.0,
            panel_height: 320.0,
        }
    }
}
