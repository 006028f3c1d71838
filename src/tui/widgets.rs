//! Drawing helpers every panel uses: padded bounds and axis labels of a
//! chart, a line of items that fits its width, a panel's block, a centred
//! note, a centred rectangle for dialogs.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Dataset, Paragraph, Widget};

use super::fmt::fmt_num;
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

/// A centred rectangle of at most `w`×`h` inside `area`.
pub fn centered(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// A chart with dim numeric axes over `xb` × `yb`, labels sized to the area.
pub fn render_chart(
    sets: Vec<Dataset<'_>>,
    block: Block<'_>,
    xb: [f64; 2],
    yb: [f64; 2],
    area: Rect,
    buf: &mut Buffer,
) {
    let y_labels = labels(yb, area.height * 3);
    render_chart_with_y_labels(sets, block, xb, (yb, y_labels), area, buf);
}

/// [`render_chart`] with the y axis's own labels (e.g. decades of a log axis).
pub fn render_chart_with_y_labels<'a>(
    sets: Vec<Dataset<'a>>,
    block: Block<'a>,
    xb: [f64; 2],
    (yb, y_labels): ([f64; 2], Vec<Line<'a>>),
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
                .labels(y_labels)
                .style(theme::DIM),
        )
        .render(area, buf);
}

/// The graph area of a `Chart` drawn in `body` with y labels `y_label_w`
/// wide and a first x label `x_label_w` wide (both axes labelled).
pub fn graph_area(body: Rect, y_label_w: u16, x_label_w: u16) -> Rect {
    let left = y_label_w
        .max(x_label_w.saturating_sub(1))
        .min(body.width / 3);
    let x = body.x + left + 1;
    Rect {
        x,
        y: body.y,
        width: body.right().saturating_sub(x),
        height: body.height.saturating_sub(2),
    }
}
