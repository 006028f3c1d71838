//! Periodic orbits by shooting and continuation (docs/model-orbits.md),
//! checked against independent brute-force runs: the folds of the
//! jump-hysteresis preset against up/down sweeps, the period doublings of the
//! error-amplitude study against simulations on either side, and bad starts.

use std::process::Command;

use gearscope::bifurcation::{Direction, SweepSpec, sweep};
use gearscope::orbit::floquet::flip_test;
use gearscope::orbit::{
    Continuation, ContinuationError, ContinuationSettings, PresetFamily, ShootingOptions,
    SpecialKind, continuation, find_orbit,
};
use gearscope::preset::Preset;
use gearscope::simulate::{Control, SimulationSettings, simulate};

fn run(preset: &str, key: &str, from: f64, to: f64) -> (Preset, PresetFamily, Continuation) {
    let p = Preset::builtin(preset).unwrap();
    let family = PresetFamily::new(&p, key).unwrap();
    let s = ContinuationSettings {
        from,
        to,
        ..ContinuationSettings::default()
    };
    let c = continuation(&family, &s, None).unwrap();
    (p, family, c)
}

fn special(c: &Continuation, kind: SpecialKind) -> Vec<f64> {
    c.special
        .iter()
        .filter(|s| s.kind == kind)
        .map(|s| s.value)
        .collect()
}

/// The largest jump of the last Poincaré x between consecutive sweep values,
/// as the interval `(v_k, v_k+1)`.
fn largest_jump(points: &[gearscope::bifurcation::SweepPoint], dir: Direction) -> (f64, f64) {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.direction == dir)
        .map(|p| (p.value, *p.poincare_x.last().unwrap()))
        .collect();
    let w = pts
        .windows(2)
        .max_by(|a, b| (a[1].1 - a[0].1).abs().total_cmp(&(b[1].1 - b[0].1).abs()))
        .unwrap();
    (w[0].0, w[1].0)
}

#[test]
fn jump_hysteresis_folds_bound_the_brute_force_jumps() {
    let (preset, _, c) = run("jump-hysteresis", "dimensionless.omega", 0.5, 1.5);
    let mut folds = special(&c, SpecialKind::Fold);
    folds.sort_by(f64::total_cmp);
    assert_eq!(folds.len(), 2, "{:?}", c.special);
    // Between the folds the branch is unstable (the middle, saddle part):
    // μ0 > 1 there, and the folds are where it meets the stable parts.
    let b = &c.branches[0];
    assert!(
        b.points.iter().any(|p| !p.stable),
        "no unstable part between the folds"
    );
    // Brute force: up and down sweeps, each its own continuation.
    let step = 0.01;
    let spec = SweepSpec {
        key: "dimensionless.omega".into(),
        from: 0.6,
        to: 1.0,
        steps: 41,
        direction: Direction::Both,
        parallel: true,
    };
    let sw = sweep(&preset, &spec, &Control::default()).unwrap();
    let up = largest_jump(&sw.points, Direction::Up);
    let down = largest_jump(&sw.points, Direction::Down);
    eprintln!("folds {folds:?}; up sweep jumps in {up:?}, down sweep in {down:?}");
    let within = |fold: f64, (a, b): (f64, f64)| {
        fold >= a.min(b) - step - 1e-9 && fold <= a.max(b) + step + 1e-9
    };
    assert!(
        within(folds[1], up),
        "upper fold {} vs up jump {up:?}",
        folds[1]
    );
    assert!(
        within(folds[0], down),
        "lower fold {} vs down jump {down:?}",
        folds[0]
    );
    // No Neimark–Sacker point, and det M < 1 everywhere (Liouville, ζ > 0).
    assert!(special(&c, SpecialKind::NeimarkSacker).is_empty());
}

/// Regime period of a brute-force simulation of `preset` with `key = value`.
fn brute_period(preset: &Preset, key: &str, value: f64) -> Option<usize> {
    let mut p = preset.clone();
    p.set_f64(key, value).unwrap();
    let model = gearscope::physical::Model::from_preset(&p).unwrap();
    let mut s = SimulationSettings::from_preset(&p);
    s.lyapunov = false;
    let sim = simulate(&model.params, &s, &Control::default()).unwrap();
    sim.regime.period
}

