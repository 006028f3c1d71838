//! Numbers as the explorer shows them: compact, and "—" for a missing or
//! non-finite value (never NaN on screen).

/// Format a number compactly ([`gearscope::numfmt::compact`]); non-finite
/// values are "—".
pub fn fmt_num(v: f64) -> String {
    gearscope::numfmt::compact(v)
}

/// Format an optional number; None is "—".
pub fn fmt_opt(v: Option<f64>) -> String {
    v.map(fmt_num).unwrap_or_else(|| "—".into())
}

/// `v` to `digits` significant digits (at least one), plain decimals for
/// magnitudes in [1e-4, 1e6), else exponent form; non-finite values are
/// "—". For estimates whose spread is larger than [`fmt_num`]'s digits.
pub fn fmt_sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let digits = digits.max(1);
    let mag = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{v:.*e}", digits - 1);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(fmt_sig(0.0904, 2), "0.090");
        assert_eq!(fmt_sig(-0.1225, 2), "-0.12");
        assert_eq!(fmt_sig(0.6712, 3), "0.671");
        assert_eq!(fmt_sig(-0.2437, 3), "-0.244");
        assert_eq!(fmt_sig(0.012393, 3), "0.0124");
        assert_eq!(fmt_sig(1510.4, 2), "1510");
        assert_eq!(fmt_sig(1.4e-5, 2), "1.4e-5");
        assert_eq!(fmt_sig(f64::NAN, 2), "—");
        assert_eq!(fmt_sig(0.0, 2), "0");
    }

    #[test]
    fn numbers_never_show_nan() {
        assert_eq!(fmt_num(f64::NAN), "—");
        assert_eq!(fmt_num(f64::INFINITY), "—");
        assert_eq!(fmt_opt(None), "—");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(0.5), "0.5");
        assert_eq!(fmt_num(0.05), "0.05");
        assert_eq!(fmt_num(1.2247), "1.225");
        assert_eq!(fmt_num(1000.0), "1000");
        assert_eq!(fmt_num(-0.1225), "-0.1225");
        assert_eq!(fmt_num(1e-5), "1e-5");
        assert_eq!(fmt_num(1.5e-5), "1.50e-5");
    }
}
