//! The continued branches drawn over the bifurcation diagram: stable runs
//! solid (a line, [`theme::STABLE_ORBIT`]), unstable runs dotted (`•` every
//! [`DOT_SPACING`] cells, [`theme::UNSTABLE_ORBIT`]), each special point
//! numbered on the plot ([`mark`]) and listed below it with its kind and
//! parameter value; plus the continuation's status row (progress, legend,
//! error).
//!
//! The plot marks need the chart's graph area: [`graph_area`] follows the
//! layout of ratatui's `Chart` (y labels left, the x labels and the axis at
//! the bottom) and [`cell`] its canvas rounding, so a mark lands on the cell
//! of the point it marks.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Dataset, GraphType, LineGauge, Widget};

use super::ContState;
use super::branches::{BranchesView, Special, mark};
use crate::tui::fmt::fmt_num;
use crate::tui::theme;
use crate::tui::widgets::fit_items;

/// Cells between the dots of an unstable run.
pub const DOT_SPACING: f64 = 2.0;

/// The branches to draw of `cont` (the continuation of the focused
/// parameter and the current preset, if any), when any part of it arrived.
pub fn current(cont: Option<&ContState>) -> Option<BranchesView> {
    cont.and_then(ContState::view)
}

/// Whether the view has a continuation row (running, shown or failed).
pub fn has_status(cont: Option<&ContState>) -> bool {
    cont.is_some_and(|c| c.job.running || c.view().is_some() || c.job.error.is_some())
}

/// The continuation row: a gauge while running, else the legend or the error.
pub fn render_status(c: &ContState, view: Option<&BranchesView>, area: Rect, buf: &mut Buffer) {
    let elapsed_ms = c.job.elapsed_ms.unwrap_or(0);
    if c.job.running {
        let (done, total) = c.stages;
        let ratio = if total == 0 {
            0.0
        } else {
            (done as f64 / total as f64).clamp(0.0, 1.0)
        };
        let got = view.map_or(0, |v| v.points);
        let secs = elapsed_ms as f64 / 1e3;
        // The longest label that leaves room for a bit of the gauge.
        let label = [
            format!("continuing {done}/{total} · {got} orbits · {secs:.1} s · c/Esc stops "),
            format!("continuing {done}/{total} · {got} orbits · {secs:.1} s "),
            format!("continuing {done}/{total} · {secs:.1} s "),
        ]
        .into_iter()
        .find(|l| l.chars().count() + 4 <= area.width as usize)
        .unwrap_or_default();
        LineGauge::default()
            .filled_style(theme::BUSY)
            .unfilled_style(theme::DIM)
            .label(Line::styled(label, theme::BUSY))
            .ratio(ratio)
            .render(area, buf);
        return;
    }
    if let Some(e) = &c.job.error {
        Line::styled(format!("continuation failed: {e}"), theme::ERROR).render(area, buf);
        return;
    }
    if let Some(v) = view {
        legend(v, c.cancelled, elapsed_ms, area.width as usize).render(area, buf);
    }
}

/// The legend of the shown branches: solid stable, dotted unstable, counts.
fn legend(v: &BranchesView, cancelled: bool, ms: u128, room: usize) -> Line<'static> {
    let mut items = vec![
        (
            0,
            vec![
                Span::styled("━", Style::new().fg(theme::STABLE_ORBIT)),
                Span::styled(" stable ", theme::DIM),
                Span::styled("•", Style::new().fg(theme::UNSTABLE_ORBIT)),
                Span::styled(" unstable", theme::DIM),
            ],
        ),
        (
            2,
            vec![Span::styled(format!("{} branches", v.branches), theme::DIM)],
        ),
        (
            3,
            vec![Span::styled(
                format!("{} orbits in {:.1} s", v.points, ms as f64 / 1e3),
                theme::DIM,
            )],
        ),
    ];
    if cancelled {
        items.push((1, vec![Span::styled("cancelled", theme::BUSY)]));
    }
    fit_items(items, Span::styled(" · ", theme::DIM), room)
}

/// Rows the list of special points takes in a panel `width` wide with
/// `height` rows for the chart and the list together.
pub fn list_rows(view: Option<&BranchesView>, width: u16, height: u16) -> u16 {
    let Some(v) = view.filter(|v| !v.special.is_empty()) else {
        return 0;
    };
    let per_row = (width as usize / 15).max(1);
    let need = v.special.len().div_ceil(per_row) as u16;
    need.min((height / 6).max(1))
}

/// One list item: the mark, the kind and the parameter value.
fn item(i: usize, s: &Special) -> Vec<Span<'static>> {
    vec![
        Span::styled(mark(i).to_string(), theme::SPECIAL_MARK),
        Span::styled(format!(" {} ", s.kind.label()), theme::DIM),
        Span::styled(fmt_num(s.value), theme::VALUE),
    ]
}

