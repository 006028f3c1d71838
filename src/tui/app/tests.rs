//! The shell's update, key by key: sliders, the value editor, the
//! bifurcation view and its direction, save and open, reset, presets, help
//! and quit, with fixed job answers.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use gearscope::bifurcation::Direction;
use gearscope::preset::{Preset, builtin_names};
use ratatui::symbols::Marker;

use super::{App, Effect, Msg, View};
use crate::tui::dialogs::edit::{EditDialog, parse_number};
use crate::tui::dialogs::open::OpenDialog;
use crate::tui::dialogs::save::{SaveDialog, validate_name};
use crate::tui::dialogs::{Dialog, edit_buffer};
use crate::tui::fixtures::fixed_response;
use crate::tui::job::{Command, JobMsg};
use crate::tui::note::Level;
use crate::tui::presets::PresetEntry;
use crate::tui::sweep::{SWEEP_STEPS, next_direction};
use gearscope::catalog::Source;

fn press(code: KeyCode) -> Msg {
    Msg::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

fn shift(code: KeyCode) -> Msg {
    Msg::Key(KeyEvent::new(code, KeyModifiers::SHIFT))
}

fn sim_gen(effects: &[Effect]) -> Option<u64> {
    effects.iter().find_map(|e| match e {
        Effect::Sim(Command::Start { gen_, .. }) => Some(*gen_),
        _ => None,
    })
}

#[test]
fn start_submits_the_first_job() {
    let mut app = App::new(Preset::default());
    assert_eq!(sim_gen(&app.start()), Some(1));
    assert!(app.sim.running);
}

#[test]
fn slider_move_changes_preset_and_emits_a_job() {
    let mut app = App::new(Preset::default());
    app.start();
    let b0 = app.preset.operating.backlash_mm;
    let fx = app.update(press(KeyCode::Right));
    assert!((app.preset.operating.backlash_mm - (b0 + 0.01)).abs() < 1e-12);
    assert_eq!(sim_gen(&fx), Some(2));
    let fx = app.update(shift(KeyCode::Left));
    // a coarse step from off its grid snaps to the grid: 0.51 → 0.5
    assert_eq!(app.preset.operating.backlash_mm, 0.5);
    assert_eq!(sim_gen(&fx), Some(3));
    // h/j/k/l do the same as the arrows.
    app.update(press(KeyCode::Char('j')));
    assert_eq!(app.focus, 1);
    let fe = app.preset.operating.error_amplitude;
    app.update(press(KeyCode::Char('l')));
    assert!((app.preset.operating.error_amplitude - (fe + 0.005)).abs() < 1e-12);
    app.update(press(KeyCode::Char('k')));
    assert_eq!(app.focus, 0);
    // The emitted job carries the new preset.
    let fx = app.update(press(KeyCode::Char('L')));
    match &fx[0] {
        Effect::Sim(Command::Start { job, .. }) => assert_eq!(job.preset, app.preset),
        other => panic!("{other:?}"),
    }
}

#[test]
fn steps_stay_on_a_round_grid() {
    let mut app = App::new(Preset::default());
    app.focus = 1; // error amplitude, fine step 0.005
    for _ in 0..7 {
        app.update(press(KeyCode::Right));
    }
    assert_eq!(app.preset.operating.error_amplitude, 0.075);
}

#[test]
fn ranges_clamp_at_the_schema_limits() {
    let mut app = App::new(Preset::default());
    app.start();
    // backlash: closed range [0, 10]
    for _ in 0..20 {
        app.update(shift(KeyCode::Left));
    }
    assert_eq!(app.preset.operating.backlash_mm, 0.0);
    let before = app.sim.gen_;
    let fx = app.update(press(KeyCode::Left));
    assert!(fx.is_empty(), "no job when nothing changes");
    assert_eq!(app.sim.gen_, before);
    assert!(app.message.as_ref().unwrap().0.contains("minimum"));
    // speed: (0, 100000] is open at 0, so it stops before reaching 0
    app.focus = 2;
    for _ in 0..10 {
        app.update(press(KeyCode::PageDown));
    }
    assert!(app.preset.operating.speed_rpm > 0.0);
    app.preset.validate().unwrap();
}

#[test]
fn typed_value_is_validated_with_a_visible_error() {
    let mut app = App::new(Preset::default());
    app.start();
    app.focus = 3; // damping ratio in [0, 2]
    app.update(press(KeyCode::Enter));
    assert!(matches!(
        app.dialog,
        Some(Dialog::Edit(EditDialog { index: 3, .. }))
    ));
    for _ in 0..10 {
        app.update(press(KeyCode::Backspace));
    }
    for c in "5".chars() {
        app.update(press(KeyCode::Char(c)));
    }
    let fx = app.update(press(KeyCode::Enter));
    assert!(fx.is_empty());
    match &app.dialog {
        Some(Dialog::Edit(EditDialog { error: Some(e), .. })) => {
            assert!(e.contains("[0, 2]"), "{e}")
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(app.message.as_ref().unwrap().1, Level::Error);
    assert_eq!(app.preset.operating.damping_ratio, 0.1, "unchanged");
    // not a number
    app.update(press(KeyCode::Backspace));
    app.update(press(KeyCode::Char('x')));
    app.update(press(KeyCode::Enter));
    assert!(
        matches!(&app.dialog, Some(Dialog::Edit(EditDialog { error: Some(e), .. })) if e.contains("not a number"))
    );
    // a good value closes the dialog and emits a job
    app.update(press(KeyCode::Backspace));
    for c in "0.15".chars() {
        app.update(press(KeyCode::Char(c)));
    }
    let fx = app.update(press(KeyCode::Enter));
    assert!(app.dialog.is_none());
    assert_eq!(app.preset.operating.damping_ratio, 0.15);
    assert!(sim_gen(&fx).is_some());
}

#[test]
fn stale_results_are_ignored() {
    let mut app = App::new(Preset::default());
    app.start(); // gen 1
    app.update(press(KeyCode::Right)); // gen 2
    app.dirty = false;
    let stale = app.update(Msg::Sim(JobMsg::done(1, Ok(Box::new(fixed_response())), 5)));
    assert!(stale.is_empty());
    assert!(app.sim.result.is_none() && app.sim.running && !app.dirty);
    app.update(Msg::Sim(JobMsg::update(1, 0.5)));
    assert!(!app.dirty && app.sim.progress == 0.0);
    app.update(Msg::Sim(JobMsg::done(2, Ok(Box::new(fixed_response())), 7)));
    assert!(app.sim.result.is_some() && !app.sim.running && app.dirty);
    assert_eq!(app.sim.elapsed_ms, Some(7));
    // an error keeps the last result and shows the error
    app.update(press(KeyCode::Right)); // gen 3
    app.update(Msg::Sim(JobMsg::done(3, Err("boom".into()), 1)));
    assert!(app.sim.result.is_some());
    assert_eq!(app.sim.error.as_deref(), Some("boom"));
}

#[test]
fn bifurcation_sweeps_the_focused_parameter() {
    let mut app = App::new(Preset::default());
    app.start();
    app.focus = 1;
    let fx = app.update(press(KeyCode::Char('b')));
    match &fx[..] {
        [Effect::Sweep(Command::Start { gen_, job })] => {
            assert_eq!(job.key, "operating.error_amplitude");
            assert_eq!(
                (job.from, job.to, job.steps, *gen_),
                (0.0, 0.3, SWEEP_STEPS, 1)
            );
        }
        other => panic!("{other:?}"),
    }
    // moving the swept parameter only moves the marker: no new sweep
    let fx = app.update(press(KeyCode::Right));
    assert!(fx.iter().all(|e| !matches!(e, Effect::Sweep(_))));
    // changing focus to another parameter sweeps that one
    let fx = app.update(press(KeyCode::Down));
    assert!(
        matches!(&fx[..], [Effect::Sweep(Command::Start { job, .. })] if job.key == "operating.speed_rpm")
    );
    // progress and the result of an old sweep are ignored
    app.dirty = false;
    app.update(Msg::Sweep(JobMsg::update(1, 0.5)));
    assert!(!app.dirty);
    app.update(Msg::Sweep(JobMsg::update(2, 0.5)));
    assert_eq!(app.sweep.job.progress, 0.5);
    // leaving the view cancels a running sweep
    let fx = app.update(press(KeyCode::Char('b')));
    assert_eq!(fx, vec![Effect::Sweep(Command::Cancel)]);
    assert_eq!(app.view, View::Charts);
}

fn sweep_dir_of(effects: &[Effect]) -> Option<Direction> {
    effects.iter().find_map(|e| match e {
        Effect::Sweep(Command::Start { job, .. }) => Some(job.direction),
        _ => None,
    })
}

#[test]
fn d_cycles_the_sweep_direction_and_resweeps() {
    let mut app = App::new(Preset::default());
    app.start();
    // In the charts view `d` only chooses (no sweep runs there).
    let fx = app.update(press(KeyCode::Char('d')));
    assert!(fx.is_empty());
    assert_eq!(app.sweep.direction, Direction::Down);
    assert!(app.message.as_ref().unwrap().0.contains("down"));
    // Opening the view sweeps in the chosen direction.
    let fx = app.update(press(KeyCode::Char('b')));
    assert_eq!(sweep_dir_of(&fx), Some(Direction::Down));
    app.update(Msg::Sweep(JobMsg::done(
        app.sweep.job.gen_,
        Ok(Box::new(crate::tui::fixtures::fixed_sweep())),
        3,
    )));
    // down → both → up, each a new sweep (and a new generation).
    let g = app.sweep.job.gen_;
    let fx = app.update(press(KeyCode::Char('d')));
    assert_eq!(sweep_dir_of(&fx), Some(Direction::Both));
    assert_eq!(app.sweep.job.gen_, g + 1);
    assert!(app.sweep.job.running);
    assert!(app.message.as_ref().unwrap().0.contains("both"));
    let fx = app.update(press(KeyCode::Char('d')));
    assert_eq!(sweep_dir_of(&fx), Some(Direction::Up));
    assert_eq!(app.sweep.direction, Direction::Up);
    // The direction sticks across parameters and closing/reopening.
    app.update(press(KeyCode::Char('d')));
    let fx = app.update(press(KeyCode::Down));
    assert_eq!(sweep_dir_of(&fx), Some(Direction::Down));
    assert_eq!(
        app.update(press(KeyCode::Char('b'))),
        vec![Effect::Sweep(Command::Cancel)]
    );
    let fx = app.update(press(KeyCode::Char('b')));
    assert_eq!(sweep_dir_of(&fx), Some(Direction::Down));
    // Moving the swept parameter keeps the sweep (only the marker moves).
    let fx = app.update(press(KeyCode::Right));
    assert_eq!(sweep_dir_of(&fx), None);
    assert_eq!(next_direction(Direction::Both), Direction::Up);
}

#[test]
fn garbage_in_the_value_editor_is_refused_and_lenient_numbers_accepted() {
    let mut app = App::new(Preset::default());
    app.start();
    app.focus = 3; // damping ratio in [0, 2]
    let type_value = |app: &mut App, text: &str| {
        app.update(press(KeyCode::Enter));
        for _ in 0..70 {
            app.update(press(KeyCode::Backspace));
        }
        for c in text.chars() {
            app.update(press(KeyCode::Char(c)));
        }
        let fx = app.update(press(KeyCode::Enter));
        let refusal = match &app.dialog {
            Some(Dialog::Edit(EditDialog { error: Some(e), .. })) => Some(e.clone()),
            Some(other) => panic!("{other:?}"),
            None => None,
        };
        app.dialog = None;
        (fx, refusal)
    };
    for (text, why) in [
        ("abc", "not a number"),
        ("", "type a value"),
        ("   ", "type a value"),
        ("nan", "not a number"),
        ("inf", "not a number"),
        ("-infinity", "not a number"),
        ("1e400", "not a finite number"),
        ("0x10", "not a number"),
        ("1.2.3", "not a number"),
        ("1e", "not a number"),
        ("--1", "not a number"),
        ("0.1; rm -rf /", "not a number"),
        ("ζ=0.1", "not a number"),
        ("5", "[0, 2]"),
        ("05", "[0, 2]"),
        ("-0.5", "[0, 2]"),
        (&"9".repeat(64), "[0, 2]"),
    ] {
        let (fx, refusal) = type_value(&mut app, text);
        let e = refusal.unwrap_or_else(|| panic!("{text:?} was accepted"));
        assert!(e.contains(why), "{text:?}: {e}");
        assert!(fx.is_empty(), "{text:?}");
        assert_eq!(app.preset.operating.damping_ratio, 0.1, "{text:?}");
        app.preset.validate().unwrap();
    }
    // Numbers that are not TOML literals are still numbers.
    for (text, want) in [
        (".15", 0.15),
        ("0,12", 0.12),
        ("00.1", 0.1),
        ("1.", 1.0),
        ("+0.11", 0.11),
        (" 0.13 ", 0.13),
        ("−0", 0.0),
        ("1_0e-2", 0.1),
    ] {
        let (fx, refusal) = type_value(&mut app, text);
        assert_eq!(refusal, None, "{text:?}");
        assert_eq!(app.preset.operating.damping_ratio, want, "{text:?}");
        assert!(sim_gen(&fx).is_some(), "{text:?}");
    }
    assert_eq!(parse_number("2,5"), Some(2.5));
    assert_eq!(parse_number("1,000.5"), None);
}

#[test]
fn save_asks_for_a_valid_name() {
    let mut app = App::new(Preset::default());
    app.update(press(KeyCode::Char('s')));
    assert!(
        matches!(&app.dialog, Some(Dialog::Save(SaveDialog { buffer, .. })) if buffer == "default-mine")
    );
    for _ in 0..20 {
        app.update(press(KeyCode::Backspace));
    }
    for c in "../evil".chars() {
        app.update(press(KeyCode::Char(c)));
    }
    assert!(app.update(press(KeyCode::Enter)).is_empty());
    assert!(matches!(
        &app.dialog,
        Some(Dialog::Save(SaveDialog { error: Some(_), .. }))
    ));
    for _ in 0..20 {
        app.update(press(KeyCode::Backspace));
    }
    for c in "lab-1".chars() {
        app.update(press(KeyCode::Char(c)));
    }
    // Tab: the description, prefilled with the preset's; Ctrl-U clears it.
    app.update(press(KeyCode::Tab));
    app.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('u'),
        KeyModifiers::CONTROL,
    )));
    for c in "period-2 at fe 0.0575".chars() {
        app.update(press(KeyCode::Char(c)));
    }
    let fx = app.update(press(KeyCode::Enter));
    assert!(
        matches!(&fx[..], [Effect::Save { name, preset, .. }]
            if name == "lab-1" && preset.name == "lab-1"
                && preset.description == "period-2 at fe 0.0575"),
        "{fx:?}"
    );
    app.update(Msg::Saved(Ok("/x/presets/lab-1.toml".into())));
    assert_eq!(app.origin, "lab-1");
    assert!(app.message.as_ref().unwrap().0.contains("saved"));
    assert!(validate_name("a/b").unwrap_err().contains("not allowed"));
    assert_eq!(validate_name("ok.toml").unwrap(), "ok");
    assert!(validate_name(" ").is_err() && validate_name(".hidden").is_err());
}

