//! Period detection on a sequence of Poincaré (stroboscopic) points
//! `P_i = (x_i, v_i)`, one per mesh period.
//!
//! # Rule (precisely)
//!
//! Given `points` (all of them are used: pass only post-transient points),
//! `n = points.len()`, the detected period is the smallest `p` in
//! `1..=max_period` with `n ≥ MIN_REPEATS · p` (so every phase of the orbit is
//! seen at least [`MIN_REPEATS`] times) such that
//!
//! ```text
//! |P_{i+p} − P_i| ≤ rel_tol · scale   for every i in 0..n−p,
//! ```
//!
//! where `|·|` is the Euclidean norm in the `(x, v)` plane and
//!
//! ```text
//! scale = max( spread, magnitude, SCALE_FLOOR ),
//! spread    = diagonal of the bounding box: √((x_max−x_min)² + (v_max−v_min)²),
//! magnitude = max_i |P_i|.
//! ```
//!
//! `magnitude` keeps the tolerance meaningful for a period-1 orbit (zero
//! spread); `spread` dominates for a large orbit around the origin (small
//! magnitude of some points, large excursion).
//! [`SCALE_FLOOR`] `= 1e-12` (absolute) is only reached when every point is
//! within `1e-12` of the origin. With `rel_tol ≈ 10³·rtol` (docs/model.md §8.6) the
//! test accepts orbits converged to solver accuracy.
//!
//! `None` if no such `p` exists, if `max_period == 0`, if fewer than
//! `MIN_REPEATS` points are given, if `rel_tol` is negative or non-finite, or
//! if any coordinate is non-finite.

/// Each phase of a candidate period must be observed this many times.
pub const MIN_REPEATS: usize = 4;
/// Absolute floor of the tolerance scale.
pub const SCALE_FLOOR: f64 = 1e-12;

/// The tolerance scale `max(spread, magnitude, SCALE_FLOOR)` used by
/// [`detect_period`] (see the [module docs](self)).
pub fn point_scale(points: &[[f64; 2]]) -> f64 {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let mut magnitude = 0.0f64;
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
        magnitude = magnitude.max(p[0].hypot(p[1]));
    }
    let spread = if points.is_empty() {
        0.0
    } else {
        (hi[0] - lo[0]).hypot(hi[1] - lo[1])
    };
    spread.max(magnitude).max(SCALE_FLOOR)
}

/// Smallest `p ≤ max_period` toward which the Poincaré points are still
/// converging: the RMS of `|P_{i+p} − P_i|` over the last quarter of the
/// record is below [`CONVERGING_RATIO`] times its value over the first quarter,
/// and below `1e-2 · scale` (nearly closed). Returns `(p, ratio)`. This is the
/// slow approach to a periodic orbit near a bifurcation, where λ1 < 0 is tiny
/// and [`detect_period`]'s tolerance is not yet met; a torus or chaos does not
/// contract like this.
pub fn converging_period(points: &[[f64; 2]], max_period: usize) -> Option<(usize, f64)> {
    let n = points.len();
    if points
        .iter()
        .any(|q| !(q[0].is_finite() && q[1].is_finite()))
    {
        return None;
    }
    let scale = point_scale(points);
    (1..=max_period).find_map(|p| {
        if n < 8 * p {
            return None;
        }
        let m = n - p;
        let q = m / 4;
        let rms = |range: std::ops::Range<usize>| {
            let len = range.len().max(1) as f64;
            (range
                .map(|i| {
                    let (a, b) = (points[i], points[i + p]);
                    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
                })
                .sum::<f64>()
                / len)
                .sqrt()
        };
        let (first, last) = (rms(0..q), rms(m - q..m));
        let ratio = last / first;
        (first > 0.0 && ratio < CONVERGING_RATIO && last < 1e-2 * scale).then_some((p, ratio))
    })
}

/// Contraction (last quarter / first quarter) that counts as converging.
pub const CONVERGING_RATIO: f64 = 0.2;