/// The list of special points, packed into `area`'s rows in λ order; when
/// they do not all fit, the last row says how many are left out.
pub fn render_list(view: &BranchesView, area: Rect, buf: &mut Buffer) {
    if area.is_empty() {
        return;
    }
    let width = area.width as usize;
    let w = |v: &[Span]| v.iter().map(|s| s.width()).sum::<usize>();
    // Rows of items; an item's width with its separator is `2 + w`.
    let row_w = |r: &[Vec<Span>]| r.iter().map(|i| w(i) + 2).sum::<usize>().saturating_sub(2);
    let mut rows: Vec<Vec<Vec<Span<'static>>>> = vec![Vec::new()];
    let mut shown = 0;
    for (i, s) in view.special.iter().enumerate() {
        let it = item(i, s);
        let r = rows.last().map_or(0, |r| row_w(r));
        let extra = w(&it) + if r == 0 { 0 } else { 2 };
        if r + extra > width && r > 0 {
            if rows.len() == area.height as usize {
                break;
            }
            rows.push(Vec::new());
        }
        rows.last_mut().expect("a row").push(it);
        shown += 1;
    }
    if shown < view.special.len()
        && let Some(r) = rows.last_mut()
    {
        let more = |n: usize| format!(" +{n} more");
        while !r.is_empty() && row_w(r) + more(view.special.len() - shown).len() > width {
            r.pop();
            shown -= 1;
        }
        r.push(vec![Span::styled(
            more(view.special.len() - shown),
            theme::DIM,
        )]);
    }
    for (k, items) in rows.into_iter().enumerate() {
        let mut spans = Vec::new();
        for it in items {
            if !spans.is_empty() && !it[0].content.starts_with(" +") {
                spans.push(Span::styled("  ", theme::DIM));
            }
            spans.extend(it);
        }
        let row = Rect {
            y: area.y + k as u16,
            height: 1,
            ..area
        };
        Line::from(spans).render(row, buf);
    }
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

/// The cell of (λ, x) in `graph` over bounds `xb` × `yb` (the canvas's rounding).
pub fn cell(graph: Rect, xb: [f64; 2], yb: [f64; 2], p: (f64, f64)) -> Option<(u16, u16)> {
    let (w, h) = (xb[1] - xb[0], yb[1] - yb[0]);
    if graph.is_empty() || !(w > 0.0 && h > 0.0) {
        return None;
    }
    if !(p.0 >= xb[0] && p.0 <= xb[1] && p.1 >= yb[0] && p.1 <= yb[1]) {
        return None;
    }
    let cx = ((p.0 - xb[0]) * f64::from(graph.width - 1) / w).round() as u16;
    let cy = ((yb[1] - p.1) * f64::from(graph.height - 1) / h).round() as u16;
    Some((graph.x + cx, graph.y + cy))
}

/// Points along `run` every [`DOT_SPACING`] cells of `graph` (the dotted look).
pub fn dots(run: &[(f64, f64)], graph: Rect, xb: [f64; 2], yb: [f64; 2]) -> Vec<(f64, f64)> {
    let sx = f64::from(graph.width.max(1)) / (xb[1] - xb[0]);
    let sy = f64::from(graph.height.max(1)) / (yb[1] - yb[0]);
    let mut out = Vec::new();
    let mut next = 0.0; // arclength, in cells, of the next dot
    let mut along = 0.0;
    for pair in run.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let d = ((b.0 - a.0) * sx).hypot((b.1 - a.1) * sy);
        if !d.is_finite() {
            continue;
        }
        while next <= along + d {
            let t = if d > 0.0 { (next - along) / d } else { 0.0 };
            out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            next += DOT_SPACING;
        }
        along += d;
    }
    if out.is_empty() {
        out.extend(run.first().copied());
    }
    out
}

/// The overlay's datasets: stable runs as lines (`solid`), the dotted
/// points of the unstable ones (`dotted`, from [`dots`]) as a scatter.
pub fn datasets<'a>(
    view: &'a BranchesView,
    dotted: &'a [Vec<(f64, f64)>],
    solid: Marker,
) -> Vec<Dataset<'a>> {
    let mut sets: Vec<Dataset<'a>> = dotted
        .iter()
        .filter(|d| !d.is_empty())
        .map(|d| {
            Dataset::default()
                .graph_type(GraphType::Scatter)
                .marker(Marker::Dot)
                .style(Style::new().fg(theme::UNSTABLE_ORBIT))
                .data(d)
        })
        .collect();
    sets.extend(view.runs.iter().filter(|r| r.stable).map(|r| {
        Dataset::default()
            .graph_type(GraphType::Line)
            .marker(solid)
            .style(Style::new().fg(theme::STABLE_ORBIT))
            .data(&r.points)
    }));
    sets
}

