//! The built-in presets, compiled into the binary: the default pair, check
//! cases for the stiffness engine, and the source's parameter studies and
//! named points.

use super::error::PresetError;
use super::parse::Origin;
use super::schema::Preset;

/// Built-in presets: (name, TOML text).
pub const BUILTIN: &[(&str, &str)] = &[
    ("default", include_str!("../../presets/default.toml")),
    (
        "linear-textbook",
        include_str!("../../presets/linear-textbook.toml"),
    ),
    (
        "jump-hysteresis",
        include_str!("../../presets/jump-hysteresis.toml"),
    ),
    // Check cases for the stiffness engine on gears people know.
    (
        "spur-steel-20-20",
        include_str!("../../presets/spur-steel-20-20.toml"),
    ),
    (
        "helical-steel-19-41",
        include_str!("../../presets/helical-steel-19-41.toml"),
    ),
    // The source's parameter studies and named points (docs/model.md §14, `gearscope reproduce`).
    (
        "study-clearance",
        include_str!("../../presets/study-clearance.toml"),
    ),
    (
        "study-error-amplitude",
        include_str!("../../presets/study-error-amplitude.toml"),
    ),
    (
        "study-speed",
        include_str!("../../presets/study-speed.toml"),
    ),
    (
        "study-damping",
        include_str!("../../presets/study-damping.toml"),
    ),
    (
        "point-clearance-0.4mm",
        include_str!("../../presets/point-clearance-0.4mm.toml"),
    ),
    (
        "point-fe-0.04",
        include_str!("../../presets/point-fe-0.04.toml"),
    ),
    (
        "point-fe-0.1",
        include_str!("../../presets/point-fe-0.1.toml"),
    ),
    (
        "point-fe-0.2",
        include_str!("../../presets/point-fe-0.2.toml"),
    ),
    (
        "point-speed-3400",
        include_str!("../../presets/point-speed-3400.toml"),
    ),
    (
        "point-speed-3500",
        include_str!("../../presets/point-speed-3500.toml"),
    ),
    (
        "point-speed-4400",
        include_str!("../../presets/point-speed-4400.toml"),
    ),
    (
        "point-damping-0.15",
        include_str!("../../presets/point-damping-0.15.toml"),
    ),
];

/// Names of the built-in presets.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

impl Default for Preset {
    /// The built-in default preset (the source's Table 1 pair at its nominal
    /// operating point).
    fn default() -> Self {
        Preset::builtin("default").expect("the built-in default preset is valid")
    }
}

impl Preset {
    /// A built-in preset by name.
    pub fn builtin(name: &str) -> Result<Preset, PresetError> {
        let (_, text) =
            BUILTIN
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| PresetError::UnknownPreset {
                    name: name.into(),
                    available: builtin_names().join(", "),
                })?;
        Preset::from_toml_str(text, &Origin::Builtin(name.into()))
    }

    /// The TOML text of a built-in preset.
    pub fn builtin_text(name: &str) -> Option<&'static str> {
        BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_parse_and_validate() {
        for name in builtin_names() {
            Preset::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}
