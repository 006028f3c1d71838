//! The lecturer's seat: a session whose key is in `--teacher-keys` gets a
//! console instead of an explorer. It lists the connected sessions (the
//! SSH user name each client sent, its preset and its regime, refreshed
//! every second) and sends a step of the server's `--lesson` to every
//! student: their explorer moves to it, and they may leave it again (the
//! step arrives as the explorer's own "step loaded" message).
//!
//! Keys: `n` / `p` the next / previous step, `1`–`9` that step, `q` (or
//! Ctrl-C) leaves. Nothing about the students is kept beyond the running
//! sessions, and nothing is written.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Block, Paragraph, Row, Table, Widget};

use super::Shared;
use super::explorer::{self, Seat};
use crate::tui::app::Msg;
use crate::tui::theme;

/// How often the list is redrawn.
const REFRESH: Duration = Duration::from_secs(1);

/// One row of the list.
#[derive(Debug, Clone, PartialEq)]
pub struct Row3 {
    /// The SSH user name.
    pub user: String,
    /// Preset (and lesson step).
    pub preset: String,
    /// Regime.
    pub regime: String,
}

/// What the console shows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Console {
    /// The students' sessions.
    pub rows: Vec<Row3>,
    /// The lesson's name and step count, if the server walks one.
    pub lesson: Option<(String, usize)>,
    /// The last step sent (0: none yet).
    pub step: usize,
    /// The last thing done (or why not).
    pub note: String,
}

impl Widget for &Console {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let [list, foot] =
            Layout::vertical([Constraint::Min(3), Constraint::Length(2)]).areas(area);
        let title = format!(
            " gearscope serve · lecturer · {} students ",
            self.rows.len()
        );
        let rows = self
            .rows
            .iter()
            .map(|r| Row::new(vec![r.user.clone(), r.preset.clone(), r.regime.clone()]));
        let widths = [
            Constraint::Length(16),
            Constraint::Min(20),
            Constraint::Length(22),
        ];
        Table::new(rows, widths)
            .header(Row::new(vec!["user", "preset", "regime"]).style(theme::DIM))
            .block(Block::bordered().title(title))
            .render(list, buf);
        let lesson = match &self.lesson {
            Some((name, count)) if self.step > 0 => {
                format!("lesson {name}: step {} of {count} sent", self.step)
            }
            Some((name, count)) => format!("lesson {name}: {count} steps, none sent"),
            None => "no --lesson: no steps to send".into(),
        };
        let keys = "n/p next/previous step · 1-9 step · q quit";
        Paragraph::new(vec![
            Line::from(format!("{lesson} · {}", self.note)),
            Line::styled(keys, theme::DIM),
        ])
        .render(foot, buf);
    }
}

/// The console's state now: every student's session.
fn refresh(shared: &Shared, console: &mut Console) {
    console.rows = shared
        .entries()
        .into_iter()
        .filter(|(_, e)| !e.teacher)
        .map(|(_, e)| {
            let s = e
                .seat
                .status
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .clone();
            Row3 {
                user: e.user,
                preset: s.preset,
                regime: s.regime,
            }
        })
        .collect();
}

/// Send step `number` of the lesson to every student; what happened.
pub fn push_step(shared: &Shared, number: usize) -> Result<usize, String> {
    let lesson = shared
        .lesson()
        .ok_or("no --lesson was given to the server")?;
    let step = lesson
        .load_step(number, gearscope::config::presets_dir().as_deref())
        .map_err(|e| e.to_string())?;
    let students: Vec<Seat> = shared
        .entries()
        .into_iter()
        .filter(|(_, e)| !e.teacher)
        .map(|(_, e)| e.seat)
        .collect();
    for seat in &students {
        seat.send(Msg::StepLoaded(Box::new(Ok(step.clone()))));
    }
    Ok(students.len())
}

