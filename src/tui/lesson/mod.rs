//! Lessons on screen: the lesson being walked (`gearscope tui --lesson
//! FILE|NAME`, `n`/`p` step through it) and the info panel ([`panel`]) that
//! says what the screen shows and what to look for. A step is read by the
//! runtime (its preset may be a file or a saved preset) and arrives as a
//! [`StepLoaded`]: the preset with the step's overrides and view, its title
//! and text.

pub mod panel;

use std::sync::Arc;

use gearscope::catalog::Source;
use gearscope::lesson::{Lesson, LoadedStep};
use gearscope::preset::Preset;

use super::presets::PresetSource;

/// The lesson being walked and the step shown.
#[derive(Debug, Clone)]
pub struct LessonState {
    /// The lesson.
    pub lesson: Arc<Lesson>,
    /// The step shown (from 1); 0 before the first one arrives.
    pub number: usize,
    /// Its title.
    pub title: String,
    /// Its text (the info panel's "what to look for").
    pub text: String,
}

impl PartialEq for LessonState {
    fn eq(&self, o: &Self) -> bool {
        Arc::ptr_eq(&self.lesson, &o.lesson)
            && (self.number, &self.title, &self.text) == (o.number, &o.title, &o.text)
    }
}

impl LessonState {
    /// A lesson not started yet.
    pub fn new(lesson: Lesson) -> Self {
        LessonState {
            lesson: Arc::new(lesson),
            number: 0,
            title: String::new(),
            text: String::new(),
        }
    }

    /// Number of steps.
    pub fn count(&self) -> usize {
        self.lesson.steps.len()
    }

    /// The step after (or before) the one shown; `None` past either end.
    pub fn neighbour(&self, forward: bool) -> Option<usize> {
        let n = if forward {
            self.number + 1
        } else {
            self.number.checked_sub(1)?
        };
        (1..=self.count()).contains(&n).then_some(n)
    }
}

impl From<LoadedStep> for StepLoaded {
    fn from(s: LoadedStep) -> Self {
        StepLoaded {
            number: s.number,
            count: s.count,
            title: s.title,
            text: s.text,
            preset: s.preset,
            source: match s.source {
                Source::Builtin(n) => PresetSource::Builtin(n),
                Source::File(p) => PresetSource::File(p),
            },
        }
    }
}

/// A lesson step as the runtime read it.
#[derive(Debug, Clone, PartialEq)]
pub struct StepLoaded {
    /// Its number (from 1).
    pub number: usize,
    /// The lesson's number of steps.
    pub count: usize,
    /// Its title.
    pub title: String,
    /// Its text.
    pub text: String,
    /// The preset with the step's overrides; its `explore` is the step's view.
    pub preset: Preset,
    /// Where the preset came from.
    pub source: PresetSource,
}
