//! Tests of the lesson format: the built-in lesson loads end to end, and
//! bad lessons are refused with the step, the key, the value and the range.

use super::*;
use crate::preset::View;

const HEADER: &str = "[lesson]\nname = \"t\"\ntitle = \"T\"\n";

fn parse(steps: &str) -> Result<Lesson, LessonError> {
    Lesson::from_toml_str(&format!("{HEADER}{steps}"), "t.toml", None)
}

#[test]
fn the_builtin_lesson_has_8_to_12_steps_and_every_step_loads() {
    for name in builtin_lesson_names() {
        let lesson = Lesson::builtin(name).unwrap_or_else(|e| panic!("{e}"));
        assert!((8..=12).contains(&lesson.steps.len()), "{name}");
        let steps = lesson.load_all(None).unwrap_or_else(|e| panic!("{e}"));
        for s in &steps {
            assert!(
                !s.title.is_empty() && !s.text.is_empty(),
                "{name} step {}",
                s.number
            );
            assert!(s.preset.explore.focus.is_some(), "{name} step {}", s.number);
            s.preset.validate().unwrap();
        }
    }
}

#[test]
fn a_step_overrides_and_views_merge_over_the_preset() {
    let l = parse(
        "[[step]]\ntitle = \"a\"\npreset = \"jump-hysteresis\"\n\
         set = { operating = { speed_rpm = 900.0 }, \"operating.damping_ratio\" = 0.06 }\nview = \"trace\"\n\
         [[step]]\ntitle = \"b\"\npreset = \"jump-hysteresis\"\nfocus = \"operating.error_amplitude\"\n",
    )
    .unwrap();
    let a = l.load_step(1, None).unwrap();
    assert_eq!(a.preset.operating.speed_rpm, 900.0);
    assert_eq!(a.preset.operating.damping_ratio, 0.06);
    // The preset's focus and range stay; the view is the step's.
    assert_eq!(a.preset.explore.view, Some(View::Trace));
    assert_eq!(a.preset.explore.range, Some([600.0, 1000.0]));
    // Another focus drops the preset's range for its own key.
    let b = l.load_step(2, None).unwrap();
    assert_eq!(
        b.preset.explore.focus.as_deref(),
        Some("operating.error_amplitude")
    );
    assert_eq!(b.preset.explore.range, None);
    let msg = l.load_step(3, None).unwrap_err().to_string();
    assert_eq!(msg, "t.toml: no step 3: the lesson has 2 steps");
}

#[test]
fn bad_steps_name_the_step_key_value_and_range() {
    let cases = [
        (
            "[[step]]\ntitle = \"a\"\npreset = \"default\"\nfocus = \"operating.torque_nm\"\nrange = [0.0, 0.2]\n",
            "t.toml: step 1: range = [0, 0.2] is not allowed: expected [from, to] with from < to, both in operating.torque_nm's range (0, 10000] N·m",
        ),
        (
            "[[step]]\ntitle = \"a\"\npreset = \"default\"\nfocus = \"pair.kind\"\n",
            "t.toml: step 1: focus = \"pair.kind\" is not allowed: expected a key with a slider",
        ),
        (
            "[[step]]\ntitle = \"a\"\npreset = \"default\"\nview = \"movie\"\n",
            "t.toml: step 1: unknown variant `movie`",
        ),
        (
            "[[step]]\ntitle = \"a\"\npreset = \"default\"\nstep = 3\n",
            "t.toml: step 1: unknown field `step`",
        ),
        (
            "[[step]]\ntitle = \"a\"\npreset = \"default\"\nview = \"map\"\nfocus = \"operating.speed_rpm\"\nsteps = 20000\n",
            "t.toml: step 1: steps = 20000 is not allowed: expected an integer in [2, 10000]",
        ),
        ("", "t.toml: 0 steps: a lesson has 1 to 100 [[step]] tables"),
    ];
    for (steps, want) in cases {
        let msg = parse(steps).unwrap_err().to_string();
        assert!(msg.starts_with(want), "{msg}\n  wanted {want}");
    }
    // Overrides and presets are checked when the step loads.
    let l = parse(
        "[[step]]\ntitle = \"a\"\npreset = \"default\"\nset = { \"operating.speed_rpm\" = -1.0 }\n",
    )
    .unwrap();
    let msg = l.load_step(1, None).unwrap_err().to_string();
    assert!(
        msg.starts_with("t.toml: step 1: operating.speed_rpm = -1 is not allowed"),
        "{msg}"
    );
    let l = parse("[[step]]\ntitle = \"a\"\npreset = \"nope\"\n").unwrap();
    let msg = l.load_step(1, None).unwrap_err().to_string();
    assert!(msg.starts_with("t.toml: step 1: no preset 'nope'"), "{msg}");
}

#[test]
fn presets_resolve_beside_the_lesson_then_builtin_then_saved() {
    let dir = tempfile::tempdir().unwrap();
    let saved = tempfile::tempdir().unwrap();
    let mine = crate::preset::Preset {
        name: "mine".into(),
        ..crate::preset::Preset::default()
    };
    std::fs::write(dir.path().join("here.toml"), mine.to_toml_string()).unwrap();
    std::fs::write(saved.path().join("mine.toml"), mine.to_toml_string()).unwrap();
    let text = format!(
        "{HEADER}[[step]]\ntitle = \"a\"\npreset = \"here.toml\"\n[[step]]\ntitle = \"b\"\npreset = \"mine\"\n"
    );
    let path = dir.path().join("l.toml");
    std::fs::write(&path, text).unwrap();
    let l = Lesson::load(path.to_str().unwrap(), None).unwrap();
    assert_eq!(
        l.load_step(1, None).unwrap().source,
        crate::catalog::Source::File(dir.path().join("here.toml"))
    );
    assert!(l.load_step(2, None).is_err());
    let b = l.load_step(2, Some(saved.path())).unwrap();
    assert_eq!(b.preset.name, "mine");
    // A saved lesson is found by name in its folder.
    std::fs::copy(&path, saved.path().join("saved-lesson.toml")).unwrap();
    assert!(Lesson::load("saved-lesson", Some(saved.path())).is_ok());
    let msg = Lesson::load("absent", Some(saved.path()))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("linear-to-chaos") && msg.contains("saved-lesson"),
        "{msg}"
    );
}
