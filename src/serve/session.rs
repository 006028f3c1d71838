//! One SSH connection: its authentication, its one session channel with a
//! pty, and everything else refused with a clear message (russh's
//! [`Handler`]).
//!
//! - A shell request starts the explorer (a served session is never a
//!   shell); exec and subsystem requests (sftp included) are refused with a
//!   line on the client's stderr and exit status 1; port, agent and X11
//!   forwarding and environment variables are refused as the protocol says
//!   (a failure reply or an "administratively prohibited" open failure).
//! - The connection's explorer ends when the channel or the connection
//!   does (the handler is dropped with the connection: [`Drop`]).
//! - Every connect, disconnect and refusal is one line on stderr
//!   ([`super::log`]).

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use russh::keys::PublicKey;
use russh::server::{Auth, Handler, Msg as SshMsg, Session};
use russh::{Channel, ChannelId, ChannelOpenFailure, ChannelWriteHalf, MethodKind, MethodSet, Pty};

use super::explorer::{self, Seat, Start};
use super::input::InputParser;
use super::{Shared, log};

/// The extended-data stream of stderr (RFC 4254 §5.2).
const STDERR: u32 = 1;
/// The longest user name kept (a longer one is cut).
const MAX_USER: usize = 32;

/// One connection.
pub struct Conn {
    shared: Arc<Shared>,
    peer: SocketAddr,
    user: String,
    authed: Arc<AtomicBool>,
    teacher: bool,
    channel: Option<(ChannelId, ChannelWriteHalf<SshMsg>)>,
    pty: Option<(u32, u32)>,
    seat: Option<(u64, Seat)>,
    parser: InputParser,
}

impl Conn {
    /// A connection from `peer`.
    pub fn new(shared: Arc<Shared>, peer: SocketAddr) -> Self {
        Conn {
            shared,
            peer,
            user: String::new(),
            authed: Arc::default(),
            teacher: false,
            channel: None,
            pty: None,
            seat: None,
            parser: InputParser::default(),
        }
    }

    /// Set once the client has logged in.
    pub fn authed_flag(&self) -> Arc<AtomicBool> {
        self.authed.clone()
    }

    fn set_user(&mut self, user: &str) {
        let clean = gearscope::numfmt::clean(user);
        self.user = clean.chars().take(MAX_USER).collect();
    }

    fn log(&self, what: &str, detail: &str) {
        log(what, self.peer, &self.user, detail);
    }

    /// A failed attempt: counted for the address, logged.
    fn failed(&self, how: &str) -> Auth {
        self.shared.failures.record(self.peer.ip());
        self.log("refused", &format!("authentication ({how})"));
        Auth::Reject {
            proceed_with_methods: None,
            partial_success: false,
        }
    }

    fn accepted(&mut self, teacher: bool) -> Auth {
        self.authed.store(true, Ordering::Relaxed);
        self.teacher = teacher;
        Auth::Accept
    }

    /// Say `why` on the client's stderr and end the channel with status 1
    /// (the request is answered "success" first: a failure reply would make
    /// the client quit before it shows the message).
    fn refuse_channel(&self, channel: ChannelId, session: &mut Session, what: &str, why: &str) {
        self.log("refused", what);
        let text = format!("gearscope serve: {why}\r\n");
        let _ = session.channel_success(channel);
        let _ = session.extended_data(channel, STDERR, text.into_bytes());
        let _ = session.exit_status_request(channel, 1);
        let _ = session.eof(channel);
        let _ = session.close(channel);
    }

    /// Start the explorer on the session channel.
    fn start_explorer(&mut self, channel: ChannelId, session: &mut Session) {
        let Some((cols, rows)) = self.pty else {
            let why = "the explorer needs a terminal: connect with ssh -t";
            return self.refuse_channel(channel, session, "shell without a pty", why);
        };
        let Some((_, write)) = self.channel.take() else {
            return;
        };
        let Some(id) = self.shared.reserve_seat() else {
            let why = format!(
                "all {} seats are taken; please try again in a few minutes",
                self.shared.max_sessions
            );
            return self.refuse_channel(channel, session, "server full", &why);
        };
        let (out_tx, out_rx) = tokio::sync::mpsc::channel(explorer::OUT_FRAMES);
        let started = if self.teacher {
            super::teacher::spawn(self.shared.clone(), out_tx, cols, rows)
        } else {
            self.shared.session_folder().and_then(|presets| {
                let start = Start {
                    app: self.shared.new_app(),
                    presets,
                    cols,
                    rows,
                    pool: self.shared.pool.session(),
                };
                explorer::spawn(start, out_tx)
            })
        };
        match started {
            Ok(seat) => {
                tokio::spawn(write_frames(write, out_rx));
                self.shared
                    .register(id, &self.user, self.teacher, seat.clone());
                tokio::spawn(super::close_when_idle(
                    seat.clone(),
                    self.shared.idle_timeout,
                    self.peer,
                    self.user.clone(),
                ));
                self.seat = Some((id, seat));
                let _ = session.channel_success(channel);
                let what = if self.teacher { "lecturer" } else { "explorer" };
                self.log("session", &format!("{what} {cols}x{rows}"));
            }
            Err(e) => {
                self.shared.release_seat(id);
                let why = format!("cannot start the explorer: {e}");
                self.refuse_channel(channel, session, "no session", &why);
            }
        }
    }
}

