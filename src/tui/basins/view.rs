//! The basins panel: `impl Widget for &BasinsState` draws the grid of
//! initial conditions with half-blocks (two per character, `▀` with the
//! upper cell as foreground), one colour per attractor, unsettled and
//! diverged cells in their own greys; each periodic attractor's points are
//! marked by its letter (A, B, …) in place, and the head line gives every
//! attractor's letter, period and basin fraction ± its standard error.
//!
//! Layout: v grows upwards; the grid is scaled to the panel by nearest
//! cell (a panel narrower than the grid drops columns, never mixes them).

use gearscope::basins::{Attractor, AttractorKind, BasinResult, DIVERGED, UNSETTLED};
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{LineGauge, Widget};

use super::BasinsState;
use crate::tui::fmt::fmt_num;
use crate::tui::theme;
use crate::tui::widgets::{fit_items, note, panel};

/// The letter of attractor `id`.
fn letter(id: usize) -> char {
    char::from(b'A' + (id % 26) as u8)
}

/// The colour of a cell's label.
fn color(label: i32) -> Color {
    match label {
        UNSETTLED => theme::BASIN_UNSETTLED,
        DIVERGED => theme::BASIN_DIVERGED,
        id => theme::BASINS[id.max(0) as usize % theme::BASINS.len()],
    }
}

/// `A period-1 62% ± 1.2%`, `B aperiodic 38% ± 1.2%`; when `short`,
/// `A p1 62%±1.2%`, `B aper 38%±1.2%` (so that every attractor fits at 80
/// columns).
fn legend_item(a: &Attractor, short: bool) -> String {
    let what = match (a.kind, a.period, short) {
        (AttractorKind::Periodic, Some(p), false) => format!("period-{p}"),
        (AttractorKind::Periodic, Some(p), true) => format!("p{p}"),
        (_, _, false) => "aperiodic".to_string(),
        (_, _, true) => "aper".to_string(),
    };
    let (f, u) = (100.0 * a.fraction, 100.0 * a.uncertainty);
    if short {
        format!("{} {what} {f:.0}%±{u:.1}%", letter(a.id))
    } else {
        format!("{} {what} {f:.0}% ± {u:.1}%", letter(a.id))
    }
}

