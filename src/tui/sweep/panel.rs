//! The bifurcation view: Poincaré x against the focused parameter, coloured
//! by regime, with the current value marked and the sweep's progress. The
//! sweep runs up, down or both ways (`d`); both ways draws the downward
//! branch with its own marker in the normal (dimmer) colours, and the upward
//! branch over it in the bright ones, so that the stretches where the
//! branches differ (hysteresis) show the down branch.
//!
//! Over the sweep go the branches continued from the current orbit (`c`,
//! [`super::branch_overlay`]): a status row under the legend, the branches
//! on the plot and the list of special points below it.
//!
//! The panel is a view of the sweep's state with what it is drawn against:
//! the focused slider, its current value, the chart marker and the current
//! continuation.

use gearscope::bifurcation::Direction;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, LineGauge, Widget};

use gearscope::analysis::RegimeKind;

use super::view_model::{REGIME_KINDS, SweepView};
use super::{SweepState, direction_label};
use crate::tui::continuation::ContState;
use crate::tui::continuation::branches::BranchesView;
use crate::tui::continuation::overlay;
use crate::tui::fmt::fmt_num;
use crate::tui::sliders::SliderDef;
use crate::tui::theme;
use crate::tui::widgets::{bounds, fit_items, fits, labels, note, panel};

/// The bifurcation panel: the sweep of the focused slider `def` (now at
/// `value`), drawn with `marker`, the continuation `cont` over it when it
/// belongs to the focused slider and the current preset.
#[derive(Clone, Copy)]
pub struct BifurcationPanel<'a> {
    /// The sweep.
    pub sweep: &'a SweepState,
    /// The current continuation, if any.
    pub cont: Option<&'a ContState>,
    /// The focused slider.
    pub def: &'a SliderDef,
    /// Its current value.
    pub value: f64,
    /// The chart marker of the up branch.
    pub marker: Marker,
}

/// The glyph a marker draws, for the legend.
fn glyph(m: Marker) -> &'static str {
    match m {
        Marker::Dot => "•",
        Marker::Block => "█",
        Marker::Braille => "⠿",
        Marker::Bar => "▄",
        _ => "▀",
    }
}

/// The marker of the down branch when both branches are drawn: a different
/// one from the up branch's.
pub fn down_marker(up: Marker) -> Marker {
    if up == Marker::Dot {
        Marker::HalfBlock
    } else {
        Marker::Dot
    }
}

/// The colour of regime `k` on a branch: with both branches drawn, the up
/// branch is bright and the down branch the normal, dimmer colour (a chart
/// draws colours only, no modifiers).
fn branch_color(k: RegimeKind, up_of_two: bool) -> Color {
    if up_of_two {
        theme::kind_color_bright(k)
    } else {
        theme::kind_color(k)
    }
}

/// The first title that fits in `width` cells.
fn title(p: &BifurcationPanel, width: usize) -> String {
    let def = p.def;
    let unit = if def.unit().is_empty() {
        String::new()
    } else {
        format!(" [{}]", def.unit())
    };
    let dir = direction_label(p.sweep.direction);
    let candidates = [
        format!(" bifurcation {dir}: {}{unit} → Poincaré x ", def.label),
        format!(" bifurcation {dir}: {} → x ", def.label),
        format!(" {dir}: {} → x ", def.label),
        format!(" {dir} "),
    ];
    candidates
        .into_iter()
        .find(|t| t.chars().count() <= width)
        .unwrap_or_default()
}

impl Widget for BifurcationPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let s = &self.sweep.job;
        let block = panel(title(&self, area.width.saturating_sub(2) as usize));
        let inner = block.inner(area);
        block.clone().render(area, buf);
        if inner.is_empty() {
            return;
        }
        let branches = overlay::current(self.cont);
        let status_h = u16::from(overlay::has_status(self.cont) && inner.height >= 8);
        let list_h = overlay::list_rows(
            branches.as_ref(),
            inner.width,
            inner.height.saturating_sub(1 + status_h),
        );
        let [head, status, body, list] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Length(status_h),
            Constraint::Fill(1),
            Constraint::Length(list_h),
        ])
        .areas(inner);
        let both = s
            .result
            .as_ref()
            .is_some_and(|v| v.direction == Direction::Both);
        render_head(&self, both, head, buf);
        if let Some(c) = self.cont.filter(|_| status_h > 0) {
            overlay::render_status(c, branches.as_ref(), status, buf);
        }
        render_sweep(&self, both, body, buf, branches.as_ref());
        if let Some(b) = &branches {
            overlay::render_list(b, list, buf);
        }
    }
}

