//! Turning points of an orbit — the local extrema of x, where v = 0 —
//! located exactly by a switching function on v, and the contact crossings
//! and extreme displacements they imply, independent of the solver's steps.
//!
//! # Conventions
//!
//! * A turning point is `[τ, x]` with `τ ∈ (0, p·T]` from the orbit's phase-0
//!   point, in time order; `x` is C¹ (v is continuous across `x = ±β_b`), so
//!   every local extremum is a zero of v, located by the solver's event
//!   root finder to its tolerances (the same rtol/atol as the shooting).
//! * Between two consecutive turning points x is monotone, so the contact
//!   crossings of a level `s` per orbit are the cyclically consecutive pairs
//!   of turning points on either side of `s` ([`crossings`]). A grazing
//!   (an extremum on `±β_b`) is then a zero of a smooth function of the
//!   parameter, `x_i − s`, instead of the step at which the solver's sign
//!   test at step ends first sees a shallow excursion.

use std::sync::atomic::AtomicBool;

use crate::dimensionless::DimensionlessParams;
use crate::equation::GearOde;
use crate::orbit::segments::Segments;
use crate::orbit::shooting::{ShootingError, ShootingOptions};
use crate::solver::{Dopri5, MAX_EVENTS, OdeSystem, StepControl};

/// The gear equation with a third switching function `g2 = v`.
struct TurningOde {
    ode: GearOde,
}

impl OdeSystem<2> for TurningOde {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        self.ode.rhs(t, y, dydt);
    }

    fn event_count(&self) -> usize {
        3
    }

    #[inline]
    fn events(&self, _t: f64, y: &[f64; 2], g: &mut [f64; MAX_EVENTS]) {
        let b = self.ode.p.backlash;
        g[0] = y[0] - b;
        g[1] = y[0] + b;
        g[2] = y[1];
    }
}

