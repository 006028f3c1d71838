//! The open dialog: pick a built-in or saved preset. It opens at once, before
//! the list is read; keys typed meanwhile wait in the dialog and apply when
//! the list arrives, so `o j j Enter` typed in one burst picks the third
//! entry. Enter submits the highlighted entry; Esc or q cancels.

use crossterm::event::{KeyCode, KeyEvent};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget, Wrap};
use unicode_width::UnicodeWidthChar;

use super::{Outcome, frame};
use crate::tui::presets::PresetSource;
use crate::tui::theme;
use crate::tui::widgets::centered;

/// The open dialog.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OpenDialog {
    /// Built-ins first, then saved files; `None` while the list is read.
    pub entries: Option<Vec<PresetSource>>,
    /// Highlighted entry.
    pub selected: usize,
    /// Why the last file could not be opened (shown in full in the dialog).
    pub error: Option<String>,
    /// Keys typed before the list arrived, in order.
    pending: Vec<KeyEvent>,
}

impl OpenDialog {
    /// The dialog, waiting for its list.
    pub fn loading() -> Self {
        OpenDialog::default()
    }

    /// The list arrived: highlight `current` (the open preset's label) and
    /// apply the keys typed meanwhile. Returns the first outcome that is not
    /// `Stay` and the keys typed after it (for the main screen).
    pub fn listed(
        &mut self,
        entries: Vec<PresetSource>,
        current: &str,
    ) -> (Outcome<PresetSource>, Vec<KeyEvent>) {
        self.selected = entries
            .iter()
            .position(|e| e.label() == current)
            .unwrap_or(0);
        self.entries = Some(entries);
        let mut keys = std::mem::take(&mut self.pending).into_iter();
        for k in keys.by_ref() {
            match self.key(&k) {
                Outcome::Stay => {}
                done => return (done, keys.collect()),
            }
        }
        (Outcome::Stay, Vec::new())
    }

    /// One key.
    pub fn key(&mut self, key: &KeyEvent) -> Outcome<PresetSource> {
        if matches!(key.code, KeyCode::Esc) {
            return Outcome::Cancel;
        }
        let Some(entries) = &self.entries else {
            self.pending.push(*key);
            return Outcome::Stay;
        };
        let n = entries.len().max(1);
        let before = self.selected;
        self.selected = match key.code {
            KeyCode::Char('q') => return Outcome::Cancel,
            KeyCode::Enter => {
                return match entries.get(self.selected) {
                    Some(e) => Outcome::Submit(e.clone()),
                    None => Outcome::Stay,
                };
            }
            KeyCode::Up | KeyCode::Char('k') => (self.selected + n - 1) % n,
            KeyCode::Down | KeyCode::Char('j') | KeyCode::Tab => (self.selected + 1) % n,
            KeyCode::Home | KeyCode::Char('g') => 0,
            KeyCode::End | KeyCode::Char('G') => n - 1,
            _ => self.selected,
        };
        // The error belongs to the entry it came from.
        if self.selected != before {
            self.error = None;
        }
        Outcome::Stay
    }

    /// The highlighted file could not be read: say why, keep the list open.
    pub fn refuse(&mut self, why: String) {
        self.error = Some(why);
    }
}

/// `text` cut to at most `width` terminal cells, with "…" when cut, padded to
/// `width`.
pub fn fit_cells(text: &str, width: usize) -> String {
    let cells: usize = text.chars().map(|c| c.width().unwrap_or(0)).sum();
    let mut out = String::new();
    let mut used = 0;
    if cells <= width {
        out.push_str(text);
        used = cells;
    } else if width > 0 {
        for c in text.chars() {
            let w = c.width().unwrap_or(0);
            if used + w + 1 > width {
                break;
            }
            out.push(c);
            used += w;
        }
        out.push('…');
        used += 1;
    }
    out.extend(std::iter::repeat_n(' ', width.saturating_sub(used)));
    out
}

/// Columns of the kind column (" built-in ").
const KIND_W: u16 = 10;

impl Widget for &OpenDialog {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let entries = self.entries.as_deref().unwrap_or(&[]);
        let longest = entries
            .iter()
            .map(|e| {
                e.label()
                    .chars()
                    .map(|c| c.width().unwrap_or(0))
                    .sum::<usize>()
            })
            .max()
            .unwrap_or(0) as u16;
        // Wide enough for the longest name when the terminal allows.
        let width = (longest + KIND_W + 3).clamp(50, 80).min(area.width);
        let name_w = width.saturating_sub(KIND_W + 3) as usize;
        let error_h = self.error.as_ref().map_or(0, |e| {
            let w = width.saturating_sub(2).max(1) as usize;
            (e.chars().count().div_ceil(w) + 2) as u16 // a blank line, and slack for word wrap
        });
        let rows = (area.height.saturating_sub(6 + error_h)).max(1) as usize;
        let h = entries.len().min(rows) as u16 + 2 + error_h;
        let rect = centered(area, width, h.max(3));
        Clear.render(rect, buf);
        let first = self.selected.saturating_sub(rows.saturating_sub(1));
        let mut lines: Vec<Line> = entries
            .iter()
            .enumerate()
            .skip(first)
            .take(rows)
            .map(|(i, e)| {
                let kind = match e {
                    PresetSource::Builtin(_) => "built-in",
                    PresetSource::File(_) => "saved",
                };
                let style = if i == self.selected {
                    theme::FOCUS.add_modifier(Modifier::REVERSED)
                } else {
                    Style::new()
                };
                Line::from(vec![
                    Span::styled(format!(" {}", fit_cells(&e.label(), name_w)), style),
                    Span::styled(format!("{kind:>9} "), theme::DIM),
                ])
            })
            .collect();
        if self.entries.is_none() {
            lines.push(Line::styled("reading the presets…", theme::BUSY));
        } else if lines.is_empty() {
            lines.push(Line::styled("no presets", theme::DIM));
        }
        if let Some(e) = &self.error {
            lines.push(Line::raw(""));
            lines.push(Line::styled(e.clone(), theme::ERROR));
        }
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(frame("open preset"))
            .render(rect, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crossterm::event::KeyModifiers;

    fn press(code: KeyCode) -> KeyEvent {
        KeyEvent::new(code, KeyModifiers::NONE)
    }

    #[test]
    fn keys_typed_before_the_list_apply_to_it() {
        let mut d = OpenDialog::loading();
        for k in [
            KeyCode::Char('j'),
            KeyCode::Char('j'),
            KeyCode::Enter,
            KeyCode::Char('q'),
        ] {
            assert_eq!(d.key(&press(k)), Outcome::Stay);
        }
        let list: Vec<PresetSource> = ["a", "b", "c", "d"]
            .iter()
            .map(|n| PresetSource::Builtin(n.to_string()))
            .collect();
        let (out, rest) = d.listed(list.clone(), "a");
        assert_eq!(out, Outcome::Submit(list[2].clone()));
        assert_eq!(rest, vec![press(KeyCode::Char('q'))], "the rest goes back");
        // Esc while loading cancels at once.
        assert_eq!(
            OpenDialog::loading().key(&press(KeyCode::Esc)),
            Outcome::Cancel
        );
    }

    #[test]
    fn long_names_are_cut_to_their_cells() {
        assert_eq!(fit_cells("abc", 5), "abc  ");
        assert_eq!(fit_cells("abcdef", 4), "abc…");
        // Double-width characters count two cells.
        assert_eq!(fit_cells("歯車歯車", 5), "歯車…");
        assert_eq!(fit_cells("", 0), "");
    }
}