/// The head row: the sweep's progress, its error, or the legend.
fn render_head(p: &BifurcationPanel, both: bool, head: Rect, buf: &mut Buffer) {
    let s = &p.sweep.job;
    if s.running {
        LineGauge::default()
            .filled_style(theme::BUSY)
            .unfilled_style(theme::DIM)
            .label(Line::styled(
                format!(
                    "sweeping {} {:>3.0}% ",
                    direction_label(p.sweep.direction),
                    100.0 * s.progress.clamp(0.0, 1.0)
                ),
                theme::BUSY,
            ))
            .ratio(s.progress.clamp(0.0, 1.0))
            .render(head, buf);
    } else if let Some(e) = &s.error {
        Line::styled(format!("sweep failed: {e}"), theme::ERROR).render(head, buf);
    } else {
        legend(p, both, head.width as usize).render(head, buf);
    }
}

/// The legend of a finished sweep: the regimes present, the branches, the
/// count and time, the `d` key — as many as fit in `width`.
fn legend(p: &BifurcationPanel, both: bool, room: usize) -> Line<'static> {
    let s = &p.sweep.job;
    let up_marker = p.marker;
    // Only the regimes that occur (all of them before the first sweep).
    let present: Vec<RegimeKind> = match &s.result {
        Some(v) => REGIME_KINDS
            .iter()
            .enumerate()
            .filter(|(i, _)| !v.up[*i].is_empty() || !v.down[*i].is_empty())
            .map(|(_, k)| *k)
            .collect(),
        None => REGIME_KINDS.to_vec(),
    };
    let kinds = |short: bool| {
        let mut spans = Vec::new();
        for k in &present {
            let name = match (k, short) {
                (RegimeKind::Periodic, true) => "per.",
                (RegimeKind::QuasiPeriodic, true) => "q-p",
                (RegimeKind::Chaotic, true) => "chaos",
                (RegimeKind::Unresolved, true) => "unres.",
                (RegimeKind::QuasiPeriodic, false) => "quasi",
                (k, false) => k.as_str(),
            };
            if !spans.is_empty() {
                spans.push(Span::raw(" "));
            }
            spans.push(Span::styled("■ ", Style::new().fg(theme::kind_color(*k))));
            spans.push(Span::styled(name, theme::DIM));
        }
        spans
    };
    let branches = vec![
        Span::styled(glyph(up_marker), Style::new().fg(theme::UP_BRANCH)),
        Span::styled(" up ", theme::DIM),
        Span::styled(
            glyph(down_marker(up_marker)),
            Style::new().fg(theme::DOWN_BRANCH),
        ),
        Span::styled(" down", theme::DIM),
    ];
    let width = |v: &[Span]| v.iter().map(|s| s.width()).sum::<usize>();
    let long = kinds(false);
    // Both branches need their legend: shorten the regime names for it.
    let kinds = if both && width(&long) + 3 + width(&branches) > room {
        kinds(true)
    } else {
        long
    };
    let mut items = vec![(0, kinds)];
    if both {
        items.push((1, branches));
    }
    if let (Some(ms), Some(v)) = (s.elapsed_ms, &s.result) {
        items.push((
            3,
            vec![Span::styled(
                format!("{} values in {ms} ms", v.values),
                theme::DIM,
            )],
        ));
    }
    items.push((
        4,
        vec![
            Span::styled("d", theme::KEY),
            Span::styled(" direction", theme::DIM),
        ],
    ));
    items.push((
        5,
        vec![
            Span::styled("c", theme::KEY),
            Span::styled(" continue", theme::DIM),
        ],
    ));
    fit_items(items, Span::styled(" · ", theme::DIM), room)
}

/// The datasets of a sweep: both branches by regime (down first, so that
/// the up branch is drawn over it).
fn sweep_sets(view: &SweepView, both: bool, up_marker: Marker) -> Vec<Dataset<'_>> {
    let down = if both {
        down_marker(up_marker)
    } else {
        up_marker
    };
    let branches = [(&view.down, false, down), (&view.up, both, up_marker)];
    let mut sets: Vec<Dataset> = Vec::new();
    for (by_kind, bright, marker) in branches {
        for (k, pts) in REGIME_KINDS.iter().zip(by_kind.iter()) {
            if !pts.is_empty() {
                sets.push(
                    Dataset::default()
                        .graph_type(GraphType::Scatter)
                        .marker(marker)
                        .style(Style::new().fg(branch_color(*k, bright)))
                        .data(pts),
                );
            }
        }
    }
    sets
}

