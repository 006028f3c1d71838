//! Text of the evidence behind the reproduction report: numbers, regime
//! censuses and intervals of a sweep, the branches at a value, and the values
//! where the up and down branches differ (coexisting attractors).
//!
//! Conventions: numbers are [`crate::numfmt::report`]'s (a proper minus sign `−`, U+2212); labels are the
//! short forms `P2`, `QP`, `chaotic`, `unresolved`; sweep values are matched
//! with a relative tolerance of 1e-9.

use crate::analysis::{Regime, RegimeKind};
use crate::bifurcation::{Direction, Sweep, SweepPoint};

pub(super) use crate::numfmt::report as num;

/// The 0–1 test's K with 2 decimals and a minus sign `−`.
pub(super) fn k_text(k: f64) -> String {
    crate::numfmt::true_minus(&format!("{k:.2}"))
}

pub(super) fn opt(v: Option<f64>) -> String {
    v.map_or("—".into(), num)
}

/// "period-2 (λ1 = −0.061, K = 0.02, single-sided)".
pub fn evidence(r: &Regime) -> String {
    format!(
        "{} (λ1 = {}, K = {}, {} impact)",
        r.label(),
        opt(r.evidence.lyapunov),
        r.evidence.zero_one_k.map_or("—".into(), k_text),
        r.evidence.impact
    )
}

/// Points of a sweep with value in [lo, hi] (a relative tolerance on the ends).
pub(super) fn within(sw: &Sweep, lo: f64, hi: f64) -> Vec<&SweepPoint> {
    let tol = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
    sw.points
        .iter()
        .filter(|p| p.value >= lo - tol && p.value <= hi + tol)
        .collect()
}

/// Counts of each regime among `pts`: "12 P1, 3 P2, 5 chaotic".
pub(super) fn census(pts: &[&SweepPoint]) -> String {
    let mut labels: Vec<(String, usize)> = Vec::new();
    for p in pts {
        let l = short_label(&p.regime);
        match labels.iter_mut().find(|(n, _)| *n == l) {
            Some((_, c)) => *c += 1,
            None => labels.push((l, 1)),
        }
    }
    labels.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    labels
        .iter()
        .map(|(l, c)| format!("{c} {l}"))
        .collect::<Vec<_>>()
        .join(", ")
}

pub(super) fn short_label(r: &Regime) -> String {
    match (r.kind, r.evidence.period) {
        (RegimeKind::Periodic, Some(p)) => format!("P{p}"),
        (RegimeKind::QuasiPeriodic, _) => "QP".into(),
        (k, _) => k.as_str().into(),
    }
}

pub(super) fn count(pts: &[&SweepPoint], kind: RegimeKind) -> usize {
    pts.iter().filter(|p| p.regime.kind == kind).count()
}

/// The sweep labels at one value, both directions: "up P2, down P2".
pub(super) fn branches_at(sw: &Sweep, v: f64) -> String {
    let pts = within(sw, v, v);
    if pts.is_empty() {
        return "not on the sweep grid".into();
    }
    pts.iter()
        .map(|p| format!("{} {}", p.direction.as_str(), short_label(&p.regime)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Values where the up and down branches disagree (label, or the Poincaré
/// mean of two periodic orbits): coexisting attractors.
pub fn coexisting(sw: &Sweep) -> Vec<(f64, String, String)> {
    let up: Vec<&SweepPoint> = sw
        .points
        .iter()
        .filter(|p| p.direction == Direction::Up)
        .collect();
    let mut out = Vec::new();
    for d in sw.points.iter().filter(|p| p.direction == Direction::Down) {
        let Some(u) = up
            .iter()
            .find(|u| (u.value - d.value).abs() <= 1e-9 * (1.0 + d.value.abs()))
        else {
            continue;
        };
        let (mut lu, mut ld) = (short_label(&u.regime), short_label(&d.regime));
        let mean = |p: &SweepPoint| p.poincare_x.iter().sum::<f64>() / p.poincare_x.len() as f64;
        if lu != ld {
            out.push((d.value, lu, ld));
        } else if u.regime.kind == RegimeKind::Periodic && different_orbits(u, d) {
            lu.push_str(&format!(" at x̄ {:.4}", mean(u)));
            ld.push_str(&format!(" at x̄ {:.4}", mean(d)));
            out.push((d.value, lu, ld));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Whether two periodic points of equal period are different orbits: the
/// sorted x of one period of each differ by more than 1e-3 (relative).
fn different_orbits(a: &SweepPoint, b: &SweepPoint) -> bool {
    let p = a.regime.evidence.period.unwrap_or(1).max(1);
    let last = |q: &SweepPoint| {
        let n = q.poincare_x.len();
        let mut v: Vec<f64> = q.poincare_x[n.saturating_sub(p)..].to_vec();
        v.sort_by(f64::total_cmp);
        v
    };
    let (x, y) = (last(a), last(b));
    let scale = 1.0 + x.iter().chain(&y).fold(0.0f64, |m, v| m.max(v.abs()));
    x.len() != y.len() || x.iter().zip(&y).any(|(u, v)| (u - v).abs() > 1e-3 * scale)
}

/// Regime intervals along one direction: "0–0.06 P1, 0.065–0.08 P2, …".
pub(super) fn intervals(sw: &Sweep, dir: Direction) -> String {
    let mut pts: Vec<&SweepPoint> = sw.points.iter().filter(|p| p.direction == dir).collect();
    pts.sort_by(|a, b| a.value.total_cmp(&b.value));
    let mut out: Vec<(f64, f64, String)> = Vec::new();
    for p in pts {
        let l = short_label(&p.regime);
        match out.last_mut() {
            Some((_, hi, last)) if *last == l => *hi = p.value,
            _ => out.push((p.value, p.value, l)),
        }
    }
    let n = out.len();
    let text: Vec<String> = out
        .iter()
        .take(40)
        .map(|(a, b, l)| {
            if a == b {
                format!("{} {l}", num(*a))
            } else {
                format!("{}–{} {l}", num(*a), num(*b))
            }
        })
        .collect();
    format!("{}{}", text.join(", "), if n > 40 { ", …" } else { "" })
}
