//! The Poincaré panel: the stroboscopic points (x, x′) in the regime's
//! colour (its symbol in the title), with the phase plane under them when
//! asked for, and the flank lines x = ±β (the dead zone |x| ≤ β between
//! them) wherever they fall inside the plot. A dense section (a chaotic
//! point's, filled in the background: [`crate::tui::dense`]) is drawn as a
//! density instead of single points.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::Line;
use ratatui::widgets::{Dataset, GraphType, Widget};

use super::view_model::Response;
use crate::tui::dense::density::Density;
use crate::tui::theme;
use crate::tui::widgets::{bounds, fits, graph_area, labels, panel, render_chart};

/// Poincaré scatter (x, x′); with `phase` the trajectory is drawn under it.
pub struct PoincarePanel<'a> {
    /// The response, if any yet.
    pub response: Option<&'a Response>,
    /// Chart marker.
    pub marker: Marker,
    /// Draw the phase plane under the Poincaré points.
    pub phase: bool,
    /// The dense section of this point (drawn as a density instead), if any.
    pub dense: Option<&'a [(f64, f64)]>,
    /// The dense section is still filling.
    pub filling: bool,
}

/// `xb` widened to a flank line ±`beta` that lies outside it but within
/// one width of it (the phase plane then shows how close the motion comes
/// to the flank).
fn with_near_flanks(xb: [f64; 2], beta: f64) -> [f64; 2] {
    let span = xb[1] - xb[0];
    let mut out = xb;
    for b in [-beta, beta] {
        if !b.is_finite() || !span.is_finite() {
            continue;
        }
        if b <= out[0] && out[0] - b < span {
            out[0] = b - 0.05 * span;
        } else if b >= out[1] && b - out[1] < span {
            out[1] = b + 0.05 * span;
        }
    }
    out
}

impl Widget for PoincarePanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let what = if self.phase {
            "phase plane + Poincaré (x, x′)"
        } else {
            "Poincaré (x, x′)"
        };
        let Some(r) = self.response else {
            return panel(format!(" {what} ")).render(area, buf);
        };
        let points: &[(f64, f64)] = self.dense.unwrap_or(&r.poincare);
        let symbol = theme::kind_symbol(r.regime.kind);
        let filling = if self.filling { "…" } else { "" };
        // The longest title that fits (at 80 columns the panel is 22 wide).
        let n = points.len();
        let titles = [
            format!(" [{symbol}] {what} {n}{filling} pts "),
            format!(" [{symbol}] Poincaré {n}{filling} pts "),
            format!(" [{symbol}] {n}{filling} pts "),
        ];
        let room = usize::from(area.width.saturating_sub(2));
        let title = titles
            .iter()
            .find(|t| unicode_width::UnicodeWidthStr::width(t.as_str()) <= room)
            .unwrap_or(&titles[2]);
        let block = panel(title.clone());
        if !fits(area) {
            return block.render(area, buf);
        }
        let xs = points.iter().map(|p| &p.0);
        let vs = points.iter().map(|p| &p.1);
        let (xb, yb) = if self.phase {
            (
                bounds(xs.chain(r.phase.iter().map(|p| &p.0)), 0.08),
                bounds(vs.chain(r.phase.iter().map(|p| &p.1)), 0.08),
            )
        } else {
            (bounds(xs, 0.08), bounds(vs, 0.08))
        };
        let beta = r.params.backlash;
        let xb = if self.phase {
            with_near_flanks(xb, beta)
        } else {
            xb
        };
        let flanks: Vec<[(f64, f64); 2]> = [-beta, beta]
            .into_iter()
            .filter(|b| b.is_finite() && *b > xb[0] && *b < xb[1])
            .map(|b| [(b, yb[0]), (b, yb[1])])
            .collect();
        let mut sets = Vec::new();
        for line in &flanks {
            sets.push(
                Dataset::default()
                    .graph_type(GraphType::Line)
                    .marker(Marker::Braille)
                    .style(Style::new().fg(theme::CLEARANCE))
                    .data(line),
            );
        }
        if self.phase {
            sets.push(
                Dataset::default()
                    .graph_type(GraphType::Line)
                    .marker(self.marker)
                    .style(Style::new().fg(theme::PHASE))
                    .data(&r.phase),
            );
        }
        let color = theme::kind_color(r.regime.kind);
        if self.dense.is_none() {
            sets.push(
                Dataset::default()
                    .graph_type(GraphType::Scatter)
                    .marker(self.marker)
                    .style(Style::new().fg(color))
                    .data(points),
            );
        }
        let inner = block.inner(area);
        render_chart(sets, block, xb, yb, area, buf);
        if self.dense.is_some() {
            let yw = labels(yb, area.height * 3).iter().map(Line::width).max();
            let xw = labels(xb, area.width).first().map_or(0, Line::width);
            let graph = graph_area(inner, yw.unwrap_or(0) as u16, xw as u16);
            Density {
                points,
                xb,
                yb,
                color,
            }
            .render(graph, buf);
        }
    }
}
