//! The SVG heat map of a regime map: one panel per direction, each cell
//! filled by its regime class (period 1, 2, 3, 4, 5–8, longer, quasi-periodic,
//! chaotic, unresolved), a legend with the cell counts, axes in the keys'
//! units and the preset's own point marked.
//!
//! Conventions: cell `(ix, iy)` is centred on its x, y values and spans half
//! a step on each side, so the plot area runs from half a step below the
//! first value to half a step above the last. Cells of one class that follow
//! each other along a row are drawn as one rectangle and all rectangles of
//! one class are one `<path>`, so the file stays small. Rows not yet computed
//! stay white. Uses the palette, ticks and escaping of `gearscope::plot`.

use std::collections::BTreeMap;
use std::fmt::Write;

use gearscope::analysis::RegimeKind;
use gearscope::orbit::SpecialKind;
use gearscope::orbit::curves::CurveSet;
use gearscope::plot::{Color, PALETTE, escape_xml, nice_ticks};
use gearscope::regime_map::part::MapDocument;
use gearscope::regime_map::{Axis, Branch, Cell};

/// Plot area of one panel, px.
const PLOT_W: f64 = 460.0;
const PLOT_H: f64 = 360.0;
/// Margins around the plot area: left, top, right, bottom.
const MARGIN: (f64, f64, f64, f64) = (70.0, 50.0, 20.0, 50.0);
/// Legend column width.
const LEGEND_W: f64 = 170.0;
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// Regime classes in legend order: (rank, label, colour).
pub fn class_of(c: &Cell) -> (u8, &'static str, Color) {
    match (c.regime, c.period) {
        (RegimeKind::Periodic, Some(1)) => (0, "period 1", PALETTE[0]),
        (RegimeKind::Periodic, Some(2)) => (1, "period 2", PALETTE[5]),
        (RegimeKind::Periodic, Some(3)) => (2, "period 3", PALETTE[2]),
        (RegimeKind::Periodic, Some(4)) => (3, "period 4", PALETTE[6]),
        (RegimeKind::Periodic, Some(p)) if p <= 8 => (4, "period 5–8", PALETTE[4]),
        (RegimeKind::Periodic, _) => (5, "period > 8", PALETTE[3]),
        (RegimeKind::QuasiPeriodic, _) => (6, "quasi-periodic", Color(0x7b, 0x3f, 0x9e)),
        (RegimeKind::Chaotic, _) => (7, "chaotic", PALETTE[1]),
        (RegimeKind::Unresolved, _) => (8, "unresolved", Color(0xbb, 0xbb, 0xbb)),
    }
}

/// Data range of an axis: half a step beyond the first and last value.
fn extent(a: &Axis) -> (f64, f64) {
    let v = a.values();
    let (lo, hi) = (v[0], v[v.len() - 1]);
    let half = if v.len() > 1 {
        (hi - lo) / (v.len() - 1) as f64 / 2.0
    } else {
        (lo.abs() * 0.05).max(0.5)
    };
    (lo - half, hi + half)
}

/// `key (unit)` for an axis label.
fn label(key: &str, unit: &str) -> String {
    if unit.is_empty() {
        key.to_string()
    } else {
        format!("{key} ({unit})")
    }
}

/// The whole figure, with the bifurcation curves of `map --curves` over the
/// cells when given.
pub fn heat_map(doc: &MapDocument, curves: Option<&CurveSet>) -> String {
    let h = &doc.header;
    let branches: Vec<Branch> = match h.map.direction {
        Branch::Both => vec![Branch::Up, Branch::Down],
        b => vec![b],
    };
    let panel_w = MARGIN.0 + PLOT_W + MARGIN.2;
    let width = panel_w * branches.len() as f64 + LEGEND_W;
    let height = MARGIN.1 + PLOT_H + MARGIN.3;
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\" font-family=\"{FONT}\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"20\" font-size=\"14\" text-anchor=\"middle\">{}</text>",
        width / 2.0,
        escape_xml(&format!(
            "Regime map of {} ({} × {} cells)",
            h.preset_name, h.map.x.n, h.map.y.n
        ))
    );
    let mut counts: BTreeMap<u8, (&str, Color, usize)> = BTreeMap::new();
    for c in &doc.cells {
        let (rank, name, color) = class_of(c);
        counts.entry(rank).or_insert((name, color, 0)).2 += 1;
    }
    for (i, &b) in branches.iter().enumerate() {
        panel(&mut s, doc, b, panel_w * i as f64, branches.len() > 1);
        if let Some(c) = curves {
            overlay(&mut s, doc, c, panel_w * i as f64);
        }
    }
    let y = legend(&mut s, &counts, panel_w * branches.len() as f64 + 10.0);
    if let Some(c) = curves {
        curve_legend(&mut s, c, panel_w * branches.len() as f64 + 10.0, y);
    }
    s.push_str("</svg>\n");
    s
}

