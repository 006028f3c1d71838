//! Step-size control: Hairer's initial step guess, the PI controller
//! (Gustafsson, Lundh & Söderlind 1988) after accepted and rejected steps,
//! and the size of the next trial.

// Stage loops index several arrays by component: ranges are the clear form.
#![allow(clippy::needless_range_loop)]

use super::Dopri5;
use super::options::SolverError;
use super::step_loop::StepLoop;
use super::system::OdeSystem;

// Controller constants (Hairer's DOPRI5 defaults).
const SAFE: f64 = 0.9;
const FACC1: f64 = 1.0 / 0.2; // 1/facmin
const FACC2: f64 = 1.0 / 10.0; // 1/facmax
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
/// `ln 1e-4`: the floor of `facold`.
const LN_FACOLD_MIN: f64 = -9.210_340_371_976_184;
/// `β · ln facold` of a fresh controller (`facold = 1e-4`).
pub(super) const FACOLD0_BETA: f64 = BETA * LN_FACOLD_MIN;

impl<S: OdeSystem<N>, const N: usize> Dopri5<S, N> {
    /// Hairer's initial step guess (`HINIT`, order 5).
    pub(super) fn initial_step(&mut self) -> f64 {
        let (rtol, atol, hmax) = (self.opts.rtol, self.opts.atol, self.opts.h_max);
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..N {
            let sk = atol + rtol * self.y[i].abs();
            dnf += (self.f[i] / sk).powi(2);
            dny += (self.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(hmax);
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = self.y[i] + h * self.f[i];
        }
        let mut f1 = [0.0; N];
        self.system.rhs(self.t + h, &y1, &mut f1);
        self.stats.rhs_evaluations += 1;
        let mut der2 = 0.0;
        for i in 0..N {
            let sk = atol + rtol * self.y[i].abs();
            der2 += ((f1[i] - self.f[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12.is_finite() && der12 > 1e-15 {
            (0.01 / der12).powf(0.2)
        } else {
            (h * 1e-3).max(1e-6)
        };
        let h = (100.0 * h).min(h1).min(hmax);
        if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6f64.min(hmax)
        }
    }

    /// Size and end of the next trial step, and whether it is shorter than the
    /// controller's proposal (a forced retake/retry, or clamped to `t_end`).
    pub(super) fn plan_step(&self, lp: &mut StepLoop, t_end: f64) -> (f64, f64, bool) {
        let remaining = t_end - self.t;
        match lp.forced.take() {
            Some(h) if h < remaining => (h, self.t + h, true),
            Some(_) => (remaining, t_end, true),
            None => {
                let h = self.h.min(self.opts.h_max);
                lp.h_wanted = h;
                if 1.01 * h >= remaining {
                    (remaining, t_end, remaining < h)
                } else {
                    (h, self.t + h, false)
                }
            }
        }
    }

    /// A trial with a non-finite end: shrink the step; give up after 60 in a row.
    pub(super) fn reject_non_finite(
        &mut self,
        lp: &mut StepLoop,
        h: f64,
    ) -> Result<(), SolverError> {
        self.stats.rejected_steps += 1;
        lp.n_nonfinite += 1;
        if lp.n_nonfinite > 60 {
            return Err(SolverError::NonFinite { t: self.t });
        }
        self.h = 0.2 * h;
        self.reject = true;
        lp.targeted = false;
        Ok(())
    }

    /// Rejection after a failed error test (Hairer).
    pub(super) fn reject_for_error(&mut self, err: f64, h: f64) {
        let fac11 = err.powf(EXPO1);
        self.h = h / FACC1.min(fac11 / SAFE);
        self.reject = true;
        self.stats.rejected_steps += 1;
    }

    /// The controller's next step size after an accepted step (whole, or cut
    /// at an event on the dense output).
    pub(super) fn accepted_step_size(
        &mut self,
        err: f64,
        h: f64,
        end_theta: f64,
        h_wanted: f64,
    ) -> f64 {
        if end_theta < 1.0 && err > 1.0 {
            // The error estimate belongs to the kinked full trial: no controller
            // update; the step before the kink was acceptable.
            return h_wanted;
        }
        let l = err.ln();
        let fac11 = (EXPO1 * l).exp();
        let fac = (fac11 / self.facold_beta) / SAFE;
        let fac = FACC2.max(FACC1.min(fac));
        let mut hnew = h / fac;
        self.facold_beta = (BETA * l.max(LN_FACOLD_MIN)).exp();
        if self.reject {
            hnew = hnew.min(h);
        }
        self.reject = false;
        hnew
    }
}
