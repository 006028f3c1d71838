//! The cases of issue 10 (reliability) against the real binary: bounded
//! stiffness work, output paths that are never clobbered, errors that name
//! what the user set, strict `--set` values, the work budget, `--help` to a
//! full disk.

use std::process::Command;
use std::time::{Duration, Instant};

mod common;
use common::{command, gearscope, json, stderr};

const FAST: [&str; 4] = [
    "--set",
    "solver.transient_periods=20",
    "--set",
    "solver.recorded_periods=16",
];

/// `gearscope ARGS` is refused: exit 2, one line, every needle present, no
/// control character but the newline.
fn refused(args: &[&str], needles: &[&str]) -> String {
    common::refused(&gearscope(args), needles)
}

#[test]
fn degenerate_tooth_ends_with_an_error_instead_of_hanging() {
    let start = Instant::now();
    let args = [
        "stiffness",
        "--preset",
        "spur-steel-20-20",
        "--set",
        "driver.pressure_angle_deg=36",
        "--set",
        "driven.pressure_angle_deg=36",
    ];
    // The real tooth form refuses the geometry before any integral runs: at 36°
    // the standard rack's rounded tips would make neighbouring fillets overlap.
    let err = refused(&args, &["driven.pressure_angle_deg = 36", "fillets"]);
    assert!(
        start.elapsed() < Duration::from_secs(120),
        "bounded: {:?} {err}",
        start.elapsed()
    );
}

#[test]
fn errors_name_the_key_the_user_set() {
    let cases: [(&str, &[&str]); 5] = [
        (
            "driver.module_mm=50",
            &["driver.module_mm = 50", "driven.module_mm = 0.3"],
        ),
        (
            "driven.face_width_mm=5e-324",
            &["driven.face_width_mm = 4.94066e-324", "would pass"],
        ),
        (
            "driven.module_mm=5e-324",
            &["driven.module_mm = 4.94066e-324"],
        ),
        (
            "driver.profile_shift=-1",
            &["driver.profile_shift = -1", "would pass"],
        ),
        (
            "operating.torque_nm=10000",
            &[
                "operating.torque_nm = 10000",
                "dimensionless.fn",
                "operating.torque_nm in about [",
            ],
        ),
    ];
    for (set, needles) in cases {
        let err = refused(&["simulate", "--set", set], needles);
        assert!(
            err.starts_with(&format!("gearscope: {}", set.split('=').next().unwrap())),
            "{err}"
        );
    }
}

#[test]
fn listed_values_are_accepted() {
    for set in ["dimensionless.phi=6.28318", "dimensionless.c=1e-7"] {
        let mut args = vec!["simulate", "--format", "json", "--set", set];
        args.extend(FAST);
        let o = gearscope(&args);
        assert!(o.status.success(), "{set}: {}", stderr(&o));
    }
}

#[test]
fn junk_values_and_escapes_are_refused_short_and_clean() {
    let huge = format!("operating.backlash_mm={}", "1".repeat(5000));
    for set in [
        "operating.backlash_mm=0x10",
        "operating.backlash_mm=1_000",
        "operating.backlash_mm=5 # comment",
        "operating.backlash_mm=1\nw = 2",
        "operating.backlash_mm=\u{1b}[2J",
        &huge,
    ] {
        let err = refused(&["simulate", "--set", set], &["operating.backlash_mm = "]);
        assert!(err.chars().count() < 200, "{err}");
    }
}

#[test]
fn preset_file_cross_check_names_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mine.toml");
    let text = gearscope::preset::Preset::builtin_text("default")
        .unwrap()
        .replacen("module_mm = 0.3", "module_mm = 50.0", 1);
    std::fs::write(&path, &text).unwrap();
    let line = text
        .lines()
        .position(|l| l.contains("module_mm = 50"))
        .unwrap()
        + 1;
    let p = path.to_str().unwrap();
    let err = refused(&["simulate", "--preset", p], &["module_mm"]);
    assert!(
        err.starts_with(&format!("gearscope: {p}:")),
        "names the file: {err}"
    );
    // The blamed key's line: either member's module line.
    let lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("module_mm"))
        .map(|(i, _)| i + 1)
        .collect();
    assert!(lines.contains(&line));
    assert!(
        lines
            .iter()
            .any(|l| err.starts_with(&format!("gearscope: {p}:{l}: "))),
        "{err}"
    );
    // A name with escape sequences is refused, not printed raw.
    let text = gearscope::preset::Preset::builtin_text("default")
        .unwrap()
        .replacen("name = \"default\"", "name = \"x\\u001b[2Jy\"", 1);
    std::fs::write(&path, &text).unwrap();
    refused(&["simulate", "--preset", p], &["name = \"x\\e[2Jy\""]);
}

