//! Curves of bifurcations in two parameters (docs/model.md §10) against
//! independent references: a PD curve's points against one-parameter
//! continuations at the same y and brute-force runs on either side; the
//! fold curve of jump-hysteresis and its cusp against continuations across
//! it; the multipliers against Liouville's determinant; the empty NS answer.

use gearscope_core::orbit::curves::{Codim2Kind, CurveError, CurveSet, CurveSpec, curves};
use gearscope_core::orbit::{ContinuationSettings, PresetFamily, SpecialKind, continuation};
use gearscope_core::preset::Preset;
use gearscope_core::simulate::{Control, SimulationSettings, simulate};

fn run(preset: &Preset, spec: &CurveSpec) -> CurveSet {
    curves(preset, spec, &Default::default()).unwrap()
}

/// The special points of `kind` of a one-parameter continuation of `key`
/// over `[from, to]` on `preset` with `other = value`, periods ≤ `max_period`.
fn one_parameter(
    preset: &Preset,
    key: &str,
    [from, to]: [f64; 2],
    (other, value): (&str, f64),
    kind: SpecialKind,
    max_period: usize,
) -> Vec<(usize, f64)> {
    let family = PresetFamily::new(preset, key)
        .unwrap()
        .rebased(other, value)
        .unwrap();
    let settings = ContinuationSettings {
        from,
        to,
        max_period,
        switch_branches: max_period > 1,
        ..ContinuationSettings::default()
    };
    let c = continuation(&family, &settings, None).unwrap();
    c.special
        .iter()
        .filter(|s| s.kind == kind)
        .map(|s| (s.period, s.value))
        .collect()
}

/// The period of the settled response (`None` when not periodic).
fn brute_force_period(preset: &Preset, sets: &[(&str, f64)]) -> Option<usize> {
    let mut p = preset.clone();
    for (k, v) in sets {
        p.set_f64(k, *v).unwrap();
    }
    let params = gearscope_core::model::Model::from_preset(&p)
        .unwrap()
        .params;
    let settings = SimulationSettings {
        transient_periods: 2000,
        recorded_periods: 256,
        ..SimulationSettings::default()
    };
    let sim = simulate(&params, &settings, &Control::default()).unwrap();
    sim.regime.evidence.period
}

fn det(p: &gearscope_core::dimensionless::DimensionlessParams, period: usize) -> f64 {
    (-2.0 * p.zeta * p.c * p.period() * period as f64).exp()
}

#[test]
fn pd_curve_points_are_the_one_parameter_pds_at_their_y() {
    // Default preset, physical keys: the period-1 flip of the error
    // amplitude (near 0.04-0.06) continued in the worm speed.
    let preset = Preset::builtin("default").unwrap();
    let (x, y) = ("operating.error_amplitude", "operating.speed_rpm");
    let mut spec = CurveSpec::new(x, [0.02, 0.14], y, [900.0, 1100.0]);
    spec.kinds = vec![SpecialKind::PeriodDoubling];
    spec.seeds = 1;
    spec.max_period = 1;
    let set = run(&preset, &spec);
    let curve = set
        .curves
        .iter()
        .find(|c| c.kind == SpecialKind::PeriodDoubling && c.period == 1)
        .unwrap_or_else(|| panic!("no period-1 PD curve: {:?}", set.notes));
    assert!(curve.points.len() >= 8, "{} points", curve.points.len());
    // Points away from the seed line (y = 1000): a quarter and three quarters along.
    for frac in [0.25, 0.75] {
        let q = &curve.points[(frac * (curve.points.len() - 1) as f64) as usize];
        let pds = one_parameter(
            &preset,
            x,
            [0.02, 0.14],
            (y, q.y),
            SpecialKind::PeriodDoubling,
            1,
        );
        let nearest = pds
            .iter()
            .filter(|(p, _)| *p == 1)
            .map(|(_, v)| *v)
            .min_by(|a, b| (a - q.x).abs().total_cmp(&(b - q.x).abs()))
            .unwrap_or_else(|| panic!("no PD at {y} = {}", q.y));
        assert!(
            (nearest - q.x).abs() <= 1e-6 * q.x.abs(),
            "curve point ({}, {}) vs the continuation's PD {nearest}",
            q.x,
            q.y
        );
        // Brute force on either side: period 1 below the flip, 2 above.
        let below = brute_force_period(&preset, &[(x, q.x * 0.97), (y, q.y)]);
        let above = brute_force_period(&preset, &[(x, q.x * 1.03), (y, q.y)]);
        assert_eq!((below, above), (Some(1), Some(2)), "around {}", q.x);
    }
}

#[test]
fn curve_multipliers_are_minus_one_and_obey_liouville() {
    let preset = Preset::builtin("default").unwrap();
    let (x, y) = ("operating.error_amplitude", "operating.speed_rpm");
    let mut spec = CurveSpec::new(x, [0.02, 0.14], y, [900.0, 1100.0]);
    spec.kinds = vec![SpecialKind::PeriodDoubling];
    spec.seeds = 1;
    spec.max_period = 2;
    let set = run(&preset, &spec);
    assert!(!set.curves.is_empty(), "{:?}", set.notes);
    for c in &set.curves {
        for q in &c.points {
            let params = PresetFamily::new(&preset, x)
                .unwrap()
                .rebased(y, q.y)
                .unwrap()
                .params(q.x)
                .unwrap();
            let [m0, m1] = q.multipliers;
            // Real pair, one of them −1 (the defining condition) ...
            let flip = if (m0[0] + 1.0).abs() < (m1[0] + 1.0).abs() {
                m0
            } else {
                m1
            };
            let other = if flip == m0 { m1 } else { m0 };
            assert!(m0[1] == 0.0 && m1[1] == 0.0, "{:?}", q.multipliers);
            assert!(
                (flip[0] + 1.0).abs() < 1e-6,
                "{:?} at {}",
                q.multipliers,
                q.x
            );
            // ... and the product is det M = e^{−2ζc·pT} (trace identity).
            let d = det(&params, c.period);
            assert!(
                (flip[0] * other[0] - d).abs() < 1e-6 * d.max(1e-3),
                "μ0 μ1 = {} vs det {d}",
                flip[0] * other[0]
            );
        }
    }
}

