//! The time trace panel: x over the last recorded mesh periods, with the
//! clearance lines ±β.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::widgets::{Dataset, GraphType, Widget};

use super::view_model::Response;
use crate::tui::theme;
use crate::tui::widgets::{bounds, fits, note, panel, render_chart};

/// x over the last recorded periods, with the dead zone ±β_b marked.
pub struct TracePanel<'a> {
    /// The response, if any yet.
    pub response: Option<&'a Response>,
    /// Chart marker.
    pub marker: Marker,
}

impl Widget for TracePanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Some(r) = self.response else {
            panel(" x(τ) ".into()).render(area, buf);
            return note(
                panel(String::new()).inner(area),
                buf,
                "waiting for the first result",
                theme::DIM,
            );
        };
        let periods = r.trace.last().map(|p| p.0).unwrap_or(0.0);
        let block = panel(format!(" x(τ), last {:.0} mesh periods ", periods.round()));
        if !fits(area) {
            return block.render(area, buf);
        }
        let xb = [0.0, periods.round().max(1.0)];
        let yb = bounds(r.trace.iter().map(|p| &p.1), 0.08);
        let beta = r.params.backlash;
        let mut sets = Vec::new();
        let lines: Vec<Vec<(f64, f64)>> = [beta, -beta]
            .iter()
            .filter(|b| **b > yb[0] && **b < yb[1])
            .map(|b| vec![(xb[0], *b), (xb[1], *b)])
            .collect();
        for l in &lines {
            sets.push(
                Dataset::default()
                    .graph_type(GraphType::Line)
                    .marker(self.marker)
                    .style(Style::new().fg(theme::CLEARANCE))
                    .data(l),
            );
        }
        sets.push(
            Dataset::default()
                .graph_type(GraphType::Line)
                .marker(self.marker)
                .style(Style::new().fg(theme::TRACE))
                .data(&r.trace),
        );
        render_chart(sets, block, xb, yb, area, buf);
    }
}
