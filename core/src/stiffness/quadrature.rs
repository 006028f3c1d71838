//! Adaptive Gauss–Kronrod (7/15) quadrature for smooth, vector-valued integrands.
//!
//! Conventions: the integrand returns `[f64; N]` so that the three tooth
//! compliance integrals (bending, shear, axial), which share their expensive
//! trigonometry, are integrated in one pass. The error estimate of a panel is
//! |K15 − G7| per component; a panel is accepted when every component meets
//! `max(abs_floor, rel_tol·|K15 of the whole interval|)` scaled by the panel
//! length. Nodes and weights are QUADPACK's `qk15`. The result is never NaN for
//! a finite integrand; a non-finite integrand value propagates (the callers
//! only integrate bounded expressions).
//!
//! Work bound: every computation that integrates is handed a [`WorkBudget`]
//! (made from a [`Guard`] by [`guarded`]), passed down explicitly: a total
//! budget of integrand evaluations and an optional cancel flag. [`integrate`]
//! charges each panel to it; once the budget is spent, the flag is set, or a
//! panel is not finite, the remaining panels are not subdivided and
//! [`guarded`] returns a typed [`QuadratureError`] instead of the (then
//! meaningless) result. With [`WorkBudget::unguarded`] only
//! [`PER_CALL_EVALUATIONS`] applies, to each call, whose result is then NaN on
//! failure.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Kronrod nodes (non-negative half) of the 15-point rule.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss 7-point weights at the odd Kronrod nodes XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Default relative tolerance used by the stiffness engine (the brief asks 1e-8).
pub const REL_TOL: f64 = 1e-10;

/// Default total budget of integrand evaluations of one guarded computation
/// (a mesh-stiffness curve of the built-in presets at twice their resolution
/// uses 10⁵–10⁷; [`PER_CALL_EVALUATIONS`] is what stops a degenerate profile).
pub const DEFAULT_EVALUATIONS: u64 = 1_000_000_000;

/// Budget of one integral, evaluations: a smooth tooth integrand needs a few
/// hundred; more than this means a degenerate profile.
pub const PER_CALL_EVALUATIONS: u64 = 150_000;

/// Why a guarded integration stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QuadratureError {
    /// The evaluation budget was spent before the tolerance was reached.
    #[error(
        "the stiffness quadrature did not reach its tolerance within {budget} integrand evaluations (the tooth profile is probably degenerate: a pointed or undercut tooth)"
    )]
    Budget {
        /// The budget, evaluations.
        budget: u64,
    },
    /// The whole computation needed more integrand evaluations than its
    /// total budget (a very fine mesh: many slices times many positions).
    #[error(
        "the stiffness computation needs more than {budget} integrand evaluations (its work bound); use fewer mesh.slices or mesh.positions"
    )]
    TotalBudget {
        /// The total budget, evaluations.
        budget: u64,
    },
    /// The integrand was not finite on a panel.
    #[error(
        "the stiffness integrand is not finite at {at} (the tooth profile is degenerate: a pointed tooth or a contact outside the flank)"
    )]
    NonFinite {
        /// Abscissa of the panel's centre.
        at: f64,
    },
    /// The cancel flag was set.
    #[error("cancelled")]
    Cancelled,
}

/// Limits of a guarded computation.
#[derive(Debug, Clone, Copy)]
pub struct Guard<'a> {
    /// Total integrand evaluations allowed.
    pub evaluations: u64,
    /// Checked once per panel; `true` stops the computation.
    pub cancel: Option<&'a AtomicBool>,
}

impl Default for Guard<'_> {
    fn default() -> Self {
        Guard {
            evaluations: DEFAULT_EVALUATIONS,
            cancel: None,
        }
    }
}

