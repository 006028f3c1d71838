//! Modal dialogs: what they share. Each dialog is its own small state
//! machine in its own file (`edit.rs`, `save.rs`, `open.rs`): it takes a key and answers with an [`Outcome`]; the app
//! acts on the outcome. A new dialog adds a variant here and a file.

use crossterm::event::KeyEvent;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Widget};

pub mod edit;
pub mod open;
pub mod save;

use super::theme;
use edit::EditDialog;
use open::OpenDialog;
use save::SaveDialog;

/// A modal dialog.
#[derive(Debug, Clone, PartialEq)]
pub enum Dialog {
    /// Type a value for a slider.
    Edit(EditDialog),
    /// Ask for the name to save under.
    Save(SaveDialog),
    /// Pick a preset to open.
    Open(OpenDialog),
}

/// What a dialog made of a key.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome<T> {
    /// Still open, nothing to do.
    Stay,
    /// Closed without a result (Esc).
    Cancel,
    /// Confirmed with this result.
    Submit(T),
    /// The input was refused; the dialog stays open and shows why.
    Refused(String),
}

/// Line editing of a text field: Backspace, Ctrl-U (clear), Ctrl-W (delete
/// the last word); other Ctrl/Alt chords are ignored rather than typed. At
/// most `max` characters.
pub fn edit_buffer(buffer: &mut String, key: &KeyEvent, max: usize) {
    use crossterm::event::{KeyCode, KeyModifiers};
    let chord = key
        .modifiers
        .intersects(KeyModifiers::CONTROL | KeyModifiers::ALT);
    match key.code {
        KeyCode::Backspace => {
            buffer.pop();
        }
        KeyCode::Char('u') if chord => buffer.clear(),
        KeyCode::Char('w') if chord => {
            let keep = buffer.trim_end().rfind(' ').map_or(0, |i| i + 1);
            buffer.truncate(keep);
        }
        KeyCode::Char(_) if chord => {}
        KeyCode::Char(c) if buffer.chars().count() < max && !c.is_control() => buffer.push(c),
        _ => {}
    }
}

/// The frame of a dialog.
pub fn frame(title: &str) -> Block<'static> {
    Block::bordered()
        .border_style(theme::KEY)
        .title(Span::styled(format!(" {title} "), theme::TITLE))
        .title_bottom(Line::styled(" Enter ok · Esc cancel ", theme::DIM).right_aligned())
}

/// The input line of a text field, with its cursor.
pub fn input(buffer: &str) -> Line<'static> {
    Line::from(vec![
        Span::styled("> ", theme::KEY),
        Span::styled(buffer.to_string(), theme::VALUE),
        Span::styled("█", theme::KEY),
    ])
}

/// A dialog over the main screen.
pub struct DialogView<'a>(pub &'a Dialog);

impl Widget for DialogView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        match self.0 {
            Dialog::Edit(d) => d.render(area, buf),
            Dialog::Save(d) => d.render(area, buf),
            Dialog::Open(d) => d.render(area, buf),
        }
    }
}
