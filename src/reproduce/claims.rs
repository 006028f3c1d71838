//! The claims of the source's parameter studies (docs/model.md §14) and their
//! machine-checkable predicates.
//!
//! Conventions:
//! - The texts of each claim (the claim, what is checked, the discussion of a
//!   mismatch) are data, in `claims.md` beside this file; this module holds
//!   one predicate per claim id ([`PREDICATES`], in report order) and joins
//!   the two. A test checks that both list the same ids in the same order.
//! - A predicate reads only the regime labels and their evidence (period, λ1,
//!   0–1 K, impact) and, for the clearance study, the amplitude of x. It
//!   returns our result as text with its evidence, and whether it holds.
//! - "Regular" means periodic or quasi-periodic; "unresolved" points count as
//!   neither regular nor chaotic.

use super::evidence::{branches_at, census, count, evidence, num, opt, within};
use super::{Reproduction, StudyId};
use crate::analysis::RegimeKind;
use crate::bifurcation::{Direction, Sweep};
use crate::simulate::Simulation;

/// The claim texts, one block per claim (format described at the top of the file).
const TEXTS: &str = include_str!("claims.md");

/// A predicate: our result with its evidence, and whether the claim holds.
pub type Predicate = fn(&Reproduction) -> (String, bool);

/// One claim of the source with its predicate.
pub struct Claim {
    /// Stable id, e.g. "2.3".
    pub id: &'static str,
    /// The study it belongs to.
    pub study: StudyId,
    /// The claim, as the source makes it.
    pub claim: &'static str,
    /// What the predicate checks, precisely.
    pub check: &'static str,
    /// Why the model may disagree (printed only for a mismatch).
    pub discussion: &'static str,
    /// The predicate: result text with evidence, and whether it holds.
    pub eval: Predicate,
}

/// The evaluated claim.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimResult {
    /// Claim id.
    pub id: &'static str,
    /// Study.
    pub study: StudyId,
    /// The claim, as the source makes it.
    pub claim: String,
    /// What was checked.
    pub check: String,
    /// Our result with its evidence (period, λ1, K).
    pub result: String,
    /// Whether our result matches.
    pub matches: bool,
}

/// The texts of one claim, as read from `claims.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ClaimText {
    /// Claim id.
    pub id: &'static str,
    /// The claim, as the source makes it.
    pub claim: &'static str,
    /// What the predicate checks.
    pub check: &'static str,
    /// Discussion of a mismatch (may be empty).
    pub discussion: &'static str,
}

/// Every block of `claims.md`, in file order.
pub fn claim_texts() -> Vec<ClaimText> {
    let mut out: Vec<ClaimText> = Vec::new();
    for line in TEXTS.lines() {
        if let Some(id) = line.strip_prefix("## ") {
            out.push(ClaimText {
                id: id.trim(),
                ..ClaimText::default()
            });
            continue;
        }
        let Some(current) = out.last_mut() else {
            continue;
        };
        let field = |name: &str| line.strip_prefix(name).map(str::trim);
        if let Some(v) = field("claim:") {
            current.claim = v;
        } else if let Some(v) = field("check:") {
            current.check = v;
        } else if let Some(v) = field("discussion:") {
            current.discussion = v;
        }
    }
    out
}

