//! The info panel (`i`): what the screen shows and what to look for — the
//! lesson step's title and text, or the preset's name, description and
//! notes — with the current verdict and its reason, all wrapped (nothing is
//! cut in the middle of a number). It covers the bottom of the right-hand
//! view, only as tall as its text.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use gearscope::analysis::Regime;

use crate::tui::help::wrap;
use crate::tui::theme;

/// The info panel's content.
#[derive(Debug, Clone, Copy)]
pub struct InfoPanel<'a> {
    /// The title: the step's title or the preset's name.
    pub title: &'a str,
    /// The preset's one-line description.
    pub description: &'a str,
    /// What to look for (the lesson step's text or the preset's notes).
    pub look_for: Option<&'a str>,
    /// Step `i` (from 1) of `n` when a lesson is open.
    pub step: Option<(usize, usize)>,
    /// The current verdict, when known.
    pub regime: Option<&'a Regime>,
}

impl InfoPanel<'_> {
    /// The panel's lines wrapped to `width`.
    pub fn lines(&self, width: usize) -> Vec<Line<'static>> {
        let mut out: Vec<Line<'static>> = Vec::new();
        let para = |out: &mut Vec<Line<'static>>, text: &str, style| {
            for l in wrap(text, width) {
                out.push(Line::styled(l, style));
            }
        };
        if !self.description.is_empty() {
            para(&mut out, self.description, theme::DIM);
        }
        if let Some(text) = self.look_for.filter(|t| !t.trim().is_empty()) {
            out.push(Line::styled("what to look for", theme::TITLE));
            para(&mut out, text, theme::VALUE);
        }
        if let Some(g) = self.regime {
            let symbol = theme::kind_symbol(g.kind);
            let head = format!("now [{symbol}] {}", g.reason);
            para(&mut out, &head, theme::DIM);
        }
        out
    }
}

impl Widget for InfoPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < 8 || area.height < 3 {
            return;
        }
        let lines = self.lines(area.width.saturating_sub(2) as usize);
        let h = (lines.len() as u16 + 2).min(area.height);
        let rect = Rect {
            y: area.bottom() - h,
            height: h,
            ..area
        };
        let title = match self.step {
            Some((i, n)) => format!(" ({i}/{n}) {} ", self.title),
            None => format!(" {} ", self.title),
        };
        let keys = if self.step.is_some() {
            " n/p step · i hides "
        } else {
            " i hides "
        };
        let more = lines.len() as u16 + 2 > h;
        let mut block = Block::bordered()
            .border_style(theme::KEY)
            .title(Span::styled(title, theme::TITLE))
            .title_bottom(Line::styled(keys, theme::DIM).right_aligned());
        if more {
            block = block.title_bottom(Line::styled(" … (enlarge for more) ", theme::DIM));
        }
        Clear.render(rect, buf);
        Paragraph::new(lines).block(block).render(rect, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_text_wraps_whole_words_inside_the_panel() {
        let regime = crate::tui::fixtures::fixed_response().regime;
        let text = "The 0–1 test reads K = 0.51 on this periodic orbit: on a short periodic \
                    record K is not reliable, so the label follows the repeating points.";
        let p = InfoPanel {
            title: "7 · Period-4",
            description: "period-4 on the way to chaos",
            look_for: Some(text),
            step: Some((7, 12)),
            regime: Some(&regime),
        };
        for w in [20u16, 44, 82] {
            let area = Rect::new(0, 0, w, 30);
            let mut buf = Buffer::empty(area);
            p.render(area, &mut buf);
            let screen: String = (0..30)
                .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>() + "\n")
                .collect();
            let flat: String = screen
                .lines()
                .map(|l| l.trim_matches(|c: char| c == '│' || c == ' '))
                .collect::<Vec<_>>()
                .join(" ");
            assert!(
                flat.contains("K = 0.51 on"),
                "{w}: a number was cut\n{screen}"
            );
            assert!(screen.contains("(7/12)") || w < 30, "{screen}");
            assert!(flat.contains("period 1 and λ1 < 0"), "{screen}");
        }
    }
}
