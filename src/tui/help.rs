//! The help overlay: the keys, generated from the key table
//! ([`super::keys::KEYS`]), and a glossary of every symbol on screen (`g`
//! switches; ↑↓ PgUp PgDn scroll the glossary; any other key closes). The
//! glossary's lines follow docs/model.md (its sections in brackets).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use super::keys::KEYS;
use super::theme;
use super::widgets::centered;

/// The glossary: (symbol, what it means), in the order shown.
pub const GLOSSARY: &[(&str, &str)] = &[
    (
        "p",
        "period: the motion repeats every p mesh periods (smallest p ≤ 32 whose Poincaré \
         points repeat at least 4 times); \"—\" when none does. [§8.6]",
    ),
    (
        "μ",
        "Floquet multipliers of the periodic orbit: a complex pair as |μ|∠±θ, two real ones \
         as signed numbers (−0.67 is a negative real μ). Stable while every |μ| < 1, \
         neutral at |μ| = 1; μ1·μ2 = e^(−2ζc·pT) always. [§10]",
    ),
    (
        "λ1 λ2",
        "Lyapunov exponents per unit τ: how fast nearby motions separate (> 0) or converge \
         (< 0). λ1 > 0 means chaos. λ1 + λ2 = −2ζc exactly (Σλ). On an orbit λ = ln|μ|/(pT); \
         without one they are finite-record estimates, shown to two digits. [§8.4]",
    ),
    (
        "K",
        "0–1 test for chaos on the Poincaré x series: near 0 regular, near 1 chaotic. Chaos \
         needs K > 0.5 and λ1 > δ; a repeating set outranks K, so K is n/a once a period is \
         found. [§8.5, §8.8]",
    ),
    (
        "gap N%",
        "dead-zone fraction: share of the recorded samples with |x| ≤ β, the time the teeth \
         are apart (in steps of 1/samples_per_period). [§8.7]",
    ),
    (
        "impact",
        "none: always in contact on one flank · single-sided: the teeth separate but touch \
         only the drive flank · double-sided: they hit the drive flank (x > β) and the back \
         flank (x < −β). [§8.7]",
    ),
    (
        "β",
        "here the clearance, not the helix angle: β = b/b_c (b half flank clearance, b_c the \
         scale length); the dead zone is |x| ≤ β, drawn as the lines x = ±β. [§5, §6]",
    ),
    (
        "ζ",
        "damping ratio of the mesh; 2ζc is the total contraction rate. [§5]",
    ),
    (
        "c",
        "c = cos β1 + cos β2, the factor on damping and stiffness of the crossed pair \
         (1.2247 for the worm pair; 1 for parallel gears). [§5]",
    ),
    (
        "k1",
        "first-harmonic amplitude of the mesh stiffness over its mean k_m: \
         k(τ) = k_m[1 + k1 cos(ωτ + φ)]. [§3.8, §6]",
    ),
    (
        "φ",
        "phase of that stiffness harmonic against the transmission error, rad.",
    ),
    (
        "fn",
        "mean load F_m/(k_m b_c): the static deflection is x = β + fn/c. [§5]",
    ),
    (
        "fe",
        "transmission-error amplitude over b_c; it drives the gear as fe ω² cos ωτ. [§5, §6]",
    ),
    (
        "ω",
        "mesh frequency over the natural frequency (speed × starts); linear resonance near \
         ω = √c, parametric near 2√c. [§5, §13]",
    ),
    (
        "x",
        "relative displacement along the line of action over b_c: x > β drive flank in \
         contact, |x| ≤ β apart, x < −β back flank. τ = ω_n t. [§1, §6]",
    ),
    (
        "*",
        "after a value: the preset sets it by hand ([dimensionless] or [stiffness] table) \
         instead of deriving it from the geometry; the model uses the marked value.",
    ),
    (
        "LP",
        "limit point (fold): a multiplier reaches +1, the branch turns back; jumps and \
         hysteresis happen here. [§10]",
    ),
    (
        "PD",
        "period doubling (flip): a multiplier reaches −1, a period-2p orbit is born. [§10]",
    ),
    (
        "NS",
        "Neimark–Sacker: a complex pair reaches |μ| = 1, a torus is born. Never with damping \
         here: |μ|² = det M = e^(−2ζc·pT) < 1. [§10]",
    ),
    (
        "GR",
        "grazing: the orbit just touches x = ±β; the number of contacts per period changes. \
         [§10]",
    ),
    (
        "Poincaré",
        "(x, x′) once every mesh period at excitation phase 0: one point for period-1, p \
         points for period-p, a cloud for chaos (shaded by density when dense). [§8.2]",
    ),
    (
        "spectrum",
        "amplitude of x against f/f_mesh (1 = the mesh frequency; 0.5 is period-2). Hann \
         window: a line also lights its two neighbour bins at half height. [§8.3]",
    ),
    (
        "colours",
        "Okabe–Ito order on the 16 ANSI colours, each with its letter: P periodic (sky \
         blue), C chaotic (orange), Q quasi-periodic (purple), ? unresolved (vermillion); \
         map cells by period 1, 2, 3, 4, 5-8, >8.",
    ),
];