/// The running work bound of one guarded computation, passed down to every
/// [`integrate`] call of it (shareable between threads).
#[derive(Debug)]
pub struct WorkBudget<'a> {
    /// `false`: no total bound; each integral has its own per-call bound
    /// and reports failure as NaN.
    bounded: bool,
    left: AtomicU64,
    budget: u64,
    cancel: Option<&'a AtomicBool>,
    failed: OnceLock<QuadratureError>,
}

impl<'a> WorkBudget<'a> {
    /// A budget with the limits of `guard`.
    pub fn new(guard: Guard<'a>) -> Self {
        WorkBudget {
            bounded: true,
            left: AtomicU64::new(guard.evaluations),
            budget: guard.evaluations,
            cancel: guard.cancel,
            failed: OnceLock::new(),
        }
    }

    /// No total bound: each integral alone is bounded by
    /// [`PER_CALL_EVALUATIONS`] and gives NaN when it fails.
    pub fn unguarded() -> WorkBudget<'static> {
        WorkBudget {
            bounded: false,
            ..WorkBudget::new(Guard::default())
        }
    }

    /// Integrand evaluations charged so far.
    pub fn used(&self) -> u64 {
        self.budget - self.left.load(Ordering::Relaxed)
    }

    /// The first failure, if any.
    pub fn failure(&self) -> Option<&QuadratureError> {
        self.failed.get()
    }

    /// Record `e` as the failure (the first one is kept).
    fn fail(&self, e: QuadratureError) {
        let _ = self.failed.set(e);
    }
}

/// Run `f` with the work bound of `guard`: `Err` when the budget ran out, the
/// cancel flag was set or an integrand was not finite.
pub fn guarded<T>(
    guard: Guard<'_>,
    f: impl FnOnce(&WorkBudget<'_>) -> T,
) -> Result<T, QuadratureError> {
    guarded_counting(guard, f).map(|(v, _)| v)
}

/// [`guarded`], also returning the integrand evaluations used.
pub fn guarded_counting<T>(
    guard: Guard<'_>,
    f: impl FnOnce(&WorkBudget<'_>) -> T,
) -> Result<(T, u64), QuadratureError> {
    let work = WorkBudget::new(guard);
    let value = f(&work);
    match work.failed.into_inner() {
        Some(e) => Err(e),
        None => Ok((value, work.budget - work.left.into_inner())),
    }
}

/// Charge one panel (15 evaluations) to `work`; `false` stops subdividing.
/// `call_used` counts this integral's evaluations.
fn charge(work: &WorkBudget<'_>, k_finite: bool, at: f64, call_used: &mut u64) -> bool {
    *call_used += 15;
    if *call_used > PER_CALL_EVALUATIONS {
        work.fail(QuadratureError::Budget {
            budget: PER_CALL_EVALUATIONS,
        });
        return false;
    }
    if work.failed.get().is_some() {
        return false;
    }
    let cancelled = work.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let failed = if cancelled {
        Some(QuadratureError::Cancelled)
    } else if !k_finite {
        Some(QuadratureError::NonFinite { at })
    } else if work
        .left
        .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |l| l.checked_sub(15))
        .is_err()
    {
        Some(QuadratureError::TotalBudget {
            budget: work.budget,
        })
    } else {
        None
    };
    match failed {
        Some(e) => {
            work.fail(e);
            false
        }
        None => true,
    }
}

/// One 15-point Kronrod panel on [a, b]: (K15, |K15 − G7| per component).
pub fn gk15<const N: usize>(f: &impl Fn(f64) -> [f64; N], a: f64, b: f64) -> ([f64; N], [f64; N]) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut k = [0.0; N];
    let mut g = [0.0; N];
    let fc = f(c);
    for i in 0..N {
        k[i] = WGK[7] * fc[i];
        g[i] = WG[3] * fc[i];
    }
    for j in 0..7 {
        let dx = h * XGK[j];
        let f1 = f(c - dx);
        let f2 = f(c + dx);
        for i in 0..N {
            let s = f1[i] + f2[i];
            k[i] += WGK[j] * s;
            if j % 2 == 1 {
                g[i] += WG[j / 2] * s;
            }
        }
    }
    let mut err = [0.0; N];
    for i in 0..N {
        k[i] *= h;
        g[i] *= h;
        err[i] = (k[i] - g[i]).abs();
    }
    (k, err)
}

