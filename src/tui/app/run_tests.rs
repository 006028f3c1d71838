//! Whole runs of the event loop on a `TestBackend`: the messages a user and
//! the workers would send are injected step by step, the effects are
//! answered with fixed results, and the screens are snapshots (help, the
//! three dialogs, the bifurcation view).

use std::collections::VecDeque;
use std::sync::mpsc::{self, Receiver, Sender};

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use gearscope::preset::Preset;
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use super::{App, Effect, Msg};
use crate::tui::fixtures::{fixed_response, fixed_sweep, snapshot};
use crate::tui::job::{Command, JobMsg};
use crate::tui::presets::PresetEntry;
use crate::tui::runtime::event_loop::{Inbox, LoopOptions, event_loop};
use gearscope::catalog::Source;

/// Answers to effects first, then the next step of the script once the loop
/// has drawn everything before it; the end of the script ends the run.
struct Scripted {
    answers: Receiver<Msg>,
    steps: VecDeque<Vec<Msg>>,
    queued: VecDeque<Msg>,
}

impl Inbox for Scripted {
    fn next(&mut self) -> Option<Msg> {
        if let Some(m) = self.try_next() {
            return Some(m);
        }
        self.queued.extend(self.steps.pop_front()?);
        self.queued.pop_front()
    }
    fn try_next(&mut self) -> Option<Msg> {
        self.answers
            .try_recv()
            .ok()
            .or_else(|| self.queued.pop_front())
    }
}

/// What a worker or the file system would answer.
fn answer(tx: &Sender<Msg>, effect: Effect) {
    let msg = match effect {
        Effect::Sim(Command::Start { gen_, .. }) => {
            Msg::Sim(JobMsg::done(gen_, Ok(Box::new(fixed_response())), 42))
        }
        Effect::Sweep(Command::Start { gen_, .. }) => {
            Msg::Sweep(JobMsg::done(gen_, Ok(Box::new(fixed_sweep())), 1234))
        }
        Effect::ListPresets => Msg::PresetList(
            [
                Source::Builtin("default".into()),
                Source::Builtin("linear-textbook".into()),
                Source::File(long_name_file().into()),
            ]
            .into_iter()
            .map(|source| PresetEntry {
                description: format!("the preset {}", source.label()),
                source,
            })
            .collect(),
        ),
        Effect::Load(source) => Msg::Loaded(Box::new(Err(format!(
            "{}:3: expected a table",
            source.label()
        )))),
        Effect::Save { name, .. } => Msg::Saved(Ok(format!("/cfg/presets/{name}.toml").into())),
        Effect::Sim(Command::Cancel)
        | Effect::Sweep(Command::Cancel)
        | Effect::Map(_)
        | Effect::Curves(_)
        | Effect::Cont(_)
        | Effect::Dense(_)
        | Effect::Export(_)
        | Effect::Basins(_) => return,
        Effect::LoadStep { lesson, number } => Msg::StepLoaded(Box::new(
            lesson.load_step(number, None).map_err(|e| e.to_string()),
        )),
    };
    let _ = tx.send(msg);
}

/// A saved preset with a 64-character name of double-width characters
/// (128 cells: wider than any dialog).
fn long_name_file() -> String {
    format!("/cfg/presets/{}.toml", "歯".repeat(64))
}

fn key(code: KeyCode) -> Msg {
    Msg::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

fn chars(s: &str) -> Vec<Msg> {
    s.chars().map(|c| key(KeyCode::Char(c))).collect()
}

/// Run the explorer through `steps` on a `w`×`h` test terminal.
fn run(steps: Vec<Vec<Msg>>, w: u16, h: u16) -> (App, Terminal<TestBackend>, Vec<Effect>) {
    let (tx, answers) = mpsc::channel();
    let mut inbox = Scripted {
        answers,
        steps: steps.into(),
        queued: VecDeque::new(),
    };
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    let mut seen = Vec::new();
    let app = event_loop(
        &mut terminal,
        App::new(Preset::default()),
        &mut inbox,
        LoopOptions::default(),
        |e| {
            seen.push(e.clone());
            answer(&tx, e);
        },
    )
    .unwrap();
    (app, terminal, seen)
}

#[test]
fn help_overlay() {
    let (app, t, _) = run(vec![chars("?")], 80, 24);
    assert!(app.help && !app.quit);
    snapshot!("run_tests", "help_overlay", t.backend());
}

#[test]
fn value_dialog_with_a_refusal() {
    let mut typed = vec![key(KeyCode::Down), key(KeyCode::Down), key(KeyCode::Down)];
    typed.push(key(KeyCode::Enter));
    typed.extend(std::iter::repeat_n(key(KeyCode::Backspace), 8));
    typed.extend(chars("5"));
    let (app, t, _) = run(vec![typed, vec![key(KeyCode::Enter)]], 80, 24);
    assert_eq!(app.preset.operating.damping_ratio, 0.1, "refused");
    snapshot!("run_tests", "value_dialog_with_a_refusal", t.backend());
}

#[test]
fn save_dialog_then_saved() {
    let (app, t, effects) = run(
        vec![chars("s"), vec![key(KeyCode::Enter)], chars("s")],
        80,
        24,
    );
    assert!(
        effects
            .iter()
            .any(|e| matches!(e, Effect::Save { name, .. } if name == "default-mine"))
    );
    assert_eq!(app.origin, "default-mine");
    snapshot!("run_tests", "save_dialog_then_saved", t.backend());
}

#[test]
fn open_dialog_takes_the_keys_of_one_burst() {
    // `o ↓ ↓ Enter` in one burst: the third entry (a file) is loaded; its
    // error shows in the dialog, which stays open.
    let mut burst = chars("o");
    burst.extend([key(KeyCode::Down), key(KeyCode::Down), key(KeyCode::Enter)]);
    let (app, t, effects) = run(vec![burst], 80, 24);
    let file = long_name_file();
    assert!(
        effects
            .iter()
            .any(|e| *e == Effect::Load(Source::File(file.clone().into()))),
        "{effects:?}"
    );
    assert_eq!(app.focus, 0, "the keys did not reach the main screen");
    // The 64-character name is cut to the dialog, not drawn over its frame.
    let screen = format!("{}", t.backend());
    let row = screen.lines().find(|l| l.contains("saved")).unwrap();
    assert!(
        row.contains('歯') && row.contains('…') && row.contains("saved │"),
        "{row}"
    );
    snapshot!(
        "run_tests",
        "open_dialog_takes_the_keys_of_one_burst",
        t.backend()
    );
}

#[test]
fn bifurcation_view_after_a_sweep() {
    let (app, t, effects) = run(vec![chars("j"), chars("b")], 100, 30);
    assert!(
        effects
            .iter()
            .any(|e| matches!(e, Effect::Sweep(Command::Start { job, .. }) if job.key == "operating.error_amplitude"))
    );
    assert!(app.sweep.job.result.is_some());
    snapshot!("run_tests", "bifurcation_view_after_a_sweep", t.backend());
}

#[test]
fn a_signal_ends_the_run_with_its_number() {
    let (app, _, _) = run(vec![chars("l"), vec![Msg::Signal(15)]], 80, 24);
    assert!(app.quit);
    assert_eq!(app.signal, Some(15));
    assert_eq!(crate::tui::runtime::signals::exit_code(15), 143);
}
