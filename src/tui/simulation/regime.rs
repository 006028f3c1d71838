//! The regime badge with its evidence, and the dimensionless parameters the
//! sliders produce. When the simulation stopped on a periodic orbit that
//! Newton confirmed, the evidence shows its Floquet multipliers as modulus
//! and argument, `|μ|∠arg°`, and its exponents `ln|μ|/(pT)`; otherwise it
//! says there is no orbit (the exponents are then finite-time averages).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

use gearscope::analysis::Regime;
use gearscope::dimensionless::DimensionlessParams;

use super::SimState;
use super::view_model::{OrbitSummary, badge, impact_label, polar};
use crate::tui::fmt::{fmt_num, fmt_opt};
use crate::tui::theme;
use crate::tui::widgets::fit_items;

/// The regime panel of the simulation.
pub struct RegimePanel<'a>(pub &'a SimState);

fn pair(name: &str, value: String) -> Vec<Span<'static>> {
    vec![
        Span::styled(format!("{name} "), theme::DIM),
        Span::styled(format!("{value:<7} "), theme::VALUE),
    ]
}

fn period_text(g: &Regime) -> String {
    g.evidence
        .period
        .map(|p| p.to_string())
        .unwrap_or_else(|| "—".into())
}

fn gap(g: &Regime) -> Span<'static> {
    Span::styled(
        format!(" · gap {:.0}%", 100.0 * g.evidence.dead_zone_fraction),
        theme::DIM,
    )
}

/// The badge line: the regime in its colour, "(updating)" while stale.
fn badge_line(g: &Regime, stale: bool) -> Line<'static> {
    let style = Style::new()
        .fg(theme::BADGE_TEXT)
        .bg(theme::kind_color(g.kind))
        .add_modifier(Modifier::BOLD);
    let mut spans = vec![Span::styled(format!(" {} ", badge(g)), style)];
    if stale {
        spans.push(Span::styled(" (updating)", theme::DIM));
    }
    Line::from(spans)
}

/// A multiplier as `|μ|∠arg°`.
fn mu_text(z: [f64; 2]) -> String {
    let (m, a) = polar(z);
    if a.is_finite() {
        format!("{}∠{a:.0}°", fmt_num(m))
    } else {
        fmt_num(m)
    }
}

/// The orbit's multipliers: `μ |μ0|∠arg |μ1|∠arg`.
fn multipliers(o: &OrbitSummary) -> Vec<Span<'static>> {
    vec![
        Span::styled("μ ", theme::DIM),
        Span::styled(
            format!(
                "{} {}",
                mu_text(o.multipliers[0]),
                mu_text(o.multipliers[1])
            ),
            theme::VALUE,
        ),
    ]
}

/// The width of `spans` in cells.
fn span_width(spans: &[Span]) -> usize {
    spans.iter().map(Span::width).sum()
}

/// The orbit's Floquet exponents: `λ1 e0 λ2 e1`.
fn exponents(o: &OrbitSummary) -> Vec<Span<'static>> {
    vec![
        Span::styled("λ1 ", theme::DIM),
        Span::styled(fmt_num(o.exponents[0]), theme::VALUE),
        Span::styled(" λ2 ", theme::DIM),
        Span::styled(fmt_num(o.exponents[1]), theme::VALUE),
    ]
}

/// The tall panel's exponent rows: the orbit's multipliers and Floquet
/// exponents, or the finite-time exponents with "no orbit".
fn orbit_rows(g: &Regime, orbit: Option<&OrbitSummary>) -> Vec<Line<'static>> {
    match orbit {
        Some(o) => vec![
            Line::from([pair("p ", period_text(g)), multipliers(o)].concat()),
            Line::from([exponents(o), vec![Span::styled(" = ln|μ|/pT", theme::DIM)]].concat()),
        ],
        None => vec![
            Line::from(
                [
                    pair("p ", period_text(g)),
                    pair("K ", fmt_opt(g.evidence.zero_one_k)),
                ]
                .concat(),
            ),
            Line::from(
                [
                    pair("λ1", fmt_opt(g.evidence.lyapunov)),
                    pair("Σλ", fmt_opt(g.evidence.lyapunov_sum)),
                    vec![Span::styled("no orbit", theme::DIM)],
                ]
                .concat(),
            ),
        ],
    }
}

/// The packed evidence: two rows (p with the multipliers or λ1 and K; the
/// exponents or "no orbit" with the impact class).
fn packed(
    g: &Regime,
    orbit: Option<&OrbitSummary>,
    p: &DimensionlessParams,
    cramped: bool,
    width: usize,
) -> Vec<Line<'static>> {
    let first = match orbit {
        Some(o) => [pair("p", period_text(g)), multipliers(o)].concat(),
        None => [
            pair("p", period_text(g)),
            pair("λ1", fmt_opt(g.evidence.lyapunov)),
            pair("K", fmt_opt(g.evidence.zero_one_k)),
        ]
        .concat(),
    };
    let impact_w = impact_label(g.evidence.impact).chars().count() + 3;
    let head = match orbit {
        // Without the λ2 label when both would not fit beside the impact class.
        Some(o) if span_width(&exponents(o)) + impact_w > width => vec![
            Span::styled("λ ", theme::DIM),
            Span::styled(
                format!("{} {}", fmt_num(o.exponents[0]), fmt_num(o.exponents[1])),
                theme::VALUE,
            ),
        ],
        Some(o) => exponents(o),
        None => vec![Span::styled("no orbit", theme::DIM)],
    };
    let mut items = vec![
        (0, head),
        (
            1,
            vec![Span::styled(impact_label(g.evidence.impact), theme::VALUE)],
        ),
        (
            4,
            vec![Span::styled(
                format!("gap {:.0}%", 100.0 * g.evidence.dead_zone_fraction),
                theme::DIM,
            )],
        ),
    ];
    if cramped {
        // No row for β and φ: β joins this line; φ is on the physics
        // line when it is wide enough.
        items.push((
            2,
            vec![
                Span::styled("β ", theme::DIM),
                Span::styled(fmt_num(p.backlash), theme::VALUE),
            ],
        ));
    }
    vec![
        Line::from(first),
        fit_items(items, Span::styled(" · ", theme::DIM), width),
    ]
}