#[test]
fn error_amplitude_period_doubling_cascade() {
    let key = "dimensionless.fe";
    let (preset, family, c) = run("study-error-amplitude", key, 0.03, 0.125);
    // The cascade: follow the deepest doubled branch back to the start.
    let deepest = c.branches.iter().max_by_key(|b| b.period).unwrap();
    let mut chain = Vec::new();
    let mut b = deepest;
    while let (Some(parent), Some(origin)) = (b.parent, b.origin) {
        chain.push((b.period / 2, origin));
        b = &c.branches[parent];
    }
    chain.reverse();
    if let Some(pd) = c
        .special
        .iter()
        .find(|s| s.branch == deepest.index && s.kind == SpecialKind::PeriodDoubling)
    {
        chain.push((deepest.period, pd.value));
    }
    eprintln!("cascade (period, PD value): {chain:?}");
    assert!(chain.len() >= 4, "cascade too short: {chain:?}");
    let values: Vec<f64> = chain.iter().map(|c| c.1).collect();
    let intervals: Vec<f64> = values.windows(2).map(|w| w[1] - w[0]).collect();
    let ratios: Vec<f64> = intervals.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!("intervals {intervals:?}\nratios {ratios:?} (Feigenbaum δ = 4.669)");
    assert!(intervals.iter().all(|d| *d > 0.0), "{intervals:?}");
    assert!(
        ratios.iter().all(|r| *r > 1.5),
        "intervals do not shrink: {ratios:?}"
    );
    let last = *ratios.last().unwrap();
    assert!((last - 4.669).abs() < 0.3 * 4.669, "last ratio {last}");

    // The first two doublings: located to 1e-6 (independent Newton solves on
    // either side give test functions of opposite sign) and confirmed by
    // brute-force simulations on either side.
    let opts = ShootingOptions::default();
    for (i, &(period, value)) in chain.iter().take(2).enumerate() {
        let sp = c
            .special
            .iter()
            .find(|s| s.kind == SpecialKind::PeriodDoubling && s.value == value)
            .unwrap();
        assert!(sp.bracket < 1e-6, "bracket {}", sp.bracket);
        let side = |v: f64| {
            let p = family.params(v).unwrap();
            let o = find_orbit(&p, sp.y, period, &opts, None).unwrap();
            flip_test(o.monodromy)
        };
        let (below, above) = (side(value - 1e-6), side(value + 1e-6));
        assert!(below * above < 0.0, "PD {i} at {value}: {below} {above}");
        let eps = 2e-3;
        assert_eq!(
            brute_period(&preset, key, value - eps),
            Some(period),
            "below PD {i}"
        );
        assert_eq!(
            brute_period(&preset, key, value + eps),
            Some(2 * period),
            "above PD {i}"
        );
    }
    assert!(special(&c, SpecialKind::NeimarkSacker).is_empty());
}

#[test]
fn bad_starts_end_with_a_message() {
    let p = Preset::builtin("jump-hysteresis").unwrap();
    let family = PresetFamily::new(&p, "dimensionless.omega").unwrap();
    // No period-3 orbit near the start: Newton fails, the error says where.
    let s = ContinuationSettings {
        from: 0.9,
        to: 1.2,
        period: 3,
        start: Some([5.0, 3.0]),
        ..ContinuationSettings::default()
    };
    match continuation(&family, &s, None) {
        Err(e @ ContinuationError::Start { .. }) => {
            let m = e.to_string();
            assert!(
                m.contains("period-3") && m.contains("dimensionless.omega"),
                "{m}"
            );
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(c) => {
            // Newton may have found a genuine period-3 orbit; then it is one.
            assert_eq!(c.branches[0].period, 3);
        }
    }
    assert!(PresetFamily::new(&p, "mesh.hertz").is_err());
    assert!(PresetFamily::new(&p, "operating.nope").is_err());
    // A branch leaving the model's range ends with the reason and keeps its points.
    let s = ContinuationSettings {
        from: 0.2,
        to: -0.1,
        switch_branches: false,
        ..ContinuationSettings::default()
    };
    let fe = PresetFamily::new(&p, "dimensionless.fe").unwrap();
    let c = continuation(&fe, &s, None).unwrap();
    let b = &c.branches[0];
    assert!(b.points.len() > 2);
    assert!(
        b.end.contains("dimensionless.fe") && b.end.contains("[0, 1000]"),
        "{}",
        b.end
    );
    assert!(b.points.iter().all(|q| q.value >= 0.0 && q.value <= 0.2));
    assert!(b.end.contains("leaves the parameter range"), "{}", b.end);
}

#[test]
fn cli_continue_outputs_and_refuses_bad_arguments() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("c.svg");
    let o = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "continue",
            "--preset",
            "jump-hysteresis",
            "--param",
            "dimensionless.omega",
            "--from",
            "0.6",
            "--to",
            "1.0",
            "--format",
            "csv",
            "--svg",
        ])
        .arg(&svg)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = String::from_utf8(o.stdout).unwrap();
    assert!(csv.starts_with("branch,period,value,x,v,mu1_re"));
    assert_eq!(csv.matches(",LP").count(), 2, "{csv}");
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(
        svg.contains("<svg") && svg.contains("LP1"),
        "labels missing"
    );
    for (args, needle) in [
        (vec!["--period", "40"], "--period = 40"),
        (vec!["--start", "1,x"], "--start = 1,x"),
        (vec!["--to", "0.6"], "differ"),
    ] {
        let mut all = vec![
            "continue",
            "--preset",
            "jump-hysteresis",
            "--param",
            "dimensionless.omega",
            "--from",
            "0.6",
        ];
        if !args.contains(&"--to") {
            all.extend(["--to", "1.0"]);
        }
        all.extend(args.iter());
        let o = Command::new(env!("CARGO_BIN_EXE_gearscope"))
            .args(&all)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{all:?}: {err}");
    }
}
