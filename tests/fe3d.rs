//! The 3-D FE check of the source pair's helical gear (`gearscope::fe::solid_gear`)
//! at a CI-affordable mesh, against the PEM's gear compliance for both tooth
//! models; and the refusal of a pair that is not a crossed pair.

use gearscope::fe::solid_gear::{SolidSettings, helical_gear, path_positions, pem_gear};
use gearscope::physical::mesh_settings;
use gearscope::preset::Preset;
use gearscope::stiffness::{ToothModel, mesh_stiffness, normal_force_from_gear_torque};

/// A coarse mesh (≈ 70 000 dofs): h = 0.2 m_t on the loaded tooth, layers of
/// 0.6 m_t in the loaded zone growing ×2 to the faces.
const COARSE: SolidSettings = SolidSettings {
    h_over_module: 0.2,
    dz_over_module: 0.6,
    growth: 2.0,
};

/// PEM / FE − 1 of the gear compliance at 6 positions along the path, for
/// the given tooth model, and the FE compliances (µm/N).
fn gap(tooth_model: ToothModel) -> (Vec<f64>, Vec<f64>) {
    let preset = Preset::builtin("default").unwrap();
    let pair = preset.gear_pair();
    let load = normal_force_from_gear_torque(&pair, preset.operating.torque_nm);
    let mut settings = mesh_settings(&preset, load);
    settings.positions = 720;
    settings.tooth_model = tooth_model;
    let pem = mesh_stiffness(&pair, &settings).unwrap();
    let at = path_positions(&pem, 6);
    let fe = helical_gear(&pair, &settings, &COARSE, &at).unwrap();
    let fe_c: Vec<f64> = fe.positions.iter().map(|p| p.fe_um_per_n).collect();
    let rel = fe
        .positions
        .iter()
        .map(|p| pem_gear(&pem, p.s_mm).unwrap() / p.fe_um_per_n - 1.0)
        .collect();
    (rel, fe_c)
}

#[test]
fn source_pair_gear_pem_against_the_3d_fe() {
    let (block, fe) = gap(ToothModel::Block);
    // The gear gets stiffer as the contact moves from its tip (s = 0) to its root.
    assert!(
        fe.windows(2).all(|w| w[1] < w[0]),
        "FE compliance not decreasing along the path: {fe:?}"
    );
    // Measured (docs/model.md §11, 3-D check): the default PEM (`dispersed`,
    // `block`) is +1 % near the gear's tip and up to +100 % near its root. The
    // issue's 5 % target is NOT met; these bounds only catch a regression and
    // keep passing as the PEM improves.
    let worst = block.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    assert!(worst < 1.10, "block PEM vs 3-D FE: {block:?}");
    assert!(block[0].abs() < 0.10, "near the tip: {block:?}");
    let (fillet, _) = gap(ToothModel::Fillet);
    let worst_f = fillet.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    assert!(worst_f < 0.95, "fillet PEM vs 3-D FE: {fillet:?}");
}

#[test]
fn a_parallel_pair_is_refused() {
    let preset = Preset::builtin("spur-steel-20-20").unwrap();
    let pair = preset.gear_pair();
    let settings = mesh_settings(&preset, 100.0);
    let err = helical_gear(&pair, &settings, &COARSE, &[(0.1, 1)])
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("pair.kind") && err.contains("worm-helical"),
        "{err}"
    );
}

/// `gearscope fe3d` writes its table as JSON (FE and both PEMs, finite and
/// positive) and refuses a layer spacing out of range, naming the flag.
#[test]
fn fe3d_command_writes_json_and_bounds_its_spacing() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
            .args(args)
            .output()
            .unwrap()
    };
    let o = run(&[
        "fe3d",
        "--h",
        "0.24",
        "--dz",
        "1",
        "--positions",
        "1",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 1);
    for k in ["fe_um_per_n", "pem_block_um_per_n", "pem_fillet_um_per_n"] {
        let x = rows[0][k].as_f64().unwrap();
        assert!(x.is_finite() && x > 0.0, "{k} = {x}");
    }
    assert!(v["dofs"].as_u64().unwrap() > 10_000);
    let o = run(&["fe3d", "--dz", "5"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--dz 5") && err.contains("[0.05, 1]"),
        "{err}"
    );
}
