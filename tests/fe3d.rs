//! `gearscope fe3d`: the effective width's table is the output of
//! `--fit-width` over the cached 3-D FE tables (`tests/data/fe3d/`), the
//! command's JSON, and its refusals naming the flag or key. The library's
//! 3-D check against the cached tables is tested in `fe/tests/fe3d.rs`.
//! The refits need the cargo feature `fit` (`.ci/run` builds it); without it
//! they are ignored, and a test here checks that the refit is refused by name.

/// The `gearscope` binary with `args`.
fn run(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .unwrap()
}

/// `gearscope fe3d --fit-width [extra…] --input tests/data/fe3d`: (the Rust
/// table it prints, its whole output), after checking that the table is the
/// one in load_width.rs.
fn fit_table(extra: &[&str]) -> (String, String) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fe3d");
    let mut args = vec!["fe3d", "--fit-width"];
    args.extend_from_slice(extra);
    args.extend(["--input", dir]);
    let o = run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let table: String = out
        .lines()
        .filter(|l| !l.starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/core/src/stiffness/load_width.rs"
    ))
    .unwrap();
    assert!(src.contains(&table), "{table}");
    (table, out)
}

/// `--body-model torsion` fits the same law with the body from mechanics,
/// by parts (tooth and body each against its own FE part): its output is
/// `load_width::TORSION_FIT`, and every one of the seven original hold-out
/// gears is within 6.5 % of the 3-D FE (measured −5.4 … +6.2 %).
#[test]
#[cfg_attr(
    not(feature = "fit"),
    ignore = "needs the cargo feature `fit` (--features fit)"
)]
fn fit_width_under_the_torsion_body_reproduces_its_table() {
    let (table, out) = fit_table(&["--body-model", "torsion"]);
    assert!(table.starts_with("pub const TORSION_FIT"), "{table}");
    let holdouts: Vec<&str> = out
        .lines()
        .filter(|l| l.starts_with("// holdout-"))
        .collect();
    assert_eq!(holdouts.len(), 7, "{out}");
    for l in holdouts {
        let pct: Vec<f64> = l
            .split_whitespace()
            .filter_map(|w| w.trim_end_matches(',').parse::<f64>().ok())
            .collect();
        // points, from, to: the fit's own range first.
        assert!(pct[1] > -6.5 && pct[2] < 6.5, "{l}");
    }
}

/// The coefficient table in load_width.rs is the output of `gearscope fe3d
/// --fit-width` over the cached tables, and a bad directory is named.
#[test]
#[cfg_attr(
    not(feature = "fit"),
    ignore = "needs the cargo feature `fit` (--features fit)"
)]
fn fit_width_reproduces_the_source_table() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fe3d");
    let (table, out) = fit_table(&[]);
    assert!(table.starts_with("pub const FITTED"), "{table}");
    assert!(out.contains("158 points of 22 fitted variants"), "{out}");
    let o = run(&["fe3d", "--fit-width", "--input", "/nonexistent"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--input /nonexistent"),
        "{err}"
    );
    // A bad value in a table is refused with its file, line and range; a
    // table without rows too; and the flags that do not apply.
    let bad = tempfile::tempdir().unwrap();
    for f in ["default.csv", "fit-b2.toml"] {
        std::fs::copy(format!("{dir}/{f}"), bad.path().join(f)).unwrap();
    }
    let table = std::fs::read_to_string(format!("{dir}/fit-b2.csv")).unwrap();
    let mut lines: Vec<String> = table.lines().map(String::from).collect();
    let col = lines[0]
        .split(',')
        .position(|h| h == "fe_um_per_n")
        .unwrap();
    let mut row: Vec<String> = lines[1].split(',').map(String::from).collect();
    row[col] = "-1".into();
    lines[1] = row.join(",");
    std::fs::write(bad.path().join("fit-b2.csv"), lines.join("\n")).unwrap();
    let path = bad.path().to_str().unwrap();
    let o = run(&["fe3d", "--fit-width", "--input", path]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("fit-b2.csv line 2: fe_um_per_n = -1 (allowed: > 0"),
        "{err}"
    );
    std::fs::write(bad.path().join("fit-b2.csv"), format!("{}\n", lines[0])).unwrap();
    let o = run(&["fe3d", "--fit-width", "--input", path]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("fit-b2.csv: no rows"),
        "{err}"
    );
    let o = run(&["fe3d", "--fit-width", "--input", dir, "--h", "5"]);
    assert!(!o.status.success(), "--h with --fit-width accepted");
}

