//! Summaries of the stiffness curve: its Fourier fit, the mean stiffness of
//! the single- and double-contact zones and the mean compliance share of each
//! component.
//!
//! Fourier: k_m = mean over the M samples; a_n, b_n = (2/M) Σ k cos/sin(2πn·pos);
//! amplitude_n = √(a_n²+b_n²)/k_m, phase φ_n = atan2(−b_n, a_n).

use super::results::{Breakdown, CurvePoint, Harmonic};
use super::terms::Components;
use std::f64::consts::PI;

/// Fourier fit, orders 1..=8.
pub(super) fn harmonics_of(curve: &[CurvePoint], km: f64) -> Vec<Harmonic> {
    let mpos = curve.len() as f64;
    (1..=8)
        .map(|n| {
            let (mut a, mut b) = (0.0, 0.0);
            for p in curve {
                let (sn, cs) = (2.0 * PI * n as f64 * p.position).sin_cos();
                a += p.k * cs;
                b += p.k * sn;
            }
            a *= 2.0 / mpos;
            b *= 2.0 / mpos;
            Harmonic {
                order: n,
                amplitude: (a * a + b * b).sqrt() / km,
                phase: (-b).atan2(a),
            }
        })
        .collect()
}

/// Mean k over the positions with exactly `np` pairs in contact.
pub(super) fn zone_mean(curve: &[CurvePoint], np: usize) -> Option<f64> {
    let v: Vec<f64> = curve
        .iter()
        .filter(|p| p.pairs.len() == np)
        .map(|p| p.k)
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Mean compliance shares over all (position, pair) samples.
pub(super) fn breakdown_of(curve: &[CurvePoint]) -> Breakdown {
    let mut sum = Components::default();
    let mut count = 0usize;
    for pc in curve.iter().flat_map(|p| p.pairs.iter()) {
        let ks = &pc.components;
        let tot: f64 = ks.values().map(|k| 1.0 / k).sum();
        sum.add(&ks.map(|k| 1.0 / k / tot));
        count += 1;
    }
    let n = count.max(1) as f64;
    Breakdown {
        shares: sum.map(|v| v / n),
    }
}
