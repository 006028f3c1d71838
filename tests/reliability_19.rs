//! The cases of issue 19 (reliability, second round) against the real
//! binary: resume and merge that refuse corrupted rows and special files,
//! output modes and long names, work and memory budgets that name the key
//! the user set, and the smaller message fixes. Item numbers are the
//! issue's. (Item 7, signals, is in `tests/tui_e2e.rs`.)

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use gearscope::regime_map::part::{
    MapDocument, checkpoint_header_line, checkpoint_row_line, read_checkpoint,
};

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gearscope"));
    c.env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT");
    c
}

fn gearscope(args: &[&str]) -> Output {
    bin().args(args).output().expect("run gearscope")
}

/// Run with a deadline: a hang fails the test instead of blocking it.
fn within(args: &[&str], secs: u64) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run gearscope");
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            panic!("{args:?} still running after {secs} s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 2, one line, every needle present.
fn assert_refused(o: &Output, needles: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(
        !err.trim_end().chars().any(char::is_control),
        "no control characters: {err:?}"
    );
    for n in needles {
        assert!(err.contains(n), "{err:?} should contain {n:?}");
    }
    err
}

fn ok(o: &Output) {
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(o));
}

/// A small, fast map (4 × 3 cells) written to `out` as JSON, plus `extra`.
fn map(out: &Path, extra: &[&str]) -> Output {
    let mut a = vec![
        "map",
        "--x",
        "operating.speed_rpm",
        "--x-range",
        "600:1400:4",
        "--y",
        "operating.error_amplitude",
        "--y-range",
        "0.02:0.08:3",
    ];
    a.extend(crate::map::FAST);
    a.extend(["--format", "json", "--output", out.to_str().unwrap()]);
    a.extend(extra);
    within(&a, 300)
}

fn partial(p: &Path) -> PathBuf {
    PathBuf::from(format!("{}.partial", p.display()))
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The checkpoint of `whole` (a finished map) holding its rows `rows`, each
/// line as many times as `rows` lists it.
fn checkpoint_of(whole: &Path, rows: &[usize]) -> String {
    let doc = MapDocument::parse(&read(whole), "whole").unwrap();
    let header = doc.header.clone();
    let all = doc.into_rows();
    let mut text = checkpoint_header_line(&header, None);
    for &i in rows {
        text.push_str(&checkpoint_row_line(&all[i]));
    }
    text
}

#[test]
fn item_1_and_4_resume_and_merge_dedupe_repeats_and_refuse_edited_rows() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.json");
    ok(&map(&whole, &[]));
    // Item 1: a checkpoint with repeated rows (lines 3–4 duplicated).
    let out = dir.path().join("r.json");
    std::fs::write(partial(&out), checkpoint_of(&whole, &[0, 1, 0, 1])).unwrap();
    let o = map(&out, &["--resume"]);
    ok(&o);
    assert!(
        stderr(&o).contains("2 of 3 rows present, computing 1"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&out), read(&whole), "the resumed map is the map");
    // Its own merge accepts it, with the same cells.
    let merged = dir.path().join("merged.json");
    ok(&gearscope(&[
        "merge",
        out.to_str().unwrap(),
        "--format",
        "json",
        "--output",
        merged.to_str().unwrap(),
    ]));
    assert_eq!(read(&merged), read(&whole));
    // Item 4: one cell changed in a checkpoint row: refused, naming file and line.
    let text = checkpoint_of(&whole, &[0, 1]);
    let line = text.lines().nth(2).unwrap();
    let edited = edit_regime(line);
    std::fs::write(partial(&out), text.replace(line, &edited)).unwrap();
    let before = read(&out);
    let o = map(&out, &["--resume"]);
    assert_refused(&o, &["r.json.partial:3", "row 1 fails its checksum"]);
    assert_eq!(read(&out), before, "the old output is intact");
    // A repeated row with other content (both lines pass their checksum
    // only if forged; here the second copy is edited): refused.
    std::fs::remove_file(partial(&out)).unwrap();
    // Item 4 for merge: one cell edited in a part.
    let text = read(&whole);
    let cell = text
        .lines()
        .find(|l| l.starts_with("{\"ix\":1,\"iy\":2"))
        .unwrap();
    let line_no = text.lines().position(|l| l == cell).unwrap() + 1;
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, text.replace(cell, &edit_regime(cell))).unwrap();
    let o = gearscope(&["merge", bad.to_str().unwrap()]);
    // The row's first cell names the line.
    let first = text
        .lines()
        .position(|l| l.starts_with("{\"ix\":0,\"iy\":2"))
        .unwrap()
        + 1;
    assert!(first <= line_no);
    assert_refused(
        &o,
        &[&format!("bad.json:{first}"), "row 2 fails its checksum"],
    );
    // The reader keeps each row once and in order.
    let (_, rows) = read_checkpoint(&checkpoint_of(&whole, &[2, 0, 2, 0]), "ck").unwrap();
    assert_eq!(rows.iter().map(|r| r.stats.iy).collect::<Vec<_>>(), [0, 2]);
}

