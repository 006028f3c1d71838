//! `gearscope serve` end to end, with the real OpenSSH client (`ssh`,
//! `sftp`, `ssh-keygen`, `ssh-keyscan`) and tmux as the student's terminal:
//! an authorized key draws the explorer at 80×24, a slider moves, the
//! screen follows a resize, a disconnect frees the session within 2 s; a
//! wrong key, a command, a port forward and sftp are refused; the host key
//! survives a restart; a slider's result is drawn while another session
//! computes a 100 × 100 map on the shared pool. And hostile clients: garbage before and after the
//! handshake, a 1 MB paste, 200 connection attempts per second for 5 s, a
//! client that never reads, window changes to 1×1 and 10000×10000.
//!
//! Everything runs on loopback (127.0.0.1, a free port per server), bounded
//! in count and time. The tests need the OpenSSH client and tmux, so they
//! are `#[ignore]`d: `cargo test --release --features serve -- --include-ignored`
//! (as `.ci/run` does, after installing them) runs them, and without the
//! programs they then fail.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

mod common;

/// A running `gearscope serve` with its stderr lines collected.
struct Server {
    child: Child,
    port: u16,
    log: Arc<Mutex<Vec<String>>>,
}

/// The test's files: keys, authorized keys, config dir, known hosts.
struct Lab {
    dir: tempfile::TempDir,
}

impl Lab {
    fn new() -> Lab {
        common::require_program(
            "ssh",
            &["-V"],
            "install it (apt-get install openssh-client)",
        );
        let lab = Lab {
            dir: tempfile::tempdir().unwrap(),
        };
        for name in ["alice", "mallory", "teacher"] {
            let out = Command::new("ssh-keygen")
                .args(["-q", "-t", "ed25519", "-N", "", "-C", name, "-f"])
                .arg(lab.path(name))
                .output()
                .expect("run ssh-keygen");
            assert!(out.status.success(), "{out:?}");
        }
        std::fs::copy(lab.path("alice.pub"), lab.path("authorized_keys")).unwrap();
        std::fs::copy(lab.path("teacher.pub"), lab.path("teacher_keys")).unwrap();
        std::fs::create_dir_all(lab.path("config")).unwrap();
        std::fs::create_dir_all(lab.path("tmp")).unwrap();
        lab
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// `gearscope serve` on a free loopback port with the authorized keys,
    /// plus `extra` options.
    fn serve(&self, extra: &[&str]) -> Server {
        let mut cmd = common::command();
        cmd.arg("serve")
            .args(["--listen", "127.0.0.1:0", "--authorized-keys"])
            .arg(self.path("authorized_keys"))
            .arg("--teacher-keys")
            .arg(self.path("teacher_keys"))
            .args(extra)
            .env("GEARSCOPE_CONFIG_DIR", self.path("config"))
            // session folders inside the lab (a killed server leaves them there)
            .env("TMPDIR", self.path("tmp"))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        Server::start(cmd)
    }

    /// The ssh options of every client: this lab's known hosts, no agent,
    /// no config file, the key `key`.
    fn ssh_opts(&self, key: &str) -> Vec<String> {
        let known = self.path("known_hosts");
        vec![
            "-F".into(),
            "/dev/null".into(),
            "-o".into(),
            "StrictHostKeyChecking=accept-new".into(),
            "-o".into(),
            format!("UserKnownHostsFile={}", known.display()),
            "-o".into(),
            "IdentitiesOnly=yes".into(),
            "-o".into(),
            "IdentityAgent=none".into(),
            "-o".into(),
            "BatchMode=yes".into(),
            "-o".into(),
            "ConnectTimeout=10".into(),
            "-i".into(),
            self.path(key).display().to_string(),
        ]
    }

    /// `ssh -p PORT USER@127.0.0.1 ARGS` with `key`.
    fn ssh(&self, server: &Server, key: &str, user: &str, args: &[&str]) -> Command {
        let mut c = Command::new("ssh");
        c.args(self.ssh_opts(key))
            .args(["-p", &server.port.to_string()])
            .args(args)
            .arg(format!("{user}@127.0.0.1"));
        c
    }

    /// An authorized `ssh … true` logs in (the host key as known) and is
    /// told that commands are not run.
    fn refuses_a_command(&self, server: &Server) {
        let out = self
            .ssh(server, "alice", "alice", &[])
            .arg("true")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("commands are not run"), "{out:?}");
        assert_eq!(out.status.code(), Some(1), "{out:?}");
    }

