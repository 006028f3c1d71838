//! The integration loop of [`Dopri5`]: construction, state, and
//! [`Dopri5::advance_to_with_events`], which strings the trial step, event
//! handling, error test, controller and dense samples together.

use std::sync::atomic::Ordering;

use super::Dopri5;
use super::control::FACOLD0_BETA;
use super::events::StepEnd;
use super::options::{
    EventRestart, PROGRESS_EVERY, SampleGrid, SolverError, SolverOptions, SolverStats, StepControl,
};
use super::step_loop::StepLoop;
use super::system::{MAX_EVENTS, OdeSystem};
use super::tableau::Trial;

impl<S: OdeSystem<N>, const N: usize> Dopri5<S, N> {
    /// A solver at `(t0, y0)`. Fails on invalid options or a non-finite start.
    pub fn new(
        system: S,
        t0: f64,
        y0: [f64; N],
        options: SolverOptions,
    ) -> Result<Self, SolverError> {
        options.validate()?;
        let mut s = Self {
            system,
            opts: options,
            t: t0,
            y: y0,
            f: [0.0; N],
            h: 0.0,
            facold_beta: FACOLD0_BETA.exp(),
            reject: false,
            stale: true,
            stats: SolverStats::default(),
            events_enabled: true,
            restart: EventRestart::Retake,
            n_ev: 0,
            g: [0.0; MAX_EVENTS],
            side: [0.0; MAX_EVENTS],
            last_event: None,
        };
        s.set_state(t0, y0)?;
        Ok(s)
    }