/// The marker of the solid lines: half blocks, or Braille when chosen
/// (dots would not look solid).
pub fn solid_marker(chosen: Marker) -> Marker {
    if chosen == Marker::Braille {
        Marker::Braille
    } else {
        Marker::HalfBlock
    }
}

/// Number the special points on the plot (after the chart is drawn).
pub fn render_marks(
    view: &BranchesView,
    graph: Rect,
    xb: [f64; 2],
    yb: [f64; 2],
    buf: &mut Buffer,
) {
    for (i, s) in view.special.iter().enumerate() {
        if let Some((x, y)) = cell(graph, xb, yb, (s.value, s.x)) {
            buf[(x, y)]
                .set_symbol(&mark(i).to_string())
                .set_style(theme::SPECIAL_MARK);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::continuation::branches::tests::fixed_continuation;
    use ratatui::style::Color;

    fn view() -> BranchesView {
        BranchesView::from_continuation(&fixed_continuation())
    }

    #[test]
    fn dots_are_evenly_spaced_in_cells() {
        let graph = Rect::new(0, 0, 41, 11);
        let (xb, yb) = ([0.0, 40.0], [0.0, 10.0]);
        let d = dots(&[(0.0, 5.0), (40.0, 5.0)], graph, xb, yb);
        // 41 cells over 40 units: a dot every 2 cells, 40·41/40/2 + 1 of them
        assert_eq!(d.len(), 21);
        let gaps: Vec<f64> = d.windows(2).map(|w| w[1].0 - w[0].0).collect();
        assert!(
            gaps.iter().all(|g| (g - 2.0 * 40.0 / 41.0).abs() < 1e-9),
            "{gaps:?}"
        );
        assert_eq!(dots(&[(1.0, 1.0)], graph, xb, yb), vec![(1.0, 1.0)]);
    }

    /// Draw the overlay alone over [0, 0.3] × [0.9, 1.5] and return the buffer.
    fn draw(view: &BranchesView, w: u16, h: u16) -> (Buffer, Rect, [f64; 2], [f64; 2]) {
        let area = Rect::new(0, 0, w, h);
        let mut buf = Buffer::empty(area);
        let (xb, yb) = ([0.0, 0.3], [0.9, 1.5]);
        let graph = graph_area(area, 4, 1);
        let dotted: Vec<Vec<(f64, f64)>> = view
            .runs
            .iter()
            .filter(|r| !r.stable)
            .map(|r| dots(&r.points, graph, xb, yb))
            .collect();
        let sets = datasets(view, &dotted, Marker::HalfBlock);
        ratatui::widgets::Chart::new(sets)
            .x_axis(
                ratatui::widgets::Axis::default()
                    .bounds(xb)
                    .labels(vec![Line::from("0"), Line::from("0.3")]),
            )
            .y_axis(
                ratatui::widgets::Axis::default()
                    .bounds(yb)
                    .labels(vec![Line::from("0.90"), Line::from("1.50")]),
            )
            .render(area, &mut buf);
        (buf, graph, xb, yb)
    }

    #[test]
    fn stable_runs_are_solid_and_unstable_runs_dotted() {
        let v = view();
        let (buf, graph, xb, yb) = draw(&v, 60, 20);
        // The graph area found by `graph_area` is the chart's: the y axis
        // is the column left of it, the x axis the row below it.
        assert_eq!(buf[(graph.x - 1, graph.y)].symbol(), "│");
        assert_eq!(buf[(graph.x - 1, graph.bottom())].symbol(), "└");
        // Columns of each colour along the period-1 branch.
        let cols = |color: Color| -> Vec<u16> {
            let mut c: Vec<u16> = (graph.x..graph.right())
                .filter(|&x| (graph.y..graph.bottom()).any(|y| buf[(x, y)].fg == color))
                .collect();
            c.dedup();
            c
        };
        let solid = cols(theme::STABLE_ORBIT);
        let dotted = cols(theme::UNSTABLE_ORBIT);
        // The stable stretch (λ ≤ 0.1 and the period-2 branch beyond) is
        // unbroken: every column from its first to its last.
        let (a, b) = (solid[0], *solid.last().unwrap());
        assert_eq!(
            solid.len() as u16,
            b - a + 1,
            "solid has no gaps: {solid:?}"
        );
        // The unstable stretch (λ > 0.1 on period 1) has gaps, and only dots.
        let (c, d) = (dotted[0], *dotted.last().unwrap());
        assert!(
            dotted.len() as u16 <= (d - c).div_ceil(2) + 1,
            "dotted: {dotted:?}"
        );
        assert!(dotted.len() >= 5);
        for x in graph.x..graph.right() {
            for y in graph.y..graph.bottom() {
                if buf[(x, y)].fg == theme::UNSTABLE_ORBIT {
                    assert_eq!(buf[(x, y)].symbol(), "•");
                }
            }
        }
        // Both special points are numbered where they are.
        let mut buf = buf;
        render_marks(&v, graph, xb, yb, &mut buf);
        for (i, s) in v.special.iter().enumerate() {
            let (x, y) = cell(graph, xb, yb, (s.value, s.x)).unwrap();
            assert_eq!(buf[(x, y)].symbol(), mark(i).to_string());
            assert_eq!(buf[(x, y)].bg, Color::LightYellow);
        }
    }

    #[test]
    fn the_list_names_every_special_point_or_says_how_many_are_left_out() {
        let v = view();
        let area = Rect::new(0, 0, 42, 1);
        let mut buf = Buffer::empty(area);
        render_list(&v, area, &mut buf);
        let row: String = (0..42).map(|x| buf[(x, 0)].symbol().to_string()).collect();
        assert_eq!(row.trim_end(), "1 PD 0.1  2 GR 0.2");
        // Many points in one short row: the rest are counted.
        let mut many = v.clone();
        for k in 0..10 {
            many.special.push(Special {
                value: 0.25 + 0.001 * k as f64,
                ..v.special[0].clone()
            });
        }
        let mut buf = Buffer::empty(area);
        render_list(&many, area, &mut buf);
        let row: String = (0..42).map(|x| buf[(x, 0)].symbol().to_string()).collect();
        assert!(row.trim_end().ends_with("+9 more"), "{row}");
        assert!(row.starts_with("1 PD 0.1  2 GR 0.2  3 PD 0.25"), "{row}");
        assert_eq!(list_rows(Some(&many), 42, 20), 3);
        assert_eq!(list_rows(Some(&many), 42, 6), 1);
        assert_eq!(list_rows(None, 42, 20), 0);
    }
}

#[cfg(test)]
mod screen_tests {
    use crate::tui::app::screen::tests::{render, text};
    use crate::tui::app::{App, View};
    use crate::tui::continuation::branches::BranchesView;
    use crate::tui::continuation::branches::tests::fixed_continuation;
    use crate::tui::continuation::tests::ready_app;
    use crate::tui::fixtures::{fixed_sweep, snapshot};

    /// The bifurcation view of the error amplitude with a finished sweep and
    /// a continued branch (period 1 through a PD, its period-2 branch).
    fn continued_app() -> App {
        let mut app = ready_app();
        app.view = View::Bifurcation;
        app.sweep.job.result = Some(fixed_sweep());
        app.sweep.job.elapsed_ms = Some(800);
        let key = app.focused().key.to_string();
        app.cont.basis = Some((key, app.preset.clone()));
        app.cont.sides[0] = Some(BranchesView::from_continuation(&fixed_continuation()));
        app.cont.job.elapsed_ms = Some(2300);
        app
    }

    #[test]
    fn the_overlay_survives_tiny_areas_and_non_finite_points() {
        use ratatui::buffer::Buffer;
        use ratatui::layout::Rect;
        use ratatui::widgets::Widget;
        let mut app = continued_app();
        if let Some(v) = app.cont.sides[0].as_mut() {
            v.runs[0].points.push((f64::NAN, 1.0));
            v.runs[0].points.push((0.2, f64::INFINITY));
        }
        app.cont.job.running = true;
        for (w, h) in [(0, 0), (1, 1), (5, 3), (12, 5), (20, 8), (30, 12)] {
            let area = Rect::new(0, 0, w, h);
            let mut buf = Buffer::empty(area);
            app.bifurcation_panel().render(area, &mut buf);
        }
        let s = text(&render(&app, 80, 24));
        assert!(!s.contains("NaN") && !s.contains("inf"), "{s}");
    }

    #[test]
    fn bifurcation_view_with_a_continued_branch_80x24() {
        snapshot!(
            "branch_overlay__screen_tests",
            "bifurcation_view_with_a_continued_branch_80x24",
            render(&continued_app(), 80, 24).backend()
        );
    }

    #[test]
    fn the_running_continuation_shows_its_progress() {
        let mut app = continued_app();
        app.cont.job.running = true;
        app.cont.stages = (1, 4);
        let screen = text(&render(&app, 80, 24));
        assert!(screen.contains("continuing 1/4"), "{screen}");
        assert!(screen.contains("2.3 s"), "{screen}");
        // what streamed in so far is drawn: the list is there
        assert!(screen.contains("PD 0.1"), "{screen}");
        // a stale overlay (another parameter focused) is not drawn
        app.focus = 0;
        app.cont.job.running = false;
        let screen = text(&render(&app, 80, 24));
        assert!(!screen.contains("PD 0.1"), "{screen}");
    }
}
