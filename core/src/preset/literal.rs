//! The strict parsing of a `--set` value: exactly one literal of the key's
//! type.
//!
//! Conventions:
//! - A value must be exactly one literal of the key's type: a decimal number
//!   (`1`, `-2.5`, `1e-3`; `inf`/`nan` parse and are then refused by the
//!   range check), an integer (`40`), `true`/`false`, or a word / basic string
//!   (`"yang-sun"`, `yang-sun`). Hex, octal, binary, `_` separators,
//!   comments and anything after the literal are refused.

use super::key::KeyKind;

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
            prop_assert_eq!(number(&crate::numfmt::literal(v)), Some(v));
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