/// The step a key asks for, from the last one sent.
fn step_for(key: KeyEvent, step: usize, count: usize) -> Option<usize> {
    let n = match key.code {
        KeyCode::Char('n') => step + 1,
        KeyCode::Char('p') => step.saturating_sub(1),
        KeyCode::Char(c @ '1'..='9') => c as usize - '0' as usize,
        _ => return None,
    };
    (1..=count).contains(&n).then_some(n)
}

/// Start a console drawing into `out`.
pub fn spawn(
    shared: Arc<Shared>,
    out: tokio::sync::mpsc::Sender<Vec<u8>>,
    cols: u32,
    rows: u32,
) -> std::io::Result<Seat> {
    let (tx, rx) = channel::<Msg>();
    let seat = Seat::new(tx.clone(), cols, rows);
    let (mine, ticker) = (seat.clone(), seat.clone());
    std::thread::Builder::new()
        .name("serve-lecturer".into())
        .spawn(move || {
            run(&shared, &mine, rx, out);
            mine.ended();
        })?;
    std::thread::Builder::new()
        .name("serve-lecturer-tick".into())
        .spawn(move || {
            while ticker.alive() {
                std::thread::sleep(REFRESH);
                ticker.send(Msg::Resize);
            }
        })?;
    Ok(seat)
}

fn run(shared: &Shared, seat: &Seat, rx: Receiver<Msg>, out: tokio::sync::mpsc::Sender<Vec<u8>>) {
    let Some(mut terminal) = explorer::open_terminal(out, seat) else {
        return;
    };
    let mut console = Console {
        lesson: shared.lesson().map(|l| (l.name.clone(), l.steps.len())),
        ..Console::default()
    };
    while let Ok(msg) = rx.recv() {
        match msg {
            Msg::Signal(_) => break,
            Msg::Key(k)
                if k.code == KeyCode::Char('q')
                    || (k.code == KeyCode::Char('c')
                        && k.modifiers.contains(KeyModifiers::CONTROL)) =>
            {
                break;
            }
            Msg::Key(k) => {
                seat.took_input();
                let count = console.lesson.as_ref().map_or(0, |l| l.1);
                if let Some(n) = step_for(k, console.step, count) {
                    console.note = match push_step(shared, n) {
                        Ok(sent) => {
                            console.step = n;
                            format!("step {n} sent to {sent} students")
                        }
                        Err(e) => e,
                    };
                }
            }
            Msg::Mouse { .. } => seat.took_input(),
            _ => {}
        }
        refresh(shared, &mut console);
        if terminal
            .draw(|f| f.render_widget(&console, f.area()))
            .is_err()
        {
            return;
        }
    }
    explorer::close_terminal(terminal);
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;

    #[test]
    fn keys_pick_steps_within_the_lesson() {
        let k = |c| KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE);
        assert_eq!(step_for(k('n'), 0, 5), Some(1));
        assert_eq!(step_for(k('n'), 5, 5), None);
        assert_eq!(step_for(k('p'), 1, 5), None);
        assert_eq!(step_for(k('p'), 3, 5), Some(2));
        assert_eq!(step_for(k('4'), 0, 5), Some(4));
        assert_eq!(step_for(k('7'), 0, 5), None);
        assert_eq!(step_for(k('x'), 0, 5), None);
    }

    #[test]
    fn the_console_lists_students_with_preset_and_regime() {
        let console = Console {
            rows: vec![Row3 {
                user: "alice".into(),
                preset: "default (step 2)".into(),
                regime: "period-1".into(),
            }],
            lesson: Some(("linear-to-chaos".into(), 6)),
            step: 2,
            note: "step 2 sent to 1 students".into(),
        };
        let mut t = Terminal::new(TestBackend::new(80, 10)).unwrap();
        t.draw(|f| f.render_widget(&console, f.area())).unwrap();
        let text: String = t
            .backend()
            .buffer()
            .content()
            .iter()
            .map(|c| c.symbol())
            .collect();
        for needle in [
            "1 students",
            "alice",
            "default (step 2)",
            "period-1",
            "step 2 of 6 sent",
        ] {
            assert!(text.contains(needle), "{needle}: {text}");
        }
    }
}
