//! The early stops of `simulate` (docs/model.md §10) do not change labels: on
//! the source pair's error-amplitude study, a simulation with the early stops
//! (periodic orbit in the transient or at a record checkpoint, settled chaos
//! at a checkpoint) gets the same regime label (kind and period) as the full
//! 300 + 512 period record wherever the full record's label is periodic or
//! chaotic, point by point. Each point starts from the static equilibrium, so
//! both runs integrate the same transient.

use gearscope_core::analysis::RegimeKind;
use gearscope_core::model::Model;
use gearscope_core::preset::Preset;
use gearscope_core::simulate::{Control, Simulation, SimulationSettings, simulate};

/// Dimensionless error amplitudes across the study's regimes: period 1, 2
/// and 4, the chaotic bands, the period-3 window and the chaos beyond.
const FE: [f64; 12] = [
    0.02, 0.055, 0.085, 0.105, 0.125, 0.145, 0.155, 0.175, 0.19, 0.23, 0.26, 0.29,
];

fn run(preset: &Preset, fe: f64, early: bool) -> Simulation {
    let model = Model::from_preset(preset).expect("study preset builds");
    let mut p = model.params;
    p.fe = fe;
    let mut s = SimulationSettings::from_preset(preset);
    s.early_stop = early;
    simulate(&p, &s, &Control::default()).expect("simulation runs")
}

#[test]
fn early_stops_keep_periodic_and_chaotic_labels() {
    let preset = Preset::builtin("study-error-amplitude").expect("built-in preset");
    let full_len = SimulationSettings::from_preset(&preset).recorded_periods;
    let (mut chaotic, mut chaotic_short, mut periodic_short) = (0, 0, 0);
    for fe in FE {
        let (full, fast) = (run(&preset, fe, false), run(&preset, fe, true));
        let label = |s: &Simulation| (s.regime.kind, s.regime.evidence.period);
        eprintln!(
            "f_e {fe}: full {:?} ({} periods), early stop {:?} ({} periods)",
            label(&full),
            full.poincare.len(),
            label(&fast),
            fast.poincare.len()
        );
        assert_eq!(full.poincare.len(), full_len);
        match full.regime.kind {
            RegimeKind::Periodic | RegimeKind::Chaotic => {
                assert_eq!(label(&fast), label(&full), "f_e = {fe}")
            }
            _ => continue,
        }
        let short = fast.poincare.len() < full_len;
        if full.regime.kind == RegimeKind::Chaotic {
            chaotic += 1;
            chaotic_short += usize::from(short);
        } else {
            periodic_short += usize::from(short);
        }
    }
    // The comparison must exercise both early stops.
    assert!(chaotic >= 3, "only {chaotic} chaotic points");
    assert!(
        chaotic_short >= 2,
        "chaos stopped early at {chaotic_short} points"
    );
    assert!(
        periodic_short >= 4,
        "orbits stopped early at {periodic_short} points"
    );
}
