//! The open dialog: pick a built-in or saved preset, each listed with its
//! description; typing filters the list (by name or description, any case),
//! ↑↓ (or Tab) move, Backspace edits the filter, Enter opens the highlighted
//! entry, Esc cancels. It opens at once, before the list is read; keys typed
//! meanwhile wait in the dialog and apply when the list arrives, so `o ↓ ↓
//! Enter` typed in one burst picks the third entry.

use crossterm::event::{KeyCode, KeyEvent};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget, Wrap};
use unicode_width::UnicodeWidthChar;

use super::{Outcome, edit_buffer, frame};
use crate::tui::presets::PresetEntry;
use crate::tui::theme;
use crate::tui::widgets::centered;
use gearscope::catalog::Source;

/// Longest filter, in characters.
const MAX_FILTER: usize = 40;

/// The open dialog.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OpenDialog {
    /// Built-ins first, then saved files; `None` while the list is read.
    pub entries: Option<Vec<PresetEntry>>,
    /// What is typed: only the entries whose name or description contain it.
    pub filter: String,
    /// Highlighted entry, among those the filter shows.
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
        entries: Vec<PresetEntry>,
        current: &str,
    ) -> (Outcome<Source>, Vec<KeyEvent>) {
        self.selected = entries
            .iter()
            .position(|e| e.source.label() == current)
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

    /// The entries the filter shows, in order.
    pub fn shown(&self) -> Vec<&PresetEntry> {
        let f = self.filter.to_lowercase();
        self.entries
            .iter()
            .flatten()
            .filter(|e| {
                f.is_empty()
                    || e.source.label().to_lowercase().contains(&f)
                    || e.description.to_lowercase().contains(&f)
            })
            .collect()
    }

    /// One key.
    pub fn key(&mut self, key: &KeyEvent) -> Outcome<Source> {
        if matches!(key.code, KeyCode::Esc) {
            return Outcome::Cancel;
        }
        if self.entries.is_none() {
            self.pending.push(*key);
            return Outcome::Stay;
        }
        let n = self.shown().len().max(1);
        let before = (self.selected, self.filter.clone());
        match key.code {
            KeyCode::Enter => {
                return match self.shown().get(self.selected) {
                    Some(e) => Outcome::Submit(e.source.clone()),
                    None => Outcome::Stay,
                };
            }
            KeyCode::Up | KeyCode::BackTab => self.selected = (self.selected + n - 1) % n,
            KeyCode::Down | KeyCode::Tab => self.selected = (self.selected + 1) % n,
            KeyCode::Home => self.selected = 0,
            KeyCode::End => self.selected = n - 1,
            _ => {
                edit_buffer(&mut self.filter, key, MAX_FILTER);
                if self.filter != before.1 {
                    self.selected = 0;
                }
            }
        }
        // The error belongs to the entry it came from.
        if (self.selected, &self.filter) != (before.0, &before.1) {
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
        let shown = self.shown();
        let longest = shown
            .iter()
            .map(|e| {
                e.source
                    .label()
                    .chars()
                    .map(|c| c.width().unwrap_or(0))
                    .sum::<usize>()
            })
            .max()
            .unwrap_or(0);
        let width = 80.min(area.width);
        // The name column: the longest name, at most half the dialog.
        let name_w = longest.clamp(8, (width as usize / 2).max(8));
        let desc_w = (width as usize).saturating_sub(name_w + KIND_W as usize + 4);
        let error_h = self.error.as_ref().map_or(0, |e| {
            let w = width.saturating_sub(2).max(1) as usize;
            (e.chars().count().div_ceil(w) + 2) as u16 // a blank line, and slack for word wrap
        });
        let rows = (area.height.saturating_sub(7 + error_h)).max(1) as usize;
        let h = shown.len().min(rows).max(1) as u16 + 3 + error_h;
        let rect = centered(area, width, h.max(4));
        Clear.render(rect, buf);
        let first = self.selected.saturating_sub(rows.saturating_sub(1));
        let mut lines = vec![Line::from(vec![
            Span::styled("filter ", theme::DIM),
            Span::styled(self.filter.clone(), theme::VALUE),
            Span::styled("█", theme::KEY),
            Span::styled("  type to filter · ↑↓ Enter", theme::DIM),
        ])];
        lines.extend(
            shown
                .iter()
                .enumerate()
                .skip(first)
                .take(rows)
                .map(|(i, e)| {
                    let kind = match e.source {
                        Source::Builtin(_) => "built-in",
                        Source::File(_) => "saved",
                    };
                    let style = if i == self.selected {
                        theme::FOCUS.add_modifier(Modifier::REVERSED)
                    } else {
                        Style::new()
                    };
                    Line::from(vec![
                        Span::styled(format!(" {} ", fit_cells(&e.source.label(), name_w)), style),
                        Span::styled(fit_cells(&e.description, desc_w), theme::DIM),
                        Span::styled(format!("{kind:>9} "), theme::DIM),
                    ])
                }),
        );
        if self.entries.is_none() {
            lines.push(Line::styled("reading the presets…", theme::BUSY));
        } else if shown.is_empty() {
            lines.push(Line::styled("no preset matches", theme::DIM));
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
            KeyCode::Down,
            KeyCode::Down,
            KeyCode::Enter,
            KeyCode::Char('q'),
        ] {
            assert_eq!(d.key(&press(k)), Outcome::Stay);
        }
        let list: Vec<PresetEntry> = ["a", "b", "c", "d"]
            .iter()
            .map(|n| PresetEntry {
                source: Source::Builtin(n.to_string()),
                description: format!("preset {n}"),
            })
            .collect();
        let (out, rest) = d.listed(list.clone(), "a");
        assert_eq!(out, Outcome::Submit(list[2].source.clone()));
        assert_eq!(rest, vec![press(KeyCode::Char('q'))], "the rest goes back");
        // Esc while loading cancels at once.
        assert_eq!(
            OpenDialog::loading().key(&press(KeyCode::Esc)),
            Outcome::Cancel
        );
    }

    #[test]
    fn typing_filters_by_name_or_description() {
        let mut d = OpenDialog::loading();
        let entry = |n: &str, desc: &str| PresetEntry {
            source: Source::Builtin(n.into()),
            description: desc.into(),
        };
        d.listed(
            vec![
                entry("default", "nominal point"),
                entry("period-4", "four Poincaré points"),
                entry("chaos", "a strange attractor at 1900 rpm"),
            ],
            "default",
        );
        for c in "ATTR".chars() {
            d.key(&press(KeyCode::Char(c)));
        }
        let names: Vec<String> = d.shown().iter().map(|e| e.source.label()).collect();
        assert_eq!(names, ["chaos"]);
        assert_eq!(
            d.key(&press(KeyCode::Enter)),
            Outcome::Submit(Source::Builtin("chaos".into()))
        );
        for _ in 0..4 {
            d.key(&press(KeyCode::Backspace));
        }
        d.key(&press(KeyCode::Char('p')));
        assert_eq!(d.shown().len(), 3, "p is in every name or description");
        d.key(&press(KeyCode::Char('e')));
        d.key(&press(KeyCode::Char('r')));
        assert_eq!(d.shown().len(), 1);
        for c in "zzz".chars() {
            d.key(&press(KeyCode::Char(c)));
        }
        assert!(d.shown().is_empty());
        assert_eq!(
            d.key(&press(KeyCode::Enter)),
            Outcome::Stay,
            "nothing to open"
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
