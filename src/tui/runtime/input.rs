//! The input adapter of the local terminal: a thread that reads crossterm's
//! events and posts them to the inbox as [`Msg`]s (key presses and repeats,
//! resizes, mouse events other than bare motion, with the screen size they
//! happened on). Nothing else in the explorer reads the terminal; another
//! input source (bytes parsed from an SSH channel) posts the same messages.

use std::sync::mpsc::Sender;

use crossterm::event::{self, Event, KeyEventKind, MouseEventKind};

use crate::tui::app::Msg;

/// The message of one terminal event on a screen of `size` (width,
/// height); `None` for events the explorer ignores.
pub fn message(ev: Event, size: impl FnOnce() -> (u16, u16)) -> Option<Msg> {
    match ev {
        Event::Key(k) if k.kind != KeyEventKind::Release => Some(Msg::Key(k)),
        Event::Resize(..) => Some(Msg::Resize),
        Event::Mouse(m) if m.kind != MouseEventKind::Moved => {
            let (width, height) = size();
            Some(Msg::Mouse {
                event: m,
                width,
                height,
            })
        }
        _ => None,
    }
}

/// Read the local terminal's events into `tx` until it fails or the inbox
/// is gone.
pub fn spawn_local(tx: Sender<Msg>) {
    let _ = std::thread::Builder::new()
        .name("gearscope-input".into())
        .spawn(move || {
            while let Ok(ev) = event::read() {
                let size = || crossterm::terminal::size().unwrap_or((0, 0));
                if let Some(msg) = message(ev, size)
                    && tx.send(msg).is_err()
                {
                    break;
                }
            }
        });
}
