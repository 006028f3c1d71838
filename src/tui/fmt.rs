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

#[cfg(test)]
mod tests {
    use super::*;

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
