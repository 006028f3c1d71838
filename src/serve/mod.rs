//! `gearscope serve`: an SSH server that serves only the explorer (a
//! classroom over SSH, docs/serve.md). Every connection with a pty gets its
//! own explorer — its own `App`, presets folder and workers, the local
//! explorer's code drawn into the channel — and nothing else: no shell, no
//! command, no file transfer, no forwarding.
//!
//! - [`auth`]: who may join and the per-address failure limit;
//!   [`hostkey`]: the host key kept in the config dir;
//!   [`session`]: one connection (russh's handler) and its refusals;
//!   [`explorer`]: one explorer on its thread, drawn into the channel;
//!   [`input`]: keys and mouse from the channel's bytes;
//!   [`teacher`]: the lecturer's seat.
//! - Limits: `--max-sessions` explorers at once (more are told so
//!   politely), connections still logging in beyond that refused before
//!   the handshake, `--idle-timeout` for a client that sends nothing, a
//!   login within [`LOGIN_GRACE`], keepalives every [`KEEPALIVE`] (a client
//!   gone without closing is dropped after three unanswered).
//! - Logs: one line per connect, disconnect and refusal on stderr
//!   (`gearscope serve: WHAT ADDRESS user="NAME" DETAIL`).

pub mod auth;
pub mod explorer;
pub mod folder;
pub mod hostkey;
pub mod input;
pub mod session;
pub mod teacher;

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::Context;
use gearscope::lesson::Lesson;
use gearscope::preset::Preset;
use tokio::io::AsyncWriteExt;
use tokio::net::TcpStream;

use crate::tui::app::App;
use crate::tui::pool::Pool;
use auth::{Access, Failures, Policy};
use explorer::Seat;
use folder::{Folders, SessionFolder};

/// How long a connection may take to log in.
pub const LOGIN_GRACE: Duration = Duration::from_secs(20);
/// Keepalive interval of an authenticated connection.
pub const KEEPALIVE: Duration = Duration::from_secs(5);
/// Connections still logging in allowed beyond `--max-sessions`.
pub const LOGIN_SLACK: usize = 16;
/// The most saved presets of the server's own offered to each session.
const MAX_OFFERED: usize = 200;
/// The largest offered preset file copied.
const MAX_OFFERED_BYTES: u64 = 1 << 20;

/// `gearscope serve`'s options.
#[derive(Debug, clap::Args)]
pub struct ServeArgs {
    /// Address and port to listen on (loopback unless told otherwise; port
    /// 0 picks a free one, printed at start).
    #[arg(long, default_value = "127.0.0.1:2222", value_name = "ADDR:PORT")]
    pub listen: SocketAddr,
    /// Accept only these public keys (an OpenSSH authorized_keys file).
    #[arg(
        long,
        value_name = "FILE",
        required_unless_present = "open",
        conflicts_with = "open"
    )]
    pub authorized_keys: Option<PathBuf>,
    /// Anyone who reaches the port may join (a classroom network).
    #[arg(long)]
    pub open: bool,
    /// With --open: the shared password, the file's first line.
    #[arg(long, value_name = "FILE", requires = "open")]
    pub password_file: Option<PathBuf>,
    /// The lecturers' public keys: they get the lecturer's seat.
    #[arg(long, value_name = "FILE")]
    pub teacher_keys: Option<PathBuf>,
    /// Every explorer walks this lesson (a file, a built-in or a saved lesson's name).
    #[arg(long, value_name = "FILE|NAME")]
    pub lesson: Option<String>,
    /// Without --lesson, every explorer opens this preset (file or name).
    #[arg(long, default_value = "default")]
    pub preset: String,
    /// Explorers at once (1 to 1000).
    #[arg(long, default_value_t = 40, value_name = "N")]
    pub max_sessions: usize,
    /// Close a session whose client sent nothing for this long (10s to 24h; e.g. 90s, 30m, 2h).
    #[arg(long, default_value = "30m", value_name = "DURATION")]
    pub idle_timeout: String,
    /// The host key file (default: <config dir>/serve/host_ed25519, made on first start).
    #[arg(long, value_name = "FILE")]
    pub host_key: Option<PathBuf>,
}

/// One line on stderr: a connect, disconnect or refusal.
pub fn log(what: &str, peer: SocketAddr, user: &str, detail: &str) {
    let detail = gearscope::numfmt::clean(detail).replace(['\n', '\r'], " ");
    let sep = if detail.is_empty() { "" } else { " " };
    eprintln!("gearscope serve: {what} {peer} user={user:?}{sep}{detail}");
}

