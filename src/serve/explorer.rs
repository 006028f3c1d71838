//! One served explorer: the local explorer's model, runtime and event loop
//! on a thread of their own, drawn into an SSH channel instead of a tty.
//!
//! - [`ChannelBackend`] is ratatui's crossterm backend writing into a
//!   [`ChannelWriter`], with the screen size the client last announced
//!   (clamped to [`MAX_COLS`] × [`MAX_ROWS`], at least 1 × 1) instead of the
//!   server's own terminal size.
//! - Each flushed frame is one message of a bounded queue ([`OUT_FRAMES`]
//!   frames) to the task that writes the channel within the client's SSH
//!   window: a client that stops reading stops its own explorer's redraws,
//!   and nothing grows without bound.
//! - Input: [`Seat::input`] posts parsed keys and mouse events, dropping
//!   them while [`MAX_QUEUED_INPUT`] are still unread (a 1 MB paste costs
//!   a bounded queue, and the explorer coalesces what it takes).

use std::io::{self, Write};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use ratatui::Terminal;
use ratatui::backend::{Backend, ClearType, CrosstermBackend, WindowSize};
use ratatui::buffer::Cell;
use ratatui::layout::{Position, Size};

use crate::tui::app::{App, Msg};
use crate::tui::pool::PoolHandle;
use crate::tui::runtime::Runtime;
use crate::tui::runtime::event_loop::{Inbox, LoopOptions, event_loop};

/// The widest screen drawn (wider windows are drawn in their left part).
pub const MAX_COLS: u16 = 400;
/// The tallest screen drawn.
pub const MAX_ROWS: u16 = 150;
/// Frames queued for a client before its explorer waits for it to read.
pub const OUT_FRAMES: usize = 4;
/// Keys and mouse events queued and not yet taken before more are dropped.
pub const MAX_QUEUED_INPUT: usize = 512;

/// Alternate screen, cursor hidden, the screen cleared, mouse reporting
/// (1000, 1002, 1006, as the local terminal: tui::runtime::terminal).
const SETUP: &[u8] = b"\x1b[?1049h\x1b[?25l\x1b[2J\x1b[?1000h\x1b[?1002h\x1b[?1006h";
/// Mouse reporting off, cursor shown, the alternate screen left.
const RESTORE: &[u8] = b"\x1b[?1006l\x1b[?1002l\x1b[?1000l\x1b[?25h\x1b[?1049l";

/// A screen size clamped to what is drawn, packed for an atomic.
pub fn pack(cols: u32, rows: u32) -> u32 {
    let c = cols.clamp(1, u32::from(MAX_COLS));
    let r = rows.clamp(1, u32::from(MAX_ROWS));
    (c << 16) | r
}

fn unpack(v: u32) -> Size {
    Size::new((v >> 16) as u16, (v & 0xffff) as u16)
}

/// Frames to the channel: each flush is one message of a bounded queue.
pub struct ChannelWriter {
    tx: tokio::sync::mpsc::Sender<Vec<u8>>,
    buf: Vec<u8>,
}

impl Write for ChannelWriter {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        self.buf.extend_from_slice(data);
        Ok(data.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        if self.buf.is_empty() {
            return Ok(());
        }
        let frame = std::mem::take(&mut self.buf);
        self.tx
            .blocking_send(frame)
            .map_err(|_| io::Error::new(io::ErrorKind::BrokenPipe, "the client is gone"))
    }
}

/// Crossterm's backend into a channel, sized by the client.
pub struct ChannelBackend {
    inner: CrosstermBackend<ChannelWriter>,
    size: Arc<AtomicU32>,
}

impl Backend for ChannelBackend {
    type Error = io::Error;

