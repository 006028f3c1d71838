//! A one-parameter family of equations: a preset key's value → the
//! dimensionless parameters, the input of continuation.
//!
//! Any numeric key of the preset schema ([`crate::preset::keys`]) can be the
//! continuation parameter: the preset is copied, the key set with
//! [`Preset::set_f64`] and the equation rebuilt with [`Model::from_preset`]
//! (the mesh stiffness is cached, so only the cheap derivation is repeated).
//! A key under `[dimensionless]` is set directly on the parameters.

use crate::dimensionless::DimensionlessParams;
use crate::physical::Model;
use crate::preset::{KeyKind, Preset, key_spec};

/// Why the family has no equation at a value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FamilyError {
    /// The key is not a numeric preset key.
    #[error("{key} is not a numeric preset key")]
    NotNumeric {
        /// The key.
        key: String,
    },
    /// The value is refused by the schema or the model.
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

/// The equation of `preset` with `key` set to a value.
#[derive(Debug, Clone)]
pub struct PresetFamily {
    preset: Preset,
    key: String,
    /// Field of [`DimensionlessParams`] when the key is `dimensionless.*`
    /// (set directly on the base parameters).
    direct: Option<(&'static str, DimensionlessParams)>,
}

impl PresetFamily {
    /// The family of `preset` in `key`; fails when the key is unknown or not numeric.
    pub fn new(preset: &Preset, key: &str) -> Result<Self, FamilyError> {
        match key_spec(key).map(|k| k.kind) {
            Some(KeyKind::Float(_)) | Some(KeyKind::Int(_)) => {}
            _ => {
                if let Err(e) = preset.clone().set(key, "0") {
                    return Err(FamilyError::Value {
                        key: key.to_string(),
                        value: f64::NAN,
                        message: e.to_string(),
                    });
                }
                return Err(FamilyError::NotNumeric {
                    key: key.to_string(),
                });
            }
        }
        let direct = key.strip_prefix("dimensionless.").and_then(|f| {
            let field = DimensionlessParams::FIELDS.iter().find(|n| **n == f)?;
            let base = Model::from_preset(preset).ok()?.params;
            Some((*field, base))
        });
        Ok(PresetFamily {
            preset: preset.clone(),
            key: key.to_string(),
            direct,
        })
    }

    /// The key.
    pub fn key(&self) -> &str {
        &self.key
    }

    /// The parameters at `value`.
    pub fn params(&self, value: f64) -> Result<DimensionlessParams, FamilyError> {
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
        let model = Model::from_preset(&p).map_err(|e| err(e.to_string()))?;
        Ok(model.params)
    }
}
