//! The 16-colour palette: named ANSI colours only, so the explorer looks the
//! same on any terminal and over SSH. Every colour the explorer draws is
//! named here (a test greps the other explorer files for `Color::`).
//!
//! The data colours follow the Okabe–Ito order (a palette chosen to stay
//! apart for the common colour-vision deficiencies), each mapped onto the
//! nearest of the 16 ANSI colours ([`OKABE_ITO`]): regimes are sky blue
//! (periodic), orange (chaotic), reddish purple (quasi-periodic) and
//! vermillion (unresolved) — never red against green — and every colour on
//! screen has a letter or symbol beside it ([`kind_symbol`], the map's class
//! labels), so nothing is told by colour alone.

use ratatui::style::{Color, Modifier, Style};

use gearscope::analysis::RegimeKind;

/// Panel borders.
pub const BORDER: Style = Style::new().fg(Color::DarkGray);
/// Panel titles.
pub const TITLE: Style = Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD);
/// Secondary text.
pub const DIM: Style = Style::new().fg(Color::DarkGray);
/// The focused slider.
pub const FOCUS: Style = Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD);
/// Values.
pub const VALUE: Style = Style::new().fg(Color::White);
/// Key names in hints and help.
pub const KEY: Style = Style::new().fg(Color::Cyan);
/// Errors.
pub const ERROR: Style = Style::new().fg(Color::Red).add_modifier(Modifier::BOLD);
/// Work in progress.
pub const BUSY: Style = Style::new().fg(Color::Yellow);
/// Success.
pub const OK: Style = Style::new().fg(Color::Cyan);
/// Text on a regime badge (the badge's background is the regime's colour).
pub const BADGE_TEXT: Color = Color::Black;
/// The filled part of the focused slider's bar.
pub const BAR_FOCUSED: Color = Color::Yellow;
/// The filled part of the other sliders' bars.
pub const BAR: Color = Color::Blue;
/// The time trace.
pub const TRACE: Color = Color::Yellow;
/// The clearance lines ±β of the time trace.
pub const CLEARANCE: Color = Color::DarkGray;
/// The phase-plane curve under the Poincaré points.
pub const PHASE: Color = Color::Blue;
/// The spectrum's stems.
pub const SPECTRUM: Color = Color::Magenta;
/// The current value's line in the bifurcation view (dotted, apart from
/// every regime colour).
pub const NOW: Color = Color::White;
/// The legend glyph of the up branch (both directions drawn).
pub const UP_BRANCH: Color = Color::White;
/// The legend glyph of the down branch (both directions drawn).
pub const DOWN_BRANCH: Color = Color::Gray;
/// A continued branch where its orbit is stable (drawn solid).
pub const STABLE_ORBIT: Color = Color::White;
/// A continued branch where its orbit is unstable (drawn dotted).
pub const UNSTABLE_ORBIT: Color = Color::LightBlue;
/// The numbered marks of special points (LP, PD, NS, grazing), on the plot and in the list.
pub const SPECIAL_MARK: Style = Style::new()
    .fg(Color::Black)
    .bg(Color::LightYellow)
    .add_modifier(Modifier::BOLD);

/// The map view's cursor cell.
pub const MAP_CURSOR: Color = Color::White;
/// The map view's cell of the current parameters.
pub const MAP_POINT: Color = Color::Gray;
/// A map cell not computed yet (the terminal's background).
pub const MAP_EMPTY: Color = Color::Reset;

/// The map's curves of folds (LP, `×`), period doublings (PD, `•`) and
/// grazings (GR, `+`): a glyph and a colour each, on black so that they
/// read over every cell colour (the codimension-two points are drawn in
/// [`SPECIAL_MARK`]).
pub const CURVE_LP: Style = Style::new()
    .fg(Color::LightRed)
    .bg(Color::Black)
    .add_modifier(Modifier::BOLD);
/// See [`CURVE_LP`].
pub const CURVE_PD: Style = Style::new()
    .fg(Color::LightMagenta)
    .bg(Color::Black)
    .add_modifier(Modifier::BOLD);
/// See [`CURVE_LP`].
pub const CURVE_GR: Style = Style::new()
    .fg(Color::LightGreen)
    .bg(Color::Black)
    .add_modifier(Modifier::BOLD);

