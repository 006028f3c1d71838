//! The status line: computing / done in N ms / the last error, the last
//! message, and a reminder of the keys (with the continuation `c` and the
//! sweep direction `d` in the bifurcation view).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::{App, View};
use crate::tui::note::Level;
use crate::tui::sweep::direction_label;
use crate::tui::theme;

/// The status line of `app`.
pub struct StatusLine<'a>(pub &'a App);

impl Widget for StatusLine<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.is_empty() {
            return;
        }
        let app = self.0;
        let s = &app.sim;
        let mut spans = vec![if s.running {
            Span::styled(
                format!("computing… {:>3.0}%", 100.0 * s.progress.clamp(0.0, 1.0)),
                theme::BUSY,
            )
        } else if let Some(e) = &s.error {
            Span::styled(format!("error: {e}"), theme::ERROR)
        } else if let Some(ms) = s.elapsed_ms {
            Span::styled(format!("done in {ms} ms"), theme::OK)
        } else {
            Span::styled("idle", theme::DIM)
        }];
        if app.sweep.job.running {
            spans.push(Span::styled(
                format!(
                    " · sweep {} {:.0}%",
                    direction_label(app.sweep.direction),
                    100.0 * app.sweep.job.progress.clamp(0.0, 1.0)
                ),
                theme::BUSY,
            ));
        }
        if let Some((text, level)) = &app.message {
            spans.push(Span::styled(" · ", theme::DIM));
            spans.push(Span::styled(
                text.clone(),
                if *level == Level::Error {
                    theme::ERROR
                } else {
                    theme::VALUE
                },
            ));
        }
        let mut hint = Vec::new();
        if app.view == View::Bifurcation {
            // `c` here too: the diagram's title drops it first at 80 columns.
            hint.push(Span::styled("c", theme::KEY));
            hint.push(Span::styled(" continue ", theme::DIM));
            hint.push(Span::styled("d", theme::KEY));
            hint.push(Span::styled(
                format!(" {} ", direction_label(app.sweep.direction)),
                theme::DIM,
            ));
        }
        hint.extend([
            Span::styled("?", theme::KEY),
            Span::styled(" help ", theme::DIM),
            Span::styled("q", theme::KEY),
            Span::styled(" quit", theme::DIM),
        ]);
        let hint_w: usize = hint.iter().map(|s| s.width()).sum();
        let left_w = (area.width as usize).saturating_sub(hint_w + 1);
        // Truncate the left part so the hint always shows.
        let mut used = 0;
        let mut left = Vec::new();
        for sp in spans {
            let w = sp.width();
            if used + w <= left_w {
                used += w;
                left.push(sp);
            } else {
                let room = left_w.saturating_sub(used);
                let text: String = sp.content.chars().take(room.saturating_sub(1)).collect();
                if room > 1 {
                    used += text.chars().count() + 1;
                    left.push(Span::styled(format!("{text}…"), sp.style));
                }
                break;
            }
        }
        left.push(Span::raw(
            " ".repeat((area.width as usize).saturating_sub(used + hint_w)),
        ));
        left.extend(hint);
        Line::from(left).render(area, buf);
    }
}
