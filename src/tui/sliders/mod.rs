//! The parameters feature: the sliders (numeric preset keys with their
//! explore ranges and steps), moving one within its schema range, and the
//! slider panel ([`panel`]). The schema (`gearscope::preset::key_spec`) is
//! the single source of truth for limits, units and help.

pub mod panel;

use gearscope::preset::{KeyKind, Preset, Range, key_spec};

use super::fmt::fmt_num;
use super::note::{self, Note};

/// How a slider steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// Add ± this much.
    Add(f64),
    /// Multiply / divide by this factor.
    Mul(f64),
}

/// One slider: a numeric preset key with its explore range and steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliderDef {
    /// Dotted preset key.
    pub key: &'static str,
    /// Short label.
    pub label: &'static str,
    /// The range drawn by the bar and swept by the bifurcation view (inside
    /// the schema range, which still bounds the value).
    pub explore: (f64, f64),
    /// Fine step (h/l, ←/→).
    pub fine: Step,
    /// Coarse step (H/L, Shift+←/→, PgUp/PgDn).
    pub coarse: Step,
    /// Drawn with a bar (the four main sliders).
    pub primary: bool,
}

/// The sliders, in screen order: the four main ones, then the secondary ones.
pub const SLIDERS: [SliderDef; 8] = [
    SliderDef {
        key: "operating.backlash_mm",
        label: "backlash b",
        explore: (0.0, 0.8),
        fine: Step::Add(0.01),
        coarse: Step::Add(0.1),
        primary: true,
    },
    SliderDef {
        key: "operating.error_amplitude",
        label: "error ampl. fe",
        explore: (0.0, 0.3),
        fine: Step::Add(0.005),
        coarse: Step::Add(0.05),
        primary: true,
    },
    SliderDef {
        key: "operating.speed_rpm",
        label: "speed n",
        explore: (100.0, 9000.0),
        fine: Step::Add(50.0),
        coarse: Step::Add(500.0),
        primary: true,
    },
    SliderDef {
        key: "operating.damping_ratio",
        label: "damping ζ",
        explore: (0.05, 0.2),
        fine: Step::Add(0.005),
        coarse: Step::Add(0.05),
        primary: true,
    },
    SliderDef {
        key: "operating.torque_nm",
        label: "torque T",
        explore: (0.005, 0.2),
        fine: Step::Add(0.005),
        coarse: Step::Add(0.05),
        primary: false,
    },
    SliderDef {
        key: "operating.characteristic_length_mm",
        label: "scale b_c",
        explore: (0.1, 1.0),
        fine: Step::Add(0.01),
        coarse: Step::Add(0.1),
        primary: false,
    },
    SliderDef {
        key: "inertia.driver_kg_m2",
        label: "inertia worm",
        explore: (1e-7, 1e-3),
        fine: Step::Mul(1.1),
        coarse: Step::Mul(2.0),
        primary: false,
    },
    SliderDef {
        key: "inertia.driven_kg_m2",
        label: "inertia gear",
        explore: (1e-6, 1e-2),
        fine: Step::Mul(1.1),
        coarse: Step::Mul(2.0),
        primary: false,
    },
];

impl SliderDef {
    /// The schema range of the key (the single source of truth for limits).
    pub fn range(&self) -> Range {
        match key_spec(self.key).map(|s| s.kind) {
            Some(KeyKind::Float(r)) | Some(KeyKind::Int(r)) => r,
            _ => Range {
                min: self.explore.0,
                max: self.explore.1,
                min_open: false,
                max_open: false,
            },
        }
    }

    /// The unit from the schema.
    pub fn unit(&self) -> &'static str {
        key_spec(self.key).map(|s| s.unit).unwrap_or("")
    }

    /// The one-line help from the schema.
    pub fn help(&self) -> &'static str {
        key_spec(self.key).map(|s| s.help).unwrap_or("")
    }

    /// The explore range inside the schema range: what the sweep, the
    /// continuation and the map cover.
    pub fn swept(&self) -> (f64, f64) {
        let r = self.range();
        (self.explore.0.max(r.min), self.explore.1.min(r.max))
    }
}

/// Slider `i` (the last one for an index past the end).
pub fn slider(i: usize) -> &'static SliderDef {
    &SLIDERS[i.min(SLIDERS.len() - 1)]
}

/// The value of slider `i` in `preset` (NaN when unset).
pub fn value(preset: &Preset, i: usize) -> f64 {
    preset.get_f64(SLIDERS[i].key).unwrap_or(f64::NAN)
}

/// A float as the preset wants it: at most 10 significant digits, no noise.
fn clean(v: f64) -> f64 {
    format!("{v:.9e}").parse().unwrap_or(v)
}

