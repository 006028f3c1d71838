//! The mouse: what lies under a mouse event (hit testing over the one
//! layout the screen is drawn with: `screen::screen`, `sliders::panel::rows`,
//! `map::panel::{MapAreas, Grid}`, `sweep::panel::value_at_column`) and what a
//! click, a drag or the wheel does there. Pure: [`update`] turns a
//! [`MouseEvent`] on a screen of a given size into the model's changes and
//! effects, like a key.
//!
//! - Left click on a slider's line focuses it; on its bar (press or drag)
//!   also sets its value from the column (`sliders::value_at`: on the fine
//!   step grid, then clamped and validated by `App::set_slider` as a key's
//!   step is). A drag that began on a bar keeps setting that slider wherever
//!   the pointer goes, until the button is released.
//! - The wheel over a slider focuses it and steps it (up: one fine step up).
//! - Left click on a map cell moves the cursor there and loads its point
//!   into the sliders (as Enter). A character shows two cells (half-blocks):
//!   the click picks the upper one, a second click on the same character the
//!   lower one.
//! - Left click in the bifurcation diagram loads the swept value of that
//!   column into the focused slider.
//!
//! Dialogs and the help overlay are modal: the mouse does nothing there.

use crossterm::event::{MouseButton, MouseEvent, MouseEventKind};
use ratatui::layout::{Position, Rect};

use super::screen::screen;
use super::{App, Effect, View};
use crate::tui::map::panel::{Grid, MapAreas};
use crate::tui::sliders::panel::{Track, rows, value_at};
use crate::tui::sliders::table;
use crate::tui::sweep::panel::value_at_column;

/// What the mouse is over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Slider `index`'s label line.
    Slider(usize),
    /// Slider `index`'s bar, at the value of the column.
    Track {
        /// Index into [`table()`].
        index: usize,
        /// The value at the column (on the step grid, not yet clamped).
        value: f64,
    },
    /// A character of the map's grid: column `ix`, the cells of its upper
    /// and lower half (the same when one cell spans both).
    MapCell {
        /// Cell column.
        ix: usize,
        /// Cell row of the upper half.
        upper: usize,
        /// Cell row of the lower half.
        lower: usize,
    },
    /// A column of the bifurcation diagram: the swept value drawn there.
    Column(f64),
}

/// The mouse's state between events.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MouseState {
    /// The slider whose bar the left button was pressed on (a drag).
    pub drag: Option<usize>,
    /// The diagram value the left button was pressed on (a range drag).
    pub column: Option<f64>,
    /// The map cell the left button was pressed on (a window drag).
    pub cell: Option<(usize, usize)>,
}

/// The slider panel's track of slider `index` on a screen of `area`.
fn track_of(area: Rect, index: usize) -> Option<Track> {
    let s = screen(area)?;
    rows(s.sliders)
        .into_iter()
        .find(|r| r.index == index)?
        .track
}

/// What lies at (x, y) on a screen of `area` showing `app`.
pub fn hit(app: &App, area: Rect, x: u16, y: u16) -> Option<Target> {
    let s = screen(area)?;
    let at = Position::new(x, y);
    if s.sliders.contains(at) {
        if x == s.sliders.x || x + 1 == s.sliders.right() {
            return None; // the border
        }
        for r in rows(s.sliders) {
            if r.y == y {
                return Some(Target::Slider(r.index));
            }
            if let Some(t) = r.track.filter(|t| t.y == y) {
                let def = &table()[r.index];
                return Some(Target::Track {
                    index: r.index,
                    value: value_at(def, t, x),
                });
            }
        }
        return None;
    }
    if !s.right.contains(at) {
        return None;
    }
    if let Some(m) = &app.map.open {
        let parts = MapAreas::new(s.right, app.map.curves.on)?;
        let (ix, upper, lower) = Grid::new(parts.grid, m.spec.x.n, m.spec.y.n)?.at(x, y)?;
        return Some(Target::MapCell { ix, upper, lower });
    }
    if app.view == View::Bifurcation {
        let key = app.focused().key;
        return value_at_column(&app.sweep, key, s.right, x, y).map(Target::Column);
    }
    None
}