    /// The command line of an interactive student (for tmux).
    fn ssh_line(&self, server: &Server, key: &str, user: &str) -> String {
        let opts: Vec<String> = self
            .ssh_opts(key)
            .iter()
            .map(|o| format!("'{o}'"))
            .collect();
        format!(
            "ssh -tt {} -p {} {user}@127.0.0.1",
            opts.join(" "),
            server.port
        )
    }
}

impl Server {
    fn start(mut cmd: Command) -> Server {
        let mut child = cmd.spawn().expect("start gearscope serve");
        let stderr = child.stderr.take().unwrap();
        let log = Arc::new(Mutex::new(Vec::new()));
        let (tx, rx) = std::sync::mpsc::channel();
        let sink = log.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(rest) = line.split("listening on 127.0.0.1:").nth(1) {
                    let port: u16 = rest.split_whitespace().next().unwrap().parse().unwrap();
                    let _ = tx.send(port);
                }
                sink.lock().unwrap().push(line);
            }
        });
        let port = rx
            .recv_timeout(Duration::from_secs(30))
            .unwrap_or_else(|_| panic!("the server did not start: {:?}", log.lock().unwrap()));
        Server { child, port, log }
    }

    fn log(&self) -> Vec<String> {
        self.log.lock().unwrap().clone()
    }

    /// Wait until a log line contains every needle; the line.
    fn wait_log(&self, secs: f64, needles: &[&str]) -> String {
        let deadline = Instant::now() + Duration::from_secs_f64(secs);
        loop {
            if let Some(l) = self
                .log()
                .into_iter()
                .find(|l| needles.iter().all(|n| l.contains(n)))
            {
                return l;
            }
            assert!(
                Instant::now() < deadline,
                "no log line with {needles:?} in {secs} s: {:#?}",
                self.log()
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// A field of /proc/PID/status (a number: Threads, VmRSS in kB).
    fn status(&self, field: &str) -> u64 {
        let text = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).unwrap();
        let line = text.lines().find(|l| l.starts_with(field)).unwrap();
        line.split_whitespace().nth(1).unwrap().parse().unwrap()
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The student's terminal: a tmux session (on its own server) running one
/// command.
type Term = common::tmux::Tmux;

impl Term {
    /// A `w`×`h` terminal named after `name` running `command`.
    fn start(name: &str, w: usize, h: usize, command: &str) -> Term {
        common::require_program("tmux", &["-V"], "install it (apt-get install tmux)");
        let name = format!("gs-serve-{name}-{}", std::process::id());
        Term::open(
            name,
            w,
            h,
            &format!("TERM=xterm-256color {command}; sleep 30"),
        )
    }

    /// Wait for the explorer's first screen (the parameters panel).
    fn wait_explorer(&self) -> String {
        self.wait("the explorer", 30, |s| {
            s.contains("parameters") && s.contains("backlash")
        })
    }
}

/// The line of the screen that holds `needle`.
fn line_with<'a>(screen: &'a str, needle: &str) -> &'a str {
    screen.lines().find(|l| l.contains(needle)).unwrap_or("")
}

/// Wait until the server's thread count is back to `base` (its session's
/// explorer, workers and input are gone); the seconds it took.
fn wait_threads(server: &Server, base: u64, secs: f64) -> f64 {
    let t0 = Instant::now();
    loop {
        let now = server.status("Threads:");
        if now <= base {
            return t0.elapsed().as_secs_f64();
        }
        assert!(
            t0.elapsed().as_secs_f64() < secs,
            "threads {now} > {base} after {secs} s: the session was not freed"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
#[ignore = "needs ssh and tmux (apt-get install openssh-client tmux); .ci/run runs it"]
fn an_authorized_key_gets_the_explorer_slider_resize_and_a_freed_session() {
    let lab = Lab::new();
    let server = lab.serve(&[]);
    let base = server.status("Threads:");
    let term = Term::start("main", 80, 24, &lab.ssh_line(&server, "alice", "alice"));
    let first = term.wait_explorer();
    assert!(
        first.lines().any(|l| l.chars().count() == 80),
        "80 wide:\n{first}"
    );
    server.wait_log(5.0, &["session", "user=\"alice\"", "explorer 80x24"]);
    // A slider moves: → raises the focused parameter (backlash) one step.
    let before = line_with(&first, "backlash").to_string();
    term.keys(&["Right"]);
    let moved = term.wait("the slider to move", 10, |s| {
        let l = line_with(s, "backlash");
        !l.is_empty() && l != before
    });
    assert!(line_with(&moved, "backlash").contains("0.51 mm"), "{moved}");
    // Resize: the screen is drawn at the new size, and "too small" below the minimum.
    term.resize(100, 30);
    term.wait("a 100-column screen", 10, |s| {
        s.lines()
            .any(|l| l.chars().count() == 100 && l.contains("parameters"))
    });
    term.resize(30, 8);
    term.wait("the too-small message", 10, |s| s.contains("too small"));
    term.resize(80, 24);
    term.wait_explorer();
    // Disconnect: the client dies; its explorer and workers are gone within 2 s.
    let busy = server.status("Threads:");
    assert!(busy > base, "a session runs threads ({busy} > {base})");
    drop(term);
    let took = wait_threads(&server, base, 2.0);
    server.wait_log(2.0, &["disconnect", "user=\"alice\""]);
    eprintln!("session freed {took:.3} s after the client was killed");
}

#[test]
#[ignore = "needs ssh (apt-get install openssh-client); .ci/run runs it"]
fn a_wrong_key_a_command_a_forward_and_sftp_are_refused() {
    let lab = Lab::new();
    let server = lab.serve(&[]);
    // A key that is not listed.
    let out = lab
        .ssh(&server, "mallory", "mallory", &["-T"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(255), "{out:?}");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("Permission denied"),
        "{out:?}"
    );
    server.wait_log(5.0, &["refused", "user=\"mallory\"", "authentication"]);
    // A command.
    let out = lab
        .ssh(&server, "alice", "alice", &[])
        .arg("ls")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    assert!(err.contains("commands are not run here"), "{err}");
    assert!(out.stdout.is_empty(), "no listing: {out:?}");
    server.wait_log(5.0, &["refused", "exec \"ls\""]);
    // A local port forward: the tunnel's connection is refused by the server.
    let local = free_port();
    let mut fwd = lab
        .ssh(
            &server,
            "alice",
            "alice",
            &["-N", "-L", &format!("{local}:127.0.0.1:{}", server.port)],
        )
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stream = connect_retry(local, Duration::from_secs(10));
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let mut buf = [0u8; 64];
    let n = stream.read(&mut buf).unwrap_or(0);
    assert_eq!(n, 0, "the forward carried bytes: {:?}", &buf[..n]);
    server.wait_log(5.0, &["refused", "port forwarding to 127.0.0.1"]);
    let _ = fwd.kill();
    let mut fwd_err = String::new();
    fwd.stderr
        .take()
        .unwrap()
        .read_to_string(&mut fwd_err)
        .unwrap();
    let _ = fwd.wait();
    assert!(fwd_err.contains("administratively prohibited"), "{fwd_err}");
    // sftp.
    let mut sftp = Command::new("sftp");
    sftp.args(lab.ssh_opts("alice"))
        .args(["-P", &server.port.to_string(), "-b", "-", "alice@127.0.0.1"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = sftp.spawn().unwrap();
    child.stdin.take().unwrap().write_all(b"ls /\n").unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(!out.status.success(), "{out:?}");
    assert!(out.stdout.is_empty(), "{out:?}");
    server.wait_log(5.0, &["refused", "subsystem sftp"]);
}

#[test]
#[ignore = "needs ssh (apt-get install openssh-client); .ci/run runs it"]
fn the_host_key_is_kept_with_mode_0600_across_restarts() {
    use std::os::unix::fs::PermissionsExt;
    let lab = Lab::new();
    let scan = |server: &Server| {
        let out = Command::new("ssh-keyscan")
            .args(["-t", "ed25519", "-p", &server.port.to_string(), "127.0.0.1"])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        let key = text
            .lines()
            .find(|l| l.contains("ssh-ed25519"))
            .map(|l| l.split_whitespace().skip(1).collect::<Vec<_>>().join(" "));
        key.unwrap_or_else(|| panic!("no key from ssh-keyscan: {out:?}"))
    };
    let first = {
        let server = lab.serve(&[]);
        scan(&server)
    };
    let path = lab.path("config").join("serve").join("host_ed25519");
    let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600, "{}", path.display());
    let server = lab.serve(&[]);
    assert_eq!(scan(&server), first);
    // A client that trusted the first key logs in to the second server.
    lab.refuses_a_command(&server);
}

#[test]
#[ignore = "needs ssh and tmux (apt-get install openssh-client tmux); .ci/run runs it"]
fn the_lecturer_lists_the_sessions_and_sends_a_lesson_step_to_everyone() {
    let lab = Lab::new();
    let server = lab.serve(&["--lesson", "linear-to-chaos"]);
    let student = Term::start("student", 100, 30, &lab.ssh_line(&server, "alice", "alice"));
    student.wait("the lesson's first step", 30, |s| s.contains("step 1 of"));
    let teacher = Term::start(
        "teacher",
        100,
        30,
        &lab.ssh_line(&server, "teacher", "lecturer"),
    );
    let list = teacher.wait("the student in the list", 20, |s| {
        s.contains("1 students") && line_with(s, "alice").contains("step 1")
    });
    let row = line_with(&list, "alice");
    assert!(
        row.contains("linear") || row.contains("period") || row.contains("—"),
        "{list}"
    );
    server.wait_log(5.0, &["session", "user=\"lecturer\"", "lecturer 100x30"]);
    // Step 3 to everyone: the student's explorer moves to it...
    teacher.keys(&["3"]);
    teacher.wait("the note that it was sent", 10, |s| {
        s.contains("step 3 sent to 1 students")
    });
    student.wait("step 3 on the student's screen", 20, |s| {
        s.contains("step 3 of")
    });
    teacher.wait("the list to follow", 10, |s| {
        line_with(s, "alice").contains("step 3")
    });
    // ...and the student may leave it again.
    student.keys(&["n"]);
    // The status line's "step 4 of 12" may already be replaced by the step's
    // own job ("continuation done"); the lesson panel's title keeps "(4/12)".
    student.wait("the student's own step 4", 20, |s| {
        s.contains("step 4 of") || s.contains("(4/12)")
    });
}

/// The map's progress on `screen` ("mapping  12%"), if it is running.
fn mapping(screen: &str) -> Option<f64> {
    let rest = screen.split("mapping").nth(1)?;
    rest.trim_start().split('%').next()?.trim().parse().ok()
}

#[test]
#[ignore = "needs ssh and tmux (apt-get install openssh-client tmux); .ci/run runs it"]
fn a_slider_redraws_its_result_while_another_session_maps_100_by_100() {
    let lab = Lab::new();
    let server = lab.serve(&[]);
    // One student opens a map and types its window at 100 × 100 cells.
    let mapper = Term::start("mapper", 100, 30, &lab.ssh_line(&server, "alice", "mapper"));
    mapper.wait_explorer();
    mapper.keys(&["M"]);
    mapper.wait("the map", 20, |s| s.contains("mapping"));
    mapper.keys(&["R"]);
    mapper.wait("the window dialog", 10, |s| s.contains("32 20"));
    mapper.keys(&["BSpace", "BSpace", "BSpace", "BSpace", "BSpace"]);
    mapper.type_text("100 100");
    mapper.keys(&["Enter"]);
    mapper.keys(&["R"]);
    mapper.wait("the dialog showing 100 × 100", 10, |s| {
        s.contains(" 100 100")
    });
    mapper.keys(&["Escape"]);
    // Its first row done: the map's rows hold the pool's threads.
    mapper.wait("the 100 × 100 map's first row", 120, |s| {
        mapping(s).is_some_and(|p| p >= 1.0) && !s.contains(" 100 100")
    });
    // Another moves a slider three times: each time the new result is drawn
    // (the status line back to "done in"), while the map still runs.
    let student = Term::start(
        "student",
        100,
        30,
        &lab.ssh_line(&server, "alice", "student"),
    );
    student.wait("the first result", 60, |s| s.contains("done in"));
    for step in 1..=3 {
        let before = line_with(&student.screen(), "backlash").to_string();
        student.keys(&["Right"]);
        let after = student.wait("the slider's new result", 60, |s| {
            let l = line_with(s, "backlash");
            !l.is_empty() && l != before && s.contains("done in") && !s.contains("computing")
        });
        let want = format!("0.5{step} mm");
        assert!(line_with(&after, "backlash").contains(&want), "{after}");
    }
    let map = mapper.screen();
    let progress = mapping(&map).unwrap_or_else(|| panic!("the map stopped:\n{map}"));
    assert!(progress < 100.0, "{map}");
    eprintln!("three slider results while the 100 × 100 map was at {progress}%");
}

/// A loopback port nobody listens on now.
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn connect_retry(port: u16, within: Duration) -> TcpStream {
    let deadline = Instant::now() + within;
    loop {
        match TcpStream::connect(("127.0.0.1", port)) {
            Ok(s) => return s,
            Err(e) if Instant::now() > deadline => panic!("connect {port}: {e}"),
            Err(_) => std::thread::sleep(Duration::from_millis(50)),
        }
    }
}

// ---- hostile clients (russh's client where OpenSSH cannot misbehave enough) ----

struct Quiet;

impl russh::client::Handler for Quiet {
    type Error = russh::Error;
    async fn check_server_key(
        &mut self,
        _: &russh::keys::PublicKeyOrCertificate,
    ) -> Result<bool, Self::Error> {
        Ok(true) // loopback, the server this test started
    }
}

/// A scripted client's session: an explorer on a `cols` × `rows` pty.
struct Scripted {
    _handle: russh::client::Handle<Quiet>,
    ch: russh::Channel<russh::client::Msg>,
}

/// The lab's key `name` as russh reads it.
fn lab_key(lab: &Lab, name: &str) -> Arc<russh::keys::PrivateKey> {
    Arc::new(russh::keys::load_secret_key(lab.path(name), None).unwrap())
}

async fn open_scripted(lab: &Lab, server: &Server, user: &str, cols: u32, rows: u32) -> Scripted {
    use russh::keys::PrivateKeyWithHashAlg;
    let config = Arc::new(russh::client::Config::default());
    let mut handle = russh::client::connect(config, ("127.0.0.1", server.port), Quiet)
        .await
        .unwrap();
    let key = PrivateKeyWithHashAlg::new(lab_key(lab, "alice"), None);
    let auth = handle.authenticate_publickey(user, key).await.unwrap();
    assert!(auth.success());
    let ch = handle.channel_open_session().await.unwrap();
    ch.request_pty(false, "xterm", cols, rows, 0, 0, &[])
        .await
        .unwrap();
    ch.request_shell(false).await.unwrap();
    Scripted {
        _handle: handle,
        ch,
    }
}

impl Scripted {
    /// The bytes received within `secs`, or until `done` holds of them.
    async fn read_until(&mut self, secs: f64, done: impl Fn(&[u8]) -> bool) -> Vec<u8> {
        let deadline = tokio::time::Instant::now() + Duration::from_secs_f64(secs);
        let mut got = Vec::new();
        while !done(&got) {
            match tokio::time::timeout_at(deadline, self.ch.wait()).await {
                Ok(Some(
                    russh::ChannelMsg::Data { data } | russh::ChannelMsg::ExtendedData { data, .. },
                )) => got.extend_from_slice(&data),
                Ok(Some(russh::ChannelMsg::Eof | russh::ChannelMsg::Close) | None) | Err(_) => {
                    break;
                }
                Ok(Some(_)) => {}
            }
        }
        got
    }

    /// Press `key` and wait for the redraw (any bytes); the time it took.
    async fn answered(&mut self, key: &[u8], secs: f64) -> Duration {
        self.drain().await;
        let t0 = Instant::now();
        self.ch.data(key).await.unwrap();
        let got = self.read_until(secs, |b| !b.is_empty()).await;
        assert!(!got.is_empty(), "no redraw within {secs} s of {key:?}");
        t0.elapsed()
    }

    /// Whatever is queued now.
    async fn drain(&mut self) {
        let _ = self.read_until(0.05, |_| false).await;
    }
}

fn contains(hay: &[u8], needle: &str) -> bool {
    hay.windows(needle.len()).any(|w| w == needle.as_bytes())
}

fn rt() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap()
}

/// Random-looking bytes (xorshift; no dependency).
fn junk(n: usize, mut s: u64) -> Vec<u8> {
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s as u8
        })
        .collect()
}

/// Raw bytes at the port: the server closes the connection (read gives
/// EOF or an error within 10 s) and nothing more comes than its version line.
fn garbage_is_dropped(port: u16, prefix: &[u8]) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let mut bytes = prefix.to_vec();
    bytes.extend(junk(64 * 1024, 0x9e3779b97f4a7c15));
    let _ = s.write_all(&bytes);
    let mut got = Vec::new();
    let t0 = Instant::now();
    let mut buf = [0u8; 4096];
    loop {
        match s.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => got.extend_from_slice(&buf[..n]),
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "still open after 10 s"
        );
    }
    assert!(
        got.len() < 4096,
        "the server answered garbage with {} bytes",
        got.len()
    );
}