/// Smallest period `p ≤ max_period` of the Poincaré points within
/// `rel_tol · scale`; see the [module docs](self) for the exact rule.
pub fn detect_period(points: &[[f64; 2]], max_period: usize, rel_tol: f64) -> Option<usize> {
    let n = points.len();
    if max_period == 0
        || n < MIN_REPEATS
        || !rel_tol.is_finite()
        || rel_tol < 0.0
        || points.iter().flatten().any(|v| !v.is_finite())
    {
        return None;
    }
    let tol = rel_tol * point_scale(points);
    (1..=max_period)
        .take_while(|&p| n >= MIN_REPEATS * p)
        .find(|&p| {
            points
                .iter()
                .zip(&points[p..])
                .all(|(a, b)| (b[0] - a[0]).hypot(b[1] - a[1]) <= tol)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A period-p orbit: p distinct points on a curve, repeated, with a
    /// deterministic perturbation of relative size `eps`.
    fn orbit(p: usize, n: usize, eps: f64) -> Vec<[f64; 2]> {
        let mut s = 0x2545_F491_4F6C_DD1Du64;
        (0..n)
            .map(|i| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                let u = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                let k = (i % p) as f64;
                [
                    1.0 + 0.3 * (1.7 * k).sin() + eps * u,
                    -0.2 * (0.9 * k).cos() + eps * u,
                ]
            })
            .collect()
    }

    #[test]
    fn detects_periods_1_2_5_32() {
        for p in [1, 2, 5, 32] {
            let pts = orbit(p, 200, 1e-9);
            assert_eq!(detect_period(&pts, 32, 1e-6), Some(p), "period {p}");
        }
        // An exact constant point at the origin (scale = floor) is period 1.
        assert_eq!(detect_period(&[[0.0, 0.0]; 10], 32, 1e-6), Some(1));
    }

    #[test]
    fn noise_above_tolerance_is_no_period() {
        for p in [1, 2, 5] {
            let pts = orbit(p, 200, 1e-3);
            assert_eq!(detect_period(&pts, 32, 1e-6), None, "period {p}");
        }
    }

    #[test]
    fn quasi_periodic_circle_map_has_no_period() {
        // Rigid rotation by the golden mean on a circle of radius 0.5 at (1, 0).
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let pts: Vec<[f64; 2]> = (0..500)
            .map(|i| {
                let a = std::f64::consts::TAU * g * i as f64;
                [1.0 + 0.5 * a.cos(), 0.5 * a.sin()]
            })
            .collect();
        assert_eq!(detect_period(&pts, 32, 1e-6), None);
        // Even a loose tolerance does not find a period ≤ 32 …
        assert_eq!(detect_period(&pts, 32, 1e-3), None);
    }

    #[test]
    fn too_few_points_and_bad_input() {
        let pts = orbit(32, 100, 0.0); // 100 < 4·32
        assert_eq!(detect_period(&pts, 32, 1e-6), None);
        assert_eq!(detect_period(&orbit(1, 3, 0.0), 32, 1e-6), None);
        assert_eq!(detect_period(&orbit(1, 10, 0.0), 0, 1e-6), None);
        assert_eq!(detect_period(&orbit(1, 10, 0.0), 4, f64::NAN), None);
        assert_eq!(detect_period(&orbit(1, 10, 0.0), 4, -1.0), None);
        let mut bad = orbit(1, 10, 0.0);
        bad[3][1] = f64::INFINITY;
        assert_eq!(detect_period(&bad, 4, 1e-6), None);
        // Smallest period wins.
        assert_eq!(detect_period(&orbit(2, 64, 0.0), 16, 0.0), Some(2));
    }

    #[test]
    fn slow_convergence_to_a_period_is_recognised() {
        // A period-3 orbit approached at a contraction of 0.99 per period.
        let orbit = [[0.2, 0.1], [0.7, -0.3], [-0.4, 0.5]];
        let pts: Vec<[f64; 2]> = (0..600)
            .map(|i| {
                let e = 0.3 * 0.99f64.powi(i as i32);
                let o = orbit[i % 3];
                [o[0] + e * (i as f64).cos(), o[1] + e]
            })
            .collect();
        assert_eq!(
            detect_period(&pts, 32, 1e-5),
            None,
            "not yet within tolerance"
        );
        let (p, ratio) = converging_period(&pts, 32).unwrap();
        assert_eq!(p, 3);
        assert!(ratio < CONVERGING_RATIO, "{ratio}");
        // A quasi-periodic circle never contracts.
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let qp: Vec<[f64; 2]> = (0..600)
            .map(|i| {
                let a = std::f64::consts::TAU * g * i as f64;
                [a.cos(), a.sin()]
            })
            .collect();
        assert_eq!(converging_period(&qp, 32), None);
    }
}
