//! The state of one [`Dopri5::advance_to_with_events`](super::Dopri5::advance_to_with_events)
//! call, shared by the loop (`driver`) and the step-size controller (`control`).

use super::events::StepEnd;

/// Loop state of one [`Dopri5::advance_to_with_events`](super::Dopri5::advance_to_with_events) call.
pub(super) struct StepLoop {
    /// Trial steps taken in this call.
    pub(super) n_trials: u64,
    /// Consecutive trials with a non-finite end.
    pub(super) n_nonfinite: u32,
    /// Size imposed on the next trial (a retake up to an event, or a retry).
    pub(super) forced: Option<f64>,
    /// The current trial was aimed at a located crossing.
    pub(super) targeted: bool,
    /// The controller's proposal before any shortening.
    pub(super) h_wanted: f64,
}

impl StepLoop {
    /// Set up the next trial after a trial of size `h` that is not accepted as
    /// it stands: a retry in the new mode (same size when it was `short`, i.e.
    /// forced below the controller's proposal), or a retake up to the crossing.
    pub(super) fn redo(&mut self, end: StepEnd, h: f64, short: bool) {
        match end {
            StepEnd::RetryInNewMode if short => self.forced = Some(h),
            StepEnd::RetakeTo(h_event) => {
                self.forced = Some(h_event);
                self.targeted = true;
            }
            _ => {}
        }
    }
}
