//! The map view: the regime map over two sliders drawn with half-blocks (two
//! cells per character, `▀` with the upper cell as foreground and the lower
//! one as background), in the 16 named colours, with the cursor (white), the
//! current point (grey), the progress or the legend on top and the cursor
//! cell's evidence below.
//!
//! Layout: y grows upwards; each cell is `sx` characters wide and `hy` half
//! rows tall, the largest integers that fit. Cells not computed yet stay
//! blank. With the curves overlay on (`C`), a second head line holds its
//! progress or legend and the curves are drawn over the cells
//! ([`super::overlay`]).

use gearscope::analysis::RegimeKind;
use gearscope::regime_map::Cell;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{LineGauge, Widget};

use gearscope::preset::Preset;

use super::curves::CurvesState;
use super::{MapState, nearest, overlay};
use crate::tui::fmt::fmt_num;
use crate::tui::sliders::table;
use crate::tui::theme;
use crate::tui::widgets::{fit_items, note, panel};

/// The map panel: the open map, with the point of the current `preset`.
pub struct MapPanel<'a> {
    /// The map shown.
    pub map: &'a MapState,
    /// The curves overlay.
    pub curves: &'a CurvesState,
    /// The current preset (its point is marked).
    pub preset: &'a Preset,
}

/// Colour and short legend label of a cell's class.
pub fn class_color(c: &Cell) -> (Color, &'static str) {
    theme::map_class(c.regime, c.period)
}

/// The evidence of the cursor cell as short items: its class and numbers
/// (empty while not computed), then where it is.
fn evidence(preset: &Preset, m: &MapState) -> (Vec<String>, Vec<String>) {
    let (xd, yd) = (table()[m.xi], table()[m.yi]);
    let x = m.spec.x.values()[m.cursor.0];
    let y = m.spec.y.values()[m.cursor.1];
    let with_unit = |v: f64, u: &str| {
        if u.is_empty() {
            fmt_num(v)
        } else {
            format!("{} {u}", fmt_num(v))
        }
    };
    let mut at = vec![
        format!("{} {}", xd.label, with_unit(x, xd.unit())),
        format!("{} {}", yd.label, with_unit(y, yd.unit())),
    ];
    if m.cursor == point(preset, m) {
        at.push("current point".to_string());
    }
    let Some(c) = m.cursor_cell() else {
        return (vec!["not computed yet".to_string()], at);
    };
    let class = match (c.regime, c.period) {
        (RegimeKind::Periodic, Some(p)) => format!("period-{p}"),
        (k, _) => k.as_str().to_string(),
    };
    let o = |v: Option<f64>, d: usize| {
        v.filter(|v| v.is_finite())
            .map_or("—".to_string(), |v| format!("{v:.d$}").replace('-', "−"))
    };
    let gap = if c.dead_zone_fraction.is_finite() {
        format!("gap {:.0}%", 100.0 * c.dead_zone_fraction)
    } else {
        "gap —".to_string()
    };
    let what = vec![
        class,
        format!("λ1 {}", o(c.lyapunov, 3)),
        format!("K {}", o(c.zero_one_k, 2)),
        format!("impact {}", c.impact.as_str()),
        gap,
        format!("Poincaré x {}", o(c.poincare_x_mean, 3)),
    ];
    (what, at)
}