/// A duration as `90s`, `30m` or `2h` (a bare number is seconds), within
/// 10 s and 24 h.
pub fn parse_duration(flag: &str, text: &str) -> Result<Duration, String> {
    let t = text.trim();
    let (num, unit) = match t.find(|c: char| !c.is_ascii_digit()) {
        Some(i) => t.split_at(i),
        None => (t, "s"),
    };
    let scale = match unit {
        "s" => 1,
        "m" => 60,
        "h" => 3600,
        _ => 0,
    };
    let secs = num
        .parse::<u64>()
        .ok()
        .filter(|_| scale > 0)
        .map(|n| n.saturating_mul(scale));
    match secs {
        Some(s) if (10..=86_400).contains(&s) => Ok(Duration::from_secs(s)),
        _ => Err(format!(
            "{flag} {text:?}: must be a duration from 10s to 24h, as 90s, 30m or 2h"
        )),
    }
}

/// Who holds the seats.
#[derive(Default)]
struct Seats {
    next: u64,
    /// Reserved seats, with their explorer once it runs.
    held: BTreeMap<u64, Option<Entry>>,
}

/// A running explorer, as the lecturer sees it.
#[derive(Clone)]
pub struct Entry {
    /// The SSH user name the client sent.
    pub user: String,
    /// A lecturer's seat.
    pub teacher: bool,
    /// The explorer.
    pub seat: Seat,
}

/// What every connection shares.
pub struct Shared {
    /// Who may join.
    pub policy: Policy,
    /// Failed attempts per address.
    pub failures: Failures,
    /// `--max-sessions`.
    pub max_sessions: usize,
    /// `--idle-timeout`.
    pub idle_timeout: Duration,
    /// Open connections (logging in or not).
    pub connections: AtomicUsize,
    /// The compute pool of every session's jobs (one thread per core).
    pub pool: Pool,
    seats: Mutex<Seats>,
    /// The live sessions' folders (removed when the server stops).
    pub folders: Folders,
    preset: Preset,
    lesson: Option<Lesson>,
    offered: Option<PathBuf>,
}

impl Shared {
    fn seats(&self) -> std::sync::MutexGuard<'_, Seats> {
        self.seats.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// A seat's number, unless all are taken.
    pub fn reserve_seat(&self) -> Option<u64> {
        let mut s = self.seats();
        if s.held.len() >= self.max_sessions {
            return None;
        }
        s.next += 1;
        let id = s.next;
        s.held.insert(id, None);
        Some(id)
    }

    /// The explorer of seat `id` runs.
    pub fn register(&self, id: u64, user: &str, teacher: bool, seat: Seat) {
        if let Some(slot) = self.seats().held.get_mut(&id) {
            *slot = Some(Entry {
                user: user.to_string(),
                teacher,
                seat,
            });
        }
    }

    /// Seat `id` is free again.
    pub fn release_seat(&self, id: u64) {
        self.seats().held.remove(&id);
    }

    /// The running explorers, by seat.
    pub fn entries(&self) -> Vec<(u64, Entry)> {
        let s = self.seats();
        s.held
            .iter()
            .filter_map(|(id, e)| e.clone().map(|e| (*id, e)))
            .collect()
    }

    /// The lesson every explorer walks, if any.
    pub fn lesson(&self) -> Option<&Lesson> {
        self.lesson.as_ref()
    }

    /// A new session's model.
    pub fn new_app(&self) -> App {
        match &self.lesson {
            Some(l) => App::with_lesson(l.clone()),
            None => App::new(self.preset.clone()),
        }
    }

    /// A session's own presets folder, holding copies of the server's
    /// saved presets (offered read-only: a session writes only its copies).
    pub fn session_folder(&self) -> std::io::Result<SessionFolder> {
        let dir = self.folders.make()?;
        let Some(from) = &self.offered else {
            return Ok(dir);
        };
        let Ok(rd) = std::fs::read_dir(from) else {
            return Ok(dir);
        };
        let files = rd.filter_map(|e| e.ok()).filter(|e| {
            let p = e.path();
            p.extension().is_some_and(|x| x == "toml")
                && e.metadata()
                    .is_ok_and(|m| m.is_file() && m.len() <= MAX_OFFERED_BYTES)
        });
        for e in files.take(MAX_OFFERED) {
            std::fs::copy(e.path(), dir.path().join(e.file_name()))?;
        }
        Ok(dir)
    }
}

