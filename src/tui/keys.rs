//! The explorer's keys: one table from key events to actions. The dispatcher
//! ([`action_for`]), the help overlay and README's key table (checked by a
//! test) all read [`KEYS`]; a new view adds its rows here.
//!
//! Dialogs and the help overlay take keys first (they are modal); this table
//! is for the main screen.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// What a key on the main screen does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Focus the previous parameter.
    FocusPrev,
    /// Focus the next parameter.
    FocusNext,
    /// One fine step of the focused parameter, up (`true`) or down.
    Fine(bool),
    /// One coarse step, up (`true`) or down.
    Coarse(bool),
    /// Type a value for the focused parameter.
    Edit,
    /// Open or close the bifurcation view.
    Bifurcation,
    /// Cycle the sweep direction.
    Direction,
    /// Continue the current orbit in the bifurcation view's parameter (or cancel).
    Continue,
    /// Open the regime map of the focused parameter × the next.
    Map,
    /// Open or close the basins of attraction over the phase plane.
    Basins,
    /// Draw the bifurcation curves over the map (or stop drawing them).
    Curves,
    /// Toggle the phase plane under the Poincaré points.
    PhasePlane,
    /// Cycle the chart markers.
    Markers,
    /// Save the preset under a name.
    Save,
    /// Open a preset.
    Open,
    /// Next built-in preset.
    NextPreset,
    /// Previous built-in preset.
    PrevPreset,
    /// Back to the opened preset's values.
    Reset,
    /// Show the help overlay.
    Help,
    /// Show or hide the info panel (description, what to look for).
    Info,
    /// Zoom the bifurcation view or the map around the cursor.
    Zoom,
    /// Back to the window before the last zoom.
    Unzoom,
    /// Type the window (range and values) of the bifurcation view or the map.
    Range,
    /// Export the current view (SVG, CSV, the preset as TOML).
    Export,
    /// Close the bifurcation view, else quit.
    Back,
    /// Quit.
    Quit,
    /// Quit from anywhere, even a dialog or the help.
    ForceQuit,
}

/// A key with its modifiers. A character chord matches the character with
/// Shift or not (the case is in the character); Ctrl and Alt must match.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Chord {
    /// The key.
    pub code: KeyCode,
    /// Shift, Ctrl and Alt as they must be held.
    pub mods: KeyModifiers,
}

const fn key(code: KeyCode) -> Chord {
    Chord {
        code,
        mods: KeyModifiers::NONE,
    }
}

const fn ch(c: char) -> Chord {
    key(KeyCode::Char(c))
}

const fn shift(code: KeyCode) -> Chord {
    Chord {
        code,
        mods: KeyModifiers::SHIFT,
    }
}

const fn ctrl(c: char) -> Chord {
    Chord {
        code: KeyCode::Char(c),
        mods: KeyModifiers::CONTROL,
    }
}

impl Chord {
    /// Whether the event is this chord.
    pub fn matches(&self, ev: &KeyEvent) -> bool {
        let held = ev.modifiers & (KeyModifiers::SHIFT | KeyModifiers::CONTROL | KeyModifiers::ALT);
        match (self.code, ev.code) {
            (KeyCode::Char(a), KeyCode::Char(b)) => {
                let held = held - KeyModifiers::SHIFT;
                let want = self.mods - KeyModifiers::SHIFT;
                held == want && (a == b || (!want.is_empty() && a.eq_ignore_ascii_case(&b)))
            }
            // Some terminals send Shift+Tab as BackTab with Shift held.
            (KeyCode::BackTab, KeyCode::BackTab) => held - KeyModifiers::SHIFT == self.mods,
            (a, b) => a == b && held == self.mods,
        }
    }

    /// How the chord is written in the help and README.
    pub fn name(&self) -> String {
        let base = match self.code {
            KeyCode::Up => "↑".to_string(),
            KeyCode::Down => "↓".to_string(),
            KeyCode::Left => "←".to_string(),
            KeyCode::Right => "→".to_string(),
            KeyCode::Tab => "Tab".to_string(),
            KeyCode::BackTab => "⇧Tab".to_string(),
            KeyCode::Enter => "Enter".to_string(),
            KeyCode::Esc => "Esc".to_string(),
            KeyCode::PageUp => "PgUp".to_string(),
            KeyCode::PageDown => "PgDn".to_string(),
            KeyCode::F(n) => format!("F{n}"),
            KeyCode::Char(c) => c.to_string(),
            other => format!("{other:?}"),
        };
        if self.mods.contains(KeyModifiers::CONTROL) {
            format!("Ctrl-{}", base.to_uppercase())
        } else if self.mods.contains(KeyModifiers::SHIFT) {
            format!("⇧{base}")
        } else {
            base
        }
    }
}

