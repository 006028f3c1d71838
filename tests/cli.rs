//! End-to-end tests of the command-line contract: exit codes, one-line errors
//! for bad presets and bad `--set` values, the JSON keys others script against.

use std::io::Write;
use std::process::Stdio;

use crate::common;
use common::{command, gearscope, json, refused, stderr};

/// Fast solver settings for CLI tests (the contract, not the numerics).
const FAST: [&str; 6] = [
    "--set",
    "solver.transient_periods=50",
    "--set",
    "solver.recorded_periods=64",
    "--set",
    "solver.rtol=1e-7",
];

#[test]
fn simulate_json_has_the_contract_keys() {
    let mut args = vec!["simulate", "--format", "json"];
    args.extend(FAST);
    let v = json(&args);
    for k in ["zeta", "c", "k1", "phi", "fn", "fe", "omega", "backlash"] {
        assert!(v["dimensionless"][k].is_number(), "dimensionless.{k}");
    }
    let kind = v["regime"]["kind"].as_str().unwrap();
    assert!(["periodic", "quasi-periodic", "chaotic", "unresolved"].contains(&kind));
    for k in ["period", "lyapunov", "lyapunov_sum", "zero_one_k", "impact"] {
        assert!(v["regime"].get(k).is_some(), "regime.{k}");
    }
    let impact = v["regime"]["impact"].as_str().unwrap();
    assert!(["none", "single-sided", "double-sided"].contains(&impact));
    assert_eq!(v["poincare"].as_array().unwrap().len(), 64);
    assert_eq!(v["poincare"][0].as_array().unwrap().len(), 2);
    for k in ["tau", "x", "v"] {
        assert!(!v["trace"][k].as_array().unwrap().is_empty(), "trace.{k}");
    }
    assert!(v["spectrum"]["frequency"].as_array().unwrap().len() > 10);
    assert_eq!(
        v["spectrum"]["frequency"].as_array().unwrap().len(),
        v["spectrum"]["amplitude"].as_array().unwrap().len()
    );
    for k in ["steps", "rejected_steps", "rhs_evaluations", "events"] {
        assert!(v["stats"][k].as_u64().is_some(), "stats.{k}");
    }
    // λ1 + λ2 = −2ζc, the trace identity, holds on whatever regime this is.
    let sum = v["regime"]["lyapunov_sum"].as_f64().unwrap();
    let zeta = v["dimensionless"]["zeta"].as_f64().unwrap();
    let c = v["dimensionless"]["c"].as_f64().unwrap();
    assert!(
        (sum + 2.0 * zeta * c).abs() < 1e-6 * (2.0 * zeta * c),
        "{sum}"
    );
}

#[test]
fn set_reaches_keys_the_file_leaves_out() {
    let mut args = vec![
        "simulate",
        "--format",
        "json",
        "--set",
        "dimensionless.omega=1.25",
        "--set",
        "operating.speed_rpm=3400",
    ];
    args.extend(FAST);
    let v = json(&args);
    assert_eq!(v["dimensionless"]["omega"].as_f64(), Some(1.25));
}

#[test]
fn bad_set_values_are_refused_with_the_allowed_range() {
    let o = gearscope(&["simulate", "--set", "operating.damping_ratio=-1"]);
    refused(&o, &["operating.damping_ratio", "-1", "[0, 2]"]);
    let o = gearscope(&["simulate", "--set", "operating.damping_ratio=nan"]);
    refused(&o, &["operating.damping_ratio", "nan"]);
    let o = gearscope(&["simulate", "--set", "operating.speed=3"]);
    refused(
        &o,
        &["unknown key 'operating.speed'", "operating.speed_rpm"],
    );
    let o = gearscope(&["simulate", "--set", "driver.teeth=-3"]);
    refused(&o, &["driver.teeth", "-3", "integer"]);
    let o = gearscope(&["simulate", "--set", "mesh.hertz=magic"]);
    refused(&o, &["mesh.hertz", "yang-sun", "point"]);
    let o = gearscope(&["simulate", "--set", "speed"]);
    refused(&o, &["KEY=VALUE"]);
}

