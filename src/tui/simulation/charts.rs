//! The response charts: time trace, Poincaré scatter (or phase plane) and the
//! amplitude spectrum.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::Line;
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Widget};

use super::view_model::Response;
use crate::tui::theme;
use crate::tui::widgets::{bounds, fits, labels, note, panel};

/// A chart with dim numeric axes over `xb` × `yb`, labels sized to the area.
fn render_chart(
    sets: Vec<Dataset<'_>>,
    block: Block<'_>,
    xb: [f64; 2],
    yb: [f64; 2],
    area: Rect,
    buf: &mut Buffer,
) {
    Chart::new(sets)
        .block(block)
        .x_axis(
            Axis::default()
                .bounds(xb)
                .labels(labels(xb, area.width))
                .style(theme::DIM),
        )
        .y_axis(
            Axis::default()
                .bounds(yb)
                .labels(labels(yb, area.height * 3))
                .style(theme::DIM),
        )
        .render(area, buf);
}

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
        let xb = [0.0, fmax];
        Chart::new(vec![
            Dataset::default()
                .graph_type(GraphType::Line)
                .marker(self.marker)
                .style(Style::new().fg(theme::SPECTRUM))
                .data(&stems),
        ])
        .block(block)
        .x_axis(
            Axis::default()
                .bounds(xb)
                .labels(labels(xb, area.width))
                .style(theme::DIM),
        )
        .y_axis(Axis::default().bounds(yb).labels(ylabels).style(theme::DIM))
        .render(area, buf);
    }
}
