//! The 16-colour palette: named ANSI colours only, so the explorer looks the
//! same on any terminal and over SSH.

use ratatui::style::{Color, Modifier, Style};

use super::data::Kind;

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
pub const OK: Style = Style::new().fg(Color::Green);

/// The colour of a regime.
pub fn kind_color(k: Kind) -> Color {
    match k {
        Kind::Periodic => Color::Green,
        Kind::QuasiPeriodic => Color::Cyan,
        Kind::Chaotic => Color::Red,
        Kind::Unresolved => Color::Magenta,
    }
}

/// The bright variant of a regime's colour: the up branch of a two-way sweep,
/// drawn over the down branch in the normal (dimmer) colour.
pub fn kind_color_bright(k: Kind) -> Color {
    match k {
        Kind::Periodic => Color::LightGreen,
        Kind::QuasiPeriodic => Color::LightCyan,
        Kind::Chaotic => Color::LightRed,
        Kind::Unresolved => Color::LightMagenta,
    }
}