/// The swept range of the focused parameter (as the sweep and the
/// continuation use it).
fn focused_range(def: &SliderDef) -> [f64; 2] {
    let (lo, hi) = crate::tui::sliders::swept(def);
    [lo, hi.max(lo + 1e-12)]
}

/// The diagram: the sweep by regime, the continued branches over it, and
/// the current value's line.
fn render_sweep(
    p: &BifurcationPanel,
    both: bool,
    body: Rect,
    buf: &mut Buffer,
    branches: Option<&BranchesView>,
) {
    let s = &p.sweep.job;
    let def = p.def;
    let up_marker = p.marker;
    let view = s.result.as_ref().filter(|v| v.key == def.key);
    if view.is_none() && branches.is_none() {
        match &s.result {
            None if !s.running && s.error.is_none() => {
                note(body, buf, "press b to sweep", theme::DIM)
            }
            Some(_) => note(body, buf, "sweeping the focused parameter…", theme::DIM),
            None => {}
        }
        return;
    }
    if !fits(body) {
        return;
    }
    let xb = view.map_or_else(
        || focused_range(def),
        |v| [v.from, v.to.max(v.from + 1e-12)],
    );
    let swept = view.into_iter().flat_map(|v| v.points());
    let continued = branches.into_iter().flat_map(|b| b.xy());
    let yb = bounds(swept.chain(continued).map(|p| &p.1), 0.05);
    let now = p.value;
    let marker_line = [(now, yb[0]), (now, yb[1])];
    let ylabels = labels(yb, body.height * 3);
    let xlabels = vec![
        Line::from(fmt_num(xb[0])),
        Line::from(format!("now {}", fmt_num(now))),
        Line::from(fmt_num(xb[1])),
    ];
    let graph = overlay::graph_area(
        body,
        ylabels.iter().map(Line::width).max().unwrap_or(0) as u16,
        xlabels[0].width() as u16,
    );
    let dotted: Vec<Vec<(f64, f64)>> = branches
        .iter()
        .flat_map(|b| b.runs.iter().filter(|r| !r.stable))
        .map(|r| overlay::dots(&r.points, graph, xb, yb))
        .collect();
    let mut sets = view.map_or_else(Vec::new, |v| sweep_sets(v, both, up_marker));
    if let Some(b) = branches {
        sets.extend(overlay::datasets(
            b,
            &dotted,
            overlay::solid_marker(up_marker),
        ));
    }
    if now.is_finite() && now >= xb[0] && now <= xb[1] {
        sets.push(
            Dataset::default()
                .graph_type(GraphType::Line)
                .marker(up_marker)
                .style(Style::new().fg(theme::NOW))
                .data(&marker_line),
        );
    }
    Chart::new(sets)
        .x_axis(Axis::default().bounds(xb).labels(xlabels).style(theme::DIM))
        .y_axis(Axis::default().bounds(yb).labels(ylabels).style(theme::DIM))
        .render(body, buf);
    if let Some(b) = branches {
        overlay::render_marks(b, graph, xb, yb, buf);
    }
}

/// The swept value drawn in column `x`, row `y` of the diagram in the panel
/// `area` (border included): the nearest value swept to the column's value
/// (the mouse's click loads it); `None` off the plot or without a sweep of
/// `key`, the focused parameter. Mirrors the chart's layout of `render_sweep`: the
/// y labels (or the first x label's overhang, at most a third of the width),
/// the y axis line, then the plot, whose column `c` of `w` is the value
/// `from + c/(w − 1)·(to − from)`.
pub fn value_at_column(sweep: &SweepState, key: &str, area: Rect, x: u16, y: u16) -> Option<f64> {
    let view = sweep.job.result.as_ref()?;
    let inner = panel(String::new()).inner(area);
    let [_, body] = Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(inner);
    if view.key != key || !fits(body) || !body.contains((x, y).into()) {
        return None;
    }
    let yb = bounds(view.points().map(|p| &p.1), 0.05);
    let y_labels = labels(yb, body.height * 3).iter().map(Line::width).max();
    let first_x = fmt_num(view.from).chars().count().saturating_sub(1);
    let left = y_labels.unwrap_or(0).max(first_x) as u16;
    let plot_x = body.x + left.min(body.width / 3) + 1;
    let w = body.right().checked_sub(plot_x)?;
    if x < plot_x || w < 2 {
        return None;
    }
    let (lo, hi) = (view.from, view.to.max(view.from + 1e-12));
    let v = lo + f64::from(x - plot_x) / f64::from(w - 1) * (hi - lo);
    view.points()
        .map(|p| p.0)
        .filter(|p| p.is_finite())
        .min_by(|a, b| (a - v).abs().total_cmp(&(b - v).abs()))
}
