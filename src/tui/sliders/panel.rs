//! The parameter panel: the four main sliders with bars, the secondary ones,
//! and the focused slider's schema range, unit and steps.
//!
//! Geometry ([`rows`], [`Track`]): one line per slider in [`table()`] order,
//! a primary slider followed by its bar line `  lo ━━━●─── hi`; the track is
//! the cells between the two labels, its first cell the range's low end and
//! its last the high end (logarithmic for a multiplying slider). The drawing
//! and the mouse (`app/mouse.rs`) both read this geometry.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Widget};

use gearscope::preset::Preset;

use super::{SliderDef, Step, slider, table, value};
use crate::tui::fmt::fmt_num;
use crate::tui::theme;

/// The slider panel: the sliders of `preset`, slider `focus` focused, under
/// the title `origin` (where the preset came from).
pub struct Sliders<'a> {
    /// The preset whose values are shown.
    pub preset: &'a Preset,
    /// Index of the focused slider.
    pub focus: usize,
    /// The panel's title.
    pub origin: &'a str,
}

fn step_text(s: Step) -> String {
    match s {
        Step::Add(d) => format!("±{}", fmt_num(d)),
        Step::Mul(f) => format!("×{}", fmt_num(f)),
    }
}

/// Where a slider's bar track lies on the screen: `len` cells from column
/// `x` on row `y`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Track {
    /// Row of the bar.
    pub y: u16,
    /// Column of the track's first cell (the range's low end).
    pub x: u16,
    /// Cells of the track (at least 3).
    pub len: u16,
}

/// Where slider `index` is drawn: its label line and its bar's track.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SliderRow {
    /// Index into [`table()`].
    pub index: usize,
    /// Row of the label and value.
    pub y: u16,
    /// The bar's track (primary sliders with room for a bar).
    pub track: Option<Track>,
}

/// The explore range's end labels of `def`.
fn end_labels(def: &SliderDef) -> (String, String) {
    (fmt_num(def.explore.0), fmt_num(def.explore.1))
}

/// Track cells of a bar of `width` cells (`None` when fewer than 3 fit).
fn track_len(def: &SliderDef, width: usize) -> Option<usize> {
    let (lo_t, hi_t) = end_labels(def);
    let inner = width.checked_sub(lo_t.chars().count() + hi_t.chars().count() + 2)?;
    (inner >= 3).then_some(inner)
}

/// Rows of the panel (border included) that show every slider of the
/// table — a label line each and a bar line for a primary one — and the
/// focused slider's range line, plus its help line when `with_help`.
pub fn height(with_help: bool) -> u16 {
    let sliders: usize = table().iter().map(|d| 1 + usize::from(d.primary)).sum();
    (sliders + 1 + usize::from(with_help) + 2) as u16
}

