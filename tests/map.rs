//! End-to-end tests of `gearscope map` and `gearscope merge`: a one-row map
//! is the bifurcation sweep of that line, shards merged are the unsharded
//! map byte for byte, a killed run resumed gives the same map, parts of
//! different maps are refused, bad input gets a one-line error.

use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::common;
use common::{command, gearscope, ok, read, refused, stderr};

/// The jump-hysteresis preset (its [dimensionless] table fixes c, k1, φ, fn)
/// with short recordings: these tests check the bookkeeping, not the numerics.
pub(crate) const FAST: [&str; 8] = [
    "--preset",
    "jump-hysteresis",
    "--set",
    "solver.transient_periods=40",
    "--set",
    "solver.recorded_periods=48",
    "--set",
    "solver.rtol=1e-7",
];

/// A small speed × error-amplitude map: `nx` speeds over 600–1400 rpm, `ny`
/// error amplitudes over 0.02–0.08.
fn map_args(nx: usize, ny: usize, direction: &str) -> Vec<String> {
    let mut a: Vec<String> = [
        "map",
        "--x",
        "operating.speed_rpm",
        "--x-range",
        &format!("600:1400:{nx}"),
        "--y",
        "operating.error_amplitude",
        "--y-range",
        &format!("0.02:0.08:{ny}"),
        "--direction",
        direction,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    a.extend(FAST.iter().map(|s| s.to_string()));
    a
}

fn run(args: &[String], extra: &[&str]) -> Output {
    let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
    all.extend(extra);
    gearscope(&all)
}

#[test]
fn one_row_map_equals_the_bifurcation_sweep_of_that_line() {
    let mut map = map_args(7, 1, "both");
    map[8] = "0.05:0.05:1".into();
    let m = run(&map, &["--format", "json"]);
    ok(&m);
    let mut bif: Vec<&str> = vec![
        "bifurcate",
        "--param",
        "operating.speed_rpm",
        "--from",
        "600",
        "--to",
        "1400",
        "--steps",
        "7",
        "--direction",
        "both",
        "--sequential",
        "--format",
        "json",
        "--set",
        "operating.error_amplitude=0.05",
    ];
    bif.extend(FAST);
    let b = gearscope(&bif);
    ok(&b);
    let m: Value = serde_json::from_slice(&m.stdout).unwrap();
    let b: Value = serde_json::from_slice(&b.stdout).unwrap();
    let cells = m["cells"].as_array().unwrap();
    let points = b["points"].as_array().unwrap();
    assert_eq!(cells.len(), 14);
    assert_eq!(cells.len(), points.len());
    for (c, p) in cells.iter().zip(points) {
        let r = &p["regime"];
        assert_eq!(c["x"], p["value"]);
        assert_eq!(c["direction"], p["direction"]);
        assert_eq!(c["regime"], r["kind"]);
        assert_eq!(c["period"], r["period"]);
        assert_eq!(c["lyapunov"], r["lyapunov"]);
        assert_eq!(c["zero_one_k"], r["zero_one_k"]);
        assert_eq!(c["impact"], r["impact"]);
        assert_eq!(c["dead_zone_fraction"], r["dead_zone_fraction"]);
        let xs: Vec<f64> = p["poincare_x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        assert_eq!(c["poincare_x_mean"].as_f64(), Some(mean));
    }
    // The down cells run from the top of the range: ix counts ascending x.
    assert_eq!(cells[7]["ix"], 6);
    assert_eq!(cells[7]["x"], 1400.0);
}

#[test]
fn merged_shards_equal_the_unsharded_map_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.json");
    let args = map_args(5, 5, "up");
    ok(&run(
        &args,
        &["--format", "json", "--output", whole.to_str().unwrap()],
    ));
    let mut parts = Vec::new();
    for k in 0..3 {
        let p = dir.path().join(format!("part{k}.json"));
        let shard = format!("{k}/3");
        ok(&run(
            &args,
            &[
                "--shard",
                &shard,
                "--format",
                "json",
                "--output",
                p.to_str().unwrap(),
            ],
        ));
        parts.push(p);
    }
    // A Slurm array task picks its shard from the environment.
    let slurm = dir.path().join("slurm1.json");
    let mut cmd = command();
    cmd.args(&args)
        .args(["--format", "json", "--output", slurm.to_str().unwrap()])
        .env("SLURM_ARRAY_TASK_ID", "2")
        .env("SLURM_ARRAY_TASK_MIN", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "3");
    ok(&cmd.output().unwrap());
    assert_eq!(read(&slurm), read(&parts[1]));
    let merged = dir.path().join("merged.json");
    let mut m = vec![
        "merge",
        "--format",
        "json",
        "--output",
        merged.to_str().unwrap(),
    ];
    // Any order of the parts.
    m.extend(parts.iter().rev().map(|p| p.to_str().unwrap()));
    ok(&gearscope(&m));
    assert_eq!(read(&merged), read(&whole));
    let doc: Value = serde_json::from_str(&read(&whole)).unwrap();
    assert_eq!(doc["cells"].as_array().unwrap().len(), 25);
    assert!(doc.get("shard").is_none());
    // Every shard computed only its rows: 0 and 3, 1 and 4, 2.
    let p1: Value = serde_json::from_str(&read(&parts[1])).unwrap();
    let iys: Vec<u64> = p1["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["iy"].as_u64().unwrap())
        .collect();
    assert_eq!(iys, [1, 4]);
    // A missing shard is named.
    let o = gearscope(&[
        "merge",
        parts[0].to_str().unwrap(),
        parts[2].to_str().unwrap(),
    ]);
    refused(&o, &["3 of 5 rows", "missing rows: 1, 4"]);
}

#[test]
fn resume_after_a_kill_gives_the_same_map() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.json");
    let out = dir.path().join("resumed.json");
    let ck = dir.path().join("resumed.json.partial");
    let mut args = map_args(6, 12, "up");
    args.extend(["--set", "solver.recorded_periods=160"].map(String::from));
    let mut child = command()
        .args(&args)
        .args(["--format", "json", "--output", out.to_str().unwrap()])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill as soon as the checkpoint holds two rows (the header is line 1).
    let start = Instant::now();
    while std::fs::read_to_string(&ck).map_or(0, |t| t.lines().count()) < 3 {
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before the kill"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!out.exists(), "a killed run leaves no output file");
    // A torn last line (killed mid-write) is dropped on resume.
    let mut text = read(&ck);
    text.push_str("{\"stats\":{\"iy\":11,");
    std::fs::write(&ck, text).unwrap();
    let o = run(
        &args,
        &[
            "--resume",
            "--format",
            "json",
            "--output",
            out.to_str().unwrap(),
        ],
    );
    ok(&o);
    let err = stderr(&o);
    let present: usize = err
        .split("resuming: ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no resume line in {err}"));
    assert!((2..12).contains(&present), "{err}");
    assert!(!ck.exists(), "the checkpoint is removed at the end");
    ok(&run(
        &args,
        &["--format", "json", "--output", whole.to_str().unwrap()],
    ));
    assert_eq!(read(&out), read(&whole));
    // Resuming a finished map computes nothing and rewrites the same map.
    let o = run(
        &args,
        &[
            "--resume",
            "--format",
            "json",
            "--output",
            out.to_str().unwrap(),
        ],
    );
    ok(&o);
    assert!(
        stderr(&o).contains("12 of 12 rows present, computing 0"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&out), read(&whole));
    // Resuming into a file of another map is refused.
    let mut other = args.clone();
    other[4] = "600:1400:7".into();
    let o = run(
        &other,
        &[
            "--resume",
            "--format",
            "json",
            "--output",
            out.to_str().unwrap(),
        ],
    );
    // The error names the file that was read (the finished map: its
    // checkpoint is gone) and what differs.
    refused(
        &o,
        &[
            "resumed.json: a part of a different map than the map asked for",
            "x axes differ (operating.speed_rpm 600:1400:6 vs operating.speed_rpm 600:1400:7)",
        ],
    );
    assert!(!stderr(&o).contains(".partial"), "{}", stderr(&o));
}

#[test]
fn axes_setting_one_parameter_are_refused_naming_both_keys() {
    for (x, y, parameter) in [
        ("operating.speed_rpm", "dimensionless.omega", "omega"),
        ("dimensionless.fe", "operating.error_amplitude", "fe"),
        ("operating.damping_ratio", "dimensionless.zeta", "zeta"),
    ] {
        let o = gearscope(&[
            "map",
            "--x",
            x,
            "--x-range",
            "0.1:0.2:3",
            "--y",
            y,
            "--y-range",
            "0.1:0.2:2",
        ]);
        refused(
            &o,
            &[
                &format!("the x axis {x} and the y axis {y} both set"),
                &format!("parameter {parameter}"),
            ],
        );
    }
    let o = gearscope(&[
        "map",
        "--x",
        "operating.speed_rpm",
        "--x-range",
        "500:900:3",
        "--y",
        "operating.speed_rpm",
        "--y-range",
        "600:700:2",
    ]);
    refused(&o, &["both operating.speed_rpm"]);
}

#[test]
fn merge_takes_no_preset_and_counts_are_singular_for_one() {
    let o = gearscope(&["merge", "--help"]);
    ok(&o);
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(help.contains("--format") && help.contains("--output") && help.contains("--svg"));
    assert!(
        !help.contains("--preset") && !help.contains("--set"),
        "{help}"
    );
    let o = gearscope(&["merge", "--preset", "default", "p.json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // One row: "1 row", not "1 rows".
    let mut args: Vec<&str> = vec![
        "map",
        "--x",
        "operating.speed_rpm",
        "--x-range",
        "600:900:2",
        "--y",
        "operating.error_amplitude",
        "--y-range",
        "0.05:0.05:1",
    ];
    args.extend(FAST);
    let o = gearscope(&args);
    ok(&o);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("2 cells, 1 row, "), "{out}");
}

#[test]
fn parts_of_different_maps_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let part = |name: &str, args: &[String], shard: &str| {
        let p = dir.path().join(name);
        ok(&run(
            args,
            &[
                "--shard",
                shard,
                "--format",
                "json",
                "--output",
                p.to_str().unwrap(),
            ],
        ));
        p.to_str().unwrap().to_string()
    };
    let base = map_args(4, 2, "up");
    let a0 = part("a0.json", &base, "0/2");
    let a1 = part("a1.json", &base, "1/2");
    let mut damped = base.clone();
    damped.extend(["--set", "operating.damping_ratio=0.06"].map(String::from));
    let d1 = part("d1.json", &damped, "1/2");
    let mut wider = base.clone();
    wider[8] = "0.02:0.09:2".into();
    let w1 = part("w1.json", &wider, "1/2");
    let mut both = base.clone();
    both[10] = "both".into();
    let b1 = part("b1.json", &both, "1/2");
    refused(
        &gearscope(&["merge", &a0, &d1]),
        &["different map", "preset hashes"],
    );
    refused(
        &gearscope(&["merge", &a0, &w1]),
        &["different map", "y axes"],
    );
    refused(
        &gearscope(&["merge", &a0, &b1]),
        &["different map", "directions"],
    );
    ok(&gearscope(&["merge", &a0, &a1]));
    // Not a part at all, an unreadable one, a tampered preset.
    let junk = dir.path().join("junk.json");
    std::fs::write(&junk, "{\"cells\": []}").unwrap();
    refused(
        &gearscope(&["merge", junk.to_str().unwrap()]),
        &["not a gearscope map part"],
    );
    refused(
        &gearscope(&["merge", "/nonexistent/p.json"]),
        &["cannot read"],
    );
    let tampered = dir.path().join("t.json");
    std::fs::write(
        &tampered,
        read(&a1).replace("damping_ratio = 0.05", "damping_ratio = 0.07"),
    )
    .unwrap();
    refused(
        &gearscope(&["merge", &a0, tampered.to_str().unwrap()]),
        &["does not match its hash"],
    );
}

#[test]
fn outputs_csv_table_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("map.svg");
    let args = map_args(4, 3, "both");
    let o = run(&args, &["--format", "csv", "--svg", svg.to_str().unwrap()]);
    ok(&o);
    let csv = String::from_utf8(o.stdout).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "ix,iy,operating.speed_rpm,operating.error_amplitude,direction,regime,period,lambda1,zero_one_k,impact,dead_zone_fraction,poincare_x_mean"
    );
    assert_eq!(lines.count(), 4 * 3 * 2);
    let s = read(&svg);
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    for needle in [
        "operating.speed_rpm (rpm)",
        "operating.error_amplitude",
        "up sweeps",
        "down sweeps",
        "the preset's point",
    ] {
        assert!(s.contains(needle), "svg lacks {needle}");
    }
    // The preset's point (1000 rpm, fe = 0.05) is inside: a marker is drawn.
    assert!(s.contains("<circle cx="));
    let t = run(&args, &[]);
    ok(&t);
    let table = String::from_utf8(t.stdout).unwrap();
    assert!(table.contains("map of jump-hysteresis"), "{table}");
    assert!(table.contains("24 cells, 3 rows"), "{table}");
}

