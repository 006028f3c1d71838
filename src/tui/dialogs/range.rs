//! The range dialog (`R`): type the swept window of the bifurcation view
//! (`from to [values]`) or of the map (`x_from x_to y_from y_to [nx ny]`).
//! Enter submits the numbers (the app validates them against the keys'
//! ranges and may refuse them: the dialog stays open with why); Esc cancels.

use crossterm::event::{KeyCode, KeyEvent};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Clear, Paragraph, Widget, Wrap};

use super::edit::parse_number;
use super::{Outcome, edit_buffer, frame, input};
use crate::tui::theme;
use crate::tui::widgets::centered;

/// Longest text the field takes.
const MAX_CHARS: usize = 96;

/// What the typed range is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeFor {
    /// The bifurcation view's window: 2 or 3 numbers.
    Sweep,
    /// The map's two axes: 4 or 6 numbers.
    Map,
}

/// The range dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeDialog {
    /// What the range is for.
    pub target: RangeFor,
    /// What the numbers mean (shown above the field).
    pub prompt: String,
    /// What is typed so far.
    pub buffer: String,
    /// The last refusal.
    pub error: Option<String>,
}

impl RangeDialog {
    /// The dialog for `target`, explained by `prompt`, prefilled with `now`.
    pub fn new(target: RangeFor, prompt: String, now: String) -> Self {
        RangeDialog {
            target,
            prompt,
            buffer: now,
            error: None,
        }
    }

    /// How many numbers the field takes.
    fn counts(&self) -> [usize; 2] {
        match self.target {
            RangeFor::Sweep => [2, 3],
            RangeFor::Map => [4, 6],
        }
    }

    /// One key.
    pub fn key(&mut self, key: &KeyEvent) -> Outcome<Vec<f64>> {
        match key.code {
            KeyCode::Esc => Outcome::Cancel,
            KeyCode::Enter => match self.parse() {
                Ok(v) => Outcome::Submit(v),
                Err(e) => {
                    self.refuse(e.clone());
                    Outcome::Refused(e)
                }
            },
            _ => {
                edit_buffer(&mut self.buffer, key, MAX_CHARS);
                Outcome::Stay
            }
        }
    }

    /// The typed numbers, or why they are not a range.
    fn parse(&self) -> Result<Vec<f64>, String> {
        let words: Vec<&str> = self
            .buffer
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|w| !w.is_empty())
            .collect();
        let [short, long] = self.counts();
        if words.len() != short && words.len() != long {
            return Err(format!(
                "type {short} or {long} numbers ({}); got {}",
                self.prompt,
                words.len()
            ));
        }
        words
            .iter()
            .map(|w| match parse_number(w) {
                Some(v) if v.is_finite() => Ok(v),
                _ => Err(format!("'{w}' is not a finite number ({})", self.prompt)),
            })
            .collect()
    }

    /// Show why the submitted range was refused.
    pub fn refuse(&mut self, why: String) {
        self.error = Some(why);
    }
}

impl Widget for &RangeDialog {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let mut lines = vec![
            Line::styled(self.prompt.clone(), theme::DIM),
            input(&self.buffer),
        ];
        if let Some(e) = &self.error {
            lines.push(Line::styled(e.clone(), theme::ERROR));
        }
        let rect = centered(area, 76, 8);
        Clear.render(rect, buf);
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(frame("range"))
            .render(rect, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crossterm::event::KeyModifiers;

    fn typed(target: RangeFor, text: &str) -> Outcome<Vec<f64>> {
        let mut d = RangeDialog::new(target, "from to [values]".into(), text.into());
        d.key(&KeyEvent::new(KeyCode::Enter, KeyModifiers::NONE))
    }

    #[test]
    fn a_range_is_two_or_three_numbers_and_a_map_four_or_six() {
        assert_eq!(
            typed(RangeFor::Sweep, "0.115 0.1285 136"),
            Outcome::Submit(vec![0.115, 0.1285, 136.0])
        );
        assert_eq!(
            typed(RangeFor::Sweep, "600, 1000"),
            Outcome::Submit(vec![600.0, 1000.0])
        );
        assert!(
            matches!(typed(RangeFor::Sweep, "1"), Outcome::Refused(e) if e.contains("type 2 or 3"))
        );
        assert!(matches!(typed(RangeFor::Sweep, "1 x"), Outcome::Refused(e) if e.contains("'x'")));
        assert!(matches!(
            typed(RangeFor::Sweep, "1 inf"),
            Outcome::Refused(_)
        ));
        assert_eq!(
            typed(RangeFor::Map, "1 2 3 4"),
            Outcome::Submit(vec![1.0, 2.0, 3.0, 4.0])
        );
        assert!(matches!(typed(RangeFor::Map, "1 2 3"), Outcome::Refused(_)));
    }
}