/// Apply one mouse event on a screen of `area`; returns the effects.
pub fn update(app: &mut App, ev: MouseEvent, area: Rect) -> Vec<Effect> {
    if app.dialog.is_some() || app.help {
        app.mouse.drag = None;
        return Vec::new();
    }
    let target = hit(app, area, ev.column, ev.row);
    match ev.kind {
        MouseEventKind::Down(MouseButton::Left) => {
            app.mouse.drag = None;
            app.mouse.column = match target {
                Some(Target::Column(v)) => Some(v),
                _ => None,
            };
            app.mouse.cell = match target {
                Some(Target::MapCell { ix, upper, .. }) => Some((ix, upper)),
                _ => None,
            };
            match target {
                Some(t) => click(app, t),
                None => Vec::new(),
            }
        }
        MouseEventKind::Drag(MouseButton::Left) => match app.mouse.drag {
            Some(i) => match track_of(area, i) {
                Some(t) => {
                    let v = value_at(&table()[i], t, ev.column);
                    app.dirty = true;
                    app.set_slider(i, v)
                }
                None => Vec::new(),
            },
            None => Vec::new(),
        },
        MouseEventKind::Up(_) => {
            app.mouse.drag = None;
            if let (Some(a), Some(Target::MapCell { ix, upper, .. })) =
                (app.mouse.cell.take(), target)
                && a != (ix, upper)
            {
                return map_drag(app, a, (ix, upper));
            }
            match (app.mouse.column.take(), target) {
                (Some(a), Some(Target::Column(b))) if a != b => {
                    app.dirty = true;
                    let steps = app.sweep.window_for(app.focused()).steps;
                    let w = crate::tui::sweep::Window {
                        from: a.min(b),
                        to: a.max(b),
                        steps,
                    };
                    app.set_sweep_window(w, true)
                }
                _ => Vec::new(),
            }
        }
        MouseEventKind::ScrollUp | MouseEventKind::ScrollDown => match target {
            Some(Target::Slider(i) | Target::Track { index: i, .. }) => {
                app.dirty = true;
                let mut fx = app.focus_slider(i);
                fx.extend(app.step(false, ev.kind == MouseEventKind::ScrollUp));
                fx
            }
            _ => Vec::new(),
        },
        _ => Vec::new(),
    }
}

/// A drag over the map from cell `a` to cell `b`: the map of the cells
/// between (their values at the ends), onto the zoom stack.
fn map_drag(app: &mut App, a: (usize, usize), b: (usize, usize)) -> Vec<Effect> {
    let Some(m) = &app.map.open else {
        return Vec::new();
    };
    let (xs, ys) = (m.spec.x.values(), m.spec.y.values());
    let nums = [
        xs[a.0.min(b.0)],
        xs[a.0.max(b.0)],
        ys[a.1.min(b.1)],
        ys[a.1.max(b.1)],
    ];
    if nums[0] == nums[1] || nums[2] == nums[3] {
        return Vec::new(); // one row or column: a click, not a window
    }
    app.dirty = true;
    match app.map.set_window(&nums, &app.preset) {
        Ok(jobs) => jobs.into_iter().map(Effect::Map).collect(),
        Err(e) => {
            app.note(crate::tui::note::error(e));
            Vec::new()
        }
    }
}