#[test]
fn bad_preset_files_name_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let good = String::from_utf8(gearscope(&["presets", "show", "default"]).stdout).unwrap();
    let cases = [
        (
            "syntax.toml",
            good.replace("[operating]", "[operating"),
            vec!["syntax.toml:"],
            "[operating",
        ),
        (
            "unknown.toml",
            good.replace("torque_nm =", "torque_mn ="),
            vec!["unknown.toml:", "torque_mn"],
            "torque_mn =",
        ),
        (
            "type.toml",
            good.replace("speed_rpm = 1000.0", "speed_rpm = \"fast\""),
            vec!["type.toml:", "operating.speed_rpm"],
            "speed_rpm = \"fast\"",
        ),
        (
            "range.toml",
            good.replace("poisson_ratio = 0.4", "poisson_ratio = 0.7"),
            vec![
                "range.toml:",
                "materials.peek-450g.poisson_ratio = 0.7",
                "(0, 0.5)",
            ],
            "poisson_ratio = 0.7",
        ),
        (
            "nan.toml",
            good.replace("backlash_mm = 0.5", "backlash_mm = nan"),
            vec!["nan.toml:", "operating.backlash_mm = nan"],
            "backlash_mm = nan",
        ),
        (
            "material.toml",
            good.replace("material = \"steel\"", "material = \"brass\""),
            vec!["material.toml:", "driver.material", "brass"],
            "material = \"brass\"",
        ),
    ];
    for (name, text, needles, offending) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, &text).unwrap();
        let o = gearscope(&["simulate", "--preset", path.to_str().unwrap()]);
        refused(&o, &needles);
        // The line number is the line of the offending key.
        let err = stderr(&o);
        let line: usize = err
            .split(&format!("{name}:"))
            .nth(1)
            .and_then(|s| s.split(':').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no line number in {err}"));
        let lines: Vec<usize> = text
            .lines()
            .enumerate()
            .filter(|(_, l)| l.contains(offending))
            .map(|(i, _)| i + 1)
            .collect();
        assert_eq!(lines.len(), 1, "{name}: the offending text is on one line");
        assert_eq!(line, lines[0], "{name}: {err}");
    }
    let o = gearscope(&["simulate", "--preset", "no-such-preset"]);
    refused(&o, &["no-such-preset", "default"]);
}

#[test]
fn presets_list_and_show() {
    // Built-ins, then the saved presets of the config folder, then the lessons.
    let cfg = tempfile::tempdir().unwrap();
    std::fs::create_dir(cfg.path().join("presets")).unwrap();
    let text = gearscope::preset::Preset::builtin_text("period-2")
        .unwrap()
        .replace("description = \"", "description = \"my copy: ");
    std::fs::write(cfg.path().join("presets/mine.toml"), &text).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .arg("presets")
        .env("GEARSCOPE_CONFIG_DIR", cfg.path())
        .output()
        .unwrap();
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.starts_with("presets:\n  default "), "{out}");
    let mine = out.lines().find(|l| l.starts_with("  mine ")).expect(&out);
    assert!(
        mine.contains("my copy: ") && mine.ends_with("(saved)"),
        "{mine}"
    );
    let lessons = out.split("lessons:\n").nth(1).expect(&out);
    assert!(lessons.starts_with("  linear-to-chaos "), "{out}");
    // A false claim fails the check with a table row and exit 1.
    std::fs::write(
        cfg.path().join("wrong.toml"),
        text.replace("period = 2", "period = 4"),
    )
    .unwrap();
    let o = gearscope(&[
        "presets",
        "check",
        cfg.path().join("wrong.toml").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout).into_owned();
    let row = table
        .lines()
        .find(|l| l.contains(" period "))
        .expect(&table);
    assert!(
        row.contains("MISMATCH") && row.split_whitespace().nth(3) == Some("2"),
        "{row}"
    );
    assert!(
        stderr(&o).contains("1 of 3 claims do not hold"),
        "{}",
        stderr(&o)
    );
    let o = gearscope(&["presets", "show", "default"]);
    assert!(o.status.success());
    assert!(String::from_utf8(o.stdout).unwrap().contains("[operating]"));
    refused(&gearscope(&["presets", "show", "nope"]), &["nope"]);
}

