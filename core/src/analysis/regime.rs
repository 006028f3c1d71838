//! Regime labels (periodic / quasi-periodic / chaotic / unresolved) and
//! impact classes, each decided from explicit evidence that travels with the
//! label (docs/model.md §8.8).
//!
//! # Conventions
//!
//! * Serialised names (serde, kebab-case): [`RegimeKind`] → `"periodic"`,
//!   `"quasi-periodic"`, `"chaotic"`, `"unresolved"`; [`ImpactClass`] →
//!   `"none"`, `"single-sided"`, `"double-sided"`. `as_str()` and `Display`
//!   give the same strings.
//! * Lyapunov exponents and the threshold δ are **per unit of dimensionless
//!   time τ** (see [`lyapunov_threshold`] for why not per mesh period).
//! * Non-finite evidence values (`NaN`, `±∞`) are treated as unknown; a
//!   `period` of `Some(0)` is treated as no period.
//! * [`Regime`] copies the evidence verbatim (so `period` may be `Some` for an
//!   unresolved regime); `kind` is the verdict and `reason` the sentence that
//!   justifies it, numbers printed by [`crate::numfmt::prose`] (3 decimals,
//!   minus sign `−`).
//!
//! # Rule ([`classify`], in this order)
//!
//! 1. Period `p` detected and (`λ1 < 0` or `λ1` unknown) → **periodic**
//!    (the 0–1 test is not consulted: it is unreliable on short periodic
//!    series and a repeating Poincaré set is direct evidence).
//! 2. Period detected but `λ1 ≥ 0` → unresolved (the evidence disagrees).
//! 3. No period, `λ1 > δ`, and (`K` unknown or `K >` [`K_CHAOS`]) → **chaotic**;
//!    with `K ≤ K_CHAOS` → unresolved.
//! 4. No period, `|λ1| ≤ δ`, and (`K` unknown or `K <` [`K_CHAOS`]) →
//!    **quasi-periodic**, unless the flow is damped (`λ1 + λ2 < −δ`): then
//!    no invariant torus can exist (the Poincaré map shrinks every area by
//!    e^(−2ζcT)) and the label is unresolved (a period above the detector's
//!    limit, or a bifurcation point); with `K ≥ K_CHAOS` → unresolved.
//! 5. No period and `λ1 < −δ` (a stable orbit of period > max_period, or a
//!    transient not yet settled), or no period and `λ1` unknown → unresolved.

use crate::numfmt::prose as num;
use serde::{Deserialize, Serialize};
use std::fmt;

/// 0–1 test split between regular (`K` below) and chaotic (`K` above).
pub const K_CHAOS: f64 = 0.5;
/// Floor of the Lyapunov threshold δ, per unit τ.
pub const MIN_LYAPUNOV_THRESHOLD: f64 = 1e-3;

/// The verdict of [`classify`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RegimeKind {
    /// Poincaré points repeat with a period `p` and λ1 < 0.
    Periodic,
    /// No period, λ1 ≈ 0 (within δ), 0–1 test small.
    QuasiPeriodic,
    /// λ1 > δ, confirmed by the 0–1 test when available.
    Chaotic,
    /// The evidence is missing or contradictory (see `reason`).
    Unresolved,
}

impl RegimeKind {
    /// Serialised name: `"periodic"`, `"quasi-periodic"`, `"chaotic"`, `"unresolved"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Periodic => "periodic",
            Self::QuasiPeriodic => "quasi-periodic",
            Self::Chaotic => "chaotic",
            Self::Unresolved => "unresolved",
        }
    }
}

impl fmt::Display for RegimeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which tooth flanks the motion touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ImpactClass {
    /// Permanent contact on one flank: the teeth never separate.
    None,
    /// Separation (entry into the dead zone), at most one flank touched.
    SingleSided,
    /// Both flanks touched: drive-side contact and back-side impacts.
    DoubleSided,
}

impl ImpactClass {
    /// Serialised name: `"none"`, `"single-sided"`, `"double-sided"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::SingleSided => "single-sided",
            Self::DoubleSided => "double-sided",
        }
    }
}

