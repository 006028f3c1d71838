//! The SVG figure of `gearscope continue`: the Poincaré x of every branch
//! against the parameter, stable parts solid, unstable parts dashed, special
//! points marked and labelled.

use gearscope::orbit::{Branch, Continuation};
use gearscope::plot::{Figure, PALETTE, Panel, Series, Style};

/// Runs of consecutive points with the same stability: `(stable, points)` per
/// stroboscopic point index `j` of the orbit.
fn runs(b: &Branch, j: usize) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for p in &b.points {
        let Some(&x) = p.poincare_x.get(j) else {
            continue;
        };
        let pt = (p.value, x);
        match out.last_mut() {
            Some((s, pts)) if *s == p.stable => pts.push(pt),
            Some((_, pts)) => {
                // Share the switch point so the curve stays connected.
                let last = *pts.last().unwrap_or(&pt);
                out.push((p.stable, vec![last, pt]));
            }
            None => out.push((p.stable, vec![pt])),
        }
    }
    out
}

/// A polyline cut into dashes of length `dash` (in x units) with gaps between.
fn dashes(pts: &[(f64, f64)], dash: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let (mut along, mut on) = (0.0, true);
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.0 - a.0).abs().max(1e-300);
        let mut t = 0.0;
        while t < 1.0 {
            let left = (dash - along) / len;
            let t_next = (t + left).min(1.0);
            let p0 = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
            let p1 = (a.0 + (b.0 - a.0) * t_next, a.1 + (b.1 - a.1) * t_next);
            if on {
                if cur.is_empty() {
                    cur.push(p0);
                }
                cur.push(p1);
            }
            along += (t_next - t) * len;
            t = t_next;
            if along >= dash - 1e-15 {
                along = 0.0;
                if on && !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                on = !on;
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The continuation figure.
pub fn figure(c: &Continuation, name: &str) -> String {
    let key = &c.key;
    let mut panel = Panel::new(
        format!(
            "Periodic orbits continued in {} (solid stable, dashed unstable)",
            super::figures::axis_name(key)
        ),
        super::figures::axis_name(key),
        "Poincaré x = X/b_c at the mesh period",
    );
    let (lo, hi) = (
        c.settings.from.min(c.settings.to),
        c.settings.from.max(c.settings.to),
    );
    panel.x_range = Some((lo, hi));
    let dash = 0.008 * (hi - lo);
    for b in &c.branches {
        let color = PALETTE[b.index % 7];
        let mut legend = true;
        for j in 0..b.period {
            for (stable, pts) in runs(b, j) {
                let label = |legend: bool| {
                    if legend {
                        format!("branch {} (period {})", b.index, b.period)
                    } else {
                        String::new()
                    }
                };
                if stable {
                    panel
                        .series
                        .push(Series::line(label(legend), pts).with_color(color));
                    legend = false;
                } else {
                    for d in dashes(&pts, dash) {
                        panel
                            .series
                            .push(Series::line(label(legend), d).with_color(color));
                        legend = false;
                    }
                }
            }
        }
    }
    let special: Vec<(f64, f64)> = c.special.iter().map(|s| (s.value, s.y[0])).collect();
    if !special.is_empty() {
        panel.series.push(
            Series::scatter("special points", special)
                .with_color(PALETTE[7])
                .with_style(Style::Scatter { radius: 3.5 }),
        );
    }
    panel.markers_x = c
        .special
        .iter()
        .map(|s| (s.value, format!("{}{}", s.kind.label(), s.period)))
        .collect();
    Figure {
        title: format!("{name}: continuation in {}", super::figures::axis_name(key)),
        columns: 1,
        panels: vec![panel],
        panel_width: 900.0,
        panel_height: 520.0,
    }
    .to_svg()
}
