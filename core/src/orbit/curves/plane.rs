//! The parameter plane of a curve computation: two preset keys `x`, `y`
//! over a rectangle, scaled to `(s_x, s_y) ∈ [0, 1]²`, and the equation at
//! a point of it; the checks of a request before any work.
//!
//! Conventions: `s_x = (x − x_lo)/(x_hi − x_lo)`, likewise `s_y`, with
//! `x_lo < x_hi` the sorted range (so arclength means the same along both
//! axes). Both keys are continuable ([`crate::orbit::family`]): real-valued
//! keys of the equation, not overridden by the preset's `[dimensionless]`
//! table, and not two keys that set one parameter.

use crate::dimensionless::DimensionlessParams;
use crate::orbit::family::{FamilyError, PresetFamily, shared_parameter};
use crate::preset::Preset;

use super::CurveError;

/// Two keys over a rectangle.
#[derive(Debug, Clone)]
pub struct Plane {
    x: PresetFamily,
    y: String,
    /// `[x_lo, x_hi]`.
    pub xr: [f64; 2],
    /// `[y_lo, y_hi]`.
    pub yr: [f64; 2],
}

/// `[lo, hi]` of a range given in either order, refused when empty or not finite.
fn sorted(flag: &'static str, key: &str, r: [f64; 2]) -> Result<[f64; 2], CurveError> {
    if !(r[0].is_finite() && r[1].is_finite()) || r[0] == r[1] {
        return Err(CurveError::EmptyRange {
            flag,
            key: key.to_string(),
            from: r[0],
            to: r[1],
        });
    }
    Ok([r[0].min(r[1]), r[0].max(r[1])])
}

impl Plane {
    /// The plane of `x` over `xr` and `y` over `yr` on `preset`, checked:
    /// the keys (continuable, not overridden, different, independent), the
    /// ranges (finite, not empty, inside each key's range).
    pub fn new(
        preset: &Preset,
        x: &str,
        xr: [f64; 2],
        y: &str,
        yr: [f64; 2],
    ) -> Result<Self, CurveError> {
        let key_err =
            |flag: &'static str| move |source: FamilyError| CurveError::Key { flag, source };
        let fx = PresetFamily::new(preset, x).map_err(key_err("--x"))?;
        let fy = PresetFamily::new(preset, y).map_err(key_err("--y"))?;
        if x == y {
            return Err(CurveError::SameKey { key: x.to_string() });
        }
        if let Some(parameter) = shared_parameter(x, y) {
            return Err(CurveError::SameParameter {
                x: x.to_string(),
                y: y.to_string(),
                parameter,
            });
        }
        let xr = sorted("--x-range", x, xr)?;
        let yr = sorted("--y-range", y, yr)?;
        for (flag, fam, r) in [("--x-range", &fx, xr), ("--y-range", &fy, yr)] {
            for v in r {
                fam.check_range(v).map_err(key_err(flag))?;
            }
        }
        Ok(Plane {
            x: fx,
            y: y.to_string(),
            xr,
            yr,
        })
    }

    /// The x key.
    pub fn x_key(&self) -> &str {
        self.x.key()
    }

    /// The y key.
    pub fn y_key(&self) -> &str {
        &self.y
    }

    /// `(x, y)` at the scaled point `(s_x, s_y)`.
    pub fn values(&self, s: [f64; 2]) -> [f64; 2] {
        [
            self.xr[0] + (self.xr[1] - self.xr[0]) * s[0],
            self.yr[0] + (self.yr[1] - self.yr[0]) * s[1],
        ]
    }

    /// The scaled point of `(x, y)`.
    pub fn scaled(&self, v: [f64; 2]) -> [f64; 2] {
        [
            (v[0] - self.xr[0]) / (self.xr[1] - self.xr[0]),
            (v[1] - self.yr[0]) / (self.yr[1] - self.yr[0]),
        ]
    }

    /// The family of x at the value `y` (for the one-parameter seeds).
    pub fn x_family_at(&self, y: f64) -> Result<PresetFamily, FamilyError> {
        self.x.rebased(&self.y, y)
    }

    /// The parameters of the equation at the scaled point `s`.
    pub fn params(&self, s: [f64; 2]) -> Result<DimensionlessParams, FamilyError> {
        let [x, y] = self.values(s);
        self.x_family_at(y)?.params(x)
    }
}