impl fmt::Display for ImpactClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Impact class from the extreme displacements of the settled motion and the
/// dimensionless half-clearance `β_b` (docs/model.md §6: contact when `|x| > β_b`).
///
/// * [`ImpactClass::None`]: `min_x > β_b` — drive flank always loaded. By
///   symmetry also `max_x < −β_b` (back flank always loaded).
/// * [`ImpactClass::DoubleSided`]: `min_x < −β_b` and `max_x > β_b` — both
///   flanks are hit.
/// * [`ImpactClass::SingleSided`]: everything else — the motion enters the
///   dead zone (`x ≤ β_b` at some time, boundary included since `f(±β_b) = 0`)
///   but touches at most one flank. This includes the motion that stays
///   inside the dead zone (no contact at all).
///
/// This is docs/model.md §8.7: "single-sided: separation, never `x < −β_b`" for the
/// usual case of a drive-side load (`max_x > β_b`), made symmetric.
///
/// Degenerate `β_b = 0`: there is no gap, so nothing physically *impacts*;
/// the class then says which flanks carry load: `None` = drive flank only
/// (`x > 0` always), `DoubleSided` = load reversal (`x` changes sign),
/// `SingleSided` only when `x` touches 0 without crossing. A negative
/// `backlash` is taken as `|backlash|`. NaN inputs give `SingleSided`; check
/// finiteness first.
pub fn impact_class(min_x: f64, max_x: f64, backlash: f64) -> ImpactClass {
    let b = backlash.abs();
    if min_x > b || max_x < -b {
        ImpactClass::None
    } else if min_x < -b && max_x > b {
        ImpactClass::DoubleSided
    } else {
        ImpactClass::SingleSided
    }
}

/// Impact class from the sampled range of x and the located crossings: a
/// crossing of −β_b means back-flank contact even when no sample saw it.
pub fn impact_with_crossings(
    xmin: f64,
    xmax: f64,
    backlash: f64,
    crossings: [u64; 2],
) -> ImpactClass {
    if backlash == 0.0 {
        return impact_class(xmin, xmax, backlash);
    }
    let front = xmax > backlash || crossings[0] > 0;
    let back = xmin < -backlash || crossings[1] > 0;
    let gap = xmin <= backlash && xmax >= -backlash || crossings.iter().any(|&c| c > 0);
    match (front, back) {
        (true, true) => ImpactClass::DoubleSided,
        _ if gap => ImpactClass::SingleSided,
        _ => ImpactClass::None,
    }
}

/// Lyapunov threshold `δ = max(1e−3, 0.02 ζ c)`, **per unit τ**.
///
/// Choice: δ is kept per unit τ, the unit of λ1 and of the damping rate: the
/// tangent flow contracts areas at `λ1 + λ2 = −2ζc`, so `0.02ζc` is 2 % of
/// the mean contraction rate whatever the forcing frequency ω. A per-period
/// threshold (`δ·2π/ω`) would instead tie the criterion to ω and make it
/// ω-dependent in τ, which is not wanted in a speed sweep.
///
/// The price: the finite-time estimate of λ1 has a bias `O(1/T)` per τ, i.e.
/// `O(ω/(2πN))` after `N` periods, which must stay well below δ; see
/// [`min_periods_for_threshold`]. Non-finite products fall back to the floor.
pub fn lyapunov_threshold(zeta: f64, c: f64) -> f64 {
    let d = 0.02 * zeta * c;
    if d.is_finite() {
        d.max(MIN_LYAPUNOV_THRESHOLD)
    } else {
        MIN_LYAPUNOV_THRESHOLD
    }
}

/// Number of mesh periods `N = ⌈10 ω / (2π δ)⌉` after which the `O(1/T)`
/// bias of a finite-time λ1 (taken as `1/T`) is a tenth of δ. Returns
/// `usize::MAX` for non-positive or non-finite inputs.
pub fn min_periods_for_threshold(delta: f64, omega: f64) -> usize {
    let n = 10.0 * omega / (std::f64::consts::TAU * delta);
    if n.is_finite() && n > 0.0 {
        n.ceil() as usize
    } else {
        usize::MAX
    }
}