#[test]
fn open_lists_then_loads_and_a_broken_file_keeps_running() {
    let mut app = App::new(Preset::default());
    assert_eq!(
        app.update(press(KeyCode::Char('o'))),
        vec![Effect::ListPresets]
    );
    let file = Source::File("/x/presets/broken.toml".into());
    app.update(Msg::PresetList(vec![
        PresetEntry {
            source: Source::Builtin("default".into()),
            description: "nominal".into(),
        },
        PresetEntry {
            source: file.clone(),
            description: "cannot be read".into(),
        },
    ]));
    app.update(press(KeyCode::End));
    assert_eq!(app.update(press(KeyCode::Enter)), vec![Effect::Load(file)]);
    app.update(Msg::Loaded(Box::new(Err(
        "/x/presets/broken.toml:3: bad".into()
    ))));
    assert_eq!(app.message.as_ref().unwrap().1, Level::Error);
    assert!(
        matches!(&app.dialog, Some(Dialog::Open(OpenDialog { error: Some(e), .. })) if e.ends_with(": bad")),
        "list stays open after an error, with the whole error: {:?}",
        app.dialog
    );
    assert!(!app.quit);
    // pick the built-in: loaded directly
    app.update(press(KeyCode::Home));
    let fx = app.update(press(KeyCode::Enter));
    assert!(sim_gen(&fx).is_some() && app.dialog.is_none());
}

