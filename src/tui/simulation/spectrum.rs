//! The spectrum panel: the amplitude spectrum of x on a log scale, as
//! stems, frequency in multiples of the mesh frequency.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::Line;
use ratatui::widgets::{Dataset, GraphType, Widget};

use super::view_model::Response;
use crate::tui::theme;
use crate::tui::widgets::{fits, panel, render_chart_with_y_labels};

/// Highest frequency shown, in multiples of the mesh frequency.
pub const SPECTRUM_MAX: f64 = 4.0;

/// Amplitude spectrum of x, log scale, frequency in multiples of the mesh frequency.
pub struct SpectrumPanel<'a> {
    /// The response, if any yet.
    pub response: Option<&'a Response>,
    /// Chart marker.
    pub marker: Marker,
}

impl Widget for SpectrumPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = panel(" spectrum |X|, f/f_mesh ".into());
        let Some(r) = self.response else {
            return block.render(area, buf);
        };
        if !fits(area) {
            return block.render(area, buf);
        }
        let fmax = r
            .spectrum
            .last()
            .map(|p| p.0)
            .unwrap_or(SPECTRUM_MAX)
            .clamp(1e-3, SPECTRUM_MAX);
        let shown: Vec<(f64, f64)> = r.spectrum.iter().copied().filter(|p| p.0 <= fmax).collect();
        let top = shown.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let top = if top.is_finite() { top.ceil() } else { 0.0 };
        let yb = [top - 6.0, top];
        // Stems from the floor up, like a bar chart, so peaks stand out.
        let stems: Vec<(f64, f64)> = shown
            .iter()
            .flat_map(|p| [(p.0, yb[0]), (p.0, p.1.max(yb[0])), (p.0, yb[0])])
            .collect();
        let ylabels = [yb[0], yb[0] + 3.0, yb[1]]
            .iter()
            .map(|e| Line::from(format!("1e{e:.0}")))
            .collect::<Vec<_>>();
        let data = Dataset::default()
            .graph_type(GraphType::Line)
            .marker(self.marker)
            .style(Style::new().fg(theme::SPECTRUM))
            .data(&stems);
        let x_bounds = [0.0, fmax];
        render_chart_with_y_labels(vec![data], block, x_bounds, (yb, ylabels), area, buf);
    }
}
