//! Number and text formatting: the one place that decides how a number or a
//! user's text is shown. Every number the program prints goes through one of
//! the styles below; each is one concept with its own use.
//!
//! Conventions (significant digits, exponent form, non-finite values):
//!
//! | style | used by | digits | exponent form | non-finite |
//! |---|---|---|---|---|
//! | [`sig`] | messages, TOML text | `digits` significant, trailing zeros dropped | outside `[1e-3, 1e5)` of the *rounded* value: `1e-7`, `2.5e13` | `nan`, `inf`, `-inf` |
//! | [`msg_num`] | every number in an error message | [`sig`] with [`MESSAGE_DIGITS`] = 6 | as [`sig`] | as [`sig`] |
//! | [`table`] | CLI tables | `digits` significant, zeros kept (`1.000`) | outside `[1e-3, 1e6)`: `1.234e7` | `—` |
//! | [`compact`] | the explorer's panels | 4 significant, trailing zeros dropped | outside `[1e-3, 1e5)`: 3 significant, `1.50e-5`, `1e-5` | `—` |
//! | [`prose`] | regime reasons, the reproduction report | 3 decimals in `[0.01, 10⁴)` | otherwise 3 significant: `1.23e-5` | `nan`, `inf`, `−inf` |
//! | [`report`] | the reproduction report | integers in `[1, 10⁶)` without decimals, else [`prose`] | as [`prose`] | as [`prose`] |
//! | [`fixed`] | SVG tick labels | `d` decimals, never `-0.00` | none | Rust's `NaN`, `inf` |
//! | [`tenths`] | SVG coordinates | rounded to 0.1, no trailing `.0` (integer maths: stable bytes) | none | saturates (`i64`) |
//! | [`literal`] | preset values written back (`--set`, TOML) | shortest text that reads back exactly; integral values as integers | none | as [`sig`] |
//!
//! [`prose`] and [`report`] write the minus sign as `−` (U+2212, see
//! [`true_minus`]); all others write ASCII `-`. Exponents are written without
//! `+` or leading zeros (`1e5`, `1e-5`).
//!
//! Text: [`escape`] makes user text safe to print on a terminal: control
//! characters become `\n`, `\t`, `\e`, `\u{7f}`…, and long text is cut to
//! [`MAX_ECHO`] characters with "…".

/// Significant digits of numbers in messages.
pub const MESSAGE_DIGITS: usize = 6;
/// Longest user text echoed in a message, in characters.
pub const MAX_ECHO: usize = 60;

/// `v` with at most `digits` significant digits (see the module conventions).
pub fn sig(v: f64, digits: usize) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let digits = digits.clamp(1, 17);
    // Round first: the magnitude is that of the rounded value (9.9999996 → 10).
    let e = format!("{v:.prec$e}", prec = digits - 1);
    let (mantissa, exp) = e.split_once('e').unwrap_or((&e, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-3..5).contains(&exp) {
        let decimals = (digits as i32 - 1 - exp).max(0) as usize;
        trim_zeros(format!("{v:.decimals$}"))
    } else {
        format!("{}e{exp}", trim_zeros(mantissa.to_string()))
    }
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A number for an error message: [`sig`] with [`MESSAGE_DIGITS`] digits.
pub fn msg_num(v: f64) -> String {
    sig(v, MESSAGE_DIGITS)
}

/// A number for a table: finite values with `digits` significant digits
/// (zeros kept, `1.000`), exponent form outside `[1e-3, 1e6)`; "—" otherwise.
pub fn table(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if (-3..6).contains(&mag) {
        let decimals = (digits as i32 - 1 - mag).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.prec$e}", prec = digits.saturating_sub(1))
    }
}

/// A number for a small panel: 4 significant digits, trailing zeros
/// dropped; outside `[1e-3, 1e5)` 3 significant digits in exponent form
/// (`1.50e-5`, `.00` dropped: `1e-5`); "—" for non-finite values.
pub fn compact(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.2e}").replace(".00e", "e")
    } else {
        let digits = 4 - (a.log10().floor() as i32 + 1);
        trim_zeros(format!("{v:.*}", digits.clamp(0, 6) as usize))
    }
}

