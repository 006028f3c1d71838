//! What the panels draw: plain, chart-ready copies of a simulation and a
//! sweep, so that the view (and its tests) do not depend on the library's
//! internal types.

use gearscope::analysis::{ImpactClass, Regime, RegimeKind};
use gearscope::bifurcation::{Direction, Sweep};
use gearscope::model::DimensionlessParams;
use gearscope::physical::{Model, hertz_name};
use gearscope::simulate::Simulation;

/// Regime kind, for colours and the badge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Period-p.
    Periodic,
    /// No period, λ1 ≈ 0.
    QuasiPeriodic,
    /// λ1 > 0 and K ≈ 1.
    Chaotic,
    /// None of the above.
    Unresolved,
}

impl Kind {
    /// All kinds, in legend order.
    pub const ALL: [Kind; 4] = [
        Kind::Periodic,
        Kind::QuasiPeriodic,
        Kind::Chaotic,
        Kind::Unresolved,
    ];

    /// Lower-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Periodic => "periodic",
            Kind::QuasiPeriodic => "quasi-periodic",
            Kind::Chaotic => "chaotic",
            Kind::Unresolved => "unresolved",
        }
    }

    fn from_lib(k: RegimeKind) -> Kind {
        match k {
            RegimeKind::Periodic => Kind::Periodic,
            RegimeKind::QuasiPeriodic => Kind::QuasiPeriodic,
            RegimeKind::Chaotic => Kind::Chaotic,
            _ => Kind::Unresolved,
        }
    }
}

/// Impact class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Impact {
    /// Teeth stay in contact.
    None,
    /// Separation, never back-side contact.
    SingleSided,
    /// Back-side impacts.
    DoubleSided,
}

impl Impact {
    /// Short name.
    pub fn as_str(self) -> &'static str {
        match self {
            Impact::None => "no impact",
            Impact::SingleSided => "single-sided",
            Impact::DoubleSided => "double-sided",
        }
    }
}

/// The regime label with its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct RegimeView {
    /// Label.
    pub kind: Kind,
    /// Period p of the Poincaré points, if any.
    pub period: Option<usize>,
    /// Largest Lyapunov exponent λ1.
    pub lyapunov: Option<f64>,
    /// λ1 + λ2 (check: −2ζc).
    pub lyapunov_sum: Option<f64>,
    /// 0–1 test K.
    pub zero_one_k: Option<f64>,
    /// Impact class.
    pub impact: Impact,
    /// Fraction of the time inside the dead zone.
    pub dead_zone_fraction: f64,
    /// Why this label.
    pub reason: String,
}

impl RegimeView {
    /// The badge text: "PERIOD-2", "QUASI-PERIODIC", "CHAOTIC", …
    pub fn badge(&self) -> String {
        match (self.kind, self.period) {
            (Kind::Periodic, Some(p)) => format!("PERIOD-{p}"),
            (k, _) => k.as_str().to_uppercase(),
        }
    }

    fn from_lib(r: &Regime) -> Self {
        RegimeView {
            kind: Kind::from_lib(r.kind),
            period: r.period,
            lyapunov: r.lyapunov,
            lyapunov_sum: r.lyapunov_sum,
            zero_one_k: r.zero_one_k,
            impact: match r.impact {
                ImpactClass::None => Impact::None,
                ImpactClass::SingleSided => Impact::SingleSided,
                _ => Impact::DoubleSided,
            },
            dead_zone_fraction: r.dead_zone_fraction,
            reason: r.reason.clone(),
        }
    }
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
    /// Regime and evidence.
    pub regime: RegimeView,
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
            regime: RegimeView::from_lib(&sim.regime),
            trace,
            phase,
            poincare,
            spectrum,
            x_range: sim.x_range,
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
    /// [`Kind::ALL`] entry.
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
            let k = Kind::from_lib(p.regime.kind);
            let i = Kind::ALL.iter().position(|x| *x == k).unwrap_or(3);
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

/// Format a number compactly; non-finite values are "—".
pub fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.2e}").replace(".00e", "e")
    } else {
        let digits = 4 - (a.log10().floor() as i32 + 1);
        let s = format!("{v:.*}", digits.clamp(0, 6) as usize);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// Format an optional number; None is "—".
pub fn fmt_opt(v: Option<f64>) -> String {
    v.map(fmt_num).unwrap_or_else(|| "—".into())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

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
            regime: RegimeView {
                kind: Kind::Periodic,
                period: Some(1),
                lyapunov: Some(-0.1225),
                lyapunov_sum: Some(-0.2449),
                zero_one_k: Some(0.012),
                impact: Impact::None,
                dead_zone_fraction: 0.0,
                reason: "Poincaré points repeat with period 1 and λ1 < 0".into(),
            },
            trace,
            phase,
            poincare,
            spectrum,
            x_range: [1.01, 1.13],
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
