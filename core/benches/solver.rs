//! Benchmarks of the hot paths: the raw solver on an impacting case, one
//! default simulation, a 200-point bifurcation sweep on 1 and on all cores,
//! and the mesh stiffness of the default pair (the goal that was once a
//! timed unit test: milliseconds in a release build).
//!
//! Solver case (docs/model.md §6 units): ζ = 0.05, c = 1.2247, k1 = 0.2, φ = 0,
//! f_n = 0.1, f_e = 0.5, ω = 1.2, β_b = 1, from x = β_b + f_n/c, v = 0, rtol
//! 1e-8, atol 1e-10. It impacts on both flanks (min x ≈ −1.8 < −β_b; ~1900
//! contact changes in 1000 periods). `benches/reference/dopri5.c` runs the same
//! case with a plain C Dormand–Prince without event location.
//!
//! Throughput is reported in accepted solver steps (criterion's "elem/s"), and
//! each benchmark prints its RHS evaluations per accepted step once.

#![allow(clippy::print_stderr)] // a benchmark reports its RHS evaluations per step once

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearscope_core::GearOde;
use gearscope_core::bifurcation::{Direction, SweepControl, SweepSpec, sweep};
use gearscope_core::dimensionless::DimensionlessParams;
use gearscope_core::model::Model;
use gearscope_core::preset::Preset;
use gearscope_core::simulate::{Control, SimulationSettings, simulate};
use gearscope_core::solver::{Dopri5, SolverOptions, SolverStats, StepControl};
use std::hint::black_box;

fn case() -> DimensionlessParams {
    DimensionlessParams {
        zeta: 0.05,
        c: 1.2247,
        k1: 0.2,
        phi: 0.0,
        fn_: 0.1,
        fe: 0.5,
        omega: 1.2,
        backlash: 1.0,
    }
}

fn solve_1000(p: DimensionlessParams, opts: SolverOptions) -> SolverStats {
    let mut s = Dopri5::new(GearOde { p }, 0.0, [p.backlash + p.fn_ / p.c, 0.0], opts).unwrap();
    s.advance_to(
        1000.0 * p.period(),
        None,
        |_, _| {},
        &mut StepControl::default(),
    )
    .unwrap();
    black_box(*s.y());
    s.stats()
}

fn report(name: &str, steps: u64, rhs: u64) {
    eprintln!(
        "{name}: {steps} accepted steps, {:.2} RHS evaluations per step",
        rhs as f64 / steps as f64
    );
}

fn bench_solver(c: &mut Criterion) {
    let p = case();
    let opts = SolverOptions {
        rtol: 1e-8,
        atol: 1e-10,
        ..Default::default()
    };
    let stats = solve_1000(p, opts);
    report(
        "solver/impacting_1000_periods",
        stats.steps,
        stats.rhs_evaluations,
    );
    let mut g = c.benchmark_group("solver");
    g.sample_size(20);
    g.throughput(Throughput::Elements(stats.steps));
    g.bench_function("impacting_1000_periods", |b| b.iter(|| solve_1000(p, opts)));
    g.finish();
}

fn bench_simulation(c: &mut Criterion) {
    let preset = Preset::default();
    let model = Model::from_preset(&preset).unwrap();
    let settings = SimulationSettings::from_preset(&preset);
    let run = || simulate(&model.params, &settings, &Control::default()).unwrap();
    let s = run().stats;
    report("simulation/default_preset", s.steps, s.rhs_evaluations);
    let mut g = c.benchmark_group("simulation");
    g.sample_size(20);
    g.throughput(Throughput::Elements(s.steps));
    g.bench_function("default_preset", |b| b.iter(|| black_box(run())));
    g.finish();
}

fn bench_sweep(c: &mut Criterion) {
    // 200 error amplitudes at the default point, shorter records per value.
    let mut preset = Preset::default();
    preset.set("solver.transient_periods", "100").unwrap();
    preset.set("solver.recorded_periods", "64").unwrap();
    let spec = |parallel| SweepSpec {
        key: "operating.error_amplitude".into(),
        from: 0.0,
        to: 0.3,
        steps: 200,
        direction: Direction::Up,
        parallel,
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let all = rayon::ThreadPoolBuilder::new().build().unwrap();
    let sw = all.install(|| sweep(&preset, &spec(true), &SweepControl::default()).unwrap());
    report("sweep/200_points", sw.steps, sw.rhs_evaluations);
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.throughput(Throughput::Elements(sw.steps));
    g.bench_function("200_points_1_thread", |b| {
        b.iter(|| {
            one.install(|| {
                black_box(sweep(&preset, &spec(true), &SweepControl::default()).unwrap())
            })
        })
    });
    g.bench_function(
        format!("200_points_{}_threads", all.current_num_threads()),
        |b| {
            b.iter(|| {
                all.install(|| {
                    black_box(sweep(&preset, &spec(true), &SweepControl::default()).unwrap())
                })
            })
        },
    );
    g.finish();
}

fn bench_stiffness(c: &mut Criterion) {
    let pair = Preset::default().gear_pair();
    let settings = gearscope_core::stiffness::MeshSettings::default();
    let mut g = c.benchmark_group("stiffness");
    g.sample_size(20);
    g.bench_function("default_pair", |b| {
        b.iter(|| black_box(gearscope_core::stiffness::mesh_stiffness(&pair, &settings).unwrap()))
    });
    g.finish();
}

criterion_group!(
    benches,
    bench_solver,
    bench_simulation,
    bench_sweep,
    bench_stiffness
);
criterion_main!(benches);
