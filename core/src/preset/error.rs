//! What can go wrong with a preset or a key ([`PresetError`]): each error
//! names the file and the line (when the key is in the file), the key, the
//! value and what is allowed.

use std::path::PathBuf;

/// What went wrong with a preset or a key.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax, an unknown key or a wrong type.
    #[error("{}{message}", prefix(origin, *line))]
    Parse {
        /// Where.
        origin: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// A value outside its range, or of the wrong kind.
    #[error("{}{key} = {value} is not allowed: expected {allowed}", prefix(origin, *line))]
    Value {
        /// Where.
        origin: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// Dotted key.
        key: String,
        /// The offending value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A key that the schema does not have.
    #[error("unknown key '{key}'; allowed keys: {allowed}")]
    UnknownKey {
        /// Dotted key.
        key: String,
        /// Comma-separated list of allowed keys.
        allowed: String,
    },
    /// `--set` without `=`.
    #[error("'{0}' is not KEY=VALUE")]
    NotAssignment(String),
    /// No built-in preset and no file of that name.
    #[error("no preset '{name}': not a file, and the built-in presets are {available}")]
    UnknownPreset {
        /// Name asked for.
        name: String,
        /// Built-in names.
        available: String,
    },
}

/// `origin:line: ` (or `origin: `, or nothing for an assignment).
fn prefix(origin: &str, line: Option<usize>) -> String {
    match (origin.is_empty(), line) {
        (true, _) => String::new(),
        (false, Some(l)) => format!("{origin}:{l}: "),
        (false, None) => format!("{origin}: "),
    }
}
