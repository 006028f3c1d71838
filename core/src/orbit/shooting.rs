//! Shooting: periodic orbits of the gear equation as fixed points of the
//! stroboscopic map, found by Newton's method with the exact Jacobian.
//!
//! # Conventions
//!
//! * The stroboscopic (Poincaré) map `P` advances the state `y = [x, v]` by one
//!   mesh period `T = 2π/ω` from the phase `τ ≡ 0 (mod T)`, the phase of
//!   [`crate::simulate`]'s Poincaré points. A period-`p` orbit is a solution of
//!   `G(y) = P^p(y) − y = 0`, `1 ≤ p ≤` [`MAX_PERIOD`].
//! * The Jacobian `∂P^p/∂y` (the monodromy matrix `M`) comes from the tangent
//!   flow ([`crate::equation::GearTangentOde`]) integrated with the orbit. The vector field is
//!   continuous across the contact surfaces `x = ±β_b` (only its Jacobian
//!   jumps), so the saltation matrix there is the identity and `Φ` needs no
//!   correction at an event. `Φ` is reset to the identity every period (and
//!   more often under strong damping) and the pieces are multiplied, so every
//!   integrated entry stays O(1) under the solver's relative tolerance.
//! * Newton converges when the residual `‖P^p(y) − y‖∞ ≤ tol · max(1, ‖y‖∞)`
//!   (default `tol = 1e-10`); a step that does not reduce the residual is
//!   halved (at most 10 times). The solver tolerances of the shooting default
//!   to `rtol = 1e-11`, `atol = 1e-13` so that the map itself is accurate well
//!   below the Newton tolerance.
//! * An orbit whose largest multiplier exceeds
//!   [`super::segments::SEGMENT_GROWTH`] in modulus is solved by multiple
//!   shooting ([`super::multishoot`]): the integration error of `P^p` grows
//!   with `|μ₀|`, and single shooting stalls above the tolerance there.

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use crate::analysis::impact_with_crossings as impact;
use crate::dimensionless::DimensionlessParams;
use crate::orbit::floquet::{eigenvalues, floquet, modulus};
use crate::orbit::multishoot::{add_stats, newton, trajectory_nodes};
use crate::orbit::segments::{SEGMENT_GROWTH, Segments, segment_map};
use crate::orbit::shooting_options::damped_newton;
use crate::solver::SolverStats;

pub use crate::orbit::periodic_orbit::PeriodicOrbit;
pub use crate::orbit::shooting_options::{
    MAX_PERIOD, ShootingError, ShootingOptions, mat_mul, residual,
};

/// `p` periods of the map from `y0`, with the monodromy and what the orbit touches.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapResult {
    /// `P^p(y0)`.
    pub y: [f64; 2],
    /// The states after each period (the last is `y`).
    pub points: Vec<[f64; 2]>,
    /// `∂P^p/∂y` at `y0`, row-major.
    pub monodromy: [[f64; 2]; 2],
    /// Located crossings of `x = +β_b` and `x = −β_b`.
    pub crossings: [u64; 2],
    /// Smallest and largest sampled x.
    pub x_range: [f64; 2],
    /// Solver work.
    pub stats: SolverStats,
}

