//! Lessons: a TOML file of ordered steps that walk a class through the
//! model — each step a preset (built-in, saved, or a file beside the lesson)
//! with `set` overrides, the explorer's focus, view and ranges (the fields
//! of a preset's `[explore]` table), a title and the text to read aloud.
//!
//! Format (docs/lessons.md):
//!
//! ```toml
//! [lesson]
//! name = "linear-to-chaos"
//! title = "From linear vibration to chaos"
//! description = "one line"
//!
//! [[step]]
//! title = "1 · Linear vibration"
//! preset = "linear-no-impact"                # built-in, saved, or a path relative to the lesson
//! set = { "operating.speed_rpm" = 900.0 }    # optional overrides (dotted keys)
//! focus = "operating.error_amplitude"        # then any [explore] field: view, range, steps, …
//! view = "phase"
//! text = """What to look for."""
//! ```
//!
//! | file | concept |
//! |---|---|
//! | `schema` | [`Lesson`], [`Step`], parsing and validation ([`Lesson::from_toml_str`]) |
//! | `resolve` | a step's preset with its overrides and view ([`Lesson::load_step`], [`LoadedStep`]) |
//! | `error` | [`LessonError`] |
//! | `builtin` | the built-in lessons ([`BUILTIN_LESSONS`]) |

mod builtin;
mod error;
mod resolve;
mod schema;

pub use builtin::{BUILTIN_LESSONS, builtin_lesson_names};
pub use error::LessonError;
pub use resolve::LoadedStep;
pub use schema::{Lesson, MAX_STEPS, Step};

#[cfg(test)]
mod tests;
