//! The help overlay, generated from the key table ([`super::keys::KEYS`]).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use super::keys::KEYS;
use super::theme;
use super::widgets::centered;

/// The help overlay.
pub struct Help;

impl Widget for Help {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let rect = centered(area, 76, KEYS.len() as u16 + 5);
        Clear.render(rect, buf);
        let block = Block::bordered()
            .border_style(theme::KEY)
            .title(Span::styled(" keys ", theme::TITLE))
            .title_bottom(Line::styled(" any key closes ", theme::DIM).right_aligned());
        let mut lines: Vec<Line> = KEYS
            .iter()
            .map(|row| {
                let keys = row.keys_text("  ");
                let pad = 24usize.saturating_sub(Span::raw(keys.as_str()).width());
                Line::from(vec![
                    Span::styled(keys + &" ".repeat(pad), theme::KEY),
                    Span::raw(row.help),
                ])
            })
            .collect();
        lines.push(Line::styled(
            "Every change recomputes in the background; the newest change wins.",
            theme::DIM,
        ));
        lines.push(Line::styled(
            "Mouse: click/drag a slider, wheel steps it; click a map cell or a column.",
            theme::DIM,
        ));
        Paragraph::new(lines).block(block).render(rect, buf);
    }
}
