//! The save dialog: type the name to save the preset under. Enter submits a
//! valid file stem; Esc cancels; other keys edit the text.

use crossterm::event::{KeyCode, KeyEvent};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Clear, Paragraph, Widget, Wrap};

use super::{Outcome, edit_buffer, frame, input};
use crate::tui::theme;
use crate::tui::widgets::centered;

/// Longest name, in characters (not bytes).
pub const MAX_NAME_CHARS: usize = 64;

/// The save dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct SaveDialog {
    /// What is typed so far.
    pub buffer: String,
    /// The last refusal.
    pub error: Option<String>,
}

impl SaveDialog {
    /// The dialog, prefilled with `name`.
    pub fn new(name: String) -> Self {
        SaveDialog {
            buffer: name,
            error: None,
        }
    }

    /// One key.
    pub fn key(&mut self, key: &KeyEvent) -> Outcome<String> {
        match key.code {
            KeyCode::Esc => Outcome::Cancel,
            KeyCode::Enter => match validate_name(&self.buffer) {
                Ok(name) => Outcome::Submit(name),
                Err(e) => {
                    self.error = Some(e.clone());
                    Outcome::Refused(e)
                }
            },
            _ => {
                // Room for a ".toml" the user may type.
                edit_buffer(&mut self.buffer, key, MAX_NAME_CHARS + 5);
                Outcome::Stay
            }
        }
    }
}

/// Check a preset name typed for saving: a plain file stem of at most
/// [`MAX_NAME_CHARS`] characters.
pub fn validate_name(name: &str) -> Result<String, String> {
    let name = name.trim();
    let name = name.strip_suffix(".toml").unwrap_or(name);
    if name.is_empty() {
        return Err("type a name".into());
    }
    if name.starts_with('.') {
        return Err("a name may not start with '.'".into());
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_alphanumeric() || matches!(c, '-' | '_' | '.')))
    {
        return Err(format!(
            "'{c}' is not allowed in a name (letters, digits, - _ . only; no path separators)"
        ));
    }
    let n = name.chars().count();
    if n > MAX_NAME_CHARS {
        return Err(format!(
            "a name has at most {MAX_NAME_CHARS} characters (this one has {n})"
        ));
    }
    Ok(name.to_string())
}

impl Widget for &SaveDialog {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let mut lines = vec![
            Line::styled("name (letters, digits, - _ .):", theme::DIM),
            input(&self.buffer),
        ];
        if let Some(e) = &self.error {
            lines.push(Line::styled(e.clone(), theme::ERROR));
        }
        // Wide enough for a 64-character name and the cursor.
        let rect = centered(area, 72, 7);
        Clear.render(rect, buf);
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(frame("save preset"))
            .render(rect, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_name_limit_counts_characters() {
        let cjk: String = "歯車".repeat(15); // 30 characters, 90 bytes
        assert_eq!(validate_name(&cjk).unwrap(), cjk);
        let max = "a".repeat(MAX_NAME_CHARS);
        assert_eq!(validate_name(&max).unwrap(), max);
        let e = validate_name(&"é".repeat(MAX_NAME_CHARS + 1)).unwrap_err();
        assert!(
            e.contains("at most 64 characters") && e.contains("65"),
            "{e}"
        );
        assert_eq!(
            validate_name(&"é".repeat(MAX_NAME_CHARS))
                .unwrap()
                .chars()
                .count(),
            64
        );
    }
}