#[test]
#[ignore = "needs ssh (apt-get install openssh-client); .ci/run runs it"]
fn garbage_before_and_after_the_handshake_and_in_the_channel() {
    let lab = Lab::new();
    let server = lab.serve(&[]);
    garbage_is_dropped(server.port, b"");
    garbage_is_dropped(server.port, b"SSH-2.0-OpenSSH_9.2\r\n");
    rt().block_on(async {
        let mut s = open_scripted(&lab, &server, "alice", 80, 24).await;
        let first = s.read_until(20.0, |b| contains(b, "backlash")).await;
        assert!(contains(&first, "backlash"), "no explorer");
        // Garbage inside the channel (all byte values, broken escapes): the
        // explorer takes what parses as keys and still answers a key after it.
        let mut bytes = junk(64 * 1024, 7);
        // Without the quit keys (q, Ctrl-C, Ctrl-Q, Esc), which would end it.
        bytes.retain(|&b| !matches!(b, b'q' | 0x03 | 0x11 | 0x1b));
        s.ch.data(&bytes[..]).await.unwrap();
        s.ch.data(&b"\x1b[\x1b[<99;99999;1M\x1bO"[..])
            .await
            .unwrap();
        let took = s.answered(b"?", 10.0).await;
        eprintln!("key after 64 KiB of channel garbage answered in {took:?}");
    });
    // The server still logs people in.
    lab.refuses_a_command(&server);
}

