//! Periodic orbits by shooting and continuation (docs/model.md §10),
//! checked against independent brute-force runs: the folds of the
//! jump-hysteresis preset against up/down sweeps, the period doublings of the
//! error-amplitude study against simulations on either side, and bad starts.

use gearscope::bifurcation::{Direction, SweepControl, SweepSpec, sweep};
use gearscope::orbit::floquet::flip_test;
use gearscope::orbit::{
    Continuation, ContinuationError, ContinuationSettings, PresetFamily, ShootingOptions,
    SpecialKind, continuation, find_orbit,
};
use gearscope::preset::Preset;
use gearscope::simulate::{Control, SimulationSettings, simulate};

use crate::common;
use common::{command, gearscope, ok, refused};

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
fn a_start_inside_the_bounds_follows_the_fold_back_past_it() {
    // From the middle of the bistable band (770 rpm) toward 1000 rpm: the
    // branch folds back at 828.5 rpm; with [from, to] alone it ends when it
    // comes back to 770, with the wider bounds it goes on through the
    // second fold (708.0 rpm) to the end.
    let p = Preset::builtin("jump-hysteresis").unwrap();
    let family = PresetFamily::new(&p, "operating.speed_rpm").unwrap();
    let s = ContinuationSettings {
        from: 770.0,
        to: 1000.0,
        ..ContinuationSettings::default()
    };
    let narrow = continuation(&family, &s, None).unwrap();
    let folds = special(&narrow, SpecialKind::Fold);
    assert_eq!(folds.len(), 1, "{:?}", narrow.special);
    assert!(narrow.branches[0].end.contains("the start of the range"));
    let wide = ContinuationSettings {
        bounds: Some([600.0, 1000.0]),
        ..s.clone()
    };
    let c = continuation(&family, &wide, None).unwrap();
    let mut folds = special(&c, SpecialKind::Fold);
    folds.sort_by(f64::total_cmp);
    assert_eq!(folds.len(), 2, "{:?}", c.special);
    // the CLI's 600 → 1000 run finds them at 708.0267 and 828.4583 rpm
    assert!((folds[0] - 708.0267).abs() < 1e-3, "{folds:?}");
    assert!((folds[1] - 828.4583).abs() < 1e-3, "{folds:?}");
    let end = &c.branches[0].end;
    assert!(
        end.contains("= 1000") && end.contains("[600, 1000]"),
        "{end}"
    );
    // bounds must be finite
    let bad = ContinuationSettings {
        bounds: Some([f64::NAN, 1000.0]),
        ..s
    };
    match continuation(&family, &bad, None) {
        Err(ContinuationError::Setting { field, .. }) => assert_eq!(field, "bounds"),
        other => panic!("{other:?}"),
    }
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
    let sw = sweep(&preset, &spec, &SweepControl::default()).unwrap();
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
    sim.regime.evidence.period
}

