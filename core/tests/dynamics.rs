//! Physics tests of the simulation pipeline (docs/model.md §13): the linear limit
//! against its closed form, Lyapunov exponents and the trace identity, a
//! period-doubled response, a chaotic one, and jump hysteresis in a sweep.

use approx::assert_relative_eq;
use gearscope_core::analysis::{ImpactClass, RegimeKind, zero_one_k};
use gearscope_core::bifurcation::{Direction, SweepControl, SweepSpec, sweep};
use gearscope_core::dimensionless::DimensionlessParams;
use gearscope_core::preset::Preset;
use gearscope_core::simulate::{Control, SimulationSettings, simulate};

fn params(
    zeta: f64,
    c: f64,
    k1: f64,
    fn_: f64,
    fe: f64,
    omega: f64,
    backlash: f64,
) -> DimensionlessParams {
    DimensionlessParams {
        zeta,
        c,
        k1,
        phi: 0.0,
        fn_,
        fe,
        omega,
        backlash,
    }
}

/// Amplitude and phase of the first harmonic of x over the trace, exact for a
/// sinusoid sampled uniformly over whole periods.
fn first_harmonic(tau: &[f64], x: &[f64], omega: f64) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let (mut a, mut b) = (0.0, 0.0);
    for (t, v) in tau.iter().zip(x) {
        a += (v - mean) * (omega * t).cos();
        b += (v - mean) * (omega * t).sin();
    }
    ((2.0 / n) * (a * a + b * b).sqrt(), mean)
}

#[test]
fn linear_limit_matches_the_closed_form() {
    // docs/model.md §13: c = 2, ζ = 0.05, f_n = 0.2, f_e = 0.01, ω = 1 → A ≈ 0.0098, no impact.
    let p = params(0.05, 2.0, 0.0, 0.2, 0.01, 1.0, 1.0);
    let settings = SimulationSettings {
        rtol: 1e-11,
        atol: 1e-13,
        transient_periods: 200,
        recorded_periods: 1024,
        trace_periods: 16,
        samples_per_period: 64,
        ..SimulationSettings::default()
    };
    let sim = simulate(&p, &settings, &Control::default()).unwrap();
    let (c, z, w) = (p.c, p.zeta, p.omega);
    let exact = p.fe * w * w / ((c - w * w).powi(2) + (2.0 * z * c * w).powi(2)).sqrt();
    assert_relative_eq!(exact, 0.0098058, max_relative = 1e-4);
    let (amp, mean) = first_harmonic(&sim.trace.tau, &sim.trace.x, w);
    assert_relative_eq!(amp, exact, max_relative = 1e-6);
    assert_relative_eq!(mean, p.backlash + p.fn_ / c, max_relative = 1e-9);
    assert_eq!(sim.regime.kind, RegimeKind::Periodic);
    assert_eq!(sim.regime.evidence.period, Some(1));
    assert_eq!(
        sim.regime.evidence.impact,
        ImpactClass::None,
        "A < f_n/c: no contact loss"
    );
    let [l1, l2] = sim.lyapunov_exponents.unwrap();
    assert_relative_eq!(l1, -z * c, max_relative = 0.01);
    assert_relative_eq!(l2, -z * c, max_relative = 0.01);
    assert_relative_eq!(l1 + l2, -2.0 * z * c, max_relative = 1e-8);
    // A periodic stroboscopic series is regular for the 0–1 test.
    let k = zero_one_k(&sim.poincare.iter().map(|q| q[0]).collect::<Vec<_>>()).unwrap();
    assert!(k < 0.2, "K = {k}");
}

#[test]
fn chaotic_response_is_labelled_and_keeps_the_trace_identity() {
    let p = params(0.05, 1.0, 0.2, 0.1, 0.25, 1.4, 1.0);
    let settings = SimulationSettings {
        recorded_periods: 1024,
        ..SimulationSettings::default()
    };
    let sim = simulate(&p, &settings, &Control::default()).unwrap();
    assert_eq!(
        sim.regime.kind,
        RegimeKind::Chaotic,
        "{}",
        sim.regime.reason
    );
    let [l1, l2] = sim.lyapunov_exponents.unwrap();
    assert!(l1 > 0.02, "λ1 = {l1}");
    assert_relative_eq!(l1 + l2, -2.0 * p.zeta * p.c, max_relative = 1e-6);
    let k = sim.regime.evidence.zero_one_k.unwrap();
    assert!(k > 0.8, "K = {k}");
    assert!(sim.stats.events > 0);
    assert_ne!(sim.regime.evidence.impact, ImpactClass::None);
}