/// `items` joined by " · " into lines of at most `width` characters, whole
/// items to a line (an item longer than a line is cut with "…").
pub fn pack(items: &[String], width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for item in items {
        let item: String = if item.chars().count() > width {
            let mut cut: String = item.chars().take(width.saturating_sub(1)).collect();
            cut.push('…');
            cut
        } else {
            item.clone()
        };
        let need = line.chars().count() + 3 + item.chars().count();
        if line.is_empty() {
            line = item;
        } else if need <= width {
            line = format!("{line} · {item}");
        } else {
            lines.push(std::mem::replace(&mut line, item));
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Lines of evidence under the grid (the cell's numbers, then where it is).
pub const EVIDENCE_LINES: u16 = 5;

/// The evidence of the cursor cell in `area`: the numbers, then where.
fn render_evidence(preset: &Preset, m: &MapState, area: Rect, buf: &mut Buffer) {
    let w = area.width as usize;
    let (what, at) = evidence(preset, m);
    let mut lines: Vec<Line> = pack(&what, w)
        .into_iter()
        .map(|l| Line::styled(l, theme::VALUE))
        .collect();
    lines.extend(
        pack(&at, w)
            .into_iter()
            .map(|l| Line::styled(l, theme::DIM)),
    );
    for (i, line) in lines.into_iter().take(area.height as usize).enumerate() {
        let row = Rect {
            y: area.y + i as u16,
            height: 1,
            ..area
        };
        line.render(row, buf);
    }
}

/// The head line: progress while running, else the legend of classes present.
fn head(m: &MapState, area: Rect, buf: &mut Buffer) {
    if m.job.running {
        LineGauge::default()
            .filled_style(theme::BUSY)
            .unfilled_style(theme::DIM)
            .label(Line::styled(
                format!("mapping {:>3.0}% ", 100.0 * m.progress()),
                theme::BUSY,
            ))
            .ratio(m.progress().clamp(0.0, 1.0))
            .render(area, buf);
        return;
    }
    if let Some(e) = &m.job.error {
        Line::styled(format!("map failed: {e}"), theme::ERROR).render(area, buf);
        return;
    }
    let mut seen: Vec<(Color, &str)> = Vec::new();
    for c in m.cells.iter().flatten() {
        let k = class_color(c);
        if !seen.contains(&k) {
            seen.push(k);
        }
    }
    let order = ["1", "2", "3", "4", "5-8", ">8", "QP", "chaos", "?"];
    seen.sort_by_key(|(_, l)| order.iter().position(|o| o == l));
    // Whole items only, the classes first, then the time, then the
    // cursor's and the current point's colours.
    let swatch = |color: Color, label: String, style: Style| {
        vec![
            Span::styled("█", Style::new().fg(color)),
            Span::styled(label, style),
        ]
    };
    let mut items: Vec<(u8, Vec<Span<'static>>)> = seen
        .into_iter()
        .map(|(color, label)| (0, swatch(color, label.to_string(), Style::new())))
        .collect();
    for (color, label) in [(theme::MAP_CURSOR, "cursor"), (theme::MAP_POINT, "now")] {
        items.push((2, swatch(color, label.to_string(), theme::DIM)));
    }
    if let Some(ms) = m.job.elapsed_ms {
        let time = format!("{:.1} s", ms as f64 / 1e3);
        items.push((1, vec![Span::styled(time, theme::DIM)]));
    }
    fit_items(items, Span::raw(" "), area.width as usize).render(area, buf);
}

/// The colour of cell (ix, iy), with the cursor and the current point marked.
fn cell_color(m: &MapState, point: (usize, usize), ix: usize, iy: usize) -> Color {
    if (ix, iy) == m.cursor {
        return theme::MAP_CURSOR;
    }
    if (ix, iy) == point {
        return theme::MAP_POINT;
    }
    m.cells[iy * m.spec.x.n + ix]
        .as_ref()
        .map_or(theme::MAP_EMPTY, |c| class_color(c).0)
}

/// The cell of the current parameters (the nearest one).
fn point(preset: &Preset, m: &MapState) -> (usize, usize) {
    (
        nearest(&m.spec.x, preset.get_f64(&m.spec.x.key)),
        nearest(&m.spec.y, preset.get_f64(&m.spec.y.key)),
    )
}

/// Width of the y labels left of the grid.
const LABEL_W: u16 = 6;

/// Where the cells lie in the grid area: `sx` columns per cell, `hy` half
/// rows per cell, `cols` × `rows` characters from (`x0`, `y0`); the x labels
/// on the row below.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    /// Column of the first cell.
    pub x0: u16,
    /// Row of the top cells.
    pub y0: u16,
    /// Characters per cell along x.
    pub sx: usize,
    /// Half rows per cell along y.
    pub hy: usize,
    /// Characters drawn along x.
    pub cols: usize,
    /// Character rows drawn.
    pub rows: usize,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
}

impl Grid {
    /// The layout of `nx` × `ny` cells in `area`; `None` when it does not fit.
    pub fn new(area: Rect, nx: usize, ny: usize) -> Option<Grid> {
        if area.width <= LABEL_W + 4 || area.height < 3 || nx == 0 || ny == 0 {
            return None;
        }
        let avail_w = (area.width - LABEL_W) as usize;
        let avail_h2 = 2 * (area.height as usize - 1); // half rows, one line for x labels
        let sx = (avail_w / nx).max(1);
        let hy = (avail_h2 / ny).max(1);
        Some(Grid {
            x0: area.x + LABEL_W,
            y0: area.y,
            sx,
            hy,
            cols: (nx * sx).min(avail_w),
            rows: (ny * hy).div_ceil(2).min(area.height as usize - 1),
            nx,
            ny,
        })
    }

    /// The cell (ix, iy) drawn at character column `c` and half row `h`
    /// (0 = the top half of the first row); `None` past the cells.
    pub fn cell(&self, c: usize, h: usize) -> Option<(usize, usize)> {
        let ix = c / self.sx;
        (ix < self.nx && h < self.ny * self.hy).then(|| (ix, self.ny - 1 - h / self.hy))
    }

    /// The cells under the screen position (x, y): ix with the iy of the
    /// character's upper and lower half (the same when a cell spans both).
    pub fn at(&self, x: u16, y: u16) -> Option<(usize, usize, usize)> {
        let c = usize::from(x.checked_sub(self.x0)?);
        let r = usize::from(y.checked_sub(self.y0)?);
        if c >= self.cols || r >= self.rows {
            return None;
        }
        let (ix, upper) = self.cell(c, 2 * r)?;
        let lower = self.cell(c, 2 * r + 1).map_or(upper, |(_, iy)| iy);
        Some((ix, upper, lower))
    }
}

/// The grid with its axis labels, and the curves over it.
fn grid(preset: &Preset, m: &MapState, curves: &CurvesState, area: Rect, buf: &mut Buffer) {
    let Some(g) = Grid::new(area, m.spec.x.n, m.spec.y.n) else {
        note(area, buf, "enlarge the terminal", theme::DIM);
        return;
    };
    let point = point(preset, m);
    for r in 0..g.rows {
        for c in 0..g.cols {
            let half = |h: usize| -> Color {
                g.cell(c, h)
                    .map_or(theme::MAP_EMPTY, |(ix, iy)| cell_color(m, point, ix, iy))
            };
            let (top, bottom) = (half(2 * r), half(2 * r + 1));
            if let Some(cell) = buf.cell_mut((g.x0 + c as u16, g.y0 + r as u16)) {
                cell.set_char('▀').set_fg(top).set_bg(bottom);
            }
        }
    }
    if let Some(set) = curves.for_map(m) {
        overlay::draw(set, m, &g, &[m.cursor, point], buf);
    }
    let (nx, ny) = (g.nx, g.ny);
    let ys = m.spec.y.values();
    let xs = m.spec.x.values();
    let lab = |v: f64| {
        let s = fmt_num(v);
        s.chars().take(LABEL_W as usize - 1).collect::<String>()
    };
    buf.set_string(area.x, area.y, lab(ys[ny - 1]), theme::DIM);
    buf.set_string(area.x, area.y + g.rows as u16 - 1, lab(ys[0]), theme::DIM);
    let by = area.y + g.rows as u16;
    buf.set_string(g.x0, by, fmt_num(xs[0]), theme::DIM);
    let last = fmt_num(xs[nx - 1]);
    let lx = (g.x0 + g.cols as u16).saturating_sub(last.chars().count() as u16);
    buf.set_string(lx, by, last, theme::DIM);
}

/// Where the map panel's parts lie in the panel `area` (border included):
/// the head line, the grid, the evidence. `None` when too small.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MapAreas {
    /// Progress or legend.
    pub head: Rect,
    /// The curves overlay's line (when it is on).
    pub curves: Option<Rect>,
    /// The grid with its axis labels ([`Grid::new`] places the cells).
    pub grid: Rect,
    /// The cursor cell's evidence.
    pub evidence: Rect,
}

impl MapAreas {
    /// The parts of the panel `area`, with a line for the curves overlay
    /// when `curves`.
    pub fn new(area: Rect, curves: bool) -> Option<MapAreas> {
        let inner = panel(String::new()).inner(area);
        let extra = u16::from(curves);
        if inner.height < 3 + extra + EVIDENCE_LINES {
            return None;
        }
        let [head, lines, grid, evidence] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Length(extra),
            Constraint::Fill(1),
            Constraint::Length(EVIDENCE_LINES),
        ])
        .areas(inner);
        Some(MapAreas {
            head,
            curves: curves.then_some(lines),
            grid,
            evidence,
        })
    }
}

impl Widget for MapPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let m = self.map;
        let (xd, yd) = (table()[m.xi], table()[m.yi]);
        let unit = |u: &str| {
            if u.is_empty() {
                String::new()
            } else {
                format!(" [{u}]")
            }
        };
        let width = area.width.saturating_sub(2) as usize;
        let title = [
            format!(
                " map: {}{} × {}{} ",
                xd.label,
                unit(xd.unit()),
                yd.label,
                unit(yd.unit())
            ),
            format!(" map: {} × {} ", xd.label, yd.label),
            " map ".to_string(),
        ]
        .into_iter()
        .find(|t| t.chars().count() <= width)
        .unwrap_or_default();
        let hint = [
            " ←→↑↓ cell · Enter load · x y axes · C curves · Esc ",
            " Enter load · x y axes · C curves · Esc ",
            " C curves · Esc ",
        ]
        .into_iter()
        .find(|t| t.chars().count() <= width)
        .unwrap_or_default();
        let block = panel(title).title_bottom(Line::styled(hint, theme::DIM).right_aligned());
        block.render(area, buf);
        let Some(parts) = MapAreas::new(area, self.curves.on) else {
            return;
        };
        head(m, parts.head, buf);
        if let Some(line) = parts.curves {
            overlay::status(self.curves, m, line, buf);
        }
        grid(self.preset, m, self.curves, parts.grid, buf);
        render_evidence(self.preset, m, parts.evidence, buf);
    }
}

