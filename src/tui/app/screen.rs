//! The main screen: `impl Widget for &App` lays out the panels.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget, Wrap};

use super::status::StatusLine;
use super::{App, View};
use crate::tui::dialogs::DialogView;
use crate::tui::help::Help;
use crate::tui::lesson::panel::InfoPanel;
use crate::tui::map::panel::MapPanel;
use crate::tui::simulation::physics::PhysicsLine;
use crate::tui::simulation::poincare::PoincarePanel;
use crate::tui::simulation::regime::RegimePanel;
use crate::tui::simulation::spectrum::SpectrumPanel;
use crate::tui::simulation::trace::TracePanel;
use crate::tui::sliders::panel::{Sliders, height as slider_height};
use crate::tui::sweep::panel::BifurcationPanel;
use crate::tui::theme;

/// Smallest terminal the explorer draws its screen in.
pub const MIN_WIDTH: u16 = 80;
/// Smallest terminal the explorer draws its screen in.
pub const MIN_HEIGHT: u16 = 24;

/// The panels' rectangles on a screen of `area`: the one layout that both
/// the drawing and the mouse's hit testing ([`super::mouse`]) use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Screen {
    /// Everything above the two bottom lines (dialogs draw over it).
    pub body: Rect,
    /// The stiffness line.
    pub physics: Rect,
    /// The status line.
    pub status: Rect,
    /// The slider panel (top left).
    pub sliders: Rect,
    /// The regime panel (bottom left).
    pub regime: Rect,
    /// The charts, the bifurcation diagram or the map (right).
    pub right: Rect,
}

/// The layout of a screen of `area`; `None` when it is too small to draw.
pub fn screen(area: Rect) -> Option<Screen> {
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        return None;
    }
    let [body, physics, status] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let left_w = if area.width >= 100 { 38 } else { 36 };
    let [left, right] =
        Layout::horizontal([Constraint::Length(left_w), Constraint::Fill(1)]).areas(body);
    // The help line of the focused slider only when the screen is tall.
    let slider_h = slider_height(body.height >= 28);
    let [sliders, regime] =
        Layout::vertical([Constraint::Length(slider_h), Constraint::Fill(1)]).areas(left);
    Some(Screen {
        body,
        physics,
        status,
        sliders,
        regime,
        right,
    })
}

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.is_empty() {
            return;
        }
        if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
            let text = vec![
                Line::styled("gearscope: terminal too small", theme::ERROR),
                Line::raw(format!(
                    "needs at least {MIN_WIDTH}×{MIN_HEIGHT}, this one is {}×{}.",
                    area.width, area.height
                )),
                Line::styled("Enlarge the window, or press q to quit.", theme::DIM),
            ];
            let h = (text.len() as u16).min(area.height);
            let y = area.y + (area.height - h) / 2;
            Paragraph::new(text)
                .centered()
                .wrap(Wrap { trim: true })
                .render(
                    Rect {
                        y,
                        height: area.height - (y - area.y),
                        ..area
                    },
                    buf,
                );
            return;
        }
        let Some(Screen {
            body,
            physics,
            status,
            sliders,
            regime,
            right,
        }) = screen(area)
        else {
            return;
        };
        Sliders {
            preset: &self.preset,
            focus: self.focus,
            origin: &self.origin,
        }
        .render(sliders, buf);
        RegimePanel(&self.sim).render(regime, buf);
        match (&self.map.open, self.view) {
            (Some(map), _) => MapPanel {
                map,
                curves: &self.map.curves,
                preset: &self.preset,
            }
            .render(right, buf),
            (None, _) if self.basins.open => Widget::render(&self.basins, right, buf),
            (None, View::Charts) => {
                let [top, bottom] =
                    Layout::vertical([Constraint::Percentage(40), Constraint::Fill(1)])
                        .areas(right);
                let [poincare, spectrum] =
                    Layout::horizontal([Constraint::Percentage(50), Constraint::Fill(1)])
                        .areas(bottom);
                let response = self.sim.result.as_ref();
                TracePanel {
                    response,
                    marker: self.marker(),
                }
                .render(top, buf);
                PoincarePanel {
                    response,
                    marker: self.marker(),
                    phase: self.phase_plane,
                    dense: self.dense.points_for(&self.preset),
                    filling: self.dense.job.running,
                }
                .render(poincare, buf);
                SpectrumPanel {
                    response,
                    marker: self.marker(),
                }
                .render(spectrum, buf);
            }
            (None, View::Bifurcation) => self.bifurcation_panel().render(right, buf),
        }
        if self.info {
            self.info_panel().render(right, buf);
        }
        PhysicsLine(&self.sim).render(physics, buf);
        StatusLine(self).render(status, buf);
        if let Some(d) = &self.dialog {
            DialogView(d).render(body, buf);
        }
        if self.help {
            Help {
                glossary: self.glossary,
            }
            .render(body, buf);
        }
    }
}

