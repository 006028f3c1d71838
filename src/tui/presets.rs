//! Presets as the explorer sees them: where one comes from (a built-in or a
//! saved file), and whether two differ only in one key (a sweep, a
//! continuation or a map stays valid while only its own key moves).

use std::path::PathBuf;

use gearscope::preset::Preset;

/// Where a preset in the open list comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PresetSource {
    /// A built-in preset.
    Builtin(String),
    /// A saved preset file.
    File(PathBuf),
}

impl PresetSource {
    /// The name shown in lists and the title.
    pub fn label(&self) -> String {
        match self {
            PresetSource::Builtin(n) => n.clone(),
            PresetSource::File(p) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| p.display().to_string()),
        }
    }
}

/// Whether two presets are equal apart from the dotted `key`.
pub fn same_except(a: &Preset, b: &Preset, key: &str) -> bool {
    let strip = |p: &Preset| {
        let mut v = p.to_value();
        let parts: Vec<&str> = key.split('.').collect();
        let mut t = v.as_table_mut();
        for part in &parts[..parts.len() - 1] {
            t = t
                .and_then(|t| t.get_mut(*part))
                .and_then(|v| v.as_table_mut());
        }
        if let Some(t) = t {
            t.remove(parts[parts.len() - 1]);
        }
        v
    };
    strip(a) == strip(b)
}