#[cfg(test)]
mod tests {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use ratatui::style::Color;

    use super::{evidence, pack};
    use crate::tui::app::App;
    use crate::tui::fixtures::snapshot;
    use crate::tui::map::tests::{app_with_map, fake_row};
    use crate::tui::map::{MAP_NX, MAP_NY, MapState};
    use crate::tui::sliders::table;

    fn screen_text(app: &App, w: u16, h: u16) -> String {
        let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
        t.draw(|f| f.render_widget(app, f.area())).unwrap();
        let buf = t.backend().buffer();
        (0..h)
            .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>() + "\n")
            .collect()
    }

    #[test]
    fn map_view_80x24() {
        let app = app_with_map();
        let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
        t.draw(|f| f.render_widget(&app, f.area())).unwrap();
        snapshot!("map_view__tests", "map_view_80x24", t.backend());
    }

    /// Every item of the evidence is on the screen whole at 80 × 24, for
    /// every pair of axes (the inertias' labels and units are the longest).
    #[test]
    fn the_evidence_fits_whole_at_80x24_on_every_pair_of_axes() {
        let mut app = app_with_map();
        for xi in 0..table().len() {
            for yi in (0..table().len()).filter(|&y| y != xi) {
                let mut m = MapState::new(1, xi, yi, &app.preset);
                for iy in 0..MAP_NY {
                    for c in fake_row(&m.spec, iy).cells {
                        let i = iy * MAP_NX + c.ix;
                        m.cells[i] = Some(c);
                    }
                }
                m.job.running = false;
                m.cursor = (MAP_NX - 1, MAP_NY - 1);
                app.map.open = Some(m);
                let text = screen_text(&app, 80, 24);
                let (what, at) = evidence(&app.preset, app.map.open.as_ref().unwrap());
                assert!(what.len() >= 6 && at.len() >= 2);
                for item in what.iter().chain(&at) {
                    assert!(
                        text.contains(item.as_str()),
                        "{xi}×{yi}: {item:?} cut\n{text}"
                    );
                }
                assert!(!text.contains("NaN"), "{text}");
            }
        }
    }

    /// The cursor starts on the current point (white, "current point" in the
    /// evidence); moved away, the point stays marked in grey.
    #[test]
    fn the_current_point_is_marked_where_the_cursor_is_not() {
        let mut app = app_with_map();
        let colours_at = |app: &App, (ix, iy): (usize, usize)| {
            let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
            t.draw(|f| f.render_widget(app, f.area())).unwrap();
            let right = crate::tui::app::screen::screen(t.backend().buffer().area)
                .unwrap()
                .right;
            let parts = super::MapAreas::new(right, false).unwrap();
            let g = super::Grid::new(parts.grid, MAP_NX, MAP_NY).unwrap();
            let buf = t.backend().buffer();
            // The 16 named colours (and the terminal's default) only, both halves.
            let named = |c: Color| !matches!(c, Color::Rgb(..) | Color::Indexed(_));
            assert!(buf.content().iter().all(|c| named(c.fg) && named(c.bg)));
            let mut found = Vec::new();
            for r in 0..g.rows {
                for c in 0..g.cols {
                    let cell = &buf[(g.x0 + c as u16, g.y0 + r as u16)];
                    if g.cell(c, 2 * r) == Some((ix, iy)) {
                        found.push(cell.fg);
                    }
                    if g.cell(c, 2 * r + 1) == Some((ix, iy)) {
                        found.push(cell.bg);
                    }
                }
            }
            found
        };
        let m = app.map.open.as_ref().unwrap();
        let point = super::point(&app.preset, m);
        assert_eq!(m.cursor, point);
        assert!(colours_at(&app, point).iter().all(|c| *c == Color::White));
        assert!(screen_text(&app, 80, 24).contains("current point"));
        app.map.open.as_mut().unwrap().cursor = (0, 0);
        let at_point = colours_at(&app, point);
        assert!(!at_point.is_empty() && at_point.iter().all(|c| *c == Color::Gray));
        assert!(colours_at(&app, (0, 0)).iter().all(|c| *c == Color::White));
        assert!(!screen_text(&app, 80, 24).contains("current point"));
    }

    #[test]
    fn pack_keeps_items_whole_and_cuts_only_an_item_longer_than_a_line() {
        let items: Vec<String> = ["period-1", "λ1 −0.060", "K 0.00", "impact single-sided"]
            .map(String::from)
            .to_vec();
        assert_eq!(
            pack(&items, 30),
            vec!["period-1 · λ1 −0.060 · K 0.00", "impact single-sided"]
        );
        assert_eq!(pack(&items, 200).len(), 1);
        assert_eq!(pack(&["abcdef".to_string()], 4), vec!["abc…"]);
        assert!(pack(&[], 10).is_empty());
    }

    #[test]
    fn the_map_fits_80x24_in_half_blocks_with_evidence() {
        let app = app_with_map();
        let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
        t.draw(|f| f.render_widget(&app, f.area())).unwrap();
        let buf = t.backend().buffer().clone();
        let text: String = buf.content().iter().map(|c| c.symbol()).collect();
        let lines: Vec<String> = text
            .chars()
            .collect::<Vec<_>>()
            .chunks(80)
            .map(|l| l.iter().collect())
            .collect();
        let screen = lines.join("\n");
        assert!(text.contains("map: backlash b"), "title");
        assert!(text.contains("chaos"), "legend");
        assert!(
            text.contains("impact single-sided · gap 25%"),
            "impact\n{screen}"
        );
        assert!(
            text.contains("period-1 · λ1 −0.060 · K 0.00")
                || text.contains("chaotic · λ1 0.050 · K 0.00"),
            "evidence\n{screen}"
        );
        let halves: Vec<_> = buf.content().iter().filter(|c| c.symbol() == "▀").collect();
        assert!(halves.len() >= 32 * 10, "{} half-block cells", halves.len());
        // Both regimes drawn, the cursor in white, all in named colours.
        assert!(
            halves
                .iter()
                .any(|c| c.fg == Color::Cyan || c.bg == Color::Cyan)
        );
        assert!(
            halves
                .iter()
                .any(|c| c.fg == Color::Yellow || c.bg == Color::Yellow)
        );
        assert!(
            halves
                .iter()
                .any(|c| c.fg == Color::White || c.bg == Color::White)
        );
        assert!(
            buf.content()
                .iter()
                .all(|c| !matches!(c.fg, Color::Rgb(..) | Color::Indexed(_)))
        );
    }
}
