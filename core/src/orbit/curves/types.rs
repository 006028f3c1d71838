//! The request and the errors of a curve computation, shared by the
//! driver ([`super`]) and its parts (seeds, extended systems, tracing,
//! codimension two), so that none of them depends on the driver.
//!
//! Conventions: ranges in the keys' own values (either order); `ds_max` in
//! scaled arclength of the plane `(s_x, s_y) ∈ [0, 1]²` ([`super::plane`]).

use serde::Serialize;

use crate::orbit::continuation::SpecialKind;
use crate::orbit::family::FamilyError;

/// What to compute.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveSpec {
    /// The x key.
    pub x: String,
    /// Its range (either order).
    pub x_range: [f64; 2],
    /// The y key.
    pub y: String,
    /// Its range.
    pub y_range: [f64; 2],
    /// The kinds of curves (LP, PD, NS, GR).
    pub kinds: Vec<SpecialKind>,
    /// Number of seed lines.
    pub seeds: usize,
    /// Longest period of a curve's orbit.
    pub max_period: usize,
    /// Most points per curve.
    pub max_points: usize,
    /// Largest step in scaled arclength.
    pub ds_max: f64,
}

impl CurveSpec {
    /// The default settings for the keys and ranges.
    pub fn new(x: &str, x_range: [f64; 2], y: &str, y_range: [f64; 2]) -> Self {
        CurveSpec {
            x: x.to_string(),
            x_range,
            y: y.to_string(),
            y_range,
            kinds: vec![
                SpecialKind::Fold,
                SpecialKind::PeriodDoubling,
                SpecialKind::Grazing,
            ],
            seeds: 3,
            max_period: 8,
            max_points: 400,
            ds_max: 0.03,
        }
    }
}

/// Why curves could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// A key the family refuses (unknown, not continuable, overridden, out of range).
    #[error("{flag}: {source}")]
    Key {
        /// The flag that named it.
        flag: &'static str,
        /// Why.
        #[source]
        source: FamilyError,
    },
    /// Both axes on one key.
    #[error("--x and --y are both {key}: choose two different keys")]
    SameKey {
        /// Key.
        key: String,
    },
    /// Two keys that set one parameter.
    #[error(
        "--x {x} and --y {y} both set the dimensionless parameter {parameter} (dimensionless.{parameter} overrides the value the other key derives): choose two independent keys"
    )]
    SameParameter {
        /// x key.
        x: String,
        /// y key.
        y: String,
        /// The parameter.
        parameter: &'static str,
    },
    /// An empty or non-finite range.
    #[error("{flag} {from}:{to} for {key} is empty: expected two different finite values")]
    EmptyRange {
        /// Flag.
        flag: &'static str,
        /// Key.
        key: String,
        /// First bound.
        from: f64,
        /// Second bound.
        to: f64,
    },
    /// A setting outside its range.
    #[error("{flag} = {value} is not allowed: expected {allowed}")]
    Setting {
        /// Flag.
        flag: &'static str,
        /// Value given.
        value: String,
        /// Allowed values.
        allowed: String,
    },
    /// No kind asked for.
    #[error("--kinds is empty: expected some of pd, lp, ns, grazing")]
    NoKinds,
    /// Cancelled.
    #[error("cancelled")]
    Cancelled,
}