/// The turning points `[τ, x]` of `periods` mesh periods from `y0` at τ = 0.
pub fn turning_points(
    p: &DimensionlessParams,
    y0: [f64; 2],
    periods: usize,
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<[f64; 2]>, ShootingError> {
    segment_turning_points(p, &Segments::single(periods), 0, y0, opts, cancel)
}

/// The turning points `[τ, x]` of segment `j` of `seg` from its node `y0`
/// (τ from the orbit's phase-0 point).
pub fn segment_turning_points(
    p: &DimensionlessParams,
    seg: &Segments,
    j: usize,
    y0: [f64; 2],
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<[f64; 2]>, ShootingError> {
    let e = segment_extrema(p, seg, j, y0, opts, cancel)?;
    Ok(e.into_iter().map(|[t, x, _]| [t, x]).collect())
}

/// [`segment_turning_points`] with the kind of each, `[τ, x, k]`: `k = +1`
/// for a maximum (x″ < 0 there), `−1` for a minimum.
pub fn segment_extrema(
    p: &DimensionlessParams,
    seg: &Segments,
    j: usize,
    y0: [f64; 2],
    opts: &ShootingOptions,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<[f64; 3]>, ShootingError> {
    let options = opts.solver();
    let ode = TurningOde {
        ode: GearOde { p: *p },
    };
    let period = p.period();
    let (a, b) = (seg.starts[j], seg.end(j));
    let mut s = Dopri5::new(ode, seg.time(a, period), y0, options)?;
    let mut ctl = StepControl {
        cancel,
        progress: None,
    };
    let mut out = Vec::new();
    let t_end = seg.time(b, period);
    let mut stops: Vec<f64> = (a.k + 1..=b.k).map(|k| k as f64 * period).collect();
    if b.i != 0 {
        stops.push(t_end);
    }
    for t in stops {
        s.advance_to_with_events(
            t,
            None,
            |_, _| {},
            |t, e, y| {
                if e == 2 {
                    let mut d = [0.0; 2];
                    GearOde { p: *p }.rhs(t, y, &mut d);
                    out.push([t, y[0], if d[1] < 0.0 { 1.0 } else { -1.0 }]);
                }
            },
            &mut ctl,
        )?;
    }
    Ok(out)
}

/// Crossings of `level` per orbit implied by the cyclic sequence of turning
/// points: consecutive extrema (the last with the first) on either side.
pub fn level_crossings(turning: &[[f64; 2]], level: f64) -> u64 {
    let n = turning.len();
    (0..n)
        .filter(|&i| {
            let (a, b) = (turning[i][1] - level, turning[(i + 1) % n][1] - level);
            a * b < 0.0
        })
        .count() as u64
}

/// Crossings of `[+β_b, −β_b]` per orbit (none when `β_b = 0`).
pub fn crossings(turning: &[[f64; 2]], backlash: f64) -> [u64; 2] {
    if backlash <= 0.0 {
        return [0, 0];
    }
    [
        level_crossings(turning, backlash),
        level_crossings(turning, -backlash),
    ]
}

/// Smallest and largest x of the turning points (`None` without any).
pub fn x_range(turning: &[[f64; 2]]) -> Option<[f64; 2]> {
    let xs = turning.iter().map(|q| q[1]);
    let lo = xs.clone().fold(f64::INFINITY, f64::min);
    let hi = xs.fold(f64::NEG_INFINITY, f64::max);
    (lo <= hi).then_some([lo, hi])
}

/// `+1` for a local maximum, `−1` for a minimum (from the cyclic neighbours).
pub fn kind(turning: &[[f64; 2]], i: usize) -> f64 {
    let n = turning.len();
    let next = turning[(i + 1) % n][1];
    if turning[i][1] >= next { 1.0 } else { -1.0 }
}

/// The turning point of `kind` nearest (cyclically, period `period_tau`) to τ.
pub fn nearest(turning: &[[f64; 2]], tau: f64, kind_wanted: f64, period_tau: f64) -> Option<f64> {
    let gap = |t: f64| {
        let d = (t - tau).rem_euclid(period_tau);
        d.min(period_tau - d)
    };
    (0..turning.len())
        .filter(|&i| turning.len() < 2 || kind(turning, i) == kind_wanted)
        .min_by(|&a, &b| gap(turning[a][0]).total_cmp(&gap(turning[b][0])))
        .map(|i| turning[i][1])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Free flight of the linear equation: x(τ) = x̄ + A cos(ωτ) in the steady
    /// state has its extrema at ωτ = 0, π, with values x̄ ± A.
    #[test]
    fn extrema_of_the_linear_steady_state_are_exact() {
        let p = DimensionlessParams {
            zeta: 0.05,
            c: 1.0,
            k1: 0.0,
            phi: 0.0,
            fn_: 0.1,
            fe: 0.05,
            omega: 1.3,
            backlash: 0.0,
        };
        let opts = ShootingOptions::default();
        let o = crate::orbit::find_orbit(&p, [0.0, 0.0], 1, &opts, None).unwrap();
        let tp = turning_points(&p, o.y, 1, &opts, None).unwrap();
        assert_eq!(tp.len(), 2, "{tp:?}");
        // Closed form: x = fn/c + Re(X e^{iωτ}), X = fe ω² / (c − ω² + 2iζcω).
        let (w, c, z) = (p.omega, p.c, p.zeta);
        let (re, im) = (c - w * w, 2.0 * z * c * w);
        let amp = p.fe * w * w / re.hypot(im);
        let mean = p.fn_ / c;
        let r = x_range(&tp).unwrap();
        assert!(
            (r[1] - (mean + amp)).abs() < 1e-9,
            "{r:?} vs {}",
            mean + amp
        );
        assert!(
            (r[0] - (mean - amp)).abs() < 1e-9,
            "{r:?} vs {}",
            mean - amp
        );
        assert_eq!(level_crossings(&tp, mean), 2);
        assert_eq!(level_crossings(&tp, mean + 2.0 * amp), 0);
        assert_eq!(crossings(&tp, 0.0), [0, 0]);
        let k = kind(&tp, 0);
        assert_eq!(k, -kind(&tp, 1));
    }
}