#[test]
fn output_paths_are_never_clobbered() {
    let dir = tempfile::tempdir().unwrap();
    let mut base = vec!["stiffness", "--no-convergence", "--format", "csv"];
    base.extend(["--set", "mesh.positions=16", "--set", "mesh.slices=4"]);
    // `-` is stdout.
    let mut args = base.clone();
    args.extend(["--output", "-"]);
    let o = gearscope(&args);
    assert!(o.status.success() && !o.stdout.is_empty(), "{}", stderr(&o));
    assert!(!std::path::Path::new("-").exists());
    // A character device is written, not replaced.
    let mut args = base.clone();
    args.extend(["--output", "/dev/null"]);
    assert!(gearscope(&args).status.success());
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    // A symlink and a FIFO are refused and left as they are.
    let link = dir.path().join("link");
    let target = dir.path().join("target.txt");
    std::fs::write(&target, "keep").unwrap();
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let mut args = base.clone();
    let l = link.to_str().unwrap().to_string();
    args.extend(["--output", &l]);
    refused(&args, &["symbolic link"]);
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
    let fifo = dir.path().join("fifo");
    if Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        let f = fifo.to_str().unwrap().to_string();
        let mut args = base.clone();
        args.extend(["--output", &f]);
        refused(&args, &["FIFO"]);
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
    }
    // A regular file is replaced, and no temporary file stays behind; a
    // killed writer's leftover is cleaned by the next write.
    let stale = dir.path().join(".out.csv.4194304.x1y2z3.tmp");
    std::fs::write(&stale, "half").unwrap();
    let out = dir.path().join("out.csv");
    let o = out.to_str().unwrap().to_string();
    let mut args = base.clone();
    args.extend(["--output", &o]);
    assert!(gearscope(&args).status.success());
    assert!(
        std::fs::read_to_string(&out)
            .unwrap()
            .starts_with("position")
    );
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn help_to_a_full_disk_fails() {
    let full = std::fs::File::create("/dev/full").expect("/dev/full (Linux)");
    let o = command().arg("--help").stdout(full).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let o = gearscope(&["--help"]);
    assert!(o.status.success() && !o.stdout.is_empty());
}

#[test]
fn slow_runs_are_refused_up_front_with_what_to_change() {
    let start = Instant::now();
    for set in [
        vec!["--set", "operating.speed_rpm=0.5"],
        vec![
            "--set",
            "dimensionless.omega=1e-4",
            "--set",
            "dimensionless.zeta=10",
        ],
        vec![
            "--set",
            "stiffness.km_n_per_m=1e13",
            "--set",
            "dimensionless.zeta=7.07",
            "--set",
            "operating.characteristic_length_mm=100",
        ],
    ] {
        let mut args = vec!["simulate"];
        args.extend(set);
        refused(&args, &["solver.max_steps", "≈"]);
    }
    assert!(start.elapsed() < Duration::from_secs(60));
    // Raising the budget is the documented way through (checked without
    // running: the refusal names a budget that would admit it).
    let err = refused(
        &["simulate", "--set", "operating.speed_rpm=0.5"],
        &["raise solver.max_steps to"],
    );
    assert!(err.contains("operating.speed_rpm"), "{err}");
}

