//! The save dialog: type the name to save the preset under and its one-line
//! description (Tab or ↑↓ switch the field). Enter submits a valid file stem
//! with the description; Esc cancels; other keys edit the field.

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

/// Longest description, in characters.
pub const MAX_DESCRIPTION_CHARS: usize = 200;

/// The save dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct SaveDialog {
    /// The name typed so far.
    pub buffer: String,
    /// The description typed so far.
    pub description: String,
    /// The description field has the keys (else the name).
    pub on_description: bool,
    /// The last refusal.
    pub error: Option<String>,
}

impl SaveDialog {
    /// The dialog, prefilled with `name` and `description`.
    pub fn new(name: String, description: String) -> Self {
        SaveDialog {
            buffer: name,
            description,
            on_description: false,
            error: None,
        }
    }

    /// One key: Enter submits (name, description).
    pub fn key(&mut self, key: &KeyEvent) -> Outcome<(String, String)> {
        match key.code {
            KeyCode::Esc => Outcome::Cancel,
            KeyCode::Tab | KeyCode::BackTab | KeyCode::Up | KeyCode::Down => {
                self.on_description = !self.on_description;
                Outcome::Stay
            }
            KeyCode::Enter => match validate_name(&self.buffer) {
                Ok(name) => {
                    Outcome::Submit((name, gearscope::numfmt::clean(self.description.trim())))
                }
                Err(e) => {
                    self.error = Some(e.clone());
                    Outcome::Refused(e)
                }
            },
            _ if self.on_description => {
                edit_buffer(&mut self.description, key, MAX_DESCRIPTION_CHARS);
                Outcome::Stay
            }
            _ => {
                // Room for a ".toml" the user may type.
                edit_buffer(&mut self.buffer, key, MAX_NAME_CHARS + 5);
                Outcome::Stay
            }
        }
    }
}

/// Longest name in bytes: with ".toml" it is a legal file name (255 bytes).
pub const MAX_NAME_BYTES: usize = 250;

/// Check a preset name typed for saving: a plain file stem of at most
/// [`MAX_NAME_CHARS`] characters and [`MAX_NAME_BYTES`] bytes, that
/// `--preset NAME` reads back as this file (not a flag, not a built-in).
pub fn validate_name(name: &str) -> Result<String, String> {
    let name = name.trim();
    let name = name.strip_suffix(".toml").unwrap_or(name);
    if name.is_empty() {
        return Err("type a name".into());
    }
    if name.starts_with('.') {
        return Err("a name may not start with '.'".into());
    }
    if name.starts_with('-') {
        return Err("a name may not start with '-' (`--preset -x` reads as a flag)".into());
    }
    if gearscope::preset::builtin_names().contains(&name) {
        return Err(format!(
            "'{name}' is a built-in preset: `--preset {name}` would load the built-in; choose another name"
        ));
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_alphanumeric() || matches!(c, '-' | '_' | '.')))
    {
        return Err(format!(
            "'{}' is not allowed in a name (letters, digits, - _ . only; no path separators)",
            gearscope::numfmt::clean(&c.to_string())
        ));
    }
    let n = name.chars().count();
    if n > MAX_NAME_CHARS {
        return Err(format!(
            "a name has at most {MAX_NAME_CHARS} characters (this one has {n})"
        ));
    }
    if name.len() > MAX_NAME_BYTES {
        return Err(format!(
            "a name has at most {MAX_NAME_BYTES} bytes (this one has {}; a letter outside ASCII takes 2 to 4)",
            name.len()
        ));
    }
    Ok(name.to_string())
}

impl Widget for &SaveDialog {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let field = |text: &str, active: bool| {
            if active {
                input(text)
            } else {
                Line::styled(format!("  {text}"), theme::VALUE)
            }
        };
        let mut lines = vec![
            Line::styled("name (letters, digits, - _ .):", theme::DIM),
            field(&self.buffer, !self.on_description),
            Line::styled("description (one line; Tab switches):", theme::DIM),
            field(&self.description, self.on_description),
        ];
        if let Some(e) = &self.error {
            lines.push(Line::styled(e.clone(), theme::ERROR));
        }
        // Wide enough for a 64-character name and the cursor.
        let rect = centered(area, 72, 10);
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
        // 64 four-byte letters: 256 bytes, no legal file name with ".toml".
        let e = validate_name(&"𝒜".repeat(MAX_NAME_CHARS)).unwrap_err();
        assert!(e.contains("at most 250 bytes") && e.contains("256"), "{e}");
        assert!(validate_name(&"𝒜".repeat(62)).is_ok());
    }

    #[test]
    fn names_that_would_not_read_back_are_refused_with_clean_messages() {
        for (name, needle) in [
            ("default", "built-in"),
            ("-rf", "flag"),
            ("a\u{202e}b", "\\u{202e}"),
        ] {
            let e = validate_name(name).unwrap_err();
            assert!(e.contains(needle), "{name:?}: {e}");
            assert!(!e.chars().any(gearscope::numfmt::is_unsafe), "{e:?}");
        }
        assert!(validate_name("a-rf").is_ok());
    }
}