#[test]
#[ignore = "needs ssh (apt-get install openssh-client); .ci/run runs it"]
fn a_one_megabyte_paste_is_bounded_and_others_stay_responsive() {
    let lab = Lab::new();
    let server = lab.serve(&[]);
    rt().block_on(async {
        let mut other = open_scripted(&lab, &server, "bob", 80, 24).await;
        other.read_until(20.0, |b| contains(b, "backlash")).await;
        let mut s = open_scripted(&lab, &server, "alice", 80, 24).await;
        s.read_until(20.0, |b| contains(b, "backlash")).await;
        let rss0 = server.status("VmRSS:");
        // 1 MiB of slider keys in one go.
        let paste: Vec<u8> = b"lh".iter().copied().cycle().take(1 << 20).collect();
        s.ch.data(&paste[..]).await.unwrap();
        let mut worst = Duration::ZERO;
        for i in 0..10 {
            let k: &[u8] = if i % 2 == 0 { b"l" } else { b"h" };
            worst = worst.max(other.answered(k, 5.0).await);
        }
        let took = s.answered(b"?", 30.0).await;
        let grown = server.status("VmRSS:").saturating_sub(rss0);
        eprintln!("other session's worst key → redraw {worst:?}; pasting session answered in {took:?}; RSS +{grown} kB");
        assert!(worst < Duration::from_secs(2), "{worst:?}");
        assert!(grown < 100 * 1024, "RSS grew by {grown} kB");
    });
}