/// The basins view's attractors A, B, C, … (cycled); each also has its
/// letter in the legend and at its points.
pub const BASINS: [Color; 6] = [SKY_BLUE, ORANGE, BLUISH_GREEN, PURPLE, YELLOW, BLUE];
/// A basin cell whose trajectory did not settle within its budget.
pub const BASIN_UNSETTLED: Color = Color::Gray;
/// A basin cell whose trajectory diverged.
pub const BASIN_DIVERGED: Color = Color::DarkGray;
/// An attractor's letter at its points (on the attractor's colour).
pub const BASIN_MARK: Style = Style::new().fg(Color::Black).add_modifier(Modifier::BOLD);

/// The Okabe–Ito colours in their order (black left out: it is the
/// background) and the ANSI colour each is drawn with.
pub const OKABE_ITO: [(&str, Color); 7] = [
    ("orange", Color::Yellow),
    ("sky blue", Color::Cyan),
    ("bluish green", Color::Green),
    ("yellow", Color::LightYellow),
    ("blue", Color::Blue),
    ("vermillion", Color::Red),
    ("reddish purple", Color::Magenta),
];

const ORANGE: Color = OKABE_ITO[0].1;
const SKY_BLUE: Color = OKABE_ITO[1].1;
const BLUISH_GREEN: Color = OKABE_ITO[2].1;
const YELLOW: Color = OKABE_ITO[3].1;
const BLUE: Color = OKABE_ITO[4].1;
const VERMILLION: Color = OKABE_ITO[5].1;
const PURPLE: Color = OKABE_ITO[6].1;

/// The colour and legend label of a map cell's class: periods 1, 2, 3, 4,
/// 5–8 and longer apart, then quasi-periodic, chaotic and unresolved.
pub fn map_class(kind: RegimeKind, period: Option<usize>) -> (Color, &'static str) {
    match (kind, period) {
        (RegimeKind::Periodic, Some(1)) => (SKY_BLUE, "1"),
        (RegimeKind::Periodic, Some(2)) => (BLUE, "2"),
        (RegimeKind::Periodic, Some(3)) => (BLUISH_GREEN, "3"),
        (RegimeKind::Periodic, Some(4)) => (YELLOW, "4"),
        (RegimeKind::Periodic, Some(p)) if p <= 8 => (Color::LightBlue, "5-8"),
        (RegimeKind::Periodic, _) => (Color::Gray, ">8"),
        (RegimeKind::QuasiPeriodic, _) => (PURPLE, "QP"),
        (RegimeKind::Chaotic, _) => (ORANGE, "chaos"),
        (RegimeKind::Unresolved, _) => (VERMILLION, "?"),
    }
}

/// The colour of a regime.
pub fn kind_color(k: RegimeKind) -> Color {
    match k {
        RegimeKind::Periodic => SKY_BLUE,
        RegimeKind::QuasiPeriodic => PURPLE,
        RegimeKind::Chaotic => ORANGE,
        RegimeKind::Unresolved => VERMILLION,
    }
}

/// The symbol drawn beside a regime's colour (legends, titles): the
/// regime is never told by its colour alone.
pub fn kind_symbol(k: RegimeKind) -> &'static str {
    match k {
        RegimeKind::Periodic => "P",
        RegimeKind::QuasiPeriodic => "Q",
        RegimeKind::Chaotic => "C",
        RegimeKind::Unresolved => "?",
    }
}

/// The bright variant of a regime's colour: the up branch of a two-way sweep,
/// drawn over the down branch in the normal (dimmer) colour.
pub fn kind_color_bright(k: RegimeKind) -> Color {
    match k {
        RegimeKind::Periodic => Color::LightCyan,
        RegimeKind::QuasiPeriodic => Color::LightMagenta,
        RegimeKind::Chaotic => Color::LightYellow,
        RegimeKind::Unresolved => Color::LightRed,
    }
}

#[cfg(test)]
mod tests {
    /// No explorer file but this one names a colour.
    #[test]
    fn every_colour_is_in_the_theme() {
        fn files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    files(&path, out);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    out.push(path);
                }
            }
        }
        let mut all = Vec::new();
        files(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/tui"),
            &mut all,
        );
        assert!(all.len() > 30, "{all:?}");
        for path in all {
            if path.file_name().is_some_and(|n| n == "theme.rs") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            // Test modules may compare against colours.
            let code = text.split("#[cfg(test)]").next().unwrap_or("");
            assert!(
                !code.contains("Color::"),
                "{} names a colour outside the theme",
                path.display()
            );
        }
    }
}
