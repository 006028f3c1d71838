//! Benchmarks of the global dynamics of issue 20 (`cargo bench -p
//! gearscope-core --features bench --bench global`): a 100 × 100 basin grid
//! of jump-hysteresis inside its hysteresis band (goal ≤ 10 s on 2 cores),
//! and the curves of a two-parameter rectangle holding 4 curves (goal ≤ 30
//! s). Each prints once what it computed (attractors and fractions; curves
//! with their kinds and points), so a number is never of an empty answer.

#![allow(clippy::print_stderr)] // a benchmark reports what it measured once

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gearscope_core::basins::{BasinSpec, basins};
use gearscope_core::model::Model;
use gearscope_core::orbit::curves::{CurveSpec, curves};
use gearscope_core::preset::Preset;

fn basin_grid(c: &mut Criterion) {
    let mut preset = Preset::builtin("jump-hysteresis").unwrap();
    preset.set_f64("dimensionless.omega", 0.78).unwrap();
    let params = Model::from_preset(&preset).unwrap().params;
    let spec = BasinSpec::new((0.5, 1.5, 100), (-0.6, 0.6, 100));
    let run = || basins(&params, &spec, &Default::default()).unwrap();
    let r = run();
    let shares: Vec<String> = r
        .attractors
        .iter()
        .map(|a| format!("period {:?}: {:.3}", a.period, a.fraction))
        .collect();
    eprintln!(
        "basins 100x100: {} attractors ({}), unsettled {:.3}, {} solver steps",
        r.attractors.len(),
        shares.join(", "),
        r.unsettled.fraction,
        r.solver_steps
    );
    assert_eq!(r.attractors.len(), 2, "two attractors inside the band");
    let mut g = c.benchmark_group("basins");
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    g.bench_function("jump_hysteresis_100x100", |b| b.iter(|| black_box(run())));
    g.finish();
}

fn curves_rectangle(c: &mut Criterion) {
    // The default preset over f_e 0.02–0.082 × speed 900–1100 rpm: the
    // period-1 flip, two flips and a grazing of period 2 (4 curves).
    let preset = Preset::default();
    let mut spec = CurveSpec::new(
        "operating.error_amplitude",
        [0.02, 0.082],
        "operating.speed_rpm",
        [900.0, 1100.0],
    );
    spec.seeds = 1;
    spec.max_period = 2;
    let run = || curves(&preset, &spec, &Default::default()).unwrap();
    let set = run();
    let kinds: Vec<String> = set
        .curves
        .iter()
        .map(|c| {
            format!(
                "{} period {} ({} points)",
                c.kind.label(),
                c.period,
                c.points.len()
            )
        })
        .collect();
    eprintln!(
        "curves: {} ({}), {} codimension-two points, {} solver steps",
        set.curves.len(),
        kinds.join(", "),
        set.codim2.len(),
        set.solver_steps
    );
    assert_eq!(set.curves.len(), 4, "the rectangle holds 4 curves");
    let mut g = c.benchmark_group("curves");
    g.sample_size(10).measurement_time(Duration::from_secs(120));
    g.bench_function("default_fe_speed", |b| b.iter(|| black_box(run())));
    g.finish();
}

criterion_group!(benches, basin_grid, curves_rectangle);
criterion_main!(benches);
