//! The bifurcation curves drawn over the map's cells, and the overlay's
//! line under the map's head: its progress, its error, the statement that
//! the window holds no curve, or its legend.
//!
//! Each curve is drawn as a chain of one glyph per character cell it
//! passes through, in its kind's style ([`theme::CURVE_LP`] `×`,
//! [`theme::CURVE_PD`] `•`, [`theme::CURVE_GR`] `+`, on black), and each
//! codimension-two point as `*` in the special points' style. Positions
//! follow the cells' layout ([`Grid`]): the value of cell `i` is at the
//! middle of its `sx` columns and `hy` half rows, so a curve crosses the
//! cells it separates. Points outside the window and non-finite ones are
//! not drawn; the cursor's and the current point's cells stay visible.

use gearscope::orbit::SpecialKind;
use gearscope::orbit::curves::{Codim2, CurveSet};
use gearscope::regime_map::Axis;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::MapState;
use super::curves::{CurvesState, MAX_PERIOD};
use super::panel::Grid;
use crate::tui::theme;
use crate::tui::widgets::fit_items;

/// The glyph and style of a curve of `kind`.
pub fn curve_glyph(kind: SpecialKind) -> (char, Style) {
    match kind {
        SpecialKind::Fold => ('×', theme::CURVE_LP),
        SpecialKind::PeriodDoubling => ('•', theme::CURVE_PD),
        _ => ('+', theme::CURVE_GR),
    }
}

/// The glyph of a codimension-two point.
pub const CODIM2_GLYPH: char = '*';

/// Where the value `v` of axis `a` lies in cells (0 at the first cell's
/// value, `n − 1` at the last's); `None` outside the axis or not finite.
fn cells_at(a: &Axis, v: f64) -> Option<f64> {
    let span = a.to - a.from;
    let f = (v - a.from) / span * (a.n.max(2) - 1) as f64;
    let n1 = (a.n.max(1) - 1) as f64;
    (f.is_finite() && (-0.5..=n1 + 0.5).contains(&f)).then_some(f)
}

/// The character (column, row) of the point `(x, y)` in grid `g` of map `m`.
fn char_at(m: &MapState, g: &Grid, x: f64, y: f64) -> Option<(usize, usize)> {
    let fx = cells_at(&m.spec.x, x)?;
    let fy = cells_at(&m.spec.y, y)?;
    let c = ((fx + 0.5) * g.sx as f64).floor();
    let h = ((g.ny as f64 - 1.0 - fy + 0.5) * g.hy as f64).floor();
    let (c, r) = (c.max(0.0) as usize, (h.max(0.0) as usize) / 2);
    (c < g.cols && r < g.rows).then_some((c, r))
}

/// The characters a polyline passes through (each once per segment,
/// sampled at half a character).
fn trace(m: &MapState, g: &Grid, pts: &[(f64, f64)]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut push = |p: Option<(usize, usize)>| {
        if let Some(p) = p
            && out.last() != Some(&p)
        {
            out.push(p);
        }
    };
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let pts: Vec<&(f64, f64)> = pts.iter().filter(finite).collect();
    for w in pts.windows(2) {
        let ((x0, y0), (x1, y1)) = (*w[0], *w[1]);
        let span = |a: &Axis, d: f64| (d / (a.to - a.from) * a.n as f64).abs();
        let cols = span(&m.spec.x, x1 - x0) * g.sx as f64;
        let rows = span(&m.spec.y, y1 - y0) * g.hy as f64 / 2.0;
        let n = (2.0 * cols.max(rows)).ceil().clamp(1.0, 4096.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            push(char_at(m, g, x0 + t * (x1 - x0), y0 + t * (y1 - y0)));
        }
    }
    if let [only] = pts.as_slice() {
        push(char_at(m, g, only.0, only.1));
    }
    out
}

/// Draw `set`'s curves and codimension-two points over the cells of grid
/// `g`, leaving the characters of the cells in `keep` (the cursor, the
/// current point) as they are.
pub fn draw(set: &CurveSet, m: &MapState, g: &Grid, keep: &[(usize, usize)], buf: &mut Buffer) {
    let kept = |(c, r): (usize, usize)| {
        [2 * r, 2 * r + 1]
            .iter()
            .any(|&h| g.cell(c, h).is_some_and(|cell| keep.contains(&cell)))
    };
    let mut put = |(c, r): (usize, usize), ch: char, style: Style| {
        if kept((c, r)) {
            return;
        }
        if let Some(cell) = buf.cell_mut((g.x0 + c as u16, g.y0 + r as u16)) {
            cell.set_char(ch).set_style(style);
        }
    };
    for cv in &set.curves {
        let (ch, style) = curve_glyph(cv.kind);
        let pts: Vec<(f64, f64)> = cv.points.iter().map(|p| (p.x, p.y)).collect();
        for at in trace(m, g, &pts) {
            put(at, ch, style);
        }
    }
    for q in &set.codim2 {
        if let Some(at) = char_at(m, g, q.x, q.y) {
            put(at, CODIM2_GLYPH, theme::SPECIAL_MARK);
        }
    }
}

