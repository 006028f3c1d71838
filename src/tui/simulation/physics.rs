//! The physics line: the mesh stiffness of the current geometry and the
//! physical quantities behind the equation (k_m, k1/k_m, ε_α, the Hertz
//! model, ω_n, f_mesh, …). Less important items are left out when the line
//! is narrow; a number is never cut, and a missing one is "—".

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Span;
use ratatui::widgets::Widget;

use super::SimState;
use super::view_model::Physics;
use crate::tui::fmt::{fmt_num, fmt_opt};
use crate::tui::theme;
use crate::tui::widgets::fit_items;

/// The physics line of the simulation.
pub struct PhysicsLine<'a>(pub &'a SimState);

fn item(name: &str, value: String, unit: &str, stale: bool) -> Vec<Span<'static>> {
    let mut v = vec![
        Span::styled(format!("{name} "), theme::DIM),
        Span::styled(value, if stale { theme::DIM } else { theme::VALUE }),
    ];
    if !unit.is_empty() {
        v.push(Span::styled(format!(" {unit}"), theme::DIM));
    }
    v
}

/// The items of the line: (priority, spans), in display order.
pub fn items(p: &Physics, stale: bool) -> Vec<(u8, Vec<Span<'static>>)> {
    let hertz = p.hertz.unwrap_or(if p.source.starts_with("[stiffness]") {
        "overridden"
    } else {
        "—"
    });
    vec![
        (0, item("k_m", fmt_num(p.km), "N/m", stale)),
        (1, item("k1/k_m", fmt_num(p.k1), "", stale)),
        (2, item("ε", fmt_opt(p.contact_ratio), "", stale)),
        (6, item("φ", fmt_num(p.phi), "rad", stale)),
        (5, item("Hertz", hertz.to_string(), "", stale)),
        (4, item("ω_n", fmt_num(p.omega_n), "rad/s", stale)),
        (3, item("f_mesh", fmt_num(p.mesh_hz), "Hz", stale)),
        (7, item("m_e", fmt_num(p.mass_kg), "kg", stale)),
    ]
}

impl Widget for PhysicsLine<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.is_empty() {
            return;
        }
        let sim = self.0;
        let physics = sim.result.as_ref().and_then(|r| r.physics.as_ref());
        let Some(p) = physics else {
            let text = match (&sim.error, sim.running) {
                (Some(_), _) => "stiffness: — (see the error)",
                (None, true) => "stiffness: computing…",
                (None, false) => "stiffness: —",
            };
            Span::styled(text, theme::DIM).render(area, buf);
            return;
        };
        let stale = sim.error.is_some();
        let mut all = vec![(0, vec![Span::styled("stiffness", theme::TITLE)])];
        all.extend(items(p, stale));
        // The heading goes first when there is room for everything else.
        let full: usize = all
            .iter()
            .map(|(_, s)| s.iter().map(|x| x.width()).sum::<usize>() + 3)
            .sum();
        if full > area.width as usize + 3 {
            all.remove(0);
        }
        fit_items(all, Span::styled(" · ", theme::DIM), area.width as usize).render(area, buf);
    }
}
