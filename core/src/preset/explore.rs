//! A preset's `[explore]` table (what the explorer opens on: the focused
//! slider, the view, its ranges and steps, a "what to look for" text) and its
//! `[expect]` table (what the preset claims to show: regime, period, impact
//! class, chaos thresholds, hysteresis), both optional, and their
//! validation against the key registry.
//!
//! Conventions: ranges are `[from, to]` with `from < to`, in the focused
//! key's own unit (the registry's), both ends inside the key's allowed range;
//! `steps` counts the swept values (ends included); λ1 is per unit τ as in
//! [`crate::analysis::regime`].

use serde::{Deserialize, Serialize};

use crate::analysis::{ImpactClass, RegimeKind};
use crate::numfmt::msg_num;
use crate::orbit::shooting::MAX_PERIOD;
use crate::sweep_axis::{Direction, MAX_AXIS, MAX_STEPS};

use super::error::PresetError;
use super::key::Slider;

/// The explorer's views a preset or a lesson step can open on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum View {
    /// Time trace, Poincaré section and spectrum.
    Trace,
    /// Time trace with the phase plane (x, x′) and the flank lines x = ±β.
    Phase,
    /// Brute-force bifurcation diagram over `range`.
    Bifurcation,
    /// The bifurcation view with the continuation of a `period` orbit drawn over it.
    Continuation,
    /// Regime map over `range` × `y_range`.
    Map,
}

/// Preset spellings of [`View`].
pub const VIEW_NAMES: &[&str] = &["trace", "phase", "bifurcation", "continuation", "map"];

impl View {
    /// The preset spelling (one of [`VIEW_NAMES`]).
    pub fn as_str(self) -> &'static str {
        match self {
            View::Trace => "trace",
            View::Phase => "phase",
            View::Bifurcation => "bifurcation",
            View::Continuation => "continuation",
            View::Map => "map",
        }
    }

    /// Whether the view sweeps the focused key (and so uses `steps`).
    pub fn sweeps(self) -> bool {
        matches!(self, View::Bifurcation | View::Continuation | View::Map)
    }
}

/// `[explore]`: what the explorer opens on. Every field is optional; an
/// unset field keeps the explorer's default (the slider's explore range,
/// the trace view, …).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Explore {
    /// The focused slider's key (a key with a slider, `preset::sliders()`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub focus: Option<String>,
    /// The view.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<View>,
    /// `[from, to]` of the focused key: the sweep range of the bifurcation,
    /// continuation and map views, the slider's range in the others.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// Number of swept values of the focused key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<i64>,
    /// Sweep direction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Direction>,
    /// Period of the orbit the continuation view follows (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<i64>,
    /// The map's second key (a key with a slider, not the focused one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<String>,
    /// `[from, to]` of `y`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y_range: Option<[f64; 2]>,
    /// Number of values of `y`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y_steps: Option<i64>,
    /// What to look for: a paragraph for the info panel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub look_for: Option<String>,
}

/// `[expect]`: what the preset claims to show at its own values, checked by
/// `gearscope presets check` against its simulation.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expect {
    /// The regime label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regime: Option<RegimeKind>,
    /// The period (only with `regime = "periodic"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<i64>,
    /// The impact class.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact: Option<ImpactClass>,
    /// λ1 (per unit τ) must be at least this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lambda1_min: Option<f64>,
    /// The 0–1 test's K must be at least this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_min: Option<f64>,
    /// The up and down sweeps of the `[explore]` focus over its range differ
    /// (coexisting branches: a jump).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hysteresis: Option<bool>,
}

impl Explore {
    /// Whether no field is set.
    pub fn is_empty(&self) -> bool {
        *self == Explore::default()
    }