/// A number in a sentence: 3 decimals in `[0.01, 10⁴)`, else 3 significant
/// digits in exponent form; minus sign `−`; non-finite `nan`, `inf`, `−inf`.
pub fn prose(v: f64) -> String {
    let a = v.abs();
    let s = if !v.is_finite() {
        sig(v, 1)
    } else if v == 0.0 {
        "0".to_string()
    } else if (0.01..1e4).contains(&a) {
        format!("{v:.3}")
    } else {
        format!("{v:.2e}")
    };
    true_minus(&s)
}

/// A number in the reproduction report: integral values in `[1, 10⁶)`
/// without decimals (`3400`), otherwise [`prose`].
pub fn report(v: f64) -> String {
    if v.fract() == 0.0 && (1.0..1e6).contains(&v.abs()) {
        return true_minus(&format!("{v:.0}"));
    }
    prose(v)
}

/// ASCII `-` replaced by the minus sign `−` (U+2212).
pub fn true_minus(s: &str) -> String {
    s.replace('-', "\u{2212}")
}

/// `v` with `d` decimals; a value that rounds to zero prints without its
/// sign (`0.00`, never `-0.00`).
pub fn fixed(v: f64, d: usize) -> String {
    let s = format!("{v:.d$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// `v` rounded to 0.1, without a trailing `.0` (`12.3`, `12`, `-0.5`).
pub fn tenths(v: f64) -> String {
    let mut s = String::new();
    push_tenths(&mut s, v);
    s
}

/// [`tenths`] appended to `out`.
pub fn push_tenths(out: &mut String, v: f64) {
    push_tenths_count(out, (v * 10.0).round() as i64);
}

/// An integer count of tenths `t` appended to `out` as a decimal (`123` →
/// `12.3`, `120` → `12`, `-5` → `-0.5`), integer maths only.
pub fn push_tenths_count(out: &mut String, t: i64) {
    use std::fmt::Write;
    if t < 0 {
        out.push('-');
    }
    let a = t.unsigned_abs();
    let _ = write!(out, "{}", a / 10);
    if a % 10 != 0 {
        let _ = write!(out, ".{}", a % 10);
    }
}

/// `v` as text that reads back exactly (TOML, `--set`): integral values
/// below 10¹⁵ as integers, others in the shortest round-tripping form;
/// non-finite as [`sig`].
pub fn literal(v: f64) -> String {
    if !v.is_finite() {
        sig(v, 1)
    } else if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

/// User text made safe for a terminal line (see the module conventions).
pub fn escape(s: &str) -> String {
    let mut out = clean(&s.chars().take(MAX_ECHO).collect::<String>());
    if s.chars().nth(MAX_ECHO).is_some() {
        out.push('…');
    }
    out
}

/// Control characters escaped, nothing cut (for messages that quote text).
pub fn clean(s: &str) -> String {
    let mut out = String::new();
    for ch in s.chars() {
        match ch {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\u{1b}' => out.push_str("\\e"),
            c if is_unsafe(c) => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// Characters that must not reach a terminal raw: control characters and
/// the invisible bidirectional / zero-width format characters that reorder
/// or hide text.
pub fn is_unsafe(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{feff}')
}

/// A raw value the user wrote, for a message: a number re-printed with
/// [`msg_num`] when it is one, otherwise the text escaped and cut.
pub fn echo(raw: &str) -> String {
    match raw.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && raw.trim().len() > MESSAGE_DIGITS + 6 => msg_num(v),
        _ => escape(raw),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn hand_values() {
        assert_eq!(sig(2138.123456789, 6), "2138.12");
        assert_eq!(sig(1e-7, 6), "1e-7");
        assert_eq!(sig(1e13, 6), "1e13");
        assert_eq!(sig(std::f64::consts::TAU, 6), "6.28319");
        assert_eq!(sig(0.5, 6), "0.5");
        assert_eq!(sig(-5.0, 6), "-5");
        assert_eq!(sig(9.9999996, 6), "10");
        assert_eq!(sig(99999.97, 6), "1e5");
        assert_eq!(sig(12345.67, 6), "12345.7");
        assert_eq!(sig(5e-324, 6), "4.94066e-324");
        assert_eq!(sig(f64::NAN, 6), "nan");
        assert_eq!(sig(f64::NEG_INFINITY, 6), "-inf");
        assert_eq!(table(1.0, 4), "1.000");
        assert_eq!(table(f64::NAN, 4), "—");
        assert_eq!(compact(1.2247), "1.225");
        assert_eq!(compact(1.5e-5), "1.50e-5");
        assert_eq!(compact(1e-5), "1e-5");
        assert_eq!(compact(f64::INFINITY), "—");
        assert_eq!(prose(-0.0614), "\u{2212}0.061");
        assert_eq!(prose(1.5e-5), "1.50e\u{2212}5");
        assert_eq!(prose(f64::NEG_INFINITY), "\u{2212}inf");
        assert_eq!(report(3400.0), "3400");
        assert_eq!(report(0.5), "0.500");
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(fixed(-0.5, 1), "-0.5");
        assert_eq!(tenths(12.34), "12.3");
        assert_eq!(tenths(12.0), "12");
        assert_eq!(tenths(-0.04), "0");
        assert_eq!(tenths(-0.46), "-0.5");
        assert_eq!(literal(3.0), "3");
        assert_eq!(literal(0.1), "0.1");
        assert_eq!(escape("a\u{1b}[2Jb\n"), "a\\e[2Jb\\n");
        assert_eq!(escape("a\u{202e}b"), "a\\u{202e}b");
        assert!(echo(&"1".repeat(5000)).chars().count() <= MAX_ECHO + 1);
        assert_eq!(echo("123456.78901234567"), "1.23457e5");
    }

    proptest! {
        #[test]
        fn sig_is_short_and_close(v in any::<f64>().prop_filter("finite", |v| v.is_finite())) {
            let s = sig(v, 6);
            prop_assert!(s.len() <= 14, "{s}");
            let back: f64 = s.parse().unwrap();
            let tol = 5e-6 * v.abs().max(f64::MIN_POSITIVE);
            prop_assert!((back - v).abs() <= tol, "{v} -> {s}");
        }

        #[test]
        fn table_and_compact_read_back(v in any::<f64>().prop_filter("finite", |v| v.is_finite())) {
            let t: f64 = table(v, 4).parse().unwrap();
            prop_assert!((t - v).abs() <= 5e-4 * v.abs(), "{v} -> {t}");
            let c = compact(v);
            let back: f64 = c.parse().unwrap();
            // 4 digits in range (5e-4 relative), 3 in exponent form (5e-3).
            prop_assert!((back - v).abs() <= 5e-3 * v.abs(), "{v} -> {c}");
            prop_assert!(c.len() <= 10, "{c}");
        }

        #[test]
        fn prose_and_report_read_back(v in any::<f64>().prop_filter("finite", |v| v.is_finite())) {
            for s in [prose(v), report(v)] {
                prop_assert!(!s.contains('-'), "{s}");
                let back: f64 = s.replace('\u{2212}', "-").parse().unwrap();
                let tol = if (0.01..1e4).contains(&v.abs()) { 5e-4 } else { 5e-3 * v.abs() };
                prop_assert!((back - v).abs() <= tol, "{v} -> {s}");
            }
        }

        #[test]
        fn literal_round_trips_exactly(v in any::<f64>()) {
            let s = literal(v);
            if v.is_finite() {
                let back: f64 = s.parse().unwrap();
                prop_assert_eq!(back.to_bits(), if v == 0.0 { 0.0f64.to_bits() } else { v.to_bits() }, "{}", s);
            } else {
                prop_assert_eq!(s, sig(v, 6));
            }
        }

        #[test]
        fn fixed_and_tenths_are_the_rounded_value(v in -1e9f64..1e9, d in 0usize..6) {
            let f = fixed(v, d);
            let back: f64 = f.parse().unwrap();
            prop_assert!(back != 0.0 || !f.starts_with('-'), "{f}");
            // Half a unit of the last digit, plus the spacing of f64 at |v|
            // (the printed decimal is itself rounded when parsed back).
            let ulp = 4.0 * f64::EPSILON * v.abs();
            prop_assert!((back - v).abs() <= 0.5 * 10f64.powi(-(d as i32)) * (1.0 + 1e-9) + ulp, "{v} -> {f}");
            let t = tenths(v);
            prop_assert!(!t.ends_with(".0"), "{t}");
            let back: f64 = t.parse().unwrap();
            prop_assert_eq!(back, (v * 10.0).round() / 10.0);
        }

        #[test]
        fn escape_leaves_no_control_character(s in ".*") {
            let e = escape(&s);
            prop_assert!(!e.chars().any(is_unsafe), "{e:?}");
            prop_assert!(e.chars().count() <= MAX_ECHO * 8 + 1);
        }
    }
}
