//! The value dialog: type a number for one slider. Enter submits a finite
//! number (the app then sets it, and may refuse it with the schema's range);
//! Esc cancels; other keys edit the text.

use crossterm::event::{KeyCode, KeyEvent};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Clear, Paragraph, Widget, Wrap};

use super::{Outcome, edit_buffer, frame, input};
use crate::tui::sliders::table;
use crate::tui::theme;
use crate::tui::widgets::centered;

/// Longest text the field takes.
const MAX_CHARS: usize = 64;

/// The value dialog of slider `index`.
#[derive(Debug, Clone, PartialEq)]
pub struct EditDialog {
    /// Slider index (into [`table()`]).
    pub index: usize,
    /// What is typed so far.
    pub buffer: String,
    /// The last refusal.
    pub error: Option<String>,
}

impl EditDialog {
    /// The dialog for slider `index`, prefilled with its value `v`.
    pub fn new(index: usize, v: f64) -> Self {
        EditDialog {
            index,
            buffer: if v.is_finite() {
                format!("{v}")
            } else {
                String::new()
            },
            error: None,
        }
    }

    fn allowed(&self) -> String {
        gearscope::preset::key_spec(table()[self.index].key)
            .map(|s| s.allowed())
            .unwrap_or_default()
    }

    /// One key.
    pub fn key(&mut self, key: &KeyEvent) -> Outcome<f64> {
        match key.code {
            KeyCode::Esc => Outcome::Cancel,
            KeyCode::Enter => {
                let name = table()[self.index].key;
                let raw = self.buffer.trim();
                let allowed = self.allowed();
                let refusal = match parse_number(raw) {
                    Some(v) if v.is_finite() => return Outcome::Submit(v),
                    Some(_) => format!("'{raw}' is not a finite number: {name} expects {allowed}"),
                    None if raw.is_empty() => format!("type a value: {name} expects {allowed}"),
                    None => format!("'{raw}' is not a number: {name} expects {allowed}"),
                };
                self.refuse(refusal.clone());
                Outcome::Refused(refusal)
            }
            _ => {
                edit_buffer(&mut self.buffer, key, MAX_CHARS);
                Outcome::Stay
            }
        }
    }

    /// Show why the submitted value was refused.
    pub fn refuse(&mut self, why: String) {
        self.error = Some(why);
    }
}

/// A typed number: Rust's float syntax (so `1e-5`, `.5`, `5.`, `+2`), with a
/// decimal comma accepted and `_` digit separators ignored.
pub fn parse_number(raw: &str) -> Option<f64> {
    let t: String = raw
        .trim()
        .chars()
        .filter(|c| *c != '_')
        .map(|c| if c == '−' { '-' } else { c })
        .collect();
    let t = if t.contains(',') && !t.contains('.') {
        t.replacen(',', ".", 1)
    } else {
        t
    };
    // Rust also reads "inf", "nan" and "infinity"; those are not values.
    if t.is_empty()
        || t.chars()
            .any(|c| c.is_alphabetic() && !matches!(c, 'e' | 'E'))
    {
        return None;
    }
    t.parse().ok()
}

impl Widget for &EditDialog {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let def = table()[self.index];
        let mut lines = vec![
            Line::styled(format!("{} ({})", def.key, def.help()), theme::DIM),
            Line::styled(format!("allowed: {}", self.allowed()), theme::DIM),
            input(&self.buffer),
        ];
        if let Some(e) = &self.error {
            lines.push(Line::styled(e.clone(), theme::ERROR));
        }
        let rect = centered(area, 64, 8);
        Clear.render(rect, buf);
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(frame(&format!("set {}", def.label)))
            .render(rect, buf);
    }
}