#[test]
fn parametric_resonance_is_labelled_period_two() {
    // Principal parametric resonance ω ≈ 2√c with a stiffness fluctuation: a
    // subharmonic response at half the mesh frequency.
    let p = params(0.02, 1.0, 0.3, 0.1, 0.0, 2.0, 1.0);
    let sim = simulate(&p, &SimulationSettings::default(), &Control::default()).unwrap();
    assert_eq!(
        sim.regime.kind,
        RegimeKind::Periodic,
        "{}",
        sim.regime.reason
    );
    assert_eq!(sim.regime.evidence.period, Some(2));
    assert!(sim.lyapunov_exponents.unwrap()[0] < 0.0);
    // Its spectrum peaks at half the mesh frequency.
    let s = &sim.spectrum;
    let (imax, _) = s
        .amplitude
        .iter()
        .enumerate()
        .skip(1)
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    assert_relative_eq!(s.frequency[imax], 0.5, epsilon = 1e-9);
}

#[test]
fn jump_hysteresis_gives_different_up_and_down_branches() {
    // docs/model.md §13: c = 1, ζ = 0.05, f_n = 0.1, f_e = 0.05, k1 = 0; ω 0.5 → 1.5 and back.
    let mut preset = Preset::builtin("jump-hysteresis").unwrap();
    preset.set("solver.transient_periods", "200").unwrap();
    preset.set("solver.recorded_periods", "32").unwrap();
    let spec = SweepSpec {
        key: "dimensionless.omega".into(),
        from: 0.5,
        to: 1.5,
        steps: 41,
        direction: Direction::Both,
        parallel: true,
    };
    let sw = sweep(&preset, &spec, &SweepControl::default()).unwrap();
    assert_eq!(sw.points.len(), 82);
    let amplitude = |dir: Direction, value: f64| {
        let p = sw
            .points
            .iter()
            .find(|p| p.direction == dir && (p.value - value).abs() < 1e-12)
            .unwrap();
        p.poincare_x
            .iter()
            .fold(f64::NEG_INFINITY, |m, x| m.max(*x))
    };
    let vals = gearscope_core::bifurcation::values(0.5, 1.5, 41);
    let max_gap = vals
        .iter()
        .map(|&w| (amplitude(Direction::Up, w) - amplitude(Direction::Down, w)).abs())
        .fold(0.0, f64::max);
    assert!(max_gap > 0.1, "branches coincide: max difference {max_gap}");
    // Far from resonance the branches agree (a single attractor).
    assert_relative_eq!(
        amplitude(Direction::Up, 0.5),
        amplitude(Direction::Down, 0.5),
        max_relative = 1e-5
    );
    // Contact loss on the resonant branch.
    assert!(
        sw.points
            .iter()
            .any(|p| p.regime.evidence.impact != ImpactClass::None && p.direction == Direction::Up)
    );
}

#[test]
fn cancellation_stops_a_run() {
    let flag = std::sync::atomic::AtomicBool::new(true);
    let p = params(0.05, 1.0, 0.2, 0.1, 0.25, 1.4, 1.0);
    let err = simulate(
        &p,
        &SimulationSettings::default(),
        &Control {
            cancel: Some(&flag),
            ..Control::default()
        },
    )
    .unwrap_err();
    assert!(err.is_cancelled());
}

#[test]
fn bad_parameters_are_refused_not_nan() {
    let p = params(0.05, 1.0, 0.2, 0.1, f64::NAN, 1.4, 1.0);
    let e = simulate(&p, &SimulationSettings::default(), &Control::default()).unwrap_err();
    assert!(e.to_string().contains("dimensionless.fe = NaN"), "{e}");
    let p = params(0.05, 1.0, 0.2, 0.1, 0.1, -1.0, 1.0);
    let e = simulate(&p, &SimulationSettings::default(), &Control::default()).unwrap_err();
    assert!(e.to_string().contains("omega"), "{e}");
}