    fn draw<'a, I>(&mut self, content: I) -> io::Result<()>
    where
        I: Iterator<Item = (u16, u16, &'a Cell)>,
    {
        self.inner.draw(content)
    }
    fn hide_cursor(&mut self) -> io::Result<()> {
        self.inner.hide_cursor()
    }
    fn show_cursor(&mut self) -> io::Result<()> {
        self.inner.show_cursor()
    }
    fn get_cursor_position(&mut self) -> io::Result<Position> {
        Ok(Position::ORIGIN) // never asked of a full-screen viewport
    }
    fn set_cursor_position<P: Into<Position>>(&mut self, position: P) -> io::Result<()> {
        self.inner.set_cursor_position(position)
    }
    fn clear(&mut self) -> io::Result<()> {
        self.inner.clear()
    }
    fn clear_region(&mut self, clear_type: ClearType) -> io::Result<()> {
        self.inner.clear_region(clear_type)
    }
    fn size(&self) -> io::Result<Size> {
        Ok(unpack(self.size.load(Ordering::Relaxed)))
    }
    fn window_size(&mut self) -> io::Result<WindowSize> {
        Ok(WindowSize {
            columns_rows: self.size()?,
            pixels: Size::new(0, 0),
        })
    }
    fn flush(&mut self) -> io::Result<()> {
        Backend::flush(&mut self.inner)
    }
}

/// What a lecturer sees of one session: the preset and the regime.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Status {
    /// The preset's name (or the lesson step's).
    pub preset: String,
    /// The regime of the last result, as the regime panel names it.
    pub regime: String,
}

/// The preset (with the lesson step when walking one) and the regime of `app`.
pub fn status_of(app: &App) -> Status {
    let preset = match &app.lesson {
        Some(l) if l.number > 0 => format!("{} (step {})", app.origin, l.number),
        _ => app.origin.clone(),
    };
    let regime = match &app.sim.result {
        Some(r) if app.sim.running => format!("{} (updating)", r.regime.label()),
        Some(r) => r.regime.label(),
        None => "—".into(),
    };
    Status { preset, regime }
}

/// The server's side of one explorer.
#[derive(Clone)]
pub struct Seat {
    tx: Sender<Msg>,
    size: Arc<AtomicU32>,
    queued: Arc<AtomicUsize>,
    /// The explorer's preset and regime (updated by its thread).
    pub status: Arc<Mutex<Status>>,
    last_input: Arc<Mutex<Instant>>,
    alive: Arc<AtomicBool>,
}

impl Seat {
    /// The seat of an explorer (or console) whose inbox `tx` is, on a
    /// `cols` × `rows` window.
    pub fn new(tx: Sender<Msg>, cols: u32, rows: u32) -> Seat {
        Seat {
            tx,
            size: Arc::new(AtomicU32::new(pack(cols, rows))),
            queued: Arc::new(AtomicUsize::new(0)),
            status: Arc::default(),
            last_input: Arc::new(Mutex::new(Instant::now())),
            alive: Arc::new(AtomicBool::new(true)),
        }
    }

    /// One posted key or mouse event was taken.
    pub fn took_input(&self) {
        self.queued.fetch_sub(1, Ordering::Relaxed);
    }

    /// The seat's thread has returned.
    pub fn ended(&self) {
        self.alive.store(false, Ordering::Relaxed);
    }

    /// Post parsed input; dropped while too much is still unread.
    pub fn input(&self, msgs: Vec<Msg>) {
        for m in msgs {
            if self.queued.load(Ordering::Relaxed) >= MAX_QUEUED_INPUT {
                return;
            }
            self.queued.fetch_add(1, Ordering::Relaxed);
            if self.tx.send(m).is_err() {
                return;
            }
        }
    }

    /// The client sent something now.
    pub fn touch(&self) {
        *self.last_input.lock().unwrap_or_else(|e| e.into_inner()) = Instant::now();
    }

    /// How long the client has sent nothing.
    pub fn idle_for(&self) -> std::time::Duration {
        self.last_input
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .elapsed()
    }

    /// Whether the explorer's thread still runs.
    pub fn alive(&self) -> bool {
        self.alive.load(Ordering::Relaxed)
    }

    /// The client's window is now `cols` × `rows`.
    pub fn resize(&self, cols: u32, rows: u32) {
        self.size.store(pack(cols, rows), Ordering::Relaxed);
        let _ = self.tx.send(Msg::Resize);
    }

    /// The screen size drawn (width, height).
    pub fn size(&self) -> (u16, u16) {
        let s = unpack(self.size.load(Ordering::Relaxed));
        (s.width, s.height)
    }

    /// Any other message (a lesson step pushed by the lecturer).
    pub fn send(&self, msg: Msg) {
        let _ = self.tx.send(msg);
    }

    /// End the explorer (the connection is gone): its thread returns, its
    /// workers stop, its folder is removed.
    pub fn hang_up(&self) {
        let _ = self.tx.send(Msg::Signal(libc::SIGHUP));
    }
}

