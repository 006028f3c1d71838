//! Criterion benchmark of the 3-D FE check of the source pair's helical gear
//! at the `gearscope fe3d` default mesh (h = 0.1 m_t, layers 0.5 m_t, ≈ 190 000
//! dofs): mesh, extrusion, assembly, one sparse Cholesky factorisation and 11
//! solves. Target (issue 9): ≤ 60 s on 2 cores.

use criterion::{Criterion, criterion_group, criterion_main};
use gearscope_core::physical::mesh_settings;
use gearscope_core::preset::Preset;
use gearscope_core::stiffness::{mesh_stiffness, normal_force_from_gear_torque};
use gearscope_fe::solid_gear::{SolidSettings, helical_gear, path_positions};

fn fe3d_source_pair(c: &mut Criterion) {
    let preset = Preset::builtin("default").unwrap();
    let pair = preset.gear_pair();
    let load = normal_force_from_gear_torque(&pair, preset.operating.torque_nm);
    let mut settings = mesh_settings(&preset, load);
    settings.positions = 720;
    let pem = mesh_stiffness(&pair, &settings).unwrap();
    let at = path_positions(&pem, 11);
    let mut g = c.benchmark_group("fe3d");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(60));
    g.bench_function("source_pair_gear_11_positions", |b| {
        b.iter(|| helical_gear(&pair, &settings, &SolidSettings::default(), &at).unwrap())
    });
    g.finish();
}

criterion_group!(benches, fe3d_source_pair);
criterion_main!(benches);