impl App {
    /// The info panel of the preset (and lesson step) shown.
    pub fn info_panel(&self) -> InfoPanel<'_> {
        let regime = self.sim.result.as_ref().map(|r| &r.regime);
        let look_for = self.preset.explore.look_for.as_deref();
        match &self.lesson {
            Some(l) if l.number > 0 => InfoPanel {
                title: &l.title,
                description: &self.preset.description,
                look_for: Some(&l.text),
                step: Some((l.number, l.count())),
                regime,
            },
            _ => InfoPanel {
                title: &self.origin,
                description: &self.preset.description,
                look_for,
                step: None,
                regime,
            },
        }
    }

    /// The bifurcation panel of the focused slider.
    pub fn bifurcation_panel(&self) -> BifurcationPanel<'_> {
        BifurcationPanel {
            sweep: &self.sweep,
            cont: self.current_cont(),
            def: self.focused(),
            value: self.value(self.focus),
            marker: self.marker(),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use ratatui::buffer::Buffer;
    use ratatui::layout::Rect;
    use ratatui::widgets::Widget;

    use crate::tui::app::status::StatusLine;
    use crate::tui::app::{App, View};
    use crate::tui::dialogs::edit::EditDialog;
    use crate::tui::dialogs::open::OpenDialog;
    use crate::tui::dialogs::save::SaveDialog;
    use crate::tui::dialogs::{Dialog, DialogView};
    use crate::tui::fixtures::{
        fixed_app, fixed_response, fixed_sweep, fixed_sweep_both, snapshot,
    };
    use crate::tui::help::Help;
    use crate::tui::job::JobMsg;
    use crate::tui::simulation::physics::{self, PhysicsLine};
    use crate::tui::simulation::poincare::PoincarePanel;
    use crate::tui::simulation::regime::RegimePanel;
    use crate::tui::simulation::spectrum::SpectrumPanel;
    use crate::tui::simulation::trace::TracePanel;
    use crate::tui::sliders::panel::Sliders;
    use gearscope::bifurcation::Direction;
    use gearscope::preset::Preset;
    use ratatui::style::Color;

    pub(crate) fn render(app: &App, w: u16, h: u16) -> Terminal<TestBackend> {
        let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
        t.draw(|f| f.render_widget(app, f.area())).unwrap();
        t
    }

    pub(crate) fn text(t: &Terminal<TestBackend>) -> String {
        let buf = t.backend().buffer();
        let mut s = String::new();
        for y in 0..buf.area.height {
            for x in 0..buf.area.width {
                s.push_str(buf[(x, y)].symbol());
            }
            s.push('\n');
        }
        s
    }

    #[test]
    fn main_screen_100x30() {
        snapshot!(
            "ui__tests",
            "main_screen_100x30",
            render(&fixed_app(), 100, 30).backend()
        );
    }

    #[test]
    fn main_screen_80x24() {
        snapshot!(
            "ui__tests",
            "main_screen_80x24",
            render(&fixed_app(), 80, 24).backend()
        );
    }

    /// The fixed app on the bifurcation view with the sweep focused: the
    /// fixed upward sweep, or (`both`) the sweep both ways, 1.234 s.
    fn bifurcation_app(both: bool) -> App {
        let mut app = fixed_app();
        app.focus = 1;
        app.view = View::Bifurcation;
        if both {
            app.sweep.direction = Direction::Both;
            app.sweep.job.result = Some(fixed_sweep_both());
            app.sweep.job.elapsed_ms = Some(1234);
        } else {
            app.sweep.job.result = Some(fixed_sweep());
        }
        app
    }

    #[test]
    fn bifurcation_view_80x24() {
        let app = bifurcation_app(false);
        snapshot!(
            "ui__tests",
            "bifurcation_view_80x24",
            render(&app, 80, 24).backend()
        );
    }

    #[test]
    fn bifurcation_both_ways_100x30() {
        let app = bifurcation_app(true);
        snapshot!(
            "ui__tests",
            "bifurcation_both_ways_100x30",
            render(&app, 100, 30).backend()
        );
    }

    #[test]
    fn both_ways_marks_the_down_branch_at_both_sizes() {
        let mut app = bifurcation_app(true);
        for (w, h) in [(100, 30), (80, 24)] {
            let t = render(&app, w, h);
            let s = text(&t);
            for want in ["both ↕", "▀ up", "• down", "now 0.04", "d both"] {
                assert!(s.contains(want), "{w}×{h}: missing {want:?} in\n{s}");
            }
            // The down branch is drawn with dots in the normal colour where it
            // differs, the up branch in the bright colour.
            let buf = t.backend().buffer();
            let count = |glyph: &str, fg: Color| {
                buf.content()
                    .iter()
                    .filter(|c| c.symbol() == glyph && c.fg == fg)
                    .count()
            };
            assert!(count("•", Color::Cyan) > 3, "{w}×{h}: down periodic\n{s}");
            let up: usize = ["▀", "▄", "█"]
                .iter()
                .map(|g| count(g, Color::LightCyan))
                .sum();
            assert!(up > 3, "{w}×{h}: up\n{s}");
        }
        // One way: no branch legend, no dimmed points.
        app.sweep.direction = Direction::Up;
        app.sweep.job.result = Some(fixed_sweep());
        let s = text(&render(&app, 80, 24));
        assert!(s.contains("up ↑") && !s.contains("• down"), "{s}");
        // While sweeping, the gauge names the direction.
        app.sweep.direction = Direction::Down;
        app.sweep.job.running = true;
        app.sweep.job.progress = 0.25;
        let s = text(&render(&app, 80, 24));
        assert!(s.contains("sweeping down ↓  25%"), "{s}");
        assert!(s.contains("sweep down ↓ 25%"), "{s}");
    }

    #[test]
    fn the_stiffness_line_fits_whole_items_and_never_shows_nan() {
        let s = text(&render(&fixed_app(), 100, 30));
        let line = s.lines().nth(28).unwrap();
        for want in [
            "k_m 2.13e8 N/m",
            "k1/k_m 0.21",
            "ε 1.934",
            "Hertz yang-sun",
            "ω_n 2856 rad/s",
            "f_mesh 50 Hz",
        ] {
            assert!(line.contains(want), "missing {want:?} in {line:?}");
        }
        let s = text(&render(&fixed_app(), 80, 24));
        let line = s.lines().nth(22).unwrap();
        for want in ["k_m 2.13e8 N/m", "k1/k_m 0.21", "ε 1.934", "f_mesh 50 Hz"] {
            assert!(line.contains(want), "missing {want:?} in {line:?}");
        }
        // At any width, only whole items (or nothing).
        let mut app = fixed_app();
        let p = app.sim.result.as_mut().unwrap().physics.as_mut().unwrap();
        p.km = f64::NAN;
        p.omega_n = f64::INFINITY;
        p.contact_ratio = None;
        p.hertz = None;
        let whole: Vec<String> = physics::items(p, false)
            .into_iter()
            .map(|(_, spans)| spans.iter().map(|s| s.content.as_ref()).collect())
            .chain(["stiffness".to_string()])
            .collect();
        for w in 0..=130u16 {
            let area = Rect::new(0, 0, w, 1);
            let mut buf = Buffer::empty(area);
            PhysicsLine(&app.sim).render(area, &mut buf);
            let got: String = (0..w).map(|x| buf[(x, 0)].symbol().to_string()).collect();
            assert!(!got.contains("NaN") && !got.contains("inf"), "{got}");
            for piece in got.trim_end().split(" · ").filter(|p| !p.is_empty()) {
                assert!(
                    whole.iter().any(|x| x == piece),
                    "{w}: cut {piece:?} in {got:?}"
                );
            }
            if w >= 40 {
                assert!(got.contains("k_m — N/m"), "{w}: {got:?}");
            }
        }
        // No result yet, or a model error: a dash, not a stale number.
        let mut app = App::new(Preset::default());
        app.start();
        let s = text(&render(&app, 80, 24));
        assert!(s.contains("stiffness: computing…"), "{s}");
        app.update(crate::tui::app::Msg::Sim(JobMsg::done(
            1,
            Err("bad geometry".into()),
            1,
        )));
        let s = text(&render(&app, 80, 24));
        assert!(
            s.contains("stiffness: —") && s.contains("bad geometry"),
            "{s}"
        );
    }

    #[test]
    fn main_screen_shows_values_units_ranges_and_evidence() {
        let s = text(&render(&fixed_app(), 80, 24));
        for want in [
            "backlash b",
            "0.5 mm",
            "error ampl. fe",
            "speed n",
            "1000 rpm",
            "damping ζ",
            "torque T",
            "N·m",
            "[0, 10] mm",
            "PERIOD-1",
            "λ1",
            "-0.1225",
            "no impact",
            "done in 42 ms",
            "Poincaré",
            "spectrum",
            "x(τ)",
        ] {
            assert!(s.contains(want), "missing {want:?} in\n{s}");
        }
        assert!(!s.contains("NaN") && !s.contains("nan"));
    }

    #[test]
    fn a_too_small_terminal_gets_a_clear_message() {
        for (w, h) in [(79, 24), (80, 23), (40, 10), (20, 3)] {
            let s = text(&render(&fixed_app(), w, h));
            assert!(s.contains("too small"), "{w}×{h}:\n{s}");
        }
        // One line or less still does not panic.
        render(&fixed_app(), 10, 1);
        render(&fixed_app(), 1, 1);
    }

    #[test]
    fn widgets_survive_zero_size_and_tiny_areas() {
        let mut app = fixed_app();
        app.sweep.job.result = Some(fixed_sweep());
        app.phase_plane = true;
        let r = fixed_response();
        let marker = app.marker();
        let dialogs = [
            Dialog::Edit(EditDialog {
                index: 0,
                buffer: "1".into(),
                error: Some("bad".into()),
            }),
            Dialog::Save(SaveDialog {
                buffer: "x".into(),
                description: "a long description".into(),
                on_description: true,
                error: Some("bad".into()),
            }),
            Dialog::Open({
                let mut d = OpenDialog::loading();
                d.listed(vec![], "");
                d.refuse("x.toml:1: bad".into());
                d
            }),
            Dialog::Open(OpenDialog::loading()),
        ];
        for (w, h) in [
            (0, 0),
            (0, 5),
            (5, 0),
            (1, 1),
            (3, 2),
            (10, 4),
            (13, 6),
            (30, 8),
        ] {
            let area = Rect::new(0, 0, w, h);
            let mut buf = Buffer::empty(area);
            Sliders {
                preset: &app.preset,
                focus: app.focus,
                origin: &app.origin,
            }
            .render(area, &mut buf);
            RegimePanel(&app.sim).render(area, &mut buf);
            TracePanel {
                response: Some(&r),
                marker,
            }
            .render(area, &mut buf);
            TracePanel {
                response: None,
                marker,
            }
            .render(area, &mut buf);
            PoincarePanel {
                response: Some(&r),
                marker,
                phase: true,
                dense: None,
                filling: false,
            }
            .render(area, &mut buf);
            PoincarePanel {
                response: Some(&r),
                marker,
                phase: false,
                dense: Some(&r.phase),
                filling: true,
            }
            .render(area, &mut buf);
            SpectrumPanel {
                response: Some(&r),
                marker,
            }
            .render(area, &mut buf);
            app.bifurcation_panel().render(area, &mut buf);
            PhysicsLine(&app.sim).render(area, &mut buf);
            StatusLine(&app).render(area, &mut buf);
            Help { glossary: None }.render(area, &mut buf);
            Help { glossary: Some(3) }.render(area, &mut buf);
            app.info_panel().render(area, &mut buf);
            for d in &dialogs {
                DialogView(d).render(area, &mut buf);
            }
            (&app).render(area, &mut buf);
        }
    }

    #[test]
    fn empty_and_non_finite_data_do_not_panic() {
        let mut app = fixed_app();
        let r = app.sim.result.as_mut().unwrap();
        r.trace.clear();
        r.poincare = vec![(f64::NAN, 1.0)];
        r.spectrum.clear();
        r.regime.evidence.lyapunov = Some(f64::NAN);
        r.params.omega = f64::INFINITY;
        let s = text(&render(&app, 100, 30));
        assert!(!s.contains("NaN") && !s.contains("inf"), "{s}");
        assert!(s.contains("—"));
    }

    #[test]
    fn dialogs_and_help_draw_over_the_screen() {
        let mut app = fixed_app();
        app.dialog = Some(Dialog::Edit(EditDialog {
            index: 3,
            buffer: "5".into(),
            error: Some(
                "operating.damping_ratio = 5 is not allowed: expected a number in [0, 2]".into(),
            ),
        }));
        let s = text(&render(&app, 80, 24));
        assert!(s.contains("set damping ζ") && s.contains("[0, 2]"), "{s}");
        app.dialog = None;
        app.help = true;
        let s = text(&render(&app, 80, 24));
        assert!(
            s.contains("bifurcation view")
                && s.contains("type a value exactly")
                && s.contains("sweep direction: up → down → both"),
            "{s}"
        );
    }
}