/// Integrate `periods` mesh periods of the map and its tangent from `y0` at
/// τ = 0 (one segment of [`segment_map`]).
pub fn stroboscopic_map(
    p: &DimensionlessParams,
    y0: [f64; 2],
    periods: usize,
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<MapResult, ShootingError> {
    let s = segment_map(p, &Segments::single(periods), 0, y0, opts, cancel)?;
    Ok(MapResult {
        y: s.y,
        points: s.points,
        monodromy: s.monodromy,
        crossings: s.crossings,
        x_range: s.x_range,
        stats: s.stats,
    })
}

/// Solve `(M − I) d = −r` for the Newton step.
fn newton_step(m: [[f64; 2]; 2], r: [f64; 2]) -> Result<[f64; 2], ShootingError> {
    let (a, b, c, d) = (m[0][0] - 1.0, m[0][1], m[1][0], m[1][1] - 1.0);
    let det = a * d - b * c;
    let scale = a.abs().max(b.abs()).max(c.abs()).max(d.abs()).max(1.0);
    if det.is_nan() || det.abs() <= 1e-14 * scale * scale {
        return Err(ShootingError::Singular { det });
    }
    Ok([-(d * r[0] - b * r[1]) / det, -(-c * r[0] + a * r[1]) / det])
}

/// Find the period-`period` orbit nearest `guess` by Newton's method.
pub fn find_orbit(
    p: &DimensionlessParams,
    guess: [f64; 2],
    period: usize,
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<PeriodicOrbit, ShootingError> {
    p.validate()?;
    if !(1..=MAX_PERIOD).contains(&period) {
        return Err(ShootingError::Period { period });
    }
    let mut stats = SolverStats::default();
    let y = guess;
    let map = stroboscopic_map(p, y, period, opts, cancel)?;
    add_stats(&mut stats, map.stats);
    let growth = modulus(eigenvalues(map.monodromy)[0]);
    if growth > SEGMENT_GROWTH {
        return find_orbit_multiple(p, guess, Segments::for_growth(period, growth), opts, cancel);
    }
    let res = residual(y, map.y);
    let ((y, map), res, it) = damped_newton(
        ((y, map), res),
        period,
        opts,
        |(y, map)| newton_step(map.monodromy, [map.y[0] - y[0], map.y[1] - y[1]]),
        |(y, _), d, lambda| {
            let yt = [y[0] + lambda * d[0], y[1] + lambda * d[1]];
            let trial = stroboscopic_map(p, yt, period, opts, cancel)?;
            add_stats(&mut stats, trial.stats);
            let rt = residual(yt, trial.y);
            Ok(((yt, trial), rt))
        },
    )?;
    Ok(orbit_from(p, y, map, res, it, stats))
}

/// [`find_orbit`] by multiple shooting on `segments`, from the nodes along
/// the trajectory of `guess`.
pub fn find_orbit_multiple(
    p: &DimensionlessParams,
    guess: [f64; 2],
    segments: Segments,
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<PeriodicOrbit, ShootingError> {
    let mut stats = SolverStats::default();
    let nodes = trajectory_nodes(p, &segments, guess, opts, cancel)?;
    let (shot, iterations) = newton(p, &segments, nodes, opts, cancel, &mut stats)?;
    let mut orbit = shot.orbit(p);
    orbit.iterations = iterations;
    orbit.stats = stats;
    Ok(orbit)
}

fn orbit_from(
    p: &DimensionlessParams,
    y: [f64; 2],
    map: MapResult,
    residual: f64,
    iterations: usize,
    stats: SolverStats,
) -> PeriodicOrbit {
    let period = map.points.len();
    PeriodicOrbit {
        period,
        y,
        floquet: floquet(map.monodromy, period as f64 * p.period()),
        impact: impact(map.x_range[0], map.x_range[1], p.backlash, map.crossings),
        monodromy: map.monodromy,
        points: map.points,
        crossings: map.crossings,
        x_range: map.x_range,
        residual,
        iterations,
        stats,
        segments: Segments::single(period),
        nodes: vec![y],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit::floquet::modulus;

    fn linear(zeta: f64, c: f64, omega: f64) -> DimensionlessParams {
        DimensionlessParams {
            zeta,
            c,
            k1: 0.0,
            phi: 0.0,
            fn_: 0.1,
            fe: 0.05,
            omega,
            backlash: 0.0,
        }
    }

    /// Linear limit: M = exp(A T), multipliers exp((−ζc ± i√(c − ζ²c²)) T).
    #[test]
    fn linear_limit_multipliers_match_closed_form() {
        for (zeta, c, omega) in [(0.05, 1.0, 1.3), (0.1, 1.2247, 0.7), (0.02, 0.8, 2.5)] {
            let p = linear(zeta, c, omega);
            let orbit = find_orbit(&p, [0.0, 0.0], 1, &ShootingOptions::default(), None).unwrap();
            let t = p.period();
            let (re, im) = (-zeta * c, (c - zeta * zeta * c * c).sqrt());
            let mag = (re * t).exp();
            let (ex_re, ex_im) = (mag * (im * t).cos(), mag * (im * t).sin().abs());
            let mu = orbit.floquet.multipliers;
            assert!(orbit.residual <= 1e-10, "{}", orbit.residual);
            for z in mu {
                assert!((z[0] - ex_re).abs() < 1e-9, "{z:?} vs {ex_re} ± {ex_im}i");
                assert!(
                    (z[1].abs() - ex_im).abs() < 1e-9,
                    "{z:?} vs {ex_re} ± {ex_im}i"
                );
            }
            assert!((orbit.floquet.exponents[0] + zeta * c).abs() < 1e-9);
            assert!(orbit.floquet.stable);
            // the orbit's mean is the static deflection fn/c
            let mean = 0.5 * (orbit.x_range[0] + orbit.x_range[1]);
            assert!((mean - 0.1 / c).abs() < 1e-3, "{mean}");
        }
    }

    /// The fixed point found by Newton is the attractor brute force reaches,
    /// and det M obeys Liouville's formula through the impacts.
    #[test]
    fn impacting_orbit_is_the_attractor_and_obeys_liouville() {
        let p = DimensionlessParams {
            zeta: 0.05,
            c: 1.0,
            k1: 0.0,
            phi: 0.0,
            fn_: 0.1,
            fe: 0.05,
            omega: 0.9,
            backlash: 1.0,
        };
        let opts = ShootingOptions::default();
        let far = stroboscopic_map(&p, [1.1, 0.0], 400, &opts, None).unwrap();
        // Newton from the state 10 periods in converges onto the attractor.
        let near = stroboscopic_map(&p, [1.1, 0.0], 10, &opts, None).unwrap();
        let orbit = find_orbit(&p, near.y, 1, &opts, None).unwrap();
        assert!(orbit.crossings.iter().sum::<u64>() > 0, "{orbit:?}");
        let d = (far.y[0] - orbit.y[0])
            .abs()
            .max((far.y[1] - orbit.y[1]).abs());
        assert!(d < 1e-7, "brute force {:?} vs Newton {:?}", far.y, orbit.y);
        let m = orbit.monodromy;
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let expect = (-2.0 * p.zeta * p.c * p.period()).exp();
        assert!((det / expect - 1.0).abs() < 1e-8, "{det} vs {expect}");
        assert!(modulus(orbit.floquet.multipliers[0]) < 1.0);
        // Jacobian against finite differences of the map
        let h = 1e-6;
        let fx = |y| stroboscopic_map(&p, y, 1, &opts, None).unwrap().y;
        let (xp, xm) = (
            fx([orbit.y[0] + h, orbit.y[1]]),
            fx([orbit.y[0] - h, orbit.y[1]]),
        );
        assert!(((xp[0] - xm[0]) / (2.0 * h) - m[0][0]).abs() < 1e-5);
        assert!(((xp[1] - xm[1]) / (2.0 * h) - m[1][0]).abs() < 1e-5);
    }

    #[test]
    fn bad_period_and_no_orbit_are_errors() {
        let p = linear(0.05, 1.0, 1.3);
        let o = ShootingOptions::default();
        assert!(matches!(
            find_orbit(&p, [0.0, 0.0], 0, &o, None),
            Err(ShootingError::Period { period: 0 })
        ));
        assert!(matches!(
            find_orbit(&p, [0.0, 0.0], MAX_PERIOD + 1, &o, None),
            Err(ShootingError::Period { period: 129 })
        ));
        let o1 = ShootingOptions {
            max_iterations: 0,
            ..o
        };
        let e = find_orbit(&p, [5.0, 3.0], 1, &o1, None).unwrap_err();
        assert!(matches!(e, ShootingError::NoConvergence { .. }), "{e}");
        assert!(e.to_string().contains("residual"));
    }
}
