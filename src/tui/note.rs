//! Status messages: what a feature or the shell tells the user on the status
//! line, with its severity. Messages quote file names and values, so their
//! text is cleaned: no control character reaches the terminal raw.

/// Severity of the status message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// Neutral information.
    Info,
    /// Something was refused or failed.
    Error,
}

/// A status message and its severity.
pub type Note = (String, Level);

/// Information.
pub fn info(text: impl Into<String>) -> Note {
    (gearscope::numfmt::clean(&text.into()), Level::Info)
}

/// A refusal or a failure.
pub fn error(text: impl Into<String>) -> Note {
    (gearscope::numfmt::clean(&text.into()), Level::Error)
}
