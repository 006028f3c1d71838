//! A preset's or lesson step's `[explore]` table applied to the screen: the
//! focused slider, the view (trace, phase plane, bifurcation, continuation,
//! map), the swept window (range, values, direction) and the map's second
//! axis. The preset file was validated when read (both ends of a range are
//! valid values of its key); a window is checked again here like a typed
//! one, and anything refused is said on the status line, not applied.

use gearscope::preset::{Explore, View as ExploreView};

use super::{App, Effect, View};
use crate::tui::note;
use crate::tui::sliders::table;
use crate::tui::sweep::{SWEEP_STEPS, Window, validate_window};

/// The slider index of `key`.
fn slider_of(key: &str) -> Option<usize> {
    table().iter().position(|d| d.key == key)
}

impl App {
    /// Apply `e` (of the preset just opened) to the screen.
    pub(super) fn apply_explore(&mut self, e: &Explore) -> Vec<Effect> {
        let mut out = Vec::new();
        if let Some(key) = &e.focus {
            match slider_of(key) {
                Some(i) => self.focus = i,
                None => self.note(note::error(format!("explore.focus: {key} has no slider"))),
            }
        }
        if let Some(d) = e.direction {
            self.sweep.direction = d;
        }
        let def = self.focused();
        let steps = e.steps.map_or(SWEEP_STEPS, |s| s.max(0) as usize);
        let window = e.range.map(|[from, to]| Window { from, to, steps });
        if let Some(w) = window {
            match validate_window(&self.preset, def.key, w) {
                Ok(w) => self.sweep.set_window(def, w, false),
                Err(err) => self.note(note::error(format!("explore.range: {err}"))),
            }
        }
        out.extend(self.map.close().map(Effect::Map));
        match e.view {
            None => {}
            Some(ExploreView::Trace) => {
                out.extend(self.show_charts(false));
            }
            Some(ExploreView::Phase) => {
                out.extend(self.show_charts(true));
            }
            Some(ExploreView::Bifurcation) => self.view = View::Bifurcation,
            Some(ExploreView::Continuation) => {
                self.view = View::Bifurcation;
                self.pending_continue = true;
            }
            Some(ExploreView::Map) => out.extend(self.open_map(e, window)),
        }
        out.extend(self.map.sync_curves().map(Effect::Curves));
        out.extend(self.after_change(false));
        out
    }

    /// The charts, with the phase plane or not.
    fn show_charts(&mut self, phase: bool) -> Vec<Effect> {
        self.phase_plane = phase;
        if self.view == View::Bifurcation {
            self.view = View::Charts;
            return self.sweep.close().map(Effect::Sweep).into_iter().collect();
        }
        Vec::new()
    }

    /// The map of `e`: the focused slider along x over `x_window`, `e.y`
    /// (else the next slider) along y over `e.y_range`.
    fn open_map(&mut self, e: &Explore, x_window: Option<Window>) -> Vec<Effect> {
        let xi = self.focus;
        let yi =
            e.y.as_deref()
                .and_then(slider_of)
                .unwrap_or((xi + 1) % table().len());
        let mut out: Vec<Effect> = self
            .map
            .open_axes(xi, yi, &self.preset)
            .into_iter()
            .map(Effect::Map)
            .collect();
        if x_window.is_none() && e.y_range.is_none() {
            return out;
        }
        let Some(now) = self.map.open.as_ref().map(|m| m.spec.clone()) else {
            return out;
        };
        let x = x_window.unwrap_or(Window {
            from: now.x.from,
            to: now.x.to,
            steps: now.x.n,
        });
        let [y0, y1] = e.y_range.unwrap_or([now.y.from, now.y.to]);
        let ny = e.y_steps.map_or(now.y.n, |n| n.max(0) as usize);
        let nx = if e.steps.is_some() { x.steps } else { now.x.n };
        let nums = [x.from, x.to, y0, y1, nx as f64, ny as f64];
        match self.map.set_window(&nums, &self.preset) {
            Ok(jobs) => {
                // The first map was never shown: replace it, not stack it.
                self.map.zooms.clear();
                out.extend(jobs.into_iter().map(Effect::Map));
            }
            Err(err) => self.note(note::error(format!("explore: {err}"))),
        }
        out
    }
}
