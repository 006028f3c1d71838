//! Reading and setting one key by its dotted name (the CLI's `--set
//! KEY=VALUE`, the explorer's sliders and dialogs, sweeps): the value is
//! parsed as exactly one literal of the key's type, checked against its range
//! and the preset's cross-references, and stored into the key's field alone.
//! On error the preset is unchanged.

use crate::numfmt::{echo, escape};

use super::error::PresetError;
use super::key::KeyKind;
use super::literal::{Literal, literal};
use super::parse::Origin;
use super::registry::{key_spec, keys, slot};
use super::schema::Preset;
use super::slot::{read, write};

impl Preset {
    /// The current value of a dotted key, as TOML (None if unset or unknown).
    pub fn get(&self, key: &str) -> Option<toml::Value> {
        let mut copy = self.clone();
        read(slot(&mut copy, key)?)
    }

    /// The current value of a numeric key.
    pub fn get_f64(&self, key: &str) -> Option<f64> {
        match self.get(key)? {
            toml::Value::Float(f) => Some(f),
            toml::Value::Integer(i) => Some(i as f64),
            _ => None,
        }
    }

    /// Apply `KEY=VALUE` (the CLI's `--set`).
    pub fn apply_assignment(&mut self, assignment: &str) -> Result<(), PresetError> {
        let (k, v) = assignment
            .split_once('=')
            .ok_or_else(|| PresetError::NotAssignment(escape(assignment)))?;
        self.set(k.trim(), v.trim())
    }

    /// Set the dotted `key` to `raw`, exactly one literal of the key's type
    /// (see [`super::literal`]), checked against the key's range and
    /// the preset's cross-references. On error the preset is unchanged.
    pub fn set(&mut self, key: &str, raw: &str) -> Result<(), PresetError> {
        let spec = key_spec(key).ok_or_else(|| PresetError::UnknownKey {
            key: escape(key),
            allowed: keys().map(|k| k.path).collect::<Vec<_>>().join(", "),
        })?;
        let bad = || PresetError::Value {
            origin: String::new(),
            line: None,
            key: key.into(),
            value: echo(raw),
            allowed: spec.allowed(),
        };
        let lit = literal(spec.kind, raw).ok_or_else(bad)?;
        let fits = match (spec.kind, &lit) {
            (KeyKind::Float(r), Literal::Num(v)) => r.contains(*v),
            (KeyKind::Int(r), Literal::Int(v)) => r.contains(*v as f64),
            (KeyKind::Choice(c), Literal::Word(w)) => c.contains(&w.as_str()),
            (KeyKind::Text, Literal::Word(w)) => !w.chars().any(crate::numfmt::is_unsafe),
            (KeyKind::Bool, Literal::Bool(_)) => true,
            _ => false,
        };
        if !fits {
            return Err(bad());
        }
        let mut next = self.clone();
        let slot = slot(&mut next, key).ok_or_else(|| self.missing_table(key, raw))?;
        if !write(slot, &lit) {
            return Err(bad());
        }
        next.check_references(&Origin::Memory, None)
            .map_err(|e| match e {
                PresetError::Value {
                    key,
                    value,
                    allowed,
                    ..
                } => PresetError::Value {
                    origin: String::new(),
                    line: None,
                    key,
                    value,
                    allowed,
                },
                other => other,
            })?;
        *self = next;
        Ok(())
    }

    /// The error for a key whose table entry does not exist (a material
    /// that is not defined).
    fn missing_table(&self, key: &str, raw: &str) -> PresetError {
        let names: Vec<&str> = self.materials.keys().map(String::as_str).collect();
        PresetError::Value {
            origin: String::new(),
            line: None,
            key: escape(key),
            value: echo(raw),
            allowed: format!(
                "a field of a material defined in [materials] ({})",
                names.join(", ")
            ),
        }
    }

    /// Set the numeric `key` to `v` (see [`Preset::set`]); integral values are
    /// written as integers so that integer keys accept them.
    pub fn set_f64(&mut self, key: &str, v: f64) -> Result<(), PresetError> {
        self.set(key, &number_literal(v))
    }
}

/// The values of a sweep of `key`: for an integer key rounded, with
/// duplicates dropped, and a note saying so; otherwise unchanged.
pub fn sweep_values(key: &str, values: Vec<f64>) -> (Vec<f64>, Option<String>) {
    if !matches!(key_spec(key).map(|k| k.kind), Some(KeyKind::Int(_))) {
        return (values, None);
    }
    let n = values.len();
    let mut out: Vec<f64> = values.iter().map(|v| v.round()).collect();
    out.dedup();
    let changed = out.len() != n || values.iter().any(|v| v.fract() != 0.0);
    let note = changed.then(|| {
        format!(
            "{key} is an integer: the {n} sweep values were rounded to {} distinct integers",
            out.len()
        )
    });
    (out, note)
}

/// `v` as TOML text that reads back exactly: integral values as integers,
/// others in the shortest round-tripping form.
pub fn number_literal(v: f64) -> String {
    crate::numfmt::literal(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stiffness::HertzModel;

    #[test]
    fn set_any_schema_key_and_refuse_bad_ones() {
        let mut p = Preset::default();
        p.set("operating.speed_rpm", "3400").unwrap();
        assert_eq!(p.operating.speed_rpm, 3400.0);
        p.set("dimensionless.omega", "1.5").unwrap();
        assert_eq!(p.dimensionless.omega, Some(1.5));
        p.set("mesh.hertz", "point").unwrap();
        assert_eq!(p.mesh.hertz, HertzModel::Point);
        let before = p.clone();
        let e = p.set("operating.sped_rpm", "1").unwrap_err().to_string();
        assert!(
            e.contains("unknown key") && e.contains("operating.speed_rpm"),
            "{e}"
        );
        let e = p
            .set("operating.damping_ratio", "3")
            .unwrap_err()
            .to_string();
        assert!(e.contains("[0, 2]"), "{e}");
        let e = p.set("driver.teeth", "-3").unwrap_err().to_string();
        assert!(e.contains("driver.teeth = -3"), "{e}");
        let e = p.set("driver.teeth", "2.5").unwrap_err().to_string();
        assert!(e.contains("an integer"), "{e}");
        let e = p.set("mesh.hertz", "bogus").unwrap_err().to_string();
        assert!(e.contains("yang-sun"), "{e}");
        let e = p
            .set("driver.material", "unobtainium")
            .unwrap_err()
            .to_string();
        assert!(e.contains("steel"), "{e}");
        assert_eq!(
            p, before,
            "a refused assignment leaves the preset unchanged"
        );
    }

    #[test]
    fn set_does_not_touch_other_fields() {
        let mut p = Preset::default();
        let before = p.clone();
        p.set_f64("operating.speed_rpm", 1234.5).unwrap();
        assert_eq!(p.operating.speed_rpm, 1234.5);
        p.operating.speed_rpm = before.operating.speed_rpm;
        assert_eq!(p, before);
        p.set_f64("dimensionless.omega", 0.5).unwrap();
        assert_eq!(p.dimensionless.omega, Some(0.5));
        assert_eq!(p.get_f64("dimensionless.zeta"), None);
    }
}
