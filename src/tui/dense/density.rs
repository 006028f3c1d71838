//! A dense Poincaré section drawn as a density: the points counted per
//! character cell of the plot and each cell shaded ░ ▒ ▓ █ by the
//! logarithm of its count against the fullest cell's (a cell with one point
//! is ░, the fullest █), in the regime's colour. Where the points of a
//! strange attractor pile up along its folds shows at any number of points.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::widgets::Widget;

/// The shades, lightest first.
pub const SHADES: [char; 4] = ['░', '▒', '▓', '█'];

/// Points drawn as a density over bounds `xb` × `yb` in the plot area.
pub struct Density<'a> {
    /// The points (x, x′).
    pub points: &'a [(f64, f64)],
    /// x bounds of the plot.
    pub xb: [f64; 2],
    /// y bounds of the plot.
    pub yb: [f64; 2],
    /// Colour of the shades.
    pub color: Color,
}

/// The count of points per cell of a `w` × `h` grid, row-major from the top.
pub fn counts(points: &[(f64, f64)], xb: [f64; 2], yb: [f64; 2], w: usize, h: usize) -> Vec<u32> {
    let mut out = vec![0u32; w * h];
    let (sx, sy) = (xb[1] - xb[0], yb[1] - yb[0]);
    if w == 0 || h == 0 || !(sx > 0.0 && sy > 0.0) {
        return out;
    }
    for &(x, y) in points {
        let fx = (x - xb[0]) / sx;
        let fy = (yb[1] - y) / sy;
        if !(0.0..=1.0).contains(&fx) || !(0.0..=1.0).contains(&fy) {
            continue;
        }
        let cx = ((fx * w as f64) as usize).min(w - 1);
        let cy = ((fy * h as f64) as usize).min(h - 1);
        out[cy * w + cx] += 1;
    }
    out
}

/// The shade of a cell with `c` points when the fullest has `max`.
pub fn shade(c: u32, max: u32) -> Option<char> {
    if c == 0 || max == 0 {
        return None;
    }
    let f = f64::from(c).ln_1p() / f64::from(max).ln_1p();
    let i = ((f * SHADES.len() as f64).ceil() as usize).clamp(1, SHADES.len()) - 1;
    Some(SHADES[i])
}

impl Widget for Density<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (w, h) = (area.width as usize, area.height as usize);
        let grid = counts(self.points, self.xb, self.yb, w, h);
        let max = grid.iter().copied().max().unwrap_or(0);
        for (i, &c) in grid.iter().enumerate() {
            let Some(ch) = shade(c, max) else { continue };
            let (x, y) = (area.x + (i % w) as u16, area.y + (i / w) as u16);
            if let Some(cell) = buf.cell_mut((x, y)) {
                cell.set_char(ch).set_fg(self.color);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_shaded_by_log_count() {
        let pts = [(0.1, 0.9), (0.1, 0.9), (0.1, 0.9), (0.9, 0.1), (2.0, 0.5)];
        let g = counts(&pts, [0.0, 1.0], [0.0, 1.0], 2, 2);
        // (0.1, 0.9) is the top left cell, (0.9, 0.1) the bottom right; (2, 0.5) is outside.
        assert_eq!(g, vec![3, 0, 0, 1]);
        assert_eq!(shade(3, 3), Some('█'));
        assert_eq!(
            shade(1, 3),
            Some('▒'),
            "ln 2 / ln 4 = 0.5: the second shade"
        );
        assert_eq!(shade(1, 10_000), Some('░'));
        assert_eq!(shade(0, 3), None);
    }
}