#[test]
#[ignore = "needs ssh (apt-get install openssh-client); .ci/run runs it"]
fn a_connection_flood_is_bounded_and_sessions_stay_responsive() {
    let lab = Lab::new();
    let server = lab.serve(&["--max-sessions", "3"]);
    rt().block_on(async {
        let mut live = open_scripted(&lab, &server, "alice", 80, 24).await;
        live.read_until(20.0, |b| contains(b, "backlash")).await;
        // 200 connection attempts per second for 5 s, each sending a version
        // line and a little garbage, from a thread of its own.
        let port = server.port;
        let flood = std::thread::spawn(move || {
            let t0 = Instant::now();
            let mut open = VecDeque::new();
            for i in 0..1000u32 {
                let due = t0 + Duration::from_millis(5 * u64::from(i));
                if let Some(wait) = due.checked_duration_since(Instant::now()) {
                    std::thread::sleep(wait);
                }
                if let Ok(mut s) = TcpStream::connect(("127.0.0.1", port)) {
                    let _ = s.write_all(b"SSH-2.0-flood\r\n");
                    open.push_back(s);
                }
                if open.len() > 50 {
                    open.pop_front(); // at most 50 held open at once
                }
            }
            t0.elapsed()
        });
        let mut worst = Duration::ZERO;
        let mut n = 0;
        while !flood.is_finished() {
            let k: &[u8] = if n % 2 == 0 { b"l" } else { b"h" };
            worst = worst.max(live.answered(k, 5.0).await);
            n += 1;
            tokio::time::sleep(Duration::from_millis(200)).await;
        }
        let took = flood.join().unwrap();
        eprintln!("flood of 1000 connects took {took:?}; live session's worst key → redraw {worst:?} over {n} keys");
        assert!(worst < Duration::from_secs(2), "{worst:?}");
        assert!(n >= 10, "only {n} keys answered during the flood");
        // --max-sessions holds: two more explorers fit, the fourth is told.
        let mut b = open_scripted(&lab, &server, "b", 80, 24).await;
        b.read_until(20.0, |x| contains(x, "backlash")).await;
        let mut c = open_scripted(&lab, &server, "c", 80, 24).await;
        c.read_until(20.0, |x| contains(x, "backlash")).await;
        let mut d = open_scripted(&lab, &server, "d", 80, 24).await;
        let refusal = d.read_until(10.0, |x| contains(x, "seats are taken")).await;
        assert!(contains(&refusal, "all 3 seats are taken"), "{}", String::from_utf8_lossy(&refusal));
    });
    let sessions = server
        .log()
        .iter()
        .filter(|l| l.contains(" session "))
        .count();
    assert_eq!(sessions, 3, "{:#?}", server.log());
}