/// The legend items of `set`: each kind drawn with its count, the
/// codimension-two points by label, then the wall time.
fn legend(set: &CurveSet, elapsed_ms: Option<u128>) -> Vec<(u8, Vec<Span<'static>>)> {
    let mut items = Vec::new();
    for kind in [
        SpecialKind::Fold,
        SpecialKind::PeriodDoubling,
        SpecialKind::Grazing,
    ] {
        let n = set.curves.iter().filter(|c| c.kind == kind).count();
        if n > 0 {
            let (ch, style) = curve_glyph(kind);
            items.push((
                0,
                vec![
                    Span::styled(ch.to_string(), style),
                    Span::raw(format!("{} {n}", kind.label())),
                ],
            ));
        }
    }
    let mut labels: Vec<&str> = Vec::new();
    for q in &set.codim2 {
        let l = q.kind.label();
        if !labels.contains(&l) {
            labels.push(l);
        }
    }
    for l in labels {
        let n = set
            .codim2
            .iter()
            .filter(|q: &&Codim2| q.kind.label() == l)
            .count();
        items.push((
            1,
            vec![
                Span::styled(CODIM2_GLYPH.to_string(), theme::SPECIAL_MARK),
                Span::raw(format!("{l} {n}")),
            ],
        ));
    }
    if let Some(ms) = elapsed_ms {
        let time = format!("{:.1} s", ms as f64 / 1e3);
        items.push((2, vec![Span::styled(time, theme::DIM)]));
    }
    items
}

