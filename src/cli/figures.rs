//! The SVG figures of the CLI: a simulation (trace, phase plane, Poincaré map,
//! spectrum), a bifurcation diagram coloured by regime, and a stiffness curve.

use gearscope::analysis::RegimeKind;
use gearscope::bifurcation::{Direction, Sweep};
use gearscope::plot::{Color, Figure, PALETTE, Panel, Series, Style};
use gearscope::simulate::Simulation;
use gearscope::stiffness::MeshStiffness;

/// Colour of a regime in every figure.
pub fn regime_color(kind: RegimeKind) -> Color {
    match kind {
        RegimeKind::Periodic => PALETTE[2],      // bluish green
        RegimeKind::QuasiPeriodic => PALETTE[4], // blue
        RegimeKind::Chaotic => PALETTE[5],       // vermillion
        RegimeKind::Unresolved => PALETTE[7],    // black
    }
}

/// A range around the values with a 5 % margin (scatter points off the frame),
/// a fixed window for values constant to within 1e-4, or `None` when there
/// are no finite values.
fn padded(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return None;
    }
    let span = hi - lo;
    if span <= 1e-4 * lo.abs().max(hi.abs()) + 1e-9 {
        // Constant to the solver's tolerance (a period-1 set): a window
        // around it, not a zoom into round-off.
        let half = (0.05 * lo.abs()).max(5e-3);
        return Some((lo - half, hi + half));
    }
    Some((lo - 0.05 * span, hi + 0.05 * span))
}

/// Trace, phase plane, Poincaré map and spectrum of one simulation.
pub fn simulation(sim: &Simulation, name: &str) -> String {
    let period = sim.params.period();
    let t = &sim.trace;
    let trace: Vec<(f64, f64)> = t
        .tau
        .iter()
        .zip(&t.x)
        .map(|(a, b)| (a / period, *b))
        .collect();
    let phase: Vec<(f64, f64)> = t.x.iter().zip(&t.v).map(|(a, b)| (*a, *b)).collect();
    let poincare: Vec<(f64, f64)> = sim.poincare.iter().map(|q| (q[0], q[1])).collect();
    // Few distinct points (periodic motion) get big dots, clouds small ones.
    let radius = if sim.regime.evidence.period.is_some() {
        4.0
    } else {
        1.5
    };
    let spectrum: Vec<(f64, f64)> = sim
        .spectrum
        .frequency
        .iter()
        .zip(&sim.spectrum.amplitude)
        .skip(1)
        .map(|(f, a)| (*f, *a))
        .collect();
    let b = sim.params.backlash;
    let mut trace_panel = Panel::new("Time trace", "τ / T (mesh periods)", "x");
    trace_panel.series.push(Series::line("x", trace));
    let mut phase_panel = Panel::new("Phase plane", "x", "x′");
    phase_panel.series.push(Series::line("orbit", phase));
    phase_panel.markers_x = vec![(b, "+β_b".into()), (-b, "−β_b".into())];
    let mut poincare_panel = Panel::new("Poincaré map (stroboscopic, mesh period)", "x", "x′");
    poincare_panel.x_range = padded(poincare.iter().map(|p| p.0));
    poincare_panel.y_range = padded(poincare.iter().map(|p| p.1));
    poincare_panel
        .series
        .push(Series::scatter("points", poincare).with_style(Style::Scatter { radius }));
    let mut spec_panel = Panel::new(
        "Amplitude spectrum of x (Hann)",
        "frequency / mesh frequency",
        "amplitude",
    );
    spec_panel.log_y = true;
    spec_panel.series.push(Series::line("|X|", spectrum));
    let r = &sim.regime;
    let title = format!(
        "{name}: {}{} — λ1 {}, K {}, {} impact",
        r.kind.as_str(),
        r.evidence
            .period
            .map_or(String::new(), |p| format!(" (period {p})")),
        super::opt(r.evidence.lyapunov, 3),
        super::opt(r.evidence.zero_one_k, 2),
        r.evidence.impact.as_str()
    );
    Figure {
        title,
        columns: 2,
        panels: vec![trace_panel, phase_panel, poincare_panel, spec_panel],
        ..Figure::default()
    }
    .to_svg()
}