#[test]
fn reset_next_preset_marker_help_and_quit() {
    let mut app = App::new(Preset::default());
    app.update(press(KeyCode::Right));
    assert_ne!(app.preset, app.reset_to);
    let fx = app.update(press(KeyCode::Char('r')));
    assert_eq!(app.preset, Preset::default());
    assert!(sim_gen(&fx).is_some());
    app.update(press(KeyCode::Char('n')));
    assert_eq!(app.origin, builtin_names()[1]);
    app.update(press(KeyCode::Char('p')));
    assert_eq!(app.origin, "default");
    assert!(app.info, "n and p open the info panel");
    app.update(press(KeyCode::Char('m')));
    assert_eq!(app.marker(), Marker::Dot);
    app.update(press(KeyCode::Char('?')));
    assert!(app.help);
    app.update(press(KeyCode::Esc));
    assert!(!app.help && !app.quit, "Esc closes the help first");
    app.update(press(KeyCode::Esc));
    assert!(!app.info && !app.quit, "then the info panel");
    app.update(press(KeyCode::Esc));
    assert!(app.quit);
    let mut app = App::new(Preset::default());
    app.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('c'),
        KeyModifiers::CONTROL,
    )));
    assert!(app.quit);
}

#[test]
fn esc_closes_the_bifurcation_view_instead_of_quitting() {
    let mut app = App::new(Preset::default());
    app.update(press(KeyCode::Char('b')));
    assert_eq!(app.view, View::Bifurcation);
    let effects = app.update(press(KeyCode::Esc));
    assert_eq!(app.view, View::Charts);
    assert!(!app.quit);
    assert!(
        effects
            .iter()
            .any(|e| matches!(e, Effect::Sweep(Command::Cancel)))
    );
    app.update(press(KeyCode::Esc));
    assert!(app.quit);
}

