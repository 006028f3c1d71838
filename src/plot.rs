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

use crate::numfmt::{fixed, push_tenths, push_tenths_count, tenths as num};
use std::collections::HashSet;
use std::fmt::Write;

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

const FONT_FAMILY: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";
const TICK_FONT: f64 = 11.0;
const LABEL_FONT: f64 = 12.0;
const TITLE_FONT: f64 = 13.0;
const AXIS_COLOR: &str = "#333";
const GRID_COLOR: &str = "#e5e5e5";
/// Coordinates beyond this many px are clamped (they are clipped anyway).
const PX_LIMIT: f64 = 1.0e6;

impl Figure {
    /// Renders the whole figure as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let cols = self.columns.max(1);
        let cell_w = sane_size(self.panel_width, 480.0, 160.0);
        let cell_h = sane_size(self.panel_height, 320.0, 120.0);
        let rows = self.panels.len().div_ceil(cols);
        let used_cols = cols.min(self.panels.len()).max(1);
        let top = if self.title.is_empty() {
            0.0
        } else {
            FIG_TITLE_HEIGHT
        };
        let width = used_cols as f64 * cell_w;
        let height = (top + rows as f64 * cell_h).max(FIG_TITLE_HEIGHT);

        let mut s = String::with_capacity(4096);
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
             viewBox=\"0 0 {w} {h}\" font-family=\"{FONT_FAMILY}\" font-size=\"{TICK_FONT}\">",
            w = num(width),
            h = num(height),
        );
        let _ = writeln!(
            s,
            "<rect width=\"{}\" height=\"{}\" fill=\"#fff\"/>",
            num(width),
            num(height)
        );
        if !self.title.is_empty() {
            let _ = writeln!(
                s,
                "<text x=\"{}\" y=\"21\" text-anchor=\"middle\" font-size=\"16\" \
                 font-weight=\"bold\">{}</text>",
                num(width / 2.0),
                escape_xml(&self.title)
            );
        }
        for (i, panel) in self.panels.iter().enumerate() {
            let x = (i % cols) as f64 * cell_w;
            let y = top + (i / cols) as f64 * cell_h;
            render_panel(&mut s, panel, i, x, y, cell_w, cell_h);
        }
        s.push_str("</svg>\n");
        s
    }
}

fn sane_size(v: f64, default: f64, min: f64) -> f64 {
    if v.is_finite() { v.max(min) } else { default }
}

/// `(min, max)` in data units.
type Range = (f64, f64);

/// An axis mapping data to pixels.
#[derive(Debug, Clone, Copy)]
struct Axis {
    /// Range in axis units (log10 of the value for a log axis).
    lo: f64,
    hi: f64,
    log: bool,
    /// Pixel positions of `lo` and `hi`.
    p_lo: f64,
    p_hi: f64,
}

impl Axis {
    /// The pixel of a data value, `None` if not drawable on this axis.
    fn px(&self, v: f64) -> Option<f64> {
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
fn pad_range(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let mid = 0.5 * (lo + hi);
    if hi - lo <= mid.abs() * 1e-12 || hi - lo < f64::MIN_POSITIVE {
        let d = if mid != 0.0 { mid.abs() * 0.1 } else { 1.0 };
        (mid - d, mid + d)
    } else {
        (lo, hi)
    }
}

fn valid_range(r: Option<(f64, f64)>) -> Option<(f64, f64)> {
    r.filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| pad_range(a, b))
}

/// Data extent of the drawable points of a panel: `(x range, y range)`.
/// y only counts points within `x_window` when one is given.
fn data_extent(panel: &Panel, x_window: Option<(f64, f64)>) -> (Option<Range>, Option<Range>) {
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

/// Ticks at 1-2-5 steps inside `[lo, hi]`, aiming at about `target` intervals
/// (at least 1). The step is `{1, 2, 5} × 10^e`; each tick is computed as an
/// integer multiple so that e.g. 0.6 is the double nearest 0.6. A zero-width
/// range gives the single value; a non-finite one gives nothing.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    match nice_step(lo, hi, target) {
        Some((k0, k1, m, e)) => (k0..=k1).map(|k| step_value(k * m, e)).collect(),
        None if lo.is_finite() && lo == hi => vec![lo],
        None => Vec::new(),
    }
}

/// `(first multiple, last multiple, mantissa 1|2|5, exponent)`.
fn nice_step(lo: f64, hi: f64, target: usize) -> Option<(i64, i64, i64, i32)> {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return None;
    }
    let raw = span / target.max(1) as f64;
    let mut e = raw.log10().floor() as i32;
    let f = raw / 10f64.powi(e);
    let m = if f <= 1.0 + 1e-9 {
        1
    } else if f <= 2.0 + 1e-9 {
        2
    } else if f <= 5.0 + 1e-9 {
        5
    } else {
        e += 1;
        1
    };
    let step = m as f64 * 10f64.powi(e);
    let k0 = (lo / step - 1e-9).ceil();
    let k1 = (hi / step + 1e-9).floor();
    if !(k0.is_finite() && k1.is_finite()) || k1 - k0 > 1000.0 || k1 < k0 {
        return None;
    }
    Some((k0 as i64, k1 as i64, m, e))
}

/// `n × 10^e`, correctly rounded for |e| ≤ 22.
fn step_value(n: i64, e: i32) -> f64 {
    if e >= 0 {
        n as f64 * 10f64.powi(e)
    } else {
        n as f64 / 10f64.powi(-e)
    }
}

/// Decade exponents `k` (ticks at `10^k`) covering `[lo_exp, hi_exp]`, every
/// `stride`-th decade so that there are at most `max_ticks` of them.
pub fn log_ticks(lo_exp: i32, hi_exp: i32, max_ticks: usize) -> Vec<i32> {
    let (lo, hi) = (lo_exp.min(hi_exp), lo_exp.max(hi_exp));
    let n = (hi - lo) as usize + 1;
    let stride = n.div_ceil(max_ticks.max(1)).max(1) as i32;
    (lo..=hi).filter(|k| k.rem_euclid(stride) == 0).collect()
}

