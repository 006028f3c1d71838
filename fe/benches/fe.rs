//! Criterion benchmark of the built-in 2-D FE check: one gear (the reference
//! spur gear m 2, z 40, bore 0.5 r_f), 15 contact radii, h = 0.1 mm on the
//! loaded tooth — mesh, assembly, one factorisation and 15 solves.

use criterion::{Criterion, criterion_group, criterion_main};
use gearscope_fe::validation as grid;
use gearscope_fe::{Plane, compliance};

fn fe_one_gear(c: &mut Criterion) {
    let case = grid::GridCase {
        teeth: 40,
        shift: 0.0,
        bore_ratio: 2.0,
    };
    let p = grid::tooth(&case).unwrap();
    let radii = grid::path_radii(&p, 15, 0.1);
    let bore = p.root_radius_mm / case.bore_ratio;
    let mut g = c.benchmark_group("fe");
    g.sample_size(10);
    g.bench_function("z40_15_radii", |b| {
        b.iter(|| {
            compliance(
                "driven",
                &p,
                bore,
                grid::E_MPA,
                grid::NU,
                Plane::Stress,
                &radii,
                0.1,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, fe_one_gear);
criterion_main!(benches);
