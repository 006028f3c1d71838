//! The continuation feature: the `c` key continues the current periodic
//! orbit in the bifurcation view's parameter, in the background
//! ([`worker`]), and the continued branches ([`branches`]) stream into the
//! view's overlay ([`overlay`]). This file is the model side: the job, its
//! state, its messages and how they change [`ContState`].
//!
//! - The job starts from the orbit the current simulation stopped on (its
//!   point at phase 0 and its period) at the parameter's current value and
//!   continues it to both ends of the view's range, one side each.
//! - Latest wins: every job has a generation; `c` again or Esc cancels the
//!   running one (its parts so far stay on screen, marked cancelled). The
//!   overlay is drawn while its parameter is focused (focusing another one
//!   hides it, coming back shows it again); a change of any other
//!   parameter makes it stale: it is dropped and a running job cancelled.
//! - Errors (no orbit at the current point, Newton failing at the start) are
//!   messages, never a panic.

pub mod branches;
pub mod overlay;
pub mod worker;

use gearscope::preset::Preset;

use super::job::{Command, Job, JobEvent, JobMsg};
use super::note::{self, Note};
use super::presets::same_except;
use super::simulation::SimState;
use super::sliders::SliderDef;
use branches::BranchesView;

/// One continuation to run: from `start` (a period-`period` orbit at
/// `key = value`) toward `lo` and toward `hi`.
#[derive(Debug, Clone, PartialEq)]
pub struct ContJob {
    /// The base preset (at the current value).
    pub preset: Preset,
    /// Dotted key continued in.
    pub key: String,
    /// Its current value (where the orbit is).
    pub value: f64,
    /// Lower end of the view's range.
    pub lo: f64,
    /// Upper end of the view's range.
    pub hi: f64,
    /// Period of the orbit, mesh periods.
    pub period: usize,
    /// The orbit's point at phase 0, `[x, v]`.
    pub start: [f64; 2],
}

/// What a running continuation posts.
#[derive(Debug, Clone, PartialEq)]
pub enum ContUpdate {
    /// Still running: stages finished of planned, time so far.
    Progress {
        /// Stages finished.
        done: usize,
        /// Stages planned.
        total: usize,
        /// Wall time so far.
        elapsed_ms: u128,
    },
    /// The branches of one side (0: toward `hi`, 1: toward `lo`) so far;
    /// replaces that side's earlier part.
    Part {
        /// Side.
        side: usize,
        /// Its branches.
        view: Box<BranchesView>,
    },
}

/// Progress, parts and the end of a continuation job (`Err` lists what
/// failed; the parts so far are kept).
pub type ContMsg = JobMsg<ContUpdate, ()>;

/// The continuation shown in the bifurcation view.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContState {
    /// The job: running, its error (or that it was cancelled), its wall time
    /// so far or of the finished job.
    pub job: Job<()>,
    /// Stages finished and planned of the running job.
    pub stages: (usize, usize),
    /// Key and base preset of the running or shown continuation.
    pub basis: Option<(String, Preset)>,
    /// Value and period it started from.
    pub origin: Option<(f64, usize)>,
    /// Each side's branches so far.
    pub sides: [Option<BranchesView>; 2],
    /// The newest job was cancelled by the user.
    pub cancelled: bool,
}

impl ContState {
    /// Both sides' branches together, when any arrived.
    pub fn view(&self) -> Option<BranchesView> {
        let mut it = self.sides.iter().flatten();
        let mut out = it.next()?.clone();
        for v in it {
            out.extend(v);
        }
        Some(out)
    }

    /// Whether the shown (or running) continuation belongs to `key` and to
    /// `preset` (apart from that key's value).
    pub fn is_current(&self, key: &str, preset: &Preset) -> bool {
        match &self.basis {
            Some((k, base)) => k == key && same_except(base, preset, key),
            None => false,
        }
    }

    /// Start `job` (replacing any other): the command and the message
    /// naming what is continued in `label`.
    pub fn start(&mut self, job: ContJob, label: &str) -> (Command<ContJob>, Note) {
        let gen_ = self.job.gen_ + 1;
        *self = ContState {
            job: Job::started(gen_),
            stages: (0, 4),
            basis: Some((job.key.clone(), job.preset.clone())),
            origin: Some((job.value, job.period)),
            ..ContState::default()
        };
        let text = format!(
            "continuing the period-{} orbit in {label} (c or Esc cancels)",
            job.period
        );
        let job = Box::new(job);
        (Command::Start { gen_, job }, note::info(text))
    }