/// One panel: the cells of direction `b`, axes, the preset's point.
fn panel(s: &mut String, doc: &MapDocument, b: Branch, left: f64, titled: bool) {
    let h = &doc.header;
    let (x0, x1) = extent(&h.map.x);
    let (y0, y1) = extent(&h.map.y);
    let (ox, oy) = (left + MARGIN.0, MARGIN.1);
    let px = |x: f64| ox + (x - x0) / (x1 - x0) * PLOT_W;
    let py = |y: f64| oy + PLOT_H - (y - y0) / (y1 - y0) * PLOT_H;
    let (cw, ch) = (PLOT_W / h.map.x.n as f64, PLOT_H / h.map.y.n as f64);
    // Runs of one class along a row, grouped by class into one path each.
    let mut paths: BTreeMap<u8, (Color, String)> = BTreeMap::new();
    let mut row: Vec<Option<(u8, Color)>> = vec![None; h.map.x.n];
    let mut cells: Vec<&Cell> = doc.cells.iter().filter(|c| c.direction == b).collect();
    cells.sort_by_key(|c| (c.iy, c.ix));
    for chunk in cells.chunk_by(|a, c| a.iy == c.iy) {
        row.iter_mut().for_each(|r| *r = None);
        for c in chunk {
            let (rank, _, color) = class_of(c);
            row[c.ix] = Some((rank, color));
        }
        let top = oy + PLOT_H - (chunk[0].iy + 1) as f64 * ch;
        let mut ix = 0;
        while ix < row.len() {
            let Some((rank, color)) = row[ix] else {
                ix += 1;
                continue;
            };
            let start = ix;
            while ix < row.len() && row[ix].is_some_and(|r| r.0 == rank) {
                ix += 1;
            }
            let d = &mut paths.entry(rank).or_insert((color, String::new())).1;
            let _ = write!(
                d,
                "M{:.1} {:.1}h{:.1}v{:.1}h{:.1}z",
                ox + start as f64 * cw,
                top,
                (ix - start) as f64 * cw,
                ch,
                -((ix - start) as f64 * cw)
            );
        }
    }
    for (color, d) in paths.values() {
        let _ = writeln!(s, "<path fill=\"{}\" d=\"{d}\"/>", color.hex());
    }
    let _ = writeln!(
        s,
        "<rect x=\"{ox}\" y=\"{oy}\" width=\"{PLOT_W}\" height=\"{PLOT_H}\" fill=\"none\" stroke=\"#333\"/>"
    );
    if titled {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            ox + PLOT_W / 2.0,
            oy - 8.0,
            escape_xml(&format!("{} sweeps", b.as_str()))
        );
    }
    axes(s, doc, (ox, oy), (x0, x1, y0, y1));
    if let [Some(x), Some(y)] = h.preset_point
        && (x0..=x1).contains(&x)
        && (y0..=y1).contains(&y)
    {
        let (cx, cy) = (px(x), py(y));
        let _ = writeln!(
            s,
            "<g stroke=\"black\" stroke-width=\"2\" fill=\"none\"><circle cx=\"{cx:.1}\" cy=\"{cy:.1}\" r=\"6\" fill=\"white\" fill-opacity=\"0.6\"/><path d=\"M{:.1} {cy:.1}h16M{cx:.1} {:.1}v16\"/></g>",
            cx - 8.0,
            cy - 8.0
        );
    }
}

