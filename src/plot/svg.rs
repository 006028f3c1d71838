//! The SVG document: the figure's frame, its title, the panels in their
//! grid cells; text escaping and the estimated text widths.

use super::*;
use crate::numfmt::tenths as num;
use std::fmt::Write;

pub(super) const FONT_FAMILY: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";
pub(super) const TICK_FONT: f64 = 11.0;
pub(super) const LABEL_FONT: f64 = 12.0;
pub(super) const TITLE_FONT: f64 = 13.0;
pub(super) const AXIS_COLOR: &str = "#333";
pub(super) const GRID_COLOR: &str = "#e5e5e5";
/// Coordinates beyond this many px are clamped (they are clipped anyway).
pub(super) const PX_LIMIT: f64 = 1.0e6;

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

pub(super) fn sane_size(v: f64, default: f64, min: f64) -> f64 {
    if v.is_finite() { v.max(min) } else { default }
}

/// Estimated width of a text in px (no font metrics available).
pub(super) fn text_width(s: &str, font: f64) -> f64 {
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
