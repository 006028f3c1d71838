//! Explaining a refused preset in terms of the keys the user set: which key
//! caused a derived-quantity or cross-check refusal, and which range of that
//! key would pass.
//!
//! Conventions:
//! - The range that would pass is found by sampling the key's schema range
//!   ([`SAMPLES`] values, log-spaced when it spans more than two decades
//!   above zero) and building the model of each sample with a coarse mesh
//!   (at most [`COARSE_POSITIONS`] positions and [`COARSE_SLICES`] slices)
//!   and a small quadrature budget. The reported interval is the run of
//!   passing samples nearest to the value that was refused, each edge then
//!   refined by bisection toward its failing neighbour (to 1e-6 relative, or
//!   to adjacent integers), so it is "about" that range only within that
//!   tolerance and where passing is not one interval between the samples.

use crate::model::{Model, ModelError};
use crate::numfmt::msg_num;
use crate::preset::{KeyKind, Preset, key_spec};
use crate::stiffness::quadrature::Guard;

/// Samples of a key's range.
pub const SAMPLES: usize = 40;
/// Most halvings of the bisection that refines each edge of the range.
pub const REFINE_STEPS: usize = 24;
/// Mesh positions of the coarse check.
pub const COARSE_POSITIONS: i64 = 16;
/// Mesh slices of the coarse check.
pub const COARSE_SLICES: i64 = 4;
/// Quadrature budget of one coarse check, evaluations.
pub const COARSE_EVALUATIONS: u64 = 2_000_000;

/// Whether `preset` passes the model's checks (coarse mesh, small budget).
pub fn passes(preset: &Preset) -> bool {
    let mut p = preset.clone();
    p.mesh.positions = p.mesh.positions.min(COARSE_POSITIONS);
    p.mesh.slices = p.mesh.slices.min(COARSE_SLICES);
    let guard = Guard {
        evaluations: COARSE_EVALUATIONS,
        cancel: None,
    };
    Model::from_preset_guarded(&p, guard).is_ok()
}

/// The values sampled in the schema range of the numeric `key`.
fn samples(key: &str) -> Vec<f64> {
    let Some(spec) = key_spec(key) else {
        return Vec::new();
    };
    let (r, int) = match spec.kind {
        KeyKind::Float(r) => (r, false),
        KeyKind::Int(r) => (r, true),
        _ => return Vec::new(),
    };
    let n = SAMPLES;
    let log = r.min >= 0.0 && r.max > 0.0 && r.max / r.min.max(r.max * 1e-9) > 100.0;
    let mut out: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            if log {
                let lo = if r.min > 0.0 { r.min } else { r.max * 1e-6 };
                lo * (r.max / lo).powf(t)
            } else {
                r.min + (r.max - r.min) * t
            }
        })
        .map(|v| if int { v.round() } else { v })
        .filter(|v| r.contains(*v))
        .collect();
    out.dedup();
    out
}

/// About which range of `key` would let `preset` pass, all else equal: the
/// run of passing samples nearest to the key's current value.
pub fn passing_range(preset: &Preset, key: &str) -> Option<(f64, f64)> {
    let current = preset.get_f64(key)?;
    let mut values = samples(key);
    // The mating member's value: what a cross-check between members asks for.
    let mate = key
        .strip_prefix("driver.")
        .map(|f| format!("driven.{f}"))
        .or_else(|| key.strip_prefix("driven.").map(|f| format!("driver.{f}")));
    let mate_value = mate.and_then(|m| preset.get_f64(&m));
    values.extend(mate_value);
    // A crossed pair's helix angles are complementary.
    if key.ends_with(".helix_angle_deg") {
        values.extend(mate_value.map(|v| 90.0 - v.abs()));
    }
    values.sort_by(f64::total_cmp);
    values.dedup();
    let ok: Vec<(f64, bool)> = values
        .into_iter()
        .map(|v| {
            let mut p = preset.clone();
            (v, p.set_f64(key, v).is_ok() && passes(&p))
        })
        .collect();
    let mut runs: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<(f64, f64)> = None;
    for &(v, pass) in &ok {
        open = match (open, pass) {
            (None, true) => Some((v, v)),
            (Some((a, _)), true) => Some((a, v)),
            (Some(run), false) => {
                runs.push(run);
                None
            }
            (None, false) => None,
        };
    }
    runs.extend(open);
    let distance = |&(a, b): &(f64, f64)| {
        if current < a {
            a - current
        } else if current > b {
            current - b
        } else {
            0.0
        }
    };
    let (a, b) = runs
        .into_iter()
        .min_by(|x, y| distance(x).total_cmp(&distance(y)))?;
    // Each edge refined toward its failing neighbour sample, if there is one.
    let below = ok.iter().rev().find(|(v, _)| *v < a).map(|(v, _)| *v);
    let above = ok.iter().find(|(v, _)| *v > b).map(|(v, _)| *v);
    let edge = |sampled: f64, fail: Option<f64>, inner: f64| {
        fail.map_or(sampled, |f| {
            confirmed(preset, key, sampled, refine(preset, key, sampled, f), inner)
        })
    };
    Some((edge(a, below, b), edge(b, above, a)))
}