/// Ticks and labels of both axes.
fn axes(
    s: &mut String,
    doc: &MapDocument,
    (ox, oy): (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) {
    let h = &doc.header;
    for t in nice_ticks(x0, x1, 6)
        .into_iter()
        .filter(|t| (x0..=x1).contains(t))
    {
        let x = ox + (t - x0) / (x1 - x0) * PLOT_W;
        let _ = writeln!(
            s,
            "<path d=\"M{x:.1} {:.1}v5\" stroke=\"#333\"/><text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            oy + PLOT_H,
            oy + PLOT_H + 17.0,
            tick(t)
        );
    }
    for t in nice_ticks(y0, y1, 6)
        .into_iter()
        .filter(|t| (y0..=y1).contains(t))
    {
        let y = oy + PLOT_H - (t - y0) / (y1 - y0) * PLOT_H;
        let _ = writeln!(
            s,
            "<path d=\"M{ox:.1} {y:.1}h-5\" stroke=\"#333\"/><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            ox - 8.0,
            y + 4.0,
            tick(t)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"12\">{}</text>",
        ox + PLOT_W / 2.0,
        oy + PLOT_H + 38.0,
        escape_xml(&label(&h.map.x.key, &h.units[0]))
    );
    let (lx, ly) = (ox - 52.0, oy + PLOT_H / 2.0);
    let _ = writeln!(
        s,
        "<text x=\"{lx:.1}\" y=\"{ly:.1}\" text-anchor=\"middle\" font-size=\"12\" transform=\"rotate(-90 {lx:.1} {ly:.1})\">{}</text>",
        escape_xml(&label(&h.map.y.key, &h.units[1]))
    );
}

/// A tick value without trailing noise.
fn tick(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The legend: classes present, with cell counts, and the preset marker;
/// returns the baseline of its last line.
fn legend(s: &mut String, counts: &BTreeMap<u8, (&str, Color, usize)>, left: f64) -> f64 {
    let mut y = MARGIN.1 + 6.0;
    for (name, color, n) in counts.values() {
        let _ = writeln!(
            s,
            "<rect x=\"{left}\" y=\"{:.1}\" width=\"14\" height=\"14\" fill=\"{}\" stroke=\"#333\" stroke-width=\"0.5\"/><text x=\"{:.1}\" y=\"{:.1}\">{} ({n})</text>",
            y - 11.0,
            color.hex(),
            left + 20.0,
            y,
            escape_xml(name)
        );
        y += 20.0;
    }
    let _ = writeln!(
        s,
        "<g stroke=\"black\" stroke-width=\"2\" fill=\"none\"><circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"5\"/></g><text x=\"{:.1}\" y=\"{:.1}\">the preset's point</text>",
        left + 7.0,
        y - 4.0,
        left + 20.0,
        y
    );
    y
}

/// Stroke and dash pattern of a curve kind over the cells.
fn curve_style(kind: SpecialKind) -> (&'static str, &'static str) {
    match kind {
        SpecialKind::Fold => ("#000000", ""),
        SpecialKind::PeriodDoubling => ("#000000", " stroke-dasharray=\"7 4\""),
        _ => ("#444444", " stroke-dasharray=\"2 3\""),
    }
}

/// Short legend name of a curve kind.
fn curve_name(kind: SpecialKind) -> &'static str {
    match kind {
        SpecialKind::Fold => "fold (LP)",
        SpecialKind::PeriodDoubling => "period doubling (PD)",
        SpecialKind::Grazing => "grazing",
        SpecialKind::NeimarkSacker => "Neimark–Sacker",
    }
}

/// The curves of one panel (x, y in the keys' values as the cells), each a
/// polyline through its converged points, and the codimension-two points
/// as diamonds.
fn overlay(s: &mut String, doc: &MapDocument, c: &CurveSet, left: f64) {
    let h = &doc.header;
    let (x0, x1) = extent(&h.map.x);
    let (y0, y1) = extent(&h.map.y);
    let (ox, oy) = (left + MARGIN.0, MARGIN.1);
    let px = |x: f64| ox + (x - x0) / (x1 - x0) * PLOT_W;
    let py = |y: f64| oy + PLOT_H - (y - y0) / (y1 - y0) * PLOT_H;
    for cv in &c.curves {
        let (stroke, dash) = curve_style(cv.kind);
        let mut pts = String::new();
        for p in cv
            .points
            .iter()
            .filter(|p| p.x.is_finite() && p.y.is_finite())
        {
            let _ = write!(
                pts,
                "{}{:.1},{:.1}",
                if pts.is_empty() { "" } else { " " },
                px(p.x),
                py(p.y)
            );
        }
        let _ = writeln!(
            s,
            "<polyline fill=\"none\" stroke=\"{stroke}\" stroke-width=\"2\"{dash} points=\"{pts}\"><title>{}</title></polyline>",
            escape_xml(&format!("{} of period {}", curve_name(cv.kind), cv.period))
        );
    }
    for q in &c.codim2 {
        let (cx, cy) = (px(q.x), py(q.y));
        let _ = writeln!(
            s,
            "<path d=\"M{cx:.1} {:.1}l5 5l-5 5l-5 -5z\" fill=\"white\" stroke=\"black\" stroke-width=\"1.5\"><title>{}</title></path>",
            cy - 5.0,
            escape_xml(q.kind.label())
        );
    }
}

/// Legend lines for the curve kinds drawn and the codimension-two points,
/// below the class legend (whose last baseline is `y`).
fn curve_legend(s: &mut String, c: &CurveSet, left: f64, mut y: f64) {
    let mut kinds: Vec<SpecialKind> = Vec::new();
    for cv in &c.curves {
        if !kinds.contains(&cv.kind) {
            kinds.push(cv.kind);
        }
    }
    for k in kinds {
        y += 20.0;
        let (stroke, dash) = curve_style(k);
        let _ = writeln!(
            s,
            "<path d=\"M{left:.1} {:.1}h14\" stroke=\"{stroke}\" stroke-width=\"2\"{dash}/><text x=\"{:.1}\" y=\"{y:.1}\">{}</text>",
            y - 4.0,
            left + 20.0,
            escape_xml(curve_name(k))
        );
    }
    if !c.codim2.is_empty() {
        y += 20.0;
        let _ = writeln!(
            s,
            "<path d=\"M{:.1} {:.1}l5 5l-5 5l-5 -5z\" fill=\"white\" stroke=\"black\" stroke-width=\"1.5\"/><text x=\"{:.1}\" y=\"{y:.1}\">codimension two ({})</text>",
            left + 7.0,
            y - 9.0,
            left + 20.0,
            c.codim2.len()
        );
    }
}
