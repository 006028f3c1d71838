//! What can go wrong with a lesson ([`LessonError`]): each error names the
//! lesson (file or built-in name), the step (1-based) and, through the
//! preset's own error, the key, the value and what is allowed.

use std::path::PathBuf;

use crate::preset::PresetError;

/// What went wrong with a lesson.
#[derive(Debug, thiserror::Error)]
pub enum LessonError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax, an unknown field or a wrong type outside a step's view.
    #[error("{origin}: {message}")]
    Parse {
        /// Which lesson.
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// A step's preset, overrides or view are not valid.
    #[error("{origin}: step {step}: {source}")]
    Step {
        /// Which lesson.
        origin: String,
        /// 1-based step number.
        step: usize,
        /// The preset's error (names key, value and range), boxed: a
        /// `PresetError` is large and a lesson's errors are rare.
        #[source]
        source: Box<PresetError>,
    },
    /// A step number beyond the lesson.
    #[error("{origin}: no step {step}: the lesson has {count} steps")]
    NoStep {
        /// Which lesson.
        origin: String,
        /// 1-based step asked for.
        step: usize,
        /// Steps in the lesson.
        count: usize,
    },
    /// No file, built-in or saved lesson of that name.
    #[error("no lesson '{name}': not a file, and the lessons are {available}")]
    UnknownLesson {
        /// Name asked for.
        name: String,
        /// Built-in and saved names.
        available: String,
    },
}