/// The predicate of each claim id, in report order.
pub const PREDICATES: [(&str, StudyId, Predicate); 16] = [
    ("1.1", StudyId::Clearance, amplitude_grows_with_clearance),
    ("1.2", StudyId::Clearance, clearance_no_chaos),
    ("1.3", StudyId::Clearance, clearance_quasi_periodic),
    ("1.4", StudyId::Clearance, clearance_concentrated_poincare),
    ("2.1", StudyId::ErrorAmplitude, error_regular_low),
    ("2.2", StudyId::ErrorAmplitude, |r| {
        point_claim(r, "point-fe-0.04", |s| periodic_with(s, 1))
    }),
    ("2.3", StudyId::ErrorAmplitude, error_chaos_onset),
    ("2.4", StudyId::ErrorAmplitude, error_quasi_periodic_again),
    ("2.5", StudyId::ErrorAmplitude, error_chaos_again),
    ("3.1", StudyId::Speed, speed_mostly_chaotic),
    ("3.2", StudyId::Speed, speed_regular_window),
    ("3.3", StudyId::Speed, |r| {
        point_claim(r, "point-speed-3400", |s| periodic_with(s, 2))
    }),
    ("3.4", StudyId::Speed, |r| {
        point_claim(r, "point-speed-3500", |s| periodic_with(s, 5))
    }),
    ("3.5", StudyId::Speed, |r| {
        point_claim(r, "point-speed-4400", |s| periodic_with(s, 2))
    }),
    ("4.1", StudyId::Damping, damping_suppresses_chaos),
    ("4.2", StudyId::Damping, |r| {
        point_claim(r, "point-damping-0.15", |s| periodic_with(s, 1))
    }),
];

/// The claims of the source (docs/model.md §14), in order: each predicate of
/// [`PREDICATES`] with its texts from `claims.md`.
pub fn claims() -> Vec<Claim> {
    let texts = claim_texts();
    PREDICATES
        .iter()
        .map(|&(id, study, eval)| {
            let text = texts
                .iter()
                .find(|t| t.id == id)
                .copied()
                .unwrap_or_default();
            Claim {
                id,
                study,
                claim: text.claim,
                check: text.check,
                discussion: text.discussion,
                eval,
            }
        })
        .collect()
}

/// Evaluate every claim on a reproduction.
pub fn evaluate(r: &Reproduction) -> Vec<ClaimResult> {
    claims()
        .into_iter()
        .map(|c| {
            let (result, matches) = (c.eval)(r);
            ClaimResult {
                id: c.id,
                study: c.study,
                claim: c.claim.into(),
                check: c.check.into(),
                result,
                matches,
            }
        })
        .collect()
}

fn is_regular(k: RegimeKind) -> bool {
    matches!(k, RegimeKind::Periodic | RegimeKind::QuasiPeriodic)
}

fn point_claim(r: &Reproduction, preset: &str, ok: impl Fn(&Simulation) -> bool) -> (String, bool) {
    let pr = r.point(preset);
    let s = &pr.simulation;
    let sw = &r.study(pr.point.study).sweep;
    (
        format!(
            "{}: {}; sweep branches there: {}",
            preset,
            evidence(&s.regime),
            branches_at(sw, pr.point.value)
        ),
        ok(s),
    )
}

fn periodic_with(s: &Simulation, p: usize) -> bool {
    s.regime.kind == RegimeKind::Periodic && s.regime.evidence.period == Some(p)
}

/// Spearman rank correlation (ties get their mean rank).
pub(super) fn spearman(xs: &[f64], ys: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        let mut i = 0;
        while i < idx.len() {
            let mut j = i;
            while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
                j += 1;
            }
            for &k in &idx[i..=j] {
                r[k] = 0.5 * (i + j) as f64;
            }
            i = j + 1;
        }
        r
    }
    let (a, b) = (ranks(xs), ranks(ys));
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(&b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    if va == 0.0 || vb == 0.0 {
        0.0
    } else {
        cov / (va * vb).sqrt()
    }
}

/// Chaotic fraction of the points in [lo, hi], with a census.
fn chaos_fraction(sw: &Sweep, lo: f64, hi: f64) -> (f64, String) {
    let pts = within(sw, lo, hi);
    let f = count(&pts, RegimeKind::Chaotic) as f64 / pts.len().max(1) as f64;
    (f, census(&pts))
}