    /// Current time (the last step end).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    /// Work counters.
    pub fn stats(&self) -> SolverStats {
        self.stats
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Mutable access to the system (e.g. to change parameters and continue).
    /// The cached derivative and switching functions are refreshed before the next step.
    pub fn system_mut(&mut self) -> &mut S {
        self.stale = true;
        &mut self.system
    }

    /// The options in force.
    pub fn options(&self) -> &SolverOptions {
        &self.opts
    }

    /// Proposed size of the next step.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Time and index of the most recent located crossing.
    pub fn last_event(&self) -> Option<(f64, usize)> {
        self.last_event
    }

    /// Turn event location on or off (on by default; off = plain DOPRI5).
    pub fn set_events_enabled(&mut self, on: bool) {
        self.events_enabled = on;
        self.stale = true;
    }

    #[doc(hidden)]
    pub fn set_event_restart(&mut self, mode: EventRestart) {
        self.restart = mode;
    }

    /// Move to `(t, y)` (e.g. a renormalised tangent state, or a new start):
    /// recomputes the derivative (FSAL) and the switching functions, keeps
    /// the step-size controller's state (call [`Self::reset_step_size`] for a
    /// fresh initial step guess). A non-finite `t` or `y` is refused and the
    /// solver is left unchanged.
    pub fn set_state(&mut self, t: f64, y: [f64; N]) -> Result<(), SolverError> {
        if !t.is_finite() || y.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NonFinite { t });
        }
        let (t_old, y_old) = (self.t, self.y);
        self.t = t;
        self.y = y;
        if let Err(e) = self.refresh() {
            self.t = t_old;
            self.y = y_old;
            self.stale = true;
            return Err(e);
        }
        if self.h.is_nan() || self.h <= 0.0 {
            self.reset_step_size();
        }
        Ok(())
    }

    /// Forget the step-size history: `h_init`, or Hairer's guess at the current point.
    pub fn reset_step_size(&mut self) {
        self.facold_beta = FACOLD0_BETA.exp();
        self.reject = false;
        self.h = match self.opts.h_init {
            Some(h) => h.min(self.opts.h_max),
            None => self.initial_step(),
        };
    }

    /// Recompute FSAL derivative and switching functions at the current point.
    pub(super) fn refresh(&mut self) -> Result<(), SolverError> {
        self.n_ev = if self.events_enabled {
            self.system.event_count().min(MAX_EVENTS)
        } else {
            0
        };
        self.g = [0.0; MAX_EVENTS];
        self.side = [0.0; MAX_EVENTS];
        if self.n_ev > 0 {
            self.system.events(self.t, &self.y, &mut self.g);
        }
        self.refresh_derivative();
        if self.f.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        self.stale = false;
        Ok(())
    }

    /// FSAL derivative at the current point in the current mode.
    pub(super) fn refresh_derivative(&mut self) {
        let mode = self.mode();
        self.system.rhs_in_mode(self.t, &self.y, &mode, &mut self.f);
        self.stats.rhs_evaluations += 1;
    }

    /// Integrate to exactly `t_end` (a step end), reporting the sample grid
    /// times in `(t, t_end]` to `on_sample` from the dense output.
    #[inline]
    pub fn advance_to(
        &mut self,
        t_end: f64,
        samples: Option<SampleGrid>,
        on_sample: impl FnMut(f64, &[f64; N]),
        control: &mut StepControl,
    ) -> Result<(), SolverError> {
        self.advance_to_with_events(t_end, samples, on_sample, |_, _, _| {}, control)
    }

    /// [`Self::advance_to`], also calling `on_event(t, k, y)` at each located
    /// crossing of switching function `k` (a step end; `y` the state there).
    ///
    /// One pass of the loop is one trial step: budget checks, the step size
    /// ([`Self::plan_step`]), the trial, where it ends given its switching
    /// functions ([`Self::decide_step_end`]), the error test and controller
    /// ([`Self::reject_for_error`], [`Self::accepted_step_size`]), the
    /// samples inside it ([`Self::emit_samples`]) and the move to its end
    /// ([`Self::commit_step`]).
    pub fn advance_to_with_events(
        &mut self,
        t_end: f64,
        samples: Option<SampleGrid>,
        mut on_sample: impl FnMut(f64, &[f64; N]),
        mut on_event: impl FnMut(f64, usize, &[f64; N]),
        control: &mut StepControl,
    ) -> Result<(), SolverError> {
        let Some(mut next_j) = self.begin(t_end, samples)? else {
            return Ok(());
        };
        let mut lp = StepLoop {
            n_trials: 0,
            n_nonfinite: 0,
            forced: None,
            targeted: false,
            h_wanted: self.h,
        };
        loop {
            self.check_budget(control, lp.n_trials)?;
            lp.n_trials += 1;
            let (h, t1, shortened) = self.plan_step(&mut lp, t_end);
            if h.is_nan() || h <= 16.0 * f64::EPSILON * self.t.abs() || t1 <= self.t {
                return Err(SolverError::StepSizeUnderflow { t: self.t, h });
            }
            let tr = self.trial(h, t1);
            self.stats.rhs_evaluations += 6;
            if !tr.err.is_finite() {
                self.reject_non_finite(&mut lp, h)?;
                continue;
            }
            lp.n_nonfinite = 0;
            let mut rcoef: Option<[[f64; N]; 4]> = None;
            let short = shortened && t1 != t_end;
            let Some((end_theta, end_event, g1)) =
                self.trial_end(&tr, &mut lp, &mut rcoef, short, &mut on_event)
            else {
                continue;
            };
            if tr.err > 1.0 && end_theta == 1.0 {
                self.reject_for_error(tr.err, h);
                lp.targeted = false;
                continue;
            }
            let hnew = self.accepted_step_size(tr.err, h, end_theta, lp.h_wanted);
            lp.targeted = false;
            self.stats.steps += 1;
            let (t_new, y_new) = self.step_end_state(&tr, end_theta, &mut rcoef);
            if let Some(sg) = samples {
                let end = (t_new, &y_new, t_end);
                self.emit_samples(sg, &mut next_j, &tr, &mut rcoef, end, &mut on_sample);
            }
            self.commit_step(&tr, t_new, y_new, end_theta, end_event, &g1)?;
            if let Some((k, _)) = end_event {
                self.record_event(t_new, k, &mut on_event);
            }
            let was_short = shortened || end_theta < 1.0;
            self.h = if was_short {
                hnew.max(lp.h_wanted)
            } else {
                hnew
            };
            self.report_progress(control);
            if self.t == t_end {
                return Ok(());
            }
        }
    }

    /// Checks at the start of [`Self::advance_to_with_events`]: a valid
    /// `t_end`, fresh derivative and switching functions; returns the index
    /// of the first sample, or `None` when `t_end` is the current time.
    pub(super) fn begin(
        &mut self,
        t_end: f64,
        samples: Option<SampleGrid>,
    ) -> Result<Option<f64>, SolverError> {
        if !t_end.is_finite() || t_end < self.t {
            return Err(SolverError::InvalidOption {
                field: "t_end",
                value: t_end,
                range: "[t, inf), finite",
            });
        }
        if self.stale {
            self.refresh()?;
        }
        let next_j = self.first_sample_index(samples)?;
        Ok((t_end != self.t).then_some(next_j))
    }

    /// Where the trial `tr` ends given its switching functions:
    /// `Some((theta, event, g1))` with `g1` the switching functions at the
    /// trial end, or `None` when the trial is redone (set up in `lp`; `short`:
    /// it was forced below the controller's proposal).
    #[allow(clippy::type_complexity)]
    pub(super) fn trial_end(
        &mut self,
        tr: &Trial<N>,
        lp: &mut StepLoop,
        rcoef: &mut Option<[[f64; N]; 4]>,
        short: bool,
        on_event: &mut impl FnMut(f64, usize, &[f64; N]),
    ) -> Option<(f64, Option<(usize, f64)>, [f64; MAX_EVENTS])> {
        if self.n_ev == 0 {
            return Some((1.0, None, [0.0; MAX_EVENTS]));
        }
        let g1 = self.g_at(tr.t1, &tr.y1);
        match self.decide_step_end(tr, &g1, rcoef, lp.targeted, on_event) {
            StepEnd::At { theta, event } => Some((theta, event, g1)),
            other => {
                lp.redo(other, tr.h, short);
                None
            }
        }
    }

    /// The progress callback, every [`PROGRESS_EVERY`] accepted steps.
    pub(super) fn report_progress(&self, control: &mut StepControl) {
        if self.stats.steps % PROGRESS_EVERY == 0 {
            if let Some(p) = control.progress.as_mut() {
                p(self.t);
            }
        }
    }

    /// Cancellation and the step limit, checked before every trial step.
    pub(super) fn check_budget(
        &self,
        control: &StepControl,
        n_trials: u64,
    ) -> Result<(), SolverError> {
        if control.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(SolverError::Cancelled { t: self.t });
        }
        if n_trials >= self.opts.max_steps {
            return Err(SolverError::StepLimit {
                t: self.t,
                steps: n_trials,
            });
        }
        Ok(())
    }

    /// Move to the end of the accepted trial: state, FSAL derivative,
    /// switching functions and, at an event, the side being entered.
    pub(super) fn commit_step(
        &mut self,
        tr: &Trial<N>,
        t_new: f64,
        y_new: [f64; N],
        end_theta: f64,
        end_event: Option<(usize, f64)>,
        g1: &[f64; MAX_EVENTS],
    ) -> Result<(), SolverError> {
        self.t = t_new;
        self.y = y_new;
        if end_theta < 1.0 {
            self.g = self.g_at(t_new, &y_new);
        } else {
            self.f = tr.k[6];
            self.g = *g1;
        }
        if let Some((k, new_sign)) = end_event {
            if self.g[k] == 0.0 || self.g[k].signum() != new_sign {
                self.g[k] = 0.0;
                self.side[k] = new_sign;
            }
        }
        if end_theta < 1.0 || (S::MODE_LOCKED && end_event.is_some()) {
            // New start point (dense value) or new mode: fresh FSAL derivative.
            self.refresh_derivative();
            if self.f.iter().any(|v| !v.is_finite()) {
                return Err(SolverError::NonFinite { t: t_new });
            }
        }
        Ok(())
    }
}