/// The head line: progress while running, the error, else the legend.
fn head(b: &BasinsState, r: Option<&BasinResult>, area: Rect, buf: &mut Buffer) {
    if b.job.running {
        LineGauge::default()
            .filled_style(theme::BUSY)
            .unfilled_style(theme::DIM)
            .label(Line::styled(
                format!("basins {:>3.0}% ", 100.0 * b.job.progress),
                theme::BUSY,
            ))
            .ratio(b.job.progress.clamp(0.0, 1.0))
            .render(area, buf);
        return;
    }
    if let Some(e) = &b.job.error {
        Line::styled(format!("basins failed: {e}"), theme::ERROR).render(area, buf);
        return;
    }
    let Some(r) = r else { return };
    let swatch = |c: Color, text: String, style: Style| {
        vec![
            Span::styled("█", Style::new().fg(c)),
            Span::styled(text, style),
        ]
    };
    // Every attractor named: the long form when all of them fit.
    let long: usize = r
        .attractors
        .iter()
        .map(|a| 2 + legend_item(a, false).chars().count())
        .sum();
    let short = long > area.width as usize;
    let mut items: Vec<(u8, Vec<Span<'static>>)> = r
        .attractors
        .iter()
        .map(|a| {
            let text = legend_item(a, short);
            (0, swatch(color(a.id as i32), text, Style::new()))
        })
        .collect();
    for (label, share) in [(UNSETTLED, r.unsettled), (DIVERGED, r.diverged)] {
        if share.count > 0 {
            let name = if label == UNSETTLED {
                "unsettled"
            } else {
                "diverged"
            };
            let text = format!("{name} {:.0}%", 100.0 * share.fraction);
            items.push((1, swatch(color(label), text, theme::DIM)));
        }
    }
    if let Some(ms) = b.job.elapsed_ms {
        let time = format!("{:.1} s", ms as f64 / 1e3);
        items.push((2, vec![Span::styled(time, theme::DIM)]));
    }
    fit_items(items, Span::raw(" "), area.width as usize).render(area, buf);
}

/// The grid scaled into `area`, then the periodic attractors' letters.
fn grid(r: &BasinResult, area: Rect, buf: &mut Buffer) {
    let (nx, nv) = (r.x0.len(), r.v0.len());
    if nx == 0 || nv == 0 || area.is_empty() {
        return;
    }
    let (w, h) = (area.width as usize, 2 * area.height as usize);
    let label = |col: usize, half: usize| {
        let i = (col * nx / w).min(nx - 1);
        let j = nv - 1 - (half * nv / h).min(nv - 1);
        r.labels[j][i]
    };
    for row in 0..area.height as usize {
        for col in 0..w {
            let (top, bottom) = (label(col, 2 * row), label(col, 2 * row + 1));
            if let Some(cell) = buf.cell_mut((area.x + col as u16, area.y + row as u16)) {
                cell.set_char('▀').set_fg(color(top)).set_bg(color(bottom));
            }
        }
    }
    let (x0, x1) = (r.x0[0], r.x0[nx - 1]);
    let (v0, v1) = (r.v0[0], r.v0[nv - 1]);
    for a in r
        .attractors
        .iter()
        .filter(|a| a.kind == AttractorKind::Periodic)
    {
        for &[x, v] in &a.points {
            let fx = (x - x0) / (x1 - x0);
            let fv = (v1 - v) / (v1 - v0);
            if !(0.0..=1.0).contains(&fx) || !(0.0..=1.0).contains(&fv) {
                continue;
            }
            let col = ((fx * w as f64) as usize).min(w - 1) as u16;
            let row = ((fv * area.height as f64) as usize).min(area.height as usize - 1) as u16;
            if let Some(cell) = buf.cell_mut((area.x + col, area.y + row)) {
                cell.set_char(letter(a.id))
                    .set_style(theme::BASIN_MARK.bg(color(a.id as i32)));
            }
        }
    }
}

impl Widget for &BasinsState {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = panel("Basins of attraction at phase 0 (B closes)".to_string());
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.height < 4 || inner.width < 10 {
            return;
        }
        let [top, body, bottom] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Fill(1),
            Constraint::Length(1),
        ])
        .areas(inner);
        let shown = self.job.result.as_deref();
        head(self, shown, top, buf);
        let Some(r) = shown else {
            if !self.job.running && self.job.error.is_none() {
                note(body, buf, "no basins yet", theme::DIM);
            }
            return;
        };
        grid(r, body, buf);
        let (nx, nv) = (r.x0.len(), r.v0.len());
        let axes = format!(
            "x0 {} … {}  ·  v0 {} … {}  ·  {nx}×{nv} initial conditions",
            fmt_num(r.x0[0]),
            fmt_num(r.x0[nx - 1]),
            fmt_num(r.v0[0]),
            fmt_num(r.v0[nv - 1]),
        );
        Line::styled(axes, theme::DIM).render(bottom, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearscope::basins::Share;

    fn share(count: usize) -> Share {
        Share {
            count,
            fraction: count as f64 / 4.0,
            uncertainty: 0.0,
        }
    }

    /// Two attractors, left half and right half, one unsettled corner.
    fn result() -> BasinResult {
        let attractor = |id, x| Attractor {
            id,
            kind: AttractorKind::Periodic,
            period: Some(1),
            points: vec![[x, 0.0]],
            multipliers: None,
            cells: Vec::new(),
            count: 2,
            fraction: 0.5,
            uncertainty: 0.25,
        };
        let spec = super::super::grid([0.0, 1.0], [-1.0, 1.0]);
        BasinResult {
            spec,
            x0: vec![0.0, 1.0],
            v0: vec![-1.0, 1.0],
            labels: vec![vec![0, 1], vec![UNSETTLED, 1]],
            attractors: vec![attractor(0, 0.0), attractor(1, 1.0)],
            unsettled: share(1),
            diverged: share(0),
            solver_steps: 10,
        }
    }

    #[test]
    fn cells_take_their_attractors_colours_and_the_points_their_letters() {
        let mut b = BasinsState {
            open: true,
            ..Default::default()
        };
        b.job.result = Some(Box::new(result()));
        let area = Rect::new(0, 0, 72, 12);
        let mut buf = Buffer::empty(area);
        (&b).render(area, &mut buf);
        let text: String = (0..area.height)
            .map(|y| {
                (0..area.width)
                    .map(|x| buf[(x, y)].symbol())
                    .collect::<String>()
            })
            .collect::<Vec<_>>()
            .join("\n");
        assert!(text.contains("A period-1 50% ± 25.0%"), "{text}");
        assert!(text.contains("B period-1 50% ± 25.0%"), "{text}");
        assert!(text.contains("unsettled 25%"), "{text}");
        // The grid's inside: rows 2..=9, columns 1..=70. Lower left cell
        // (v0 = −1, x0 = 0) is attractor A's, upper left unsettled (v0 = 1).
        let lower_left = &buf[(2, 9)];
        assert_eq!(lower_left.bg, theme::BASINS[0]);
        let upper_left = &buf[(2, 2)];
        assert_eq!(upper_left.fg, theme::BASIN_UNSETTLED);
        let right = &buf[(69, 5)];
        assert_eq!((right.fg, right.bg), (theme::BASINS[1], theme::BASINS[1]));
        assert!(text.contains('A') && text.contains('B'));
    }

    /// At the width of the basins panel at 80 × 24 (42 columns inside)
    /// every attractor is named with its fraction (the short form).
    #[test]
    fn every_attractor_is_named_at_80_columns() {
        let mut b = BasinsState {
            open: true,
            ..Default::default()
        };
        let mut r = result();
        r.attractors[0].fraction = 0.21;
        r.attractors[1].fraction = 0.79;
        b.job.result = Some(Box::new(r));
        b.job.elapsed_ms = Some(1300);
        let area = Rect::new(0, 0, 44, 12);
        let mut buf = Buffer::empty(area);
        (&b).render(area, &mut buf);
        let head: String = (0..area.width).map(|x| buf[(x, 1)].symbol()).collect();
        assert!(head.contains("A p1 21%±25.0%"), "{head}");
        assert!(head.contains("B p1 79%±25.0%"), "{head}");
    }
}