/// A left click on `target`.
fn click(app: &mut App, target: Target) -> Vec<Effect> {
    app.dirty = true;
    match target {
        Target::Slider(i) => app.focus_slider(i),
        Target::Track { index, value } => {
            app.mouse.drag = Some(index);
            let mut fx = app.focus_slider(index);
            fx.extend(app.set_slider(index, value));
            fx
        }
        Target::MapCell { ix, upper, lower } => {
            let Some(m) = app.map.open.as_mut() else {
                return Vec::new();
            };
            let iy = if m.cursor == (ix, upper) && lower != upper {
                lower
            } else {
                upper
            };
            m.cursor = (ix, iy);
            let point = m.cursor_point();
            app.load_point(point)
        }
        Target::Column(v) => {
            let i = app.focus;
            app.set_slider(i, v)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crossterm::event::KeyModifiers;
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use ratatui::style::Color;

    use crate::tui::app::Msg;
    use crate::tui::fixtures::{fixed_app, fixed_sweep};
    use crate::tui::map::tests::app_with_map;
    use crate::tui::sliders::Step;

    const SIZES: [(u16, u16); 2] = [(80, 24), (100, 30)];

    fn mouse(kind: MouseEventKind, x: u16, y: u16, (w, h): (u16, u16)) -> Msg {
        Msg::Mouse {
            event: MouseEvent {
                kind,
                column: x,
                row: y,
                modifiers: KeyModifiers::NONE,
            },
            width: w,
            height: h,
        }
    }

    fn down(x: u16, y: u16, size: (u16, u16)) -> Msg {
        mouse(MouseEventKind::Down(MouseButton::Left), x, y, size)
    }

    fn render(app: &App, (w, h): (u16, u16)) -> Terminal<TestBackend> {
        let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
        t.draw(|f| f.render_widget(app, f.area())).unwrap();
        t
    }

    fn area((w, h): (u16, u16)) -> Rect {
        Rect::new(0, 0, w, h)
    }

    /// The rows of the slider panel on a screen of `size`.
    fn slider_rows(size: (u16, u16)) -> Vec<crate::tui::sliders::panel::SliderRow> {
        rows(screen(area(size)).unwrap().sliders)
    }

    fn sims(fx: &[Effect]) -> usize {
        fx.iter().filter(|e| matches!(e, Effect::Sim(_))).count()
    }

    #[test]
    fn every_slider_line_and_bar_is_found_where_it_is_drawn() {
        for size in SIZES {
            let app = fixed_app();
            let t = render(&app, size);
            let buf = t.backend().buffer();
            let rows = slider_rows(size);
            assert_eq!(
                rows.len(),
                table().len(),
                "{size:?}: every slider has a line"
            );
            for r in &rows {
                let def = &table()[r.index];
                let line: String = (0..size.0).map(|x| buf[(x, r.y)].symbol()).collect();
                assert!(line.contains(def.label), "{size:?}: {line:?}");
                assert_eq!(hit(&app, area(size), 5, r.y), Some(Target::Slider(r.index)));
                assert_eq!(r.track.is_some(), def.primary, "{}", def.label);
                let Some(t) = r.track else { continue };
                // The track's ends are the explore range's ends, and beyond
                // them (the labels) the nearer end.
                let (lo, hi) = def.explore;
                let at = |x| match hit(&app, area(size), x, t.y) {
                    Some(Target::Track { index, value }) if index == r.index => value,
                    other => panic!("{size:?} {}: {other:?}", def.label),
                };
                assert_eq!(at(t.x), lo);
                assert!((at(t.x + t.len - 1) - hi).abs() < 1e-12, "{}", def.label);
                assert_eq!(at(t.x - 2), lo);
                assert!((at(t.x + t.len + 1) - hi).abs() < 1e-12);
                // The knob is drawn on the track: one of ● or ◆ in it.
                let knobs = (t.x..t.x + t.len)
                    .filter(|&x| matches!(buf[(x, t.y)].symbol(), "●" | "◆"))
                    .count();
                assert_eq!(knobs, 1, "{size:?} {}", def.label);
            }
            // The border and the regime panel are nothing.
            let s = screen(area(size)).unwrap();
            assert_eq!(hit(&app, area(size), 0, rows[0].y), None);
            assert_eq!(hit(&app, area(size), 3, s.regime.y + 2), None);
            assert_eq!(hit(&app, area(size), s.right.x + 5, 5), None, "charts");
        }
        // Too small a screen: nothing to hit.
        assert_eq!(hit(&fixed_app(), area((79, 24)), 5, 2), None);
    }

    #[test]
    fn a_click_on_a_bar_puts_the_knob_under_the_pointer() {
        for size in SIZES {
            for r in slider_rows(size) {
                let Some(t) = r.track else { continue };
                let def = &table()[r.index];
                for x in t.x..t.x + t.len {
                    let mut app = fixed_app();
                    let fx = app.update(down(x, t.y, size));
                    assert_eq!(app.focus, r.index);
                    let v = app.value(r.index);
                    assert!(v.is_finite(), "{}", def.label);
                    app.preset.validate().unwrap();
                    if let Step::Add(d) = def.fine {
                        let k = v / d;
                        assert!(
                            (k - k.round()).abs() < 1e-6,
                            "{} = {v} off the grid",
                            def.label
                        );
                    }
                    let changed = v != fixed_app().value(r.index);
                    assert_eq!(sims(&fx), usize::from(changed), "{} at {x}", def.label);
                    let screen = render(&app, size);
                    let buf = screen.backend().buffer();
                    let knob = (t.x..t.x + t.len).find(|&c| buf[(c, t.y)].symbol() == "●");
                    assert_eq!(knob, Some(x), "{size:?} {} = {v}", def.label);
                }
            }
        }
    }

    #[test]
    fn a_drag_that_began_on_a_bar_sets_that_slider_until_released() {
        let size = (80, 24);
        let rows = slider_rows(size);
        let speed = rows[2].track.unwrap();
        let mut app = fixed_app();
        app.update(down(speed.x + 3, speed.y, size));
        assert_eq!((app.focus, app.mouse.drag), (2, Some(2)));
        let at_3 = app.value(2);
        // Dragging right, off the row (over the damping bar): still speed.
        let fx = app.update(mouse(
            MouseEventKind::Drag(MouseButton::Left),
            speed.x + 10,
            speed.y + 2,
            size,
        ));
        assert_eq!(sims(&fx), 1);
        assert!(app.value(2) > at_3);
        assert_eq!(app.value(3), fixed_app().value(3), "damping untouched");
        // Past the end: the explore range's maximum, no further.
        app.update(mouse(MouseEventKind::Drag(MouseButton::Left), 79, 0, size));
        assert_eq!(app.value(2), table()[2].explore.1);
        let fx = app.update(mouse(MouseEventKind::Drag(MouseButton::Left), 79, 1, size));
        assert!(fx.is_empty(), "no change, no job");
        // Released: a later drag does nothing.
        app.update(mouse(MouseEventKind::Up(MouseButton::Left), 79, 1, size));
        assert_eq!(app.mouse.drag, None);
        let fx = app.update(mouse(
            MouseEventKind::Drag(MouseButton::Left),
            speed.x,
            speed.y,
            size,
        ));
        assert!(fx.is_empty());
        assert_eq!(app.value(2), table()[2].explore.1);
        // A drag that began on a label line moves nothing.
        app.update(down(5, rows[0].y, size));
        assert_eq!((app.focus, app.mouse.drag), (0, None));
        let before = app.preset.clone();
        app.update(mouse(
            MouseEventKind::Drag(MouseButton::Left),
            speed.x,
            rows[0].track.unwrap().y,
            size,
        ));
        assert_eq!(app.preset, before);
    }

    #[test]
    fn the_wheel_steps_the_slider_under_it_and_a_click_focuses() {
        let size = (100, 30);
        let rows = slider_rows(size);
        let mut app = fixed_app();
        let fx = app.update(down(6, rows[3].y, size));
        assert_eq!(app.focus, 3);
        assert!(fx.is_empty(), "focus alone computes nothing");
        // The wheel over the torque line: focus it and step it as → and ←
        // do (0.059 → 0.06 onto the step grid, then 0.055).
        let torque = rows[4].y;
        let key = |app: &App, code| {
            let mut by_key = app.clone();
            by_key.update(Msg::Key(crossterm::event::KeyEvent::new(
                code,
                KeyModifiers::NONE,
            )));
            by_key.value(4)
        };
        let fx = app.update(mouse(MouseEventKind::ScrollUp, 10, torque, size));
        assert_eq!(app.focus, 4);
        assert_eq!(sims(&fx), 1);
        assert_eq!(app.value(4), 0.06);
        let want = key(&app, crossterm::event::KeyCode::Left);
        app.update(mouse(MouseEventKind::ScrollDown, 10, torque, size));
        assert_eq!(app.value(4), want);
        assert_eq!(want, 0.055);
        // At the schema's minimum the same message as a key's step, no NaN.
        for _ in 0..100 {
            app.update(mouse(MouseEventKind::ScrollDown, 10, rows[0].y, size));
        }
        assert_eq!(app.value(0), 0.0);
        assert!(
            app.message.as_ref().unwrap().0.contains("minimum"),
            "{:?}",
            app.message
        );
        // The focused line is marked on screen.
        let t = render(&app, size);
        let line: String = (0..size.0)
            .map(|x| t.backend().buffer()[(x, rows[0].y)].symbol())
            .collect();
        assert!(line.contains("▶ backlash b"), "{line}");
        // A dialog is modal: the mouse does nothing.
        app.update(Msg::Key(crossterm::event::KeyEvent::new(
            crossterm::event::KeyCode::Char('s'),
            KeyModifiers::NONE,
        )));
        let before = app.clone();
        app.update(down(6, rows[2].y, size));
        assert_eq!(app, before);
    }

    #[test]
    fn a_click_on_a_map_cell_loads_it_and_a_second_click_the_lower_half() {
        for size in SIZES {
            let mut app = app_with_map();
            let parts = MapAreas::new(screen(area(size)).unwrap().right, false).unwrap();
            let m = app.map.open.as_ref().unwrap();
            let g = Grid::new(parts.grid, m.spec.x.n, m.spec.y.n).unwrap();
            let (xs, ys) = (m.spec.x.values(), m.spec.y.values());
            let (xk, yk) = (m.spec.x.key.clone(), m.spec.y.key.clone());
            // Every cell of the grid is under some character.
            let mut seen = vec![false; m.spec.x.n * m.spec.y.n];
            for y in g.y0..g.y0 + g.rows as u16 {
                for x in g.x0..g.x0 + g.cols as u16 {
                    let Some(Target::MapCell { ix, upper, lower }) = hit(&app, area(size), x, y)
                    else {
                        panic!("{size:?}: ({x}, {y}) is in the grid");
                    };
                    seen[upper * g.nx + ix] = true;
                    seen[lower * g.nx + ix] = true;
                }
            }
            assert!(seen.iter().all(|s| *s), "{size:?}: a cell no click reaches");
            // Click a character: the upper cell is the cursor (white, the
            // upper half), its point is loaded.
            let (x, y) = (g.x0 + 3 * g.sx as u16, g.y0 + 2);
            let Some(Target::MapCell { ix, upper, lower }) = hit(&app, area(size), x, y) else {
                panic!()
            };
            let fx = app.update(down(x, y, size));
            assert!(sims(&fx) >= 1, "the point is simulated: {fx:?}");
            assert_eq!(app.map.open.as_ref().unwrap().cursor, (ix, upper));
            let near = |app: &App, key: &str, v: f64| {
                let got = app.preset.get_f64(key).unwrap();
                assert!(
                    (got - v).abs() <= 1e-9 * v.abs().max(1e-9),
                    "{key} {got} vs {v}"
                );
            };
            near(&app, &xk, xs[ix]);
            near(&app, &yk, ys[upper]);
            let t = render(&app, size);
            let cell = &t.backend().buffer()[(x, y)];
            assert_eq!((cell.symbol(), cell.fg), ("▀", Color::White), "{size:?}");
            let text: String = t
                .backend()
                .buffer()
                .content()
                .iter()
                .map(|c| c.symbol())
                .collect();
            assert!(text.contains("current point"), "{size:?}");
            // The same character again: the lower cell.
            if lower != upper {
                app.update(down(x, y, size));
                assert_eq!(app.map.open.as_ref().unwrap().cursor, (ix, lower));
                near(&app, &yk, ys[lower]);
                let t = render(&app, size);
                assert_eq!(t.backend().buffer()[(x, y)].bg, Color::White);
            }
            // Off the grid (the labels, the evidence): nothing.
            assert_eq!(hit(&app, area(size), g.x0 - 1, y), None);
            assert_eq!(hit(&app, area(size), x, parts.evidence.y), None);
        }
    }

    #[test]
    fn a_click_in_the_bifurcation_diagram_loads_that_columns_value() {
        for size in SIZES {
            let mut app = fixed_app();
            app.focus = 1;
            app.view = View::Bifurcation;
            app.sweep.job.result = Some(fixed_sweep());
            app.sweep.basis = Some((
                table()[1].key.to_string(),
                app.preset.clone(),
                app.sweep.direction,
                crate::tui::sweep::Window::explore(&table()[1]),
            ));
            let right = screen(area(size)).unwrap().right;
            let y = right.y + right.height / 2;
            let columns: Vec<(u16, f64)> = (right.x..right.right())
                .filter_map(|x| match hit(&app, area(size), x, y) {
                    Some(Target::Column(v)) => Some((x, v)),
                    _ => None,
                })
                .collect();
            assert!(columns.len() > 20, "{size:?}: {} columns", columns.len());
            // Left to right, from the sweep's start to its end.
            assert_eq!(columns.first().unwrap().1, 0.0);
            assert!((columns.last().unwrap().1 - 0.3).abs() < 1e-12);
            assert!(columns.windows(2).all(|w| w[0].1 <= w[1].1));
            // Click a column: the value is loaded, the sweep kept, and the
            // "now" line is drawn in the clicked column.
            for &(x, v) in columns.iter().step_by(7) {
                let fx = app.update(down(x, y, size));
                assert!(fx.iter().all(|e| !matches!(e, Effect::Sweep(_))));
                assert!((app.value(1) - v).abs() < 1e-12, "{size:?}");
                let t = render(&app, size);
                let buf = t.backend().buffer();
                let now_cols: Vec<u16> = (right.x..right.right())
                    .filter(|&c| {
                        let cell = &buf[(c, y)];
                        cell.symbol() != " " && (cell.fg == Color::White || cell.bg == Color::White)
                    })
                    .collect();
                assert_eq!(now_cols, vec![x], "{size:?}: value {v}");
            }
            // Outside the plot (the title, the y labels): nothing.
            assert_eq!(hit(&app, area(size), right.x + 1, y), None);
            assert_eq!(hit(&app, area(size), columns[3].0, right.y), None);
            // Another parameter's sweep: no column to load.
            app.focus = 2;
            assert_eq!(hit(&app, area(size), columns[3].0, y), None);
        }
    }
}
