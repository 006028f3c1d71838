//! The dimensionless gear-pair equation of docs/model.md §6 and its parameters.
//!
//! ```text
//! x″ + 2ζ c x′ + c [1 + k1 cos(ωτ + φ)] f(x) = f_n + f_e ω² cos(ωτ)
//! f(x) = x − β_b (x > β_b),  0 (|x| ≤ β_b),  x + β_b (x < −β_b)
//! ```
//!
//! τ = ω_n t is dimensionless time, x = X / b_c the relative displacement along
//! the line of action scaled by the characteristic length b_c, β_b = b / b_c the
//! half flank clearance. One mesh period is `2π/ω` in τ.

use serde::{Deserialize, Serialize};

use crate::numfmt::msg_num;
use crate::range::Range;

/// The parameters of the equation, declared once: field, preset name, allowed
/// range, unit and one-line help, each with its doc. `params!(then)` calls the
/// macro `then!` with the list (an "X macro"): this module builds
/// [`DimensionlessParams`] and its accessors from it, and the preset layer its
/// `[dimensionless]` override table and keys.
macro_rules! params {
    ($then:ident) => {
        $then! {
            /// Damping ratio ζ.
            zeta "zeta" Range::closed(0.0, 10.0), "", "ζ";
            /// Helix-angle factor c = cos β_w + cos β_g.
            c "c" Range::left_open(0.0, 2.0), "", "c = cos β_w + cos β_g";
            /// Relative stiffness fluctuation k1 (first harmonic amplitude / k_m).
            k1 "k1" Range::closed(0.0, 0.99), "", "relative stiffness fluctuation";
            /// Stiffness phase φ, rad.
            phi "phi" Range::closed(-std::f64::consts::TAU, std::f64::consts::TAU), "rad", "stiffness phase";
            /// Mean load f_n = F_m / (k_m b_c).
            fn_ "fn" Range::closed(-1e3, 1e3), "", "mean load f_n";
            /// Error amplitude f_e = e_a / b_c.
            fe "fe" Range::closed(0.0, 1e3), "", "error amplitude f_e";
            /// Mesh frequency ratio ω = Ω_h / ω_n.
            omega "omega" Range::closed(1e-4, 1e3), "", "mesh frequency ratio ω";
            /// Half clearance β_b = b / b_c (≥ 0; 0 is the linear case).
            backlash "backlash" Range::closed(0.0, 1e3), "", "half clearance β_b";
        }
    };
}
pub(crate) use params;

/// [`DimensionlessParams`], its field names, ranges and accessors, from the
/// list of [`params!`].
macro_rules! declare_params {
    ($($(#[$doc:meta])* $field:ident $name:literal $range:expr, $unit:literal, $help:literal;)*) => {
        /// Parameters of the dimensionless equation (docs/model.md §6).
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct DimensionlessParams {
            $($(#[$doc])* #[serde(rename = $name)] pub $field: f64,)*
        }

        impl DimensionlessParams {
            /// Names of the fields, in the order of the `[dimensionless]` preset table.
            pub const FIELDS: [&'static str; 8] = [$($name),*];

            /// Allowed range of each field, in [`Self::FIELDS`] order (the
            /// preset's `[dimensionless]` keys use them too).
            pub const RANGES: [Range; 8] = [$($range),*];

            /// The field named `name` (one of [`Self::FIELDS`]).
            pub fn get(&self, name: &str) -> Option<f64> {
                Some(match name {
                    $($name => self.$field,)*
                    _ => return None,
                })
            }

            /// Mutable access to the field named `name`.
            pub fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
                Some(match name {
                    $($name => &mut self.$field,)*
                    _ => return None,
                })
            }
        }
    };
}
params!(declare_params);

impl DimensionlessParams {
    /// Mesh period in τ: `2π/ω`.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega
    }

    /// Allowed range of the field `name`.
    pub fn range(name: &str) -> Option<Range> {
        let i = Self::FIELDS.iter().position(|f| *f == name)?;
        Some(Self::RANGES[i])
    }

    /// Check every field is finite and inside its range.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, range) in Self::FIELDS.iter().zip(Self::RANGES) {
            let value = self.get(name).unwrap_or(f64::NAN);
            if !range.contains(value) {
                return Err(ParamError {
                    field: name,
                    value,
                    range,
                });
            }
        }
        Ok(())
    }

    /// Time-varying stiffness factor `c [1 + k1 cos(ωτ + φ)]`.
    #[inline(always)]
    pub fn stiffness(&self, tau: f64) -> f64 {
        self.c * (1.0 + self.k1 * (self.omega * tau + self.phi).cos())
    }

    /// Right-hand side forcing `f_n + f_e ω² cos(ωτ)`.
    #[inline(always)]
    pub fn forcing(&self, tau: f64) -> f64 {
        self.fn_ + self.fe * self.omega * self.omega * (self.omega * tau).cos()
    }
}

/// A dimensionless parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("dimensionless.{field} = {} is outside the allowed range {range}", shown(*value))]
pub struct ParamError {
    /// Field name.
    pub field: &'static str,
    /// Offending value.
    pub value: f64,
    /// The allowed range.
    pub range: Range,
}

/// A parameter value in a message: 6 significant digits; NaN and infinities
/// as Rust spells them (`NaN`, `inf`).
fn shown(v: f64) -> String {
    if v.is_finite() {
        msg_num(v)
    } else {
        v.to_string()
    }
}

/// The dead-zone (backlash) function f(x) with half clearance `b ≥ 0`.
#[inline(always)]
pub fn dead_zone(x: f64, b: f64) -> f64 {
    if x > b {
        x - b
    } else if x < -b {
        x + b
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_zone_is_continuous_and_odd() {
        let b = 0.7;
        for &x in &[-2.0, -0.7, -0.3, 0.0, 0.3, 0.7, 2.0] {
            assert_eq!(dead_zone(x, b), -dead_zone(-x, b));
        }
        assert_eq!(dead_zone(0.7, b), 0.0);
        assert!((dead_zone(0.7 + 1e-12, b) - 1e-12).abs() < 1e-15);
        assert_eq!(dead_zone(1.5, 0.0), 1.5);
    }
}