/// The help overlay: the keys, or the glossary scrolled by `scroll` lines.
pub struct Help {
    /// `None`: the keys; `Some(n)`: the glossary from its line `n`.
    pub glossary: Option<u16>,
}

/// The glossary as lines wrapped to `width`: the symbol, then its text
/// with a hanging indent.
pub fn glossary_lines(width: usize) -> Vec<Line<'static>> {
    const INDENT: usize = 10;
    let room = width.saturating_sub(INDENT).max(10);
    let mut out = Vec::new();
    for (sym, text) in GLOSSARY {
        let mut first = true;
        for chunk in wrap(text, room) {
            let head = if first {
                let pad = INDENT.saturating_sub(Span::raw(*sym).width());
                format!("{sym}{}", " ".repeat(pad))
            } else {
                " ".repeat(INDENT)
            };
            out.push(Line::from(vec![
                Span::styled(head, theme::KEY),
                Span::raw(chunk),
            ]));
            first = false;
        }
    }
    out
}

/// `text` in lines of at most `width` characters, broken at spaces (a word
/// longer than a line gets a line of its own).
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let need = line.chars().count() + usize::from(!line.is_empty()) + word.chars().count();
        if !line.is_empty() && need > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

impl Widget for Help {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Some(scroll) = self.glossary else {
            return keys_page(area, buf);
        };
        let rect = centered(area, 78, area.height);
        Clear.render(rect, buf);
        let lines = glossary_lines(rect.width.saturating_sub(2) as usize);
        let shown = rect.height.saturating_sub(2) as usize;
        let top = usize::from(scroll).min(lines.len().saturating_sub(shown));
        let more = if top + shown < lines.len() {
            " ↓ more · g keys · any other key closes "
        } else {
            " g keys · any other key closes "
        };
        let block = Block::bordered()
            .border_style(theme::KEY)
            .title(Span::styled(" glossary ", theme::TITLE))
            .title_bottom(Line::styled(more, theme::DIM).right_aligned());
        Paragraph::new(lines.into_iter().skip(top).collect::<Vec<_>>())
            .block(block)
            .render(rect, buf);
    }
}

/// The keys page.
fn keys_page(area: Rect, buf: &mut Buffer) {
    let rect = centered(area, 76, KEYS.len() as u16 + 5);
    Clear.render(rect, buf);
    let block = Block::bordered()
        .border_style(theme::KEY)
        .title(Span::styled(" keys ", theme::TITLE))
        .title_bottom(
            Line::styled(" g glossary · any other key closes ", theme::DIM).right_aligned(),
        );
    let mut lines: Vec<Line> = KEYS
        .iter()
        .map(|row| {
            let keys = row.keys_text("  ");
            let pad = 24usize.saturating_sub(Span::raw(keys.as_str()).width());
            Line::from(vec![
                Span::styled(keys + &" ".repeat(pad), theme::KEY),
                Span::raw(row.help),
            ])
        })
        .collect();
    lines.push(Line::styled(
        "Every change recomputes in the background; the newest change wins.",
        theme::DIM,
    ));
    lines.push(Line::styled(
        "Mouse: click/drag a slider, wheel steps it; click a map cell or a column.",
        theme::DIM,
    ));
    Paragraph::new(lines)
        .block(block)
        .wrap(Wrap { trim: false })
        .render(rect, buf);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_glossary_wraps_inside_the_box_and_names_every_symbol() {
        for w in [40usize, 76, 118] {
            let lines = glossary_lines(w);
            for l in &lines {
                assert!(l.width() <= w, "{w}: {l:?}");
            }
            let text: String = lines
                .iter()
                .map(|l| {
                    l.spans
                        .iter()
                        .map(|s| s.content.as_ref())
                        .collect::<String>()
                })
                .collect::<Vec<_>>()
                .join("\n");
            for sym in ["μ", "λ1 λ2", "K", "gap N%", "β", "*", "PD", "GR", "colours"] {
                assert!(text.contains(sym), "{sym} missing");
            }
            assert!(
                text.contains("e^(−2ζc·pT)"),
                "a wrapped line lost its words"
            );
        }
        assert_eq!(wrap("a bb ccc", 4), vec!["a bb", "ccc"]);
        assert_eq!(wrap("abcdefgh x", 4), vec!["abcdefgh", "x"]);
        assert!(wrap("", 4).is_empty());
    }
}