#[test]
fn ctrl_chords_edit_the_value_instead_of_typing_letters() {
    let mut buffer = String::from("0.055 abc");
    edit_buffer(
        &mut buffer,
        &KeyEvent::new(KeyCode::Char('w'), KeyModifiers::CONTROL),
        64,
    );
    assert_eq!(buffer, "0.055 ");
    edit_buffer(
        &mut buffer,
        &KeyEvent::new(KeyCode::Char('x'), KeyModifiers::ALT),
        64,
    );
    assert_eq!(buffer, "0.055 ");
    edit_buffer(
        &mut buffer,
        &KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL),
        64,
    );
    assert_eq!(buffer, "");
    edit_buffer(
        &mut buffer,
        &KeyEvent::new(KeyCode::Char('7'), KeyModifiers::NONE),
        64,
    );
    assert_eq!(buffer, "7");
}

/// Answer a `LoadStep` effect as the runtime does (built-in presets only).
fn answer_step(fx: &[Effect]) -> Msg {
    let Some(Effect::LoadStep { lesson, number }) =
        fx.iter().find(|e| matches!(e, Effect::LoadStep { .. }))
    else {
        panic!("no step asked for: {fx:?}");
    };
    Msg::StepLoaded(Box::new(
        lesson.load_step(*number, None).map_err(|e| e.to_string()),
    ))
}