/// `v` to [`crate::numfmt::MESSAGE_DIGITS`] significant digits, rounded
/// toward `inner` (so the printed edge stays inside the range).
fn inward(v: f64, inner: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let digits = crate::numfmt::MESSAGE_DIGITS as i32;
    let scale = 10f64.powi(digits - 1 - v.abs().log10().floor() as i32);
    let r = if inner > v {
        (v * scale).ceil() / scale
    } else {
        (v * scale).floor() / scale
    };
    if r.is_finite() { r } else { v }
}

/// The refined edge as printed (rounded inward), checked with the full model
/// (the refinement used the coarse one): halfway back toward the sampled
/// edge until it passes, else the sampled edge.
fn confirmed(preset: &Preset, key: &str, sampled: f64, refined: f64, inner: f64) -> f64 {
    let full = |v: f64| {
        let mut p = preset.clone();
        p.set_f64(key, v).is_ok() && Model::from_preset(&p).is_ok()
    };
    let mut c = refined;
    for _ in 0..8 {
        let printed = inward(c, inner);
        if full(printed) {
            return printed;
        }
        c = sampled + 0.5 * (c - sampled);
    }
    sampled
}

/// Bisection between a passing value of `key` and a failing one: the
/// passing end after [`REFINE_STEPS`] halvings, or once the two are within
/// 1e-6 relative (integer keys: adjacent integers).
fn refine(preset: &Preset, key: &str, mut pass: f64, mut fail: f64) -> f64 {
    let int = matches!(key_spec(key).map(|k| k.kind), Some(KeyKind::Int(_)));
    let ok = |v: f64| {
        let mut p = preset.clone();
        p.set_f64(key, v).is_ok() && passes(&p)
    };
    for _ in 0..REFINE_STEPS {
        let close = if int {
            (pass - fail).abs() <= 1.0
        } else {
            (pass - fail).abs() <= 1e-6 * pass.abs().max(fail.abs()).max(1e-12)
        };
        if close {
            break;
        }
        let mid = if int {
            ((pass + fail) / 2.0).round()
        } else {
            0.5 * (pass + fail)
        };
        if mid == pass || mid == fail {
            break;
        }
        if ok(mid) {
            pass = mid;
        } else {
            fail = mid;
        }
    }
    pass
}

/// The keys a model error is about, most specific first: the derived
/// parameter's inputs, or the geometry field when it is a preset key.
pub fn keys_of(error: &ModelError) -> Vec<String> {
    match error {
        ModelError::Param { causes, .. } => causes.iter().map(|(k, _)| k.to_string()).collect(),
        ModelError::Geometry(_) => {
            // Every preset key the message names (a cross-check names two).
            let text = error.to_string();
            let mut out: Vec<String> = Vec::new();
            for word in text.split(|c: char| !(c.is_alphanumeric() || c == '.' || c == '_')) {
                let word = word.trim_end_matches('.');
                if word.contains('.') && key_spec(word).is_some() && !out.iter().any(|k| k == word)
                {
                    out.push(word.to_string());
                }
            }
            out
        }
        _ => Vec::new(),
    }
}

/// A model refusal in the user's terms. `set` are the keys the user set
/// (in order); the key blamed is the last of them the error depends on, or
/// failing that the last one set, or the error's own key. The message names
/// that key, its value and about which range of it would pass.
pub fn explain(preset: &Preset, error: &ModelError, set: &[String]) -> String {
    let about = keys_of(error);
    let blamed = set
        .iter()
        .rev()
        .find(|k| about.contains(k))
        .or_else(|| set.last())
        .or_else(|| about.first())
        .cloned();
    let Some(key) = blamed else {
        return error.to_string();
    };
    let value = preset
        .get_f64(&key)
        .map(msg_num)
        .or_else(|| {
            preset
                .get(&key)
                .map(|v| crate::numfmt::clean(&v.to_string()))
        })
        .unwrap_or_default();
    let mentioned = error.to_string().starts_with(&format!("{key} "));
    let head = if mentioned {
        error.to_string()
    } else {
        format!("{key} = {value} is refused: {error}")
    };
    // Cancelled, or out of the total work bound: the key's value is not
    // what failed (sampling it on a coarse mesh would "pass" every value).
    if error.is_cancelled() || error.is_work_bound() {
        return head;
    }
    match passing_range(preset, &key) {
        Some((a, b)) if a == b => format!("{head}; {key} = {} would pass", msg_num(a)),
        Some((a, b)) => format!(
            "{head}; {key} in about [{}, {}] would pass",
            msg_num(a),
            msg_num(b)
        ),
        None => format!("{head}; no value of {key} alone passes"),
    }
}
