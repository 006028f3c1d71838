//! The load benchmark of `gearscope serve` (issue 21; numbers in
//! docs/performance.md, "Serving a class"). One command runs both runs and
//! prints every figure with PASS/FAIL against the issue's goals:
//!
//! ```sh
//! cargo build --release --features serve && cargo bench --profile release --features serve --bench serve_load
//! ```
//!
//! 1. `SERVE_LOAD_SESSIONS` (30) scripted SSH sessions (russh's client,
//!    loopback, 100 × 30 windows, one key each) press a slider key (`l` /
//!    `h`, the backlash slider) every 200 ms for `SERVE_LOAD_SECONDS` (60) s;
//! 2. the same with one more session running a 100 × 100 regime map (`M`,
//!    then `R … 100 100`, zoomed with `z` every 15 s: a new map each time).
//!
//! Measured, on the client, per session and over all: key → redraw (from
//! writing the key to the first bytes of the redraw after it; keys still
//! unanswered when a redraw comes are all answered by it) and key → result
//! (to the first frame that draws the new result's "done in N ms"); the
//! fairness (the fewest redraws of a session against the median session's);
//! the server's peak RSS (VmHWM). Goals: median ≤ 50 ms and p99 ≤ 250 ms per
//! session and over all, fairness ≥ 80 %, RSS ≤ 300 MB. The exit code is 1
//! when a goal fails. `SERVE_LOAD_RUNS=1` or `=2` runs one of the two only.
//! Bounded: at most 39 sessions (the server's `--max-sessions 40`), 600 s
//! a run, every session given up 60 s after its run should have ended. The
//! server is `target/release/gearscope` (or `$GEARSCOPE_BIN`); loopback only.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

use russh::ChannelMsg;
use russh::keys::PrivateKey;
use russh::keys::PrivateKeyWithHashAlg;
use russh::keys::ssh_key::private::Ed25519Keypair;

/// Median goal (ms).
const MEDIAN_MS: f64 = 50.0;
/// p99 goal (ms).
const P99_MS: f64 = 250.0;
/// Fewest redraws of a session against the median session's.
const FAIRNESS: f64 = 0.8;
/// Server peak RSS goal (MB).
const RSS_MB: f64 = 300.0;
/// Cells along each axis of the map run alongside.
const MAP_CELLS: u32 = 100;

struct Client;

impl russh::client::Handler for Client {
    type Error = russh::Error;
    async fn check_server_key(
        &mut self,
        _: &russh::keys::PublicKeyOrCertificate,
    ) -> Result<bool, Self::Error> {
        Ok(true) // loopback, the server this program started
    }
}

fn env_or(name: &str, default: u64, max: u64) -> anyhow::Result<u64> {
    let v = match std::env::var(name) {
        Ok(v) => v
            .parse()
            .map_err(|_| anyhow::anyhow!("{name}={v:?}: expected a whole number"))?,
        Err(_) => default,
    };
    anyhow::ensure!(
        (1..=max).contains(&v),
        "{name}={v}: must be from 1 to {max}"
    );
    Ok(v)
}

/// One session's record: latencies (ms) and redraws seen.
#[derive(Default)]
struct Record {
    redraw: Vec<f64>,
    result: Vec<f64>,
    redraws: usize,
}

/// Keys waiting for a frame.
#[derive(Default)]
struct Pending(VecDeque<Instant>);

impl Pending {
    /// A frame came: every waiting key's latency, ms.
    fn answer(&mut self, into: &mut Vec<f64>) -> bool {
        let now = Instant::now();
        let any = !self.0.is_empty();
        into.extend(self.0.drain(..).map(|t| (now - t).as_secs_f64() * 1e3));
        any
    }
}

