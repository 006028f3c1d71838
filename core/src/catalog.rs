//! The catalog of presets and lessons a user can open: the built-in ones,
//! then the saved `*.toml` files of a folder (the application passes its
//! config folders, `<config>/gearscope/presets` and `…/lessons`), each with
//! its name and description. Listing never fails: a folder that cannot be
//! read lists nothing, and a file that does not parse is listed with its
//! error as the description (opening it then shows the whole error).

use std::path::{Path, PathBuf};

use crate::lesson::{BUILTIN_LESSONS, Lesson};
use crate::preset::{BUILTIN, Preset};

/// Where a preset or a lesson comes from.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Source {
    /// Built in, by name.
    Builtin(String),
    /// A file on disk.
    File(PathBuf),
}

impl Source {
    /// The name shown in lists: a built-in's name, a file's stem.
    pub fn label(&self) -> String {
        match self {
            Source::Builtin(n) => n.clone(),
            Source::File(p) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| p.display().to_string()),
        }
    }

    /// Whether it is a saved (user) file.
    pub fn is_user(&self) -> bool {
        matches!(self, Source::File(_))
    }
}

/// One listed preset or lesson.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Where it comes from.
    pub source: Source,
    /// Its name ([`Source::label`]).
    pub name: String,
    /// Its one-line description, or the reason it cannot be opened.
    pub description: String,
    /// Whether it parses and validates.
    pub valid: bool,
}

/// The built-in presets, then the saved presets of `dir` by file name.
pub fn presets(dir: Option<&Path>) -> Vec<Entry> {
    let builtin = BUILTIN.iter().map(|(name, _)| {
        let p = Preset::builtin(name);
        entry(Source::Builtin((*name).into()), p.map(|p| p.description))
    });
    let saved = toml_files(dir).into_iter().map(|path| {
        let p = Preset::from_file(&path);
        entry(Source::File(path), p.map(|p| p.description))
    });
    builtin.chain(saved).collect()
}

/// The built-in lessons, then the saved lessons of `dir` by file name.
pub fn lessons(dir: Option<&Path>) -> Vec<Entry> {
    let builtin = BUILTIN_LESSONS.iter().map(|(name, _)| {
        let l = Lesson::builtin(name);
        entry(Source::Builtin((*name).into()), l.map(|l| l.description))
    });
    let saved = toml_files(dir).into_iter().map(|path| {
        let l = Lesson::from_file(&path);
        entry(Source::File(path), l.map(|l| l.description))
    });
    builtin.chain(saved).collect()
}

fn entry<E: std::fmt::Display>(source: Source, description: Result<String, E>) -> Entry {
    let name = source.label();
    match description {
        Ok(description) => Entry {
            source,
            name,
            description,
            valid: true,
        },
        Err(e) => Entry {
            source,
            name,
            description: format!("cannot be opened: {e}"),
            valid: false,
        },
    }
}

/// The regular `*.toml` files of `dir`, sorted.
fn toml_files(dir: Option<&Path>) -> Vec<PathBuf> {
    let Some(Ok(rd)) = dir.map(std::fs::read_dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
        .collect();
    files.sort();
    files
}

impl Preset {
    /// Open a catalog entry's preset.
    pub fn open(source: &Source) -> Result<Preset, crate::preset::PresetError> {
        match source {
            Source::Builtin(n) => Preset::builtin(n),
            Source::File(p) => Preset::from_file(p),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_builtins_then_saved_files_and_marks_broken_ones() {
        let dir = tempfile::tempdir().unwrap();
        let mine = Preset {
            name: "mine".into(),
            description: "my lab pair".into(),
            ..Preset::default()
        };
        std::fs::write(dir.path().join("mine.toml"), mine.to_toml_string()).unwrap();
        std::fs::write(dir.path().join("broken.toml"), "version = 2\n").unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not a preset").unwrap();
        let list = presets(Some(dir.path()));
        assert_eq!(list.len(), BUILTIN.len() + 2);
        assert!(
            list[..BUILTIN.len()]
                .iter()
                .all(|e| e.valid && !e.source.is_user())
        );
        let saved = &list[BUILTIN.len()..];
        assert_eq!(saved[0].name, "broken");
        assert!(!saved[0].valid, "{:?}", saved[0]);
        assert!(
            saved[0].description.starts_with("cannot be opened: "),
            "{:?}",
            saved[0]
        );
        assert_eq!(saved[1].name, "mine");
        assert_eq!(saved[1].description, "my lab pair");
        assert_eq!(Preset::open(&saved[1].source).unwrap(), mine);
        assert_eq!(
            presets(Some(&dir.path().join("absent"))).len(),
            BUILTIN.len()
        );
        assert_eq!(lessons(None).len(), BUILTIN_LESSONS.len());
    }
}
