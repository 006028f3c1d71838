//! Writing a preset: as a TOML value tree or text. (Files are written by the
//! application through a temporary file in the same directory and a rename,
//! so a preset on disk is never half-written.)

use super::schema::Preset;

impl Preset {
    /// The preset as a TOML value tree.
    pub fn to_value(&self) -> toml::Value {
        toml::Value::try_from(self).expect("a preset always serialises")
    }

    /// The preset as TOML text.
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("a preset always serialises")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::Origin;

    #[test]
    fn round_trip_through_toml() {
        let p = Preset::default();
        let text = p.to_toml_string();
        let q = Preset::from_toml_str(&text, &Origin::Memory).unwrap();
        assert_eq!(p, q);
    }
}