/// Tick labels for linear ticks with step `m × 10^e`: fixed-point with just
/// enough decimals, or scientific (`1.5e-5`) for very small steps or large
/// values. Never prints `-0`.
fn linear_labels(ticks: &[f64], e: i32) -> Vec<String> {
    let max_abs = ticks.iter().fold(0.0f64, |a, t| a.max(t.abs()));
    if e >= -4 && max_abs < 1e6 {
        let d = (-e).max(0) as usize;
        ticks.iter().map(|&t| fixed(t, d)).collect()
    } else {
        let big = max_abs.log10().floor() as i32;
        let d = (big - e).clamp(0, 15) as usize;
        ticks
            .iter()
            .map(|&t| {
                if t == 0.0 {
                    "0".to_string()
                } else {
                    let mant = t / 10f64.powi(big);
                    format!("{}e{}", fixed(mant, d), big)
                }
            })
            .collect()
    }
}

/// Estimated width of a text in px (no font metrics available).
fn text_width(s: &str, font: f64) -> f64 {
    s.chars().count() as f64 * font * 0.6
}

/// Escapes `& < > " '` and drops characters XML 1.0 does not allow.
pub fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => out.push(c),
        }
    }
    out
}

/// Tick labels and positions for one axis.
struct Ticks {
    /// (pixel, label) of labelled ticks.
    major: Vec<(f64, TickLabel)>,
    /// Pixels of unlabelled minor ticks.
    minor: Vec<f64>,
}

enum TickLabel {
    Plain(String),
    /// `10^k`.
    Power(i32),
}

impl TickLabel {
    fn width(&self) -> f64 {
        match self {
            TickLabel::Plain(s) => text_width(s, TICK_FONT),
            TickLabel::Power(k) => {
                text_width("10", TICK_FONT) + text_width(&k.to_string(), TICK_FONT * 0.8)
            }
        }
    }
}

/// Linear ticks with about one label per `min_spacing` px, fewer if labels
/// would overlap (`horizontal`: compare label widths with the spacing).
fn linear_ticks(axis: &Axis, min_spacing: f64, horizontal: bool) -> Ticks {
    let len = (axis.p_hi - axis.p_lo).abs();
    let wanted = ((len / min_spacing).floor() as usize).clamp(1, 12);
    // (target, values, labels) for every target whose labels fit.
    let fitting = (1..=24).filter_map(|target| {
        let (k0, k1, m, e) = nice_step(axis.lo, axis.hi, target)?;
        let vals: Vec<f64> = (k0..=k1).map(|k| step_value(k * m, e)).collect();
        let labels = linear_labels(&vals, e);
        let step_px = len * step_value(m, e) / (axis.hi - axis.lo);
        let widest = labels
            .iter()
            .map(|l| text_width(l, TICK_FONT))
            .fold(0.0, f64::max);
        let needed = if horizontal {
            widest + 8.0
        } else {
            TICK_FONT * 1.6
        };
        (step_px >= needed || target == 1).then_some((target, vals, labels))
    });
    // The densest fitting choice up to `wanted`, but at least 3 ticks when a
    // fitting denser choice has them.
    let mut chosen: Option<(usize, Vec<f64>, Vec<String>)> = None;
    for c in fitting {
        let take = c.0 <= wanted
            || chosen
                .as_ref()
                .is_some_and(|(_, v, _)| v.len() < 3 && c.1.len() > v.len());
        if take {
            chosen = Some(c);
        }
    }
    let major = chosen
        .map(|(_, vals, labels)| {
            vals.iter()
                .zip(labels)
                .filter_map(|(&v, l)| axis.px(v).map(|p| (p, TickLabel::Plain(l))))
                .collect()
        })
        .unwrap_or_default();
    Ticks {
        major,
        minor: Vec::new(),
    }
}

/// Decade ticks for a log axis (`axis.lo/hi` are whole exponents).
fn decade_ticks(axis: &Axis) -> Ticks {
    let len = (axis.p_hi - axis.p_lo).abs();
    let lo = axis.lo.round() as i32;
    let hi = axis.hi.round() as i32;
    let max_ticks = ((len / (TICK_FONT * 1.8)).floor() as usize).max(2);
    let ks = log_ticks(lo, hi, max_ticks);
    let major = ks
        .iter()
        .filter_map(|&k| axis.px(10f64.powi(k)).map(|p| (p, TickLabel::Power(k))))
        .collect();
    let decade_px = len / f64::from((hi - lo).max(1));
    let mut minor = Vec::new();
    if decade_px >= 24.0 {
        for k in lo..hi {
            for j in 2..=9 {
                if let Some(p) = axis.px(f64::from(j) * 10f64.powi(k)) {
                    minor.push(p);
                }
            }
        }
    }
    Ticks { major, minor }
}

/// The plot area of one panel inside its cell: both axes, their ticks and the
/// frame rectangle (cell-local px).
struct PanelLayout {
    x_axis: Axis,
    y_axis: Axis,
    x_ticks: Ticks,
    y_ticks: Ticks,
    left: f64,
    top: f64,
    plot_w: f64,
    plot_h: f64,
}

fn no_ticks() -> Ticks {
    Ticks {
        major: Vec::new(),
        minor: Vec::new(),
    }
}

