//! A one-parameter family of equations: a preset key's value → the
//! dimensionless parameters, the input of continuation.
//!
//! Any numeric key of the preset schema ([`crate::preset::keys`]) can be the
//! continuation parameter: the preset is copied, the key set with
//! [`Preset::set_f64`] and the equation rebuilt with [`Model::from_preset`]
//! (the mesh stiffness is cached, so only the cheap derivation is repeated).
//! A key under `[dimensionless]` is set directly on the parameters.
//! Only real-valued keys of the equation can be continued: integer keys
//! (teeth, slices), words, switches and the solver's own settings are refused
//! with the list of the keys that can ([`continuable_keys`]).

use crate::dimensionless::DimensionlessParams;
use crate::model::{Model, StiffnessCache};
use crate::preset::{KeyKind, KeySpec, Preset, key_spec, keys};

/// Why the family has no equation at a value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FamilyError {
    /// The key is not in the preset schema.
    #[error("{key} is not a preset key; keys that can be continued: {continuable}")]
    Unknown {
        /// The key.
        key: String,
        /// The keys that can be continued, comma separated.
        continuable: String,
    },
    /// The key is not a real number of the equation (an integer, a word, a
    /// switch, text or a solver setting).
    #[error(
        "{key} cannot be continued: it is {kind}, and continuation needs a real-valued parameter of the equation; keys that can be continued: {continuable}"
    )]
    NotNumeric {
        /// The key.
        key: String,
        /// What kind of key it is, with its allowed values.
        kind: String,
        /// The keys that can be continued, comma separated.
        continuable: String,
    },
    /// The preset's `[dimensionless]` table overrides the only parameter the
    /// key derives.
    #[error(
        "{key} does not reach the equation of this preset: its [dimensionless] {parameter} = {value} overrides what {key} derives; continue in dimensionless.{parameter} instead, or remove the override"
    )]
    Overridden {
        /// The key.
        key: String,
        /// The overriding parameter.
        parameter: &'static str,
        /// Its value.
        value: f64,
    },
    /// The value is outside the key's range in the schema.
    #[error("{key} = {value} is not allowed: expected {allowed}")]
    OutOfRange {
        /// The key.
        key: String,
        /// The value.
        value: f64,
        /// The allowed range, with its unit.
        allowed: String,
    },
    /// The value is refused by the model.
    #[error("{key} = {value}: {message}")]
    Value {
        /// The key.
        key: String,
        /// The value.
        value: f64,
        /// Why (the schema's or the model's message, with the allowed range).
        message: String,
    },
}

/// Why a schema key cannot be a continuation parameter (`None`: it can).
fn not_continuable(spec: &KeySpec) -> Option<String> {
    let allowed = spec.allowed();
    match spec.kind {
        _ if spec.path.starts_with("solver.") => Some(format!("a solver setting ({allowed})")),
        KeyKind::Float(_) => None,
        KeyKind::Int(_) => Some(format!("an integer key ({allowed})")),
        KeyKind::Choice(_) => Some(format!("a choice ({allowed})")),
        KeyKind::Bool => Some("a switch (true or false)".into()),
        KeyKind::Text => Some("a text key".into()),
    }
}

/// The keys of the schema that can be continued (real-valued parameters of
/// the equation), in schema order; `materials.*` stands for any material.
pub fn continuable_keys() -> Vec<&'static str> {
    keys()
        .filter(|k| not_continuable(k).is_none())
        .map(|k| k.path)
        .collect()
}

/// Physical keys whose effect on the equation is one dimensionless
/// parameter, by that parameter (`dimensionless.NAME` overrides the value
/// they derive, docs/model.md §5).
const SOLE_SOURCES: [(&str, &str); 7] = [
    ("omega", "operating.speed_rpm"),
    ("zeta", "operating.damping_ratio"),
    ("fe", "operating.error_amplitude"),
    ("backlash", "operating.backlash_mm"),
    ("fn", "operating.torque_nm"),
    ("k1", "stiffness.k1"),
    ("phi", "stiffness.phi_rad"),
];

/// The physical keys that reach exactly one dimensionless parameter (the
/// torque is not one: it also sets the Hertz load, so k_m and k1).
const ONLY_REACHES: [(&str, &str); 6] = [
    ("omega", "operating.speed_rpm"),
    ("zeta", "operating.damping_ratio"),
    ("fe", "operating.error_amplitude"),
    ("backlash", "operating.backlash_mm"),
    ("k1", "stiffness.k1"),
    ("phi", "stiffness.phi_rad"),
];

/// The `[dimensionless]` override of `preset` that keeps `key` from reaching
/// the equation, if one does: (parameter, its value) when the only parameter
/// the key derives is overridden (`operating.speed_rpm` under `omega = 0.8`),
/// so varying the key would change nothing.
pub fn overriding(preset: &Preset, key: &str) -> Option<(&'static str, f64)> {
    let (name, _) = ONLY_REACHES.iter().find(|(_, k)| *k == key)?;
    preset
        .dimensionless
        .as_array()
        .into_iter()
        .find_map(|(n, v)| if n == *name { v.map(|v| (n, v)) } else { None })
}

