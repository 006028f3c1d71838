//! The parameters feature: the sliders (numeric preset keys with their
//! explore ranges and steps), moving one within its schema range, and the
//! slider panel ([`panel`]). The key registry (`gearscope::preset`) is the
//! single source of truth for the table, the limits, units and help.

pub mod panel;

use gearscope::preset::Preset;

use super::fmt::fmt_num;
use super::note::{self, Note};

/// A slider: a numeric preset key with its explore range and steps, as
/// the key registry declares it (`gearscope::preset::sliders`).
pub use gearscope::preset::{Slider as SliderDef, Step};

/// The sliders, in screen order: the registry's table (the main ones with
/// a bar first, then the secondary ones). A new slider on an existing key
/// is one entry there; the panel's height follows ([`panel::height`]).
pub fn table() -> &'static [SliderDef] {
    gearscope::preset::sliders()
}

/// The explore range of `def` inside the schema range: what the sweep, the
/// continuation and the map cover.
pub fn swept(def: &SliderDef) -> (f64, f64) {
    let r = def.range();
    (def.explore.0.max(r.min), def.explore.1.min(r.max))
}

/// Slider `i` (the last one for an index past the end).
pub fn slider(i: usize) -> &'static SliderDef {
    let t = table();
    &t[i.min(t.len() - 1)]
}

/// The value of slider `i` in `preset` (NaN when unset).
pub fn value(preset: &Preset, i: usize) -> f64 {
    preset.get_f64(table()[i].key).unwrap_or(f64::NAN)
}

/// A float as the preset wants it: at most 10 significant digits, no noise.
fn clean(v: f64) -> f64 {
    format!("{v:.9e}").parse().unwrap_or(v)
}

/// Set slider `i` of `preset` to `v`, clamped to the schema range (an open
/// end is not reached). Returns whether the preset changed and the status
/// message to show (`None` clears it).
pub fn set(preset: &mut Preset, i: usize, v: f64) -> (bool, Option<Note>) {
    let def = table()[i];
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
    let def = table()[i];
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
    use gearscope::preset::{KeyKind, key_spec, keys};

    /// Every slider of the registry's table is a numeric key of the schema
    /// (its own entry) with an explore range
    /// and steps that move it; the panel's height, derived from the table,
    /// shows every slider with its bar, the focused one's range line and,
    /// when asked, its help line — and not a row more.
    #[test]
    fn the_slider_table_walks_the_schema_and_sizes_the_panel() {
        assert!(!table().is_empty());
        for def in table() {
            let spec = key_spec(def.key).unwrap_or_else(|| panic!("{} is no key", def.key));
            assert!(
                std::ptr::eq(spec, def.spec) && keys().any(|k| k.path == def.key),
                "{}: the slider is not the registry's entry",
                def.key
            );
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
            let (lo, hi) = swept(def);
            assert!(lo < hi, "{}: the swept range is empty", def.key);
        }
        let preset = Preset::default();
        for focus in 0..table().len() {
            for with_help in [true, false] {
                let h = panel::height(with_help);
                let area = Rect::new(0, 0, 38, h);
                let rows = panel::rows(area);
                assert_eq!(rows.len(), table().len(), "every slider has its line");
                for r in &rows {
                    assert_eq!(r.track.is_some(), table()[r.index].primary);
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