/// 1.1: Spearman ρ(b, A) ≥ 0.8 and A(0.8 mm) > 1.05 A(0).
fn amplitude_grows_with_clearance(r: &Reproduction) -> (String, bool) {
    let a = &r.study(StudyId::Clearance).amplitude;
    let xs: Vec<f64> = a.iter().map(|q| q.0).collect();
    let ys: Vec<f64> = a.iter().map(|q| q.1).collect();
    let rho = spearman(&xs, &ys);
    let (first, last) = (ys[0], ys[ys.len() - 1]);
    let list = a
        .iter()
        .step_by((a.len() / 5).max(1))
        .map(|q| format!("A({}) = {:.4}", num(q.0), q.1))
        .collect::<Vec<_>>()
        .join(", ");
    let mean_rho = spearman(&xs, &a.iter().map(|q| q.2).collect::<Vec<_>>());
    (
        format!(
            "ρ = {:.2}; {list}, A(0.8) = {last:.4}; mean x: ρ = {mean_rho:.2}",
            rho
        ),
        rho >= 0.8 && last > 1.05 * first,
    )
}

/// 1.2: no chaotic point in either direction.
fn clearance_no_chaos(r: &Reproduction) -> (String, bool) {
    let pts = within(&r.study(StudyId::Clearance).sweep, 0.0, 0.8);
    (
        format!("up + down: {}", census(&pts)),
        count(&pts, RegimeKind::Chaotic) == 0,
    )
}

/// 1.3: at least half of the points quasi-periodic.
fn clearance_quasi_periodic(r: &Reproduction) -> (String, bool) {
    let pts = within(&r.study(StudyId::Clearance).sweep, 0.0, 0.8);
    let q = count(&pts, RegimeKind::QuasiPeriodic);
    (
        format!("{q} of {} quasi-periodic ({})", pts.len(), census(&pts)),
        2 * q >= pts.len(),
    )
}

/// 1.4: the b = 0.4 mm point is not chaotic and its Poincaré x spread is
/// at most a quarter of its peak-to-peak x.
fn clearance_concentrated_poincare(r: &Reproduction) -> (String, bool) {
    let s = &r.point("point-clearance-0.4mm").simulation;
    let (lo, hi) = s
        .poincare
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q[0]), b.max(q[0]))
        });
    let spread = hi - lo;
    let pp = s.x_range[1] - s.x_range[0];
    let (text, _) = point_claim(r, "point-clearance-0.4mm", |_| true);
    (
        format!(
            "{text}; Poincaré x spread {} vs peak-to-peak x {}",
            num(spread),
            num(pp)
        ),
        s.regime.kind != RegimeKind::Chaotic && spread <= 0.25 * pp,
    )
}

/// 2.1: every point with 0.01 ≤ f_e ≤ 0.06 regular.
fn error_regular_low(r: &Reproduction) -> (String, bool) {
    all_regular_within(&r.study(StudyId::ErrorAmplitude).sweep, 0.01, 0.06)
}

/// Every point (up and down) with `lo` ≤ value ≤ `hi` regular, with the census.
fn all_regular_within(sw: &Sweep, lo: f64, hi: f64) -> (String, bool) {
    let pts = within(sw, lo, hi);
    let ok = pts.iter().all(|p| is_regular(p.regime.kind));
    (format!("up + down: {}", census(&pts)), ok)
}

/// 2.3: chaos sets in (up sweep) within [0.055, 0.08] and holds at least
/// half of (0.065, 0.19].
fn error_chaos_onset(r: &Reproduction) -> (String, bool) {
    let sw = &r.study(StudyId::ErrorAmplitude).sweep;
    let onset = sw
        .points
        .iter()
        .filter(|p| p.direction == Direction::Up)
        .find(|p| p.regime.kind == RegimeKind::Chaotic)
        .map(|p| p.value);
    let (f, c) = chaos_fraction(sw, 0.0650001, 0.19);
    let pt = &r.point("point-fe-0.1").simulation;
    (
        format!(
            "first chaotic f_e (up) {}; chaotic fraction in (0.065, 0.19] {:.0} % ({c}); point-fe-0.1: {}",
            opt(onset),
            100.0 * f,
            evidence(&pt.regime)
        ),
        onset.is_some_and(|o| (0.055..=0.08).contains(&o)) && f >= 0.5,
    )
}