/// Composite 15-point Kronrod rule with `panels` equal panels (no adaptivity):
/// used by the convergence tests (doubling the panels must not change the value).
pub fn fixed_panels<const N: usize>(
    f: &impl Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    panels: usize,
) -> [f64; N] {
    let n = panels.max(1);
    let w = (b - a) / n as f64;
    let mut sum = [0.0; N];
    for p in 0..n {
        let (k, _) = gk15(f, a + p as f64 * w, a + (p + 1) as f64 * w);
        for i in 0..N {
            sum[i] += k[i];
        }
    }
    sum
}

/// Adaptive Gauss–Kronrod integral of a vector integrand over [a, b]
/// (a > b allowed: the sign flips; a == b gives 0), charged to `work`.
pub fn integrate<const N: usize>(
    work: &WorkBudget<'_>,
    f: impl Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    rel_tol: f64,
) -> [f64; N] {
    if a == b {
        return [0.0; N];
    }
    let (whole, _) = gk15(&f, a, b);
    let mut scale = [0.0; N];
    for i in 0..N {
        scale[i] = (rel_tol * whole[i].abs()).max(1e-300);
    }
    let mut acc = ([0.0; N], 0);
    if !work.bounded {
        // Unguarded: a per-call bound, never an unbounded recursion.
        let per_call = Guard {
            evaluations: PER_CALL_EVALUATIONS,
            cancel: None,
        };
        return guarded(per_call, |w| {
            recurse(w, &f, a, b, &scale, (b - a).abs(), 0, &mut acc);
            acc.0
        })
        .unwrap_or([f64::NAN; N]);
    }
    recurse(work, &f, a, b, &scale, (b - a).abs(), 0, &mut acc);
    acc.0
}

#[allow(clippy::too_many_arguments)]
fn recurse<const N: usize>(
    work: &WorkBudget<'_>,
    f: &impl Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    scale: &[f64; N],
    total: f64,
    depth: u32,
    acc: &mut ([f64; N], u64),
) {
    let (k, err) = gk15(f, a, b);
    let frac = (b - a).abs() / total;
    let ok = (0..N).all(|i| err[i] <= scale[i] * frac.max(1e-3));
    let go_on = charge(
        work,
        k.iter().all(|v| v.is_finite()),
        0.5 * (a + b),
        &mut acc.1,
    );
    if ok || depth >= 40 || !go_on {
        for (o, v) in acc.0.iter_mut().zip(k) {
            *o += v;
        }
        return;
    }
    let m = 0.5 * (a + b);
    recurse(work, f, a, m, scale, total, depth + 1, acc);
    recurse(work, f, m, b, scale, total, depth + 1, acc);
}

