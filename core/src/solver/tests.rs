//! Tests of the solver against closed-form solutions: orders, dense output,
//! stop times, cancellation, failures and option checks.

use super::tests_support::fit_slope;
use super::*;
use approx::assert_relative_eq;
use std::sync::atomic::{AtomicBool, Ordering};

/// x″ + 2ζω0 x′ + ω0² x = F cos(Ωt), x(0) = 1, x′(0) = 0: exact solution known.
struct Forced {
    zeta: f64,
    w0: f64,
    f: f64,
    w: f64,
}

impl Forced {
    fn exact(&self, t: f64) -> [f64; 2] {
        let (z, w0, f, w) = (self.zeta, self.w0, self.f, self.w);
        // particular: a cos + b sin
        let den = (w0 * w0 - w * w).powi(2) + (2.0 * z * w0 * w).powi(2);
        let a = f * (w0 * w0 - w * w) / den;
        let b = f * 2.0 * z * w0 * w / den;
        let wd = w0 * (1.0 - z * z).sqrt();
        let s = z * w0;
        // homogeneous e^{-st}(C1 cos wd t + C2 sin wd t) with x(0)=1, x'(0)=0
        let c1 = 1.0 - a;
        let c2 = (0.0 - b * w + s * c1) / wd;
        let e = (-s * t).exp();
        let (cs, sn) = ((wd * t).cos(), (wd * t).sin());
        let x = e * (c1 * cs + c2 * sn) + a * (w * t).cos() + b * (w * t).sin();
        let v = e * (-s * (c1 * cs + c2 * sn) + wd * (-c1 * sn + c2 * cs)) - a * w * (w * t).sin()
            + b * w * (w * t).cos();
        [x, v]
    }
}

impl OdeSystem<2> for Forced {
    fn rhs(&self, t: f64, y: &[f64; 2], d: &mut [f64; 2]) {
        d[0] = y[1];
        d[1] = self.f * (self.w * t).cos()
            - 2.0 * self.zeta * self.w0 * y[1]
            - self.w0 * self.w0 * y[0];
    }
}

fn forced() -> Forced {
    Forced {
        zeta: 0.1,
        w0: 1.3,
        f: 0.7,
        w: 0.9,
    }
}

fn opts(rtol: f64, atol: f64) -> SolverOptions {
    SolverOptions {
        rtol,
        atol,
        ..Default::default()
    }
}

#[test]
fn exact_solution_check() {
    // the closed form satisfies the ODE (finite differences) and the initial conditions
    let p = forced();
    assert_eq!(p.exact(0.0), [1.0, 0.0]);
    let (t, d) = (2.3, 1e-5);
    let v_fd = (p.exact(t + d)[0] - p.exact(t - d)[0]) / (2.0 * d);
    assert!((v_fd - p.exact(t)[1]).abs() < 1e-8);
}

#[test]
fn fixed_step_order_is_five() {
    let p = forced();
    let t_end = 10.0;
    let ex = p.exact(t_end);
    let mut pts = Vec::new();
    for n in [50usize, 100, 200, 400] {
        let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], SolverOptions::default()).unwrap();
        s.fixed_steps(t_end / n as f64, n);
        let err = (s.y()[0] - ex[0]).abs().max((s.y()[1] - ex[1]).abs());
        pts.push(((t_end / n as f64).ln(), err.ln()));
    }
    let slope = fit_slope(&pts);
    assert!((slope - 5.0).abs() < 0.3, "fixed-step order {slope}");
}

#[test]
fn adaptive_convergence_order_is_five() {
    let p = forced();
    let t_end = 30.0;
    let ex = p.exact(t_end);
    let mut pts = Vec::new();
    for e in 4..=10 {
        let tol = 10f64.powi(-e);
        let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], opts(tol, tol)).unwrap();
        s.advance_to(t_end, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        let err = ((s.y()[0] - ex[0]).powi(2) + (s.y()[1] - ex[1]).powi(2)).sqrt();
        pts.push(((s.stats().rhs_evaluations as f64).ln(), err.ln()));
        eprintln!("tol {tol:e}: {:?} err {err:e}", s.stats());
    }
    let slope = -fit_slope(&pts);
    eprintln!("adaptive order (error vs RHS evaluations): {slope}");
    assert!((slope - 5.0).abs() < 0.5, "order {slope}");
}