#[test]
fn bad_input_gets_a_one_line_error() {
    let base = map_args(4, 2, "up");
    let with = |i: usize, v: &str| {
        let mut a = base.clone();
        a[i] = v.into();
        run(&a, &[])
    };
    refused(
        &with(2, "mesh.hertz"),
        &["x axis", "mesh.hertz", "not a numeric"],
    );
    refused(&with(6, "operating.nope"), &["operating.nope"]);
    refused(
        &with(4, "600:1400:1"),
        &["x axis", "number of values 1", "[2, 10000]"],
    );
    refused(&with(4, "600:1400:-3"), &["x axis", "number of values -3"]);
    refused(
        &with(8, "0.02:0.08:0"),
        &["y axis", "number of values 0", "[1, 10000]"],
    );
    refused(
        &with(8, "0.02:0.08:10001"),
        &["y axis", "number of values 10001"],
    );
    refused(&with(4, "1000:1000:5"), &["x axis", "empty"]);
    refused(&with(8, "0.02:0.08:1"), &["y axis", "empty"]);
    refused(&with(4, "600:1400"), &["--x-range 600:1400", "FROM:TO:N"]);
    refused(&with(4, "a:1400:5"), &["--x-range", "FROM:TO:N"]);
    refused(&with(4, "600:1400:2.5"), &["--x-range", "FROM:TO:N"]);
    refused(&with(4, "-600:1400:5"), &["operating.speed_rpm", "-600"]);
    refused(
        &with(6, "operating.speed_rpm"),
        &["both operating.speed_rpm"],
    );
    refused(
        &run(
            &base,
            &[
                "--shard",
                "3/3",
                "--format",
                "json",
                "--output",
                "/tmp/x.json",
            ],
        ),
        &["--shard 3/3", "0 ≤ K < N"],
    );
    refused(
        &run(&base, &["--shard", "1/3"]),
        &["--format json --output FILE"],
    );
    refused(&run(&base, &["--resume"]), &["--format json --output FILE"]);
}