/// The rows of the sliders inside the panel `area` (border included), as
/// drawn: rows that do not fit are left out.
pub fn rows(area: Rect) -> Vec<SliderRow> {
    let inner = Block::bordered().inner(area);
    if inner.width < 4 || inner.height == 0 {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut y = inner.y;
    for (index, def) in table().iter().enumerate() {
        if y >= inner.bottom() {
            break;
        }
        let label_y = y;
        y += 1;
        let mut track = None;
        if def.primary {
            let bar_w = inner.width.saturating_sub(2) as usize;
            if y < inner.bottom()
                && let Some(len) = track_len(def, bar_w)
            {
                let lo_w = end_labels(def).0.chars().count() as u16;
                track = Some(Track {
                    y,
                    x: inner.x + 2 + lo_w + 1,
                    len: len as u16,
                });
            }
            y += 1;
        }
        out.push(SliderRow {
            index,
            y: label_y,
            track,
        });
    }
    out
}

/// Position of `v` along `def`'s explore range in [0, 1] (logarithmic for
/// a multiplying slider over a positive range); 0 for a non-finite value.
fn fraction(def: &SliderDef, v: f64) -> f64 {
    let (lo, hi) = def.explore;
    let f = if v.is_finite() && hi > lo {
        if matches!(def.fine, Step::Mul(_)) && lo > 0.0 && v > 0.0 {
            (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
        } else {
            (v - lo) / (hi - lo)
        }
    } else {
        0.0
    };
    f.clamp(0.0, 1.0)
}

/// The value at column `x` of `track` (outside it: the nearer end), on the
/// fine step grid of an adding slider, three significant digits of a
/// multiplying one. Never NaN: the explore range is finite.
pub fn value_at(def: &SliderDef, track: Track, x: u16) -> f64 {
    let (lo, hi) = def.explore;
    let cells = f64::from(track.len.max(2) - 1);
    let f = (f64::from(x.saturating_sub(track.x)) / cells).clamp(0.0, 1.0);
    match def.fine {
        Step::Mul(_) if lo > 0.0 => {
            let v = (lo.ln() + f * (hi.ln() - lo.ln())).exp();
            format!("{v:.2e}").parse().unwrap_or(v)
        }
        Step::Add(d) if d > 0.0 => ((lo + f * (hi - lo)) / d).round() * d,
        _ => lo + f * (hi - lo),
    }
}

/// A bar of `width` cells over the explore range with the value marked.
fn bar(def: &SliderDef, v: f64, width: usize, focused: bool) -> Vec<Span<'static>> {
    let (lo, hi) = def.explore;
    let (lo_t, hi_t) = end_labels(def);
    let Some(inner) = track_len(def, width) else {
        return Vec::new();
    };
    let frac = fraction(def, v);
    let pos = (frac * (inner - 1) as f64).round() as usize;
    let (fill, knob) = if focused {
        (Style::new().fg(theme::BAR_FOCUSED), theme::FOCUS)
    } else {
        (Style::new().fg(theme::BAR), theme::VALUE)
    };
    let outside = !(lo..=hi).contains(&v);
    vec![
        Span::styled(lo_t, theme::DIM),
        Span::raw(" "),
        Span::styled("━".repeat(pos), fill),
        Span::styled(if outside { "◆" } else { "●" }, knob),
        Span::styled("─".repeat(inner - 1 - pos), theme::DIM),
        Span::raw(" "),
        Span::styled(hi_t, theme::DIM),
    ]
}

impl Widget for Sliders<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = Block::bordered()
            .border_style(theme::BORDER)
            .title(Span::styled(format!(" {} ", self.origin), theme::TITLE))
            .title(Line::styled(" parameters ", theme::DIM).right_aligned());
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.width < 4 || inner.height == 0 {
            return;
        }
        let w = inner.width as usize;
        let line_at = |y: u16| Rect {
            y,
            height: 1,
            ..inner
        };
        let mut next_y = inner.y;
        for row in rows(area) {
            let def = &table()[row.index];
            let focused = row.index == self.focus;
            let v = value(self.preset, row.index);
            let value = format!("{} {}", fmt_num(v), def.unit());
            let label = format!("{} {}", if focused { "▶" } else { " " }, def.label);
            let pad = w.saturating_sub(label.chars().count() + value.chars().count());
            let style = if focused { theme::FOCUS } else { Style::new() };
            Line::from(vec![
                Span::styled(label, style),
                Span::raw(" ".repeat(pad)),
                Span::styled(value, if focused { theme::FOCUS } else { theme::VALUE }),
            ])
            .render(line_at(row.y), buf);
            next_y = row.y + 1;
            if let Some(track) = row.track {
                let mut spans = vec![Span::raw("  ")];
                spans.extend(bar(def, v, w.saturating_sub(2), focused));
                Line::from(spans).render(line_at(track.y), buf);
            }
            if def.primary {
                next_y += 1;
            }
        }
        let def = slider(self.focus);
        let r = def.range();
        let range = format!(
            "{}{}, {}{} {}",
            if r.min_open { '(' } else { '[' },
            fmt_num(r.min),
            fmt_num(r.max),
            if r.max_open { ')' } else { ']' },
            def.unit()
        );
        let mut tail = vec![Line::from(vec![
            Span::styled(range, theme::DIM),
            Span::styled(
                format!("  ←→ {}  ⇧ {}", step_text(def.fine), step_text(def.coarse)),
                theme::DIM,
            ),
        ])];
        tail.push(Line::styled(def.help().to_string(), theme::DIM));
        for line in tail {
            if next_y >= inner.bottom() {
                break;
            }
            line.render(line_at(next_y), buf);
            next_y += 1;
        }
    }
}