/// The measurements a regime is decided from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegimeEvidence {
    /// Detected period of the Poincaré points, in mesh periods.
    pub period: Option<usize>,
    /// Largest Lyapunov exponent λ1, per unit τ.
    pub lyapunov: Option<f64>,
    /// λ1 + λ2 per unit τ (should equal −2ζc).
    pub lyapunov_sum: Option<f64>,
    /// Gottwald–Melbourne K of the stroboscopic displacement.
    pub zero_one_k: Option<f64>,
    /// Impact class of the settled motion.
    pub impact: ImpactClass,
    /// Fraction of time spent in the dead zone `|x| ≤ β_b`, in `[0, 1]`.
    pub dead_zone_fraction: f64,
    /// A period the Poincaré points are still converging to, with the
    /// contraction over the record (see `period::converging_period`); an
    /// input of [`classify`], not written out.
    #[serde(skip)]
    pub converging: Option<(usize, f64)>,
}

/// A regime label with its evidence and a one-sentence justification.
/// Serialised flat: `kind`, the evidence fields, `reason`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Regime {
    /// The verdict.
    pub kind: RegimeKind,
    /// The evidence it was decided from; `period` is the label's period (also
    /// when unresolved, and the converging period of a still-converging orbit).
    #[serde(flatten)]
    pub evidence: RegimeEvidence,
    /// Short human sentence giving the evidence for `kind`.
    pub reason: String,
}

impl Regime {
    /// Short label: `"period-2"` for a periodic regime, otherwise
    /// [`RegimeKind::as_str`].
    pub fn label(&self) -> String {
        match (self.kind, self.evidence.period) {
            (RegimeKind::Periodic, Some(p)) => format!("period-{p}"),
            (kind, _) => kind.as_str().to_string(),
        }
    }
}

/// Decide the regime from `evidence` with Lyapunov threshold `threshold` = δ
/// (per unit τ, normally [`lyapunov_threshold`]); see the
/// [module docs](self) for the rule. A non-finite or non-positive threshold
/// is replaced by [`MIN_LYAPUNOV_THRESHOLD`].
pub fn classify(evidence: &RegimeEvidence, threshold: f64) -> Regime {
    let delta = if threshold.is_finite() && threshold > 0.0 {
        threshold
    } else {
        MIN_LYAPUNOV_THRESHOLD
    };
    let period = evidence.period.filter(|&p| p > 0);
    let lam = evidence.lyapunov.filter(|v| v.is_finite());
    let k = evidence.zero_one_k.filter(|v| v.is_finite());
    let mut label_period = evidence.period;
    let (kind, reason) = match (period, lam, evidence.converging) {
        (None, Some(l), Some((p, ratio))) if l < 0.0 => {
            label_period = Some(p);
            (
                RegimeKind::Periodic,
                format!(
                    "period-{p}, still converging: |P(i+{p}) − P(i)| shrinks ×{} over the record; λ1 = {} < 0",
                    num(1.0 / ratio),
                    num(l)
                ),
            )
        }
        (Some(p), _, _) => with_period(p, lam, delta),
        (None, _, _) => without_period(lam, evidence.lyapunov_sum, k, delta),
    };
    Regime {
        kind,
        evidence: RegimeEvidence {
            period: label_period,
            ..evidence.clone()
        },
        reason,
    }
}

/// "every period" for p = 1, "every p periods" otherwise.
fn every(p: usize) -> String {
    if p == 1 {
        "every period".into()
    } else {
        format!("every {p} periods")
    }
}

/// Rules 1 and 2: a period `p` was detected; `lam` = λ1 (finite or unknown).
fn with_period(p: usize, lam: Option<f64>, delta: f64) -> (RegimeKind, String) {
    let every = every(p);
    match lam {
        None => (
            RegimeKind::Periodic,
            format!("period-{p}: Poincaré points repeat {every}; λ1 not available"),
        ),
        Some(l) if l < 0.0 => (
            RegimeKind::Periodic,
            format!(
                "period-{p}: Poincaré points repeat {every}; λ1 = {} < 0",
                num(l)
            ),
        ),
        Some(l) => (
            RegimeKind::Unresolved,
            format!(
                "Poincaré points repeat {every} but λ1 = {} ≥ 0 (δ = {})",
                num(l),
                num(delta)
            ),
        ),
    }
}