#[test]
fn bifurcate_json_contract() {
    let mut args = vec![
        "bifurcate",
        "--param",
        "dimensionless.omega",
        "--from",
        "0.8",
        "--to",
        "1.2",
        "--steps",
        "3",
        "--direction",
        "both",
        "--preset",
        "jump-hysteresis",
        "--format",
        "json",
    ];
    args.extend(FAST);
    let v = json(&args);
    assert_eq!(v["param"], "dimensionless.omega");
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 6);
    assert_eq!(pts[0]["direction"], "up");
    assert_eq!(pts[5]["direction"], "down");
    assert_eq!(pts[3]["value"].as_f64(), Some(1.2));
    assert!(pts[0]["regime"]["kind"].is_string());
    assert_eq!(pts[0]["poincare_x"].as_array().unwrap().len(), 64);
    let o = gearscope(&[
        "bifurcate",
        "--param",
        "pair.kind",
        "--from",
        "0",
        "--to",
        "1",
    ]);
    refused(&o, &["pair.kind"]);
    let o = gearscope(&[
        "bifurcate",
        "--param",
        "operating.damping_ratio",
        "--from",
        "0",
        "--to",
        "5",
    ]);
    refused(&o, &["operating.damping_ratio", "[0, 2]"]);
}

#[test]
fn closed_pipe_is_not_an_error() {
    let mut args = vec!["simulate", "--format", "csv"];
    args.extend(FAST);
    let mut child = command()
        .args(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before anything is written
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

#[test]
fn output_file_and_svg_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sim.json");
    let svg = dir.path().join("sim.svg");
    let mut args = vec![
        "simulate".to_string(),
        "--format".into(),
        "json".into(),
        "--output".into(),
        out.display().to_string(),
        "--svg".into(),
        svg.display().to_string(),
    ];
    args.extend(FAST.iter().map(|s| s.to_string()));
    let o = command().args(&args).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert!(v["regime"].is_object());
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.starts_with("<svg") || s.starts_with("<?xml"));
    assert!(s.contains("Poincaré"));
    let _ = std::io::stdout().flush();
}

/// `--png` writes the same figure as `--svg`, rendered: twice the SVG's size,
/// text drawn (dark pixels in the title strip), mode 0644 under umask 022.
#[cfg(feature = "png")]
#[test]
fn png_is_the_svg_rendered_with_its_text() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("sim.svg");
    let png = dir.path().join("sim.png");
    let (svg_s, png_s) = (svg.to_str().unwrap(), png.to_str().unwrap());
    let cmd = format!(
        "umask 022; exec '{}' simulate {} --svg '{svg_s}' --png '{png_s}'",
        env!("CARGO_BIN_EXE_gearscope"),
        FAST.join(" ")
    );
    let o = std::process::Command::new("sh")
        .args(["-c", &cmd])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    let size = |attr: &str| -> u32 {
        let at = text.find(&format!(" {attr}=\"")).unwrap() + attr.len() + 3;
        let end = at + text[at..].find('"').unwrap();
        text[at..end].parse::<f64>().unwrap().ceil() as u32
    };
    let bytes = std::fs::read(&png).unwrap();
    let p = resvg::tiny_skia::Pixmap::decode_png(&bytes).unwrap();
    assert_eq!(
        (p.width(), p.height()),
        (2 * size("width"), 2 * size("height"))
    );
    // The figure's title is the only thing in its 30 px strip.
    let dark = (0..60 * p.width())
        .map(|i| p.pixels()[i as usize])
        .filter(|c| c.alpha() > 200 && u32::from(c.red()) + u32::from(c.green()) < 160)
        .count();
    assert!(dark > 300, "{dark} dark pixels in the title strip");
    let mode = std::fs::metadata(&png).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o644, "a new PNG follows the umask 022");
    // Two outputs naming one file are refused before anything is computed.
    let mut args = vec!["simulate", "--svg", svg_s, "--png", svg_s];
    args.extend(FAST);
    refused(&gearscope(&args), &["--svg and --png name the same file"]);
}

#[test]
fn bad_geometry_gets_a_clear_error() {
    let cases: [(&str, &[&str]); 7] = [
        ("driven.teeth=-3", &["driven.teeth = -3", "[1, 10000]"]),
        ("driven.teeth=10", &["driven.teeth = 10", "undercut"]),
        (
            "driven.helix_angle_deg=90",
            &["driven.helix_angle_deg = 90", "[0, 90)"],
        ),
        (
            "driven.face_width_mm=0",
            &["driven.face_width_mm = 0", "(0, 10000]"],
        ),
        (
            "driven.bore_radius_mm=4.5",
            &["driven.bore_radius_mm = 4.5", "root radius"],
        ),
        (
            "tooth_form.addendum_coefficient=0.5",
            &["contact_ratio", ">= 1"],
        ),
        (
            "operating.torque_nm=0",
            &["operating.torque_nm = 0", "(0, 10000]"],
        ),
    ];
    for (set, needles) in cases {
        for cmd in ["stiffness", "simulate"] {
            let o = gearscope(&[cmd, "--set", set]);
            refused(&o, needles);
            assert!(!stderr(&o).contains("NaN"));
        }
    }
}

