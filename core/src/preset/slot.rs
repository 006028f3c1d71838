//! The field behind one key, as a typed mutable reference ([`Slot`]):
//! reading it as TOML and storing a checked literal into it, so that setting
//! one value touches one field (no serialise / re-parse of the whole preset).
//! The registry ([`super::registry`]) gives each key its slot.

use crate::gear::PairKind;
use crate::stiffness::{HertzModel, LoadWidth, ToothModel, WormModel};

use super::literal::Literal;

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

/// A field of each type a key can have is a slot of that type.
macro_rules! slot_from {
    ($($t:ty => $variant:ident),* $(,)?) => {
        $(impl<'a> From<&'a mut $t> for Slot<'a> {
            fn from(v: &'a mut $t) -> Self {
                Slot::$variant(v)
            }
        })*
    };
}
slot_from! {
    f64 => F64,
    Option<f64> => OptF64,
    i64 => I64,
    bool => Bool,
    String => Text,
    PairKind => Pair,
    HertzModel => Hertz,
    WormModel => Worm,
    LoadWidth => Width,
    ToothModel => Tooth,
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
