//! Typed access to one key of a preset by its dotted name, and the strict
//! parsing of a `--set` value: setting one value touches one field (no
//! serialise / re-parse of the whole preset).
//!
//! Conventions:
//! - A value must be exactly one literal of the key's type: a decimal number
//!   (`1`, `-2.5`, `1e-3`; `inf`/`nan` parse and are then refused by the
//!   range check), an integer (`40`), `true`/`false`, or a word / basic string
//!   (`"yang-sun"`, `yang-sun`). Hex, octal, binary, `_` separators,
//!   comments and anything after the literal are refused.
//! - Keys of optional tables (`[stiffness]`, `[dimensionless]`) read as
//!   `None` when unset; setting them creates the entry.

use crate::gear::PairKind;
use crate::preset::{KeyKind, Preset};
use crate::stiffness::{HertzModel, LoadWidth, ToothModel, WormModel};

/// A mutable reference to the field behind one key.
pub(crate) enum Slot<'a> {
    /// A float.
    F64(&'a mut f64),
    /// An optional float (`[stiffness]`, `[dimensionless]`).
    OptF64(&'a mut Option<f64>),
    /// An integer.
    I64(&'a mut i64),
    /// A boolean.
    Bool(&'a mut bool),
    /// Free text, or a material name.
    Text(&'a mut String),
    /// `pair.kind`.
    Pair(&'a mut PairKind),
    /// `mesh.hertz`.
    Hertz(&'a mut HertzModel),
    /// `mesh.worm_model`.
    Worm(&'a mut WormModel),
    /// `mesh.load_width`.
    Width(&'a mut LoadWidth),
    /// `mesh.tooth_model`.
    Tooth(&'a mut ToothModel),
}

/// A parsed value of one key.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Literal {
    /// A number (floats and integers alike).
    Num(f64),
    /// An integer written as one.
    Int(i64),
    /// `true` / `false`.
    Bool(bool),
    /// A word or a string.
    Word(String),
}

/// The field behind `key` in `p`, if the key exists (and, for a material
/// field, the material does).
pub(crate) fn slot<'a>(p: &'a mut Preset, key: &str) -> Option<Slot<'a>> {
    use Slot::*;
    let (head, rest) = key.split_once('.').unwrap_or((key, ""));
    Some(match (head, rest) {
        ("version", "") => I64(&mut p.version),
        ("name", "") => Text(&mut p.name),
        ("description", "") => Text(&mut p.description),
        ("pair", "kind") => Pair(&mut p.pair.kind),
        ("driver", f) => member(&mut p.driver, f)?,
        ("driven", f) => member(&mut p.driven, f)?,
        ("materials", f) => {
            let (name, field) = f.split_once('.')?;
            let m = p.materials.get_mut(name)?;
            F64(match field {
                "youngs_modulus_mpa" => &mut m.youngs_modulus_mpa,
                "poisson_ratio" => &mut m.poisson_ratio,
                "density_g_cm3" => &mut m.density_g_cm3,
                _ => return None,
            })
        }
        ("tooth_form", f) => F64(match f {
            "addendum_coefficient" => &mut p.tooth_form.addendum_coefficient,
            "dedendum_coefficient" => &mut p.tooth_form.dedendum_coefficient,
            "tip_radius_coefficient" => &mut p.tooth_form.tip_radius_coefficient,
            _ => return None,
        }),
        ("inertia", "driver_kg_m2") => F64(&mut p.inertia.driver_kg_m2),
        ("inertia", "driven_kg_m2") => F64(&mut p.inertia.driven_kg_m2),
        ("inertia", "include_blanks") => Bool(&mut p.inertia.include_blanks),
        ("operating", f) => operating(p, f)?,
        ("mesh", f) => match f {
            "slices" => I64(&mut p.mesh.slices),
            "positions" => I64(&mut p.mesh.positions),
            "hertz" => Hertz(&mut p.mesh.hertz),
            "worm_model" => Worm(&mut p.mesh.worm_model),
            "load_width" => Width(&mut p.mesh.load_width),
            "tooth_model" => Tooth(&mut p.mesh.tooth_model),
            _ => return None,
        },
        ("stiffness", f) => OptF64(match f {
            "km_n_per_m" => &mut p.stiffness.km_n_per_m,
            "k1" => &mut p.stiffness.k1,
            "phi_rad" => &mut p.stiffness.phi_rad,
            _ => return None,
        }),
        ("solver", f) => solver(p, f)?,
        ("dimensionless", f) => OptF64(p.dimensionless.get_mut(f)?),
        _ => return None,
    })
}

fn member<'a>(m: &'a mut crate::gear::MemberSpec, f: &str) -> Option<Slot<'a>> {
    use Slot::*;
    Some(match f {
        "module_mm" => F64(&mut m.module_mm),
        "pressure_angle_deg" => F64(&mut m.pressure_angle_deg),
        "teeth" => I64(&mut m.teeth),
        "face_width_mm" => F64(&mut m.face_width_mm),
        "helix_angle_deg" => F64(&mut m.helix_angle_deg),
        "profile_shift" => F64(&mut m.profile_shift),
        "bore_radius_mm" => F64(&mut m.bore_radius_mm),
        "material" => Text(&mut m.material),
        _ => return None,
    })
}

fn operating<'a>(p: &'a mut Preset, f: &str) -> Option<Slot<'a>> {
    let o = &mut p.operating;
    Some(Slot::F64(match f {
        "backlash_mm" => &mut o.backlash_mm,
        "error_amplitude" => &mut o.error_amplitude,
        "speed_rpm" => &mut o.speed_rpm,
        "damping_ratio" => &mut o.damping_ratio,
        "torque_nm" => &mut o.torque_nm,
        "characteristic_length_mm" => &mut o.characteristic_length_mm,
        _ => return None,
    }))
}

fn solver<'a>(p: &'a mut Preset, f: &str) -> Option<Slot<'a>> {
    let s = &mut p.solver;
    Some(match f {
        "rtol" => Slot::F64(&mut s.rtol),
        "atol" => Slot::F64(&mut s.atol),
        "transient_periods" => Slot::I64(&mut s.transient_periods),
        "recorded_periods" => Slot::I64(&mut s.recorded_periods),
        "trace_periods" => Slot::I64(&mut s.trace_periods),
        "samples_per_period" => Slot::I64(&mut s.samples_per_period),
        "max_steps" => Slot::I64(&mut s.max_steps),
        _ => return None,
    })
}