/// Set slider `i` of `preset` to `v`, clamped to the schema range (an open
/// end is not reached). Returns whether the preset changed and the status
/// message to show (`None` clears it).
pub fn set(preset: &mut Preset, i: usize, v: f64) -> (bool, Option<Note>) {
    let def = SLIDERS[i];
    let r = def.range();
    let old = value(preset, i);
    let mut v = clean(v);
    let end = if v <= r.min {
        Some((r.min, r.min_open, "minimum", '>'))
    } else if v >= r.max {
        Some((r.max, r.max_open, "maximum", '<'))
    } else {
        None
    };
    let mut shown = None;
    if let Some((end, open, word, beyond)) = end {
        v = end;
        let (label, unit) = (def.label, def.unit());
        if open {
            let text = format!("{label} is at its {word} ({beyond} {end} {unit})");
            return (false, Some(note::info(text)));
        }
        shown = Some(note::info(format!("{label} is at its {word} {end} {unit}")));
    }
    if v == old {
        return (false, shown);
    }
    match preset.set(def.key, &format!("{v}")) {
        Ok(()) => (true, shown),
        Err(e) => (false, Some(note::error(e.to_string()))),
    }
}

/// The value one fine or coarse step up or down from `v`. An adding step
/// snaps to its grid so that repeated steps stay round.
pub fn stepped(def: &SliderDef, v: f64, coarse: bool, up: bool) -> f64 {
    match if coarse { def.coarse } else { def.fine } {
        Step::Add(d) => {
            let k = (v / d).round();
            let on_grid = ((v / d) - k).abs() < 1e-6;
            let base = if on_grid {
                k
            } else if up {
                (v / d).floor()
            } else {
                (v / d).ceil()
            };
            (base + if up { 1.0 } else { -1.0 }) * d
        }
        Step::Mul(f) => {
            if v <= 0.0 {
                if up { def.explore.0 } else { 0.0 }
            } else if up {
                v * f
            } else {
                v / f
            }
        }
    }
}

/// The typed value for slider `i`: set exactly, or refused with the schema's
/// message (the preset is unchanged then).
pub fn set_exact(preset: &mut Preset, i: usize, v: f64) -> Result<Note, String> {
    let def = SLIDERS[i];
    preset.set_f64(def.key, v).map_err(|e| e.to_string())?;
    Ok(note::info(format!(
        "{} = {} {}",
        def.label,
        fmt_num(v),
        def.unit()
    )))
}

#[cfg(test)]
mod tests {
    use ratatui::buffer::Buffer;
    use ratatui::layout::Rect;
    use ratatui::widgets::Widget;

    use super::*;
    use gearscope::preset::KeyKind;

    /// Until the explorer reads the core's slider table
    /// (`gearscope::preset::sliders()`), its own table must equal it.
    #[test]
    fn the_slider_table_is_the_registrys() {
        use gearscope::preset::{Step as CoreStep, sliders};
        let step = |s: CoreStep| match s {
            CoreStep::Add(d) => Step::Add(d),
            CoreStep::Mul(f) => Step::Mul(f),
        };
        let core: Vec<SliderDef> = sliders()
            .iter()
            .map(|s| SliderDef {
                key: s.key,
                label: s.label,
                explore: s.explore,
                fine: step(s.fine),
                coarse: step(s.coarse),
                primary: s.primary,
            })
            .collect();
        assert_eq!(core, SLIDERS.to_vec());
    }

    /// Every slider is a numeric key of the schema with an explore range
    /// and steps that move it; the panel's height, derived from the table,
    /// shows every slider with its bar, the focused one's range line and,
    /// when asked, its help line — and not a row more.
    #[test]
    fn the_slider_table_walks_the_schema_and_sizes_the_panel() {
        for def in &SLIDERS {
            let spec = key_spec(def.key).unwrap_or_else(|| panic!("{} is no key", def.key));
            assert!(
                matches!(spec.kind, KeyKind::Float(_) | KeyKind::Int(_)),
                "{} is not numeric",
                def.key
            );
            assert!(
                !def.label.is_empty() && def.explore.0 < def.explore.1,
                "{def:?}"
            );
            for step in [def.fine, def.coarse] {
                assert!(
                    matches!(step, Step::Add(d) if d > 0.0)
                        || matches!(step, Step::Mul(f) if f > 1.0),
                    "{def:?}"
                );
            }
            let (lo, hi) = def.swept();
            assert!(lo < hi, "{}: the swept range is empty", def.key);
        }
        let preset = Preset::default();
        for focus in 0..SLIDERS.len() {
            for with_help in [true, false] {
                let h = panel::height(with_help);
                let area = Rect::new(0, 0, 38, h);
                let rows = panel::rows(area);
                assert_eq!(rows.len(), SLIDERS.len(), "every slider has its line");
                for r in &rows {
                    assert_eq!(r.track.is_some(), SLIDERS[r.index].primary);
                }
                let mut buf = Buffer::empty(area);
                let origin = "test";
                panel::Sliders {
                    preset: &preset,
                    focus,
                    origin,
                }
                .render(area, &mut buf);
                let line = |y: u16| -> String { (0..38).map(|x| buf[(x, y)].symbol()).collect() };
                let last = line(h - 2); // the last row inside the border
                let help: String = slider(focus).help().chars().take(15).collect();
                if with_help {
                    assert!(!help.is_empty() && last.contains(&help), "{last:?}");
                } else {
                    assert!(last.contains("←→"), "the range line: {last:?}");
                }
                assert!(
                    !line(h - 3).trim_matches(['│', ' ']).is_empty(),
                    "no empty row"
                );
            }
        }
    }
}
