//! Ticks: 1-2-5 steps on linear axes, decades (with unlabelled minor ticks)
//! on a log axis, and their labels.

use super::*;
use crate::numfmt::fixed;

/// Ticks at 1-2-5 steps inside `[lo, hi]`, aiming at about `target` intervals
/// (at least 1). The step is `{1, 2, 5} × 10^e`; each tick is computed as an
/// integer multiple so that e.g. 0.6 is the double nearest 0.6. A zero-width
/// range gives the single value; a non-finite one gives nothing.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    match nice_step(lo, hi, target) {
        Some((k0, k1, m, e)) => (k0..=k1).map(|k| step_value(k * m, e)).collect(),
        None if lo.is_finite() && lo == hi => vec![lo],
        None => Vec::new(),
    }
}

/// `(first multiple, last multiple, mantissa 1|2|5, exponent)`.
pub(super) fn nice_step(lo: f64, hi: f64, target: usize) -> Option<(i64, i64, i64, i32)> {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return None;
    }
    let raw = span / target.max(1) as f64;
    let mut e = raw.log10().floor() as i32;
    let f = raw / 10f64.powi(e);
    let m = if f <= 1.0 + 1e-9 {
        1
    } else if f <= 2.0 + 1e-9 {
        2
    } else if f <= 5.0 + 1e-9 {
        5
    } else {
        e += 1;
        1
    };
    let step = m as f64 * 10f64.powi(e);
    let k0 = (lo / step - 1e-9).ceil();
    let k1 = (hi / step + 1e-9).floor();
    if !(k0.is_finite() && k1.is_finite()) || k1 - k0 > 1000.0 || k1 < k0 {
        return None;
    }
    Some((k0 as i64, k1 as i64, m, e))
}

/// `n × 10^e`, correctly rounded for |e| ≤ 22.
pub(super) fn step_value(n: i64, e: i32) -> f64 {
    if e >= 0 {
        n as f64 * 10f64.powi(e)
    } else {
        n as f64 / 10f64.powi(-e)
    }
}

/// Decade exponents `k` (ticks at `10^k`) covering `[lo_exp, hi_exp]`, every
/// `stride`-th decade so that there are at most `max_ticks` of them.
pub fn log_ticks(lo_exp: i32, hi_exp: i32, max_ticks: usize) -> Vec<i32> {
    let (lo, hi) = (lo_exp.min(hi_exp), lo_exp.max(hi_exp));
    let n = (hi - lo) as usize + 1;
    let stride = n.div_ceil(max_ticks.max(1)).max(1) as i32;
    (lo..=hi).filter(|k| k.rem_euclid(stride) == 0).collect()
}

/// Tick labels for linear ticks with step `m × 10^e`: fixed-point with just
/// enough decimals, or scientific (`1.5e-5`) for very small steps or large
/// values. Never prints `-0`.
pub(super) fn linear_labels(ticks: &[f64], e: i32) -> Vec<String> {
    let max_abs = ticks.iter().fold(0.0f64, |a, t| a.max(t.abs()));
    if e >= -4 && max_abs < 1e6 {
        let d = (-e).max(0) as usize;
        ticks.iter().map(|&t| fixed(t, d)).collect()
    } else {
        let big = max_abs.log10().floor() as i32;
        let d = (big - e).clamp(0, 15) as usize;
        ticks
            .iter()
            .map(|&t| {
                if t == 0.0 {
                    "0".to_string()
                } else {
                    let mant = t / 10f64.powi(big);
                    format!("{}e{}", fixed(mant, d), big)
                }
            })
            .collect()
    }
}

/// Tick labels and positions for one axis.
pub(super) struct Ticks {
    /// (pixel, label) of labelled ticks.
    pub(super) major: Vec<(f64, TickLabel)>,
    /// Pixels of unlabelled minor ticks.
    pub(super) minor: Vec<f64>,
}

pub(super) enum TickLabel {
    Plain(String),
    /// `10^k`.
    Power(i32),
}

impl TickLabel {
    pub(super) fn width(&self) -> f64 {
        match self {
            TickLabel::Plain(s) => text_width(s, TICK_FONT),
            TickLabel::Power(k) => {
                text_width("10", TICK_FONT) + text_width(&k.to_string(), TICK_FONT * 0.8)
            }
        }
    }
}

/// Linear ticks with about one label per `min_spacing` px, fewer if labels
/// would overlap (`horizontal`: compare label widths with the spacing).
pub(super) fn linear_ticks(axis: &Axis, min_spacing: f64, horizontal: bool) -> Ticks {
    let len = (axis.p_hi - axis.p_lo).abs();
    let wanted = ((len / min_spacing).floor() as usize).clamp(1, 12);
    // (target, values, labels) for every target whose labels fit.
    let fitting = (1..=24).filter_map(|target| {
        let (k0, k1, m, e) = nice_step(axis.lo, axis.hi, target)?;
        let vals: Vec<f64> = (k0..=k1).map(|k| step_value(k * m, e)).collect();
        let labels = linear_labels(&vals, e);
        let step_px = len * step_value(m, e) / (axis.hi - axis.lo);
        let widest = labels
            .iter()
            .map(|l| text_width(l, TICK_FONT))
            .fold(0.0, f64::max);
        let needed = if horizontal {
            widest + 8.0
        } else {
            TICK_FONT * 1.6
        };
        (step_px >= needed || target == 1).then_some((target, vals, labels))
    });
    // The densest fitting choice up to `wanted`, but at least 3 ticks when a
    // fitting denser choice has them.
    let mut chosen: Option<(usize, Vec<f64>, Vec<String>)> = None;
    for c in fitting {
        let take = c.0 <= wanted
            || chosen
                .as_ref()
                .is_some_and(|(_, v, _)| v.len() < 3 && c.1.len() > v.len());
        if take {
            chosen = Some(c);
        }
    }
    let major = chosen
        .map(|(_, vals, labels)| {
            vals.iter()
                .zip(labels)
                .filter_map(|(&v, l)| axis.px(v).map(|p| (p, TickLabel::Plain(l))))
                .collect()
        })
        .unwrap_or_default();
    Ticks {
        major,
        minor: Vec::new(),
    }
}

/// Decade ticks for a log axis (`axis.lo/hi` are whole exponents).
pub(super) fn decade_ticks(axis: &Axis) -> Ticks {
    let len = (axis.p_hi - axis.p_lo).abs();
    let lo = axis.lo.round() as i32;
    let hi = axis.hi.round() as i32;
    let max_ticks = ((len / (TICK_FONT * 1.8)).floor() as usize).max(2);
    let ks = log_ticks(lo, hi, max_ticks);
    let major = ks
        .iter()
        .filter_map(|&k| axis.px(10f64.powi(k)).map(|p| (p, TickLabel::Power(k))))
        .collect();
    let decade_px = len / f64::from((hi - lo).max(1));
    let mut minor = Vec::new();
    if decade_px >= 24.0 {
        for k in lo..hi {
            for j in 2..=9 {
                if let Some(p) = axis.px(f64::from(j) * 10f64.powi(k)) {
                    minor.push(p);
                }
            }
        }
    }
    Ticks { major, minor }
}
