//! Lessons on screen: the lesson being walked (`gearscope tui --lesson
//! FILE|NAME`, `n`/`p` step through it) and the info panel ([`panel`]) that
//! says what the screen shows and what to look for. A step is read by the
//! runtime (its preset may be a file or a saved preset) and arrives as a
//! [`gearscope::lesson::LoadedStep`]: the preset with the step's overrides and view, its title
//! and text.

pub mod panel;

use std::sync::Arc;

use gearscope::lesson::Lesson;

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