/// One row of the key table: groups of keys (shown apart) and what they do.
#[derive(Debug)]
pub struct KeyRow {
    /// Key groups, each a list of (chord, action), in the order shown.
    pub groups: &'static [&'static [(Chord, Action)]],
    /// What the row's keys do (the help overlay's text; README's Action
    /// column starts with it).
    pub help: &'static str,
}

use Action as A;
use KeyCode as K;

/// The main screen's keys.
pub const KEYS: &[KeyRow] = &[
    KeyRow {
        groups: &[
            &[(key(K::Up), A::FocusPrev), (key(K::Down), A::FocusNext)],
            &[(ch('k'), A::FocusPrev), (ch('j'), A::FocusNext)],
            &[(key(K::Tab), A::FocusNext), (key(K::BackTab), A::FocusPrev)],
        ],
        help: "focus a parameter",
    },
    KeyRow {
        groups: &[
            &[
                (key(K::Left), A::Fine(false)),
                (key(K::Right), A::Fine(true)),
            ],
            &[(ch('h'), A::Fine(false)), (ch('l'), A::Fine(true))],
        ],
        help: "fine step",
    },
    KeyRow {
        groups: &[
            &[
                (shift(K::Left), A::Coarse(false)),
                (shift(K::Right), A::Coarse(true)),
            ],
            &[(ch('H'), A::Coarse(false)), (ch('L'), A::Coarse(true))],
            &[
                (key(K::PageUp), A::Coarse(true)),
                (key(K::PageDown), A::Coarse(false)),
            ],
        ],
        help: "coarse step",
    },
    KeyRow {
        groups: &[
            &[(key(K::Enter), A::Edit)],
            &[(ch('e'), A::Edit)],
            &[(ch('='), A::Edit)],
        ],
        help: "type a value exactly",
    },
    KeyRow {
        groups: &[&[(ch('b'), A::Bifurcation)]],
        help: "bifurcation view of the focused parameter",
    },
    KeyRow {
        groups: &[&[(ch('d'), A::Direction)]],
        help: "sweep direction: up → down → both",
    },
    KeyRow {
        groups: &[&[(ch('c'), A::Continue)]],
        help: "continue the current orbit in the swept parameter",
    },
    KeyRow {
        groups: &[
            &[(ch('M'), A::Map)],
            &[(ch('B'), A::Basins)],
            &[(ch('C'), A::Curves)],
        ],
        help: "regime map (focused × next) / basins / map curves",
    },
    KeyRow {
        groups: &[&[(ch('z'), A::Zoom)], &[(ch('Z'), A::Unzoom)]],
        help: "zoom the diagram or map around the cursor / back",
    },
    KeyRow {
        groups: &[&[(ch('R'), A::Range)]],
        help: "type the diagram's or map's range and values",
    },
    KeyRow {
        groups: &[&[(ch('v'), A::PhasePlane)]],
        help: "phase plane under the Poincaré points",
    },
    KeyRow {
        groups: &[&[(ch('m'), A::Markers)]],
        help: "cycle chart markers",
    },
    KeyRow {
        groups: &[&[(ch('E'), A::Export)]],
        help: "export the view: SVG, PNG, CSV and the preset",
    },
    KeyRow {
        groups: &[&[(ch('s'), A::Save)]],
        help: "save the preset",
    },
    KeyRow {
        groups: &[&[(ch('o'), A::Open)]],
        help: "open a built-in or saved preset",
    },
    KeyRow {
        groups: &[&[(ch('n'), A::NextPreset)], &[(ch('p'), A::PrevPreset)]],
        help: "next / previous lesson step, else built-in preset",
    },
    KeyRow {
        groups: &[&[(ch('r'), A::Reset)]],
        help: "reset to the opened preset",
    },
    KeyRow {
        groups: &[&[(ch('i'), A::Info)]],
        help: "info: the preset or lesson step, what to look for",
    },
    KeyRow {
        groups: &[&[(ch('?'), A::Help)], &[(key(K::F(1)), A::Help)]],
        help: "this help (g: the glossary of symbols)",
    },
    KeyRow {
        groups: &[
            &[(ch('q'), A::Quit)],
            &[(key(K::Esc), A::Back)],
            &[(ctrl('c'), A::ForceQuit), (ctrl('q'), A::ForceQuit)],
        ],
        help: "quit (Esc first closes a dialog, a run, a view)",
    },
];

