//! SVG panels of the real tooth each member's stiffness was computed on: the
//! outline (involute + trochoidal fillet, or the rack's straight flank + root
//! rounding) with the base, root and form circles marked. Coordinates in mm:
//! x across the tooth, y along its centre line (from the gear centre; a rack
//! from its pitch line).

use gearscope::plot::{Color, Panel, Series, Style};
use gearscope::stiffness::MeshStiffness;
use gearscope::stiffness::tooth::{ToothKind, ToothProfile};

/// Both flanks of the tooth, left flank from tip to root, right from root to tip.
fn outline(p: &ToothProfile) -> Vec<(f64, f64)> {
    let right = p.flank_outline(60);
    let mut pts: Vec<(f64, f64)> = right.iter().rev().map(|&(x, h)| (-h, x)).collect();
    pts.extend(right.iter().map(|&(x, h)| (h, x)));
    pts
}

/// An arc of radius r over the tooth's angular pitch (a rack: a straight line
/// at height r over one pitch).
fn level(p: &ToothProfile, r: f64) -> Vec<(f64, f64)> {
    match p.kind {
        ToothKind::Gear => {
            let half = std::f64::consts::PI / p.teeth;
            (0..=40)
                .map(|i| {
                    let a = -half + 2.0 * half * i as f64 / 40.0;
                    (r * a.sin(), r * a.cos())
                })
                .collect()
        }
        ToothKind::Rack => {
            let w = std::f64::consts::PI * p.module_mm / 2.0;
            vec![(-w, r), (w, r)]
        }
    }
}

fn panel(label: &str, p: &ToothProfile) -> Panel {
    let rack = p.kind == ToothKind::Rack;
    let mut panel = Panel::new(
        format!(
            "{label} tooth ({}): form {} {:.4} mm{}",
            if rack { "rack" } else { "involute + trochoid" },
            if rack { "height" } else { "radius" },
            p.form_radius_mm,
            if p.undercut { ", undercut" } else { "" }
        ),
        "across the tooth (mm)",
        if rack {
            "height above the pitch line (mm)"
        } else {
            "along the centre line (mm)"
        },
    );
    panel.series.push(
        Series::line("tooth outline", outline(p))
            .with_color(Color(20, 20, 20))
            .with_style(Style::Line { width: 2.0 }),
    );
    let mut marks = vec![
        (
            if rack { "root line" } else { "r_f" },
            p.root_radius_mm,
            Color(200, 60, 40),
        ),
        (
            if rack { "form height" } else { "r_form" },
            p.form_radius_mm,
            Color(40, 120, 200),
        ),
    ];
    if !rack {
        marks.push(("r_b", p.base_radius_mm, Color(60, 160, 60)));
    }
    for (name, r, color) in marks {
        panel
            .series
            .push(Series::line(format!("{name} {r:.4} mm"), level(p, r)).with_color(color));
    }
    panel
}

/// One panel per member.
pub fn panels(ms: &MeshStiffness) -> Vec<Panel> {
    vec![
        panel("driver", &ms.geometry.driver.section.tooth),
        panel("driven", &ms.geometry.driven.section.tooth),
    ]
}
