//! Benchmark of `gearscope map`'s engine: cells per second of a regime map of
//! the default preset (the source pair at its `[solver]` defaults) on 1 and on
//! 2 threads (target: ≥ 1.9× on 2 cores).
//!
//! The map is 8 speeds × 8 error amplitudes over 500–4500 rpm × 0.01–0.2, up
//! sweeps: 8 row tasks, a mix of period-1, higher-period and chaotic cells like
//! the full map. Throughput is in cells (criterion's "elem/s").

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearscope_core::preset::Preset;
use gearscope_core::regime_map::{Axis, Branch, MapControl, MapSpec, compute_rows};
use std::hint::black_box;

fn spec() -> MapSpec {
    MapSpec {
        x: Axis {
            key: "operating.speed_rpm".into(),
            from: 500.0,
            to: 4500.0,
            n: 8,
        },
        y: Axis {
            key: "operating.error_amplitude".into(),
            from: 0.01,
            to: 0.2,
            n: 8,
        },
        direction: Branch::Up,
    }
}

fn bench_map(c: &mut Criterion) {
    let preset = Preset::builtin("default").expect("built-in preset");
    let spec = spec();
    let rows: Vec<usize> = (0..spec.rows()).collect();
    let mut g = c.benchmark_group("map_8x8_default");
    g.sample_size(10);
    g.throughput(Throughput::Elements(spec.cells() as u64));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        g.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    black_box(compute_rows(&preset, &spec, &rows, &MapControl::default()).unwrap())
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_map);
criterion_main!(benches);
