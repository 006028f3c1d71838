//! The simulation's view model: a chart-ready copy of one simulated
//! operating point (thinned, finite points), its physics and the Floquet
//! data of the orbit it stopped on; the regime verdict is the core's own
//! [`Regime`], shown as computed.
//!
//! Conventions: multipliers are complex `[re, im]` as the core gives them
//! (decreasing modulus); [`polar`] turns one into modulus and argument in
//! degrees, (−180°, 180°].

use gearscope::analysis::{ImpactClass, Regime};
use gearscope::dimensionless::DimensionlessParams;
use gearscope::orbit::PeriodicOrbit;
use gearscope::physical::{Model, hertz_name};
use gearscope::simulate::Simulation;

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
    pub orbit: Option<OrbitSummary>,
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
            orbit: sim.orbit.as_ref().map(OrbitSummary::from_orbit),
        }
    }
}

/// The Floquet data of the orbit the simulation stopped on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitSummary {
    /// Period, mesh periods.
    pub period: usize,
    /// Orbit point at phase 0, `[x, v]` (the start of a continuation).
    pub y: [f64; 2],
    /// Multipliers `[re, im]`, `|μ0| ≥ |μ1|`.
    pub multipliers: [[f64; 2]; 2],
    /// Exponents `ln|μ|/(pT)` per unit τ, same order.
    pub exponents: [f64; 2],
    /// All `|μ| < 1`.
    pub stable: bool,
}

impl OrbitSummary {
    /// The summary of a shooting result.
    pub fn from_orbit(o: &PeriodicOrbit) -> Self {
        OrbitSummary {
            period: o.period,
            y: o.y,
            multipliers: o.floquet.multipliers,
            exponents: o.floquet.exponents,
            stable: o.floquet.stable,
        }
    }
}

/// Modulus and argument (degrees, (−180, 180]) of `z = [re, im]`.
pub fn polar(z: [f64; 2]) -> (f64, f64) {
    (z[0].hypot(z[1]), z[1].atan2(z[0]).to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_form() {
        let (m, a) = polar([-0.5, 0.0]);
        assert_eq!((m, a), (0.5, 180.0));
        let (m, a) = polar([0.0, -2.0]);
        assert!((m - 2.0).abs() < 1e-15 && (a + 90.0).abs() < 1e-12);
    }
}
