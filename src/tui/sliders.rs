//! The parameter panel: the four main sliders with bars, the secondary ones,
//! and the focused slider's schema range, unit and steps.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget};

use super::app::{App, SLIDERS, SliderDef, Step};
use super::data::fmt_num;
use super::theme;

/// The slider panel of `app`.
pub struct Sliders<'a>(pub &'a App);

fn step_text(s: Step) -> String {
    match s {
        Step::Add(d) => format!("±{}", fmt_num(d)),
        Step::Mul(f) => format!("×{}", fmt_num(f)),
    }
}

/// A bar of `width` cells over the explore range with the value marked.
fn bar(def: &SliderDef, v: f64, width: usize, focused: bool) -> Vec<Span<'static>> {
    let (lo, hi) = def.explore;
    let lo_t = fmt_num(lo);
    let hi_t = fmt_num(hi);
    let inner = width.saturating_sub(lo_t.chars().count() + hi_t.chars().count() + 2);
    if inner < 3 {
        return Vec::new();
    }
    let frac = if v.is_finite() && hi > lo {
        if matches!(def.fine, Step::Mul(_)) && lo > 0.0 && v > 0.0 {
            (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
        } else {
            (v - lo) / (hi - lo)
        }
    } else {
        0.0
    };
    let pos = ((frac.clamp(0.0, 1.0)) * (inner - 1) as f64).round() as usize;
    let (fill, knob) = if focused {
        (Style::new().fg(theme::BAR_FOCUSED), theme::FOCUS)
    } else {
        (Style::new().fg(theme::BAR), theme::VALUE)
    };
    let outside = !(lo..=hi).contains(&v);
    vec![
        Span::styled(lo_t, theme::DIM),
        Span::raw(" "),
        Span::styled("━".repeat(pos), fill),
        Span::styled(if outside { "◆" } else { "●" }, knob),
        Span::styled("─".repeat(inner - 1 - pos), theme::DIM),
        Span::raw(" "),
        Span::styled(hi_t, theme::DIM),
    ]
}

impl Widget for Sliders<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let block = Block::bordered()
            .border_style(theme::BORDER)
            .title(Span::styled(format!(" {} ", app.origin), theme::TITLE))
            .title(Line::styled(" parameters ", theme::DIM).right_aligned());
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.width < 4 || inner.height == 0 {
            return;
        }
        let w = inner.width as usize;
        let mut lines: Vec<Line> = Vec::new();
        for (i, def) in SLIDERS.iter().enumerate() {
            let focused = i == app.focus;
            let v = app.value(i);
            let value = format!("{} {}", fmt_num(v), def.unit());
            let label = format!("{} {}", if focused { "▶" } else { " " }, def.label);
            let pad = w.saturating_sub(label.chars().count() + value.chars().count());
            let style = if focused { theme::FOCUS } else { Style::new() };
            lines.push(Line::from(vec![
                Span::styled(label, style),
                Span::raw(" ".repeat(pad)),
                Span::styled(value, if focused { theme::FOCUS } else { theme::VALUE }),
            ]));
            if def.primary {
                let mut spans = vec![Span::raw("  ")];
                spans.extend(bar(def, v, w.saturating_sub(2), focused));
                lines.push(Line::from(spans));
            }
        }
        let def = app.focused();
        let r = def.range();
        let range = format!(
            "{}{}, {}{} {}",
            if r.min_open { '(' } else { '[' },
            fmt_num(r.min),
            fmt_num(r.max),
            if r.max_open { ')' } else { ']' },
            def.unit()
        );
        lines.push(Line::from(vec![
            Span::styled(range, theme::DIM),
            Span::styled(
                format!("  ←→ {}  ⇧ {}", step_text(def.fine), step_text(def.coarse)),
                theme::DIM,
            ),
        ]));
        if (inner.height as usize) > lines.len() {
            lines.push(Line::styled(def.help().to_string(), theme::DIM));
        }
        Paragraph::new(lines).render(inner, buf);
    }
}
