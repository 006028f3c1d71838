//! Solver benchmark: 1000 mesh periods of a double-sided impacting gear case.
//!
//! Case (MODEL.md §3 units): ζ = 0.05, c = 1.2247, k1 = 0.2, φ = 0, f_n = 0.1,
//! f_e = 0.5, ω = 1.2, β_b = 1, from x = β_b + f_n/c, v = 0, rtol 1e-8,
//! atol 1e-10. It impacts on both flanks (min x ≈ −1.8 < −β_b; ~1900
//! contact changes in 1000 periods). `benches/reference/dopri5.c` runs the same
//! case with a plain C Dormand–Prince without event location.

use criterion::{Criterion, criterion_group, criterion_main};
use gearscope::model::DimensionlessParams;
use gearscope::ode::GearOde;
use gearscope::solver::{Control, Dopri5, SolverOptions};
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

fn bench(c: &mut Criterion) {
    let p = case();
    let opts = SolverOptions {
        rtol: 1e-8,
        atol: 1e-10,
        ..Default::default()
    };
    let mut g = c.benchmark_group("solver");
    g.sample_size(20);
    g.bench_function("impacting_1000_periods", |b| {
        b.iter(|| {
            let mut s =
                Dopri5::new(GearOde { p }, 0.0, [p.backlash + p.fn_ / p.c, 0.0], opts).unwrap();
            s.advance_to(
                1000.0 * p.period(),
                None,
                |_, _| {},
                &mut Control::default(),
            )
            .unwrap();
            black_box(*s.y())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