/// The y range in axis units: whole decades (as exponents) on a log panel,
/// otherwise the fixed range or the data padded by 4 % on each side.
fn y_axis_range(panel: &Panel, y_data: Option<Range>) -> (f64, f64) {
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
    fn new(panel: &Panel, w: f64, h: f64, has_data: bool, x: (f64, f64), y: (f64, f64)) -> Self {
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

fn render_panel(s: &mut String, panel: &Panel, index: usize, ox: f64, oy: f64, w: f64, h: f64) {
    let x_fixed = valid_range(panel.x_range);
    let (x_data, y_data) = data_extent(panel, x_fixed);
    let has_data = x_data.is_some() && y_data.is_some();
    let x_range = x_fixed
        .or(x_data.map(|(a, b)| pad_range(a, b)))
        .unwrap_or((0.0, 1.0));
    let y_range = y_axis_range(panel, y_data);
    let l = PanelLayout::new(panel, w, h, has_data, x_range, y_range);

    let clip = format!("gs-clip-{index}");
    let _ = writeln!(
        s,
        "<g class=\"panel\" transform=\"translate({},{})\">",
        num(ox),
        num(oy)
    );
    let _ = writeln!(
        s,
        "<defs><clipPath id=\"{clip}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>",
        num(l.left),
        num(l.top),
        num(l.plot_w),
        num(l.plot_h)
    );
    render_grid(s, &l);
    if has_data {
        let _ = writeln!(s, "<g clip-path=\"url(#{clip})\">");
        for (i, series) in panel.series.iter().enumerate() {
            render_series(s, series, i, &l.x_axis, &l.y_axis);
        }
        s.push_str("</g>\n");
    }
    render_markers(s, panel, &l);
    // The frame goes on top of the data so it is never covered.
    let _ = writeln!(
        s,
        "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"{AXIS_COLOR}\" stroke-width=\"1\"/>",
        num(l.left),
        num(l.top),
        num(l.plot_w),
        num(l.plot_h)
    );
    render_tick_marks(s, &l);
    render_tick_labels(s, &l);
    if !has_data {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"{LABEL_FONT}\" fill=\"#888\">no data</text>",
            num(l.left + l.plot_w / 2.0),
            num(l.top + l.plot_h / 2.0 + 4.0)
        );
    }
    let named: Vec<(usize, &Series)> = panel
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.name.is_empty())
        .collect();
    if named.len() > 1 && has_data {
        render_legend(s, panel, &named, &l.x_axis, &l.y_axis);
    }
    render_titles(s, panel, &l);
    s.push_str("</g>\n");
}

/// Grid lines at the major ticks of both axes.
fn render_grid(s: &mut String, l: &PanelLayout) {
    let mut grid = String::new();
    for (p, _) in &l.x_ticks.major {
        grid.push('M');
        push_tenths(&mut grid, *p);
        grid.push(' ');
        push_tenths(&mut grid, l.top);
        grid.push('v');
        push_tenths(&mut grid, l.plot_h);
    }
    for (p, _) in &l.y_ticks.major {
        grid.push('M');
        push_tenths(&mut grid, l.left);
        grid.push(' ');
        push_tenths(&mut grid, *p);
        grid.push('h');
        push_tenths(&mut grid, l.plot_w);
    }
    if !grid.is_empty() {
        let _ = writeln!(
            s,
            "<path class=\"grid\" d=\"{grid}\" stroke=\"{GRID_COLOR}\" stroke-width=\"1\" fill=\"none\"/>"
        );
    }
}

/// Dashed vertical markers with their labels (kept inside the plot area).
fn render_markers(s: &mut String, panel: &Panel, l: &PanelLayout) {
    let (left, top, plot_w, plot_h) = (l.left, l.top, l.plot_w, l.plot_h);
    for (x, label) in &panel.markers_x {
        let Some(p) = l
            .x_axis
            .px(*x)
            .filter(|p| *p >= left - 0.05 && *p <= left + plot_w + 0.05)
        else {
            continue;
        };
        let _ = writeln!(
            s,
            "<path class=\"marker\" d=\"M{} {}v{}\" stroke=\"#777\" stroke-width=\"1\" stroke-dasharray=\"4 3\" fill=\"none\"/>",
            num(p),
            num(top),
            num(plot_h)
        );
        if label.is_empty() {
            continue;
        }
        let near_right = p + 4.0 + text_width(label, 10.0) > left + plot_w;
        let (tx, anchor) = if near_right {
            (p - 3.0, "end")
        } else {
            (p + 3.0, "start")
        };
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" font-size=\"10\" fill=\"#555\" text-anchor=\"{anchor}\">{}</text>",
            num(tx),
            num(top + 11.0),
            escape_xml(label)
        );
    }
}

/// Tick marks: major ticks on both axes, minor ones on the y axis.
fn render_tick_marks(s: &mut String, l: &PanelLayout) {
    let mut marks = String::new();
    for (p, _) in &l.x_ticks.major {
        marks.push('M');
        push_tenths(&mut marks, *p);
        marks.push(' ');
        push_tenths(&mut marks, l.top + l.plot_h);
        marks.push_str("v5");
    }
    let y_marks = l.y_ticks.major.iter().map(|(p, _)| (p, "h-5"));
    for (p, tail) in y_marks.chain(l.y_ticks.minor.iter().map(|p| (p, "h-3"))) {
        marks.push('M');
        push_tenths(&mut marks, l.left);
        marks.push(' ');
        push_tenths(&mut marks, *p);
        marks.push_str(tail);
    }
    if !marks.is_empty() {
        let _ = writeln!(
            s,
            "<path class=\"ticks\" d=\"{marks}\" stroke=\"{AXIS_COLOR}\" stroke-width=\"1\" fill=\"none\"/>"
        );
    }
}

fn render_tick_labels(s: &mut String, l: &PanelLayout) {
    if l.x_ticks.major.is_empty() && l.y_ticks.major.is_empty() {
        return;
    }
    let _ = writeln!(s, "<g fill=\"{AXIS_COLOR}\">");
    for (p, t) in &l.x_ticks.major {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            num(*p),
            num(l.top + l.plot_h + 18.0),
            label_xml(t)
        );
    }
    for (p, t) in &l.y_ticks.major {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>",
            num(l.left - 8.0),
            num(p + 4.0),
            label_xml(t)
        );
    }
    s.push_str("</g>\n");
}

/// The panel title and the axis labels (the y label rotated).
fn render_titles(s: &mut String, panel: &Panel, l: &PanelLayout) {
    let mid_x = l.left + l.plot_w / 2.0;
    if !panel.title.is_empty() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"{TITLE_FONT}\" font-weight=\"bold\">{}</text>",
            num(mid_x),
            escape_xml(&panel.title)
        );
    }
    if !panel.x_label.is_empty() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"{LABEL_FONT}\">{}</text>",
            num(mid_x),
            num(l.top + l.plot_h + 36.0),
            escape_xml(&panel.x_label)
        );
    }
    if !panel.y_label.is_empty() {
        let _ = writeln!(
            s,
            "<text transform=\"translate({},{}) rotate(-90)\" text-anchor=\"middle\" font-size=\"{LABEL_FONT}\">{}</text>",
            num(14.0),
            num(l.top + l.plot_h / 2.0),
            escape_xml(&panel.y_label)
        );
    }
}