    /// Cancel the running job: what streamed in so far stays, marked
    /// cancelled. `None` when nothing runs.
    pub fn cancel(&mut self) -> Option<(Command<ContJob>, Note)> {
        let cancel = self.job.cancel()?;
        self.cancelled = true;
        Some((cancel, note::info("continuation cancelled")))
    }

    /// After the preset changed: an overlay whose preset changed (apart from
    /// its own parameter's value) is dropped and a running job for it
    /// cancelled.
    pub fn after_change(&mut self, preset: &Preset) -> Option<Command<ContJob>> {
        match &self.basis {
            Some((key, base)) if !same_except(base, preset, key) => {}
            _ => return None,
        }
        let running = self.job.running;
        *self = ContState {
            job: Job {
                gen_: self.job.gen_ + 1,
                ..Job::default()
            },
            ..ContState::default()
        };
        running.then_some(Command::Cancel)
    }

    /// Apply a message of the worker: whether anything changed, and the
    /// message to show when the job ended.
    pub fn update(&mut self, msg: ContMsg) -> (bool, Option<Note>) {
        if !self.job.is_live(msg.gen_) {
            return (false, None); // stale
        }
        match msg.event {
            JobEvent::Update(ContUpdate::Progress {
                done,
                total,
                elapsed_ms,
            }) => {
                self.stages = (done, total);
                self.job.elapsed_ms = Some(elapsed_ms);
                (true, None)
            }
            JobEvent::Update(ContUpdate::Part { side, view }) if side < 2 => {
                self.sides[side] = Some(*view);
                (true, None)
            }
            JobEvent::Update(ContUpdate::Part { .. }) => (false, None),
            JobEvent::Done { result, elapsed_ms } => {
                self.stages.0 = self.stages.1;
                let shown = match &result {
                    Ok(()) => {
                        let n = self.view().map_or(0, |v| v.special.len());
                        note::info(format!("continuation done: {n} special points"))
                    }
                    Err(e) => note::error(format!("continuation: {e}")),
                };
                self.job.finish(result, elapsed_ms);
                (true, Some(shown))
            }
        }
    }
}

