//! The Poincaré panel: the stroboscopic points (x, x′) in the regime's
//! colour, with the phase plane under them when asked for.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::widgets::{Dataset, GraphType, Widget};

use super::view_model::Response;
use crate::tui::theme;
use crate::tui::widgets::{bounds, fits, panel, render_chart};

/// Poincaré scatter (x, x′); with `phase` the trajectory is drawn under it.
pub struct PoincarePanel<'a> {
    /// The response, if any yet.
    pub response: Option<&'a Response>,
    /// Chart marker.
    pub marker: Marker,
    /// Draw the phase plane under the Poincaré points.
    pub phase: bool,
}

impl Widget for PoincarePanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let title = if self.phase {
            " phase plane + Poincaré (x, x′) "
        } else {
            " Poincaré (x, x′) "
        };
        let block = panel(title.into());
        let Some(r) = self.response else {
            return block.render(area, buf);
        };
        if !fits(area) {
            return block.render(area, buf);
        }
        let xs = r.poincare.iter().map(|p| &p.0);
        let vs = r.poincare.iter().map(|p| &p.1);
        let (xb, yb) = if self.phase {
            (
                bounds(xs.chain(r.phase.iter().map(|p| &p.0)), 0.08),
                bounds(vs.chain(r.phase.iter().map(|p| &p.1)), 0.08),
            )
        } else {
            (bounds(xs, 0.08), bounds(vs, 0.08))
        };
        let mut sets = Vec::new();
        if self.phase {
            sets.push(
                Dataset::default()
                    .graph_type(GraphType::Line)
                    .marker(self.marker)
                    .style(Style::new().fg(theme::PHASE))
                    .data(&r.phase),
            );
        }
        sets.push(
            Dataset::default()
                .graph_type(GraphType::Scatter)
                .marker(self.marker)
                .style(Style::new().fg(theme::kind_color(r.regime.kind)))
                .data(&r.poincare),
        );
        render_chart(sets, block, xb, yb, area, buf);
    }
}