#[test]
fn the_preset_s_tooth_model_reaches_the_stiffness_and_the_flag_overrides_it() {
    let km = |args: &[&str]| {
        let mut a = vec!["stiffness", "--no-convergence", "--format", "json"];
        a.extend(["--set", "mesh.positions=64", "--set", "mesh.slices=8"]);
        a.extend(args);
        let v = json(&a);
        v["km"].as_f64().unwrap()
    };
    let block = km(&["--set", "mesh.tooth_model=block"]);
    let fillet = km(&[]);
    assert_eq!(km(&["--set", "mesh.tooth_model=fillet"]), fillet);
    // The real tooth is stiffer than the block (docs/model.md §11) and the
    // key, the flag and the two together agree.
    assert!(fillet > 1.05 * block, "fillet {fillet} vs block {block}");
    assert_eq!(km(&["--tooth-model", "fillet"]), fillet);
    let back = ["--set", "mesh.tooth_model=fillet", "--tooth-model", "block"];
    assert_eq!(km(&back), block);
    let o = gearscope(&["simulate", "--set", "mesh.tooth_model=real"]);
    refused(&o, &["mesh.tooth_model", "real", "block", "fillet"]);
}

#[test]
fn stiffness_json_has_the_contract_keys() {
    let v = json(&["stiffness", "--format", "json"]);
    let km = v["km"].as_f64().unwrap();
    assert!(km > 1e5 && km < 1e7, "k_m = {km} N/m");
    assert!(v["k1"].as_f64().unwrap() > 0.0 && v["k1"].as_f64().unwrap() < 1.0);
    assert!(v["phi"].is_number());
    assert!(v["harmonics"].as_array().unwrap().len() >= 4);
    let eps = v["contact_ratio"].as_f64().unwrap();
    assert!((1.8..1.86).contains(&eps), "ε = {eps}");
    assert!(v["single_tooth"].as_f64().unwrap() < v["double_tooth"].as_f64().unwrap());
    for k in ["c_prime", "c_gamma_alpha", "c_gamma_beta"] {
        assert!(v["iso6336"][k].as_f64().unwrap() > 0.0, "iso6336.{k}");
    }
    for k in ["slices", "positions"] {
        assert!(v["settings"][k].as_u64().unwrap() > 0, "settings.{k}");
    }
    assert_eq!(v["settings"]["hertz"], "yang-sun");
    let curve = v["curve"].as_array().unwrap();
    assert_eq!(
        curve.len() as u64,
        v["settings"]["positions"].as_u64().unwrap()
    );
    let row = &curve[0];
    assert!(row["position"].is_number() && row["k"].is_number());
    let pair = &row["pairs"][0];
    for k in [
        "radius_1",
        "radius_2",
        "hertz",
        "bending_1",
        "shear_1",
        "axial_1",
        "foundation_1",
        "bending_2",
        "shear_2",
        "axial_2",
        "foundation_2",
    ] {
        assert!(pair[k].as_f64().unwrap() > 0.0, "pairs[0].{k}");
    }
    // Every curve point sums its pairs.
    for row in curve {
        let sum: f64 = row["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["k"].as_f64().unwrap())
            .sum();
        assert!((sum - row["k"].as_f64().unwrap()).abs() <= 1e-9 * sum);
    }
    assert!(
        v["convergence"]["km_relative_change"]
            .as_f64()
            .unwrap()
            .abs()
            < 1e-3
    );
}

#[test]
fn argument_and_output_errors_are_one_line_exit_2() {
    let o = gearscope(&["simulate", "--format", "xml"]);
    refused(&o, &["xml", "table, csv, json"]);
    let o = gearscope(&["simulate", "--bogus"]);
    refused(&o, &["--bogus"]);
    let o = gearscope(&[
        "bifurcate",
        "--param",
        "operating.error_amplitude",
        "--from",
        "0",
        "--to",
        "0.3",
        "--steps",
        "-5",
    ]);
    refused(&o, &["--steps = -5", "[2, 100000]"]);
    let o = gearscope(&[
        "bifurcate",
        "--param",
        "operating.error_amplitude",
        "--from",
        "0",
        "--to",
        "0.3",
        "--steps",
        "100000000",
    ]);
    refused(&o, &["--steps = 100000000", "[2, 100000]"]);
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let o = gearscope(&["simulate", "--output", d]);
    refused(&o, &["--output", "is a directory"]);
    assert!(
        o.stdout.is_empty(),
        "nothing computed or printed before the error"
    );
    let missing = dir.path().join("no/such/dir/x.svg");
    let o = gearscope(&["simulate", "--svg", missing.to_str().unwrap()]);
    refused(&o, &["--svg", "does not exist"]);
    assert!(o.stdout.is_empty());
    let o = gearscope(&["simulate", "--data", "poincare"]);
    refused(&o, &["--format csv"]);
    let o = gearscope(&["--version"]);
    assert!(o.status.success());
}

#[test]
fn saved_presets_open_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let presets = dir.path().join("presets");
    std::fs::create_dir_all(&presets).unwrap();
    let text = String::from_utf8(gearscope(&["presets", "show", "default"]).stdout)
        .unwrap()
        .replace("speed_rpm = 1000.0", "speed_rpm = 2500.0");
    std::fs::write(presets.join("mine.toml"), text).unwrap();
    let mut args = vec!["simulate", "--preset", "mine", "--format", "json"];
    args.extend(FAST);
    let o = command()
        .args(&args)
        .env("GEARSCOPE_CONFIG_DIR", dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // 2.5× the default speed gives 2.5× the default ω (calibrated to 0.85 at 1000 rpm).
    let omega = v["dimensionless"]["omega"].as_f64().unwrap();
    assert!((omega - 2.5 * 0.85).abs() < 0.01, "ω = {omega}");
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "the studies take minutes in a debug build; run cargo test --release"
)]
fn reproduce_writes_the_report_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("repro");
    std::fs::create_dir_all(&out).unwrap();
    let o = gearscope(&["reproduce", "--quick", "--output", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let md = std::fs::read_to_string(out.join("REPRODUCTION.md")).unwrap();
    assert!(
        md.contains("## Claims") && md.contains("| 2.2 |"),
        "claims table"
    );
    for study in [
        "study-clearance",
        "study-error-amplitude",
        "study-speed",
        "study-damping",
    ] {
        let svg =
            std::fs::read_to_string(out.join("figures").join(format!("{study}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{study}.svg");
    }
}

/// `stiffness --no-convergence --format json` with `args`: k_m, and whether
/// one of the warnings contains `needle`.
fn km_and_warning(args: &[&str], needle: &str) -> (f64, bool) {
    let mut a = vec!["stiffness", "--no-convergence", "--format", "json"];
    a.extend(args);
    let v = json(&a);
    let warned = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().contains(needle));
    (v["km"].as_f64().unwrap(), warned)
}

/// The effective width warns outside the faces and bores it was fitted over
/// (5–20 normal modules), not inside, and a narrow face keeps k_m below the
/// full-face bound.
#[test]
fn effective_width_warns_outside_its_fit() {
    let run = |sets: &[&str]| {
        let args: Vec<&str> = sets.iter().flat_map(|s| ["--set", s]).collect();
        km_and_warning(&args, "its law was fitted")
    };
    assert!(!run(&[]).1);
    let (narrow, warned) = run(&["driven.face_width_mm=0.3"]);
    assert!(warned);
    let (full, _) = run(&["driven.face_width_mm=0.3", "mesh.load_width=full-face"]);
    assert!(
        narrow > 0.0 && narrow < full,
        "{narrow} vs full-face {full}"
    );
    assert!(run(&["driven.bore_radius_mm=3.9", "driven.teeth=60"]).0 > 0.0);
    assert!(run(&["driven.teeth=80", "driven.bore_radius_mm=7"]).1);
}

/// A loaded-width choice on a parallel pair is said to have no effect (the
/// line contact is sliced), and k_m is indeed unchanged.
#[test]
fn load_width_on_a_parallel_pair_is_flagged() {
    let km = |extra: &[&str]| {
        let mut args = vec!["--preset", "spur-steel-20-20"];
        args.extend(extra);
        km_and_warning(&args, "no effect on a parallel pair")
    };
    let (base, warned) = km(&[]);
    assert!(!warned);
    let (full, warned) = km(&["--set", "mesh.load_width=full-face"]);
    assert!(warned);
    assert_eq!(base, full);
}
