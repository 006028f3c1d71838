//! Series as SVG paths: lines (and steps) as one relative path, scatters as
//! zero-length round-capped segments; points rounded to 0.1 px and deduplicated.

use super::*;
use crate::numfmt::{push_tenths_count, tenths as num};
use std::collections::HashSet;
use std::fmt::Write;

pub(super) fn series_color(series: &Series, index: usize) -> Color {
    series.color.unwrap_or(PALETTE[index % PALETTE.len()])
}

pub(super) fn render_series(s: &mut String, series: &Series, index: usize, xa: &Axis, ya: &Axis) {
    let color = series_color(series, index).hex();
    // Pixel position in tenths of a px; None for a point that is dropped.
    let px = |&(x, y): &(f64, f64)| -> Option<(i64, i64)> {
        if !x.is_finite() || !y.is_finite() {
            return None;
        }
        let (Some(a), Some(b)) = (xa.px(x), ya.px(y)) else {
            return None;
        };
        Some(((a * 10.0).round() as i64, (b * 10.0).round() as i64))
    };
    let tenths = series.points.iter().map(px);
    let (d, stroke_width, join) = match series.style {
        Style::Line { width } | Style::Steps { width } => {
            let steps = matches!(series.style, Style::Steps { .. });
            let width = if width.is_finite() && width > 0.0 {
                width
            } else {
                1.5
            };
            (
                line_path(tenths, steps),
                width,
                " stroke-linejoin=\"round\"",
            )
        }
        Style::Scatter { radius } => {
            let r = if radius.is_finite() && radius > 0.0 {
                radius
            } else {
                1.2
            };
            (scatter_path(tenths), 2.0 * r, "")
        }
    };
    if d.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "<path class=\"series\" d=\"{d}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"{}\"{join} stroke-linecap=\"round\"/>",
        num(stroke_width)
    );
}

/// The path data of a line (or post-step staircase) through points given in
/// tenths of a px; a `None` point breaks the line, repeated pixels are skipped.
pub(super) fn line_path(points: impl Iterator<Item = Option<(i64, i64)>>, steps: bool) -> String {
    let mut d = String::new();
    let mut prev: Option<(i64, i64)> = None;
    // Inside an `l` command: further pairs need only a separator.
    let mut in_l = false;
    for q in points {
        let Some(q) = q else {
            prev = None;
            continue;
        };
        match prev {
            None => {
                d.push('M');
                push_pair(&mut d, q);
                in_l = false;
            }
            Some(pr) if pr == q => continue,
            Some(pr) if steps => {
                let delta = (q.0 - pr.0, q.1 - pr.1);
                if delta.0 != 0 {
                    d.push('h');
                    push_tenths_count(&mut d, delta.0);
                }
                if delta.1 != 0 {
                    d.push('v');
                    push_tenths_count(&mut d, delta.1);
                }
            }
            Some(pr) => {
                if !in_l {
                    d.push('l');
                }
                push_rel_pair(&mut d, (q.0 - pr.0, q.1 - pr.1), in_l);
                in_l = true;
            }
        }
        prev = Some(q);
    }
    d
}

/// The path data of a scatter: each dot a zero-length round-capped segment,
/// moved to relative to the previous dot; a pixel already drawn is skipped.
pub(super) fn scatter_path(points: impl Iterator<Item = Option<(i64, i64)>>) -> String {
    let mut d = String::new();
    let mut seen: HashSet<(i64, i64)> = HashSet::new();
    let mut last: Option<(i64, i64)> = None;
    for q in points.flatten() {
        if !seen.insert(q) {
            continue;
        }
        match last {
            None => {
                d.push('M');
                push_pair(&mut d, q);
            }
            Some(pr) => {
                d.push('m');
                push_rel_pair(&mut d, (q.0 - pr.0, q.1 - pr.1), false);
            }
        }
        d.push_str("h0");
        last = Some(q);
    }
    d
}

/// Writes a relative pair (tenths of a px) as compactly as SVG allows: a
/// separator only where the next number is not negative.
pub(super) fn push_rel_pair(d: &mut String, (dx, dy): (i64, i64), need_sep: bool) {
    if need_sep && dx >= 0 {
        d.push(' ');
    }
    push_tenths_count(d, dx);
    if dy >= 0 {
        d.push(' ');
    }
    push_tenths_count(d, dy);
}

/// Writes `x y` given in tenths of a px.
pub(super) fn push_pair(d: &mut String, (x, y): (i64, i64)) {
    push_tenths_count(d, x);
    d.push(' ');
    push_tenths_count(d, y);
}