#[test]
#[ignore = "needs ssh (apt-get install openssh-client); .ci/run runs it"]
fn a_client_that_never_reads_cannot_grow_the_server() {
    let lab = Lab::new();
    let server = lab.serve(&[]);
    rt().block_on(async {
        let mut other = open_scripted(&lab, &server, "bob", 80, 24).await;
        other.read_until(20.0, |b| contains(b, "backlash")).await;
        // The greedy client: the largest screen, constant redraws, never reads.
        let greedy = open_scripted(&lab, &server, "alice", 400, 150).await;
        tokio::time::sleep(Duration::from_secs(2)).await;
        let rss0 = server.status("VmRSS:");
        let t0 = Instant::now();
        let mut i = 0u32;
        while t0.elapsed() < Duration::from_secs(8) {
            // A resize redraws the whole screen: ~100 kB a frame.
            let (w, h) = if i % 2 == 0 { (400, 150) } else { (399, 149) };
            // Bounded waits: the greedy client's own session stalls once its
            // buffers are full (it never reads), and that is the point.
            let step = Duration::from_millis(50);
            let _ = tokio::time::timeout(step, greedy.ch.window_change(w, h, 0, 0)).await;
            let _ = tokio::time::timeout(step, greedy.ch.data(&b"l"[..])).await;
            i += 1;
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        let grown = server.status("VmRSS:").saturating_sub(rss0);
        let took = other.answered(b"l", 5.0).await;
        eprintln!("{i} full redraws asked of a client that never reads: RSS +{grown} kB; another session answered in {took:?}");
        assert!(grown < 64 * 1024, "RSS grew by {grown} kB");
    });
}

#[test]
#[ignore = "needs ssh (apt-get install openssh-client); .ci/run runs it"]
fn window_changes_to_one_by_one_and_ten_thousand_square() {
    let lab = Lab::new();
    let server = lab.serve(&[]);
    rt().block_on(async {
        let mut s = open_scripted(&lab, &server, "alice", 80, 24).await;
        s.read_until(20.0, |b| contains(b, "backlash")).await;
        let rss0 = server.status("VmRSS:");
        for (w, h) in [
            (1, 1),
            (10_000, 10_000),
            (0, 0),
            (u32::MAX, u32::MAX),
            (10_000, 1),
        ] {
            s.ch.window_change(w, h, 0, 0).await.unwrap();
            let took = s.answered(b"l", 10.0).await;
            eprintln!("{w}x{h}: key answered in {took:?}");
        }
        let grown = server.status("VmRSS:").saturating_sub(rss0);
        assert!(grown < 64 * 1024, "RSS grew by {grown} kB");
        s.ch.window_change(80, 24, 0, 0).await.unwrap();
        let back = s.read_until(10.0, |b| contains(b, "backlash")).await;
        assert!(
            contains(&back, "backlash"),
            "the explorer is drawn again at 80x24"
        );
    });
}

/// The session folders live in this lab's own temporary directory.
fn session_folders(tmp: &std::path::Path) -> Vec<PathBuf> {
    std::fs::read_dir(tmp)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("gearscope-serve-")
        })
        .collect()
}