/// Without the feature `fit`, `--fit-width` (a refit) is refused with the
/// feature's name, not run or crashed.
#[cfg(not(feature = "fit"))]
#[test]
fn fit_width_without_the_feature_names_it() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fe3d");
    let o = run(&["fe3d", "--fit-width", "--input", dir]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--features fit"),
        "{err}"
    );
}

/// The 3-D FE grid `stiffness` takes its band from (`stiffness::trust::GRID`)
/// is the output of `gearscope fe3d --fit-width --trust-table` over the
/// cached tables: every table, the wider grid's `grid-*` held out.
#[test]
fn trust_table_is_the_cached_grid() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fe3d");
    let o = run(&["fe3d", "--fit-width", "--trust-table", "--input", dir]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout).into_owned();
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/core/src/stiffness/trust.rs"
    ))
    .unwrap();
    assert!(src.contains(&table), "{table}");
    let rows = table.lines().filter(|l| l.contains("gear(\"")).count();
    let csvs = std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            let n = e.as_ref().unwrap().file_name().into_string().unwrap();
            n.ends_with(".csv")
        })
        .count();
    assert_eq!(rows, csvs, "{table}");
    assert!(
        table.contains("gear(\"grid-z100-bore20\", true,"),
        "{table}"
    );
    assert!(table.contains("gear(\"fit-b2\", false,"), "{table}");
}

/// `--parts-table` writes one row per cached 3-D FE point, and the PEM's
/// tooth + body over the FE's tooth + body of each gear spans the same
/// range of PEM/FE − 1 as `--fit-width` reports for the table in use (an
/// independent sum: the parts' columns against the fit's whole compliance),
/// under either body model.
#[test]
fn parts_table_has_every_point_and_the_fit_s_ranges() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/fe3d");
    let points: usize = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .map(|p| std::fs::read_to_string(p).unwrap().lines().count() - 1)
        .sum();
    for body in ["fitted", "torsion"] {
        let o = run(&[
            "fe3d",
            "--fit-width",
            "--parts-table",
            "--body-model",
            body,
            "--input",
            dir,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let table = String::from_utf8_lossy(&o.stdout).into_owned();
        let mut lines = table.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |k: &str| head.iter().position(|h| *h == k).unwrap();
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), points, "{body}");
        let (_, fit) = fit_table(&["--body-model", body]);
        let num = |r: &[&str], k: &str| r[col(k)].parse::<f64>().unwrap();
        for line in fit.lines().filter(|l| l.contains(" points: ")) {
            let name = line.split_whitespace().nth(1).unwrap();
            let errors: Vec<f64> = rows
                .iter()
                .filter(|r| r[0] == name)
                .map(|r| {
                    let pem = num(r, "pem_tooth_um_per_n") + num(r, "pem_body_um_per_n");
                    let fe = num(r, "fe_tooth_um_per_n") + num(r, "fe_body_um_per_n");
                    100.0 * (pem / fe - 1.0)
                })
                .collect();
            assert!(!errors.is_empty(), "{name}");
            let in_use = line.split("in use: ").nth(1).unwrap();
            let pct: Vec<f64> = in_use
                .split_whitespace()
                .filter_map(|w| w.parse::<f64>().ok())
                .collect();
            let lo = errors.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = errors.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert!(
                (lo - pct[0]).abs() < 0.011 && (hi - pct[1]).abs() < 0.011,
                "{line}: {lo} {hi}"
            );
        }
    }
}

/// A face narrower than the path's axial travel is refused before meshing,
/// naming the key.
#[test]
fn a_face_narrower_than_the_path_is_refused() {
    let o = run(&["fe3d", "--set", "driven.face_width_mm=0.2"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("off the face") && err.contains("driven.face_width_mm"),
        "{err}"
    );
}

/// `gearscope fe3d` writes its table as JSON (FE and both PEMs, finite and
/// positive) and refuses a layer spacing out of range, naming the flag.
#[test]
fn fe3d_command_writes_json_and_bounds_its_spacing() {
    let o = run(&[
        "fe3d",
        "--h",
        "0.24",
        "--dz",
        "1",
        "--positions",
        "1",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 1);
    for k in [
        "fe_um_per_n",
        "fe_tooth_um_per_n",
        "fe_body_um_per_n",
        "pem_um_per_n",
    ] {
        let x = rows[0][k].as_f64().unwrap();
        assert!(x.is_finite() && x > 0.0, "{k} = {x}");
    }
    assert!(v["dofs"].as_u64().unwrap() > 10_000);
    let o = run(&["fe3d", "--dz", "5"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--dz 5") && err.contains("[0.05, 1]"),
        "{err}"
    );
}
