//! The load benchmark of `gearscope serve` (issue 21; numbers in
//! docs/performance.md, "Serving a class"): `SERVE_LOAD_SESSIONS` (30)
//! scripted SSH sessions (russh's client, 100 × 30 windows, one key per
//! session) each press a slider key (`l` / `h`, the backlash slider) every
//! 200 ms for `SERVE_LOAD_SECONDS` (60) s; with `SERVE_LOAD_MAP=1` one more
//! session runs regime maps of 64 × 64 cells alongside (the explorer's
//! largest: `M`, then `R … 64 64`, re-zoomed every 15 s).
//!
//! Measured, on the client: key → redraw (from writing the key to the first
//! bytes of the redraw after it; keys still unanswered when a redraw comes
//! are all answered by it), per session and over all; fairness (the fewest
//! redraws of a session against the median session's); the server's peak
//! RSS (VmHWM). Run: `cargo build --release --features serve && cargo bench
//! --features serve --bench serve_load` (the server is
//! `target/release/gearscope`, or `$GEARSCOPE_BIN`). Loopback only.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

use russh::ChannelMsg;
use russh::keys::PrivateKey;
use russh::keys::PrivateKeyWithHashAlg;
use russh::keys::ssh_key::private::Ed25519Keypair;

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

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// One session's record: key → redraw latencies (ms) and redraws seen.
#[derive(Default)]
struct Record {
    latencies: Vec<f64>,
    redraws: usize,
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
        if tokio::time::timeout(Duration::from_millis(200), ch.wait())
            .await
            .is_err()
        {
            continue;
        }
    }
    if map {
        for k in ["M", "R", "\x7f\x7f\x7f\x7f\x7f", "64 64", "\r"] {
            ch.data(k.as_bytes()).await?;
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    }
    let mut rec = Record::default();
    let mut pending: VecDeque<Instant> = VecDeque::new();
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
                    pending.push_back(Instant::now());
                }
            }
            msg = ch.wait() => match msg {
                Some(ChannelMsg::Data { .. }) => {
                    if !pending.is_empty() {
                        rec.redraws += 1;
                        let now = Instant::now();
                        rec.latencies.extend(pending.drain(..).map(|t| (now - t).as_secs_f64() * 1e3));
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

fn main() -> anyhow::Result<()> {
    let sessions = env_or("SERVE_LOAD_SESSIONS", 30) as usize;
    let seconds = env_or("SERVE_LOAD_SECONDS", 60);
    let map = env_or("SERVE_LOAD_MAP", 0) == 1;
    let bin = std::env::var("GEARSCOPE_BIN").unwrap_or_else(|_| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/target/release/gearscope").to_string()
    });
    let dir = tempfile::tempdir()?;
    let mut seed = [0u8; 32];
    seed[..8].copy_from_slice(&(std::process::id() as u64).to_le_bytes());
    let key = Arc::new(PrivateKey::from(Ed25519Keypair::from_seed(&seed)));
    let keys = dir.path().join("authorized_keys");
    std::fs::write(&keys, key.public_key().to_openssh()? + "\n")?;
    let mut server = Command::new(&bin)
        .args([
            "serve",
            "--listen",
            "127.0.0.1:0",
            "--max-sessions",
            "40",
            "--authorized-keys",
        ])
        .arg(&keys)
        .env("GEARSCOPE_CONFIG_DIR", dir.path().join("config"))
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
    let load_before = std::fs::read_to_string("/proc/loadavg")?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    let records = rt.block_on(async {
        let mut tasks = Vec::new();
        for i in 0..sessions + usize::from(map) {
            let key = key.clone();
            let is_map = i == sessions;
            tasks.push(tokio::spawn(session(
                port,
                key,
                format!("s{i:02}"),
                Duration::from_secs(seconds),
                is_map,
            )));
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        let mut out = Vec::new();
        for t in tasks {
            out.push(t.await?);
        }
        anyhow::Ok(out)
    })?;
    let status = std::fs::read_to_string(format!("/proc/{}/status", server.id()))?;
    let hwm = status
        .lines()
        .find(|l| l.starts_with("VmHWM"))
        .unwrap_or("VmHWM ?")
        .to_string();
    let _ = server.kill();
    let _ = server.wait();
    report(sessions, seconds, map, records, &hwm, &load_before)
}

fn report(
    sessions: usize,
    seconds: u64,
    map: bool,
    records: Vec<anyhow::Result<Record>>,
    hwm: &str,
    load_before: &str,
) -> anyhow::Result<()> {
    let mut all = Vec::new();
    let mut per = Vec::new();
    for (i, r) in records.into_iter().enumerate().take(sessions) {
        let mut r = r.map_err(|e| anyhow::anyhow!("session {i}: {e}"))?;
        all.extend_from_slice(&r.latencies);
        let (m, p) = (
            quantile(&mut r.latencies, 0.5),
            quantile(&mut r.latencies, 0.99),
        );
        per.push((m, p, r.redraws));
    }
    let mut counts: Vec<f64> = per.iter().map(|p| p.2 as f64).collect();
    let median_count = quantile(&mut counts, 0.5);
    let fewest = counts.first().copied().unwrap_or(0.0);
    let worst_median = per.iter().map(|p| p.0).fold(0.0, f64::max);
    let worst_p99 = per.iter().map(|p| p.1).fold(0.0, f64::max);
    println!(
        "serve load: {sessions} sessions × {seconds} s, a key every 200 ms{}",
        if map {
            ", one more session running 64×64 maps"
        } else {
            ""
        }
    );
    println!("load average before: {}", load_before.trim());
    println!(
        "key → redraw over all: median {:.1} ms, p99 {:.1} ms ({} keys)",
        quantile(&mut all, 0.5),
        quantile(&mut all, 0.99),
        all.len()
    );
    println!("per session: worst median {worst_median:.1} ms, worst p99 {worst_p99:.1} ms");
    println!(
        "redraws per session: fewest {fewest:.0}, median {median_count:.0} → fairness {:.0} %",
        100.0 * fewest / median_count
    );
    println!(
        "server peak RSS: {}",
        hwm.split_whitespace().skip(1).collect::<Vec<_>>().join(" ")
    );
    Ok(())
}
