//! Validation: every value against its key's type and range in the registry,
//! and the checks that span keys (each member's material is defined).

use crate::numfmt::{escape, msg_num};

use super::error::PresetError;
use super::key::KeyKind;
use super::parse::{Origin, line_of_key};
use super::registry::key_spec;
use super::schema::Preset;

impl Preset {
    /// Check every value against the schema (ranges, choices, references).
    pub fn validate(&self) -> Result<(), PresetError> {
        self.validate_with(&Origin::Memory, None)
    }

    pub(super) fn validate_with(
        &self,
        origin: &Origin,
        text: Option<&str>,
    ) -> Result<(), PresetError> {
        let tree = self.to_value();
        let err = |key: &str, value: String, allowed: String| PresetError::Value {
            origin: origin.to_string(),
            line: text.and_then(|t| line_of_key(t, key)),
            key: key.to_string(),
            value,
            allowed,
        };
        for (key, value) in flatten(&tree) {
            let Some(spec) = key_spec(&key) else {
                continue;
            };
            match (spec.kind, &value) {
                (KeyKind::Float(r), toml::Value::Float(v)) if !r.contains(*v) => {
                    return Err(err(&key, fmt_float(*v), spec.allowed()));
                }
                (KeyKind::Int(r), toml::Value::Integer(v)) if !r.contains(*v as f64) => {
                    return Err(err(&key, v.to_string(), spec.allowed()));
                }
                (KeyKind::Choice(c), toml::Value::String(s)) if !c.contains(&s.as_str()) => {
                    return Err(err(&key, format!("\"{}\"", escape(s)), spec.allowed()));
                }
                (KeyKind::Text, toml::Value::String(s))
                    if s.chars().any(crate::numfmt::is_unsafe) =>
                {
                    return Err(err(&key, format!("\"{}\"", escape(s)), spec.allowed()));
                }
                _ => {}
            }
        }
        self.check_references(origin, text)?;
        let located = |e: PresetError| match e {
            PresetError::Value {
                key,
                value,
                allowed,
                ..
            } => PresetError::Value {
                origin: origin.to_string(),
                line: text.and_then(|t| line_of_key(t, &key)),
                key,
                value,
                allowed,
            },
            other => other,
        };
        self.explore
            .validate("explore", super::registry::sliders())
            .map_err(located)?;
        self.expect.validate(&self.explore).map_err(located)
    }

    /// Checks that span keys: each member's material is defined.
    pub(super) fn check_references(
        &self,
        origin: &Origin,
        text: Option<&str>,
    ) -> Result<(), PresetError> {
        for (member, spec) in [("driver", &self.driver), ("driven", &self.driven)] {
            if !self.materials.contains_key(&spec.material) {
                let key = format!("{member}.material");
                let names: Vec<&str> = self.materials.keys().map(String::as_str).collect();
                return Err(PresetError::Value {
                    origin: origin.to_string(),
                    line: text.and_then(|t| line_of_key(t, &key)),
                    key,
                    value: format!("\"{}\"", escape(&spec.material)),
                    allowed: format!("a name defined in [materials] ({})", names.join(", ")),
                });
            }
        }
        Ok(())
    }
}

/// Format a float for messages (6 significant digits, NaN spelled out).
fn fmt_float(v: f64) -> String {
    msg_num(v)
}

/// Every leaf of a value tree as (dotted key, value).
pub(crate) fn flatten(v: &toml::Value) -> Vec<(String, toml::Value)> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<(String, toml::Value)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            other => out.push((prefix.to_string(), other.clone())),
        }
    }
    let mut out = Vec::new();
    walk("", v, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_names_file_line_key_value_and_range() {
        let text = Preset::builtin_text("default")
            .unwrap()
            .replace("speed_rpm = 1000.0", "speed_rpm = -5.0");
        let err = Preset::from_toml_str(&text, &Origin::File("x.toml".into())).unwrap_err();
        let msg = err.to_string();
        let line = text.lines().position(|l| l.contains("speed_rpm")).unwrap() + 1;
        assert!(
            msg.starts_with(&format!("x.toml:{line}: operating.speed_rpm = -5")),
            "{msg}"
        );
        assert!(msg.contains("(0, 1e5] rpm"), "{msg}");
    }

    #[test]
    fn nan_is_refused() {
        let text = Preset::builtin_text("default")
            .unwrap()
            .replace("damping_ratio = 0.1", "damping_ratio = nan");
        let msg = Preset::from_toml_str(&text, &Origin::Memory)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("operating.damping_ratio = nan"), "{msg}");
    }
}