/// Write the explorer's frames into the channel, within the client's SSH
/// window (a client that stops reading makes this wait, and the explorer
/// behind it); when the explorer has quit, end the channel.
async fn write_frames(
    write: ChannelWriteHalf<SshMsg>,
    mut frames: tokio::sync::mpsc::Receiver<Vec<u8>>,
) {
    while let Some(frame) = frames.recv().await {
        if write.data_bytes(frame).await.is_err() {
            return;
        }
    }
    let _ = write.exit_status(0).await;
    let _ = write.eof().await;
    let _ = write.close().await;
}

impl Drop for Conn {
    fn drop(&mut self) {
        if let Some((id, seat)) = self.seat.take() {
            seat.hang_up();
            self.shared.release_seat(id);
        }
        self.shared.connections.fetch_sub(1, Ordering::Relaxed);
        if self.authed.load(Ordering::Relaxed) {
            self.log("disconnect", "");
        }
    }
}

/// The authentication methods offered.
pub fn methods(shared: &Shared) -> MethodSet {
    let kinds: &[MethodKind] = if shared.policy.open_without_password() {
        &[MethodKind::None, MethodKind::PublicKey]
    } else if matches!(shared.policy.access, super::auth::Access::Open(Some(_))) {
        &[MethodKind::Password, MethodKind::PublicKey]
    } else {
        &[MethodKind::PublicKey]
    };
    MethodSet::from(kinds)
}

impl Handler for Conn {
    type Error = russh::Error;

    async fn auth_none(&mut self, user: &str) -> Result<Auth, Self::Error> {
        self.set_user(user);
        if self.shared.policy.open_without_password() {
            return Ok(self.accepted(false));
        }
        // The client's first probe for the methods: not a failure.
        Ok(Auth::Reject {
            proceed_with_methods: Some(methods(&self.shared)),
            partial_success: false,
        })
    }

    async fn auth_password(&mut self, user: &str, password: &str) -> Result<Auth, Self::Error> {
        self.set_user(user);
        if self.shared.policy.password_allowed(password) {
            return Ok(self.accepted(false));
        }
        Ok(self.failed("password"))
    }

    async fn auth_publickey_offered(
        &mut self,
        user: &str,
        key: &PublicKey,
    ) -> Result<Auth, Self::Error> {
        self.set_user(user);
        if self.shared.policy.key_allowed(key) {
            return Ok(Auth::Accept);
        }
        Ok(self.failed(&format!("key {}", key.algorithm())))
    }

    async fn auth_publickey(&mut self, user: &str, key: &PublicKey) -> Result<Auth, Self::Error> {
        self.set_user(user);
        if self.shared.policy.key_allowed(key) {
            let teacher = self.shared.policy.is_teacher(key);
            return Ok(self.accepted(teacher));
        }
        Ok(self.failed(&format!("key {}", key.algorithm())))
    }

    async fn auth_succeeded(&mut self, _: &mut Session) -> Result<(), Self::Error> {
        let role = if self.teacher { "lecturer" } else { "student" };
        self.log("connect", role);
        Ok(())
    }

    async fn channel_open_session(
        &mut self,
        channel: Channel<SshMsg>,
        reply: russh::server::ChannelOpenHandle,
        _: &mut Session,
    ) -> Result<(), Self::Error> {
        if self.channel.is_some() || self.seat.is_some() {
            self.log("refused", "a second session channel");
            let reason = "one explorer per connection".to_string();
            reply.reject(prohibited(reason)).await;
            return Ok(());
        }
        let id = channel.id();
        // The read half is dropped: input comes through `data` below.
        let (_, write) = channel.split();
        self.channel = Some((id, write));
        reply.accept().await;
        Ok(())
    }

    async fn channel_open_x11(
        &mut self,
        _: Channel<SshMsg>,
        _: &str,
        _: u32,
        reply: russh::server::ChannelOpenHandle,
        _: &mut Session,
    ) -> Result<(), Self::Error> {
        self.log("refused", "x11 channel");
        reply
            .reject(prohibited("gearscope serve forwards no X11".into()))
            .await;
        Ok(())
    }

    async fn channel_open_direct_tcpip(
        &mut self,
        _: Channel<SshMsg>,
        host: &str,
        port: u32,
        _: &str,
        _: u32,
        reply: russh::server::ChannelOpenHandle,
        _: &mut Session,
    ) -> Result<(), Self::Error> {
        let host = gearscope::numfmt::clean(host);
        self.log("refused", &format!("port forwarding to {host}:{port}"));
        reply
            .reject(prohibited("gearscope serve forwards no ports".into()))
            .await;
        Ok(())
    }