#[test]
fn dense_output_is_accurate_and_samples_are_counted() {
    let p = forced();
    let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], opts(1e-10, 1e-12)).unwrap();
    let mut n = 0;
    let mut worst: f64 = 0.0;
    let mut last_t = 0.0;
    s.advance_to(
        10.0,
        Some(SampleGrid {
            first: 0.0,
            step: 0.01,
        }),
        |t, y| {
            n += 1;
            assert!(t > last_t);
            last_t = t;
            worst = worst.max((y[0] - p.exact(t)[0]).abs());
        },
        &mut StepControl::default(),
    )
    .unwrap();
    // (0, 10] on a 0.01 grid: 1000 points (the last may round to just above 10)
    assert!((999..=1000).contains(&n), "{n}");
    assert!(worst < 1e-8, "dense error {worst}");
    // continuing reports only the new times
    let mut m = 0;
    s.advance_to(
        10.5,
        Some(SampleGrid {
            first: 0.0,
            step: 0.01,
        }),
        |_, _| m += 1,
        &mut StepControl::default(),
    )
    .unwrap();
    assert!((49..=51).contains(&m), "{m}");
    let mut m = 0;
    s.advance_to(
        11.0,
        Some(SampleGrid {
            first: 10.75,
            step: 0.25,
        }),
        |_, _| m += 1,
        &mut StepControl::default(),
    )
    .unwrap();
    assert_eq!(m, 2);
}

#[test]
fn stop_times_are_exact_step_ends() {
    let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], SolverOptions::default()).unwrap();
    let period = std::f64::consts::TAU / 0.9;
    for k in 1..=50 {
        let t_end = k as f64 * period;
        s.advance_to(t_end, None, |_, _| {}, &mut StepControl::default())
            .unwrap();
        assert_eq!(s.t().to_bits(), t_end.to_bits());
    }
    // t_end == t is a no-op, going backwards is refused
    let st = s.stats();
    s.advance_to(s.t(), None, |_, _| {}, &mut StepControl::default())
        .unwrap();
    assert_eq!(s.stats(), st);
    assert!(matches!(
        s.advance_to(1.0, None, |_, _| {}, &mut StepControl::default()),
        Err(SolverError::InvalidOption { field: "t_end", .. })
    ));
    let ex = forced().exact(s.t());
    assert!((s.y()[0] - ex[0]).abs() < 1e-6);
}

#[test]
fn cancel_and_progress() {
    let flag = AtomicBool::new(true);
    let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], SolverOptions::default()).unwrap();
    let mut ctl = StepControl {
        cancel: Some(&flag),
        ..Default::default()
    };
    assert_eq!(
        s.advance_to(10.0, None, |_, _| {}, &mut ctl),
        Err(SolverError::Cancelled { t: 0.0 })
    );
    flag.store(false, Ordering::Relaxed);
    let mut calls = 0;
    let mut prog = |_t: f64| calls += 1;
    let mut ctl = StepControl {
        cancel: Some(&flag),
        progress: Some(&mut prog),
    };
    s.advance_to(2000.0, None, |_, _| {}, &mut ctl).unwrap();
    let expected = s.stats().steps / PROGRESS_EVERY;
    assert_eq!(calls, expected);
    assert!(calls > 0);
}

struct Blowup;
impl OdeSystem<1> for Blowup {
    fn rhs(&self, _t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = y[0] * y[0];
    }
}

struct NanRhs;
impl OdeSystem<1> for NanRhs {
    fn rhs(&self, t: f64, _y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = if t > 0.5 { f64::NAN } else { 1.0 };
    }
}

