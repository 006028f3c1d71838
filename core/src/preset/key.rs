//! What the registry says about one preset key: its type and range
//! ([`KeyKind`]), unit and help ([`KeySpec`]), and, for a key the explorer
//! has a slider for, the slider's label, steps and explore range
//! ([`Slider`]).

use crate::range::Range;

/// The type of a preset key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KeyKind {
    /// A float in a range.
    Float(Range),
    /// An integer in a range.
    Int(Range),
    /// One of a fixed set of words.
    Choice(&'static [&'static str]),
    /// true / false.
    Bool,
    /// Free text.
    Text,
}

/// One settable key of the schema.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeySpec {
    /// Dotted path; `*` stands for any material name.
    pub path: &'static str,
    /// Type and range.
    pub kind: KeyKind,
    /// Unit shown next to the value ("" for none).
    pub unit: &'static str,
    /// One-line help.
    pub help: &'static str,
}

impl KeySpec {
    /// Whether this spec describes the concrete dotted key `key`.
    pub fn matches(&self, key: &str) -> bool {
        let a: Vec<&str> = self.path.split('.').collect();
        let b: Vec<&str> = key.split('.').collect();
        a.len() == b.len()
            && a.iter()
                .zip(&b)
                .all(|(p, k)| (*p == "*" && !k.is_empty()) || p == k)
    }

    /// The allowed values, for messages.
    pub fn allowed(&self) -> String {
        match self.kind {
            KeyKind::Float(r) => format!("a number in {r}{}", unit_suffix(self.unit)),
            KeyKind::Int(r) => format!("an integer in {r}"),
            KeyKind::Choice(c) => format!("one of {}", c.join(", ")),
            KeyKind::Bool => "true or false".into(),
            KeyKind::Text => "a string without control or bidirectional-format characters".into(),
        }
    }

    /// The range of a numeric key.
    pub fn range(&self) -> Option<Range> {
        match self.kind {
            KeyKind::Float(r) | KeyKind::Int(r) => Some(r),
            _ => None,
        }
    }
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// How a slider steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// Add ± this much.
    Add(f64),
    /// Multiply / divide by this factor.
    Mul(f64),
}

/// One slider of the explorer: a numeric preset key with its explore range
/// and steps (declared on the key's entry in the registry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slider {
    /// Dotted preset key.
    pub key: &'static str,
    /// Short label.
    pub label: &'static str,
    /// The range drawn by the bar and swept by the bifurcation view and the
    /// map: inside the key's range (a test pushes both ends through
    /// validation), which still bounds the value.
    pub explore: (f64, f64),
    /// Fine step (h/l, ←/→).
    pub fine: Step,
    /// Coarse step (H/L, Shift+←/→, PgUp/PgDn).
    pub coarse: Step,
    /// Drawn with a bar (the main sliders); the others are one line each.
    pub primary: bool,
    /// The key's entry in the schema.
    pub spec: &'static KeySpec,
}

impl Slider {
    /// The slider's key in the schema.
    pub fn spec(&self) -> &'static KeySpec {
        self.spec
    }

    /// The key's range (the single source of truth for limits; the registry
    /// admits sliders on numeric keys only, checked when it compiles).
    pub fn range(&self) -> Range {
        self.spec
            .range()
            .unwrap_or(Range::closed(self.explore.0, self.explore.1))
    }

    /// The key's unit.
    pub fn unit(&self) -> &'static str {
        self.spec.unit
    }

    /// The key's one-line help.
    pub fn help(&self) -> &'static str {
        self.spec.help
    }
}