#[test]
fn error_amplitude_period_doubling_cascade() {
    let key = "dimensionless.fe";
    let (preset, family, c) = run("study-error-amplitude", key, 0.03, 0.135);
    // The cascade: follow the deepest doubled branch back to the start.
    let chain: Vec<(usize, f64)> = main_cascade(&c).iter().map(|q| (q.0, q.1)).collect();
    eprintln!("cascade (period, PD value): {chain:?}");
    assert!(chain.len() >= 4, "cascade too short: {chain:?}");
    let values: Vec<f64> = chain.iter().map(|c| c.1).collect();
    let intervals: Vec<f64> = values.windows(2).map(|w| w[1] - w[0]).collect();
    let ratios: Vec<f64> = intervals.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!("intervals {intervals:?}\nratios {ratios:?} (Feigenbaum δ = 4.669)");
    // Grazing points of the cascade's branches between its doublings: each
    // changes the smooth piece of the map, so the ratios need not be monotone.
    let grazing: Vec<(usize, f64)> = c
        .special
        .iter()
        .filter(|q| q.kind == SpecialKind::Grazing && q.value > values[0])
        .filter(|q| q.value < *values.last().unwrap())
        .map(|q| (q.period, q.value))
        .collect();
    eprintln!("grazing inside the cascade (period, value): {grazing:?}");
    assert!(intervals.iter().all(|d| *d > 0.0), "{intervals:?}");
    assert!(
        ratios.iter().all(|r| *r > 1.5),
        "intervals do not shrink: {ratios:?}"
    );
    let last = *ratios.last().unwrap();
    assert!((last - 4.669).abs() < 0.3 * 4.669, "last ratio {last}");

    // The first three doublings: located to 1e-6 (independent Newton solves
    // on either side give test functions of opposite sign) and confirmed by
    // brute-force simulations on either side, at a fifth of the next interval
    // (at most 4e-3: closer to a PD brute force needs ever longer records).
    let opts = ShootingOptions::default();
    for (i, &(period, value)) in chain.iter().take(3).enumerate() {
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
        let eps = (0.2 * intervals[i]).min(4e-3);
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
    // Every branch ends on an end of the range or says where and why.
    for b in &c.branches {
        let last = b.points.last().unwrap().value;
        let on_end = (last - 0.03).abs() < 1e-14 || (last - 0.135).abs() < 1e-14;
        assert!(
            (b.end.starts_with("reached ") && on_end)
                || b.end.starts_with(&format!("stopped at {key} = {last}: "))
                || b.end.starts_with("rejoined the period-")
                || b.end.starts_with("the branch closed on itself"),
            "branch {} ends at {last}: {}",
            b.index,
            b.end
        );
    }
}

/// The PDs of the main cascade (the core's [`cascade`]): `(period before,
/// PD value, branch of that period)`.
fn main_cascade(c: &Continuation) -> Vec<(usize, f64, usize)> {
    let k = gearscope::orbit::cascade(c);
    k.steps
        .iter()
        .map(|s| (s.period, s.value, s.branch))
        .collect()
}

/// Period of a brute-force simulation at `key = value` from `y0`: long
/// enough a transient (200 orbit periods beyond the preset's) and record
/// (4 repeats of `2·period`) to tell `period` from `2·period`.
fn brute_period_from(
    preset: &Preset,
    key: &str,
    value: f64,
    y0: [f64; 2],
    period: usize,
) -> Option<usize> {
    let mut p = preset.clone();
    p.set_f64(key, value).unwrap();
    let model = gearscope::physical::Model::from_preset(&p).unwrap();
    let mut s = SimulationSettings::from_preset(&p);
    s.initial = Some(y0);
    s.max_period = 2 * period;
    s.transient_periods += 200 * period;
    s.recorded_periods = s.recorded_periods.max(8 * period + 16);
    let sim = simulate(&model.params, &s, &Control::default()).unwrap();
    if sim.regime.evidence.period.is_none() {
        eprintln!(
            "brute force at {key} = {value} from {y0:?}: {}",
            sim.regime.reason
        );
    }
    sim.regime.evidence.period
}

/// Issue 20: the default preset's cascade in f_e is continued by multiple
/// shooting to period ≥ 64 without a corrector failure inside the range
/// (single shooting stopped the period-32 branch at 0.1351 with |μ| = 1e4),
/// and each PD of the main cascade is confirmed by brute force on both
/// sides: near the branch's orbit, 30 % of the way to the neighbouring PD,
/// the motion has period p below and 2p above.
#[test]
fn default_cascade_reaches_period_64_and_every_pd_is_confirmed_by_brute_force() {
    let key = "operating.error_amplitude";
    let (preset, family, c) = run("default", key, 0.02, 0.14);
    for b in &c.branches {
        let last = b.points.last().unwrap().value;
        let on_end = (last - 0.14).abs() < 1e-14 || (last - 0.02).abs() < 1e-14;
        assert!(
            (b.end.starts_with("reached ") && on_end)
                || b.end.starts_with("rejoined the period-")
                || b.end.starts_with("the branch closed on itself"),
            "branch {} (period {}) ends at {last}: {}",
            b.index,
            b.period,
            b.end
        );
    }
    let chain = main_cascade(&c);
    let periods: Vec<usize> = chain.iter().map(|q| q.0).collect();
    eprintln!("main cascade (period, PD): {chain:?}");
    assert!(*periods.last().unwrap() >= 64, "{periods:?}");
    let values: Vec<f64> = chain.iter().map(|q| q.1).collect();
    let intervals: Vec<f64> = values.windows(2).map(|w| w[1] - w[0]).collect();
    let ratios: Vec<f64> = intervals.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!("interval ratios {ratios:?} (Feigenbaum δ = 4.669)");
    // After the last grazing inside the cascade the ratios settle to δ.
    for r in &ratios[ratios.len() - 3..] {
        assert!((r - 4.669).abs() < 0.05 * 4.669, "{ratios:?}");
    }
    let opts = ShootingOptions::default();
    multiple_shooting_holds_where_single_shooting_stalls(&c, &family, &opts);
    for (k, &(period, value, branch)) in chain.iter().enumerate() {
        // Independent Newton solves on either side: det(M + I) changes sign.
        let sp = c
            .special
            .iter()
            .find(|s| s.kind == SpecialKind::PeriodDoubling && s.value == value)
            .unwrap();
        let prev = if k == 0 { 0.02 } else { values[k - 1] };
        let next = values
            .get(k + 1)
            .copied()
            .unwrap_or(value + (value - prev) / 4.669);
        let h = 1e-3 * (value - prev).min(next - value);
        let side = |v: f64| {
            let o = find_orbit(&family.params(v).unwrap(), sp.y, period, &opts, None).unwrap();
            flip_test(o.monodromy)
        };
        assert!(side(value - h) * side(value + h) < 0.0, "PD {k} at {value}");
        // Brute force from near the period-p orbit of the branch.
        let near = |v: f64| {
            let b = &c.branches[branch];
            let q = b
                .points
                .iter()
                .min_by(|a, b| (a.value - v).abs().total_cmp(&(b.value - v).abs()))
                .unwrap();
            [q.y[0] + 1e-4, q.y[1]]
        };
        let (below, above) = (value - 0.3 * (value - prev), value + 0.3 * (next - value));
        let pb = brute_period_from(&preset, key, below, near(below), period);
        let pa = brute_period_from(&preset, key, above, near(above), period);
        eprintln!(
            "PD {period}→{} at {value}: brute force {pb:?} at {below}, {pa:?} at {above}",
            2 * period
        );
        assert_eq!(pb, Some(period), "below PD {k} ({value})");
        assert_eq!(pa, Some(2 * period), "above PD {k} ({value})");
    }
}

/// The period-32 orbit at the end of the range (|μ| ~ 10⁵): refined by
/// multiple shooting to the tolerance, its monodromy obeys Liouville's
/// formula (det M = e^{−2ζc·pT}, from the segments' determinants), every
/// mesh period of it is one period of an independent integration from the
/// previous point (the single-shooting residual there, the integration error
/// of P^32 amplified by |μ|, is printed beside the segments' residual).
fn multiple_shooting_holds_where_single_shooting_stalls(
    c: &Continuation,
    family: &PresetFamily,
    opts: &ShootingOptions,
) {
    let b = c.branches.iter().find(|b| b.period == 32).unwrap();
    let q = b.points.last().unwrap();
    let p = family.params(q.value).unwrap();
    let o = find_orbit(&p, q.y, 32, opts, None).unwrap();
    let mu = o.floquet.multipliers[0][0].hypot(o.floquet.multipliers[0][1]);
    eprintln!(
        "period 32 at {}: |μ| = {mu:.3e}, {} segments, residual {:.1e}",
        q.value,
        o.segments.count(),
        o.residual
    );
    assert!(mu > 1e3 && o.segments.count() > 1 && o.residual <= 1e-10);
    let liouville = (-2.0 * p.zeta * p.c * 32.0 * p.period()).exp();
    let det = o.floquet.multipliers[0][0] * o.floquet.multipliers[1][0];
    assert!((det / liouville - 1.0).abs() < 1e-6, "{det} vs {liouville}");
    let mut y = o.y;
    for (k, next) in o.points.iter().enumerate() {
        let one = gearscope::orbit::stroboscopic_map(&p, y, 1, opts, None).unwrap();
        let gap = (one.y[0] - next[0]).abs().max((one.y[1] - next[1]).abs());
        assert!(gap < 1e-8, "period {k}: {gap:e}");
        y = *next;
    }
    let whole = gearscope::orbit::stroboscopic_map(&p, o.y, 32, opts, None).unwrap();
    eprintln!(
        "residual of P^32(y) − y at the orbit: {:.1e} (multiple shooting: {:.1e})",
        gearscope::orbit::shooting::residual(o.y, whole.y),
        o.residual
    );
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
    let o = command()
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
    let csv = ok(&o);
    assert!(csv.starts_with("branch,period,value,x,v,mu1_re"));
    assert_eq!(csv.matches(",LP").count(), 2, "{csv}");
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(
        svg.contains("<svg") && svg.contains("LP1"),
        "labels missing"
    );
    for (args, needle) in [
        (vec!["--period", "200"], "--period = 200"),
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
        refused(&gearscope(&all), &[needle]);
    }
}

#[test]
fn period_two_start_on_a_period_one_orbit_is_continued_at_period_one() {
    let p = Preset::builtin("jump-hysteresis").unwrap();
    let family = PresetFamily::new(&p, "dimensionless.omega").unwrap();
    let s = ContinuationSettings {
        from: 0.6,
        to: 1.0,
        period: 2,
        ..ContinuationSettings::default()
    };
    let c = continuation(&family, &s, None).unwrap();
    let note = c.note.clone().unwrap_or_default();
    assert_eq!(c.start_period, 1, "{note}");
    assert!(note.contains("minimal period 1"), "{note}");
    assert_eq!(c.branches[0].period, 1);
    // The folds of P are folds (μ = +1 of P), not period doublings of a
    // period-2 orbit (μ² = +1 of P²), and the branch goes on through them.
    let folds = special(&c, SpecialKind::Fold);
    assert_eq!(folds.len(), 2, "{:?}", c.special);
    assert!(special(&c, SpecialKind::PeriodDoubling).is_empty());
    assert!(
        c.branches[0].end.starts_with("reached"),
        "{}",
        c.branches[0].end
    );
    // A genuine period-1 start keeps its period and has no note.
    let c1 = continuation(&family, &ContinuationSettings { period: 1, ..s }, None).unwrap();
    assert_eq!((c1.start_period, c1.note.as_deref()), (1, None));
    let folds1 = special(&c1, SpecialKind::Fold);
    for (a, b) in folds.iter().zip(&folds1) {
        assert!((a - b).abs() < 1e-7, "{folds:?} vs {folds1:?}");
    }
}

#[test]
fn branches_end_exactly_on_the_range_end_or_say_where_they_stopped() {
    let p = Preset::builtin("jump-hysteresis").unwrap();
    let family = PresetFamily::new(&p, "dimensionless.omega").unwrap();
    for (from, to) in [(0.6, 1.0), (1.0, 0.6), (1.1, 1.4)] {
        let s = ContinuationSettings {
            from,
            to,
            ..ContinuationSettings::default()
        };
        let c = continuation(&family, &s, None).unwrap();
        let b = &c.branches[0];
        let last = b.points.last().unwrap().value;
        assert!(
            (last - to).abs() <= 1e-12 * to,
            "{from} → {to}: last {last}, {}",
            b.end
        );
        assert!(
            b.end
                .starts_with(&format!("reached dimensionless.omega = {to}")),
            "{}",
            b.end
        );
    }
    // A bound on the points: the reason says where and why.
    let s = ContinuationSettings {
        from: 0.6,
        to: 1.0,
        max_points: 5,
        ..ContinuationSettings::default()
    };
    let c = continuation(&family, &s, None).unwrap();
    let b = &c.branches[0];
    let last = b.points.last().unwrap().value;
    assert!(
        b.end
            .starts_with(&format!("stopped at dimensionless.omega = {last}:"))
            && b.end.contains("5 points"),
        "{}",
        b.end
    );
}

#[test]
fn cli_continue_names_the_key_its_kind_and_the_continuable_keys() {
    for (key, kind) in [
        ("operating.nope", "is not a preset key"),
        (
            "mesh.hertz",
            "it is a choice (one of yang-sun, source, point)",
        ),
        (
            "mesh.slices",
            "it is an integer key (an integer in [1, 2000])",
        ),
        ("driver.teeth", "it is an integer key"),
        ("solver.rtol", "it is a solver setting"),
    ] {
        let o = gearscope(&["continue", "--param", key, "--from", "1", "--to", "2"]);
        let err = refused(&o, &[key, kind]);
        assert!(
            err.contains("keys that can be continued: driver.module_mm")
                && err.contains("operating.speed_rpm")
                && err.contains("dimensionless.omega")
                && !err.contains("mesh.slices,")
                && !err.contains("NaN"),
            "{key}: {err}"
        );
    }
    let o = gearscope(&[
        "continue",
        "--param",
        "operating.speed_rpm",
        "--from",
        "-5",
        "--to",
        "100",
    ]);
    refused(&o, &["--from", "operating.speed_rpm = -5", "(0, 1e5] rpm"]);
    let o = gearscope(&[
        "continue",
        "--param",
        "dimensionless.fe",
        "--from",
        "0.1",
        "--to",
        "2000",
    ]);
    refused(&o, &["--to", "[0, 1000]"]);
    // A run without special points says so instead of an empty heading.
    let o = gearscope(&[
        "continue",
        "--preset",
        "jump-hysteresis",
        "--param",
        "dimensionless.omega",
        "--from",
        "1.45",
        "--to",
        "1.5",
    ]);
    let out = ok(&o);
    assert!(
        out.contains("no special points") && !out.contains("special points:"),
        "{out}"
    );
    assert!(out.contains("1 branch, 0 special points"), "{out}");
}

/// Grazing: located where an exact extremum of x (a zero of v, found by the
/// solver's root finder, not sampled) equals β_b, so the location does not
/// depend on the continuation step, and the crossing counts on either side
/// differ in independent shooting runs.
#[test]
fn grazing_is_where_an_extremum_touches_the_contact_for_any_step() {
    use gearscope::orbit::turning::{crossings, turning_points};
    let p = Preset::builtin("jump-hysteresis").unwrap();
    let family = PresetFamily::new(&p, "dimensionless.omega").unwrap();
    let grazings = |ds_max: f64| {
        let s = ContinuationSettings {
            from: 0.6,
            to: 1.45,
            ds: 0.01f64.min(ds_max),
            ds_max,
            ..ContinuationSettings::default()
        };
        let c = continuation(&family, &s, None).unwrap();
        let mut g: Vec<(f64, [f64; 2])> = c
            .special
            .iter()
            .filter(|q| q.kind == SpecialKind::Grazing)
            .map(|q| (q.value, q.y))
            .collect();
        g.sort_by(|a, b| a.0.total_cmp(&b.0));
        g
    };
    let base = grazings(0.02);
    assert_eq!(base.len(), 2, "{base:?}");
    for ds_max in [0.05, 0.007] {
        let other = grazings(ds_max);
        assert_eq!(other.len(), base.len(), "ds_max {ds_max}: {other:?}");
        for (a, b) in base.iter().zip(&other) {
            assert!(
                (a.0 - b.0).abs() < 1e-6,
                "ds_max {ds_max}: {} vs {}",
                a.0,
                b.0
            );
        }
    }
    let opts = ShootingOptions::default();
    for &(value, y) in &base {
        let params = family.params(value).unwrap();
        let beta = params.backlash;
        let o = find_orbit(&params, y, 1, &opts, None).unwrap();
        let tp = turning_points(&params, o.y, 1, &opts, None).unwrap();
        let touch = tp
            .iter()
            .map(|q| (q[1].abs() - beta).abs())
            .fold(f64::INFINITY, f64::min);
        eprintln!("grazing at ω = {value}: min |x_extremum| − β_b = {touch:.2e}");
        assert!(
            touch < 1e-8,
            "no extremum on ±β_b at the grazing {value}: {tp:?}"
        );
        // Either side: the orbit's contact pattern differs.
        let side = |v: f64| {
            let q = family.params(v).unwrap();
            let o = find_orbit(&q, y, 1, &opts, None).unwrap();
            let tp = turning_points(&q, o.y, 1, &opts, None).unwrap();
            (crossings(&tp, beta), o.crossings)
        };
        let (below, above) = (side(value - 1e-4), side(value + 1e-4));
        assert_ne!(below.0, above.0, "grazing {value}");
        // The solver's own located crossings agree away from the grazing.
        assert_eq!((below.0, above.0), (below.1, above.1), "grazing {value}");
    }
}