    async fn channel_open_direct_streamlocal(
        &mut self,
        _: Channel<SshMsg>,
        _: &str,
        reply: russh::server::ChannelOpenHandle,
        _: &mut Session,
    ) -> Result<(), Self::Error> {
        self.log("refused", "socket forwarding");
        reply
            .reject(prohibited("gearscope serve forwards no sockets".into()))
            .await;
        Ok(())
    }

    async fn tcpip_forward(
        &mut self,
        address: &str,
        port: &mut u32,
        _: &mut Session,
    ) -> Result<bool, Self::Error> {
        let address = gearscope::numfmt::clean(address);
        self.log(
            "refused",
            &format!("remote port forwarding {address}:{port}"),
        );
        Ok(false)
    }

    async fn streamlocal_forward(&mut self, _: &str, _: &mut Session) -> Result<bool, Self::Error> {
        self.log("refused", "remote socket forwarding");
        Ok(false)
    }

    async fn agent_request(&mut self, _: ChannelId, _: &mut Session) -> Result<bool, Self::Error> {
        self.log("refused", "agent forwarding");
        Ok(false)
    }

    async fn x11_request(
        &mut self,
        channel: ChannelId,
        _: bool,
        _: &str,
        _: &str,
        _: u32,
        session: &mut Session,
    ) -> Result<(), Self::Error> {
        self.log("refused", "x11 forwarding");
        session.channel_failure(channel)?;
        Ok(())
    }

    async fn env_request(
        &mut self,
        channel: ChannelId,
        name: &str,
        _: &str,
        session: &mut Session,
    ) -> Result<(), Self::Error> {
        let name: String = gearscope::numfmt::clean(name).chars().take(64).collect();
        self.log("refused", &format!("environment variable {name}"));
        session.channel_failure(channel)?;
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    async fn pty_request(
        &mut self,
        channel: ChannelId,
        _: &str,
        cols: u32,
        rows: u32,
        _: u32,
        _: u32,
        _: &[(Pty, u32)],
        session: &mut Session,
    ) -> Result<(), Self::Error> {
        self.pty = Some((cols, rows));
        session.channel_success(channel)?;
        Ok(())
    }

    async fn shell_request(
        &mut self,
        channel: ChannelId,
        session: &mut Session,
    ) -> Result<(), Self::Error> {
        if self.seat.is_some() {
            session.channel_failure(channel)?;
            return Ok(());
        }
        self.start_explorer(channel, session);
        Ok(())
    }

    async fn exec_request(
        &mut self,
        channel: ChannelId,
        command: &[u8],
        session: &mut Session,
    ) -> Result<(), Self::Error> {
        let command: String = gearscope::numfmt::clean(&String::from_utf8_lossy(command))
            .chars()
            .take(64)
            .collect();
        let why = "commands are not run here; this server only serves the explorer \
                   (connect with: ssh -t -p PORT HOST)";
        self.refuse_channel(channel, session, &format!("exec {command:?}"), why);
        Ok(())
    }

    async fn subsystem_request(
        &mut self,
        channel: ChannelId,
        name: &str,
        session: &mut Session,
    ) -> Result<(), Self::Error> {
        let name: String = gearscope::numfmt::clean(name).chars().take(64).collect();
        let why = format!("no subsystem ({name}) here; this server only serves the explorer");
        self.refuse_channel(channel, session, &format!("subsystem {name}"), &why);
        Ok(())
    }

    async fn data(
        &mut self,
        _: ChannelId,
        data: &[u8],
        _: &mut Session,
    ) -> Result<(), Self::Error> {
        if let Some((_, seat)) = &self.seat {
            seat.touch();
            let msgs = self.parser.feed(data, seat.size());
            seat.input(msgs);
        }
        Ok(())
    }

    async fn window_change_request(
        &mut self,
        _: ChannelId,
        cols: u32,
        rows: u32,
        _: u32,
        _: u32,
        _: &mut Session,
    ) -> Result<(), Self::Error> {
        self.pty = Some((cols, rows));
        if let Some((_, seat)) = &self.seat {
            seat.resize(cols, rows);
        }
        Ok(())
    }

    async fn channel_eof(&mut self, _: ChannelId, _: &mut Session) -> Result<(), Self::Error> {
        self.hang_up();
        Ok(())
    }

    async fn channel_close(&mut self, _: ChannelId, _: &mut Session) -> Result<(), Self::Error> {
        self.hang_up();
        Ok(())
    }
}

impl Conn {
    fn hang_up(&mut self) {
        if let Some((id, seat)) = self.seat.take() {
            seat.hang_up();
            self.shared.release_seat(id);
        }
    }
}

fn prohibited(reason: String) -> ChannelOpenFailure {
    ChannelOpenFailure::Other { code: 1, reason }
}