/// 2.4: the f_e = 0.2 point quasi-periodic (its sweep neighbours shown).
fn error_quasi_periodic_again(r: &Reproduction) -> (String, bool) {
    let (text, ok) = point_claim(r, "point-fe-0.2", |s| {
        s.regime.kind == RegimeKind::QuasiPeriodic
    });
    let sw = &r.study(StudyId::ErrorAmplitude).sweep;
    let step = (0.3 - 0.0) / (r.resolution.error_steps - 1) as f64;
    (
        format!(
            "{text}; neighbours f_e = {}: {}, f_e = {}: {}",
            num(0.2 - step),
            branches_at(sw, 0.2 - step),
            num(0.2 + step),
            branches_at(sw, 0.2 + step)
        ),
        ok,
    )
}

/// 2.5: at least half of [0.22, 0.3] chaotic.
fn error_chaos_again(r: &Reproduction) -> (String, bool) {
    let (f, c) = chaos_fraction(&r.study(StudyId::ErrorAmplitude).sweep, 0.22, 0.3);
    (
        format!("chaotic fraction {:.0} % ({c})", 100.0 * f),
        f >= 0.5,
    )
}

/// 3.1: more than half of all speeds chaotic.
fn speed_mostly_chaotic(r: &Reproduction) -> (String, bool) {
    let sw = &r.study(StudyId::Speed).sweep;
    let (f, c) = chaos_fraction(sw, 100.0, 9000.0);
    let chaotic: Vec<f64> = sw
        .points
        .iter()
        .filter(|p| p.regime.kind == RegimeKind::Chaotic)
        .map(|p| p.value)
        .collect();
    let span = match (
        chaotic.iter().copied().reduce(f64::min),
        chaotic.iter().copied().reduce(f64::max),
    ) {
        (Some(a), Some(b)) => format!("; chaos only within {a:.0}–{b:.0} rpm"),
        _ => String::new(),
    };
    (
        format!("chaotic fraction {:.0} % ({c}){span}", 100.0 * f),
        f > 0.5,
    )
}

/// 3.2: every point with 3400 ≤ n ≤ 5100 rpm regular.
fn speed_regular_window(r: &Reproduction) -> (String, bool) {
    all_regular_within(&r.study(StudyId::Speed).sweep, 3400.0, 5100.0)
}

/// 4.1: some chaotic point with ζ < 0.1 and none with ζ ≥ 0.15.
fn damping_suppresses_chaos(r: &Reproduction) -> (String, bool) {
    let sw = &r.study(StudyId::Damping).sweep;
    let low = within(sw, 0.05, 0.0999999);
    let high = within(sw, 0.15, 0.2);
    (
        format!("ζ < 0.1: {}; ζ ≥ 0.15: {}", census(&low), census(&high)),
        count(&low, RegimeKind::Chaotic) > 0 && count(&high, RegimeKind::Chaotic) == 0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_basic() {
        assert!((spearman(&[1.0, 2.0, 3.0], &[2.0, 4.0, 9.0]) - 1.0).abs() < 1e-12);
        assert!((spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        assert_eq!(spearman(&[1.0, 2.0], &[1.0, 1.0]), 0.0);
    }

    #[test]
    fn every_predicate_has_its_texts_and_every_text_a_predicate() {
        let texts: Vec<&str> = claim_texts().iter().map(|t| t.id).collect();
        let ids: Vec<&str> = PREDICATES.iter().map(|p| p.0).collect();
        assert_eq!(texts, ids, "claims.md and PREDICATES disagree");
        for t in claim_texts() {
            assert!(!t.claim.is_empty(), "{}: no claim text", t.id);
            assert!(!t.check.is_empty(), "{}: no check text", t.id);
        }
    }

    #[test]
    fn claims_carry_their_texts() {
        let all = claims();
        let c = all.iter().find(|c| c.id == "2.2").unwrap();
        assert_eq!(c.claim, "f_e = 0.04: stable period-1");
        assert_eq!(c.study, StudyId::ErrorAmplitude);
        assert!(
            all.iter()
                .find(|c| c.id == "1.2")
                .unwrap()
                .discussion
                .is_empty()
        );
    }
}