/// The evidence: each number on its own row when tall, packed when not.
fn evidence(
    g: &Regime,
    orbit: Option<&OrbitSummary>,
    p: &DimensionlessParams,
    (tall, cramped): (bool, bool),
    width: usize,
) -> Vec<Line<'static>> {
    if !tall {
        return packed(g, orbit, p, cramped, width);
    }
    let mut lines = orbit_rows(g, orbit);
    lines.extend([
        Line::from(vec![
            Span::styled("impact ", theme::DIM),
            Span::styled(impact_label(g.evidence.impact), theme::VALUE),
            gap(g),
        ]),
        Line::styled(g.reason.clone(), theme::DIM),
        Line::styled("dimensionless", theme::TITLE),
    ]);
    lines
}

/// The dimensionless parameters, three a row (β and φ left out when cramped).
fn parameters(p: &DimensionlessParams, cramped: bool) -> Vec<Line<'static>> {
    let mut lines = vec![
        Line::from(
            [
                pair("ζ ", fmt_num(p.zeta)),
                pair("c ", fmt_num(p.c)),
                pair("k1", fmt_num(p.k1)),
            ]
            .concat(),
        ),
        Line::from(
            [
                pair("fn", fmt_num(p.fn_)),
                pair("fe", fmt_num(p.fe)),
                pair("ω ", fmt_num(p.omega)),
            ]
            .concat(),
        ),
    ];
    if !cramped {
        lines.push(Line::from(
            [pair("β ", fmt_num(p.backlash)), pair("φ ", fmt_num(p.phi))].concat(),
        ));
    }
    lines
}

impl Widget for RegimePanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let sim = self.0;
        let block = Block::bordered()
            .border_style(theme::BORDER)
            .title(Span::styled(" regime ", theme::TITLE));
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.width < 4 || inner.height == 0 {
            return;
        }
        let Some(r) = &sim.result else {
            let text = match &sim.error {
                Some(e) => Line::styled(format!("no result: {e}"), theme::ERROR),
                None => Line::styled("computing the first response…", theme::BUSY),
            };
            Paragraph::new(text)
                .wrap(Wrap { trim: true })
                .render(inner, buf);
            return;
        };
        let stale = sim.running || sim.error.is_some();
        let tall = inner.height >= 10;
        // 80×24: five rows for badge, evidence and the parameters.
        let cramped = !tall && inner.height < 6;
        let orbit = r.orbit.as_ref();
        let mut lines = evidence(
            &r.regime,
            orbit,
            &r.params,
            (tall, cramped),
            inner.width as usize,
        );
        lines.extend(parameters(&r.params, cramped));
        // The badge on its own row (a wrapped paragraph would trim its padding).
        badge_line(&r.regime, stale).render(Rect { height: 1, ..inner }, buf);
        let rest = Rect {
            y: inner.y + 1,
            height: inner.height - 1,
            ..inner
        };
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .render(rest, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel_text(orbit: bool, w: u16, h: u16) -> String {
        let mut app = crate::tui::continuation::tests::ready_app();
        if !orbit && let Some(r) = app.sim.result.as_mut() {
            r.orbit = None;
        }
        let area = Rect::new(0, 0, w, h);
        let mut buf = Buffer::empty(area);
        RegimePanel(&app.sim).render(area, &mut buf);
        (0..h)
            .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>() + "\n")
            .collect()
    }

    #[test]
    fn multipliers_and_exponents_of_the_orbit_or_no_orbit() {
        // 80×24 (cramped: 7 rows) and 100×30 (tall: 12 rows).
        for (w, h) in [(36, 7), (38, 12)] {
            let s = panel_text(true, w, h);
            // |μ| = e^{λ1 T} with T = 2π/1.1, arg ±53°: a complex pair
            assert!(s.contains("μ 0.4967∠53° 0.4967∠-53°"), "{s}");
            assert!(s.contains("λ1 -0.1225 λ2 -0.1225"), "{s}");
            assert!(s.contains("no impact"), "{s}");
            assert!(!s.contains("no orbit"), "{s}");
            let s = panel_text(false, w, h);
            assert!(s.contains("no orbit"), "{s}");
            assert!(s.contains("λ1 -0.1225") && !s.contains('μ'), "{s}");
        }
        let (m, a) = polar([0.3007, 0.3953]);
        let t = std::f64::consts::TAU / 1.1;
        assert!((m - (-0.1225 * t).exp()).abs() < 1e-4, "{m}");
        assert!((a - 52.74).abs() < 0.01, "{a}");
    }
}