/// Close `seat` once its client has sent nothing for `idle`.
pub async fn close_when_idle(seat: Seat, idle: Duration, peer: SocketAddr, user: String) {
    let tick = (idle / 4).min(Duration::from_secs(5));
    loop {
        tokio::time::sleep(tick).await;
        if !seat.alive() {
            return;
        }
        if seat.idle_for() >= idle {
            log(
                "closed",
                peer,
                &user,
                &format!("idle for {} s", idle.as_secs()),
            );
            seat.hang_up();
            return;
        }
    }
}

/// The shared state of `args` (every file read and checked before listening).
fn shared(args: &ServeArgs) -> anyhow::Result<Shared> {
    if !(1..=1000).contains(&args.max_sessions) {
        anyhow::bail!(
            "--max-sessions {}: must be from 1 to 1000",
            args.max_sessions
        );
    }
    let idle_timeout =
        parse_duration("--idle-timeout", &args.idle_timeout).map_err(anyhow::Error::msg)?;
    let access = match &args.authorized_keys {
        Some(path) => Access::Keys(auth::read_keys("--authorized-keys", path)?),
        None => Access::Open(
            args.password_file
                .as_deref()
                .map(auth::read_password)
                .transpose()?,
        ),
    };
    let teachers = match &args.teacher_keys {
        Some(path) => auth::read_keys("--teacher-keys", path)?,
        None => Vec::new(),
    };
    let lesson = args
        .lesson
        .as_deref()
        .map(|spec| Lesson::load(spec, gearscope::config::lessons_dir().as_deref()))
        .transpose()
        .context("--lesson")?;
    let preset =
        crate::cli::load_preset(&args.preset).map_err(|e| anyhow::anyhow!("--preset: {e}"))?;
    Ok(Shared {
        policy: Policy { access, teachers },
        failures: Failures::default(),
        max_sessions: args.max_sessions,
        idle_timeout,
        connections: AtomicUsize::new(0),
        pool: Pool::per_core().context("the compute pool")?,
        seats: Mutex::default(),
        folders: Folders::default(),
        preset,
        lesson,
        offered: gearscope::config::presets_dir(),
    })
}

/// The SSH server's configuration.
fn ssh_config(shared: &Shared, key: russh::keys::PrivateKey) -> russh::server::Config {
    russh::server::Config {
        methods: session::methods(shared),
        auth_rejection_time: Duration::from_secs(1),
        auth_rejection_time_initial: Some(Duration::ZERO),
        keys: vec![key],
        inactivity_timeout: None,
        keepalive_interval: Some(KEEPALIVE),
        keepalive_max: 3,
        max_auth_attempts: 6,
        nodelay: true,
        ..Default::default()
    }
}

/// Run the server until SIGTERM, SIGINT or SIGHUP (then remove the live
/// sessions' folders, say so, and return).
pub fn run(args: &ServeArgs) -> anyhow::Result<()> {
    let shared = Arc::new(shared(args)?);
    let key_path = match &args.host_key {
        Some(p) => p.clone(),
        None => hostkey::default_path().context(
            "no configuration directory on this system; set GEARSCOPE_CONFIG_DIR or --host-key",
        )?,
    };
    let key = hostkey::load_or_create(&key_path)?;
    let fingerprint = key.public_key().fingerprint(Default::default());
    let config = Arc::new(ssh_config(&shared, key));
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .thread_name("serve-io")
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(args.listen)
            .await
            .with_context(|| format!("--listen {}", args.listen))?;
        let addr = listener.local_addr()?;
        announce(&shared, addr, &key_path, &fingerprint.to_string());
        let stop = stop_signal();
        tokio::pin!(stop);
        loop {
            tokio::select! {
                accepted = listener.accept() => match accepted {
                    Ok((stream, peer)) => admit(&shared, &config, stream, peer),
                    // Out of file descriptors and the like: wait, keep serving.
                    Err(_) => tokio::time::sleep(Duration::from_millis(100)).await,
                },
                signal = &mut stop => {
                    let n = shared.folders.remove_all();
                    eprintln!(
                        "gearscope serve: stopping on {}: {n} sessions closed, their folders removed",
                        signal?
                    );
                    return Ok(());
                }
            }
        }
    })
}

