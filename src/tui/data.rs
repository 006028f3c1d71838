//! What the panels draw: chart-ready copies of a simulation and a sweep
//! (thinned, finite points); the regime verdict is the core's own
//! [`Regime`], shown as computed.

use gearscope::analysis::{ImpactClass, Regime, RegimeKind};
use gearscope::bifurcation::{Direction, Sweep};
use gearscope::dimensionless::DimensionlessParams;
use gearscope::physical::{Model, hertz_name};
use gearscope::simulate::Simulation;

/// The regime kinds in legend order (the bifurcation view keeps one point
/// list per kind, indexed by [`kind_index`]).
pub const REGIME_KINDS: [RegimeKind; 4] = [
    RegimeKind::Periodic,
    RegimeKind::QuasiPeriodic,
    RegimeKind::Chaotic,
    RegimeKind::Unresolved,
];

/// The position of `k` in [`REGIME_KINDS`].
pub fn kind_index(k: RegimeKind) -> usize {
    match k {
        RegimeKind::Periodic => 0,
        RegimeKind::QuasiPeriodic => 1,
        RegimeKind::Chaotic => 2,
        RegimeKind::Unresolved => 3,
    }
}

/// The impact class as the regime panel words it.
pub fn impact_label(i: ImpactClass) -> &'static str {
    match i {
        ImpactClass::None => "no impact",
        ImpactClass::SingleSided => "single-sided",
        ImpactClass::DoubleSided => "double-sided",
    }
}

/// The badge text: "PERIOD-2", "QUASI-PERIODIC", "CHAOTIC", …
pub fn badge(r: &Regime) -> String {
    r.label().to_uppercase()
}

/// The mesh stiffness and the physical quantities behind the equation.
/// Non-finite numbers are kept as they are and drawn as "—".
#[derive(Debug, Clone, PartialEq)]
pub struct Physics {
    /// Mean mesh stiffness k_m used, N/m.
    pub km: f64,
    /// First-harmonic amplitude relative to k_m.
    pub k1: f64,
    /// First-harmonic phase φ, rad.
    pub phi: f64,
    /// Transverse contact ratio ε_α (None without the stiffness engine).
    pub contact_ratio: Option<f64>,
    /// Hertz contact model of the stiffness engine (None when overridden).
    pub hertz: Option<&'static str>,
    /// Where k_m, k1, φ came from.
    pub source: String,
    /// Mean stiffness with one pair in contact, N/m (None if never).
    pub single_tooth: Option<f64>,
    /// Mean stiffness with two pairs in contact, N/m (None if never).
    pub double_tooth: Option<f64>,
    /// Natural frequency ω_n, rad/s.
    pub omega_n: f64,
    /// Mesh frequency, Hz.
    pub mesh_hz: f64,
    /// Equivalent mass m_e, kg.
    pub mass_kg: f64,
}

impl Physics {
    /// The physics of a model.
    pub fn from_model(m: &Model) -> Self {
        let d = &m.derived;
        let s = m.stiffness.as_deref();
        let positive = |v: f64| (v.is_finite() && v > 0.0).then_some(v);
        Physics {
            km: d.km_n_per_m,
            k1: d.k1,
            phi: d.phi,
            contact_ratio: s.and_then(|s| positive(s.contact_ratio)),
            hertz: s.map(|s| hertz_name(s.settings.hertz)),
            source: d.stiffness_source.clone(),
            single_tooth: s.and_then(|s| positive(s.single_tooth)),
            double_tooth: s.and_then(|s| positive(s.double_tooth)),
            omega_n: d.natural_frequency_rad_s,
            mesh_hz: d.mesh_frequency_hz,
            mass_kg: d.equivalent_mass_kg,
        }
    }
}