#[test]
fn a_lesson_walks_its_steps_with_their_views_and_texts() {
    let lesson = gearscope::lesson::Lesson::builtin("linear-to-chaos").unwrap();
    let n = lesson.steps.len();
    let mut app = App::with_lesson(lesson.clone());
    let mut fx = app.start();
    for (i, step) in lesson.steps.iter().enumerate() {
        fx = app.update(answer_step(&fx));
        let l = app.lesson.as_ref().unwrap();
        assert_eq!((l.number, l.count()), (i + 1, n));
        assert!(app.info, "the info panel opens on each step");
        let want = step.explore.view.or(app.preset.explore.view);
        let focus = step
            .explore
            .focus
            .clone()
            .or(app.preset.explore.focus.clone());
        if let Some(key) = focus {
            assert_eq!(app.focused().key, key, "step {}", i + 1);
        }
        use gearscope::preset::View as V;
        match want {
            Some(V::Bifurcation | V::Continuation) => {
                assert_eq!(app.view, View::Bifurcation, "step {}", i + 1);
                if let Some([from, to]) = step.explore.range {
                    let w = app.sweep.window_for(app.focused());
                    assert_eq!((w.from, w.to), (from, to), "step {}", i + 1);
                }
            }
            Some(V::Phase) => assert!(app.view == View::Charts && app.phase_plane),
            Some(V::Trace) => assert!(app.view == View::Charts && !app.phase_plane),
            Some(V::Map) => assert!(app.map.open.is_some()),
            None => {}
        }
        let screen = crate::tui::app::screen::tests::text(&crate::tui::app::screen::tests::render(
            &app, 120, 40,
        ));
        assert!(screen.contains(&format!("({}/{n})", i + 1)), "{screen}");
        let first: Vec<&str> = step.text.split_whitespace().take(4).collect();
        assert!(
            screen.contains(&first.join(" ")),
            "step {}: {screen}",
            i + 1
        );
        if i + 1 < n {
            fx = app.update(press(KeyCode::Char('n')));
        }
    }
    // Past the end: nothing to load, a message; p goes back.
    assert!(app.update(press(KeyCode::Char('n'))).is_empty());
    assert!(app.message.as_ref().unwrap().0.contains("last step"));
    let fx = app.update(press(KeyCode::Char('p')));
    app.update(answer_step(&fx));
    assert_eq!(app.lesson.as_ref().unwrap().number, n - 1);
}