fn label_xml(l: &TickLabel) -> String {
    match l {
        TickLabel::Plain(t) => escape_xml(t),
        TickLabel::Power(k) => format!(
            "10<tspan dy=\"-5\" font-size=\"{}\">{k}</tspan>",
            num(TICK_FONT * 0.8)
        ),
    }
}

fn series_color(series: &Series, index: usize) -> Color {
    series.color.unwrap_or(PALETTE[index % PALETTE.len()])
}

fn render_series(s: &mut String, series: &Series, index: usize, xa: &Axis, ya: &Axis) {
    let color = series_color(series, index).hex();
    // Pixel position in tenths of a px; None for a point that is dropped.
    let px = |&(x, y): &(f64, f64)| -> Option<(i64, i64)> {
        if !x.is_finite() || !y.is_finite() {
            return None;
        }
        let (Some(a), Some(b)) = (xa.px(x), ya.px(y)) else {
            return None;
        };
        Some(((a * 10.0).round() as i64, (b * 10.0).round() as i64))
    };
    let tenths = series.points.iter().map(px);
    let (d, stroke_width, join) = match series.style {
        Style::Line { width } | Style::Steps { width } => {
            let steps = matches!(series.style, Style::Steps { .. });
            let width = if width.is_finite() && width > 0.0 {
                width
            } else {
                1.5
            };
            (
                line_path(tenths, steps),
                width,
                " stroke-linejoin=\"round\"",
            )
        }
        Style::Scatter { radius } => {
            let r = if radius.is_finite() && radius > 0.0 {
                radius
            } else {
                1.2
            };
            (scatter_path(tenths), 2.0 * r, "")
        }
    };
    if d.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "<path class=\"series\" d=\"{d}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"{}\"{join} stroke-linecap=\"round\"/>",
        num(stroke_width)
    );
}

/// The path data of a line (or post-step staircase) through points given in
/// tenths of a px; a `None` point breaks the line, repeated pixels are skipped.
fn line_path(points: impl Iterator<Item = Option<(i64, i64)>>, steps: bool) -> String {
    let mut d = String::new();
    let mut prev: Option<(i64, i64)> = None;
    // Inside an `l` command: further pairs need only a separator.
    let mut in_l = false;
    for q in points {
        let Some(q) = q else {
            prev = None;
            continue;
        };
        match prev {
            None => {
                d.push('M');
                push_pair(&mut d, q);
                in_l = false;
            }
            Some(pr) if pr == q => continue,
            Some(pr) if steps => {
                let delta = (q.0 - pr.0, q.1 - pr.1);
                if delta.0 != 0 {
                    d.push('h');
                    push_tenths_count(&mut d, delta.0);
                }
                if delta.1 != 0 {
                    d.push('v');
                    push_tenths_count(&mut d, delta.1);
                }
            }
            Some(pr) => {
                if !in_l {
                    d.push('l');
                }
                push_rel_pair(&mut d, (q.0 - pr.0, q.1 - pr.1), in_l);
                in_l = true;
            }
        }
        prev = Some(q);
    }
    d
}

/// The path data of a scatter: each dot a zero-length round-capped segment,
/// moved to relative to the previous dot; a pixel already drawn is skipped.
fn scatter_path(points: impl Iterator<Item = Option<(i64, i64)>>) -> String {
    let mut d = String::new();
    let mut seen: HashSet<(i64, i64)> = HashSet::new();
    let mut last: Option<(i64, i64)> = None;
    for q in points.flatten() {
        if !seen.insert(q) {
            continue;
        }
        match last {
            None => {
                d.push('M');
                push_pair(&mut d, q);
            }
            Some(pr) => {
                d.push('m');
                push_rel_pair(&mut d, (q.0 - pr.0, q.1 - pr.1), false);
            }
        }
        d.push_str("h0");
        last = Some(q);
    }
    d
}

/// Writes a relative pair (tenths of a px) as compactly as SVG allows: a
/// separator only where the next number is not negative.
fn push_rel_pair(d: &mut String, (dx, dy): (i64, i64), need_sep: bool) {
    if need_sep && dx >= 0 {
        d.push(' ');
    }
    push_tenths_count(d, dx);
    if dy >= 0 {
        d.push(' ');
    }
    push_tenths_count(d, dy);
}

/// Writes `x y` given in tenths of a px.
fn push_pair(d: &mut String, (x, y): (i64, i64)) {
    push_tenths_count(d, x);
    d.push(' ');
    push_tenths_count(d, y);
}