/// One simulated operating point, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// The dimensionless parameters the sliders produced.
    pub params: DimensionlessParams,
    /// Stiffness and physical quantities, when known.
    pub physics: Option<Physics>,
    /// Regime and evidence (the core's verdict, as computed).
    pub regime: Regime,
    /// (τ in mesh periods from the trace start, x).
    pub trace: Vec<(f64, f64)>,
    /// (x, x′) along the trace.
    pub phase: Vec<(f64, f64)>,
    /// Poincaré points (x, x′).
    pub poincare: Vec<(f64, f64)>,
    /// (f / f_mesh, log10 amplitude), DC left out.
    pub spectrum: Vec<(f64, f64)>,
    /// min and max of x over the recording.
    pub x_range: [f64; 2],
    /// The periodic orbit the recording stopped on (its Floquet data), if any.
    pub orbit: Option<super::branches::OrbitSummary>,
}

/// Mesh periods shown in the time trace.
pub const TRACE_PERIODS: f64 = 10.0;

/// Largest number of points kept per chart (the terminal has far fewer cells).
const MAX_POINTS: usize = 4000;

fn thin<T: Copy>(v: impl ExactSizeIterator<Item = T>) -> Vec<T> {
    let n = v.len();
    let every = n.div_ceil(MAX_POINTS).max(1);
    v.step_by(every).collect()
}

fn finite(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

impl Response {
    /// Chart-ready copy of a simulation.
    pub fn from_simulation(sim: &Simulation, physics: Option<Physics>) -> Self {
        let period = sim.params.period();
        // The last TRACE_PERIODS periods of the trace: enough to see period-5
        // and few enough to stay legible in 40 columns.
        let n = sim
            .trace
            .tau
            .len()
            .min(sim.trace.x.len())
            .min(sim.trace.v.len());
        let (tau, xs, vs) = (&sim.trace.tau[..n], &sim.trace.x[..n], &sim.trace.v[..n]);
        let t_last = tau.last().copied().unwrap_or(0.0);
        let span = TRACE_PERIODS * period;
        let keep = tau
            .iter()
            .position(|t| t_last - t < span * (1.0 - 1e-9))
            .unwrap_or(0);
        let t0 = (t_last - span).max(tau.first().copied().unwrap_or(0.0) - period / 64.0);
        let trace = thin(
            tau[keep..]
                .iter()
                .zip(&xs[keep..])
                .map(|(t, x)| ((t - t0) / period, *x)),
        )
        .into_iter()
        .filter(finite)
        .collect();
        let phase = thin(xs[keep..].iter().zip(&vs[keep..]).map(|(x, v)| (*x, *v)))
            .into_iter()
            .filter(finite)
            .collect();
        let poincare = thin(sim.poincare.iter().map(|p| (p[0], p[1])))
            .into_iter()
            .filter(finite)
            .collect();
        let peak = sim
            .spectrum
            .amplitude
            .iter()
            .skip(1)
            .copied()
            .filter(|a| a.is_finite())
            .fold(0.0f64, f64::max);
        let floor = if peak > 0.0 { peak * 1e-7 } else { 1e-12 };
        let spectrum = thin(
            sim.spectrum
                .frequency
                .iter()
                .zip(&sim.spectrum.amplitude)
                .filter(|(f, _)| **f > 0.0)
                .map(|(f, a)| (*f, a.max(floor).log10()))
                .collect::<Vec<_>>()
                .into_iter(),
        )
        .into_iter()
        .filter(finite)
        .collect();
        Response {
            params: sim.params,
            physics,
            regime: sim.regime.clone(),
            trace,
            phase,
            poincare,
            spectrum,
            x_range: sim.x_range,
            orbit: sim
                .orbit
                .as_ref()
                .map(super::branches::OrbitSummary::from_orbit),
        }
    }
}

/// A finished bifurcation sweep, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepView {
    /// Dotted key swept.
    pub key: String,
    /// Swept range.
    pub from: f64,
    /// Swept range.
    pub to: f64,
    /// The direction(s) swept.
    pub direction: Direction,
    /// (value, Poincaré x) points of the upward sweep, one list per
    /// [`REGIME_KINDS`] entry.
    pub up: [Vec<(f64, f64)>; 4],
    /// The same for the downward sweep.
    pub down: [Vec<(f64, f64)>; 4],
    /// Number of parameter values (per direction).
    pub values: usize,
}