#[test]
fn jump_hysteresis_folds_meet_in_a_cusp() {
    let preset = Preset::builtin("jump-hysteresis").unwrap();
    let (x, y) = ("dimensionless.fe", "dimensionless.omega");
    let mut spec = CurveSpec::new(x, [0.002, 0.08], y, [0.6, 1.0]);
    spec.kinds = vec![SpecialKind::Fold];
    let set = run(&preset, &spec);
    let folds: Vec<_> = set
        .curves
        .iter()
        .filter(|c| c.kind == SpecialKind::Fold && c.period == 1)
        .collect();
    assert_eq!(
        folds.len(),
        1,
        "the two folds are one curve: {:?}",
        set.notes
    );
    let curve = folds[0];
    let cusps: Vec<_> = set
        .codim2
        .iter()
        .filter(|q| q.kind == Codim2Kind::Cusp)
        .collect();
    assert_eq!(cusps.len(), 1, "{:?}", set.codim2);
    let cusp = cusps[0];
    // The cusp is the tip of the fold curve: its smallest f_e.
    let tip = curve
        .points
        .iter()
        .map(|q| q.x)
        .fold(f64::INFINITY, f64::min);
    assert!(
        cusp.x <= tip + 1e-9 && tip - cusp.x < 2e-3,
        "cusp {} tip {tip}",
        cusp.x
    );
    // Across it: two folds in ω above the cusp's f_e, none below.
    let above = one_parameter(
        &preset,
        y,
        [0.6, 1.0],
        (x, cusp.x * 1.3),
        SpecialKind::Fold,
        1,
    );
    let below = one_parameter(
        &preset,
        y,
        [0.6, 1.0],
        (x, cusp.x * 0.7),
        SpecialKind::Fold,
        1,
    );
    assert_eq!(above.len(), 2, "{above:?}");
    assert!(below.is_empty(), "{below:?}");
    // Both folds above lie on the curve (its points bracket them in ω at that f_e).
    let fe = cusp.x * 1.3;
    for (_, w) in above {
        let on = curve.points.windows(2).any(|s| {
            let (a, b) = (&s[0], &s[1]);
            if (a.x - fe) * (b.x - fe) > 0.0 || a.x == b.x {
                return false;
            }
            let t = (fe - a.x) / (b.x - a.x);
            (a.y + t * (b.y - a.y) - w).abs() < 2e-3
        });
        assert!(on, "fold at omega = {w} is not on the curve");
    }
}

#[test]
fn ns_request_is_empty_with_the_determinant() {
    let preset = Preset::builtin("jump-hysteresis").unwrap();
    let (x, y) = ("dimensionless.fe", "dimensionless.omega");
    let mut spec = CurveSpec::new(x, [0.002, 0.08], y, [0.6, 1.0]);
    spec.kinds = vec![SpecialKind::NeimarkSacker];
    let set = run(&preset, &spec);
    assert!(set.curves.is_empty());
    assert_eq!(set.solver_steps, 0);
    // det M = e^{−2ζc·T} of period 1, largest at the largest ω (shortest
    // mesh period T = 2π/ω); ζ and c do not depend on f_e.
    let family = PresetFamily::new(&preset, y).unwrap();
    let d = [0.6, 1.0]
        .map(|w| det(&family.params(w).unwrap(), 1))
        .into_iter()
        .fold(0.0, f64::max);
    assert!((d - (-2.0 * 0.05 * std::f64::consts::TAU).exp()).abs() < 1e-12);
    let text = gearscope_core::numfmt::sig(d, 4);
    assert!(
        set.notes
            .iter()
            .any(|n| n.contains("no Neimark–Sacker") && n.contains(&text)),
        "det {text}: {:?}",
        set.notes
    );
}

#[test]
fn bad_requests_name_the_flag_and_key() {
    let preset = Preset::builtin("jump-hysteresis").unwrap();
    let go = |x: &str, xr: [f64; 2], y: &str, yr: [f64; 2]| {
        curves(&preset, &CurveSpec::new(x, xr, y, yr), &Default::default()).unwrap_err()
    };
    let e = go(
        "dimensionless.fe",
        [0.01, 0.02],
        "dimensionless.fe",
        [0.6, 1.0],
    );
    assert!(matches!(e, CurveError::SameKey { .. }), "{e}");
    let e = go(
        "dimensionless.fe",
        [0.01, 0.01],
        "dimensionless.omega",
        [0.6, 1.0],
    );
    assert!(
        e.to_string().contains("--x-range") && e.to_string().contains("empty"),
        "{e}"
    );
    // jump-hysteresis fixes k1 = 0 in its [dimensionless] table.
    let e = go(
        "stiffness.k1",
        [0.0, 0.1],
        "dimensionless.omega",
        [0.6, 1.0],
    );
    let text = e.to_string();
    assert!(
        text.contains("--x") && text.contains("stiffness.k1"),
        "{text}"
    );
    let e = go(
        "dimensionless.omega",
        [0.6, 1.0],
        "operating.speed_rpm",
        [500.0, 900.0],
    );
    assert!(
        matches!(e, CurveError::SameParameter { .. } | CurveError::Key { .. }),
        "{e}"
    );
}