/// The line with its regime changed to another one.
fn edit_regime(line: &str) -> String {
    for (a, b) in [
        ("\"regime\":\"periodic\"", "\"regime\":\"chaotic\""),
        ("\"regime\":\"chaotic\"", "\"regime\":\"periodic\""),
        ("\"regime\":\"unresolved\"", "\"regime\":\"periodic\""),
    ] {
        if line.contains(a) {
            return line.replacen(a, b, 1);
        }
    }
    panic!("no regime to edit in {line}");
}

#[test]
fn item_2_and_3_special_files_are_refused_without_hanging() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.json");
    let made = Command::new("mkfifo").arg(partial(&out)).status().unwrap();
    assert!(made.success());
    let o = map(&out, &["--resume"]);
    assert_refused(&o, &["r.json.partial", "a FIFO", "not a regular file"]);
    let whole = dir.path().join("whole.json");
    std::fs::write(&whole, "{}").unwrap();
    let start = Instant::now();
    let o = within(&["merge", "/dev/zero", whole.to_str().unwrap()], 60);
    assert_refused(&o, &["/dev/zero", "a character device"]);
    assert!(start.elapsed() < Duration::from_secs(30));
    let o = within(&["merge", dir.path().to_str().unwrap()], 60);
    assert_refused(&o, &["a directory"]);
}

fn mode(p: &Path) -> u32 {
    std::fs::metadata(p).unwrap().permissions().mode() & 0o7777
}

#[test]
fn item_5_and_6_outputs_keep_their_mode_and_long_names_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let existing = dir.path().join("m.json");
    std::fs::write(&existing, "x\n").unwrap();
    std::fs::set_permissions(&existing, std::fs::Permissions::from_mode(0o644)).unwrap();
    let fast = "--set solver.transient_periods=20 --set solver.recorded_periods=16";
    let run = |out: &Path, extra: &str| {
        let cmd = format!(
            "umask 022; exec '{}' simulate {fast} --format json --output '{}' {extra}",
            env!("CARGO_BIN_EXE_gearscope"),
            out.display()
        );
        Command::new("sh").args(["-c", &cmd]).output().unwrap()
    };
    ok(&run(&existing, ""));
    assert_eq!(mode(&existing), 0o644, "a replaced file keeps its mode");
    assert!(read(&existing).contains("\"regime\""));
    std::fs::set_permissions(&existing, std::fs::Permissions::from_mode(0o640)).unwrap();
    ok(&run(&existing, ""));
    assert_eq!(mode(&existing), 0o640);
    let fresh = dir.path().join("new.json");
    let svg = dir.path().join("new.svg");
    ok(&run(&fresh, &format!("--svg '{}'", svg.display())));
    assert_eq!(mode(&fresh), 0o644, "a new output follows the umask");
    assert_eq!(mode(&svg), 0o644, "a new figure follows the umask");
    // Item 6: a 250-byte name (the temporary name used to exceed 255 bytes).
    let long = dir.path().join("y".repeat(250));
    ok(&run(&long, ""));
    assert!(read(&long).contains("\"regime\""));
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.iter().all(|n| !n.ends_with(".tmp")),
        "no temporary left: {names:?}"
    );
}