/// Every (chord, action) of the table, in table order.
pub fn bindings() -> impl Iterator<Item = &'static (Chord, Action)> {
    KEYS.iter()
        .flat_map(|row| row.groups.iter())
        .flat_map(|g| g.iter())
}

/// The action of a key event on the main screen.
pub fn action_for(ev: &KeyEvent) -> Option<Action> {
    bindings().find(|(c, _)| c.matches(ev)).map(|(_, a)| *a)
}

/// Whether the event quits from anywhere (Ctrl-C, Ctrl-Q).
pub fn is_force_quit(ev: &KeyEvent) -> bool {
    action_for(ev) == Some(Action::ForceQuit)
}

impl KeyRow {
    /// The keys as written in the help overlay: groups two spaces apart.
    pub fn keys_text(&self, group_sep: &str) -> String {
        self.groups
            .iter()
            .map(|g| {
                g.iter()
                    .map(|(c, _)| c.name())
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect::<Vec<_>>()
            .join(group_sep)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(code: KeyCode, mods: KeyModifiers) -> KeyEvent {
        KeyEvent::new(code, mods)
    }

    #[test]
    fn no_key_is_bound_twice() {
        let all: Vec<&(Chord, Action)> = bindings().collect();
        for (i, (a, _)) in all.iter().enumerate() {
            for (b, _) in &all[i + 1..] {
                assert_ne!(a, b, "{} bound twice", a.name());
            }
        }
    }

    #[test]
    fn events_map_to_their_actions() {
        let none = KeyModifiers::NONE;
        assert_eq!(action_for(&ev(K::Char('l'), none)), Some(A::Fine(true)));
        assert_eq!(
            action_for(&ev(K::Char('L'), KeyModifiers::SHIFT)),
            Some(A::Coarse(true))
        );
        assert_eq!(
            action_for(&ev(K::Left, KeyModifiers::SHIFT)),
            Some(A::Coarse(false))
        );
        assert_eq!(action_for(&ev(K::Left, none)), Some(A::Fine(false)));
        assert_eq!(
            action_for(&ev(K::Char('?'), KeyModifiers::SHIFT)),
            Some(A::Help)
        );
        assert_eq!(
            action_for(&ev(K::Char('c'), KeyModifiers::CONTROL)),
            Some(A::ForceQuit)
        );
        assert_eq!(
            action_for(&ev(K::BackTab, KeyModifiers::SHIFT)),
            Some(A::FocusPrev)
        );
        // Alt+l is not l; Ctrl+l is nothing.
        assert_eq!(action_for(&ev(K::Char('l'), KeyModifiers::ALT)), None);
        assert_eq!(action_for(&ev(K::Char('l'), KeyModifiers::CONTROL)), None);
        assert_eq!(action_for(&ev(K::Char('x'), none)), None);
    }

    /// README's table, row by row: the same keys (groups joined by " / ")
    /// and an Action text that starts with the help text.
    #[test]
    fn readme_key_table_matches_the_table() {
        let readme = include_str!("../../README.md");
        let start = readme
            .find("| Key | Action |")
            .expect("README has a key table");
        let rows: Vec<(String, String)> = readme[start..]
            .lines()
            .skip(2)
            .take_while(|l| l.starts_with('|'))
            .map(|l| {
                let cells: Vec<&str> = l.trim_matches('|').splitn(2, '|').collect();
                (
                    cells[0].trim().to_string(),
                    cells.get(1).map_or("", |s| s.trim()).to_string(),
                )
            })
            .collect();
        assert_eq!(rows.len(), KEYS.len(), "one README row per table row");
        for (row, (keys, action)) in KEYS.iter().zip(&rows) {
            assert_eq!(keys, &row.keys_text(" / "), "README key column");
            assert!(
                action.starts_with(row.help),
                "README says {action:?} for {keys}, the help says {:?}",
                row.help
            );
        }
    }
}