/// The first of SIGTERM, SIGINT and SIGHUP: its name.
async fn stop_signal() -> std::io::Result<&'static str> {
    use tokio::signal::unix::{SignalKind, signal};
    let mut term = signal(SignalKind::terminate())?;
    let mut int = signal(SignalKind::interrupt())?;
    let mut hup = signal(SignalKind::hangup())?;
    Ok(tokio::select! {
        _ = term.recv() => "SIGTERM",
        _ = int.recv() => "SIGINT",
        _ = hup.recv() => "SIGHUP",
    })
}

/// The start-up lines: where it listens, the host key, and loudly if open.
fn announce(shared: &Shared, addr: SocketAddr, key: &std::path::Path, fingerprint: &str) {
    eprintln!(
        "gearscope serve: listening on {addr} (max {} sessions)",
        shared.max_sessions
    );
    eprintln!("gearscope serve: host key {} {fingerprint}", key.display());
    match &shared.policy.access {
        Access::Open(password) => {
            let how = if password.is_some() {
                "who knows the shared password"
            } else {
                "at all"
            };
            eprintln!(
                "gearscope serve: WARNING: OPEN SERVER: anyone who can reach {addr} may join, {how}."
            );
            eprintln!(
                "gearscope serve: WARNING: use --open only on a classroom network you trust (docs/serve.md)."
            );
        }
        Access::Keys(keys) => eprintln!("gearscope serve: {} authorized keys", keys.len()),
    }
}

/// Take a new connection, or refuse it politely before the handshake.
fn admit(
    shared: &Arc<Shared>,
    config: &Arc<russh::server::Config>,
    stream: TcpStream,
    peer: SocketAddr,
) {
    let refusal = if shared.failures.blocked(peer.ip()) {
        Some("too many failed logins from this address; wait a minute")
    } else if shared.connections.load(Ordering::Relaxed) >= shared.max_sessions + LOGIN_SLACK {
        Some("the server is full; please try again in a few minutes")
    } else {
        None
    };
    if let Some(why) = refusal {
        log("refused", peer, "", why);
        tokio::spawn(say_and_close(stream, format!("gearscope serve: {why}\r\n")));
        return;
    }
    shared.connections.fetch_add(1, Ordering::Relaxed);
    let conn = session::Conn::new(shared.clone(), peer);
    let authed = conn.authed_flag();
    let config = config.clone();
    tokio::spawn(async move {
        let running = match tokio::time::timeout(
            LOGIN_GRACE,
            russh::server::run_stream(config, stream, conn),
        )
        .await
        {
            Ok(Ok(running)) => running,
            Ok(Err(e)) => return log("dropped", peer, "", &format!("handshake: {e}")),
            Err(_) => return log("dropped", peer, "", "no handshake in time"),
        };
        let handle = running.handle();
        tokio::spawn(async move {
            tokio::time::sleep(LOGIN_GRACE).await;
            if !authed.load(Ordering::Relaxed) {
                let _ = handle
                    .disconnect(
                        russh::Disconnect::ByApplication,
                        "no login in time".into(),
                        String::new(),
                    )
                    .await;
            }
        });
        let _ = running.await;
    });
}

/// A line before the SSH version (RFC 4253 §4.2 allows it), then close.
async fn say_and_close(mut stream: TcpStream, line: String) {
    let _ = tokio::time::timeout(Duration::from_secs(2), stream.write_all(line.as_bytes())).await;
    let _ = stream.shutdown().await;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_in_seconds_minutes_hours_within_the_range() {
        assert_eq!(
            parse_duration("--idle-timeout", "90s"),
            Ok(Duration::from_secs(90))
        );
        assert_eq!(
            parse_duration("--idle-timeout", "30m"),
            Ok(Duration::from_secs(1800))
        );
        assert_eq!(
            parse_duration("--idle-timeout", "2h"),
            Ok(Duration::from_secs(7200))
        );
        assert_eq!(
            parse_duration("--idle-timeout", "45"),
            Ok(Duration::from_secs(45))
        );
        for bad in ["5s", "25h", "1d", "", "m", "-3m", "99999999999999999999h"] {
            let e = parse_duration("--idle-timeout", bad).unwrap_err();
            assert!(
                e.starts_with("--idle-timeout ") && e.contains("10s to 24h"),
                "{e}"
            );
        }
    }
}
