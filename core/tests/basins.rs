//! Basins of attraction (docs/model.md §11) against independent references:
//! the two coexisting period-1 attractors of jump-hysteresis inside its
//! hysteresis band (fixed points of an independent integration of the map,
//! every sampled initial condition's label confirmed by a long brute-force
//! run from it), one attractor outside the band, fractions that sum to 1
//! and converge under grid refinement, and the attractors continued across
//! both folds.

use gearscope_core::basins::{AttractorKind, BasinResult, BasinSpec, basins, basins_along};
use gearscope_core::dimensionless::DimensionlessParams;
use gearscope_core::orbit::{PresetFamily, ShootingOptions, stroboscopic_map};
use gearscope_core::preset::Preset;
use gearscope_core::simulate::{Control, SimulationSettings, simulate};

/// Jump-hysteresis with ω set; its folds in ω are at 0.70803 and 0.82846
/// (tests/orbits.rs, `continue`).
fn family() -> PresetFamily {
    let p = Preset::builtin("jump-hysteresis").unwrap();
    PresetFamily::new(&p, "dimensionless.omega").unwrap()
}

fn params(omega: f64) -> DimensionlessParams {
    family().params(omega).unwrap()
}

fn grid(n: usize) -> BasinSpec {
    BasinSpec::new((0.5, 1.5, n), (-0.6, 0.6, n))
}

fn sum(r: &BasinResult) -> f64 {
    r.attractors.iter().map(|a| a.fraction).sum::<f64>()
        + r.unsettled.fraction
        + r.diverged.fraction
}

/// The last stroboscopic point of a long brute-force run from `y0`.
fn brute_force(p: &DimensionlessParams, y0: [f64; 2]) -> [f64; 2] {
    let s = SimulationSettings {
        transient_periods: 1500,
        recorded_periods: 4,
        initial: Some(y0),
        lyapunov: false,
        early_stop: false,
        ..SimulationSettings::default()
    };
    *simulate(p, &s, &Control::default())
        .unwrap()
        .poincare
        .last()
        .unwrap()
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs())
}

#[test]
fn two_period_one_attractors_inside_the_hysteresis_band() {
    let p = params(0.78);
    let r = basins(&p, &grid(24), &Default::default()).unwrap();
    assert_eq!(r.attractors.len(), 2, "{:?}", r.attractors);
    assert!((sum(&r) - 1.0).abs() < 1e-12);
    assert_eq!(r.unsettled.count + r.diverged.count, 0);
    for a in &r.attractors {
        assert_eq!((a.kind, a.period), (AttractorKind::Periodic, Some(1)));
        assert!(a.fraction > 0.05, "{a:?}");
        // A fixed point of an independent one-period integration, stable.
        let y = a.points[0];
        let m = stroboscopic_map(&p, y, 1, &ShootingOptions::default(), None).unwrap();
        assert!(dist(m.y, y) < 1e-8, "{y:?} -> {:?}", m.y);
        let mu = a.multipliers.unwrap();
        assert!(mu.iter().all(|z| z[0].hypot(z[1]) < 1.0), "{mu:?}");
    }
    let (a, b) = (r.attractors[0].points[0], r.attractors[1].points[0]);
    assert!(dist(a, b) > 0.1, "two distinct orbits: {a:?} {b:?}");
    // Every 7th initial condition: a brute-force run ends on its label's orbit.
    for k in (0..r.spec.count()).step_by(7) {
        let (i, j) = (k % r.x0.len(), k / r.x0.len());
        let label = r.labels[j][i];
        assert!(label >= 0, "({i}, {j}) unsettled");
        let end = brute_force(&p, [r.x0[i], r.v0[j]]);
        let own = r.attractors[label as usize].points[0];
        assert!(
            dist(end, own) < 1e-5,
            "from ({}, {}) labelled {label}: brute force ends at {end:?}, orbit {own:?}",
            r.x0[i],
            r.v0[j]
        );
    }
}

#[test]
fn one_attractor_outside_the_band() {
    for omega in [0.65, 0.9] {
        let r = basins(&params(omega), &grid(16), &Default::default()).unwrap();
        assert_eq!(r.attractors.len(), 1, "omega {omega}: {:?}", r.attractors);
        assert_eq!(r.attractors[0].fraction, 1.0);
        assert_eq!(r.attractors[0].uncertainty, 0.0);
        assert!(r.labels.iter().flatten().all(|l| *l == 0));
    }
}

#[test]
fn fractions_converge_under_grid_refinement() {
    let p = params(0.78);
    let frac = |n: usize| {
        let r = basins(&p, &grid(n), &Default::default()).unwrap();
        assert!((sum(&r) - 1.0).abs() < 1e-12);
        assert_eq!(r.attractors.len(), 2);
        // The attractor at larger x first, whatever the order found.
        let mut f: Vec<(f64, f64, f64)> = r
            .attractors
            .iter()
            .map(|a| (a.points[0][0], a.fraction, a.uncertainty))
            .collect();
        f.sort_by(|a, b| b.0.total_cmp(&a.0));
        (f[0].1, f[0].2)
    };
    let (f20, _) = frac(20);
    let (f40, s40) = frac(40);
    let (f80, s80) = frac(80);
    eprintln!("basin fraction of the large-x attractor: {f20} (20²), {f40} (40²), {f80} (80²)");
    let combined = (s40 * s40 + s80 * s80).sqrt();
    assert!(
        (f40 - f80).abs() < 3.0 * combined,
        "{f40} vs {f80} (σ {combined})"
    );
    assert!(
        (f40 - f80).abs() <= (f20 - f80).abs() + 0.01,
        "{f20} {f40} {f80}"
    );
}

#[test]
fn attractors_continue_across_both_folds() {
    let values = [0.66, 0.74, 0.78, 0.86, 0.9];
    let c = basins_along(&family(), &values, &grid(12), &Default::default()).unwrap();
    let counts: Vec<usize> = c.steps.iter().map(|s| s.attractors.len()).collect();
    assert_eq!(counts, [1, 2, 2, 1, 1], "{:?}", c.steps);
    // Two attractors in all: the resonant one (below the upper fold) keeps
    // id 0 into the band, the other appears at the lower fold and is the
    // only one left above the upper fold.
    assert_eq!(c.ids, 2);
    assert_eq!(c.steps[0].attractors[0].id, 0);
    assert_eq!(c.steps[4].attractors[0].id, 1);
    for s in &c.steps {
        let total: f64 = s.attractors.iter().map(|a| a.fraction).sum::<f64>()
            + s.unsettled.fraction
            + s.diverged.fraction;
        assert!((total - 1.0).abs() < 1e-12);
        let mut ids: Vec<usize> = s.attractors.iter().map(|a| a.id).collect();
        ids.dedup();
        assert_eq!(ids.len(), s.attractors.len());
    }
}

#[test]
fn budget_and_settings_are_refused_by_name() {
    let p = params(0.78);
    let mut spec = grid(40);
    spec.max_steps = 100_000;
    let e = basins(&p, &spec, &Default::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("solver.max_steps") && e.contains("--max-periods"),
        "{e}"
    );
    spec.max_periods = 3;
    let e = basins(&p, &spec, &Default::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("--max-periods = 3"), "{e}");
    let spec = BasinSpec::new((1.0, 1.0, 10), (-0.6, 0.6, 10));
    let e = basins(&p, &spec, &Default::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("--x0"), "{e}");
}
