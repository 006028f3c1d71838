//! Loading a lesson's step: its preset (a file beside the lesson, a built-in,
//! or a saved preset), the step's `set` overrides on top, and the step's
//! view merged over the preset's own `[explore]` ([`Lesson::load_step`]).
//!
//! Merge rule: each `[explore]` field the step sets wins; when the step
//! focuses another key than the preset, the preset's range and steps (for
//! its own key) are dropped, and likewise for the map's `y`.

use std::path::Path;

use crate::catalog::Source;
use crate::numfmt::literal as number_literal_of;
use crate::preset::{Explore, Preset, PresetError};

use super::error::LessonError;
use super::schema::{Lesson, Step};

/// A step ready to show: the preset to open (its `[explore]` is the merged
/// view) and the text.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedStep {
    /// 1-based step number.
    pub number: usize,
    /// Steps in the lesson.
    pub count: usize,
    /// The step's title.
    pub title: String,
    /// What to look for.
    pub text: String,
    /// The preset with the step's overrides and view.
    pub preset: Preset,
    /// Where the preset came from.
    pub source: Source,
}

impl Lesson {
    /// Step `number` (1-based), with `presets_dir` the saved presets' folder.
    pub fn load_step(
        &self,
        number: usize,
        presets_dir: Option<&Path>,
    ) -> Result<LoadedStep, LessonError> {
        let step = number
            .checked_sub(1)
            .and_then(|i| self.steps.get(i))
            .ok_or_else(|| LessonError::NoStep {
                origin: self.origin.clone(),
                step: number,
                count: self.steps.len(),
            })?;
        let in_step = |source: PresetError| LessonError::Step {
            origin: self.origin.clone(),
            step: number,
            source: Box::new(source),
        };
        let source = self
            .preset_source(&step.preset, presets_dir)
            .map_err(in_step)?;
        let mut preset = Preset::open(&source).map_err(in_step)?;
        apply(step, &mut preset).map_err(in_step)?;
        Ok(LoadedStep {
            number,
            count: self.steps.len(),
            title: step.title.clone(),
            text: if step.text.is_empty() {
                preset.explore.look_for.clone().unwrap_or_default()
            } else {
                step.text.clone()
            },
            preset,
            source,
        })
    }

    /// Every step loaded (the check that a lesson opens end to end).
    pub fn load_all(&self, presets_dir: Option<&Path>) -> Result<Vec<LoadedStep>, LessonError> {
        (1..=self.steps.len())
            .map(|n| self.load_step(n, presets_dir))
            .collect()
    }

    /// Where a step's `preset` is: a file beside the lesson, a built-in, or
    /// a saved preset.
    fn preset_source(&self, spec: &str, presets_dir: Option<&Path>) -> Result<Source, PresetError> {
        let beside = self.base_dir.as_ref().map(|d| d.join(spec));
        if let Some(p) = beside.filter(|p| p.is_file()) {
            return Ok(Source::File(p));
        }
        if Preset::builtin_text(spec).is_some() {
            return Ok(Source::Builtin(spec.into()));
        }
        if let Some(p) = presets_dir
            .map(|d| d.join(format!("{spec}.toml")))
            .filter(|p| p.is_file())
        {
            return Ok(Source::File(p));
        }
        let names: Vec<String> = crate::catalog::presets(presets_dir)
            .into_iter()
            .map(|e| e.name)
            .collect();
        Err(PresetError::UnknownPreset {
            name: crate::numfmt::escape(spec),
            available: names.join(", "),
        })
    }
}

/// The step's overrides and view on `preset`.
fn apply(step: &Step, preset: &mut Preset) -> Result<(), PresetError> {
    for (key, value) in &step.set {
        let raw = match value {
            toml::Value::Float(f) => number_literal_of(*f),
            toml::Value::Integer(i) => i.to_string(),
            toml::Value::Boolean(b) => b.to_string(),
            toml::Value::String(s) => s.clone(),
            other => other.to_string(),
        };
        preset.set(key, &raw)?;
    }
    let explore = merge(&preset.explore, &step.explore);
    // The preset's claims hold at its own values and view only.
    if !step.set.is_empty() || explore.focus != preset.explore.focus {
        preset.expect = crate::preset::Expect::default();
    }
    preset.explore = explore;
    preset.validate()
}

/// `over`'s fields over `base`'s (see the module's merge rule).
fn merge(base: &Explore, over: &Explore) -> Explore {
    let mut out = base.clone();
    if over.focus.is_some() && over.focus != base.focus {
        out.range = None;
        out.steps = None;
    }
    if over.y.is_some() && over.y != base.y {
        out.y_range = None;
        out.y_steps = None;
    }
    macro_rules! take {
        ($($f:ident),*) => {$(if over.$f.is_some() { out.$f = over.$f.clone(); })*};
    }
    take!(
        focus, view, range, steps, direction, period, y, y_range, y_steps, look_for
    );
    if out.view.is_some_and(|v| v != crate::preset::View::Map) {
        out.y = None;
        out.y_range = None;
        out.y_steps = None;
    }
    out
}
