//! The regime badge with its evidence, and the dimensionless parameters the
//! sliders produce.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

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
        let g = &r.regime;
        let stale = app.sim.running || app.sim.error.is_some();
        let badge_style = Style::new()
            .fg(theme::BADGE_TEXT)
            .bg(theme::kind_color(g.kind))
            .add_modifier(Modifier::BOLD);
        let mut badge_line = vec![Span::styled(format!(" {} ", badge(g)), badge_style)];
        if stale {
            badge_line.push(Span::styled(" (updating)", theme::DIM));
        }
        let p = &r.params;
        let tall = inner.height >= 10;
        // 80×24: five rows for badge, evidence and the parameters.
        let cramped = !tall && inner.height < 6;
        let mut lines = vec![Line::from(badge_line)];
        if tall {
            lines.push(Line::from(
                [
                    pair(
                        "p ",
                        g.period
                            .map(|p| p.to_string())
                            .unwrap_or_else(|| "—".into()),
                    ),
                    pair("K ", fmt_opt(g.zero_one_k)),
                ]
                .concat(),
            ));
            lines.push(Line::from(
                [
                    pair("λ1", fmt_opt(g.lyapunov)),
                    pair("Σλ", fmt_opt(g.lyapunov_sum)),
                ]
                .concat(),
            ));
            lines.push(Line::from(vec![
                Span::styled("impact ", theme::DIM),
                Span::styled(impact_label(g.impact), theme::VALUE),
                Span::styled(
                    format!(" · gap {:.0}%", 100.0 * g.dead_zone_fraction),
                    theme::DIM,
                ),
            ]));
            lines.push(Line::styled(g.reason.clone(), theme::DIM));
            lines.push(Line::styled("dimensionless", theme::TITLE));
        } else {
            lines.push(Line::from(
                [
                    pair(
                        "p",
                        g.period
                            .map(|p| p.to_string())
                            .unwrap_or_else(|| "—".into()),
                    ),
                    pair("λ1", fmt_opt(g.lyapunov)),
                    pair("K", fmt_opt(g.zero_one_k)),
                ]
                .concat(),
            ));
            let mut impact = vec![
                Span::styled(impact_label(g.impact), theme::VALUE),
                Span::styled(
                    format!(" · gap {:.0}%", 100.0 * g.dead_zone_fraction),
                    theme::DIM,
                ),
            ];
            if cramped {
                // No row for β and φ: β joins this line; φ is on the physics
                // line when it is wide enough.
                impact.push(Span::styled(" · β ", theme::DIM));
                impact.push(Span::styled(fmt_num(p.backlash), theme::VALUE));
            }
            lines.push(Line::from(impact));
        }
        lines.push(Line::from(
            [
                pair("ζ ", fmt_num(p.zeta)),
                pair("c ", fmt_num(p.c)),
                pair("k1", fmt_num(p.k1)),
            ]
            .concat(),
        ));
        lines.push(Line::from(
            [
                pair("fn", fmt_num(p.fn_)),
                pair("fe", fmt_num(p.fe)),
                pair("ω ", fmt_num(p.omega)),
            ]
            .concat(),
        ));
        if !cramped {
            lines.push(Line::from(
                [pair("β ", fmt_num(p.backlash)), pair("φ ", fmt_num(p.phi))].concat(),
            ));
        }
        // The badge on its own row (a wrapped paragraph would trim its padding).
        let badge_row = lines.remove(0);
        badge_row.render(Rect { height: 1, ..inner }, buf);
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
