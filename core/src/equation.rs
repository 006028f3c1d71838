//! The gear-pair equation of docs/model.md §6 and its variational (tangent) system as [`OdeSystem`]s.
//!
//! State `y = [x, v]` with `x′ = v`,
//! `v′ = f_n + f_e ω² cos(ωτ) − 2ζ c v − c [1 + k1 cos(ωτ + φ)] f(x)`,
//! where `f` is the dead zone of half width `β_b` ([`dead_zone`]). The field is
//! continuous but its Jacobian jumps on `x = ±β_b`: the switching functions are
//! `g0 = x − β_b` and `g1 = x + β_b`, so the solver ends a step on every contact
//! change (and counts it). With `β_b = 0` the system is linear: no switching
//! functions.
//!
//! [`GearTangentOde`] adds the fundamental matrix Φ of the variational equation,
//! `Φ′ = J Φ`, `J = [[0, 1], [−c(1 + k1 cos(ωτ+φ))·𝟙(|x| > β_b), −2ζc]]`, stored
//! column-major after the state: `y = [x, v, Φ11, Φ21, Φ12, Φ22]`. The field is
//! continuous across `x = ±β_b`, so the saltation matrix is the identity and Φ
//! needs no jump at an event; J itself (so `Φ′`) jumps, and the contact
//! indicator of J is frozen per solver step to the side the step starts on
//! ([`OdeSystem::rhs_in_mode`]), so Φ is smooth inside every step.
//! **Choice:** Φ is part of the solver's error norm (every component is; this
//! is the standard treatment of variational equations and keeps the Lyapunov
//! exponent estimates as accurate as the trajectory). Callers renormalise Φ
//! (e.g. once per period), which keeps its entries O(1) so that the relative
//! tolerance means the same for Φ and x. Measured alternative (Φ out of the
//! norm): 11 % fewer steps on the default preset (16 % of the recording),
//! λ1 unchanged in the linear limit (4.6e-5 relative, averaging-limited),
//! but the trace identity λ1 + λ2 = −2ζc held 17× less tightly (2.4e-7
//! instead of 1.4e-8 relative at rtol 1e-8).

use crate::dimensionless::{DimensionlessParams, dead_zone};
use crate::solver::{MAX_EVENTS, OdeSystem, Stage};

/// The gear equation, `N = 2`, `y = [x, v]`, time is τ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearOde {
    /// Parameters.
    pub p: DimensionlessParams,
}

/// Acceleration `v′` and stiffness `k(τ)` at `(τ, x, v)` from `(sin ωτ, cos ωτ)`:
/// the stiffness `c [1 + k1 cos(ωτ + φ)]` and the forcing `f_n + f_e ω² cos(ωτ)`
/// of [`DimensionlessParams::stiffness`] and [`DimensionlessParams::forcing`]
/// by the angle-addition formula (`sin_cos(φ)` is the same for every
/// evaluation and is hoisted by the compiler).
#[inline(always)]
fn gear_accel_at(p: &DimensionlessParams, (s, c): (f64, f64), x: f64, v: f64) -> (f64, f64) {
    let (sp, cp) = p.phi.sin_cos();
    let k = p.c * (1.0 + p.k1 * (c * cp - s * sp));
    let forcing = p.fn_ + p.fe * p.omega * p.omega * c;
    let a = forcing - 2.0 * p.zeta * p.c * v - k * dead_zone(x, p.backlash);
    (a, k)
}

#[inline(always)]
fn gear_accel(p: &DimensionlessParams, t: f64, x: f64, v: f64) -> (f64, f64) {
    gear_accel_at(p, (p.omega * t).sin_cos(), x, v)
}

/// Largest `|ω dt|` of a stage offset served by [`small_sin_cos`].
const SMALL_ANGLE: f64 = 0.5;

/// `(sin θ, cos θ)` for `|θ| ≤ SMALL_ANGLE` by their Taylor series to θ¹³
/// and θ¹⁴ (truncation below 5e-17 relative), Horner form in θ² with the
/// coefficients as constants (no division).
#[inline(always)]
fn small_sin_cos(th: f64) -> (f64, f64) {
    const S: [f64; 6] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
    ];
    const C: [f64; 7] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
    ];
    let q = th * th;
    let ps = S.iter().rev().fold(0.0, |acc, &a| acc * q + a);
    let pc = C.iter().rev().fold(0.0, |acc, &a| acc * q + a);
    (th + th * q * ps, 1.0 + q * pc)
}