/// The dimensionless parameter that two different keys `a` and `b` both
/// set, if they do: a `dimensionless.NAME` override and the physical key it
/// overrides (e.g. `operating.speed_rpm` and
/// `dimensionless.omega`: with the override set, the speed no longer reaches
/// the equation).
pub fn shared_parameter(a: &str, b: &str) -> Option<&'static str> {
    let field = |k: &str| {
        let name = k.strip_prefix("dimensionless.")?;
        DimensionlessParams::FIELDS
            .iter()
            .copied()
            .find(|f| *f == name)
    };
    let pair = |d: &str, physical: &str| {
        let f = field(d)?;
        SOLE_SOURCES
            .iter()
            .any(|(name, k)| *name == f && *k == physical)
            .then_some(f)
    };
    pair(a, b).or_else(|| pair(b, a))
}

/// The equation of `preset` with `key` set to a value.
#[derive(Debug, Clone)]
pub struct PresetFamily {
    preset: Preset,
    key: String,
    spec: &'static KeySpec,
    /// Field of [`DimensionlessParams`] when the key is `dimensionless.*`
    /// (set directly on the base parameters).
    direct: Option<(&'static str, DimensionlessParams)>,
    /// The mesh stiffness of the values seen so far, shared by the clones: a
    /// key that does not move the stiffness (speed, damping, error, backlash)
    /// computes it once.
    cache: std::sync::Arc<StiffnessCache>,
}

impl PresetFamily {
    /// The family of `preset` in `key`; fails when the key is unknown or not numeric.
    pub fn new(preset: &Preset, key: &str) -> Result<Self, FamilyError> {
        let continuable = || continuable_keys().join(", ");
        let Some(spec) = key_spec(key) else {
            return Err(FamilyError::Unknown {
                key: key.to_string(),
                continuable: continuable(),
            });
        };
        if let Some(kind) = not_continuable(spec) {
            return Err(FamilyError::NotNumeric {
                key: key.to_string(),
                kind,
                continuable: continuable(),
            });
        }
        if let Some((parameter, value)) = overriding(preset, key) {
            return Err(FamilyError::Overridden {
                key: key.to_string(),
                parameter,
                value,
            });
        }
        let direct = key.strip_prefix("dimensionless.").and_then(|f| {
            let field = DimensionlessParams::FIELDS.iter().find(|n| **n == f)?;
            let base = Model::from_preset(preset).ok()?.params;
            Some((*field, base))
        });
        Ok(PresetFamily {
            preset: preset.clone(),
            key: key.to_string(),
            spec,
            direct,
            cache: Default::default(),
        })
    }

    /// The key.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// `Err` when `value` is outside the key's range in the schema.
    pub fn check_range(&self, value: f64) -> Result<(), FamilyError> {
        match self.spec.kind {
            KeyKind::Float(r) if !r.contains(value) => Err(FamilyError::OutOfRange {
                key: self.key.clone(),
                value,
                allowed: self.spec.allowed(),
            }),
            _ => Ok(()),
        }
    }

    /// The family of the same key on the preset with `other` set to
    /// `value` (a second parameter; the stiffness cache is shared).
    pub fn rebased(&self, other: &str, value: f64) -> Result<PresetFamily, FamilyError> {
        let err = |message: String| FamilyError::Value {
            key: other.to_string(),
            value,
            message,
        };
        let mut preset = self.preset.clone();
        preset
            .set_f64(other, value)
            .map_err(|e| err(e.to_string()))?;
        let direct = match self.direct {
            Some((field, _)) => {
                let model =
                    Model::from_preset_cached(&preset, Default::default(), Some(&self.cache))
                        .map_err(|e| err(e.to_string()))?;
                Some((field, model.params))
            }
            None => None,
        };
        Ok(PresetFamily {
            preset,
            key: self.key.clone(),
            spec: self.spec,
            direct,
            cache: self.cache.clone(),
        })
    }

    /// The preset the family varies.
    pub fn preset(&self) -> &Preset {
        &self.preset
    }

    /// The parameters at `value`.
    pub fn params(&self, value: f64) -> Result<DimensionlessParams, FamilyError> {
        self.check_range(value)?;
        let err = |message: String| FamilyError::Value {
            key: self.key.clone(),
            value,
            message,
        };
        if let Some((field, base)) = self.direct {
            let mut p = base;
            if let Some(slot) = p.get_mut(field) {
                *slot = value;
            }
            p.validate().map_err(|e| err(e.to_string()))?;
            return Ok(p);
        }
        let mut p = self.preset.clone();
        p.set_f64(&self.key, value)
            .map_err(|e| err(e.to_string()))?;
        let model = Model::from_preset_cached(&p, Default::default(), Some(&self.cache))
            .map_err(|e| err(e.to_string()))?;
        Ok(model.params)
    }
}
