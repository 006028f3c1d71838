//! The map view: the regime map over two sliders drawn with half-blocks (two
//! cells per character, `▀` with the upper cell as foreground and the lower
//! one as background), in the 16 named colours, with the cursor (white), the
//! current point (grey), the progress or the legend on top and the cursor
//! cell's evidence below.
//!
//! Layout: y grows upwards; each cell is `sx` characters wide and `hy` half
//! rows tall, the largest integers that fit. Cells not computed yet stay
//! blank.

use gearscope::analysis::RegimeKind;
use gearscope::regime_map::Cell;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{LineGauge, Widget};

use super::app::{App, SLIDERS};
use super::charts::{note, panel};
use super::data::fmt_num;
use super::map::{MapState, nearest};
use super::theme;

/// The map panel of `app` (draws nothing when the view is closed).
pub struct MapPanel<'a>(pub &'a App);

/// Colour and short legend label of a cell's class.
pub fn class_color(c: &Cell) -> (Color, &'static str) {
    theme::map_class(c.regime, c.period)
}

/// The evidence of the cursor cell: its class and numbers, then where it is.
fn evidence(m: &MapState) -> [String; 3] {
    let (xd, yd) = (SLIDERS[m.xi], SLIDERS[m.yi]);
    let x = m.spec.x.values()[m.cursor.0];
    let y = m.spec.y.values()[m.cursor.1];
    let with_unit = |v: f64, u: &str| {
        if u.is_empty() {
            fmt_num(v)
        } else {
            format!("{} {u}", fmt_num(v))
        }
    };
    let at = format!(
        "at {} {}, {} {}",
        xd.label,
        with_unit(x, xd.unit()),
        yd.label,
        with_unit(y, yd.unit())
    );
    let Some(c) = m.cursor_cell() else {
        return ["not computed yet".to_string(), String::new(), at];
    };
    let class = match (c.regime, c.period) {
        (RegimeKind::Periodic, Some(p)) => format!("period-{p}"),
        (k, _) => k.as_str().to_string(),
    };
    let o = |v: Option<f64>, d: usize| {
        v.map_or("—".to_string(), |v| format!("{v:.d$}").replace('-', "−"))
    };
    [
        format!(
            "{class} · λ1 {} · K {}",
            o(c.lyapunov, 3),
            o(c.zero_one_k, 2)
        ),
        format!(
            "impact {} · gap {:.0}%",
            c.impact.as_str(),
            100.0 * c.dead_zone_fraction
        ),
        at,
    ]
}

/// The head line: progress while running, else the legend of classes present.
fn head(m: &MapState, area: Rect, buf: &mut Buffer) {
    if m.running {
        LineGauge::default()
            .filled_style(theme::BUSY)
            .unfilled_style(theme::DIM)
            .label(Line::styled(
                format!("mapping {:>3.0}% ", 100.0 * m.progress()),
                theme::BUSY,
            ))
            .ratio(m.progress().clamp(0.0, 1.0))
            .render(area, buf);
        return;
    }
    if let Some(e) = &m.error {
        Line::styled(format!("map failed: {e}"), theme::ERROR).render(area, buf);
        return;
    }
    let mut seen: Vec<(Color, &str)> = Vec::new();
    for c in m.cells.iter().flatten() {
        let k = class_color(c);
        if !seen.contains(&k) {
            seen.push(k);
        }
    }
    let order = ["1", "2", "3", "4", "5-8", ">8", "QP", "chaos", "?"];
    seen.sort_by_key(|(_, l)| order.iter().position(|o| o == l));
    let mut spans: Vec<Span> = Vec::new();
    for (color, label) in seen {
        spans.push(Span::styled("█", Style::new().fg(color)));
        spans.push(Span::raw(format!("{label} ")));
    }
    if let Some(ms) = m.elapsed_ms {
        spans.push(Span::styled(
            format!("{:.1} s", ms as f64 / 1e3),
            theme::DIM,
        ));
    }
    Line::from(spans).render(area, buf);
}

/// The colour of cell (ix, iy), with the cursor and the current point marked.
fn cell_color(m: &MapState, point: (usize, usize), ix: usize, iy: usize) -> Color {
    if (ix, iy) == m.cursor {
        return theme::MAP_CURSOR;
    }
    if (ix, iy) == point {
        return theme::MAP_POINT;
    }
    m.cells[iy * m.spec.x.n + ix]
        .as_ref()
        .map_or(theme::MAP_EMPTY, |c| class_color(c).0)
}