/// The basins' window after a change of the point is the new response's
/// extent, as when `B` is opened on that point afresh (review F8).
#[test]
fn the_basins_window_follows_the_new_response_after_a_change_of_the_point() {
    let basins_start = |fx: Vec<Effect>| {
        fx.into_iter().find_map(|e| match e {
            Effect::Basins(Command::Start { job, .. }) => Some(job.spec),
            _ => None,
        })
    };
    let mut app = crate::tui::fixtures::fixed_app();
    let opened = basins_start(app.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('B'),
        KeyModifiers::SHIFT,
    ))))
    .expect("B starts a grid");
    let fx = app.update(press(KeyCode::Char('l')));
    let gen_ = fx
        .iter()
        .find_map(|e| match e {
            Effect::Sim(Command::Start { gen_, .. }) => Some(*gen_),
            _ => None,
        })
        .expect("a new point is simulated");
    let mut r = fixed_response();
    r.phase.iter_mut().for_each(|p| *p = (2.0 * p.0, 3.0 * p.1));
    let after = basins_start(app.update(Msg::Sim(JobMsg::done(gen_, Ok(Box::new(r)), 1))))
        .expect("the new response restarts the grid on its extent");
    assert_ne!((after.x0, after.v0), (opened.x0, opened.v0));
    app.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('B'),
        KeyModifiers::SHIFT,
    )));
    let again = basins_start(app.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('B'),
        KeyModifiers::SHIFT,
    ))))
    .expect("reopened");
    assert_eq!((again.x0, again.v0), (after.x0, after.v0));
}

