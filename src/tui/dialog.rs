//! Modal dialogs: type a value, save under a name, open a preset.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use super::app::{Dialog, PresetSource, SLIDERS};
use super::help::centered;
use super::theme;

/// A dialog over the main screen.
pub struct DialogView<'a>(pub &'a Dialog);

fn frame(title: &str) -> Block<'static> {
    Block::bordered()
        .border_style(theme::KEY)
        .title(Span::styled(format!(" {title} "), theme::TITLE))
        .title_bottom(Line::styled(" Enter ok · Esc cancel ", theme::DIM).right_aligned())
}

fn input(buffer: &str) -> Line<'static> {
    Line::from(vec![
        Span::styled("> ", theme::KEY),
        Span::styled(buffer.to_string(), theme::VALUE),
        Span::styled("█", theme::KEY),
    ])
}

impl Widget for DialogView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        match self.0 {
            Dialog::Edit {
                index,
                buffer,
                error,
            } => {
                let def = SLIDERS[*index];
                let allowed = gearscope::preset::key_spec(def.key)
                    .map(|s| s.allowed())
                    .unwrap_or_default();
                let mut lines = vec![
                    Line::styled(format!("{} ({})", def.key, def.help()), theme::DIM),
                    Line::styled(format!("allowed: {allowed}"), theme::DIM),
                    input(buffer),
                ];
                if let Some(e) = error {
                    lines.push(Line::styled(e.clone(), theme::ERROR));
                }
                let rect = centered(area, 64, 8);
                Clear.render(rect, buf);
                Paragraph::new(lines)
                    .wrap(Wrap { trim: false })
                    .block(frame(&format!("set {}", def.label)))
                    .render(rect, buf);
            }
            Dialog::Save { buffer, error } => {
                let mut lines = vec![
                    Line::styled("name (letters, digits, - _ .):", theme::DIM),
                    input(buffer),
                ];
                if let Some(e) = error {
                    lines.push(Line::styled(e.clone(), theme::ERROR));
                }
                let rect = centered(area, 64, 7);
                Clear.render(rect, buf);
                Paragraph::new(lines)
                    .wrap(Wrap { trim: false })
                    .block(frame("save preset"))
                    .render(rect, buf);
            }
            Dialog::Open {
                entries,
                selected,
                error,
            } => {
                let width = 50u16.min(area.width);
                // The whole error, wrapped, under the list.
                let error_lines: Vec<Line> = error
                    .iter()
                    .map(|e| Line::styled(e.clone(), theme::ERROR))
                    .collect();
                let error_h = error.as_ref().map_or(0, |e| {
                    let w = width.saturating_sub(2).max(1) as usize;
                    (e.chars().count().div_ceil(w) + 2) as u16 // a blank line, and slack for word wrap
                });
                let rows = (area.height.saturating_sub(6 + error_h)).max(1) as usize;
                let h = entries.len().min(rows) as u16 + 2 + error_h;
                let rect = centered(area, width, h.max(3));
                Clear.render(rect, buf);
                let first = selected.saturating_sub(rows.saturating_sub(1));
                let lines: Vec<Line> = entries
                    .iter()
                    .enumerate()
                    .skip(first)
                    .take(rows)
                    .map(|(i, e)| {
                        let kind = match e {
                            PresetSource::Builtin(_) => "built-in",
                            PresetSource::File(_) => "saved",
                        };
                        let style = if i == *selected {
                            theme::FOCUS.add_modifier(Modifier::REVERSED)
                        } else {
                            Style::new()
                        };
                        Line::from(vec![
                            Span::styled(format!(" {:<36}", e.label()), style),
                            Span::styled(format!("{kind:>9} "), theme::DIM),
                        ])
                    })
                    .collect();
                let mut lines = if lines.is_empty() {
                    vec![Line::styled("no presets", theme::DIM)]
                } else {
                    lines
                };
                if !error_lines.is_empty() {
                    lines.push(Line::raw(""));
                    lines.extend(error_lines);
                }
                Paragraph::new(lines)
                    .wrap(Wrap { trim: false })
                    .block(frame("open preset"))
                    .render(rect, buf);
            }
        }
    }
}
