//! Test support: fixed-step runs of the solver and a least-squares slope
//! (for the convergence orders measured here and in the equation's tests).

use super::Dopri5;
use super::options::EventRestart;
use super::system::{MAX_EVENTS, OdeSystem};

/// Least-squares slope of `(x, y)` points.
pub(crate) fn fit_slope(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

impl<S: OdeSystem<N>, const N: usize> Dopri5<S, N> {
    /// Fixed nominal step `h` to `t_end` (tests only, no error control). With
    /// `mode = Some(..)` crossings are made step ends like in `advance_to`:
    /// `Retake` retakes the step up to the located root (at most 4 times, then
    /// takes the dense value), `Dense` cuts the step at the root with the dense output.
    /// Crossing location and the move to the step end are `advance_to`'s own.
    pub(crate) fn fixed_run(&mut self, h: f64, t_end: f64, mode: Option<EventRestart>) {
        self.refresh().unwrap();
        if mode.is_none() {
            self.n_ev = 0;
        }
        while self.t < t_end {
            let mut hh = h.min(t_end - self.t);
            let mut retakes = 0;
            loop {
                let t1 = if hh == t_end - self.t {
                    t_end
                } else {
                    self.t + hh
                };
                let tr = self.trial(hh, t1);
                self.stats.rhs_evaluations += 6;
                let g1 = if self.n_ev > 0 {
                    self.g_at(t1, &tr.y1)
                } else {
                    [0.0; MAX_EVENTS]
                };
                let mut theta_end = 1.0;
                let mut event = None;
                let mut rcoef = None;
                if self.n_ev > 0 {
                    let mut at_start = [0.0; MAX_EVENTS];
                    let cross = self.find_crossing(&tr, &g1, &mut rcoef, &mut at_start);
                    self.mark_start_crossings(&at_start, &mut |_, _, _| {});
                    if let Some((theta, k, new_sign)) = cross {
                        if 1.0 - theta > 1e-10 {
                            if mode == Some(EventRestart::Retake) && retakes < 4 {
                                retakes += 1;
                                hh *= theta;
                                continue;
                            }
                            theta_end = theta;
                        }
                        self.stats.events += 1;
                        event = Some((k, new_sign));
                    }
                }
                let (t_new, y_new) = self.step_end_state(&tr, theta_end, &mut rcoef);
                self.commit_step(&tr, t_new, y_new, theta_end, event, &g1)
                    .unwrap();
                break;
            }
        }
    }

    /// Take `n` steps of fixed size `h` without error control or events (tests only).
    pub(crate) fn fixed_steps(&mut self, h: f64, n: usize) {
        for _ in 0..n {
            let t1 = self.t + h;
            let tr = self.trial(h, t1);
            self.stats.rhs_evaluations += 6;
            self.t = t1;
            self.y = tr.y1;
            self.f = tr.k[6];
        }
    }
}
