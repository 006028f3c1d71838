//! The built-in lessons, compiled into the binary.

/// Built-in lessons: (name, TOML text).
pub const BUILTIN_LESSONS: &[(&str, &str)] = &[(
    "linear-to-chaos",
    include_str!("../../lessons/linear-to-chaos.toml"),
)];

/// Names of the built-in lessons.
pub fn builtin_lesson_names() -> Vec<&'static str> {
    BUILTIN_LESSONS.iter().map(|(n, _)| *n).collect()
}