/// The current value of a slot as TOML (None for an unset optional key).
pub(crate) fn read(s: Slot<'_>) -> Option<toml::Value> {
    use toml::Value as V;
    let word = |w: Result<toml::Value, toml::ser::Error>| w.ok();
    Some(match s {
        Slot::F64(v) => V::Float(*v),
        Slot::OptF64(v) => V::Float((*v)?),
        Slot::I64(v) => V::Integer(*v),
        Slot::Bool(v) => V::Boolean(*v),
        Slot::Text(v) => V::String(v.clone()),
        Slot::Pair(v) => word(V::try_from(*v))?,
        Slot::Hertz(v) => word(V::try_from(*v))?,
        Slot::Worm(v) => word(V::try_from(*v))?,
        Slot::Width(v) => word(V::try_from(*v))?,
        Slot::Tooth(v) => word(V::try_from(*v))?,
    })
}

/// Store a checked literal into a slot; `false` when the type does not fit.
pub(crate) fn write(s: Slot<'_>, lit: &Literal) -> bool {
    /// Store the preset word `w` into an enum slot; `false` when it is not
    /// one of the enum's words.
    fn set_word<T: serde::de::DeserializeOwned>(v: &mut T, w: &str) -> bool {
        match toml::Value::String(w.to_string()).try_into() {
            Ok(k) => {
                *v = k;
                true
            }
            Err(_) => false,
        }
    }
    match (s, lit) {
        (Slot::F64(v), Literal::Num(x)) => *v = *x,
        (Slot::OptF64(v), Literal::Num(x)) => *v = Some(*x),
        (Slot::I64(v), Literal::Int(x)) => *v = *x,
        (Slot::Bool(v), Literal::Bool(x)) => *v = *x,
        (Slot::Text(v), Literal::Word(x)) => v.clone_from(x),
        (Slot::Pair(v), Literal::Word(x)) => return set_word(v, x),
        (Slot::Hertz(v), Literal::Word(x)) => return set_word(v, x),
        (Slot::Worm(v), Literal::Word(x)) => return set_word(v, x),
        (Slot::Width(v), Literal::Word(x)) => return set_word(v, x),
        (Slot::Tooth(v), Literal::Word(x)) => return set_word(v, x),
        _ => return false,
    }
    true
}