/// The grid with its axis labels.
fn grid(app: &App, m: &MapState, area: Rect, buf: &mut Buffer) {
    let (nx, ny) = (m.spec.x.n, m.spec.y.n);
    let label_w = 6u16;
    if area.width <= label_w + 4 || area.height < 3 {
        note(area, buf, "enlarge the terminal", theme::DIM);
        return;
    }
    let avail_w = (area.width - label_w) as usize;
    let avail_h2 = 2 * (area.height as usize - 1); // half rows, one line for x labels
    let sx = (avail_w / nx).max(1);
    let hy = (avail_h2 / ny).max(1);
    let cols = (nx * sx).min(avail_w);
    let rows = (ny * hy).div_ceil(2).min(area.height as usize - 1);
    let point = (
        nearest(&m.spec.x, app.preset.get_f64(&m.spec.x.key)),
        nearest(&m.spec.y, app.preset.get_f64(&m.spec.y.key)),
    );
    let x0 = area.x + label_w;
    for r in 0..rows {
        for c in 0..cols {
            let ix = c / sx;
            let half = |h: usize| -> Color {
                if h >= ny * hy {
                    return theme::MAP_EMPTY;
                }
                let iy = ny - 1 - h / hy;
                cell_color(m, point, ix, iy)
            };
            let (top, bottom) = (half(2 * r), half(2 * r + 1));
            if let Some(cell) = buf.cell_mut((x0 + c as u16, area.y + r as u16)) {
                cell.set_char('▀').set_fg(top).set_bg(bottom);
            }
        }
    }
    let ys = m.spec.y.values();
    let xs = m.spec.x.values();
    let lab = |v: f64| {
        let s = fmt_num(v);
        s.chars().take(label_w as usize - 1).collect::<String>()
    };
    buf.set_string(area.x, area.y, lab(ys[ny - 1]), theme::DIM);
    buf.set_string(area.x, area.y + rows as u16 - 1, lab(ys[0]), theme::DIM);
    let by = area.y + rows as u16;
    buf.set_string(x0, by, fmt_num(xs[0]), theme::DIM);
    let last = fmt_num(xs[nx - 1]);
    let lx = (x0 + cols as u16).saturating_sub(last.chars().count() as u16);
    buf.set_string(lx, by, last, theme::DIM);
}

impl Widget for MapPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let Some(m) = &app.map.open else {
            return;
        };
        let (xd, yd) = (SLIDERS[m.xi], SLIDERS[m.yi]);
        let unit = |u: &str| {
            if u.is_empty() {
                String::new()
            } else {
                format!(" [{u}]")
            }
        };
        let width = area.width.saturating_sub(2) as usize;
        let title = [
            format!(
                " map: {}{} × {}{} ",
                xd.label,
                unit(xd.unit()),
                yd.label,
                unit(yd.unit())
            ),
            format!(" map: {} × {} ", xd.label, yd.label),
            " map ".to_string(),
        ]
        .into_iter()
        .find(|t| t.chars().count() <= width)
        .unwrap_or_default();
        let block = panel(title).title_bottom(
            Line::styled(" ←→↑↓ cell · Enter load · x y axes · Esc ", theme::DIM).right_aligned(),
        );
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.height < 6 {
            return;
        }
        let [h, body, what, why, at] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Fill(1),
            Constraint::Length(1),
            Constraint::Length(1),
            Constraint::Length(1),
        ])
        .areas(inner);
        head(m, h, buf);
        grid(app, m, body, buf);
        let [a, b, c] = evidence(m);
        let cut = |s: String, w: u16| s.chars().take(w as usize).collect::<String>();
        Line::styled(cut(a, what.width), theme::VALUE).render(what, buf);
        Line::styled(cut(b, why.width), theme::VALUE).render(why, buf);
        Line::styled(cut(c, at.width), theme::DIM).render(at, buf);
    }
}

#[cfg(test)]
mod tests {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use ratatui::style::Color;

    use crate::tui::map::tests::app_with_map;

    #[test]
    fn the_map_fits_80x24_in_half_blocks_with_evidence() {
        let app = app_with_map();
        let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
        t.draw(|f| f.render_widget(&app, f.area())).unwrap();
        let buf = t.backend().buffer().clone();
        let text: String = buf.content().iter().map(|c| c.symbol()).collect();
        let lines: Vec<String> = text
            .chars()
            .collect::<Vec<_>>()
            .chunks(80)
            .map(|l| l.iter().collect())
            .collect();
        let screen = lines.join("\n");
        assert!(text.contains("map: backlash b"), "title");
        assert!(text.contains("chaos"), "legend");
        assert!(
            text.contains("impact single-sided · gap 25%"),
            "impact\n{screen}"
        );
        assert!(
            text.contains("period-1 · λ1 −0.060 · K 0.00")
                || text.contains("chaotic · λ1 0.050 · K 0.00"),
            "evidence\n{screen}"
        );
        let halves: Vec<_> = buf.content().iter().filter(|c| c.symbol() == "▀").collect();
        assert!(halves.len() >= 32 * 10, "{} half-block cells", halves.len());
        // Both regimes drawn, the cursor in white, all in named colours.
        assert!(
            halves
                .iter()
                .any(|c| c.fg == Color::Green || c.bg == Color::Green)
        );
        assert!(
            halves
                .iter()
                .any(|c| c.fg == Color::Red || c.bg == Color::Red)
        );
        assert!(
            halves
                .iter()
                .any(|c| c.fg == Color::White || c.bg == Color::White)
        );
        assert!(
            buf.content()
                .iter()
                .all(|c| !matches!(c.fg, Color::Rgb(..) | Color::Indexed(_)))
        );
    }
}
