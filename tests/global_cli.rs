//! `gearscope curves` and `gearscope basins` (issue 20) as a user runs
//! them: the JSON they write (checked against the numbers' own meaning,
//! e.g. a fold curve's multiplier +1, fractions that sum to 1), the SVG,
//! the NS answer with its determinant, and bad input named by key.

use std::process::Command;

fn gearscope(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = gearscope(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The error text of a refused command (exit code 2).
fn refused(args: &[&str]) -> String {
    let out = gearscope(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

const JUMP: [&str; 10] = [
    "curves",
    "--preset",
    "jump-hysteresis",
    "--x",
    "dimensionless.fe",
    "--x-range",
    "0.002:0.08",
    "--y",
    "dimensionless.omega",
    "--y-range",
];

#[test]
fn curves_json_has_the_fold_curve_with_its_cusp_and_an_svg() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("curves.svg");
    let mut args = JUMP.to_vec();
    let svg_s = svg.to_str().unwrap();
    args.extend([
        "0.6:1.0", "--kinds", "lp,ns", "--format", "json", "--svg", svg_s,
    ]);
    let v = json(&args);
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 1, "{v}");
    let c = &curves[0];
    assert_eq!(
        (c["kind"].as_str(), c["period"].as_u64()),
        (Some("LP"), Some(1))
    );
    for p in c["points"].as_array().unwrap() {
        let m = p["multipliers"].as_array().unwrap();
        let re: Vec<f64> = m.iter().map(|z| z[0].as_f64().unwrap()).collect();
        let near_one = re
            .iter()
            .map(|r| (r - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(near_one < 1e-6, "{p}");
        let (x, y) = (p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap());
        assert!(
            (0.002 - 1e-12..=0.08 + 1e-12).contains(&x) && (0.6 - 1e-12..=1.0 + 1e-12).contains(&y)
        );
    }
    let cusps: Vec<_> = v["codim2"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|q| q["kind"] == "cusp")
        .collect();
    assert_eq!(cusps.len(), 1, "{}", v["codim2"]);
    let notes = v["notes"].to_string();
    assert!(
        notes.contains("no Neimark–Sacker curve") && notes.contains("0.5335"),
        "{notes}"
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") || text.starts_with("<?xml"),
        "{}",
        &text[..40]
    );
    assert!(text.contains("LP period 1"));
}

#[test]
fn curves_refuse_bad_keys_and_ranges_by_name() {
    let mut same = JUMP.to_vec();
    same[6] = "0.01:0.02";
    same[8] = "dimensionless.fe";
    same.push("0.01:0.03");
    let e = refused(&same);
    assert!(e.contains("--x and --y are both dimensionless.fe"), "{e}");
    let mut empty = JUMP.to_vec();
    empty[6] = "0.02:0.02";
    empty.push("0.6:1.0");
    let e = refused(&empty);
    assert!(e.contains("--x-range") && e.contains("empty"), "{e}");
    // jump-hysteresis's [dimensionless] table fixes k1: stiffness.k1 cannot move it.
    let mut over = JUMP.to_vec();
    over[4] = "stiffness.k1";
    over[6] = "0.0:0.2";
    over.push("0.6:1.0");
    let e = refused(&over);
    assert!(e.contains("stiffness.k1") && e.contains("k1"), "{e}");
    let mut budget = JUMP.to_vec();
    budget.extend(["0.6:1.0", "--set", "solver.max_steps=1000"]);
    let e = refused(&budget);
    assert!(
        e.contains("solver.max_steps") && e.contains("--max-points"),
        "{e}"
    );
}

const BASINS: [&str; 9] = [
    "basins",
    "--preset",
    "jump-hysteresis",
    "--set",
    "dimensionless.omega=0.78",
    "--x0",
    "0.5:1.5:16",
    "--v0",
    "-0.6:0.6:16",
];

#[test]
fn basins_json_fractions_sum_to_one_and_csv_has_every_cell() {
    let mut args = BASINS.to_vec();
    args.extend(["--format", "json"]);
    let v = json(&args);
    let atts = v["attractors"].as_array().unwrap();
    assert_eq!(atts.len(), 2, "{v}");
    let total: f64 = atts
        .iter()
        .map(|a| a["fraction"].as_f64().unwrap())
        .sum::<f64>()
        + v["unsettled"]["fraction"].as_f64().unwrap()
        + v["diverged"]["fraction"].as_f64().unwrap();
    assert!((total - 1.0).abs() < 1e-12);
    let labels = v["labels"].as_array().unwrap();
    assert_eq!(labels.len(), 16);
    for (i, a) in atts.iter().enumerate() {
        let n = labels
            .iter()
            .flat_map(|r| r.as_array().unwrap())
            .filter(|l| l.as_i64() == Some(i as i64))
            .count();
        assert_eq!(Some(n as u64), a["count"].as_u64());
        assert_eq!(a["period"].as_u64(), Some(1));
    }
    let mut args = BASINS.to_vec();
    args.extend(["--format", "csv"]);
    let out = gearscope(&args);
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).lines().count(),
        1 + 256
    );
}

#[test]
fn basins_along_a_parameter_and_refusals() {
    let args = [
        "basins",
        "--preset",
        "jump-hysteresis",
        "--x0",
        "0.5:1.5:8",
        "--v0",
        "-0.6:0.6:8",
        "--param",
        "dimensionless.omega",
        "--values",
        "0.66:0.9:3",
        "--format",
        "json",
    ];
    let v = json(&args);
    let steps = v["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 3);
    let counts: Vec<usize> = steps
        .iter()
        .map(|s| s["attractors"].as_array().unwrap().len())
        .collect();
    assert_eq!(counts, [1, 2, 1], "{v}");
    let mut bad = BASINS.to_vec();
    bad[6] = "0.5:1.5:0";
    let e = refused(&bad);
    assert!(e.contains("--x0"), "{e}");
    let mut bad = BASINS.to_vec();
    bad.extend(["--max-periods", "5"]);
    assert!(refused(&bad).contains("--max-periods = 5"));
    let mut bad = BASINS.to_vec();
    bad.extend(["--set", "solver.max_steps=1000"]);
    let e = refused(&bad);
    assert!(e.contains("solver.max_steps"), "{e}");
}