/// Scalar convenience wrapper around [`integrate`].
pub fn integrate_scalar(
    work: &WorkBudget<'_>,
    f: impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    rel_tol: f64,
) -> f64 {
    integrate(work, |x| [f(x)], a, b, rel_tol)[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn weights_sum_to_two_and_polynomials_are_exact() {
        let sk: f64 = WGK[7] + 2.0 * WGK[..7].iter().sum::<f64>();
        let sg: f64 = WG[3] + 2.0 * (WG[0] + WG[1] + WG[2]);
        assert_relative_eq!(sk, 2.0, epsilon = 1e-14);
        assert_relative_eq!(sg, 2.0, epsilon = 1e-14);
        // K15 is exact to degree 22, G7 to degree 13.
        for p in [2_i32, 8, 14, 22] {
            let (k, _) = gk15(&|x: f64| [x.powi(p)], -1.0, 1.0);
            assert_relative_eq!(k[0], 2.0 / (p as f64 + 1.0), max_relative = 1e-13);
        }
    }

    #[test]
    fn analytic_integrands() {
        let free = WorkBudget::unguarded();
        assert_relative_eq!(
            integrate_scalar(&free, f64::sin, 0.0, std::f64::consts::PI, 1e-12),
            2.0,
            max_relative = 1e-13
        );
        assert_relative_eq!(
            integrate_scalar(&free, f64::exp, 0.0, 3.0, 1e-12),
            3f64.exp() - 1.0,
            max_relative = 1e-13
        );
        // A sharply peaked integrand forces subdivision: ∫ 1/(1e-4 + x²) on [-1, 1].
        let eps: f64 = 1e-4;
        let exact = 2.0 / eps.sqrt() * (1.0 / eps.sqrt()).atan();
        assert_relative_eq!(
            integrate_scalar(&free, |x| 1.0 / (eps + x * x), -1.0, 1.0, 1e-10),
            exact,
            max_relative = 1e-9
        );
        // Reversed limits.
        assert_relative_eq!(
            integrate_scalar(&free, |x| x, 1.0, 0.0, 1e-12),
            -0.5,
            max_relative = 1e-14
        );
    }

    #[test]
    fn budget_and_non_finite_integrands_end_with_a_typed_error() {
        // A tolerance no panel can meet subdivides every panel: without a
        // budget that is a full binary tree of depth 40 (2⁴⁰ panels).
        let step = |x: f64| [(x.to_bits() % 1000) as f64];
        let guard = Guard {
            evaluations: 10_000,
            cancel: None,
        };
        let r = guarded(guard, |w| integrate(w, step, 0.0, 1.0, 0.0));
        assert_eq!(r, Err(QuadratureError::TotalBudget { budget: 10_000 }));
        // And one integral alone may not spend more than its own bound.
        let r = guarded(Guard::default(), |w| integrate(w, step, 0.0, 1.0, 0.0));
        assert_eq!(
            r,
            Err(QuadratureError::Budget {
                budget: PER_CALL_EVALUATIONS
            })
        );
        let r = guarded(Guard::default(), |w| {
            integrate(w, |x: f64| [1.0 / (x - 0.5)], 0.0, 1.0, 1e-10)
        });
        assert!(matches!(r, Err(QuadratureError::NonFinite { .. })), "{r:?}");
        // Outside a guard the per-call bound applies and NaN reports it.
        assert!(
            integrate(
                &WorkBudget::unguarded(),
                |x: f64| [1.0 / (x - 0.5)],
                0.0,
                1.0,
                1e-10
            )[0]
            .is_nan()
        );
    }

    #[test]
    fn cancel_flag_stops_and_a_good_integral_passes() {
        let flag = AtomicBool::new(true);
        let guard = Guard {
            evaluations: u64::MAX,
            cancel: Some(&flag),
        };
        let r = guarded(guard, |w| integrate_scalar(w, f64::sin, 0.0, 1.0, 1e-12));
        assert_eq!(r, Err(QuadratureError::Cancelled));
        flag.store(false, Ordering::Relaxed);
        let r = guarded(guard, |w| integrate_scalar(w, f64::sin, 0.0, 1.0, 1e-12)).unwrap();
        assert_relative_eq!(r, 1.0 - 1f64.cos(), max_relative = 1e-13);
    }

    #[test]
    fn doubling_panels_converges() {
        let f = |x: f64| [1.0 / (1.0 + x * x).powf(1.5), (3.0 * x).cos()];
        let a = fixed_panels(&f, 0.0, 2.0, 4);
        let b = fixed_panels(&f, 0.0, 2.0, 8);
        for i in 0..2 {
            assert!(((a[i] - b[i]) / b[i]).abs() < 1e-10);
        }
        assert_relative_eq!(b[0], 2.0 / 5f64.sqrt(), max_relative = 1e-12);
        assert_relative_eq!(b[1], (6f64).sin() / 3.0, max_relative = 1e-12);
    }
}
