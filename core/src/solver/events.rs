//! Event location: the modes of a step, the brackets and the Illinois
//! root finder of switching-function crossings on the dense output, and
//! what a located crossing does to the step (retake, or cut on the dense
//! output where that is accurate).

// Stage loops index several arrays by component: ranges are the clear form.
#![allow(clippy::needless_range_loop)]

use super::Dopri5;
use super::dense::dense_eval;
use super::options::EventRestart;
use super::system::{MAX_EVENTS, OdeSystem};
use super::tableau::Trial;

/// Where a trial step ends, decided from its switching functions.
pub(super) enum StepEnd {
    /// A crossing sat at the step start and changed the mode: retry the step.
    RetryInNewMode,
    /// Retake the step with this size, up to the located crossing.
    RetakeTo(f64),
    /// End at `theta` (1 = the full step), with the event `(k, new_sign)` there if any.
    At {
        theta: f64,
        event: Option<(usize, f64)>,
    },
}

/// A bracket `[a, b]` (in theta) of a crossing: `g(a) = fa` on the old side,
/// `g(b) = fb` on the new side (`new_sign`).
pub(super) struct Bracket {
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    new_sign: f64,
}

impl<S: OdeSystem<N>, const N: usize> Dopri5<S, N> {
    /// The side of every switching surface the current step starts on (0 = unknown).
    #[inline]
    pub(super) fn mode(&self) -> [f64; MAX_EVENTS] {
        let mut m = [0.0; MAX_EVENTS];
        for k in 0..self.n_ev {
            m[k] = if self.g[k] != 0.0 {
                self.g[k].signum()
            } else {
                self.side[k]
            };
        }
        m
    }

    #[inline]
    pub(super) fn g_at(&self, t: f64, y: &[f64; N]) -> [f64; MAX_EVENTS] {
        let mut g = [0.0; MAX_EVENTS];
        self.system.events(t, y, &mut g);
        g
    }

    /// Earliest crossing inside `trial`, as `(theta_new_side, k, new_sign)`, after
    /// handling crossings that sit at the step start (returned in `at_start`).
    pub(super) fn find_crossing(
        &self,
        tr: &Trial<N>,
        g1: &[f64; MAX_EVENTS],
        r: &mut Option<[[f64; N]; 4]>,
        at_start: &mut [f64; MAX_EVENTS],
    ) -> Option<(f64, usize, f64)> {
        let mut best: Option<(f64, usize, f64)> = None;
        let tol_theta = (4.0 * f64::EPSILON * self.t.abs().max(tr.t1.abs()) + 1e-13 * tr.h) / tr.h;
        let tiny = 100.0 * tol_theta;
        for k in 0..self.n_ev {
            let Some(br) = self.bracket(tr, g1, k, r) else {
                continue;
            };
            let rr = *r.get_or_insert_with(|| tr.dense(&self.y));
            let root = if br.fb == 0.0 {
                1.0
            } else {
                self.illinois(tr, &rr, k, &br, tol_theta)
            };
            if root <= tiny && self.g[k] != 0.0 {
                at_start[k] = br.new_sign;
                continue;
            }
            if best.is_none_or(|(th, _, _)| root < th) {
                best = Some((root, k, br.new_sign));
            }
        }
        best
    }

    /// Bracket `[a, b]` in theta of a crossing of switching function `k`
    /// inside the trial, with `sign(g(a))` the old side and `g(b)` on the new
    /// side; `None` when `g_k` does not change side.
    pub(super) fn bracket(
        &self,
        tr: &Trial<N>,
        g1: &[f64; MAX_EVENTS],
        k: usize,
        r: &mut Option<[[f64; N]; 4]>,
    ) -> Option<Bracket> {
        let (ga, gb) = (self.g[k], g1[k]);
        if ga != 0.0 {
            if gb != 0.0 && gb.signum() == ga.signum() {
                return None;
            }
            return Some(Bracket {
                a: 0.0,
                fa: ga,
                b: 1.0,
                fb: gb,
                new_sign: -ga.signum(),
            });
        }
        let s = self.side[k];
        if s == 0.0 || gb == 0.0 || gb.signum() == s {
            return None;
        }
        // Re-crossing after a crossing at the start: find a point on side s.
        let (t0, y0) = (self.t, &self.y);
        let rr = r.get_or_insert_with(|| tr.dense(y0));
        let mut found = None;
        for j in 1..8 {
            let th = j as f64 / 8.0;
            let gj = self.g_at(t0 + th * tr.h, &dense_eval(y0, rr, th))[k];
            if gj.signum() == s && gj != 0.0 {
                found = Some((th, gj));
            } else if found.is_some() {
                break;
            }
        }
        let (a, fa) = found?;
        Some(Bracket {
            a,
            fa,
            b: 1.0,
            fb: gb,
            new_sign: -s,
        })
    }