/// The job for the orbit of the current simulation `sim`, continued in
/// `def` (now at `value` in `preset`), or why there is none.
pub fn job_for(
    sim: &SimState,
    def: &SliderDef,
    value: f64,
    preset: &Preset,
) -> Result<ContJob, String> {
    if sim.running {
        return Err(
            "the current point is still being computed: press c again when it is done".into(),
        );
    }
    if let Some(e) = &sim.error {
        return Err(format!("no result at the current point ({e})"));
    }
    let Some(r) = &sim.result else {
        return Err("no result at the current point yet".into());
    };
    let Some(orbit) = r.orbit else {
        return Err(format!(
            "no periodic orbit at the current point ({}): continuation starts from an orbit that Newton confirmed",
            r.regime.label()
        ));
    };
    let (lo, hi) = crate::tui::sliders::swept(def);
    Ok(ContJob {
        preset: preset.clone(),
        key: def.key.to_string(),
        value,
        lo,
        hi,
        period: orbit.period,
        start: orbit.y,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::tui::app::{App, Effect, Msg, View};
    use crate::tui::fixtures::fixed_response;
    use crate::tui::job::{Command, JobMsg};
    use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

    fn part_msg(gen_: u64, side: usize, view: BranchesView) -> Msg {
        Msg::Cont(JobMsg::update(
            gen_,
            ContUpdate::Part {
                side,
                view: Box::new(view),
            },
        ))
    }

    fn is_current(app: &App) -> bool {
        app.current_cont().is_some()
    }

    fn press(c: KeyCode) -> Msg {
        Msg::Key(KeyEvent::new(c, KeyModifiers::NONE))
    }

    /// The default preset with the fixed (periodic) response, the error
    /// amplitude focused.
    pub(crate) fn ready_app() -> App {
        let mut app = crate::tui::fixtures::app_done_in(3);
        app.focus = 1; // error amplitude, explore [0, 0.3]
        app
    }

    fn cont_job(fx: &[Effect]) -> Option<(u64, &ContJob)> {
        fx.iter().find_map(|e| match e {
            Effect::Cont(Command::Start { gen_, job }) => Some((*gen_, &**job)),
            _ => None,
        })
    }

    #[test]
    fn c_starts_from_the_current_orbit_and_opens_the_view() {
        let mut app = ready_app();
        let fx = app.update(press(KeyCode::Char('c')));
        assert_eq!(app.view, View::Bifurcation);
        assert!(fx.iter().any(|e| matches!(e, Effect::Sweep(_))));
        let (g, job) = cont_job(&fx).expect("a continuation job");
        assert_eq!(g, 1);
        assert_eq!(job.key, "operating.error_amplitude");
        assert_eq!((job.value, job.lo, job.hi), (0.04, 0.0, 0.3));
        assert_eq!((job.period, job.start), (1, [1.12, 0.0]));
        assert!(app.cont.job.running);
        // c again cancels; a part posted after that is dropped
        let fx = app.update(press(KeyCode::Char('c')));
        assert_eq!(fx, vec![Effect::Cont(Command::Cancel)]);
        assert!(!app.cont.job.running && app.cont.cancelled);
        app.update(part_msg(1, 0, BranchesView::default()));
        assert!(app.cont.sides[0].is_none());
    }

    #[test]
    fn parts_stream_in_and_esc_cancels_before_closing() {
        let mut app = ready_app();
        app.update(press(KeyCode::Char('c')));
        let g = app.cont.job.gen_;
        let part =
            branches::BranchesView::from_continuation(&branches::tests::fixed_continuation());
        app.dirty = false;
        app.update(part_msg(g, 0, part.clone()));
        assert!(app.dirty);
        assert_eq!(app.cont.view().unwrap().branches, 2);
        app.update(Msg::Cont(JobMsg::update(
            g,
            ContUpdate::Progress {
                done: 2,
                total: 4,
                elapsed_ms: 900,
            },
        )));
        assert_eq!(app.cont.stages, (2, 4));
        // Esc cancels first, keeping the view and the part
        let fx = app.update(press(KeyCode::Esc));
        assert_eq!(fx, vec![Effect::Cont(Command::Cancel)]);
        assert_eq!(app.view, View::Bifurcation);
        assert_eq!(app.cont.view().unwrap().branches, 2);
        // then closes the view
        app.update(press(KeyCode::Esc));
        assert_eq!(app.view, View::Charts);
        assert!(!app.quit);
    }

    #[test]
    fn errors_are_messages_and_stale_overlays_go() {
        let mut app = ready_app();
        // no orbit at the current point
        let mut r = fixed_response();
        r.orbit = None;
        app.sim.result = Some(r);
        let fx = app.update(press(KeyCode::Char('c')));
        assert!(cont_job(&fx).is_none());
        let (text, level) = app.message.clone().unwrap();
        assert_eq!(level, crate::tui::note::Level::Error);
        assert!(text.contains("no periodic orbit"), "{text}");
        // a failed job: the message, not a panic
        app.sim.result = Some(fixed_response());
        app.update(press(KeyCode::Char('c')));
        let g = app.cont.job.gen_;
        app.update(Msg::Cont(JobMsg::done(
            g,
            Err("Newton's method did not converge".into()),
            5,
        )));
        assert!(!app.cont.job.running);
        assert!(app.message.as_ref().unwrap().0.contains("did not converge"));
        // moving the continued parameter keeps the overlay…
        app.update(press(KeyCode::Right));
        assert!(app.cont.basis.is_some());
        // …focusing another one hides it, coming back shows it again…
        app.update(press(KeyCode::Up));
        assert!(app.cont.basis.is_some() && !is_current(&app));
        app.update(press(KeyCode::Down));
        assert!(is_current(&app));
        // …changing another one drops it
        app.update(press(KeyCode::Up));
        app.update(press(KeyCode::Right));
        assert!(app.cont.basis.is_none());
        // a running job is cancelled when its overlay goes stale
        app.update(Msg::Sim(JobMsg::done(
            app.sim.gen_,
            Ok(Box::new(fixed_response())),
            1,
        )));
        app.update(press(KeyCode::Char('c')));
        assert!(app.cont.job.running);
        app.update(press(KeyCode::Down));
        assert!(
            app.cont.job.running,
            "focusing another parameter does not cancel"
        );
        // c there starts a job for that parameter (the worker drops the old one)
        let g = app.cont.job.gen_;
        let fx = app.update(press(KeyCode::Char('c')));
        let (n, job) = cont_job(&fx).expect("a new job");
        assert_eq!((n, job.key.as_str()), (g + 1, "operating.error_amplitude"));
        assert!(app.cont.job.running && is_current(&app));
        app.update(press(KeyCode::Up));
        let fx = app.update(press(KeyCode::Right));
        assert!(fx.contains(&Effect::Cont(Command::Cancel)));
        assert!(!app.cont.job.running && app.cont.basis.is_none());
    }
}