#[test]
#[ignore = "needs ssh (apt-get install openssh-client); .ci/run runs it"]
fn a_session_folder_is_owner_only_and_a_stopped_server_removes_it() {
    use std::os::unix::fs::PermissionsExt;
    let lab = Lab::new();
    let tmp = lab.path("tmp");
    for signal in ["TERM", "INT"] {
        let mut cmd = common::command();
        cmd.arg("serve")
            .args(["--listen", "127.0.0.1:0", "--authorized-keys"])
            .arg(lab.path("authorized_keys"))
            .env("GEARSCOPE_CONFIG_DIR", lab.path("config"))
            .env("TMPDIR", &tmp)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        let mut server = Server::start(cmd);
        let rt = rt();
        let mut session = rt.block_on(open_scripted(&lab, &server, "alice", 80, 24));
        rt.block_on(session.read_until(30.0, |b| contains(b, "parameters")));
        let live = session_folders(&tmp);
        assert_eq!(live.len(), 1, "{live:?}");
        let mode = std::fs::metadata(&live[0]).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o700, "{}", live[0].display());
        let killed = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(server.child.id().to_string())
            .status()
            .unwrap();
        assert!(killed.success());
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = server.child.try_wait().unwrap() {
                break s;
            }
            assert!(
                t0.elapsed() < Duration::from_secs(10),
                "the server did not stop"
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        assert!(status.success(), "{status:?}");
        server.wait_log(5.0, &["stopping on", "1 sessions closed"]);
        assert!(
            session_folders(&tmp).is_empty(),
            "{:?}",
            session_folders(&tmp)
        );
    }
}
