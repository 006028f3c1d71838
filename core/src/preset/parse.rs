//! Reading a preset: from a file, a built-in name or text, with errors that
//! name the origin and the line of the offending key ([`Origin`],
//! [`line_of_key`]). Parsing never panics; every parsed preset is validated.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::numfmt::clean;

use super::builtin::builtin_names;
use super::error::PresetError;
use super::schema::Preset;

/// Where a preset came from, for messages.
#[derive(Debug, Clone, PartialEq)]
pub enum Origin {
    /// A built-in preset of this name.
    Builtin(String),
    /// A file on disk.
    File(PathBuf),
    /// Built in memory (tests, the explorer).
    Memory,
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::Builtin(n) => write!(f, "built-in preset '{n}'"),
            Origin::File(p) => write!(f, "{}", clean(&p.display().to_string())),
            Origin::Memory => write!(f, "preset"),
        }
    }
}

impl Preset {
    /// Load `spec`: an existing file path, or else a built-in name.
    pub fn load(spec: &str) -> Result<Preset, PresetError> {
        let path = Path::new(spec);
        if path.is_file() {
            Preset::from_file(path)
        } else if Preset::builtin_text(spec).is_some() {
            Preset::builtin(spec)
        } else {
            Err(PresetError::UnknownPreset {
                name: spec.into(),
                available: builtin_names().join(", "),
            })
        }
    }

    /// Read and validate a preset file.
    pub fn from_file(path: &Path) -> Result<Preset, PresetError> {
        let text = std::fs::read_to_string(path).map_err(|source| PresetError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Preset::from_toml_str(&text, &Origin::File(path.to_path_buf()))
    }

    /// Parse and validate preset text; errors name `origin` and the line.
    pub fn from_toml_str(text: &str, origin: &Origin) -> Result<Preset, PresetError> {
        let preset: Preset = toml::from_str(text).map_err(|e| {
            let offset = e.span().map(|s| s.start);
            let message = clean(e.message().trim());
            PresetError::Parse {
                origin: origin.to_string(),
                line: offset.map(|o| line_of_offset(text, o)),
                message: match offset.and_then(|o| key_at_offset(text, o)) {
                    Some(key) if !message.contains(&key) => format!("{key}: {message}"),
                    _ => message,
                },
            }
        })?;
        preset.validate_with(origin, Some(text))?;
        Ok(preset)
    }
}

fn line_of_offset(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The 1-based line where the dotted `key` is written in `text`, if it is.
pub fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let doc = toml_edit::Document::parse(text.to_string()).ok()?;
    let mut item = doc.as_item();
    for part in key.split('.') {
        item = item.as_table_like()?.get(part)?;
    }
    item.span().map(|s| line_of_offset(text, s.start))
}

/// The dotted key whose value (or table) is written at byte `offset` of `text`.
fn key_at_offset(text: &str, offset: usize) -> Option<String> {
    fn walk(item: &toml_edit::Item, prefix: &str, offset: usize) -> Option<String> {
        let table = item.as_table_like()?;
        for (k, v) in table.iter() {
            let key = if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            };
            if let Some(found) = walk(v, &key, offset) {
                return Some(found);
            }
            if v.span().is_some_and(|s| s.contains(&offset)) {
                return Some(key);
            }
        }
        None
    }
    let doc = toml_edit::Document::parse(text.to_string()).ok()?;
    walk(doc.as_item(), "", offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_key_and_bad_type_are_refused_with_line() {
        let text = Preset::builtin_text("default")
            .unwrap()
            .replace("speed_rpm =", "sped_rpm =");
        let msg = Preset::from_toml_str(&text, &Origin::File("x.toml".into()))
            .unwrap_err()
            .to_string();
        assert!(msg.contains("x.toml:") && msg.contains("sped_rpm"), "{msg}");
        let text = Preset::builtin_text("default")
            .unwrap()
            .replace("teeth = 30", "teeth = \"thirty\"");
        let msg = Preset::from_toml_str(&text, &Origin::Memory)
            .unwrap_err()
            .to_string();
        let line = text.lines().position(|l| l.contains("thirty")).unwrap() + 1;
        assert!(
            msg.starts_with(&format!("preset:{line}: driven.teeth: invalid type")),
            "{msg}"
        );
    }

    #[test]
    fn file_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("mine.toml");
        let p = Preset {
            name: "mine".into(),
            ..Preset::default()
        };
        std::fs::write(&path, p.to_toml_string()).unwrap();
        let q = Preset::from_file(&path).unwrap();
        assert_eq!(p, q);
    }
}
