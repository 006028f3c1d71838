//! Keys and mouse events parsed from an SSH channel's bytes: the input
//! adapter of a served explorer (the local terminal's is
//! `tui::runtime::input`). The escape sequences are parsed by `terminput`
//! (crossterm's own parser, published as a crate) and turned into the
//! crossterm events the explorer's model takes, so both terminals post the
//! same [`Msg`]s.
//!
//! Conventions: bytes come in the chunks the client sent. An ESC followed
//! by more bytes of the same chunk starts a sequence (a lone ESC at a
//! chunk's end is the Esc key, as crossterm reads a local terminal). An
//! incomplete sequence waits for the next chunk, at most [`MAX_PENDING`]
//! bytes; bytes that parse as nothing are dropped one at a time, so garbage
//! never stops the keys after it.

use crossterm::event::Event;

use crate::tui::app::Msg;
use crate::tui::runtime::input::message;

/// The longest incomplete sequence kept for the next chunk (a bracketed
/// paste or a garbage CSI longer than this is dropped).
pub const MAX_PENDING: usize = 256;

/// A parser of one channel's input.
#[derive(Debug, Default)]
pub struct InputParser {
    pending: Vec<u8>,
}

impl InputParser {
    /// The messages of `chunk` on a screen of `size` (width, height).
    pub fn feed(&mut self, chunk: &[u8], size: (u16, u16)) -> Vec<Msg> {
        self.pending.extend_from_slice(chunk);
        let mut out = Vec::new();
        let mut start = 0;
        while start < self.pending.len() {
            match parse_one(&self.pending[start..]) {
                Parsed::Event(ev, n) => {
                    start += n;
                    if let Some(ev) = ev
                        && let Some(msg) = message(ev, || size)
                    {
                        out.push(msg);
                    }
                }
                Parsed::Garbage => start += 1,
                Parsed::Incomplete => break,
            }
        }
        self.pending.drain(..start);
        if self.pending.len() > MAX_PENDING {
            self.pending.clear();
        }
        out
    }
}

/// The outcome of parsing the start of a buffer.
enum Parsed {
    /// An event (or one the explorer cannot take) of this many bytes.
    Event(Option<Event>, usize),
    /// The first byte starts nothing.
    Garbage,
    /// The buffer is the start of a sequence.
    Incomplete,
}

/// The shortest prefix of `buf` that is an event.
fn parse_one(buf: &[u8]) -> Parsed {
    // An ESC with more bytes behind it is the start of a sequence.
    let first = if buf[0] == 0x1b && buf.len() > 1 {
        2
    } else {
        1
    };
    for n in first..=buf.len() {
        match terminput::Event::parse_from(&buf[..n]) {
            Ok(Some(ev)) => {
                return Parsed::Event(terminput_crossterm::to_crossterm(ev).ok(), n);
            }
            Ok(None) => {}
            Err(_) => return Parsed::Garbage,
        }
    }
    Parsed::Incomplete
}

#[cfg(test)]
mod tests {
    use super::*;
    use crossterm::event::{KeyCode, KeyModifiers, MouseButton, MouseEventKind};

    fn keys(msgs: &[Msg]) -> Vec<KeyCode> {
        msgs.iter()
            .filter_map(|m| match m {
                Msg::Key(k) => Some(k.code),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn plain_keys_arrows_and_esc() {
        let mut p = InputParser::default();
        let got = p.feed(b"j\x1b[C\x1b[Dq\r\x1b", (80, 24));
        assert_eq!(
            keys(&got),
            [
                KeyCode::Char('j'),
                KeyCode::Right,
                KeyCode::Left,
                KeyCode::Char('q'),
                KeyCode::Enter,
                KeyCode::Esc
            ]
        );
    }

    #[test]
    fn a_sequence_split_over_two_chunks_is_one_key() {
        let mut p = InputParser::default();
        assert!(p.feed(b"\x1b[", (80, 24)).is_empty());
        assert_eq!(keys(&p.feed(b"A", (80, 24))), [KeyCode::Up]);
    }

    #[test]
    fn sgr_mouse_press_with_the_screen_size() {
        let mut p = InputParser::default();
        let got = p.feed(b"\x1b[<0;10;5M", (100, 30));
        match &got[..] {
            [
                Msg::Mouse {
                    event,
                    width: 100,
                    height: 30,
                },
            ] => {
                assert_eq!(event.kind, MouseEventKind::Down(MouseButton::Left));
                assert_eq!((event.column, event.row), (9, 4));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn garbage_is_dropped_and_the_keys_after_it_still_arrive() {
        let mut p = InputParser::default();
        let mut junk: Vec<u8> = (0..=255u8).cycle().take(4096).collect();
        junk.extend_from_slice(b"\x1b[C");
        // Whatever the junk parses to, the arrow after it arrives and
        // nothing is left pending without bound.
        let got = p.feed(&junk, (80, 24));
        assert_eq!(keys(&got).last(), Some(&KeyCode::Right));
        assert!(p.pending.len() <= MAX_PENDING);
        let mut q = InputParser::default();
        let mut open_csi = b"\x1b[".to_vec();
        open_csi.extend(std::iter::repeat_n(b'1', 10_000));
        q.feed(&open_csi, (80, 24));
        assert!(q.pending.len() <= MAX_PENDING, "{}", q.pending.len());
        assert_eq!(keys(&q.feed(b"k", (80, 24))), [KeyCode::Char('k')]);
    }

    #[test]
    fn ctrl_c_is_a_control_chord() {
        let mut p = InputParser::default();
        match &p.feed(b"\x03", (80, 24))[..] {
            [Msg::Key(k)] => {
                assert_eq!(k.code, KeyCode::Char('c'));
                assert!(k.modifiers.contains(KeyModifiers::CONTROL));
            }
            other => panic!("{other:?}"),
        }
    }
}