#[test]
fn the_map_does_not_depend_on_the_number_of_threads() {
    let args = map_args(5, 4, "both");
    let with_threads = |n: &str| {
        let o = command()
            .args(&args)
            .args(["--format", "json"])
            .env("RAYON_NUM_THREADS", n)
            .output()
            .unwrap();
        ok(&o);
        o.stdout
    };
    let one = with_threads("1");
    assert_eq!(one, with_threads("2"));
    assert_eq!(one, with_threads("3"));
}

#[test]
fn both_directions_find_the_jump_hysteresis() {
    // docs/model.md §13's jump case (its [dimensionless] table fixes c, k1, φ, fn;
    // ω and fe are set directly): near the primary resonance the upward
    // sweep stays on the contact branch, the downward one on the separating
    // (impacting) branch, so the two directions disagree on some cells.
    let args: Vec<String> = [
        "map",
        "--preset",
        "jump-hysteresis",
        "--x",
        "dimensionless.omega",
        "--x-range",
        "0.5:1.5:21",
        "--y",
        "dimensionless.fe",
        "--y-range",
        "0.05:0.05:1",
        "--direction",
        "both",
    ]
    .map(String::from)
    .to_vec();
    let o = run(&args, &["--format", "json"]);
    ok(&o);
    let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
    let cells = doc["cells"].as_array().unwrap();
    let of = |dir: &str, ix: u64| {
        cells
            .iter()
            .find(|c| c["direction"] == dir && c["ix"] == ix)
            .unwrap()
    };
    let gap = |c: &Value| c["dead_zone_fraction"].as_f64().unwrap();
    let differ: Vec<u64> = (0..21)
        .filter(|&ix| (gap(of("up", ix)) > 0.0) != (gap(of("down", ix)) > 0.0))
        .collect();
    assert!(!differ.is_empty(), "no hysteresis found");
    for &ix in &differ {
        let (u, d) = (of("up", ix), of("down", ix));
        assert_eq!(u["x"], d["x"]);
        assert!(
            gap(u) == 0.0 && gap(d) > 0.0,
            "up stays in contact, down separates at ix {ix}"
        );
    }
    // The interval is contiguous: one coexistence band.
    assert_eq!(differ.last().unwrap() - differ[0] + 1, differ.len() as u64);
    let t = run(&args, &[]);
    ok(&t);
    let table = String::from_utf8(t.stdout).unwrap();
    let line = table
        .lines()
        .find(|l| l.contains("up ≠ down"))
        .expect(&table);
    let n: usize = line.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!(n >= differ.len(), "{line}");
}
