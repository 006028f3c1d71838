//! Continuation in the explorer: the `c` key continues the current periodic
//! orbit in the bifurcation view's parameter, in the background
//! ([`super::continuation_worker`]), and the continued branches stream into
//! the view's overlay. This file is the model side: the job, its state, its
//! messages and how they change the [`App`].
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

use gearscope::preset::Preset;

use super::app::{App, Effect, View, same_except};
use super::branches::BranchesView;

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

/// Progress and results of a continuation job.
#[derive(Debug, Clone, PartialEq)]
pub enum ContMsg {
    /// Still running: stages finished of planned, time so far.
    Progress {
        /// Job generation.
        gen_: u64,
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
        /// Job generation.
        gen_: u64,
        /// Side.
        side: usize,
        /// Its branches.
        view: Box<BranchesView>,
    },
    /// The job ended; `Err` lists what failed (the parts so far are kept).
    Done {
        /// Job generation.
        gen_: u64,
        /// Ok, or why a side failed.
        result: Result<(), String>,
        /// Wall time of the job.
        elapsed_ms: u128,
    },
}

/// The continuation shown in the bifurcation view.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContState {
    /// Generation of the newest job submitted.
    pub gen_: u64,
    /// A job is running.
    pub running: bool,
    /// Stages finished and planned of the running job.
    pub stages: (usize, usize),
    /// Wall time of the running job so far, or of the finished one.
    pub elapsed_ms: u128,
    /// Key and base preset of the running or shown continuation.
    pub basis: Option<(String, Preset)>,
    /// Value and period it started from.
    pub origin: Option<(f64, usize)>,
    /// Each side's branches so far.
    pub sides: [Option<BranchesView>; 2],
    /// Why the newest job failed, or that it was cancelled.
    pub error: Option<String>,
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
}

/// Whether the shown (or running) continuation belongs to the focused key
/// and the current preset (apart from that key's value).
pub fn is_current(app: &App) -> bool {
    let key = app.focused().key;
    match &app.cont.basis {
        Some((k, base)) => k == key && same_except(base, &app.preset, key),
        None => false,
    }
}

/// The `c` key: cancel the running job of the focused parameter, else start
/// one from the current orbit (which replaces a job of another parameter).
pub fn toggle(app: &mut App) -> Vec<Effect> {
    if app.cont.running && is_current(app) {
        return cancel(app);
    }
    let mut effects = Vec::new();
    if app.view != View::Bifurcation {
        effects.extend(app.toggle_bifurcation());
    }
    match job(app) {
        Ok(job) => {
            app.cont = ContState {
                gen_: app.cont.gen_ + 1,
                running: true,
                stages: (0, 4),
                basis: Some((job.key.clone(), job.preset.clone())),
                origin: Some((job.value, job.period)),
                ..ContState::default()
            };
            app.info(format!(
                "continuing the period-{} orbit in {} (c or Esc cancels)",
                job.period,
                app.focused().label
            ));
            effects.push(Effect::Continue {
                gen_: app.cont.gen_,
                job: Box::new(job),
            });
        }
        Err(e) => app.error(e),
    }
    effects
}

/// The job for the current orbit, or why there is none.
fn job(app: &App) -> Result<ContJob, String> {
    if app.sim.running {
        return Err(
            "the current point is still being computed: press c again when it is done".into(),
        );
    }
    if let Some(e) = &app.sim.error {
        return Err(format!("no result at the current point ({e})"));
    }
    let Some(r) = &app.sim.result else {
        return Err("no result at the current point yet".into());
    };
    let Some(orbit) = r.orbit else {
        return Err(format!(
            "no periodic orbit at the current point ({}): continuation starts from an orbit that Newton confirmed",
            r.regime.label()
        ));
    };
    let def = *app.focused();
    let range = def.range();
    Ok(ContJob {
        preset: app.preset.clone(),
        key: def.key.to_string(),
        value: app.value(app.focus),
        lo: def.explore.0.max(range.min),
        hi: def.explore.1.min(range.max),
        period: orbit.period,
        start: orbit.y,
    })
}

/// Cancel the running job: what streamed in so far stays, marked cancelled.
pub fn cancel(app: &mut App) -> Vec<Effect> {
    if !app.cont.running {
        return Vec::new();
    }
    app.cont.gen_ += 1; // drop whatever the job still posts
    app.cont.running = false;
    app.cont.cancelled = true;
    app.info("continuation cancelled");
    vec![Effect::CancelContinue]
}

/// After the preset or the focus changed: an overlay whose preset changed
/// (apart from its own parameter's value) is dropped and a running job for
/// it cancelled.
pub fn after_change(app: &mut App) -> Vec<Effect> {
    match &app.cont.basis {
        Some((key, base)) if !same_except(base, &app.preset, key) => {}
        _ => return Vec::new(),
    }
    let running = app.cont.running;
    app.cont = ContState {
        gen_: app.cont.gen_ + 1,
        ..ContState::default()
    };
    if running {
        vec![Effect::CancelContinue]
    } else {
        Vec::new()
    }
}