/// Draws the legend in the inner corner of the plot area that covers the
/// fewest data points (top-right, top-left, bottom-right, bottom-left on ties).
fn render_legend(s: &mut String, panel: &Panel, named: &[(usize, &Series)], xa: &Axis, ya: &Axis) {
    let line_h = 15.0;
    let swatch = 18.0;
    let text_w = named
        .iter()
        .map(|(_, s)| text_width(&s.name, TICK_FONT))
        .fold(0.0, f64::max);
    let w = 8.0 + swatch + 6.0 + text_w + 8.0;
    let h = 6.0 + line_h * named.len() as f64;
    let (left, right) = (xa.p_lo, xa.p_hi);
    let (top, bottom) = (ya.p_hi, ya.p_lo);
    let corners = [
        (right - w - 6.0, top + 6.0),
        (left + 6.0, top + 6.0),
        (right - w - 6.0, bottom - h - 6.0),
        (left + 6.0, bottom - h - 6.0),
    ];
    let mut counts = [0usize; 4];
    for series in &panel.series {
        for &(x, y) in &series.points {
            let (Some(px), Some(py)) = (xa.px(x), ya.px(y)) else {
                continue;
            };
            for (c, &(cx, cy)) in counts.iter_mut().zip(&corners) {
                if px >= cx - 4.0 && px <= cx + w + 4.0 && py >= cy - 4.0 && py <= cy + h + 4.0 {
                    *c += 1;
                }
            }
        }
    }
    let best = (0..4).min_by_key(|&i| (counts[i], i)).unwrap_or(0);
    let (x0, y0) = corners[best];
    let _ = writeln!(
        s,
        "<g class=\"legend\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fff\" fill-opacity=\"0.85\" stroke=\"#bbb\" stroke-width=\"0.5\"/>",
        num(x0),
        num(y0),
        num(w),
        num(h)
    );
    for (row, (i, series)) in named.iter().enumerate() {
        let color = series_color(series, *i).hex();
        let cy = y0 + 3.0 + line_h * (row as f64 + 0.5);
        let sx = x0 + 8.0;
        match series.style {
            Style::Scatter { .. } => {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{color}\"/>",
                    num(sx + swatch / 2.0),
                    num(cy)
                );
            }
            Style::Line { .. } | Style::Steps { .. } => {
                let _ = writeln!(
                    s,
                    "<path d=\"M{} {}h{}\" stroke=\"{color}\" stroke-width=\"2\"/>",
                    num(sx),
                    num(cy),
                    num(swatch)
                );
            }
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\">{}</text>",
            num(sx + swatch + 6.0),
            num(cy + 4.0),
            escape_xml(&series.name)
        );
    }
    s.push_str("</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Minimal well-formedness check: balanced, properly nested tags, quoted
    /// attributes, valid entity references, no stray `<` or `&` in text.
    fn check_well_formed(doc: &str) -> Result<(), String> {
        let b = doc.as_bytes();
        let mut stack: Vec<&str> = Vec::new();
        let mut i = 0;
        let mut roots = 0;
        let check_entities = |text: &str| -> Result<(), String> {
            let mut rest = text;
            while let Some(p) = rest.find('&') {
                let tail = &rest[p + 1..];
                let end = tail.find(';').ok_or("unterminated entity")?;
                let name = &tail[..end];
                let ok = matches!(name, "amp" | "lt" | "gt" | "quot" | "apos")
                    || (name.starts_with('#') && name[1..].chars().all(|c| c.is_ascii_digit()));
                if !ok {
                    return Err(format!("bad entity &{name};"));
                }
                rest = &tail[end + 1..];
            }
            Ok(())
        };
        while i < b.len() {
            if b[i] == b'<' {
                let end = doc[i..].find('>').ok_or("unterminated tag")? + i;
                let tag = &doc[i + 1..end];
                if let Some(name) = tag.strip_prefix('/') {
                    let open = stack.pop().ok_or(format!("unmatched </{name}>"))?;
                    if open != name.trim() {
                        return Err(format!("<{open}> closed by </{name}>"));
                    }
                } else {
                    let self_closing = tag.ends_with('/');
                    let body = tag.trim_end_matches('/');
                    let name_end = body.find(char::is_whitespace).unwrap_or(body.len());
                    let name = &body[..name_end];
                    if name.is_empty()
                        || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
                    {
                        return Err(format!("bad tag name {name:?}"));
                    }
                    // Attributes: name="value" pairs.
                    let mut attrs = body[name_end..].trim();
                    while !attrs.is_empty() {
                        let eq = attrs
                            .find("=\"")
                            .ok_or(format!("bad attribute in <{tag}>"))?;
                        let an = &attrs[..eq];
                        if an.is_empty() || an.contains(|c: char| c.is_whitespace() || c == '"') {
                            return Err(format!("bad attribute name {an:?}"));
                        }
                        let val_end =
                            attrs[eq + 2..].find('"').ok_or("unterminated value")? + eq + 2;
                        let val = &attrs[eq + 2..val_end];
                        if val.contains('<') {
                            return Err("< in attribute".into());
                        }
                        check_entities(val)?;
                        attrs = attrs[val_end + 1..].trim_start();
                    }
                    if stack.is_empty() {
                        roots += 1;
                    }
                    if !self_closing {
                        stack.push(name);
                    }
                }
                i = end + 1;
            } else {
                let end = doc[i..].find('<').map_or(b.len(), |p| p + i);
                let text = &doc[i..end];
                if stack.is_empty() && !text.trim().is_empty() {
                    return Err("text outside root".into());
                }
                if text.contains('>') {
                    // Allowed by XML, but we always escape it.
                    return Err("unescaped > in text".into());
                }
                check_entities(text)?;
                i = end;
            }
        }
        if !stack.is_empty() {
            return Err(format!("unclosed {stack:?}"));
        }
        if roots != 1 {
            return Err(format!("{roots} root elements"));
        }
        Ok(())
    }

    fn sample_figure() -> Figure {
        let n = 2000;
        let trace: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 * 0.02;
                (t, (t).sin() + 0.3 * (3.1 * t).cos())
            })
            .collect();
        let phase: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 * 0.02;
                ((t).sin() * (-0.02 * t).exp(), (t).cos() * (-0.02 * t).exp())
            })
            .collect();
        let scatter: Vec<(f64, f64)> = (0..50_000)
            .map(|i| {
                let w = 0.5 + 1.5 * (i % 500) as f64 / 500.0;
                let j = (i / 500) as f64;
                (w, (w * 7.0 + j * 0.37).sin() * w)
            })
            .collect();
        let spectrum: Vec<(f64, f64)> = (0..1024)
            .map(|i| {
                let f = i as f64 / 1024.0 * 5.0;
                let peak = |c: f64, a: f64| a / (1.0 + ((f - c) / 0.02).powi(2));
                (
                    f,
                    1e-6 + peak(1.0, 1.0) + peak(2.0, 0.05) + peak(3.0, 0.002),
                )
            })
            .collect();
        Figure {
            title: "Worm + helical pair: ζ = 0.05, β_b = 1 <test> & more".into(),
            columns: 2,
            panels: vec![
                Panel {
                    series: vec![
                        Series::line("x(τ)", trace.clone()),
                        Series::line(
                            "x′(τ)",
                            trace.iter().map(|&(t, x)| (t, 0.5 * x + 0.2)).collect(),
                        )
                        .with_style(Style::Line { width: 1.0 }),
                    ],
                    markers_x: vec![(10.0, "transient end".into())],
                    ..Panel::new("Time trace", "τ", "x")
                },
                Panel {
                    series: vec![Series::line("", phase)],
                    ..Panel::new("Phase plane", "x", "x′")
                },
                Panel {
                    series: vec![Series::scatter("", scatter)],
                    ..Panel::new("Bifurcation (50 000 points)", "ω", "x at τ = 2πk/ω")
                },
                Panel {
                    series: vec![Series::line("|X(f)|", spectrum)],
                    log_y: true,
                    markers_x: vec![(1.0, "ω".into()), (2.0, "2ω".into()), (3.0, "3ω".into())],
                    ..Panel::new("Spectrum", "f / f_mesh", "amplitude")
                },
            ],
            panel_width: 480.0,
            panel_height: 320.0,
        }
    }

    fn assert_ticks(got: Vec<f64>, want: &[f64]) {
        assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() <= 1e-12 * w.abs().max(1.0),
                "{got:?} vs {want:?}"
            );
        }
    }

    #[test]
    fn nice_ticks_unit_range() {
        let t = nice_ticks(0.0, 1.0, 5);
        assert_eq!(t, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]); // exact doubles
    }

    #[test]
    fn nice_ticks_small_range() {
        assert_ticks(nice_ticks(0.0013, 0.0071, 5), &[0.002, 0.004, 0.006]);
        assert_ticks(
            nice_ticks(0.0013, 0.0071, 10),
            &[0.002, 0.003, 0.004, 0.005, 0.006, 0.007],
        );
        assert_ticks(
            nice_ticks(0.0013, 0.0071, 12),
            &[
                0.0015, 0.002, 0.0025, 0.003, 0.0035, 0.004, 0.0045, 0.005, 0.0055, 0.006, 0.0065,
                0.007,
            ],
        );
    }

    #[test]
    fn nice_ticks_negative_and_reversed() {
        assert_ticks(nice_ticks(-37.0, -2.0, 4), &[-30.0, -20.0, -10.0]);
        assert_ticks(nice_ticks(-1.0, 1.0, 4), &[-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert_ticks(nice_ticks(1.0, -1.0, 4), &[-1.0, -0.5, 0.0, 0.5, 1.0]);
        // No -0.0 sneaks in.
        assert!(nice_ticks(-1.0, 1.0, 4)[2].is_sign_positive());
    }

    #[test]
    fn nice_ticks_degenerate() {
        assert_eq!(nice_ticks(3.5, 3.5, 5), vec![3.5]);
        assert!(nice_ticks(f64::NAN, 1.0, 5).is_empty());
        assert!(nice_ticks(0.0, f64::INFINITY, 5).is_empty());
        assert_ticks(nice_ticks(0.0, 1.0, 0), &[0.0, 1.0]);
        // Padded constant range gives ticks around the value.
        let (lo, hi) = pad_range(5.0, 5.0);
        assert_eq!((lo, hi), (4.5, 5.5));
        assert!(nice_ticks(lo, hi, 5).contains(&5.0));
        assert_eq!(pad_range(0.0, 0.0), (-1.0, 1.0));
    }

    #[test]
    fn tick_labels() {
        assert_eq!(linear_labels(&[0.0, 0.2, 1.0], -1), ["0.0", "0.2", "1.0"]);
        assert_eq!(linear_labels(&[-10.0, 0.0, 10.0], 1), ["-10", "0", "10"]);
        assert_eq!(linear_labels(&[1e-6, 2e-6], -6), ["1e-6", "2e-6"]);
        assert_eq!(linear_labels(&[0.0, 1.5e-6], -7), ["0", "1.5e-6"]);
        assert_eq!(linear_labels(&[2e7, 4e7], 7), ["2e7", "4e7"]);
        assert_eq!(fixed(-0.0001, 2), "0.00");
    }

    #[test]
    fn log_tick_decades() {
        assert_eq!(log_ticks(-3, 1, 10), vec![-3, -2, -1, 0, 1]);
        assert_eq!(log_ticks(1, -3, 10), vec![-3, -2, -1, 0, 1]);
        assert_eq!(log_ticks(-12, 0, 5), vec![-12, -9, -6, -3, 0]);
        assert_eq!(log_ticks(2, 2, 5), vec![2]);
    }

    #[test]
    fn log_panel_drops_non_positive_and_labels_powers() {
        let fig = Figure {
            panels: vec![Panel {
                series: vec![Series::line(
                    "",
                    vec![
                        (0.0, 0.001),
                        (1.0, -5.0),
                        (2.0, 0.0),
                        (3.0, 0.02),
                        (4.0, 3.0),
                    ],
                )],
                log_y: true,
                ..Panel::new("spec", "f", "A")
            }],
            ..Figure::default()
        };
        let svg = fig.to_svg();
        check_well_formed(&svg).unwrap();
        for k in -3..=1 {
            assert!(svg.contains(&format!(">{k}</tspan>")), "missing 10^{k}");
        }
        assert!(!svg.contains(">-4</tspan>") && !svg.contains(">2</tspan>"));
        // The line is broken at the two dropped points: two subpaths.
        let d = series_paths(&svg);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].matches('M').count(), 2, "{}", d[0]);
    }

    fn series_paths(svg: &str) -> Vec<String> {
        svg.lines()
            .filter(|l| l.starts_with("<path class=\"series\""))
            .map(|l| {
                let a = l.find(" d=\"").unwrap() + 4;
                let b = l[a..].find('"').unwrap() + a;
                l[a..b].to_string()
            })
            .collect()
    }

    #[test]
    fn xml_escaping() {
        assert_eq!(
            escape_xml("a<b & c>\"d\"'"),
            "a&lt;b &amp; c&gt;&quot;d&quot;&apos;"
        );
        assert_eq!(escape_xml("ζ β_b\u{1}x"), "ζ β_bx");
        let fig = Figure {
            title: "<script>&".into(),
            panels: vec![Panel {
                series: vec![
                    Series::line("a<1", vec![(0.0, 0.0), (1.0, 1.0)]),
                    Series::line("b&2", vec![(0.0, 1.0), (1.0, 0.0)]),
                ],
                markers_x: vec![(0.5, "\"m\"".into())],
                ..Panel::new("ζ < 0.1 & β_b", "x<", "y&")
            }],
            ..Figure::default()
        };
        let svg = fig.to_svg();
        check_well_formed(&svg).unwrap();
        assert!(svg.contains("&lt;script&gt;&amp;"));
        assert!(svg.contains("ζ &lt; 0.1 &amp; β_b"));
        assert!(svg.contains("a&lt;1") && svg.contains("b&amp;2"));
        assert!(!svg.contains("<script"));
    }

    #[test]
    fn nan_and_infinite_points_are_skipped() {
        let pts = vec![
            (0.0, 0.0),
            (1.0, f64::NAN),
            (2.0, 2.0),
            (f64::INFINITY, 3.0),
            (3.0, 3.0),
            (4.0, f64::NEG_INFINITY),
        ];
        let fig = Figure {
            panels: vec![Panel {
                series: vec![Series::line("", pts.clone()), Series::scatter("", pts)],
                ..Panel::default()
            }],
            ..Figure::default()
        };
        let svg = fig.to_svg();
        check_well_formed(&svg).unwrap();
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        let d = series_paths(&svg);
        assert_eq!(d.len(), 2);
        assert_eq!(
            d[0].matches('M').count(),
            3,
            "line broken at gaps: {}",
            d[0]
        );
        assert_eq!(
            d[1].matches(['M', 'm']).count(),
            3,
            "three finite dots: {}",
            d[1]
        );
        // Range comes from finite points only: x ticks up to 3.
        assert!(svg.contains(">3.0</text>") || svg.contains(">3</text>"));
    }

    #[test]
    fn empty_panels_and_series() {
        let fig = Figure {
            panels: vec![
                Panel::new("empty", "x", "y"),
                Panel {
                    series: vec![
                        Series::line("a", vec![]),
                        Series::line("b", vec![(f64::NAN, 1.0)]),
                    ],
                    ..Panel::new("no finite", "x", "y")
                },
                Panel {
                    series: vec![Series::line("neg", vec![(0.0, -1.0)])],
                    log_y: true,
                    ..Panel::default()
                },
            ],
            columns: 3,
            ..Figure::default()
        };
        let svg = fig.to_svg();
        check_well_formed(&svg).unwrap();
        assert_eq!(svg.matches(">no data</text>").count(), 3);
        assert_eq!(svg.matches("class=\"frame\"").count(), 3);
        assert!(series_paths(&svg).is_empty());
        // Empty figure is still a valid document.
        check_well_formed(&Figure::default().to_svg()).unwrap();
    }

    #[test]
    fn constant_series_gets_padded_range() {
        let fig = Figure {
            panels: vec![Panel {
                series: vec![Series::line("", vec![(1.0, 7.0), (1.0, 7.0)])],
                ..Panel::default()
            }],
            ..Figure::default()
        };
        let svg = fig.to_svg();
        check_well_formed(&svg).unwrap();
        assert!(!svg.contains("NaN"));
        assert!(svg.contains(">7.0</text>"), "{svg}");
        assert!(svg.contains(">1.00</text>") || svg.contains(">1.0</text>"));
    }

    #[test]
    fn four_panels_four_frames_and_well_formed() {
        let svg = sample_figure().to_svg();
        check_well_formed(&svg).unwrap();
        assert_eq!(svg.matches("<rect class=\"frame\"").count(), 4);
        assert_eq!(svg.matches("<g class=\"panel\"").count(), 4);
        // 2 × 2 grid of 480 × 320 cells plus the title strip.
        assert!(
            svg.starts_with(
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"960\" height=\"670\""
            )
        );
        // Legend only in the panel with two named series.
        assert_eq!(svg.matches("class=\"legend\"").count(), 1);
        // 50 000 scatter points and 5 000 line points stay compact.
        assert!(svg.len() < 1_000_000, "{} bytes", svg.len());
    }

    #[test]
    fn deterministic_bytes() {
        let a = sample_figure().to_svg();
        let b = sample_figure().to_svg();
        assert_eq!(a, b);
        assert_eq!(a, sample_figure().clone().to_svg());
    }

    #[test]
    fn fixed_ranges_clip_and_markers_outside_skipped() {
        let fig = Figure {
            panels: vec![Panel {
                series: vec![Series::line(
                    "",
                    vec![(-1e300, 0.0), (0.5, 0.5), (1e300, 1.0)],
                )],
                x_range: Some((1.0, 0.0)), // reversed: swapped
                y_range: Some((0.0, 1.0)),
                markers_x: vec![(2.0, "outside".into()), (0.25, "inside".into())],
                ..Panel::default()
            }],
            ..Figure::default()
        };
        let svg = fig.to_svg();
        check_well_formed(&svg).unwrap();
        assert!(svg.contains(">inside</text>") && !svg.contains("outside"));
        assert!(svg.contains("clip-path=\"url(#gs-clip-0)\""));
        assert_eq!(svg.matches("class=\"marker\"").count(), 1);
    }

    /// Decodes the `M/m/l/h/v` paths we write into absolute subpaths (px).
    fn decode_path(d: &str) -> Vec<Vec<(f64, f64)>> {
        let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
        let (mut x, mut y) = (0.0, 0.0);
        let mut cmd = ' ';
        let mut nums: Vec<f64> = Vec::new();
        let mut flush = |cmd: char, nums: &mut Vec<f64>, x: &mut f64, y: &mut f64| {
            match cmd {
                'M' | 'm' => {
                    if cmd == 'M' {
                        (*x, *y) = (nums[0], nums[1]);
                    } else {
                        (*x, *y) = (*x + nums[0], *y + nums[1]);
                    }
                    out.push(vec![(*x, *y)]);
                    assert_eq!(nums.len(), 2);
                }
                'l' => {
                    for c in nums.chunks(2) {
                        (*x, *y) = (*x + c[0], *y + c[1]);
                        out.last_mut().unwrap().push((*x, *y));
                    }
                }
                'h' => {
                    *x += nums[0];
                    out.last_mut().unwrap().push((*x, *y));
                }
                'v' => {
                    *y += nums[0];
                    out.last_mut().unwrap().push((*x, *y));
                }
                ' ' => {}
                c => panic!("unexpected command {c}"),
            }
            nums.clear();
        };
        let mut tok = String::new();
        for c in d.chars().chain(std::iter::once('E')) {
            if c.is_ascii_digit() || c == '.' || (c == '-' && tok.is_empty()) {
                tok.push(c);
                continue;
            }
            if !tok.is_empty() {
                nums.push(tok.parse().unwrap());
                tok.clear();
            }
            if c == '-' {
                tok.push(c);
            } else if c.is_ascii_alphabetic() {
                flush(cmd, &mut nums, &mut x, &mut y);
                cmd = c;
            }
        }
        out
    }

    fn frame_rect(svg: &str) -> (f64, f64, f64, f64) {
        let l = svg
            .lines()
            .find(|l| l.starts_with("<rect class=\"frame\""))
            .unwrap();
        let attr = |name: &str| -> f64 {
            let a = l.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            let b = l[a..].find('"').unwrap() + a;
            l[a..b].parse().unwrap()
        };
        (attr("x"), attr("y"), attr("width"), attr("height"))
    }

    #[test]
    fn relative_paths_decode_to_exact_positions() {
        let pts = vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0), (0.25, 0.75)];
        for style in [
            Style::Line { width: 1.0 },
            Style::Scatter { radius: 1.0 },
            Style::Steps { width: 1.0 },
        ] {
            let fig = Figure {
                panels: vec![Panel {
                    series: vec![Series::line("", pts.clone()).with_style(style)],
                    x_range: Some((0.0, 1.0)),
                    y_range: Some((0.0, 1.0)),
                    ..Panel::new("t", "x", "y")
                }],
                ..Figure::default()
            };
            let svg = fig.to_svg();
            check_well_formed(&svg).unwrap();
            let (fx, fy, fw, fh) = frame_rect(&svg);
            let expect: Vec<(f64, f64)> = pts
                .iter()
                .map(|&(x, y)| (fx + x * fw, fy + fh - y * fh))
                .collect();
            let got: Vec<(f64, f64)> = decode_path(&series_paths(&svg)[0]).concat();
            let got: Vec<(f64, f64)> = match style {
                // Steps insert the corner points; keep every other vertex.
                Style::Steps { .. } => {
                    assert_eq!(got.len(), 2 * pts.len() - 1, "{got:?}");
                    got.iter().step_by(2).copied().collect()
                }
                // Each dot is a move plus a zero-length `h0`.
                Style::Scatter { .. } => {
                    assert_eq!(got.len(), 2 * pts.len(), "{got:?}");
                    got.iter().step_by(2).copied().collect()
                }
                Style::Line { .. } => got,
            };
            assert_eq!(got.len(), expect.len(), "{style:?}: {got:?}");
            for (g, e) in got.iter().zip(&expect) {
                assert!(
                    (g.0 - e.0).abs() < 0.051 && (g.1 - e.1).abs() < 0.051,
                    "{style:?}: {got:?} vs {expect:?}"
                );
            }
        }
    }

    #[test]
    fn scatter_dedups_identical_pixels() {
        let pts: Vec<(f64, f64)> = (0..10_000)
            .map(|i| ((i % 3) as f64, (i % 2) as f64))
            .collect();
        let fig = Figure {
            panels: vec![Panel {
                series: vec![Series::scatter("", pts)],
                ..Panel::default()
            }],
            ..Figure::default()
        };
        let d = series_paths(&fig.to_svg());
        assert_eq!(d[0].matches(['M', 'm']).count(), 6);
    }

    #[test]
    fn number_formatting() {
        assert_eq!(num(12.34), "12.3");
        assert_eq!(num(12.0), "12");
        assert_eq!(num(-0.04), "0");
        assert_eq!(num(-0.46), "-0.5");
        assert_eq!(Color(0, 0x72, 0xB2).hex(), "#0072b2");
    }

    #[test]
    #[ignore = "writes /tmp/edge.svg for a visual check"]
    fn write_edge_cases() {
        let tiny: Vec<(f64, f64)> = (0..200)
            .map(|i| (i as f64 * 1e-4, 1e-7 * (i as f64 * 0.1).sin()))
            .collect();
        let big: Vec<(f64, f64)> = (0..200)
            .map(|i| (-(i as f64), 1e7 + 3e6 * (i as f64 * 0.05).cos()))
            .collect();
        let steps: Vec<(f64, f64)> = (0..12).map(|i| (i as f64, ((i * 7) % 5) as f64)).collect();
        let wide_log: Vec<(f64, f64)> = (1..400)
            .map(|i| (i as f64, 10f64.powf(-(i as f64) / 20.0)))
            .collect();
        let fig = Figure {
            title: String::new(),
            columns: 3,
            panels: vec![
                Panel {
                    series: vec![Series::line("tiny", tiny)],
                    ..Panel::new("1e-7 amplitude", "t [s]", "x [m]")
                },
                Panel {
                    series: vec![Series::line("", big)],
                    ..Panel::new("large, negative x", "", "")
                },
                Panel {
                    series: vec![
                        Series::line("steps", steps.clone())
                            .with_style(Style::Steps { width: 2.0 }),
                        Series::scatter("pts", steps).with_style(Style::Scatter { radius: 3.0 }),
                        Series::line("const", vec![(0.0, 2.5), (11.0, 2.5)]),
                    ],
                    ..Panel::new("steps + legend", "k", "n")
                },
                Panel {
                    series: vec![Series::line("", vec![(0.0, 7.0), (1.0, 7.0)])],
                    ..Panel::new("constant", "x", "y")
                },
                Panel::new("empty", "x", "y"),
                Panel {
                    series: vec![Series::line("", wide_log)],
                    log_y: true,
                    ..Panel::new("20 decades", "i", "A")
                },
            ],
            panel_width: 300.0,
            panel_height: 220.0,
        };
        std::fs::write("/tmp/edge.svg", fig.to_svg()).unwrap();
    }

    #[test]
    #[ignore = "writes /tmp/sample.svg for a visual check"]
    fn write_sample() {
        std::fs::write("/tmp/sample.svg", sample_figure().to_svg()).unwrap();
    }
}