/// `(sin ωt, cos ωt)` at the stage time `t = t0 + dt` from the step's
/// anchor `(sin ωt0, cos ωt0)`: angle addition with the small angle `ω dt`
/// (one `sin_cos` per step instead of one per stage; measured in docs/model.md §7).
#[inline(always)]
fn stage_phase(p: &DimensionlessParams, anchor: &[f64; 2], dt: f64, t: f64) -> (f64, f64) {
    let th = p.omega * dt;
    if th.abs() > SMALL_ANGLE {
        return (p.omega * t).sin_cos();
    }
    let (sd, cd) = small_sin_cos(th);
    let [s0, c0] = *anchor;
    (s0 * cd + c0 * sd, c0 * cd - s0 * sd)
}

#[inline(always)]
fn anchor(p: &DimensionlessParams, t0: f64) -> [f64; 2] {
    let (s, c) = (p.omega * t0).sin_cos();
    [s, c]
}

#[inline(always)]
fn gear_events(b: f64, x: f64, g: &mut [f64; MAX_EVENTS]) {
    g[0] = x - b;
    g[1] = x + b;
}

impl OdeSystem<2> for GearOde {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = gear_accel(&self.p, t, y[0], y[1]).0;
    }

    fn event_count(&self) -> usize {
        if self.p.backlash > 0.0 { 2 } else { 0 }
    }

    #[inline]
    fn events(&self, _t: f64, y: &[f64; 2], g: &mut [f64; MAX_EVENTS]) {
        gear_events(self.p.backlash, y[0], g);
    }

    #[inline]
    fn step_anchor(&self, t0: f64) -> [f64; 2] {
        anchor(&self.p, t0)
    }

    #[inline(always)]
    fn rhs_stage(&self, an: &[f64; 2], dt: f64, t: f64, st: Stage<2>) {
        let y = st.y;
        st.dydt[0] = y[1];
        st.dydt[1] = gear_accel_at(&self.p, stage_phase(&self.p, an, dt, t), y[0], y[1]).0;
    }
}

/// The gear equation with its tangent dynamics, `N = 6`,
/// `y = [x, v, Φ11, Φ21, Φ12, Φ22]` (Φ column-major).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearTangentOde {
    /// Parameters.
    pub p: DimensionlessParams,
}

impl GearTangentOde {
    /// Initial state `[x, v]` with Φ = identity.
    pub fn initial(x: f64, v: f64) -> [f64; 6] {
        [x, v, 1.0, 0.0, 0.0, 1.0]
    }
}

impl GearTangentOde {
    #[inline(always)]
    fn tangent_rhs(&self, phase: (f64, f64), y: &[f64; 6], contact: bool, dydt: &mut [f64; 6]) {
        let p = &self.p;
        let (a, k) = gear_accel_at(p, phase, y[0], y[1]);
        dydt[0] = y[1];
        dydt[1] = a;
        let j21 = if contact { -k } else { 0.0 };
        let j22 = -2.0 * p.zeta * p.c;
        // Columns (Φ11, Φ21) and (Φ12, Φ22).
        dydt[2] = y[3];
        dydt[3] = j21 * y[2] + j22 * y[3];
        dydt[4] = y[5];
        dydt[5] = j21 * y[4] + j22 * y[5];
    }
}

impl OdeSystem<6> for GearTangentOde {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 6], dydt: &mut [f64; 6]) {
        let phase = (self.p.omega * t).sin_cos();
        self.tangent_rhs(phase, y, y[0].abs() > self.p.backlash, dydt);
    }

    fn event_count(&self) -> usize {
        if self.p.backlash > 0.0 { 2 } else { 0 }
    }

    #[inline]
    fn events(&self, _t: f64, y: &[f64; 6], g: &mut [f64; MAX_EVENTS]) {
        gear_events(self.p.backlash, y[0], g);
    }

    /// J jumps on `x = ±β_b`, so `Φ′` jumps there (`x′` only has a kink): the
    /// contact indicator of J is frozen per step to the side the step starts on.
    const MODE_LOCKED: bool = true;

    #[inline]
    fn rhs_in_mode(&self, t: f64, y: &[f64; 6], mode: &[f64; MAX_EVENTS], dydt: &mut [f64; 6]) {
        self.rhs_phase_mode((self.p.omega * t).sin_cos(), y, mode, dydt);
    }

    #[inline]
    fn step_anchor(&self, t0: f64) -> [f64; 2] {
        anchor(&self.p, t0)
    }

    #[inline(always)]
    fn rhs_stage(&self, an: &[f64; 2], dt: f64, t: f64, st: Stage<6>) {
        let phase = stage_phase(&self.p, an, dt, t);
        self.rhs_phase_mode(phase, st.y, st.mode, st.dydt);
    }
}