/// Parse `raw` as exactly one literal of a key of kind `kind` (see the
/// module conventions); `None` when it is not one.
pub(crate) fn literal(kind: KeyKind, raw: &str) -> Option<Literal> {
    let raw = raw.trim();
    match kind {
        KeyKind::Float(_) => number(raw).map(Literal::Num),
        KeyKind::Int(_) => integer(raw).map(Literal::Int),
        KeyKind::Bool => match raw {
            "true" => Some(Literal::Bool(true)),
            "false" => Some(Literal::Bool(false)),
            _ => None,
        },
        KeyKind::Choice(_) | KeyKind::Text => word(raw).map(Literal::Word),
    }
}

/// A decimal float literal: sign, digits, optional fraction and exponent;
/// or `inf` / `nan` with an optional sign.
pub fn number(raw: &str) -> Option<f64> {
    let body = raw.strip_prefix(['+', '-']).unwrap_or(raw);
    if matches!(body, "inf" | "nan") {
        return raw.replace("inf", "infinity").parse().ok();
    }
    let (mantissa, exp) = match body.split_once(['e', 'E']) {
        Some((m, e)) => (m, Some(e)),
        None => (body, None),
    };
    let (int, frac) = match mantissa.split_once('.') {
        Some((i, f)) => (i, Some(f)),
        None => (mantissa, None),
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let ok = digits(int)
        && frac.is_none_or(digits)
        && exp.is_none_or(|e| digits(e.strip_prefix(['+', '-']).unwrap_or(e)));
    if ok { raw.parse().ok() } else { None }
}

/// A decimal integer literal with an optional sign.
pub fn integer(raw: &str) -> Option<i64> {
    let body = raw.strip_prefix(['+', '-']).unwrap_or(raw);
    if !body.is_empty() && body.bytes().all(|b| b.is_ascii_digit()) {
        raw.parse().ok()
    } else {
        None
    }
}

/// A bare word (no spaces, quotes, `#` or `=`), or one basic / literal TOML
/// string and nothing else.
fn word(raw: &str) -> Option<String> {
    if raw.starts_with('"') || raw.starts_with('\'') {
        let t: toml::Table = toml::from_str(&format!("v = {raw}")).ok()?;
        let ok = t.len() == 1 && !raw.contains('\n') && !raw.contains('#');
        let quote = raw.chars().next()?;
        // Exactly one string: it ends with its own closing quote.
        if !ok || !raw.ends_with(quote) {
            return None;
        }
        return t.get("v")?.as_str().map(str::to_string);
    }
    let bad = |c: char| c.is_whitespace() || c.is_control() || "\"'#=[]{},".contains(c);
    if raw.is_empty() || raw.chars().any(bad) {
        None
    } else {
        Some(raw.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn junk_is_not_a_literal() {
        for bad in [
            "0x10",
            "1_000",
            "5 # comment",
            "1\nw = 2",
            "0o7",
            "0b1",
            "1.",
            ".5",
            "",
            "1e",
            "--1",
        ] {
            assert_eq!(number(bad), None, "{bad:?}");
        }
        for (ok, v) in [("1", 1.0), ("-2.5", -2.5), ("1e-3", 1e-3), ("+4E2", 400.0)] {
            assert_eq!(number(ok), Some(v));
        }
        assert!(number("nan").unwrap().is_nan());
        assert_eq!(number("-inf"), Some(f64::NEG_INFINITY));
        assert_eq!(integer("40"), Some(40));
        for bad in ["4.0", "1_0", "0x1", "1 2", "1e3"] {
            assert_eq!(integer(bad), None, "{bad:?}");
        }
        assert_eq!(word("\"point\""), Some("point".into()));
        assert_eq!(word("point"), Some("point".into()));
        for bad in ["\"a\" # c", "\"a\"\nb = 1", "a b", "\"a\"\"b\""] {
            assert_eq!(word(bad), None, "{bad:?}");
        }
    }

    proptest! {
        #[test]
        fn shortest_float_text_round_trips(v in any::<f64>().prop_filter("finite", |v| v.is_finite())) {
            let text = format!("{v:e}");
            prop_assert_eq!(number(&text), Some(v));
            prop_assert_eq!(number(&crate::preset::number_literal(v)), Some(v));
        }

        #[test]
        fn integers_round_trip(i in any::<i64>()) {
            prop_assert_eq!(integer(&i.to_string()), Some(i));
        }

        #[test]
        fn number_never_panics(s in "\\PC{0,20}") {
            let _ = number(&s);
            let _ = integer(&s);
            let _ = word(&s);
        }
    }
}