#[test]
fn blow_up_and_nan_stop_with_an_error() {
    let mut s = Dopri5::new(Blowup, 0.0, [1.0], SolverOptions::default()).unwrap();
    let r = s.advance_to(2.0, None, |_, _| {}, &mut StepControl::default());
    assert!(r.is_err(), "{r:?}");
    assert!(
        s.t() < 1.0 + 1e-6 && s.y()[0].is_finite() && s.y()[0] > 1e3,
        "{} {:?}",
        s.t(),
        s.y()
    );
    // before the singularity the solution is 1/(1−t)
    let mut s = Dopri5::new(Blowup, 0.0, [1.0], SolverOptions::default()).unwrap();
    s.advance_to(0.9, None, |_, _| {}, &mut StepControl::default())
        .unwrap();
    assert_relative_eq!(s.y()[0], 10.0, max_relative = 1e-6);

    let mut s = Dopri5::new(NanRhs, 0.0, [0.0], SolverOptions::default()).unwrap();
    let r = s.advance_to(2.0, None, |_, _| {}, &mut StepControl::default());
    assert!(
        matches!(
            r,
            Err(SolverError::NonFinite { .. }) | Err(SolverError::StepSizeUnderflow { .. })
        ),
        "{r:?}"
    );
    assert!(s.y()[0].is_finite() && s.t() <= 0.5);

    let mut s = Dopri5::new(
        forced(),
        0.0,
        [1.0, 0.0],
        SolverOptions {
            max_steps: 5,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(matches!(
        s.advance_to(100.0, None, |_, _| {}, &mut StepControl::default()),
        Err(SolverError::StepLimit { steps: 5, .. })
    ));
    assert!(matches!(
        Dopri5::new(forced(), 0.0, [f64::NAN, 0.0], SolverOptions::default()),
        Err(SolverError::NonFinite { .. })
    ));
}

#[test]
fn bad_options_are_refused() {
    let cases: [(SolverOptions, &str); 6] = [
        (opts(0.0, 1e-10), "rtol"),
        (opts(f64::NAN, 1e-10), "rtol"),
        (opts(1e-8, -1.0), "atol"),
        (
            SolverOptions {
                h_init: Some(-1.0),
                ..Default::default()
            },
            "h_init",
        ),
        (
            SolverOptions {
                h_max: 0.0,
                ..Default::default()
            },
            "h_max",
        ),
        (
            SolverOptions {
                max_steps: 0,
                ..Default::default()
            },
            "max_steps",
        ),
    ];
    for (o, name) in cases {
        match Dopri5::new(forced(), 0.0, [1.0, 0.0], o) {
            Err(SolverError::InvalidOption { field, range, .. }) => {
                assert_eq!(field, name);
                assert!(!range.is_empty());
            }
            other => panic!("{name}: {:?}", other.err()),
        }
    }
    let msg = opts(2.0, 0.0).validate().unwrap_err().to_string();
    assert!(
        msg.contains("rtol") && msg.contains('2') && msg.contains("[1e-14, 1]"),
        "{msg}"
    );
    let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], SolverOptions::default()).unwrap();
    assert!(matches!(
        s.advance_to(
            1.0,
            Some(SampleGrid {
                first: 0.0,
                step: 0.0
            }),
            |_, _| {},
            &mut StepControl::default()
        ),
        Err(SolverError::InvalidOption {
            field: "samples.step",
            ..
        })
    ));
}

#[test]
fn system_mut_continuation_refreshes_fsal() {
    // change the forcing mid-run; result must equal a fresh start from the same state
    let mut s = Dopri5::new(forced(), 0.0, [1.0, 0.0], opts(1e-10, 1e-12)).unwrap();
    s.advance_to(5.0, None, |_, _| {}, &mut StepControl::default())
        .unwrap();
    let y5 = *s.y();
    s.system_mut().f = 0.0;
    s.advance_to(10.0, None, |_, _| {}, &mut StepControl::default())
        .unwrap();
    let mut fresh =
        Dopri5::new(Forced { f: 0.0, ..forced() }, 5.0, y5, opts(1e-10, 1e-12)).unwrap();
    fresh
        .advance_to(10.0, None, |_, _| {}, &mut StepControl::default())
        .unwrap();
    assert!((s.y()[0] - fresh.y()[0]).abs() < 1e-8);
    s.set_state(0.0, [1.0, 0.0]).unwrap();
    assert_eq!(s.t(), 0.0);
}