#[test]
fn integer_sweep_values_are_rounded() {
    let mut args = vec![
        "bifurcate",
        "--param",
        "mesh.slices",
        "--from",
        "1",
        "--to",
        "10",
        "--steps",
        "5",
        "--format",
        "json",
        "--set",
        "mesh.positions=16",
    ];
    args.extend(FAST);
    let o = gearscope(&args);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("rounded"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let pts = v["points"].as_array().unwrap();
    assert!(
        pts.iter()
            .all(|p| p["value"].as_f64().unwrap().fract() == 0.0)
    );
}

#[test]
fn a_sweep_into_a_slow_region_is_refused_up_front() {
    let args = [
        "bifurcate",
        "--param",
        "operating.speed_rpm",
        "--from",
        "0.2",
        "--to",
        "1000",
        "--steps",
        "4",
    ];
    refused(&args, &["at operating.speed_rpm = 0.2", "solver.max_steps"]);
}

#[test]
fn stiffness_needs_only_the_geometry() {
    // The listed maximum torque gives an f_n the dynamics refuse, but the
    // stiffness of the pair at that load is well defined.
    let o = gearscope(&[
        "stiffness",
        "--no-convergence",
        "--format",
        "csv",
        "--set",
        "operating.torque_nm=10000",
        "--set",
        "mesh.positions=16",
        "--set",
        "mesh.slices=4",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Found by a hostile review: one command's two outputs, or an output and an
/// input, naming the same file are refused instead of clobbering each other.
#[test]
fn outputs_never_clobber_each_other_or_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("same.svg");
    let svg = svg.to_str().unwrap();
    let mut args = vec!["simulate", "--output", svg, "--svg", svg];
    args.extend(FAST);
    refused(&args, &["--output and --svg name the same file"]);
    assert!(!dir.path().join("same.svg").exists());
    // merge: a part given twice, and an output that is one of the parts.
    let part = dir.path().join("p0.json");
    let part = part.to_str().unwrap();
    let o = gearscope(&[
        "map",
        "--x",
        "operating.error_amplitude",
        "--x-range",
        "0:0.1:2",
        "--y",
        "operating.damping_ratio",
        "--y-range",
        "0.05:0.1:2",
        "--shard",
        "0/2",
        "--format",
        "json",
        "--output",
        part,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(part).unwrap();
    refused(&["merge", part, part, "--format", "json"], &["given twice"]);
    refused(
        &["merge", part, "--format", "json", "--output", part],
        &["is one of the inputs"],
    );
    assert_eq!(
        std::fs::read(part).unwrap(),
        before,
        "the part is untouched"
    );
}

/// `fe` honours `--format` and bounds its mesh spacing.
#[test]
fn fe_writes_json_and_bounds_the_mesh_spacing() {
    let v = json(&[
        "fe",
        "--preset",
        "spur-steel-20-20",
        "--radii",
        "2",
        "--format",
        "json",
    ]);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        let (fe, pem) = (r["fe_h2"].as_f64().unwrap(), r["pem"].as_f64().unwrap());
        assert!(fe > 0.0 && pem > 0.0 && fe.is_finite() && pem.is_finite());
    }
    refused(&["fe", "--h", "1e-5"], &["--h 1e-5", "[0.01, 0.5]"]);
}

/// Found by a hostile review: a preset name, a merge path or a `--param`
/// with an escape sequence was echoed raw by some messages.
#[test]
fn no_message_echoes_a_raw_escape_sequence() {
    let esc = "\u{1b}[31mred";
    let param = "dimensionless.\u{1b}[2Jomega";
    let cases: [&[&str]; 3] = [
        &["simulate", "--preset", esc],
        &["merge", esc, "--format", "json"],
        &["continue", "--param", param, "--from", "0.5", "--to", "1"],
    ];
    for args in cases {
        let o = gearscope(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            !o.stderr.contains(&0x1b),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(stderr(&o).contains("\\e["), "{args:?}: {}", stderr(&o));
    }
}

/// A key whose only parameter the preset's `[dimensionless]` table overrides
/// would give a flat sweep, map or branch: each command refuses it, naming
/// the key, the override and what to vary instead; a key that still reaches
/// the equation (the torque also sets the Hertz load) is accepted.
#[test]
fn keys_the_preset_overrides_are_refused() {
    let omega = ["--set", "dimensionless.omega=0.8"];
    let needles = [
        "operating.speed_rpm does not reach the equation",
        "omega = 0.8",
        "dimensionless.omega instead",
    ];
    let mut map = vec![
        "map",
        "--x",
        "operating.speed_rpm",
        "--x-range",
        "500:1500:4",
    ];
    map.extend(["--y", "operating.backlash_mm", "--y-range", "0.1:0.5:2"]);
    map.extend(omega);
    refused(&map, &needles);
    let mut cont = vec!["continue", "--param", "operating.speed_rpm"];
    cont.extend(["--from", "500", "--to", "1500"]);
    cont.extend(omega);
    refused(&cont, &needles);
    let sweep = [
        "bifurcate",
        "--preset",
        "jump-hysteresis",
        "--param",
        "stiffness.k1",
    ];
    let mut sweep = sweep.to_vec();
    sweep.extend(["--from", "0", "--to", "0.2", "--steps", "3"]);
    refused(&sweep, &["stiffness.k1 does not reach", "k1 = 0"]);
    let mut torque = vec!["bifurcate", "--param", "operating.torque_nm"];
    torque.extend(["--from", "0.05", "--to", "0.06", "--steps", "2"]);
    torque.extend(omega);
    torque.extend(FAST);
    assert!(gearscope(&torque).status.success());
}

/// The range a refusal offers is refined to its edges: the largest bore is
/// the root radius (4.28374 mm, printed inside it), the fewest teeth the
/// first count without undercut (16), and both ends pass.
#[test]
fn offered_ranges_reach_their_edges() {
    refused(
        &["simulate", "--set", "driven.bore_radius_mm=4.5"],
        &["driven.bore_radius_mm in about [0.01, 4.28374] would pass"],
    );
    refused(
        &["simulate", "--set", "driven.teeth=10"],
        &["driven.teeth in about [16, 10000] would pass"],
    );
    for set in ["driven.bore_radius_mm=4.28374", "driven.teeth=16"] {
        let mut a = vec!["simulate", "--set", set];
        a.extend(FAST);
        assert!(gearscope(&a).status.success(), "{set}");
    }
}
