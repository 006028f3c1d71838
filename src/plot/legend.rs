//! The legend, in the inner corner of the plot area that covers the fewest
//! points.

use super::*;
use crate::numfmt::tenths as num;
use std::fmt::Write;

/// Draws the legend in the inner corner of the plot area that covers the
/// fewest data points (top-right, top-left, bottom-right, bottom-left on ties).
pub(super) fn render_legend(
    s: &mut String,
    panel: &Panel,
    named: &[(usize, &Series)],
    xa: &Axis,
    ya: &Axis,
) {
    let line_h = 15.0;
    let swatch = 18.0;
    let text_w = named
        .iter()
        .map(|(_, s)| text_width(&s.name, TICK_FONT))
        .fold(0.0, f64::max);
    let w = 8.0 + swatch + 6.0 + text_w + 8.0;
    let h = 6.0 + line_h * named.len() as f64;
    let (left, right) = (xa.p_lo, xa.p_hi);
    let (top, bottom) = (ya.p_hi, ya.p_lo);
    let corners = [
        (right - w - 6.0, top + 6.0),
        (left + 6.0, top + 6.0),
        (right - w - 6.0, bottom - h - 6.0),
        (left + 6.0, bottom - h - 6.0),
    ];
    let mut counts = [0usize; 4];
    for series in &panel.series {
        for &(x, y) in &series.points {
            let (Some(px), Some(py)) = (xa.px(x), ya.px(y)) else {
                continue;
            };
            for (c, &(cx, cy)) in counts.iter_mut().zip(&corners) {
                if px >= cx - 4.0 && px <= cx + w + 4.0 && py >= cy - 4.0 && py <= cy + h + 4.0 {
                    *c += 1;
                }
            }
        }
    }
    let best = (0..4).min_by_key(|&i| (counts[i], i)).unwrap_or(0);
    let (x0, y0) = corners[best];
    let _ = writeln!(
        s,
        "<g class=\"legend\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fff\" fill-opacity=\"0.85\" stroke=\"#bbb\" stroke-width=\"0.5\"/>",
        num(x0),
        num(y0),
        num(w),
        num(h)
    );
    for (row, (i, series)) in named.iter().enumerate() {
        let color = series_color(series, *i).hex();
        let cy = y0 + 3.0 + line_h * (row as f64 + 0.5);
        let sx = x0 + 8.0;
        match series.style {
            Style::Scatter { .. } => {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{color}\"/>",
                    num(sx + swatch / 2.0),
                    num(cy)
                );
            }
            Style::Line { .. } | Style::Steps { .. } => {
                let _ = writeln!(
                    s,
                    "<path d=\"M{} {}h{}\" stroke=\"{color}\" stroke-width=\"2\"/>",
                    num(sx),
                    num(cy),
                    num(swatch)
                );
            }
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\">{}</text>",
            num(sx + swatch + 6.0),
            num(cy + 4.0),
            escape_xml(&series.name)
        );
    }
    s.push_str("</g>\n");
}
