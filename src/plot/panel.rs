//! One panel drawn: its grid, markers, tick marks and labels, titles, then
//! the series and the legend.

use super::*;
use crate::numfmt::{push_tenths, tenths as num};
use std::fmt::Write;

pub(super) fn render_panel(
    s: &mut String,
    panel: &Panel,
    index: usize,
    ox: f64,
    oy: f64,
    w: f64,
    h: f64,
) {
    let x_fixed = valid_range(panel.x_range);
    let (x_data, y_data) = data_extent(panel, x_fixed);
    let has_data = x_data.is_some() && y_data.is_some();
    let x_range = x_fixed
        .or(x_data.map(|(a, b)| pad_range(a, b)))
        .unwrap_or((0.0, 1.0));
    let y_range = y_axis_range(panel, y_data);
    let l = PanelLayout::new(panel, w, h, has_data, x_range, y_range);

    let clip = format!("gs-clip-{index}");
    let _ = writeln!(
        s,
        "<g class=\"panel\" transform=\"translate({},{})\">",
        num(ox),
        num(oy)
    );
    let _ = writeln!(
        s,
        "<defs><clipPath id=\"{clip}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>",
        num(l.left),
        num(l.top),
        num(l.plot_w),
        num(l.plot_h)
    );
    render_grid(s, &l);
    if has_data {
        let _ = writeln!(s, "<g clip-path=\"url(#{clip})\">");
        for (i, series) in panel.series.iter().enumerate() {
            render_series(s, series, i, &l.x_axis, &l.y_axis);
        }
        s.push_str("</g>\n");
    }
    render_markers(s, panel, &l);
    // The frame goes on top of the data so it is never covered.
    let _ = writeln!(
        s,
        "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"{AXIS_COLOR}\" stroke-width=\"1\"/>",
        num(l.left),
        num(l.top),
        num(l.plot_w),
        num(l.plot_h)
    );
    render_tick_marks(s, &l);
    render_tick_labels(s, &l);
    if !has_data {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"{LABEL_FONT}\" fill=\"#888\">no data</text>",
            num(l.left + l.plot_w / 2.0),
            num(l.top + l.plot_h / 2.0 + 4.0)
        );
    }
    let named: Vec<(usize, &Series)> = panel
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.name.is_empty())
        .collect();
    if named.len() > 1 && has_data {
        render_legend(s, panel, &named, &l.x_axis, &l.y_axis);
    }
    render_titles(s, panel, &l);
    s.push_str("</g>\n");
}

/// Grid lines at the major ticks of both axes.
pub(super) fn render_grid(s: &mut String, l: &PanelLayout) {
    let mut grid = String::new();
    for (p, _) in &l.x_ticks.major {
        grid.push('M');
        push_tenths(&mut grid, *p);
        grid.push(' ');
        push_tenths(&mut grid, l.top);
        grid.push('v');
        push_tenths(&mut grid, l.plot_h);
    }
    for (p, _) in &l.y_ticks.major {
        grid.push('M');
        push_tenths(&mut grid, l.left);
        grid.push(' ');
        push_tenths(&mut grid, *p);
        grid.push('h');
        push_tenths(&mut grid, l.plot_w);
    }
    if !grid.is_empty() {
        let _ = writeln!(
            s,
            "<path class=\"grid\" d=\"{grid}\" stroke=\"{GRID_COLOR}\" stroke-width=\"1\" fill=\"none\"/>"
        );
    }
}

/// Dashed vertical markers with their labels (kept inside the plot area).
pub(super) fn render_markers(s: &mut String, panel: &Panel, l: &PanelLayout) {
    let (left, top, plot_w, plot_h) = (l.left, l.top, l.plot_w, l.plot_h);
    for (x, label) in &panel.markers_x {
        let Some(p) = l
            .x_axis
            .px(*x)
            .filter(|p| *p >= left - 0.05 && *p <= left + plot_w + 0.05)
        else {
            continue;
        };
        let _ = writeln!(
            s,
            "<path class=\"marker\" d=\"M{} {}v{}\" stroke=\"#777\" stroke-width=\"1\" stroke-dasharray=\"4 3\" fill=\"none\"/>",
            num(p),
            num(top),
            num(plot_h)
        );
        if label.is_empty() {
            continue;
        }
        let near_right = p + 4.0 + text_width(label, 10.0) > left + plot_w;
        let (tx, anchor) = if near_right {
            (p - 3.0, "end")
        } else {
            (p + 3.0, "start")
        };
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" font-size=\"10\" fill=\"#555\" text-anchor=\"{anchor}\">{}</text>",
            num(tx),
            num(top + 11.0),
            escape_xml(label)
        );
    }
}

/// Tick marks: major ticks on both axes, minor ones on the y axis.
pub(super) fn render_tick_marks(s: &mut String, l: &PanelLayout) {
    let mut marks = String::new();
    for (p, _) in &l.x_ticks.major {
        marks.push('M');
        push_tenths(&mut marks, *p);
        marks.push(' ');
        push_tenths(&mut marks, l.top + l.plot_h);
        marks.push_str("v5");
    }
    let y_marks = l.y_ticks.major.iter().map(|(p, _)| (p, "h-5"));
    for (p, tail) in y_marks.chain(l.y_ticks.minor.iter().map(|p| (p, "h-3"))) {
        marks.push('M');
        push_tenths(&mut marks, l.left);
        marks.push(' ');
        push_tenths(&mut marks, *p);
        marks.push_str(tail);
    }
    if !marks.is_empty() {
        let _ = writeln!(
            s,
            "<path class=\"ticks\" d=\"{marks}\" stroke=\"{AXIS_COLOR}\" stroke-width=\"1\" fill=\"none\"/>"
        );
    }
}

pub(super) fn render_tick_labels(s: &mut String, l: &PanelLayout) {
    if l.x_ticks.major.is_empty() && l.y_ticks.major.is_empty() {
        return;
    }
    let _ = writeln!(s, "<g fill=\"{AXIS_COLOR}\">");
    for (p, t) in &l.x_ticks.major {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            num(*p),
            num(l.top + l.plot_h + 18.0),
            label_xml(t)
        );
    }
    for (p, t) in &l.y_ticks.major {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>",
            num(l.left - 8.0),
            num(p + 4.0),
            label_xml(t)
        );
    }
    s.push_str("</g>\n");
}

/// The panel title and the axis labels (the y label rotated).
pub(super) fn render_titles(s: &mut String, panel: &Panel, l: &PanelLayout) {
    let mid_x = l.left + l.plot_w / 2.0;
    if !panel.title.is_empty() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"{TITLE_FONT}\" font-weight=\"bold\">{}</text>",
            num(mid_x),
            escape_xml(&panel.title)
        );
    }
    if !panel.x_label.is_empty() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"{LABEL_FONT}\">{}</text>",
            num(mid_x),
            num(l.top + l.plot_h + 36.0),
            escape_xml(&panel.x_label)
        );
    }
    if !panel.y_label.is_empty() {
        let _ = writeln!(
            s,
            "<text transform=\"translate({},{}) rotate(-90)\" text-anchor=\"middle\" font-size=\"{LABEL_FONT}\">{}</text>",
            num(14.0),
            num(l.top + l.plot_h / 2.0),
            escape_xml(&panel.y_label)
        );
    }
}

pub(super) fn label_xml(l: &TickLabel) -> String {
    match l {
        TickLabel::Plain(t) => escape_xml(t),
        TickLabel::Power(k) => format!(
            "10<tspan dy=\"-5\" font-size=\"{}\">{k}</tspan>",
            num(TICK_FONT * 0.8)
        ),
    }
}
