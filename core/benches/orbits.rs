//! Benchmarks of the early stop on confirmed periodic orbits (issue 11 item 2),
//! each side by side with the brute-force record it replaces:
//! one default-preset simulation (a periodic point) and a 200-point sweep of
//! the error amplitude f_e over [0, 0.3] at the default preset's solver
//! settings; the sweep also prints how many labels differ where the
//! brute-force label is periodic or chaotic (target: none).

#![allow(clippy::print_stderr)] // a benchmark reports what it compared once

use criterion::{Criterion, criterion_group, criterion_main};
use gearscope_core::analysis::RegimeKind;
use gearscope_core::bifurcation::{Direction, Sweep, SweepControl, SweepSpec, sweep_with};
use gearscope_core::model::Model;
use gearscope_core::preset::Preset;
use gearscope_core::simulate::{Control, SimulationSettings, simulate};
use std::hint::black_box;

fn bench_point(c: &mut Criterion) {
    let preset = Preset::default();
    let model = Model::from_preset(&preset).unwrap();
    let run = |early| {
        let mut s = SimulationSettings::from_preset(&preset);
        s.early_stop = early;
        simulate(&model.params, &s, &Control::default()).unwrap()
    };
    let (a, b) = (run(true), run(false));
    eprintln!(
        "default point: early stop {} steps ({} {:?}), brute force {} steps ({} {:?})",
        a.stats.steps,
        a.regime.kind,
        a.regime.evidence.period,
        b.stats.steps,
        b.regime.kind,
        b.regime.evidence.period
    );
    let mut g = c.benchmark_group("orbits_point");
    g.sample_size(20);
    g.bench_function("default_early_stop", |bch| {
        bch.iter(|| black_box(run(true)))
    });
    g.bench_function("default_brute_force", |bch| {
        bch.iter(|| black_box(run(false)))
    });
    g.finish();
}

fn label(sw: &Sweep, i: usize) -> (RegimeKind, Option<usize>) {
    let r = &sw.points[i].regime;
    (r.kind, r.evidence.period)
}

fn bench_sweep(c: &mut Criterion) {
    let preset = Preset::default();
    let spec = SweepSpec {
        key: "dimensionless.fe".into(),
        from: 0.0,
        to: 0.3,
        steps: 200,
        direction: Direction::Up,
        parallel: true,
    };
    let run = |early| sweep_with(&preset, &spec, early, &SweepControl::default()).unwrap();
    let (fast, slow) = (run(true), run(false));
    let mut differ = 0;
    for i in 0..slow.points.len() {
        let (kind, _) = label(&slow, i);
        if matches!(kind, RegimeKind::Periodic | RegimeKind::Chaotic)
            && label(&fast, i) != label(&slow, i)
        {
            differ += 1;
            eprintln!(
                "  f_e {}: brute force {:?}, early stop {:?}",
                slow.points[i].value,
                label(&slow, i),
                label(&fast, i)
            );
        }
    }
    eprintln!(
        "sweep: early stop {} steps, brute force {} steps; {differ} labels differ where brute force is periodic/chaotic",
        fast.steps, slow.steps
    );
    let mut g = c.benchmark_group("orbits_sweep");
    g.sample_size(10);
    g.bench_function("fe_200_early_stop", |b| b.iter(|| black_box(run(true))));
    g.bench_function("fe_200_brute_force", |b| b.iter(|| black_box(run(false))));
    g.finish();
}

criterion_group!(benches, bench_point, bench_sweep);
criterion_main!(benches);
