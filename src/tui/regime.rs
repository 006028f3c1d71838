//! The regime badge with its evidence, and the dimensionless parameters the
//! sliders produce.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

use gearscope::analysis::Regime;
use gearscope::dimensionless::DimensionlessParams;

use super::app::App;
use super::data::{badge, fmt_num, fmt_opt, impact_label};
use super::theme;

/// The regime panel of `app`.
pub struct RegimePanel<'a>(pub &'a App);

fn pair(name: &str, value: String) -> Vec<Span<'static>> {
    vec![
        Span::styled(format!("{name} "), theme::DIM),
        Span::styled(format!("{value:<7} "), theme::VALUE),
    ]
}

fn period_text(g: &Regime) -> String {
    g.period
        .map(|p| p.to_string())
        .unwrap_or_else(|| "—".into())
}

fn gap(g: &Regime) -> Span<'static> {
    Span::styled(
        format!(" · gap {:.0}%", 100.0 * g.dead_zone_fraction),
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

/// The evidence: each number on its own row when tall, packed when not.
fn evidence(g: &Regime, p: &DimensionlessParams, tall: bool, cramped: bool) -> Vec<Line<'static>> {
    if tall {
        return vec![
            Line::from(
                [
                    pair("p ", period_text(g)),
                    pair("K ", fmt_opt(g.zero_one_k)),
                ]
                .concat(),
            ),
            Line::from(
                [
                    pair("λ1", fmt_opt(g.lyapunov)),
                    pair("Σλ", fmt_opt(g.lyapunov_sum)),
                ]
                .concat(),
            ),
            Line::from(vec![
                Span::styled("impact ", theme::DIM),
                Span::styled(impact_label(g.impact), theme::VALUE),
                gap(g),
            ]),
            Line::styled(g.reason.clone(), theme::DIM),
            Line::styled("dimensionless", theme::TITLE),
        ];
    }
    let mut impact = vec![Span::styled(impact_label(g.impact), theme::VALUE), gap(g)];
    if cramped {
        // No row for β and φ: β joins this line; φ is on the physics
        // line when it is wide enough.
        impact.push(Span::styled(" · β ", theme::DIM));
        impact.push(Span::styled(fmt_num(p.backlash), theme::VALUE));
    }
    vec![
        Line::from(
            [
                pair("p", period_text(g)),
                pair("λ1", fmt_opt(g.lyapunov)),
                pair("K", fmt_opt(g.zero_one_k)),
            ]
            .concat(),
        ),
        Line::from(impact),
    ]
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
        let app = self.0;
        let block = Block::bordered()
            .border_style(theme::BORDER)
            .title(Span::styled(" regime ", theme::TITLE));
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.width < 4 || inner.height == 0 {
            return;
        }
        let Some(r) = &app.sim.result else {
            let text = match &app.sim.error {
                Some(e) => Line::styled(format!("no result: {e}"), theme::ERROR),
                None => Line::styled("computing the first response…", theme::BUSY),
            };
            Paragraph::new(text)
                .wrap(Wrap { trim: true })
                .render(inner, buf);
            return;
        };
        let stale = app.sim.running || app.sim.error.is_some();
        let tall = inner.height >= 10;
        // 80×24: five rows for badge, evidence and the parameters.
        let cramped = !tall && inner.height < 6;
        let mut lines = evidence(&r.regime, &r.params, tall, cramped);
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
