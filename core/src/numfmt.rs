//! Number and text formatting shared by messages and tables: the one place
//! that decides how a number or a user's text is shown.
//!
//! Conventions:
//! - [`sig`] prints a finite number with at most `digits` significant digits,
//!   trailing zeros dropped; magnitudes outside `[1e-3, 1e5)` in exponent
//!   form (`1e-7`, `1e5`, `2.5e13`). Non-finite values are spelled `nan`, `inf`, `-inf`.
//! - [`msg_num`] is [`sig`] with [`MESSAGE_DIGITS`] = 6 digits: every number
//!   in an error message goes through it, so a 5 000-digit input prints short.
//! - [`table`] is the fixed-width style of the CLI tables (`digits`
//!   significant digits, zeros kept, "—" for non-finite values).
//! - [`escape`] makes user text safe to print on a terminal: control
//!   characters become `\n`, `\t`, `\e`, `\u{7f}`…, and long text is cut to
//!   [`MAX_ECHO`] characters with "…".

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
        fn escape_leaves_no_control_character(s in ".*") {
            let e = escape(&s);
            prop_assert!(!e.chars().any(is_unsafe), "{e:?}");
            prop_assert!(e.chars().count() <= MAX_ECHO * 8 + 1);
        }
    }
}