/// Whether the flow is dissipative: λ1 + λ2 = −2ζc known and below −δ. The
/// Poincaré map then shrinks every area by e^(−2ζcT) < 1, so it has no
/// invariant closed curve (its inside would map onto itself with less
/// area): no torus, no quasi-periodic motion (docs/model.md §10).
fn damped(sum: Option<f64>, delta: f64) -> bool {
    sum.is_some_and(|s| s.is_finite() && s < -delta)
}

/// Rules 3 to 5: no period; `lam` = λ1, `sum` = λ1 + λ2 and `k` = the 0–1
/// test's K (finite or unknown).
fn without_period(
    lam: Option<f64>,
    sum: Option<f64>,
    k: Option<f64>,
    delta: f64,
) -> (RegimeKind, String) {
    let k_text = match k {
        Some(k) => format!("0–1 test K = {}", num(k)),
        None => "0–1 test not available".to_string(),
    };
    let d = num(delta);
    match lam {
        Some(l) if l > delta => match k {
            Some(kv) if kv <= K_CHAOS => (
                RegimeKind::Unresolved,
                format!(
                    "λ1 = {} > δ = {d} suggests chaos but {k_text} ≤ {K_CHAOS}",
                    num(l)
                ),
            ),
            _ => (
                RegimeKind::Chaotic,
                format!("chaotic: no period; λ1 = {} > δ = {d}; {k_text}", num(l)),
            ),
        },
        Some(l) if l >= -delta => match k {
            Some(kv) if kv >= K_CHAOS => (
                RegimeKind::Unresolved,
                format!(
                    "no period and |λ1| = {} ≤ δ = {d} suggest quasi-periodicity but {k_text} ≥ {K_CHAOS}",
                    num(l.abs())
                ),
            ),
            _ if damped(sum, delta) => (
                RegimeKind::Unresolved,
                format!(
                    "no period detected and |λ1| = {} ≤ δ = {d}: a longer period or a bifurcation point, not quasi-periodic (with damping λ1 + λ2 = {} < 0 every area shrinks, so no invariant torus exists); {k_text}",
                    num(l.abs()),
                    num(sum.unwrap_or(f64::NAN))
                ),
            ),
            _ => (
                RegimeKind::QuasiPeriodic,
                format!(
                    "quasi-periodic: no period; |λ1| = {} ≤ δ = {d}; {k_text}",
                    num(l.abs())
                ),
            ),
        },
        Some(l) => (
            RegimeKind::Unresolved,
            format!(
                "no period detected but λ1 = {} < −δ = {}: a longer period or an unsettled transient; {k_text}",
                num(l),
                num(-delta)
            ),
        ),
        None => (
            RegimeKind::Unresolved,
            format!("no period detected and λ1 not available; {k_text}"),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn ev(period: Option<usize>, lyapunov: Option<f64>, k: Option<f64>) -> RegimeEvidence {
        RegimeEvidence {
            period,
            lyapunov,
            lyapunov_sum: Some(-0.245),
            zero_one_k: k,
            converging: None,
            impact: ImpactClass::SingleSided,
            dead_zone_fraction: 0.3,
        }
    }

    const D: f64 = 0.00245;

    #[test]
    fn periodic_branches() {
        let r = classify(&ev(Some(2), Some(-0.061), Some(0.9)), D);
        assert_eq!(r.kind, RegimeKind::Periodic);
        assert_eq!(r.label(), "period-2");
        assert_eq!(
            r.reason,
            "period-2: Poincaré points repeat every 2 periods; λ1 = −0.061 < 0"
        );
        assert_eq!(r.evidence.period, Some(2));
        assert_eq!(r.evidence.impact, ImpactClass::SingleSided);
        assert_eq!(r.evidence.dead_zone_fraction, 0.3);
        assert_eq!(r.evidence.lyapunov_sum, Some(-0.245));
        let r = classify(&ev(Some(1), None, None), D);
        assert_eq!(r.kind, RegimeKind::Periodic);
        assert_eq!(
            r.reason,
            "period-1: Poincaré points repeat every period; λ1 not available"
        );
        // NaN λ1 counts as unknown.
        assert_eq!(
            classify(&ev(Some(5), Some(f64::NAN), None), D).kind,
            RegimeKind::Periodic
        );
        // Small negative λ1 (long free flight) is still periodic.
        assert_eq!(
            classify(&ev(Some(3), Some(-1e-5), None), D).kind,
            RegimeKind::Periodic
        );
    }

    #[test]
    fn period_with_nonnegative_lyapunov_is_unresolved() {
        let r = classify(&ev(Some(2), Some(0.02), None), D);
        assert_eq!(r.kind, RegimeKind::Unresolved);
        assert_eq!(r.label(), "unresolved");
        assert!(r.reason.contains("≥ 0"), "{}", r.reason);
        assert_eq!(r.evidence.period, Some(2));
    }

    #[test]
    fn chaotic_branches() {
        for k in [Some(0.97), None] {
            let r = classify(&ev(None, Some(0.12), k), D);
            assert_eq!(r.kind, RegimeKind::Chaotic, "{}", r.reason);
            assert!(
                r.reason
                    .starts_with("chaotic: no period; λ1 = 0.120 > δ = 2.45e−3")
            );
        }
        let r = classify(&ev(None, Some(0.12), Some(0.1)), D);
        assert_eq!(r.kind, RegimeKind::Unresolved);
        assert!(r.reason.contains("K = 0.100"), "{}", r.reason);
    }

    /// Evidence of an undamped flow (λ1 + λ2 = 0: ζ = 0).
    fn undamped(period: Option<usize>, lyapunov: Option<f64>, k: Option<f64>) -> RegimeEvidence {
        RegimeEvidence {
            lyapunov_sum: Some(0.0),
            ..ev(period, lyapunov, k)
        }
    }

    #[test]
    fn quasi_periodic_branches() {
        for k in [Some(0.04), None, Some(f64::NAN)] {
            let r = classify(&undamped(None, Some(-4e-4), k), D);
            assert_eq!(r.kind, RegimeKind::QuasiPeriodic, "{}", r.reason);
        }
        assert_eq!(
            classify(&undamped(None, Some(D), None), D).kind,
            RegimeKind::QuasiPeriodic
        );
        // λ1 + λ2 unknown: the area argument cannot be made.
        let e = RegimeEvidence {
            lyapunov_sum: None,
            ..ev(None, Some(-4e-4), None)
        };
        assert_eq!(classify(&e, D).kind, RegimeKind::QuasiPeriodic);
        let r = classify(&undamped(None, Some(1e-4), Some(0.93)), D);
        assert_eq!(r.kind, RegimeKind::Unresolved);
        assert!(r.reason.contains("K = 0.930"), "{}", r.reason);
    }

    #[test]
    fn other_unresolved_branches() {
        let r = classify(&ev(None, Some(-0.05), Some(0.02)), D);
        assert_eq!(r.kind, RegimeKind::Unresolved);
        assert!(r.reason.contains("longer period"), "{}", r.reason);
        let r = classify(&ev(None, None, Some(0.99)), D);
        assert_eq!(r.kind, RegimeKind::Unresolved);
        assert!(r.reason.contains("K = 0.990"));
        assert_eq!(
            classify(&ev(Some(0), None, None), D).kind,
            RegimeKind::Unresolved
        );
        // Bad threshold falls back to the floor: 2e-3 > 1e-3 → chaotic.
        assert_eq!(
            classify(&ev(None, Some(2e-3), None), f64::NAN).kind,
            RegimeKind::Chaotic
        );
    }

    #[test]
    fn impact_classes() {
        let b = 1.0;
        assert_eq!(impact_class(1.2, 1.8, b), ImpactClass::None);
        assert_eq!(impact_class(1.0, 1.8, b), ImpactClass::SingleSided); // touches β_b
        assert_eq!(impact_class(0.2, 1.8, b), ImpactClass::SingleSided);
        assert_eq!(impact_class(-1.0, 1.8, b), ImpactClass::SingleSided); // reaches −β_b
        assert_eq!(impact_class(-1.3, 1.8, b), ImpactClass::DoubleSided);
        assert_eq!(impact_class(-1.8, -1.2, b), ImpactClass::None); // back flank only
        assert_eq!(impact_class(-1.8, 0.5, b), ImpactClass::SingleSided);
        assert_eq!(impact_class(-0.5, 0.5, b), ImpactClass::SingleSided); // free flight
        // β_b = 0: load reversal reads as double-sided.
        assert_eq!(impact_class(0.1, 0.5, 0.0), ImpactClass::None);
        assert_eq!(impact_class(-0.1, 0.5, 0.0), ImpactClass::DoubleSided);
        assert_eq!(impact_class(0.0, 0.5, 0.0), ImpactClass::SingleSided);
        assert_eq!(impact_class(1.2, 1.8, -b), ImpactClass::None);
    }

    #[test]
    fn threshold_and_run_length() {
        assert_abs_diff_eq!(lyapunov_threshold(0.1, 1.2247), 0.0024494, epsilon = 1e-12);
        assert_eq!(lyapunov_threshold(0.01, 1.0), 1e-3);
        assert_eq!(lyapunov_threshold(f64::NAN, 1.0), 1e-3);
        assert_eq!(lyapunov_threshold(f64::INFINITY, 1.0), 1e-3);
        assert_eq!(
            min_periods_for_threshold(1e-3, std::f64::consts::TAU),
            10_000
        );
        assert_eq!(min_periods_for_threshold(0.0, 1.0), usize::MAX);
    }

    #[test]
    fn serialisation_names() {
        let names: Vec<String> = [
            RegimeKind::Periodic,
            RegimeKind::QuasiPeriodic,
            RegimeKind::Chaotic,
            RegimeKind::Unresolved,
        ]
        .iter()
        .map(|k| {
            let j = serde_json::to_string(k).unwrap();
            assert_eq!(j, format!("\"{k}\""));
            assert_eq!(serde_json::from_str::<RegimeKind>(&j).unwrap(), *k);
            k.as_str().to_string()
        })
        .collect();
        assert_eq!(
            names,
            ["periodic", "quasi-periodic", "chaotic", "unresolved"]
        );
        for (c, s) in [
            (ImpactClass::None, "none"),
            (ImpactClass::SingleSided, "single-sided"),
            (ImpactClass::DoubleSided, "double-sided"),
        ] {
            assert_eq!(serde_json::to_string(&c).unwrap(), format!("\"{s}\""));
            assert_eq!(c.to_string(), s);
        }
        let r = classify(&ev(Some(1), Some(-0.1), None), D);
        let j = serde_json::to_value(&r).unwrap();
        assert_eq!(j["kind"], "periodic");
        assert_eq!(j["impact"], "single-sided");
        assert_eq!(j["period"], 1);
    }

    #[test]
    fn slow_convergence_with_negative_lambda_is_periodic() {
        let mut e = ev(None, Some(-0.0019), Some(-0.02));
        e.converging = Some((4, 0.006));
        let r = classify(&e, 0.00245);
        assert_eq!(r.kind, RegimeKind::Periodic);
        assert_eq!(r.evidence.period, Some(4));
        assert!(r.reason.contains("still converging"), "{}", r.reason);
        // Without the contraction the same numbers are unresolved: a damped
        // flow (λ1 + λ2 = −0.245) has no quasi-periodic motion.
        e.converging = None;
        let r = classify(&e, 0.00245);
        assert_eq!(r.kind, RegimeKind::Unresolved);
        assert!(r.reason.contains("not quasi-periodic"), "{}", r.reason);
        // Undamped, they are quasi-periodic.
        e.lyapunov_sum = Some(0.0);
        assert_eq!(classify(&e, 0.00245).kind, RegimeKind::QuasiPeriodic);
        // A positive λ1 is never overruled by a contraction.
        let mut e = ev(None, Some(0.05), Some(0.9));
        e.converging = Some((2, 0.01));
        assert_eq!(classify(&e, 0.00245).kind, RegimeKind::Chaotic);
    }
}
