//! Where the user's own files live: `<config dir>/gearscope/presets` (saved
//! presets, the explorer's save dialog) and `…/lessons` (saved lessons), or
//! under `$GEARSCOPE_CONFIG_DIR` when it is set and not empty. The folders
//! are not created here; listing an absent folder lists nothing
//! ([`gearscope_core::catalog`]).

use std::ffi::OsString;
use std::path::PathBuf;

/// The gearscope config folder for a given `GEARSCOPE_CONFIG_DIR` value.
pub fn config_dir_in(config_override: Option<OsString>) -> Option<PathBuf> {
    match config_override {
        Some(d) if !d.is_empty() => Some(PathBuf::from(d)),
        _ => Some(dirs::config_dir()?.join("gearscope")),
    }
}

/// `<config dir>/gearscope/presets`, or `$GEARSCOPE_CONFIG_DIR/presets`.
pub fn presets_dir() -> Option<PathBuf> {
    Some(config_dir_in(std::env::var_os("GEARSCOPE_CONFIG_DIR"))?.join("presets"))
}

/// `<config dir>/gearscope/lessons`, or `$GEARSCOPE_CONFIG_DIR/lessons`.
pub fn lessons_dir() -> Option<PathBuf> {
    Some(config_dir_in(std::env::var_os("GEARSCOPE_CONFIG_DIR"))?.join("lessons"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_override_wins_unless_empty() {
        assert_eq!(
            config_dir_in(Some("/tmp/gs".into())),
            Some(PathBuf::from("/tmp/gs"))
        );
        assert_eq!(config_dir_in(Some("".into())), config_dir_in(None));
    }
}