    /// Check every field against the registry; `table` prefixes the keys in
    /// messages (`explore` in a preset, nothing in a lesson's step).
    pub fn validate(&self, table: &str, sliders: &[Slider]) -> Result<(), PresetError> {
        let err = |field: &str, value: String, allowed: String| PresetError::Value {
            origin: String::new(),
            line: None,
            key: if table.is_empty() {
                field.to_string()
            } else {
                format!("{table}.{field}")
            },
            value,
            allowed,
        };
        let slider_keys = || sliders.iter().map(|s| s.key).collect::<Vec<_>>().join(", ");
        for (field, key) in [("focus", &self.focus), ("y", &self.y)] {
            if let Some(k) = key
                && !sliders.iter().any(|s| s.key == k)
            {
                let allowed = format!("a key with a slider ({})", slider_keys());
                return Err(err(
                    field,
                    format!("\"{}\"", crate::numfmt::escape(k)),
                    allowed,
                ));
            }
        }
        let is_map = self.view == Some(View::Map);
        let max_steps = if is_map {
            MAX_AXIS as i64
        } else {
            MAX_STEPS as i64
        };
        check_axis(
            &err,
            sliders,
            ("range", "steps"),
            self.focus.as_deref(),
            self.range,
            self.steps,
            max_steps,
        )?;
        check_axis(
            &err,
            sliders,
            ("y_range", "y_steps"),
            self.y.as_deref(),
            self.y_range,
            self.y_steps,
            MAX_AXIS as i64,
        )?;
        if let (Some(range), None) = (self.range, &self.focus) {
            return Err(err(
                "range",
                fmt_range(range),
                "a range together with `focus`".into(),
            ));
        }
        if let (Some(y), Some(f)) = (&self.y, &self.focus)
            && y == f
        {
            return Err(err(
                "y",
                format!("\"{}\"", crate::numfmt::escape(y)),
                "a key other than `focus`".into(),
            ));
        }
        if (self.y.is_some() || self.y_range.is_some()) && !is_map {
            return Err(err(
                "y",
                format!("{:?}", self.y.as_deref().unwrap_or("")),
                "only with view = \"map\"".into(),
            ));
        }
        if let (Some(range), None) = (self.y_range, &self.y) {
            return Err(err(
                "y_range",
                fmt_range(range),
                "a range together with `y`".into(),
            ));
        }
        if let Some(p) = self.period
            && !(1..=MAX_PERIOD as i64).contains(&p)
        {
            return Err(err(
                "period",
                p.to_string(),
                format!("an integer in [1, {MAX_PERIOD}]"),
            ));
        }
        if let Some(t) = &self.look_for
            && t.chars().any(|c| crate::numfmt::is_unsafe(c) && c != '\n')
        {
            return Err(err(
                "look_for",
                "text with control characters".into(),
                "plain text".into(),
            ));
        }
        Ok(())
    }
}

/// One axis: `range` inside the key's range with from < to, `steps` in
/// [2, max].
fn check_axis(
    err: &impl Fn(&str, String, String) -> PresetError,
    sliders: &[Slider],
    (range_field, steps_field): (&str, &str),
    key: Option<&str>,
    range: Option<[f64; 2]>,
    steps: Option<i64>,
    max_steps: i64,
) -> Result<(), PresetError> {
    if let Some(n) = steps
        && !(2..=max_steps).contains(&n)
    {
        return Err(err(
            steps_field,
            n.to_string(),
            format!("an integer in [2, {max_steps}]"),
        ));
    }
    let (Some(key), Some([a, b])) = (key, range) else {
        return Ok(());
    };
    let slider = sliders
        .iter()
        .find(|s| s.key == key)
        .expect("checked above");
    let allowed = slider.range();
    let unit = match slider.unit() {
        "" => String::new(),
        u => format!(" {u}"),
    };
    if !(allowed.contains(a) && allowed.contains(b) && a < b) {
        return Err(err(
            range_field,
            fmt_range([a, b]),
            format!("[from, to] with from < to, both in {key}'s range {allowed}{unit}"),
        ));
    }
    Ok(())
}

fn fmt_range([a, b]: [f64; 2]) -> String {
    format!("[{}, {}]", msg_num(a), msg_num(b))
}

impl Expect {
    /// Whether no field is set.
    pub fn is_empty(&self) -> bool {
        *self == Expect::default()
    }

    /// Check the fields' consistency; `explore` is the preset's `[explore]`
    /// (hysteresis sweeps its focus over its range).
    pub fn validate(&self, explore: &Explore) -> Result<(), PresetError> {
        let err = |field: &str, value: String, allowed: &str| PresetError::Value {
            origin: String::new(),
            line: None,
            key: format!("expect.{field}"),
            value,
            allowed: allowed.into(),
        };
        if let Some(p) = self.period {
            if !(1..=MAX_PERIOD as i64).contains(&p) {
                return Err(err(
                    "period",
                    p.to_string(),
                    &format!("an integer in [1, {MAX_PERIOD}]"),
                ));
            }
            if self.regime != Some(RegimeKind::Periodic) {
                return Err(err(
                    "period",
                    p.to_string(),
                    "a period only with regime = \"periodic\"",
                ));
            }
        }
        for (field, v) in [("lambda1_min", self.lambda1_min), ("k_min", self.k_min)] {
            if let Some(v) = v
                && !v.is_finite()
            {
                return Err(err(field, msg_num(v), "a finite number"));
            }
        }
        if self.hysteresis == Some(true) && (explore.focus.is_none() || explore.range.is_none()) {
            return Err(err(
                "hysteresis",
                "true".into(),
                "an [explore] table with `focus` and `range` (the swept range)",
            ));
        }
        Ok(())
    }
}