impl GearTangentOde {
    /// [`OdeSystem::rhs_in_mode`] at the phase `(sin ωτ, cos ωτ)`.
    #[inline(always)]
    fn rhs_phase_mode(
        &self,
        phase: (f64, f64),
        y: &[f64; 6],
        mode: &[f64; MAX_EVENTS],
        dydt: &mut [f64; 6],
    ) {
        let b = self.p.backlash;
        // mode[0]: side of g0 = x − β_b (> 0: front contact); mode[1]: g1 = x + β_b (< 0: back).
        let front = if mode[0] != 0.0 {
            mode[0] > 0.0
        } else {
            y[0] > b
        };
        let back = if mode[1] != 0.0 {
            mode[1] < 0.0
        } else {
            y[0] < -b
        };
        self.tangent_rhs(phase, y, front || back, dydt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{Dopri5, SampleGrid, SolverOptions, StepControl};
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    fn params(
        zeta: f64,
        c: f64,
        k1: f64,
        fn_: f64,
        fe: f64,
        omega: f64,
        backlash: f64,
    ) -> DimensionlessParams {
        DimensionlessParams {
            zeta,
            c,
            k1,
            phi: 0.0,
            fn_,
            fe,
            omega,
            backlash,
        }
    }

    fn opts(rtol: f64, atol: f64) -> SolverOptions {
        SolverOptions {
            rtol,
            atol,
            ..Default::default()
        }
    }

    /// Exact solution of x″ + f(x) = 0 (dead zone b, unit stiffness) from x = 0, v = v0 > 0.
    fn free_exact(t: f64, b: f64, v0: f64) -> [f64; 2] {
        let tg = b / v0; // gap to the first contact
        let period = 2.0 * PI + 4.0 * tg;
        let s = t.rem_euclid(period);
        let pieces = [tg, PI, 2.0 * tg, PI, tg];
        let mut s = s;
        for (i, len) in pieces.iter().enumerate() {
            if s <= *len || i == 4 {
                return match i {
                    0 => [v0 * s, v0],
                    1 => [b + v0 * s.sin(), v0 * s.cos()],
                    2 => [b - v0 * s, -v0],
                    3 => [-b - v0 * s.sin(), -v0 * s.cos()],
                    _ => [-b + v0 * s, v0],
                };
            }
            s -= len;
        }
        unreachable!()
    }

    fn free_event_times(b: f64, v0: f64, n: usize) -> Vec<f64> {
        let tg = b / v0;
        let mut out = vec![tg];
        while out.len() < n {
            let last = *out.last().unwrap();
            let dt = if out.len() % 2 == 1 { PI } else { 2.0 * tg };
            out.push(last + dt);
        }
        out
    }

    #[test]
    fn event_times_of_free_piecewise_linear_oscillator() {
        let (b, v0) = (0.5, 0.8);
        let p = params(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, b);
        let mut s = Dopri5::new(GearOde { p }, 0.0, [0.0, v0], opts(1e-12, 1e-14)).unwrap();
        let mut times = Vec::new();
        let mut amp: f64 = 0.0;
        let exact = free_event_times(b, v0, 12);
        let t_end = exact[11] + 0.5;
        s.advance_to_with_events(
            t_end,
            Some(SampleGrid {
                first: 0.0,
                step: 1e-3,
            }),
            |_, y| amp = amp.max(y[0].abs() - b),
            |t, _k, y| {
                times.push(t);
                assert!((y[0].abs() - b).abs() < 1e-9, "event state {y:?}");
            },
            &mut StepControl::default(),
        )
        .unwrap();
        assert_eq!(times.len(), 12, "{times:?}");
        for (t, e) in times.iter().zip(&exact) {
            assert!((t - e).abs() < 1e-9, "event at {t}, exact {e}");
        }
        assert_eq!(s.stats().events, 12);
        assert_relative_eq!(amp, v0, max_relative = 1e-6);
        let ex = free_exact(t_end, b, v0);
        assert!((s.y()[0] - ex[0]).abs() < 1e-9 && (s.y()[1] - ex[1]).abs() < 1e-9);
        // energy-like invariant at the end: in the gap |v| = v0
        assert_relative_eq!(s.y()[1].abs(), v0, max_relative = 1e-9);
    }

    /// Adaptive runs on the kinked problem: the retake restart is tolerance
    /// proportional and more accurate than cutting the kinked step with its
    /// dense output (see `fixed_step_order_with_kinks` for the orders).
    #[test]
    fn adaptive_event_restart_on_kinked_problem() {
        use crate::solver::EventRestart;
        let (b, v0) = (0.5, 0.8);
        let p = params(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, b);
        let t_end = 40.0;
        let ex = free_exact(t_end, b, v0);
        let mut errs = Vec::new();
        for mode in [EventRestart::Retake, EventRestart::Dense] {
            let mut pts = Vec::new();
            for e in 6..=11 {
                let tol = 10f64.powi(-e);
                let mut s = Dopri5::new(GearOde { p }, 0.0, [0.0, v0], opts(tol, tol)).unwrap();
                s.set_event_restart(mode);
                s.advance_to(t_end, None, |_, _| {}, &mut StepControl::default())
                    .unwrap();
                let err = ((s.y()[0] - ex[0]).powi(2) + (s.y()[1] - ex[1]).powi(2)).sqrt();
                assert_eq!(s.stats().events, 18);
                eprintln!("{mode:?} tol {tol:e}: {:?} err {err:e}", s.stats());
                pts.push((tol.ln(), err.ln()));
            }
            let slope = crate::solver::tests_support::fit_slope(&pts);
            eprintln!("{mode:?}: d log err / d log tol = {slope}");
            errs.push(pts);
        }
        let retake = &errs[0];
        let slope = crate::solver::tests_support::fit_slope(retake);
        assert!(
            (slope - 1.0).abs() < 0.2,
            "retake not tolerance proportional: {slope}"
        );
        for (tl, el) in retake {
            assert!(
                el.exp() < 200.0 * tl.exp(),
                "tol {} err {}",
                tl.exp(),
                el.exp()
            );
        }
        let (r, d) = (
            retake.last().unwrap().1.exp(),
            errs[1].last().unwrap().1.exp(),
        );
        assert!(3.0 * r < d, "retake {r} vs dense {d}");
    }

    #[test]
    fn linear_forced_amplitude_matches_closed_form() {
        let (c, zeta, fn_, fe, omega, b) = (2.0, 0.05, 0.2, 0.01, 1.0, 1.0);
        let p = params(zeta, c, 0.0, fn_, fe, omega, b);
        let a_exact = fe * omega * omega
            / ((c - omega * omega).powi(2) + (2.0 * zeta * c * omega).powi(2)).sqrt();
        let mut s =
            Dopri5::new(GearOde { p }, 0.0, [b + fn_ / c, 0.0], opts(1e-11, 1e-13)).unwrap();
        let period = p.period();
        let n_tr = 60.0; // e^{-ζc·60·2π} ≈ 4e-17
        s.advance_to(n_tr * period, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        assert_eq!(s.t(), n_tr * period);
        let m = 256;
        let (mut re, mut im, mut mean) = (0.0, 0.0, 0.0);
        let t0 = s.t();
        s.advance_to(
            t0 + period,
            Some(SampleGrid {
                first: t0 + period / m as f64,
                step: period / m as f64,
            }),
            |t, y| {
                re += y[0] * (omega * t).cos();
                im += y[0] * (omega * t).sin();
                mean += y[0];
            },
            &mut StepControl::default(),
        )
        .unwrap();
        let amp = 2.0 * (re * re + im * im).sqrt() / m as f64;
        assert_relative_eq!(amp, a_exact, max_relative = 1e-6);
        assert_relative_eq!(mean / m as f64, b + fn_ / c, max_relative = 1e-9);
        assert_eq!(s.stats().events, 0, "no impact in the linear case");
    }

    fn det(y: &[f64; 6]) -> f64 {
        y[2] * y[5] - y[4] * y[3]
    }

    #[test]
    fn tangent_liouville_linear_and_impacting() {
        // linear constant coefficients (β_b = 0, k1 = 0)
        let p = params(0.05, 1.2247, 0.0, 0.1, 0.0, 1.2, 0.0);
        let mut s = Dopri5::new(
            GearTangentOde { p },
            0.0,
            GearTangentOde::initial(0.3, 0.0),
            opts(1e-10, 1e-12),
        )
        .unwrap();
        for t in [1.0, 5.0, 20.0] {
            s.advance_to(t, None, |_, _| {}, &mut StepControl::default())
                .unwrap();
            let expect = (-2.0 * p.zeta * p.c * t).exp();
            assert_relative_eq!(det(s.y()), expect, max_relative = 1e-8);
        }
        // impacting, time-varying stiffness: the trace is still −2ζc
        let p = params(0.05, 1.2247, 0.2, 0.1, 0.5, 1.2, 1.0);
        let mut s = Dopri5::new(
            GearTangentOde { p },
            0.0,
            GearTangentOde::initial(1.08, 0.0),
            opts(1e-10, 1e-12),
        )
        .unwrap();
        s.advance_to(20.0, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        assert!(s.stats().events > 0);
        assert_relative_eq!(
            det(s.y()),
            (-2.0 * p.zeta * p.c * 20.0).exp(),
            max_relative = 1e-8
        );
        // x, v of the tangent system agree with GearOde
        let mut g = Dopri5::new(GearOde { p }, 0.0, [1.08, 0.0], opts(1e-10, 1e-12)).unwrap();
        g.advance_to(20.0, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        assert!((g.y()[0] - s.y()[0]).abs() < 1e-7);
    }

    /// Φ matches a finite-difference Jacobian of the flow.
    #[test]
    fn tangent_matches_finite_differences() {
        let p = params(0.05, 1.2247, 0.2, 0.1, 0.5, 1.2, 1.0);
        let o = opts(1e-12, 1e-14);
        let flow = |x: f64, v: f64| {
            let mut s = Dopri5::new(GearOde { p }, 0.0, [x, v], o).unwrap();
            s.advance_to(6.0, None, |_, _| {}, &mut StepControl::default())
                .unwrap();
            *s.y()
        };
        let mut s = Dopri5::new(
            GearTangentOde { p },
            0.0,
            GearTangentOde::initial(1.08, 0.0),
            o,
        )
        .unwrap();
        s.advance_to(6.0, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        assert!(s.stats().events >= 2);
        let d = 1e-6;
        let (xp, xm) = (flow(1.08 + d, 0.0), flow(1.08 - d, 0.0));
        let (vp, vm) = (flow(1.08, d), flow(1.08, -d));
        let y = s.y();
        let fd = [
            (xp[0] - xm[0]) / (2.0 * d),
            (xp[1] - xm[1]) / (2.0 * d),
            (vp[0] - vm[0]) / (2.0 * d),
            (vp[1] - vm[1]) / (2.0 * d),
        ];
        for i in 0..4 {
            assert!(
                (y[2 + i] - fd[i]).abs() < 1e-5 * (1.0 + fd[i].abs()),
                "Φ {i}: {} vs {}",
                y[2 + i],
                fd[i]
            );
        }
    }

    /// Fixed nominal step on the kinked problem: order of the two restart modes
    /// and of the plain method that steps across the kinks.
    #[test]
    fn fixed_step_order_with_kinks() {
        use crate::solver::EventRestart;
        let (b, v0) = (0.5, 0.8);
        let p = params(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, b);
        let t_end = 20.0;
        let ex = free_exact(t_end, b, v0);
        let mut orders = Vec::new();
        for mode in [Some(EventRestart::Retake), Some(EventRestart::Dense), None] {
            let mut pts = Vec::new();
            for n in [100usize, 200, 400, 800] {
                let h = t_end / n as f64;
                let mut s =
                    Dopri5::new(GearOde { p }, 0.0, [0.0, v0], SolverOptions::default()).unwrap();
                s.fixed_run(h, t_end, mode);
                let err = ((s.y()[0] - ex[0]).powi(2) + (s.y()[1] - ex[1]).powi(2)).sqrt();
                eprintln!("{mode:?} h {h}: err {err:e} {:?}", s.stats());
                pts.push((h.ln(), err.ln()));
            }
            let order = crate::solver::tests_support::fit_slope(&pts);
            eprintln!("{mode:?}: fixed-step order {order}");
            orders.push(order);
        }
        assert!((orders[0] - 5.0).abs() < 0.5, "retake order {}", orders[0]);
        assert!(
            orders[1] < 4.0,
            "cutting the kinked step should lose order: {}",
            orders[1]
        );
    }

    /// The benchmark case is double-sided impacting; events save steps there.
    #[test]
    fn events_take_fewer_steps_on_impacting_case() {
        let p = bench_params();
        let t_end = 50.0 * p.period();
        let run = |ev: bool| {
            let mut s = Dopri5::new(
                GearOde { p },
                0.0,
                [1.0 + p.fn_ / p.c, 0.0],
                opts(1e-8, 1e-10),
            )
            .unwrap();
            s.set_events_enabled(ev);
            let mut xmin = f64::INFINITY;
            let grid = SampleGrid {
                first: 0.0,
                step: 0.01,
            };
            s.advance_to(
                t_end,
                Some(grid),
                |_, y| xmin = xmin.min(y[0]),
                &mut StepControl::default(),
            )
            .unwrap();
            (s.stats(), xmin, *s.y())
        };
        let (with, xmin, _) = run(true);
        let (without, _, _) = run(false);
        eprintln!("events: {with:?}\nplain:  {without:?}\nxmin {xmin}");
        assert!(
            xmin < -p.backlash,
            "double-sided impact expected, min x = {xmin}"
        );
        assert!(with.events > 50);
        assert!(with.steps < without.steps, "{with:?} vs {without:?}");
        assert!(with.rhs_evaluations < without.rhs_evaluations);
        // The case is chaotic (end states after 50 periods differ at O(1)), so
        // accuracy is compared on a 3-period horizon against a tight reference.
        let short = |ev: bool, tol: f64| {
            let mut s = Dopri5::new(
                GearOde { p },
                0.0,
                [1.0 + p.fn_ / p.c, 0.0],
                opts(tol, tol * 1e-2),
            )
            .unwrap();
            s.set_events_enabled(ev);
            s.advance_to(
                3.0 * p.period(),
                None,
                |_, _| {},
                &mut StepControl::default(),
            )
            .unwrap();
            *s.y()
        };
        let reference = short(true, 1e-13);
        let dev = |y: [f64; 2]| (y[0] - reference[0]).abs().max((y[1] - reference[1]).abs());
        let (e_ev, e_no) = (dev(short(true, 1e-8)), dev(short(false, 1e-8)));
        eprintln!("3-period error at rtol 1e-8: events {e_ev:e}, plain {e_no:e}");
        assert!(e_ev < 1e-6, "events: error {e_ev:e}");
        assert!(
            e_ev < e_no,
            "events {e_ev:e} not more accurate than plain {e_no:e}"
        );
    }

    /// The small-angle series agrees with libm to rounding over its range,
    /// and the stage phase by angle addition with `sin_cos` of the stage time.
    #[test]
    fn small_angle_phase_matches_sin_cos() {
        let mut worst: f64 = 0.0;
        for i in -1000..=1000 {
            let th = SMALL_ANGLE * i as f64 / 1000.0;
            let (s, c) = small_sin_cos(th);
            worst = worst.max((s - th.sin()).abs()).max((c - th.cos()).abs());
        }
        assert!(
            worst <= 3.0 * f64::EPSILON,
            "small_sin_cos off by {worst:e}"
        );
        let p = bench_params();
        let (t0, h) = (1234.5678, 0.3);
        let an = anchor(&p, t0);
        for c in [0.2, 0.3, 0.8, 8.0 / 9.0, 1.0] {
            let t = t0 + c * h;
            let (s, co) = stage_phase(&p, &an, c * h, t);
            let (se, ce) = (p.omega * t).sin_cos();
            // t0 + c·h rounds; the phases agree to that and a few ulp.
            assert!((s - se).abs() < 1e-12 && (co - ce).abs() < 1e-12, "{c}");
        }
    }

    /// The documented benchmark case (benches/solver.rs).
    pub(crate) fn bench_params() -> DimensionlessParams {
        params(0.05, 1.2247, 0.2, 0.1, 0.5, 1.2, 1.0)
    }
}
