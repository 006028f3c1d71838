//! The cases of issue 19 (reliability, second round) against the real
//! binary: resume and merge that refuse corrupted rows and special files,
//! output modes and long names, work and memory budgets that name the key
//! the user set, and the smaller message fixes. Item numbers are the
//! issue's. (Item 7, signals, is in `tests/tui_e2e.rs`.)

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common;
use common::{command, gearscope, ok, read, refused, stderr};
use gearscope::regime_map::part::{
    MapDocument, checkpoint_header_line, checkpoint_row_line, read_checkpoint,
};

/// Run with a deadline: a hang fails the test instead of blocking it.
fn within(args: &[&str], secs: u64) -> Output {
    let mut child = command()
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
    refused(&o, &["r.json.partial:3", "row 1 fails its checksum"]);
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
    refused(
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
    refused(&o, &["r.json.partial", "a FIFO", "not a regular file"]);
    let whole = dir.path().join("whole.json");
    std::fs::write(&whole, "{}").unwrap();
    let start = Instant::now();
    let o = within(&["merge", "/dev/zero", whole.to_str().unwrap()], 60);
    refused(&o, &["/dev/zero", "a character device"]);
    assert!(start.elapsed() < Duration::from_secs(30));
    let o = within(&["merge", dir.path().to_str().unwrap()], 60);
    refused(&o, &["a directory"]);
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
    refused(
        &o,
        &[
            "stiffness.km_n_per_m = 1e13 (the preset has",
            "solver.max_steps",
        ],
    );
    let o = within(&["simulate", "--set", "stiffness.km_n_per_m=1e13"], 120);
    refused(&o, &["stiffness.km_n_per_m = 1e13", "solver.max_steps"]);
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
    refused(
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
    refused(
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
    let err = refused(&o, &["--ds-max = 1e-9", "(1e-7, 0.5]"]);
    assert!(!err.contains("0.000000001"), "{err}");
    // --output /dev/stdout with stdout a regular file: written there.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("out.json");
    let f = std::fs::File::create(&file).unwrap();
    let status = command()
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
            refused(&o, &["dimensionless.c", "[1e-4, 2]"]);
        }
    }
    for v in ["1e-10", "1e-320"] {
        let set = format!("driven.bore_radius_mm={v}");
        let o = within(&["fe", "--set", &set], 60);
        refused(&o, &["driven.bore_radius_mm", "[0.001, 10000]"]);
    }
}

#[test]
fn item_12_strict_literals_and_empty_values() {
    for v in [" 5", "5\n", "+5", "5 "] {
        let set = format!("operating.speed_rpm={v}");
        let o = gearscope(&["simulate", "--set", &set]);
        refused(&o, &["operating.speed_rpm", "is not allowed"]);
    }
    let o = gearscope(&["simulate", "--set", "name="]);
    let err = refused(&o, &["name = (empty)", "non-empty string"]);
    assert!(!err.contains("control characters"), "{err}");
}

/// A copy of the built-in `name` with `old` replaced by `new` (and `extra`
/// appended) in a file of `dir`; the path and the 1-based line of `new`.
fn edited_builtin(dir: &Path, name: &str, old: &str, new: &str, extra: &str) -> (String, usize) {
    let text = gearscope::preset::Preset::builtin_text(name)
        .unwrap()
        .replacen(old, new, 1)
        + extra;
    let needle = if new.is_empty() { extra.trim() } else { new };
    let first = needle.lines().last().unwrap();
    let line = text.lines().position(|l| l == first).unwrap() + 1;
    let path = dir.join(format!("{name}-edited.toml"));
    std::fs::write(&path, text).unwrap();
    (path.to_str().unwrap().to_string(), line)
}

#[test]
fn item_11_a_preset_file_refusal_names_the_key_it_sets_and_its_line() {
    let dir = tempfile::tempdir().unwrap();
    // A derived quantity (the contact ratio) out of range from a file.
    let (spur, line) = edited_builtin(
        dir.path(),
        "spur-steel-20-20",
        "addendum_coefficient = 1.0",
        "addendum_coefficient = 0.5",
        "",
    );
    let o = within(&["simulate", "--preset", &spur], 120);
    let err = refused(
        &o,
        &[
            &format!("{spur}:{line}: tooth_form.addendum_coefficient = 0.5"),
            "the built-in spur-steel-20-20 has 1",
            "contact_ratio = 0.8568",
            "tooth_form.addendum_coefficient in about [",
        ],
    );
    // The range named lies above the refused 0.5 and holds the built-in's 1.
    let range = err.rsplit_once("in about [").unwrap().1;
    let lo: f64 = range.split(',').next().unwrap().parse().unwrap();
    let hi: f64 = range
        .split([',', ']'])
        .nth(1)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!(lo > 0.5 && lo < 1.0 && hi >= 1.0, "{err}");
    // A work budget refusal from a file names the key the file sets.
    let (km, line) = edited_builtin(
        dir.path(),
        "default",
        "",
        "",
        "\n[stiffness]\nkm_n_per_m = 1e13\n",
    );
    for args in [
        vec!["simulate", "--preset", &km],
        vec![
            "continue",
            "--preset",
            &km,
            "--param",
            "operating.speed_rpm",
            "--from",
            "900",
            "--to",
            "1100",
        ],
    ] {
        let o = within(&args, 120);
        refused(
            &o,
            &[
                &format!(
                    "{km}:{line}: stiffness.km_n_per_m = 1e13 (the built-in default has none) makes the run too long"
                ),
                "solver.max_steps",
            ],
        );
    }
    // Invalid UTF-8: the file and the line.
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, b"version = 1\nname = \"x\xff\"\n").unwrap();
    let o = gearscope(&["simulate", "--preset", bad.to_str().unwrap()]);
    refused(&o, &[&format!("{}:2: invalid UTF-8", bad.display())]);
}

#[test]
fn item_9_fe3d_estimates_its_memory_and_refuses_up_front() {
    let start = Instant::now();
    let o = within(
        &["fe3d", "--h", "0.05", "--dz", "0.1", "--positions", "40"],
        120,
    );
    // About 42 GB for 1.3 M dofs (the default check: 1.8 GB estimated, 2.0 GB
    // measured peak), over the default 8 GiB.
    let err = refused(
        &o,
        &[
            "the 3-D finite elements would need about",
            "1311465 dofs",
            "above the memory limit of 8.6 GB",
            "--max-memory",
            "--h 0.05",
            "--dz 0.1",
        ],
    );
    assert!(
        start.elapsed() < Duration::from_secs(60),
        "refused after {:?}: {err}",
        start.elapsed()
    );
    let o = gearscope(&["fe3d", "--max-memory", "0"]);
    refused(&o, &["--max-memory 0 is out of range"]);
}