    /// Illinois method on the bracket `br` of switching function `k`, on the
    /// dense output `rr`, to `tol_theta`; returns the end on the new side.
    pub(super) fn illinois(
        &self,
        tr: &Trial<N>,
        rr: &[[f64; N]; 4],
        k: usize,
        br: &Bracket,
        tol_theta: f64,
    ) -> f64 {
        let (t0, y0) = (self.t, &self.y);
        let (mut a, mut fa, mut b, mut fb) = (br.a, br.fa, br.b, br.fb);
        let mut sidec = 0i8;
        for _ in 0..200 {
            if b - a <= tol_theta {
                break;
            }
            let mut c = (a * fb - b * fa) / (fb - fa);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            let gc = self.g_at(t0 + c * tr.h, &dense_eval(y0, rr, c))[k];
            if gc == 0.0 {
                b = c;
                break;
            }
            if gc.signum() == fb.signum() {
                b = c;
                fb = gc;
                if sidec == 1 {
                    fa *= 0.5;
                }
                sidec = 1;
            } else {
                a = c;
                fa = gc;
                if sidec == -1 {
                    fb *= 0.5;
                }
                sidec = -1;
            }
        }
        b
    }

    /// Count and report a crossing of switching function `k` at the current point `t`.
    pub(super) fn record_event(
        &mut self,
        t: f64,
        k: usize,
        on_event: &mut impl FnMut(f64, usize, &[f64; N]),
    ) {
        self.stats.events += 1;
        self.last_event = Some((t, k));
        on_event(t, k, &self.y);
    }

    /// Crossings located within rounding of the step start: the start already
    /// is on the new side (counted and reported as events). Returns whether any.
    pub(super) fn mark_start_crossings(
        &mut self,
        at_start: &[f64; MAX_EVENTS],
        on_event: &mut impl FnMut(f64, usize, &[f64; N]),
    ) -> bool {
        let mut any = false;
        for k in 0..self.n_ev {
            if at_start[k] != 0.0 {
                self.g[k] = 0.0;
                self.side[k] = at_start[k];
                self.record_event(self.t, k, on_event);
                any = true;
            }
        }
        any
    }

    /// Event handling: where the trial `tr` ends, given its switching functions
    /// `g1` at the trial end (see the module docs, "Events").
    pub(super) fn decide_step_end(
        &mut self,
        tr: &Trial<N>,
        g1: &[f64; MAX_EVENTS],
        rcoef: &mut Option<[[f64; N]; 4]>,
        targeted: bool,
        on_event: &mut impl FnMut(f64, usize, &[f64; N]),
    ) -> StepEnd {
        let mut at_start = [0.0; MAX_EVENTS];
        let cross = self.find_crossing(tr, g1, rcoef, &mut at_start);
        let mode_changed = self.mark_start_crossings(&at_start, on_event);
        if S::MODE_LOCKED && mode_changed {
            // The trial ran in the old mode: retry the same step in the new one.
            self.refresh_derivative();
            self.stats.rejected_steps += 1;
            return StepEnd::RetryInNewMode;
        }
        let full = StepEnd::At {
            theta: 1.0,
            event: None,
        };
        let Some((theta, k, new_sign)) = cross else {
            return full;
        };
        let (h, err) = (tr.h, tr.err);
        let tiny = 100.0 * (4.0 * f64::EPSILON * tr.t1.abs() + 1e-13 * h) / h;
        if 1.0 - theta <= tiny {
            return StepEnd::At {
                theta: 1.0,
                event: (err <= 1.0).then_some((k, new_sign)),
            };
        }
        // The dense output's error at theta from a wrong step end
        // scales like theta² (Hermite weights of the end data).
        let dense_ok = (targeted && err <= 1.0) || theta * theta * err <= 1e-3;
        let at_event = StepEnd::At {
            theta,
            event: Some((k, new_sign)),
        };
        match self.restart {
            EventRestart::Retake if !dense_ok => {
                self.stats.rejected_steps += 1;
                StepEnd::RetakeTo(theta * h)
            }
            EventRestart::Retake => at_event,
            EventRestart::Dense if err <= 1.0 => at_event,
            EventRestart::Dense => full,
        }
    }
}
