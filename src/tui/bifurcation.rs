//! The bifurcation view: Poincaré x against the focused parameter, coloured
//! by regime, with the current value marked and the sweep's progress.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, LineGauge, Widget};

use super::app::App;
use super::charts::{bounds, fits, labels, note, panel};
use super::data::{Kind, fmt_num};
use super::theme;

/// The bifurcation panel of `app`.
pub struct BifurcationPanel<'a>(pub &'a App);

impl Widget for BifurcationPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let def = app.focused();
        let s = &app.sweep;
        let unit = if def.unit().is_empty() {
            String::new()
        } else {
            format!(" [{}]", def.unit())
        };
        let block = panel(format!(" bifurcation: {}{unit} → Poincaré x ", def.label));
        let inner = block.inner(area);
        block.clone().render(area, buf);
        if inner.is_empty() {
            return;
        }
        let [head, body] =
            Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(inner);
        if s.running {
            LineGauge::default()
                .filled_style(theme::BUSY)
                .unfilled_style(theme::DIM)
                .label(Line::styled(
                    format!("sweeping {:>3.0}% ", 100.0 * s.progress.clamp(0.0, 1.0)),
                    theme::BUSY,
                ))
                .ratio(s.progress.clamp(0.0, 1.0))
                .render(head, buf);
        } else if let Some(e) = &s.error {
            Line::styled(format!("sweep failed: {e}"), theme::ERROR).render(head, buf);
        } else {
            let mut spans = Vec::new();
            for (k, name) in Kind::ALL
                .iter()
                .zip(["periodic", "quasi", "chaotic", "unresolved"])
            {
                spans.push(Span::styled("■ ", Style::new().fg(theme::kind_color(*k))));
                spans.push(Span::styled(format!("{name} "), theme::DIM));
            }
            if let Some(ms) = s.elapsed_ms {
                spans.push(Span::styled(
                    format!(
                        "· {} values in {ms} ms",
                        s.result.as_ref().map_or(0, |r| r.values)
                    ),
                    theme::DIM,
                ));
            }
            Line::from(spans).render(head, buf);
        }
        let Some(view) = &s.result else {
            if !s.running && s.error.is_none() {
                note(body, buf, "press b to sweep", theme::DIM);
            }
            return;
        };
        if view.key != def.key {
            return note(body, buf, "sweeping the focused parameter…", theme::DIM);
        }
        if !fits(body) {
            return;
        }
        let xb = [view.from, view.to.max(view.from + 1e-12)];
        let yb = bounds(view.by_kind.iter().flatten().map(|p| &p.1), 0.05);
        let now = app.value(app.focus);
        let marker_line = [(now, yb[0]), (now, yb[1])];
        let mut sets: Vec<Dataset> = Kind::ALL
            .iter()
            .zip(&view.by_kind)
            .filter(|(_, pts)| !pts.is_empty())
            .map(|(k, pts)| {
                Dataset::default()
                    .graph_type(GraphType::Scatter)
                    .marker(app.marker())
                    .style(Style::new().fg(theme::kind_color(*k)))
                    .data(pts)
            })
            .collect();
        if now.is_finite() && now >= xb[0] && now <= xb[1] {
            sets.push(
                Dataset::default()
                    .graph_type(GraphType::Line)
                    .marker(app.marker())
                    .style(Style::new().fg(Color::Yellow))
                    .data(&marker_line),
            );
        }
        let xlabels = vec![
            Line::from(fmt_num(xb[0])),
            Line::from(format!("now {}", fmt_num(now))),
            Line::from(fmt_num(xb[1])),
        ];
        Chart::new(sets)
            .x_axis(Axis::default().bounds(xb).labels(xlabels).style(theme::DIM))
            .y_axis(
                Axis::default()
                    .bounds(yb)
                    .labels(labels(yb, body.height * 3))
                    .style(theme::DIM),
            )
            .render(body, buf);
    }
}