/// Lesson step `number` of linear-to-chaos loaded and its simulation really
/// computed: the app and the effects that followed.
fn lesson_step_simulated(number: usize) -> (App, Vec<Effect>) {
    let lesson = gearscope::lesson::Lesson::builtin("linear-to-chaos").unwrap();
    let mut app = App::with_lesson(lesson.clone());
    app.start();
    let step = lesson.load_step(number, None).map_err(|e| e.to_string());
    let fx = app.update(Msg::StepLoaded(Box::new(step)));
    let Some((gen_, job)) = fx.iter().find_map(|e| match e {
        Effect::Sim(Command::Start { gen_, job }) => Some((*gen_, job)),
        _ => None,
    }) else {
        panic!("step {number} starts no simulation: {fx:?}");
    };
    let cancel = std::sync::atomic::AtomicBool::new(false);
    let cache = gearscope::physical::StiffnessCache::new();
    let r = crate::tui::simulation::worker::compute_response(&job.preset, &cache, &cancel, &|_| {})
        .unwrap()
        .unwrap();
    let fx = app.update(Msg::Sim(JobMsg::done(gen_, Ok(Box::new(r)), 1)));
    (app, fx)
}

#[test]
fn the_jump_step_continuation_shows_both_folds() {
    use crate::tui::continuation::ContUpdate;
    use gearscope::orbit::SpecialKind;
    // Step 4's text: "the branch folds back at 828.5 rpm and forward at
    // 708.0 rpm (LP), unstable (dotted) in between".
    let (_, fx) = lesson_step_simulated(4);
    let job = fx
        .iter()
        .find_map(|e| match e {
            Effect::Cont(Command::Start { job, .. }) => Some(job),
            _ => None,
        })
        .expect("the continuation step starts a continuation");
    assert_eq!((job.lo, job.hi), (600.0, 1000.0));
    let (updates, result) = crate::tui::continuation::worker::tests::run_collecting(job);
    assert_eq!(result, Ok(Some(())));
    let mut last = [None, None];
    for u in &updates {
        if let ContUpdate::Part { side, view } = u {
            last[*side] = Some(view);
        }
    }
    let folds: Vec<f64> = last
        .iter()
        .flatten()
        .flat_map(|v| v.special.iter())
        .filter(|s| s.kind == SpecialKind::Fold)
        .map(|s| s.value)
        .collect();
    for want in [828.458, 708.027] {
        assert!(
            folds.iter().any(|v| (v - want).abs() < 0.05),
            "no LP at {want} rpm among {folds:?}"
        );
    }
    // between the folds the middle branch is unstable (dotted)
    let unstable = last
        .iter()
        .flatten()
        .flat_map(|v| v.runs.iter())
        .filter(|r| !r.stable)
        .flat_map(|r| r.points.iter().map(|p| p.0));
    let (lo, hi) = unstable.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    assert!(lo < 708.5 && hi > 828.0, "unstable from {lo} to {hi} rpm");
}