impl SweepView {
    /// Chart-ready copy of a sweep.
    pub fn from_sweep(s: &Sweep, from: f64, to: f64, direction: Direction) -> Self {
        let mut up: [Vec<(f64, f64)>; 4] = Default::default();
        let mut down: [Vec<(f64, f64)>; 4] = Default::default();
        let (mut n_up, mut n_down) = (0, 0);
        for p in &s.points {
            let i = kind_index(p.regime.kind);
            let branch = if p.direction == Direction::Down {
                n_down += 1;
                &mut down
            } else {
                n_up += 1;
                &mut up
            };
            // At most 64 points per value: enough to see the structure.
            let n = p.poincare_x.len();
            let skip = n.saturating_sub(64);
            branch[i].extend(
                p.poincare_x[skip..]
                    .iter()
                    .filter(|x| x.is_finite())
                    .map(|x| (p.value, *x)),
            );
        }
        SweepView {
            key: s.param.clone(),
            from,
            to,
            direction,
            up,
            down,
            values: n_up.max(n_down),
        }
    }

    /// Every point of both branches.
    pub fn points(&self) -> impl Iterator<Item = &(f64, f64)> {
        self.up.iter().chain(&self.down).flatten()
    }
}

/// Format a number compactly ([`gearscope::numfmt::compact`]); non-finite
/// values are "—".
pub fn fmt_num(v: f64) -> String {
    gearscope::numfmt::compact(v)
}

/// Format an optional number; None is "—".
pub fn fmt_opt(v: Option<f64>) -> String {
    v.map(fmt_num).unwrap_or_else(|| "—".into())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::tui::app::{App, Msg};

    /// The default preset's app with [`fixed_response`] delivered as its
    /// first result, computed in `elapsed_ms`.
    pub(crate) fn app_done_in(elapsed_ms: u128) -> App {
        let mut app = App::new(gearscope::preset::Preset::default());
        app.start();
        app.update(Msg::SimDone {
            gen_: 1,
            result: Ok(Box::new(fixed_response())),
            elapsed_ms,
        });
        app
    }

    /// The app with a fixed, finished result ("done in 42 ms").
    pub(crate) fn fixed_app() -> App {
        app_done_in(42)
    }

    /// A deterministic, hand-made response for the view tests and snapshots.
    pub(crate) fn fixed_response() -> Response {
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
            orbit: Some(super::super::branches::OrbitSummary {
                period: 1,
                y: [1.12, 0.0],
                multipliers: [[0.3007, 0.3953], [0.3007, -0.3953]],
                exponents: [-0.1225, -0.1225],
                stable: true,
            }),
        }
    }

    /// Deterministic, hand-made physics.
    pub(crate) fn fixed_physics() -> Physics {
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
    pub(crate) fn fixed_sweep() -> SweepView {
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
    pub(crate) fn fixed_sweep_both() -> SweepView {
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

    #[test]
    fn numbers_never_show_nan() {
        assert_eq!(fmt_num(f64::NAN), "—");
        assert_eq!(fmt_num(f64::INFINITY), "—");
        assert_eq!(fmt_opt(None), "—");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(0.5), "0.5");
        assert_eq!(fmt_num(0.05), "0.05");
        assert_eq!(fmt_num(1.2247), "1.225");
        assert_eq!(fmt_num(1000.0), "1000");
        assert_eq!(fmt_num(-0.1225), "-0.1225");
        assert_eq!(fmt_num(1e-5), "1e-5");
        assert_eq!(fmt_num(1.5e-5), "1.50e-5");
    }
}
