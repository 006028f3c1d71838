//! A lesson as Rust types ([`Lesson`], [`Step`]) and its parsing and
//! validation: the `[lesson]` header, then at most [`MAX_STEPS`] `[[step]]`
//! tables, each with `preset`, optional `set`, `title`, `text` and the
//! fields of a preset's `[explore]` table, checked against the key registry.
//! Parsing never panics and never reads other files (see
//! [`Lesson::load_step`] for the presets).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::numfmt::{clean, escape};
use crate::preset::{Explore, PresetError};

use super::builtin::{BUILTIN_LESSONS, builtin_lesson_names};
use super::error::LessonError;

/// Most steps in one lesson.
pub const MAX_STEPS: usize = 100;

/// A lesson: its header and ordered steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Lesson {
    /// Short name.
    pub name: String,
    /// Title (one line).
    pub title: String,
    /// One-line description (listed by `gearscope presets`).
    pub description: String,
    /// The steps, in order.
    pub steps: Vec<Step>,
    /// Where it came from, for messages (a path, or `built-in lesson 'x'`).
    pub origin: String,
    /// The folder relative preset paths are resolved against (a file's folder).
    pub base_dir: Option<PathBuf>,
}

/// One step of a lesson.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Title (one line).
    pub title: String,
    /// What to look for: the paragraph the info panel shows.
    pub text: String,
    /// The preset: built-in name, saved preset name, or a file path
    /// (relative to the lesson's folder).
    pub preset: String,
    /// Overrides applied on top of the preset: (dotted key, value).
    pub set: Vec<(String, toml::Value)>,
    /// Focus, view, ranges and steps (the `[explore]` fields).
    pub explore: Explore,
}

/// `[lesson]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    name: String,
    title: String,
    #[serde(default)]
    description: String,
}

impl Lesson {
    /// Load `spec`: an existing file, a built-in lesson's name, or the name
    /// of a saved lesson in `dir` (`dir/<spec>.toml`).
    pub fn load(spec: &str, dir: Option<&Path>) -> Result<Lesson, LessonError> {
        let path = Path::new(spec);
        if path.is_file() {
            return Lesson::from_file(path);
        }
        if BUILTIN_LESSONS.iter().any(|(n, _)| *n == spec) {
            return Lesson::builtin(spec);
        }
        if let Some(saved) = dir.map(|d| d.join(format!("{spec}.toml")))
            && saved.is_file()
        {
            return Lesson::from_file(&saved);
        }
        let mut available: Vec<String> = builtin_lesson_names()
            .into_iter()
            .map(String::from)
            .chain(saved_names(dir))
            .collect();
        available.dedup();
        Err(LessonError::UnknownLesson {
            name: escape(spec),
            available: available.join(", "),
        })
    }

