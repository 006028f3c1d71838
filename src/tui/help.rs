//! The help overlay: the table of keys.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use super::theme;

/// (keys, what they do) — also the README's key table.
pub const KEYS: &[(&str, &str)] = &[
    ("↑ ↓  k j  Tab", "focus a parameter"),
    ("← →  h l", "fine step"),
    ("⇧← ⇧→  H L  PgUp PgDn", "coarse step"),
    ("Enter  e  =", "type a value exactly"),
    ("b", "bifurcation view of the focused parameter"),
    ("d", "sweep direction: up → down → both (hysteresis)"),
    (
        "M",
        "regime map of the focused parameter × the next (Enter loads a cell)",
    ),
    ("v", "phase plane under the Poincaré points"),
    ("m", "cycle chart markers (half-block/dot/block/braille)"),
    ("s", "save the preset (asks for a name)"),
    ("o", "open a built-in or saved preset"),
    ("n  p", "next / previous built-in preset"),
    ("r", "reset to the opened preset"),
    ("?  F1", "this help"),
    (
        "q  Esc  Ctrl-C",
        "quit (Esc closes a dialog or the sweep first)",
    ),
];

/// The help overlay.
pub struct Help;

/// A centred rectangle of at most `w`×`h` inside `area`.
pub fn centered(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

impl Widget for Help {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let rect = centered(area, 76, KEYS.len() as u16 + 4);
        Clear.render(rect, buf);
        let block = Block::bordered()
            .border_style(theme::KEY)
            .title(Span::styled(" keys ", theme::TITLE))
            .title_bottom(Line::styled(" any key closes ", theme::DIM).right_aligned());
        let mut lines: Vec<Line> = KEYS
            .iter()
            .map(|(k, what)| {
                Line::from(vec![
                    Span::styled(format!("{k:<22}"), theme::KEY),
                    Span::raw(*what),
                ])
            })
            .collect();
        lines.push(Line::styled(
            "Every change recomputes in the background; the newest change wins.",
            theme::DIM,
        ));
        Paragraph::new(lines).block(block).render(rect, buf);
    }
}