async fn session(
    port: u16,
    key: Arc<PrivateKey>,
    user: String,
    run_for: Duration,
    map: bool,
) -> anyhow::Result<Record> {
    let config = Arc::new(russh::client::Config::default());
    let mut handle = russh::client::connect(config, ("127.0.0.1", port), Client).await?;
    let auth = handle
        .authenticate_publickey(user, PrivateKeyWithHashAlg::new(key, None))
        .await?;
    anyhow::ensure!(auth.success(), "authentication failed");
    let mut ch = handle.channel_open_session().await?;
    ch.request_pty(false, "xterm-256color", 100, 30, 0, 0, &[])
        .await?;
    ch.request_shell(false).await?;
    // The first screen and its first result.
    let settle = Instant::now() + Duration::from_secs(3);
    while Instant::now() < settle {
        let _ = tokio::time::timeout(Duration::from_millis(200), ch.wait()).await;
    }
    if map {
        let window = format!("{MAP_CELLS} {MAP_CELLS}");
        for k in ["M", "R", "\x7f\x7f\x7f\x7f\x7f", &window, "\r"] {
            ch.data(k.as_bytes()).await?;
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    }
    let mut rec = Record::default();
    let (mut redraw, mut result) = (Pending::default(), Pending::default());
    let end = Instant::now() + run_for;
    let mut tick = tokio::time::interval(Duration::from_millis(if map { 15_000 } else { 200 }));
    tick.tick().await;
    let mut n = 0u64;
    while Instant::now() < end {
        tokio::select! {
            _ = tick.tick() => {
                let k: &[u8] = if map { b"z" } else if n % 2 == 0 { b"l" } else { b"h" };
                n += 1;
                ch.data(k).await?;
                if !map {
                    redraw.0.push_back(Instant::now());
                    result.0.push_back(Instant::now());
                }
            }
            msg = ch.wait() => match msg {
                Some(ChannelMsg::Data { data }) => {
                    if redraw.answer(&mut rec.redraw) {
                        rec.redraws += 1;
                    }
                    // The status line's "done in N ms" is drawn whole (its
                    // style differs from "computing…"'s) with a new result.
                    if data.windows(7).any(|w| w == b"done in") {
                        result.answer(&mut rec.result);
                    }
                }
                Some(ChannelMsg::Eof | ChannelMsg::Close) | None => anyhow::bail!("the server closed the session"),
                Some(_) => {}
            },
        }
    }
    let _ = ch.data(&b"q"[..]).await;
    Ok(rec)
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// `gearscope serve` on a free loopback port; the child and its port.
fn start_server(bin: &str, dir: &std::path::Path) -> anyhow::Result<(Child, u16)> {
    let mut server = Command::new(bin)
        .args(["serve", "--listen", "127.0.0.1:0", "--max-sessions", "40"])
        .arg("--authorized-keys")
        .arg(dir.join("authorized_keys"))
        .env("GEARSCOPE_CONFIG_DIR", dir.join("config"))
        .stderr(Stdio::piped())
        .spawn()?;
    let mut lines = BufReader::new(server.stderr.take().unwrap()).lines();
    let port: u16 = loop {
        let line = lines
            .next()
            .ok_or_else(|| anyhow::anyhow!("the server did not start"))??;
        if let Some(rest) = line.split("listening on 127.0.0.1:").nth(1) {
            break rest.split_whitespace().next().unwrap_or("").parse()?;
        }
    };
    std::thread::spawn(move || for _ in lines {});
    Ok((server, port))
}

/// One run: the server, `sessions` sliders (and a map), the report; whether
/// every goal held.
fn run(bin: &str, sessions: usize, seconds: u64, map: bool) -> anyhow::Result<bool> {
    let dir = tempfile::tempdir()?;
    let mut seed = [0u8; 32];
    seed[..8].copy_from_slice(&(std::process::id() as u64).to_le_bytes());
    let key = Arc::new(PrivateKey::from(Ed25519Keypair::from_seed(&seed)));
    std::fs::write(
        dir.path().join("authorized_keys"),
        key.public_key().to_openssh()? + "\n",
    )?;
    let (mut server, port) = start_server(bin, dir.path())?;
    let load_before = std::fs::read_to_string("/proc/loadavg")?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    let give_up = Duration::from_secs(seconds + 60);
    let records = rt.block_on(async {
        let mut tasks = Vec::new();
        for i in 0..sessions + usize::from(map) {
            let s = session(
                port,
                key.clone(),
                format!("s{i:02}"),
                Duration::from_secs(seconds),
                i == sessions,
            );
            tasks.push(tokio::spawn(tokio::time::timeout(give_up, s)));
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        let mut out = Vec::new();
        for t in tasks {
            out.push(match t.await? {
                Ok(r) => r,
                Err(_) => Err(anyhow::anyhow!(
                    "no end {} s after the run",
                    give_up.as_secs()
                )),
            });
        }
        anyhow::Ok(out)
    })?;
    let status = std::fs::read_to_string(format!("/proc/{}/status", server.id()))?;
    let load_after = std::fs::read_to_string("/proc/loadavg")?;
    let _ = server.kill();
    let _ = server.wait();
    let hwm_kb: f64 = status
        .lines()
        .find(|l| l.starts_with("VmHWM"))
        .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        .unwrap_or(f64::NAN);
    let what = if map {
        format!(", one more session running {MAP_CELLS} × {MAP_CELLS} maps")
    } else {
        String::new()
    };
    println!("serve load: {sessions} sessions × {seconds} s, a key every 200 ms{what}");
    println!(
        "load average before: {}; after: {}",
        load_before.trim(),
        load_after.trim()
    );
    report(records, sessions, hwm_kb / 1024.0)
}

/// PASS or FAIL, and the line.
fn verdict(ok: bool, line: String, all: &mut bool) {
    *all &= ok;
    println!("  {} {line}", if ok { "PASS" } else { "FAIL" });
}

/// Median and p99 of one kind of latency, over all and per session.
fn latency_goals(name: &str, per: &mut [Vec<f64>], all: &mut bool) {
    let mut pooled: Vec<f64> = per.iter().flatten().copied().collect();
    let (m, p) = (quantile(&mut pooled, 0.5), quantile(&mut pooled, 0.99));
    let n = pooled.len();
    verdict(
        m <= MEDIAN_MS && p <= P99_MS,
        format!(
            "{name} over all: median {m:.1} ms (≤ {MEDIAN_MS}), p99 {p:.1} ms (≤ {P99_MS}); {n} keys"
        ),
        all,
    );
    let medians: Vec<f64> = per.iter_mut().map(|v| quantile(v, 0.5)).collect();
    let p99s: Vec<f64> = per.iter_mut().map(|v| quantile(v, 0.99)).collect();
    let worst_m = medians.iter().copied().fold(f64::NAN, f64::max);
    let worst_p = p99s.iter().copied().fold(f64::NAN, f64::max);
    verdict(
        worst_m <= MEDIAN_MS && worst_p <= P99_MS,
        format!("{name} per session: worst median {worst_m:.1} ms, worst p99 {worst_p:.1} ms"),
        all,
    );
}

/// The goals over the first `sessions` records (the sliders; a map's comes after).
fn report(
    records: Vec<anyhow::Result<Record>>,
    sessions: usize,
    rss_mb: f64,
) -> anyhow::Result<bool> {
    let mut redraw = Vec::new();
    let mut result = Vec::new();
    let mut counts = Vec::new();
    let mut all = true;
    for (i, r) in records.into_iter().enumerate() {
        match r {
            Ok(_) if i >= sessions => {} // the map's session
            Ok(r) => {
                counts.push(r.redraws as f64);
                redraw.push(r.redraw);
                result.push(r.result);
            }
            Err(e) => verdict(false, format!("session {i}: {e}"), &mut all),
        }
    }
    latency_goals("key → redraw", &mut redraw, &mut all);
    latency_goals("key → result", &mut result, &mut all);
    let median_count = quantile(&mut counts, 0.5);
    let fewest = counts.first().copied().unwrap_or(0.0);
    let fair = fewest / median_count;
    verdict(
        fair >= FAIRNESS,
        format!(
            "redraws per session: fewest {fewest:.0}, median {median_count:.0} → {:.0} % (≥ {:.0} %)",
            100.0 * fair,
            100.0 * FAIRNESS
        ),
        &mut all,
    );
    verdict(
        rss_mb <= RSS_MB,
        format!("server peak RSS {rss_mb:.0} MB (≤ {RSS_MB} MB)"),
        &mut all,
    );
    Ok(all)
}

fn main() -> anyhow::Result<()> {
    let sessions = env_or("SERVE_LOAD_SESSIONS", 30, 39)? as usize;
    let seconds = env_or("SERVE_LOAD_SECONDS", 60, 600)?;
    let runs = env_or("SERVE_LOAD_RUNS", 3, 3)?;
    let bin = std::env::var("GEARSCOPE_BIN").unwrap_or_else(|_| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/target/release/gearscope").to_string()
    });
    let mut all = true;
    for (bit, map) in [(1, false), (2, true)] {
        if runs & bit != 0 {
            all &= run(&bin, sessions, seconds, map)?;
        }
    }
    println!("serve load: {}", if all { "PASS" } else { "FAIL" });
    if !all {
        std::process::exit(1);
    }
    Ok(())
}
