//! Presets as the explorer sees them: an entry of the open list (where it
//! comes from, a [`Source`] of the core's catalog, and its description),
//! and whether two differ only in one key (a sweep, a continuation or a map
//! stays valid while only its own key moves).

use gearscope::catalog::Source;
use gearscope::preset::Preset;

/// A preset in the open list: where it comes from and its description (or
/// why the file cannot be read).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PresetEntry {
    /// Where it comes from.
    pub source: Source,
    /// Its one-line description.
    pub description: String,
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