/// The inbox of a served explorer: counts the input it takes.
struct SeatInbox {
    rx: Receiver<Msg>,
    queued: Arc<AtomicUsize>,
}

impl SeatInbox {
    fn took(&self, m: Option<Msg>) -> Option<Msg> {
        if matches!(m, Some(Msg::Key(_) | Msg::Mouse { .. })) {
            self.queued.fetch_sub(1, Ordering::Relaxed);
        }
        m
    }
}

impl Inbox for SeatInbox {
    fn next(&mut self) -> Option<Msg> {
        let m = self.rx.recv().ok();
        self.took(m)
    }
    fn try_next(&mut self) -> Option<Msg> {
        let m = self.rx.try_recv().ok();
        self.took(m)
    }
}

/// What a new explorer opens on.
pub struct Start {
    /// The model (a preset, or a lesson's first step).
    pub app: App,
    /// The session's own presets folder (removed when it ends).
    pub presets: super::SessionFolder,
    /// The client's window.
    pub cols: u32,
    /// The client's window.
    pub rows: u32,
    /// Its door to the server's shared compute pool.
    pub pool: PoolHandle,
}

/// Start an explorer drawing into `out`.
pub fn spawn(start: Start, out: tokio::sync::mpsc::Sender<Vec<u8>>) -> io::Result<Seat> {
    let (tx, rx) = channel::<Msg>();
    let seat = Seat::new(tx.clone(), start.cols, start.rows);
    let inbox = SeatInbox {
        rx,
        queued: seat.queued.clone(),
    };
    let mine = seat.clone();
    std::thread::Builder::new()
        .name("serve-session".into())
        .spawn(move || {
            run(start, tx, inbox, out, &mine);
            mine.ended();
        })?;
    Ok(seat)
}

/// A terminal drawing into `out` at `seat`'s size, the client's screen set
/// up (alternate screen, mouse); `None` when the client is gone.
pub fn open_terminal(
    out: tokio::sync::mpsc::Sender<Vec<u8>>,
    seat: &Seat,
) -> Option<Terminal<ChannelBackend>> {
    let mut writer = ChannelWriter {
        tx: out,
        buf: SETUP.to_vec(),
    };
    writer.flush().ok()?;
    let backend = ChannelBackend {
        inner: CrosstermBackend::new(writer),
        size: seat.size.clone(),
    };
    Terminal::new(backend).ok()
}

/// Give the client its screen back (the channel then ends).
pub fn close_terminal(mut terminal: Terminal<ChannelBackend>) {
    let w = &mut terminal.backend_mut().inner;
    let _ = w.write_all(RESTORE);
    let _ = Write::flush(w);
}

/// The explorer's thread: set up the client's screen, run the event loop,
/// restore the screen.
fn run(
    start: Start,
    tx: Sender<Msg>,
    mut inbox: SeatInbox,
    out: tokio::sync::mpsc::Sender<Vec<u8>>,
    seat: &Seat,
) {
    let Some(mut terminal) = open_terminal(out, seat) else {
        return;
    };
    let dir: PathBuf = start.presets.path().to_path_buf();
    let mut runtime = Runtime::pooled(tx, Some(dir.clone()), start.pool).with_export_dir(dir);
    let status = seat.status.clone();
    let options = LoopOptions {
        observe: Some(Box::new(move |app: &App| {
            let now = status_of(app);
            let mut s = status.lock().unwrap_or_else(|e| e.into_inner());
            if *s != now {
                *s = now;
            }
        })),
        ..LoopOptions::default()
    };
    let result = event_loop(&mut terminal, start.app, &mut inbox, options, |e| {
        runtime.perform(e)
    });
    drop(runtime);
    if result.is_ok() {
        close_terminal(terminal);
    }
    drop(start.presets);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_sizes_are_clamped_to_what_is_drawn() {
        assert_eq!(unpack(pack(80, 24)), Size::new(80, 24));
        assert_eq!(unpack(pack(0, 0)), Size::new(1, 1));
        assert_eq!(unpack(pack(10_000, 10_000)), Size::new(MAX_COLS, MAX_ROWS));
        assert_eq!(unpack(pack(u32::MAX, 1)), Size::new(MAX_COLS, 1));
    }
}