/// The overlay's line for map `m`: progress, error, none found, or legend.
pub fn status(c: &CurvesState, m: &MapState, area: Rect, buf: &mut Buffer) {
    if !c.is_for(m) {
        return;
    }
    let line = if c.job.running {
        let p = c.progress;
        Line::styled(
            format!(
                "curves {}/{} lines · {} curves · {} points",
                p.lines.min(super::curves::SEEDS),
                super::curves::SEEDS,
                p.curves,
                p.points
            ),
            theme::BUSY,
        )
    } else if let Some(e) = &c.job.error {
        Line::styled(format!("curves failed: {e}"), theme::ERROR)
    } else if let Some(set) = c.for_map(m) {
        if set.curves.is_empty() && set.codim2.is_empty() {
            Line::styled(
                format!("no bifurcation curves of periods ≤ {MAX_PERIOD} in this window"),
                theme::DIM,
            )
        } else {
            let mut items = vec![(3, vec![Span::styled("curves", theme::DIM)])];
            items.extend(legend(set, c.job.elapsed_ms));
            fit_items(items, Span::raw(" "), area.width as usize)
        }
    } else {
        return;
    };
    line.render(area, buf);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::app::{App, Effect, Msg};
    use crate::tui::fixtures::snapshot;
    use crate::tui::job::{Command, JobMsg};
    use crate::tui::map::tests::{app_with_map, press};
    use crossterm::event::KeyCode;
    use gearscope::orbit::curves::{Codim2Kind, Curve, CurvePoint};
    use gearscope::preset::Preset;
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;

    #[test]
    fn a_value_lands_in_its_cell_and_outside_values_are_dropped() {
        let m = MapState::new(1, 0, 1, &Preset::default());
        let g = Grid::new(Rect::new(0, 0, 70, 11), m.spec.x.n, m.spec.y.n).unwrap();
        let (x, y) = (m.spec.x.values(), m.spec.y.values());
        for (ix, iy) in [(0, 0), (5, 7), (m.spec.x.n - 1, m.spec.y.n - 1)] {
            let (c, r) = char_at(&m, &g, x[ix], y[iy]).unwrap();
            let cells = [g.cell(c, 2 * r), g.cell(c, 2 * r + 1)];
            assert!(cells.contains(&Some((ix, iy))), "{ix},{iy}: {cells:?}");
        }
        let span = m.spec.x.to - m.spec.x.from;
        assert_eq!(char_at(&m, &g, m.spec.x.to + span, y[0]), None);
        assert_eq!(char_at(&m, &g, f64::NAN, y[0]), None);
        // A segment across the window passes through every column.
        let path = trace(
            &m,
            &g,
            &[(x[0], y[3]), (f64::NAN, 0.0), (x[x.len() - 1], y[3])],
        );
        let cols: std::collections::BTreeSet<usize> = path.iter().map(|p| p.0).collect();
        assert!(cols.len() >= g.cols - g.sx, "{} of {}", cols.len(), g.cols);
        assert!(path.iter().all(|p| p.1 == path[0].1), "one row");
    }

    fn curve(kind: SpecialKind, period: usize, pts: &[(f64, f64)]) -> Curve {
        Curve {
            kind,
            period,
            points: pts
                .iter()
                .map(|&(x, y)| CurvePoint {
                    x,
                    y,
                    multipliers: [[-1.0, 0.0], [-0.2, 0.0]],
                    state: [1.0, 0.0],
                })
                .collect(),
            ends: ["left the rectangle".into(), "left the rectangle".into()],
            seed: [pts[0].0, pts[0].1],
        }
    }

    /// Curves over the map's window: a PD curve between the period-1 and
    /// the chaotic halves of the fake map, an LP curve on a diagonal with a
    /// NaN point, a grazing curve along the top and a cusp on the LP curve.
    fn fake_set(m: &MapState, spec: gearscope::orbit::curves::CurveSpec) -> CurveSet {
        let (x, y) = (m.spec.x.values(), m.spec.y.values());
        let mid = 0.5 * (x[15] + x[16]);
        let (xl, yl) = (x[x.len() - 1], y[y.len() - 1]);
        CurveSet {
            spec,
            curves: vec![
                curve(SpecialKind::PeriodDoubling, 1, &[(mid, y[0]), (mid, yl)]),
                curve(
                    SpecialKind::Fold,
                    2,
                    &[(x[0], y[0]), (f64::NAN, f64::NAN), (x[12], y[12])],
                ),
                curve(SpecialKind::Grazing, 1, &[(x[20], y[17]), (xl, y[17])]),
            ],
            codim2: vec![Codim2 {
                kind: Codim2Kind::Cusp,
                x: x[6],
                y: y[6],
                period: 2,
                curve: 1,
            }],
            notes: Vec::new(),
            seeds: [3, 0],
            solver_steps: 1000,
        }
    }

    /// The map with the overlay turned on: the app and its curves job.
    fn with_curves() -> (App, u64, Box<super::super::curves::CurvesJob>) {
        let mut app = app_with_map();
        let fx = app.update(press(KeyCode::Char('C')));
        let Some(Effect::Curves(Command::Start { gen_, job })) = fx.into_iter().next() else {
            panic!("C starts the curves of the map's window");
        };
        (app, gen_, job)
    }

    fn screen(app: &App) -> (Terminal<TestBackend>, String) {
        let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
        t.draw(|f| f.render_widget(app, f.area())).unwrap();
        let buf = t.backend().buffer();
        let text = (0..24)
            .map(|y| (0..80).map(|x| buf[(x, y)].symbol()).collect::<String>() + "\n")
            .collect();
        (t, text)
    }

    #[test]
    fn map_view_with_curves_80x24() {
        let (mut app, gen_, job) = with_curves();
        let m = app.map.open.clone().unwrap();
        assert_eq!(
            (job.spec.x.as_str(), job.spec.y.as_str()),
            (m.spec.x.key.as_str(), m.spec.y.key.as_str())
        );
        let set = fake_set(&m, job.spec.clone());
        app.update(Msg::Curves(JobMsg::done(gen_, Ok(Box::new(set)), 2345)));
        let (t, text) = screen(&app);
        snapshot!("map_view__tests", "map_view_with_curves_80x24", t.backend());
        assert!(!text.contains("NaN"), "{text}");
        assert!(
            text.contains("PD 1") && text.contains("LP 1") && text.contains("GR 1"),
            "{text}"
        );
        assert!(text.contains("CP 1"), "the cusp in the legend\n{text}");
        let buf = t.backend().buffer();
        let styled = |ch: &str, style: Style| {
            buf.content()
                .iter()
                .filter(|c| c.symbol() == ch && c.fg == style.fg.unwrap())
                .count()
        };
        // The PD curve spans the grid's rows, in its own glyph and colour.
        assert!(styled("•", theme::CURVE_PD) >= 9, "{text}");
        assert!(styled("×", theme::CURVE_LP) >= 4, "{text}");
        assert!(styled("+", theme::CURVE_GR) >= 8, "{text}");
        assert!(styled("*", theme::SPECIAL_MARK) >= 1, "{text}");
        // The PD curve lies between the period-1 and the chaotic cells.
        let (g, row) = {
            let right = crate::tui::app::screen::screen(buf.area).unwrap().right;
            let parts = super::super::panel::MapAreas::new(right, true).unwrap();
            (Grid::new(parts.grid, m.spec.x.n, m.spec.y.n).unwrap(), 2u16)
        };
        let y = g.y0 + row;
        let pd: Vec<u16> = (g.x0..g.x0 + g.cols as u16)
            .filter(|&x| buf[(x, y)].symbol() == "•")
            .collect();
        assert_eq!(pd.len(), 1, "{text}");
        let col = usize::from(pd[0] - g.x0);
        let side = |c: usize| g.cell(c, 2 * usize::from(row)).unwrap().0;
        assert!(side(col - 1) <= 15 && side(col + 1) >= 16, "{text}");
    }

    #[test]
    fn progress_failure_and_an_empty_window_are_said_and_c_turns_it_off() {
        let (mut app, gen_, job) = with_curves();
        let p = gearscope::orbit::curves::Progress {
            lines: 1,
            curves: 2,
            points: 57,
        };
        app.update(Msg::Curves(JobMsg::update(gen_, p)));
        let (_, text) = screen(&app);
        assert!(
            text.contains("curves 1/2 lines · 2 curves · 57 points"),
            "{text}"
        );
        // Off while running: cancelled, the line gone.
        let fx = app.update(press(KeyCode::Char('C')));
        assert_eq!(fx, vec![Effect::Curves(Command::Cancel)]);
        assert!(!screen(&app).1.contains("lines ·"));
        // On again: a new job; it finds nothing.
        let fx = app.update(press(KeyCode::Char('C')));
        let Some(Effect::Curves(Command::Start { gen_: g2, .. })) = fx.into_iter().next() else {
            panic!("restarts");
        };
        let m = app.map.open.clone().unwrap();
        let mut empty = fake_set(&m, job.spec.clone());
        empty.curves.clear();
        empty.codim2.clear();
        app.update(Msg::Curves(JobMsg::done(g2, Ok(Box::new(empty)), 10)));
        let text = screen(&app).1;
        assert!(
            text.contains("no bifurcation curves of periods ≤ 2"),
            "{text}"
        );
        // A zoom restarts the curves on the new window; its failure is said.
        let fx = app.update(press(KeyCode::Char('z')));
        let Some(Effect::Curves(Command::Start { gen_: g3, job: j3 })) =
            fx.into_iter().find(|e| matches!(e, Effect::Curves(_)))
        else {
            panic!("the zoomed window gets its curves");
        };
        assert!(
            j3.spec.x_range[1] - j3.spec.x_range[0] < job.spec.x_range[1] - job.spec.x_range[0]
        );
        let why = "operating.speed_rpm does not reach the equation";
        app.update(Msg::Curves(JobMsg::done(g3, Err(why.into()), 10)));
        let text = screen(&app).1;
        assert!(
            text.contains("curves failed: operating.speed_rpm"),
            "{text}"
        );
        assert!(app.message.as_ref().is_some_and(|n| n.0.contains(why)));
        // Closing the map with a job running cancels it.
        app.update(press(KeyCode::Char('x')));
        let fx = app.update(press(KeyCode::Esc));
        assert!(fx.contains(&Effect::Curves(Command::Cancel)), "{fx:?}");
    }

    /// The job refuses, before any work, keys the preset's `[dimensionless]`
    /// table overrides and work over the budget, naming the key.
    #[test]
    fn the_job_refuses_an_overridden_key_and_work_over_the_budget() {
        use crate::tui::job::{JobCtx, Task};
        let run = |job: &super::super::curves::CurvesJob| {
            let cancel = std::sync::atomic::AtomicBool::new(false);
            let cache = gearscope::physical::StiffnessCache::new();
            let post = |_: gearscope::orbit::curves::Progress| {};
            job.run(&JobCtx {
                cancel: &cancel,
                cache: &cache,
                post: &post,
                pool: None,
            })
        };
        let mut p = Preset::default();
        p.set_f64("dimensionless.omega", 0.8).unwrap();
        let speed = crate::tui::sliders::table()
            .iter()
            .position(|d| d.key == "operating.speed_rpm")
            .unwrap();
        let m = MapState::new(1, speed, 1, &p);
        let e = run(&super::super::curves::CurvesJob::for_map(&m)).unwrap_err();
        assert!(
            e.contains("operating.speed_rpm") && e.contains("[dimensionless]"),
            "{e}"
        );
        assert!(!e.contains("--x"), "no command-line flags: {e}");
        let mut p = Preset::default();
        p.solver.max_steps = 1000;
        let m = MapState::new(1, 0, 1, &p);
        let e = run(&super::super::curves::CurvesJob::for_map(&m)).unwrap_err();
        assert!(e.contains("solver.max_steps") && e.contains("1000"), "{e}");
    }
}