/// Apply a message of the worker.
pub fn update(app: &mut App, msg: ContMsg) -> Vec<Effect> {
    let s = &mut app.cont;
    match msg {
        ContMsg::Progress {
            gen_,
            done,
            total,
            elapsed_ms,
        } if gen_ == s.gen_ && s.running => {
            s.stages = (done, total);
            s.elapsed_ms = elapsed_ms;
        }
        ContMsg::Part { gen_, side, view } if gen_ == s.gen_ && s.running && side < 2 => {
            s.sides[side] = Some(*view);
        }
        ContMsg::Done {
            gen_,
            result,
            elapsed_ms,
        } if gen_ == s.gen_ && s.running => {
            s.running = false;
            s.elapsed_ms = elapsed_ms;
            s.stages.0 = s.stages.1;
            match result {
                Ok(()) => {
                    let n = s.view().map_or(0, |v| v.special.len());
                    app.info(format!("continuation done: {n} special points"));
                }
                Err(e) => {
                    s.error = Some(e.clone());
                    app.error(format!("continuation: {e}"));
                }
            }
        }
        _ => return Vec::new(), // stale
    }
    app.dirty = true;
    Vec::new()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::tui::app::Msg;
    use crate::tui::data::tests::fixed_response;
    use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

    fn press(c: KeyCode) -> Msg {
        Msg::Key(KeyEvent::new(c, KeyModifiers::NONE))
    }

    /// The default preset with the fixed (periodic) response, the error
    /// amplitude focused.
    pub(crate) fn ready_app() -> App {
        let mut app = crate::tui::data::tests::app_done_in(3);
        app.focus = 1; // error amplitude, explore [0, 0.3]
        app
    }

    fn cont_job(fx: &[Effect]) -> Option<(u64, &ContJob)> {
        fx.iter().find_map(|e| match e {
            Effect::Continue { gen_, job } => Some((*gen_, &**job)),
            _ => None,
        })
    }

    #[test]
    fn c_starts_from_the_current_orbit_and_opens_the_view() {
        let mut app = ready_app();
        let fx = app.update(press(KeyCode::Char('c')));
        assert_eq!(app.view, View::Bifurcation);
        assert!(fx.iter().any(|e| matches!(e, Effect::Sweep { .. })));
        let (g, job) = cont_job(&fx).expect("a continuation job");
        assert_eq!(g, 1);
        assert_eq!(job.key, "operating.error_amplitude");
        assert_eq!((job.value, job.lo, job.hi), (0.04, 0.0, 0.3));
        assert_eq!((job.period, job.start), (1, [1.12, 0.0]));
        assert!(app.cont.running);
        // c again cancels; a part posted after that is dropped
        let fx = app.update(press(KeyCode::Char('c')));
        assert_eq!(fx, vec![Effect::CancelContinue]);
        assert!(!app.cont.running && app.cont.cancelled);
        app.update(Msg::Cont(ContMsg::Part {
            gen_: 1,
            side: 0,
            view: Box::default(),
        }));
        assert!(app.cont.sides[0].is_none());
    }

    #[test]
    fn parts_stream_in_and_esc_cancels_before_closing() {
        let mut app = ready_app();
        app.update(press(KeyCode::Char('c')));
        let g = app.cont.gen_;
        let part = crate::tui::branches::BranchesView::from_continuation(
            &crate::tui::branches::tests::fixed_continuation(),
        );
        app.dirty = false;
        app.update(Msg::Cont(ContMsg::Part {
            gen_: g,
            side: 0,
            view: Box::new(part.clone()),
        }));
        assert!(app.dirty);
        assert_eq!(app.cont.view().unwrap().branches, 2);
        app.update(Msg::Cont(ContMsg::Progress {
            gen_: g,
            done: 2,
            total: 4,
            elapsed_ms: 900,
        }));
        assert_eq!(app.cont.stages, (2, 4));
        // Esc cancels first, keeping the view and the part
        let fx = app.update(press(KeyCode::Esc));
        assert_eq!(fx, vec![Effect::CancelContinue]);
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
        assert_eq!(level, crate::tui::app::Level::Error);
        assert!(text.contains("no periodic orbit"), "{text}");
        // a failed job: the message, not a panic
        app.sim.result = Some(fixed_response());
        app.update(press(KeyCode::Char('c')));
        let g = app.cont.gen_;
        app.update(Msg::Cont(ContMsg::Done {
            gen_: g,
            result: Err("Newton's method did not converge".into()),
            elapsed_ms: 5,
        }));
        assert!(!app.cont.running);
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
        app.update(Msg::SimDone {
            gen_: app.sim.gen_,
            result: Ok(Box::new(fixed_response())),
            elapsed_ms: 1,
        });
        app.update(press(KeyCode::Char('c')));
        assert!(app.cont.running);
        app.update(press(KeyCode::Down));
        assert!(
            app.cont.running,
            "focusing another parameter does not cancel"
        );
        // c there starts a job for that parameter (the worker drops the old one)
        let g = app.cont.gen_;
        let fx = app.update(press(KeyCode::Char('c')));
        let (n, job) = cont_job(&fx).expect("a new job");
        assert_eq!((n, job.key.as_str()), (g + 1, "operating.error_amplitude"));
        assert!(app.cont.running && is_current(&app));
        app.update(press(KeyCode::Up));
        let fx = app.update(press(KeyCode::Right));
        assert!(fx.contains(&Effect::CancelContinue));
        assert!(!app.cont.running && app.cont.basis.is_none());
    }
}