#[test]
fn item_8_and_11_work_budgets_refuse_up_front_naming_the_key_set() {
    let start = Instant::now();
    let o = within(
        &[
            "continue",
            "--param",
            "operating.speed_rpm",
            "--from",
            "900",
            "--to",
            "1100",
            "--set",
            "stiffness.km_n_per_m=1e13",
        ],
        120,
    );
    assert_refused(
        &o,
        &[
            "stiffness.km_n_per_m = 1e13 (the preset has",
            "solver.max_steps",
        ],
    );
    let o = within(&["simulate", "--set", "stiffness.km_n_per_m=1e13"], 120);
    assert_refused(&o, &["stiffness.km_n_per_m = 1e13", "solver.max_steps"]);
    let o = within(
        &[
            "map",
            "--x",
            "operating.speed_rpm",
            "--x-range",
            "500:4500:10000",
            "--y",
            "operating.error_amplitude",
            "--y-range",
            "0:0.3:10000",
        ],
        120,
    );
    assert_refused(
        &o,
        &[
            "100000000 cells",
            "--x-range",
            "solver.max_steps",
            "work budget",
        ],
    );
    assert!(start.elapsed() < Duration::from_secs(120));
}

#[test]
fn item_9_the_memory_of_the_records_is_bounded_up_front() {
    let o = within(
        &[
            "simulate",
            "--set",
            "solver.trace_periods=10000",
            "--set",
            "solver.samples_per_period=4096",
            "--set",
            "solver.recorded_periods=10000",
            "--format",
            "json",
            "--output",
            "/dev/null",
        ],
        60,
    );
    assert_refused(
        &o,
        &[
            "GB of samples",
            "solver.recorded_periods = 10000",
            "solver.samples_per_period = 4096",
            "memory limit",
        ],
    );
}

#[test]
fn item_12_messages_and_stdout_as_a_file() {
    let o = gearscope(&[
        "continue",
        "--param",
        "operating.speed_rpm",
        "--from",
        "900",
        "--to",
        "1100",
        "--ds-max",
        "1e-9",
    ]);
    let err = assert_refused(&o, &["--ds-max = 1e-9", "(1e-7, 0.5]"]);
    assert!(!err.contains("0.000000001"), "{err}");
    // --output /dev/stdout with stdout a regular file: written there.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("out.json");
    let f = std::fs::File::create(&file).unwrap();
    let status = bin()
        .args([
            "simulate",
            "--set",
            "solver.transient_periods=20",
            "--set",
            "solver.recorded_periods=16",
            "--format",
            "json",
            "--output",
            "/dev/stdout",
        ])
        .stdout(f)
        .status()
        .unwrap();
    assert!(status.success());
    let text = read(&file);
    assert!(text.contains("\"regime\""), "{text}");
}

#[test]
fn item_10_tiny_values_are_refused_naming_the_key() {
    for cmd in [
        vec!["simulate"],
        vec![
            "bifurcate",
            "--param",
            "operating.speed_rpm",
            "--from",
            "900",
            "--to",
            "1100",
            "--steps",
            "3",
        ],
    ] {
        for v in ["1e-320", "1e-300", "5e-324"] {
            let set = format!("dimensionless.c={v}");
            let mut args = cmd.clone();
            args.extend(["--set", &set]);
            let o = within(&args, 60);
            assert_refused(&o, &["dimensionless.c", "[1e-4, 2]"]);
        }
    }
    for v in ["1e-10", "1e-320"] {
        let set = format!("driven.bore_radius_mm={v}");
        let o = within(&["fe", "--set", &set], 60);
        assert_refused(&o, &["driven.bore_radius_mm", "[0.001, 10000]"]);
    }
}

#[test]
fn item_12_strict_literals_and_empty_values() {
    for v in [" 5", "5\n", "+5", "5 "] {
        let set = format!("operating.speed_rpm={v}");
        let o = gearscope(&["simulate", "--set", &set]);
        assert_refused(&o, &["operating.speed_rpm", "is not allowed"]);
    }
    let o = gearscope(&["simulate", "--set", "name="]);
    let err = assert_refused(&o, &["name = (empty)", "non-empty string"]);
    assert!(!err.contains("control characters"), "{err}");
}
