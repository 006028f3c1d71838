//! Fixed data for the explorer's tests and snapshots: a hand-made response,
//! physics and sweeps, and an app that has shown them.

use gearscope::analysis::{ImpactClass, Regime, RegimeKind};
use gearscope::bifurcation::Direction;
use gearscope::dimensionless::DimensionlessParams;

use super::app::{App, Msg};
use super::job::JobMsg;
use super::simulation::view_model::{OrbitSummary, Physics, Response};
use super::sweep::view_model::SweepView;

/// The default preset's app with [`fixed_response`] delivered as its
/// first result, computed in `elapsed_ms`.
pub fn app_done_in(elapsed_ms: u128) -> App {
    let mut app = App::new(gearscope::preset::Preset::default());
    app.start();
    app.update(Msg::Sim(JobMsg::done(
        1,
        Ok(Box::new(fixed_response())),
        elapsed_ms,
    )));
    app
}

/// The app with a fixed, finished result ("done in 42 ms").
pub fn fixed_app() -> App {
    app_done_in(42)
}

/// A deterministic, hand-made response for the view tests and snapshots.
pub fn fixed_response() -> Response {
    let params = DimensionlessParams {
        zeta: 0.1,
        c: 1.2247,
        k1: 0.21,
        phi: 0.35,
        fn_: 0.082,
        fe: 0.04,
        omega: 1.1,
        backlash: 1.0,
    };
    let trace: Vec<(f64, f64)> = (0..=320)
        .map(|i| {
            let t = i as f64 / 32.0;
            (
                t,
                1.07 + 0.05 * (std::f64::consts::TAU * t).cos()
                    + 0.01 * (2.0 * std::f64::consts::TAU * t).sin(),
            )
        })
        .collect();
    let phase = trace
        .iter()
        .map(|&(t, x)| (x, -0.05 * 1.1 * (std::f64::consts::TAU * t).sin()))
        .collect();
    let poincare = vec![(1.12, 0.0), (1.12, 0.0), (1.12, 0.0)];
    let spectrum = (1..=256)
        .map(|i| {
            let f = i as f64 / 32.0;
            let a: f64 = if i % 32 == 0 {
                0.05 / (i / 32) as f64
            } else {
                1e-6
            };
            (f, a.log10())
        })
        .collect();
    Response {
        params,
        physics: Some(fixed_physics()),
        regime: Regime {
            kind: RegimeKind::Periodic,
            evidence: gearscope::analysis::RegimeEvidence {
                period: Some(1),
                lyapunov: Some(-0.1225),
                lyapunov_sum: Some(-0.2449),
                zero_one_k: Some(0.012),
                impact: ImpactClass::None,
                dead_zone_fraction: 0.0,
                converging: None,
            },
            reason: "Poincaré points repeat with period 1 and λ1 < 0".into(),
        },
        trace,
        phase,
        poincare,
        spectrum,
        x_range: [1.01, 1.13],
        // λ1 = ln|μ|/T with T = 2π/1.1: a complex pair of modulus e^{−0.1225·T}.
        orbit: Some(OrbitSummary {
            period: 1,
            y: [1.12, 0.0],
            multipliers: [[0.3007, 0.3953], [0.3007, -0.3953]],
            exponents: [-0.1225, -0.1225],
            stable: true,
        }),
    }
}

/// Deterministic, hand-made physics.
pub fn fixed_physics() -> Physics {
    Physics {
        km: 2.134e8,
        k1: 0.21,
        phi: 0.35,
        contact_ratio: Some(1.934),
        hertz: Some("yang-sun"),
        source: "potential energy (yang-sun)".into(),
        single_tooth: Some(1.6e8),
        double_tooth: Some(2.6e8),
        omega_n: 2856.0,
        mesh_hz: 50.0,
        mass_kg: 0.02617,
    }
}

/// A deterministic, hand-made sweep (upward).
pub fn fixed_sweep() -> SweepView {
    let mut up: [Vec<(f64, f64)>; 4] = Default::default();
    for i in 0..=60 {
        let v = 0.3 * i as f64 / 60.0;
        if v < 0.065 {
            up[0].push((v, 1.0 + v));
        } else {
            for j in 0..8 {
                up[2].push((v, 1.0 + v * (0.5 + 0.1 * j as f64)));
            }
        }
    }
    SweepView {
        key: "operating.error_amplitude".into(),
        from: 0.0,
        to: 0.3,
        direction: Direction::Up,
        up,
        down: Default::default(),
        values: 61,
    }
}

/// A deterministic sweep both ways with a hysteresis loop: the down
/// branch stays periodic down to 0.15, the up branch jumps at 0.065.
pub fn fixed_sweep_both() -> SweepView {
    let mut s = fixed_sweep();
    s.direction = Direction::Both;
    for i in 0..=60 {
        let v = 0.3 * i as f64 / 60.0;
        if v < 0.15 {
            s.down[0].push((v, 1.2 - v));
        } else {
            for j in 0..8 {
                s.down[2].push((v, 1.0 + v * (0.5 + 0.1 * j as f64)));
            }
        }
    }
    s
}

/// Assert a screen against its snapshot in src/tui/snapshots, under the name
/// it had before the explorer became feature modules
/// (`gearscope__tui__<module>__<test>.snap`), so that a refactor that moves
/// a test shows at once whether the screen moved.
macro_rules! snapshot {
    ($module:literal, $test:literal, $value:expr) => {
        insta::with_settings!({
            snapshot_path => concat!(env!("CARGO_MANIFEST_DIR"), "/src/tui/snapshots"),
            prepend_module_to_snapshot => false,
        }, {
            insta::assert_snapshot!(concat!("gearscope__tui__", $module, "__", $test), $value);
        });
    };
}
pub(crate) use snapshot;