    /// A built-in lesson by name.
    pub fn builtin(name: &str) -> Result<Lesson, LessonError> {
        let (_, text) = BUILTIN_LESSONS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| LessonError::UnknownLesson {
                name: escape(name),
                available: builtin_lesson_names().join(", "),
            })?;
        Lesson::from_toml_str(text, &format!("built-in lesson '{name}'"), None)
    }

    /// Read and validate a lesson file; its presets resolve beside it.
    pub fn from_file(path: &Path) -> Result<Lesson, LessonError> {
        let text = std::fs::read_to_string(path).map_err(|source| LessonError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let base = path.parent().map(Path::to_path_buf);
        Lesson::from_toml_str(&text, &clean(&path.display().to_string()), base)
    }

    /// Parse and validate lesson text; `origin` names it in errors.
    pub fn from_toml_str(
        text: &str,
        origin: &str,
        base_dir: Option<PathBuf>,
    ) -> Result<Lesson, LessonError> {
        let parse_err = |message: String| LessonError::Parse {
            origin: origin.into(),
            message,
        };
        let mut table: toml::Table = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            let message = clean(e.message().trim());
            parse_err(match line {
                Some(l) => format!("line {l}: {message}"),
                None => message,
            })
        })?;
        if let Some(k) = table.keys().find(|k| *k != "lesson" && *k != "step") {
            return Err(parse_err(format!(
                "unknown table '{}': expected [lesson] and [[step]]",
                escape(k)
            )));
        }
        let header: Header = table
            .remove("lesson")
            .ok_or_else(|| parse_err("missing the [lesson] table".into()))?
            .try_into()
            .map_err(|e: toml::de::Error| {
                parse_err(format!("[lesson]: {}", clean(e.message().trim())))
            })?;
        let raw_steps = match table.remove("step") {
            Some(toml::Value::Array(a)) => a,
            Some(_) => {
                return Err(parse_err(
                    "`step` must be an array of [[step]] tables".into(),
                ));
            }
            None => Vec::new(),
        };
        if raw_steps.is_empty() || raw_steps.len() > MAX_STEPS {
            return Err(parse_err(format!(
                "{} steps: a lesson has 1 to {MAX_STEPS} [[step]] tables",
                raw_steps.len()
            )));
        }
        let steps = raw_steps
            .into_iter()
            .enumerate()
            .map(|(i, v)| {
                parse_step(v).map_err(|source| LessonError::Step {
                    origin: origin.into(),
                    step: i + 1,
                    source: Box::new(source),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (field, value) in [
            ("name", &header.name),
            ("title", &header.title),
            ("description", &header.description),
        ] {
            if value.chars().any(crate::numfmt::is_unsafe) {
                return Err(parse_err(format!(
                    "[lesson] {field} has control characters"
                )));
            }
        }
        Ok(Lesson {
            name: header.name,
            title: header.title,
            description: header.description,
            steps,
            origin: origin.into(),
            base_dir,
        })
    }
}

/// One `[[step]]` table: its own fields, then the rest as `[explore]` fields.
fn parse_step(value: toml::Value) -> Result<Step, PresetError> {
    let err = |field: &str, value: String, allowed: &str| PresetError::Value {
        origin: String::new(),
        line: None,
        key: field.into(),
        value,
        allowed: allowed.into(),
    };
    let toml::Value::Table(mut t) = value else {
        return Err(err("step", "not a table".into(), "a [[step]] table"));
    };
    let mut text_field = |name: &str, required: bool| -> Result<String, PresetError> {
        match t.remove(name) {
            Some(toml::Value::String(s))
                if !s.chars().any(|c| crate::numfmt::is_unsafe(c) && c != '\n') =>
            {
                Ok(s)
            }
            None if !required => Ok(String::new()),
            None => Err(err(name, "missing".into(), "a string")),
            Some(v) => Err(err(
                name,
                escape(&v.to_string()),
                "a string without control characters",
            )),
        }
    };
    let preset = text_field("preset", true)?;
    let title = text_field("title", true)?;
    let text = text_field("text", false)?;
    let set = match t.remove("set") {
        None => Vec::new(),
        Some(toml::Value::Table(s)) => flatten_set(&s),
        Some(v) => return Err(err("set", escape(&v.to_string()), "a table of KEY = VALUE")),
    };
    let explore: Explore = toml::Value::Table(t)
        .try_into()
        .map_err(|e: toml::de::Error| PresetError::Parse {
            origin: String::new(),
            line: None,
            message: clean(e.message().trim()),
        })?;
    explore.validate("", crate::preset::sliders())?;
    Ok(Step {
        title,
        text,
        preset,
        set,
        explore,
    })
}

/// `set`'s keys as dotted paths: `{ "operating.speed_rpm" = 1 }` and
/// `{ operating = { speed_rpm = 1 } }` are the same.
fn flatten_set(t: &toml::Table) -> Vec<(String, toml::Value)> {
    crate::preset::flatten_value(&toml::Value::Table(t.clone()))
}

/// The names of the lessons saved in `dir` (its `*.toml` files, sorted).
fn saved_names(dir: Option<&Path>) -> Vec<String> {
    let Some(entries) = dir.and_then(|d| std::fs::read_dir(d).ok()) else {
        return Vec::new();
    };
    let mut names: Vec<String> = entries
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_suffix(".toml").map(String::from)
        })
        .collect();
    names.sort();
    names
}
