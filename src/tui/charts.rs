//! The response charts: time trace, Poincaré scatter (or phase plane) and the
//! amplitude spectrum.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Paragraph, Widget};

use super::data::{Response, fmt_num};
use super::theme;

/// Bounds of the finite values, padded; a sane default when empty or flat.
pub fn bounds<'a>(values: impl IntoIterator<Item = &'a f64>, pad: f64) -> [f64; 2] {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return [-1.0, 1.0];
    }
    let span = hi - lo;
    if span <= 1e-4 * lo.abs().max(hi.abs()) + 1e-9 {
        // Flat data (a period-1 Poincaré set, whose spread is the solver's
        // tolerance): centre it in a small window instead of zooming into noise.
        let half = (0.05 * lo.abs()).max(5e-3);
        return [lo - half, hi + half];
    }
    [lo - pad * span, hi + pad * span]
}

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

/// Axis labels: min, middle and max, or only min and max when narrow.
pub fn labels(b: [f64; 2], width: u16) -> Vec<Line<'static>> {
    if width < 36 {
        vec![Line::from(fmt_num(b[0])), Line::from(fmt_num(b[1]))]
    } else {
        vec![
            Line::from(fmt_num(b[0])),
            Line::from(fmt_num(0.5 * (b[0] + b[1]))),
            Line::from(fmt_num(b[1])),
        ]
    }
}

/// One line of `items` (priority, spans) that fits in `width` cells: the
/// items are taken by priority (0 first) while they fit whole, then shown in
/// their original order joined by `sep`. Nothing is cut in the middle.
pub fn fit_items(
    items: Vec<(u8, Vec<Span<'static>>)>,
    sep: Span<'static>,
    width: usize,
) -> Line<'static> {
    let w = |spans: &[Span]| spans.iter().map(|s| s.width()).sum::<usize>();
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by_key(|&i| items[i].0);
    let mut keep = vec![false; items.len()];
    let mut used = 0;
    for i in order {
        let extra = w(&items[i].1) + if used == 0 { 0 } else { sep.width() };
        if used + extra <= width {
            used += extra;
            keep[i] = true;
        }
    }
    let mut out = Vec::new();
    for (i, (_, spans)) in items.into_iter().enumerate() {
        if keep[i] {
            if !out.is_empty() {
                out.push(sep.clone());
            }
            out.extend(spans);
        }
    }
    Line::from(out)
}

/// The panel block of a chart.
pub fn panel(title: String) -> Block<'static> {
    Block::bordered()
        .border_style(theme::BORDER)
        .title(Span::styled(title, theme::TITLE))
}

/// Whether a chart fits in `area` at all (axes need room).
pub fn fits(area: Rect) -> bool {
    area.width >= 12 && area.height >= 5
}

/// Draw a one-line note in the middle of `area` (no data yet, too small…).
pub fn note(area: Rect, buf: &mut Buffer, text: &str, style: Style) {
    if area.is_empty() {
        return;
    }
    let y = area.y + area.height / 2;
    Paragraph::new(Line::styled(text.to_string(), style).centered()).render(
        Rect {
            y,
            height: 1,
            ..area
        },
        buf,
    );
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