/// Poincaré x against the swept parameter, one colour per regime; `marker`
/// draws a vertical line at a value (e.g. the current one).
pub fn bifurcation(sw: &Sweep, name: &str, marker: Option<f64>) -> String {
    let mut panels = Vec::new();
    for dir in [Direction::Up, Direction::Down] {
        let pts: Vec<_> = sw.points.iter().filter(|p| p.direction == dir).collect();
        if pts.is_empty() {
            continue;
        }
        let mut panel = Panel::new(
            format!("{} sweep ({})", sw.param, dir.as_str()),
            &sw.param,
            "Poincaré x",
        );
        for kind in [
            RegimeKind::Periodic,
            RegimeKind::QuasiPeriodic,
            RegimeKind::Chaotic,
            RegimeKind::Unresolved,
        ] {
            let xy: Vec<(f64, f64)> = pts
                .iter()
                .filter(|p| p.regime.kind == kind)
                .flat_map(|p| p.poincare_x.iter().map(move |x| (p.value, *x)))
                .collect();
            if !xy.is_empty() {
                panel.series.push(
                    Series::scatter(kind.as_str(), xy)
                        .with_color(regime_color(kind))
                        .with_style(Style::Scatter { radius: 1.0 }),
                );
            }
        }
        if let Some(m) = marker {
            panel.markers_x.push((m, "current".into()));
        }
        panels.push(panel);
    }
    Figure {
        title: format!("{name}: bifurcation diagram over {}", sw.param),
        columns: 1,
        panels,
        panel_width: 900.0,
        panel_height: 380.0,
    }
    .to_svg()
}

/// k over one mesh cycle with its Fourier fit, and the per-pair components.
pub fn stiffness(ms: &MeshStiffness, name: &str) -> String {
    let k: Vec<(f64, f64)> = ms.curve.iter().map(|c| (c.position, c.k)).collect();
    let fit: Vec<(f64, f64)> = ms
        .curve
        .iter()
        .map(|c| {
            let w = std::f64::consts::TAU * c.position;
            (c.position, ms.km * (1.0 + ms.k1 * (w + ms.phi).cos()))
        })
        .collect();
    let mut total = Panel::new(
        "Mesh stiffness over one mesh cycle",
        "position (fraction of the mesh cycle)",
        "k (N/m)",
    );
    total
        .series
        .push(Series::line("k(t)", k).with_style(Style::Steps { width: 1.5 }));
    total.series.push(Series::line("k_m + k1 cos(ωt + φ)", fit));
    let mut parts = Panel::new(
        "Components of the first tooth pair in contact (N/m, log)",
        "position (fraction of the mesh cycle)",
        "stiffness (N/m)",
    );
    parts.log_y = true;
    let names: Vec<String> = gearscope::stiffness::Components::names().collect();
    for (i, label) in names.iter().enumerate() {
        let color = PALETTE.get(i).copied().unwrap_or(Color(128, 128, 128));
        let pts: Vec<(f64, f64)> = ms
            .curve
            .iter()
            .filter_map(|c| {
                let p = c.pairs.first()?;
                Some((c.position, p.components.values().nth(i)?))
            })
            .collect();
        parts
            .series
            .push(Series::line(label.as_str(), pts).with_color(color));
    }
    Figure {
        title: format!(
            "{name}: k_m {:.4e} N/m, k1/k_m {:.4}, φ {:.3} rad, ε {:.3}",
            ms.km, ms.k1, ms.phi, ms.contact_ratio
        ),
        columns: 1,
        panels: [vec![total, parts], super::tooth_figure::panels(ms)].concat(),
        panel_width: 900.0,
        panel_height: 360.0,
    }
    .to_svg()
}
