//! Export of one view for the slides (the explorer's `E`, callable by any
//! front end): a folder `<parent>/<preset name>-<UTC time>` holding the
//! figure as SVG (the CLI's own plotting code), the data as CSV and the
//! preset as TOML, each written with [`gearscope::atomic_write`] (so it
//! honours the umask and never leaves a half-written file).

use std::path::{Path, PathBuf};

use gearscope::atomic_write::{WriteError, write_atomic};
use gearscope::preset::Preset;

/// What one view exports.
#[cfg_attr(not(test), allow(dead_code))] // for the explorer's `E` (lecture-tui)
pub struct ViewExport<'a> {
    /// The figure (from [`super::figures`]).
    pub svg: &'a str,
    /// The view's data as CSV text (header line first).
    pub csv: &'a str,
    /// The preset the view shows.
    pub preset: &'a Preset,
}

#[cfg_attr(not(test), allow(dead_code))] // for the explorer's `E` (lecture-tui)
/// Write `view` into a new folder under `parent` named after the preset and
/// `stamp` (e.g. `20261220T012233Z`); returns the folder.
pub fn export(parent: &Path, stamp: &str, view: &ViewExport<'_>) -> Result<PathBuf, WriteError> {
    let name: String = match view.preset.name.as_str() {
        "" => "preset".into(),
        n => n
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || "-_.".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .collect(),
    };
    let dir = parent.join(format!("{name}-{stamp}"));
    std::fs::create_dir_all(&dir).map_err(|source| WriteError::Io {
        path: dir.clone(),
        source,
    })?;
    write_atomic(&dir.join("figure.svg"), view.svg.as_bytes())?;
    write_atomic(&dir.join("data.csv"), view.csv.as_bytes())?;
    write_atomic(
        &dir.join("preset.toml"),
        view.preset.to_toml_string().as_bytes(),
    )?;
    Ok(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_svg_csv_and_the_preset_into_a_new_folder() {
        let parent = tempfile::tempdir().unwrap();
        let preset = Preset::builtin("chaos").unwrap();
        let view = ViewExport {
            svg: "<svg/>",
            csv: "x,v\n1,2\n",
            preset: &preset,
        };
        let dir = export(parent.path(), "20261220T000000Z", &view).unwrap();
        assert_eq!(dir, parent.path().join("chaos-20261220T000000Z"));
        assert_eq!(
            std::fs::read_to_string(dir.join("figure.svg")).unwrap(),
            "<svg/>"
        );
        assert_eq!(
            std::fs::read_to_string(dir.join("data.csv")).unwrap(),
            view.csv
        );
        let back = Preset::from_file(&dir.join("preset.toml")).unwrap();
        assert_eq!(back, preset);
    }
}
