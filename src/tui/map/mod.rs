//! The map feature: the view's model, a regime map over two sliders (default: the focused
//! one along x and the next one along y), computed row by row in the
//! background ([`worker`]), a cursor over its cells, Enter to load a cell's
//! point into the sliders.
//!
//! Conventions: the map covers each slider's explore range (inside the schema
//! range) with [`MAP_NX`] × [`MAP_NY`] cells, up sweeps, at the shortened
//! recording of the bifurcation view. Cells are stored row-major (`iy · nx +
//! ix`), `iy = 0` the lowest y. Rows are computed coarse to fine
//! ([`row_order`]) so that the whole map takes shape early. A map is
//! recomputed only when the preset differs from its base in a key other than
//! its two axes (loading a cell changes only those). The panel is [`panel`].
//!
//! `z` zooms both axes to a quarter of their width around the cursor cell
//! (at the same number of cells), `Z` goes back (a stack), and the window
//! can be typed (`R`: `x_from x_to y_from y_to [nx ny]`, each end checked
//! against its key's range; at most [`MAX_CELLS`] cells along an axis).
//! `C` draws the bifurcation curves of the window over the cells
//! ([`curves`], drawn by [`overlay`]).

pub mod curves;
pub mod overlay;
pub mod panel;
pub mod worker;

use crossterm::event::{KeyCode, KeyEvent};
use gearscope::preset::Preset;
use gearscope::regime_map::{Axis, Branch, Cell, MapSpec, Row};

use super::job::{Command, Job, JobEvent, JobMsg};
use super::sliders::table;
use worker::MapJob;

/// Cells along x.
pub const MAP_NX: usize = 32;
/// Cells along y (two per character row: half-blocks).
pub const MAP_NY: usize = 20;

/// Most cells along an axis of a typed map: a 100 × 100 map is 10 000
/// cells of a few dozen bytes each, its rows computed one at a time per core
/// (and cancellable between cells).
pub const MAX_CELLS: usize = 100;

/// What the map worker posts: each finished row, then the end.
pub type MapMsg = JobMsg<Box<Row>, ()>;

/// The map view's state.
#[derive(Debug, Clone, PartialEq)]
pub struct MapState {
    /// The job: running, its error, its wall time.
    pub job: Job<()>,
    /// Slider along x.
    pub xi: usize,
    /// Slider along y.
    pub yi: usize,
    /// What is (being) computed.
    pub spec: MapSpec,
    /// The preset the map was computed on.
    pub base: Preset,
    /// Cells row-major; `None` while not computed.
    pub cells: Vec<Option<Cell>>,
    /// Rows finished.
    pub rows_done: usize,
    /// Cursor (ix, iy).
    pub cursor: (usize, usize),
}

/// The map view in the explorer's model: the open map, the last closed
/// finished one (reopened without recomputing while it fits), the newest job
/// generation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MapViews {
    /// The map shown (the view is open).
    pub open: Option<MapState>,
    /// The last finished map, kept when the view closed.
    pub last: Option<MapState>,
    /// Newest job generation.
    pub gen_: u64,
    /// The windows zoomed out of (`Z` returns to the last).
    pub zooms: Vec<MapSpec>,
    /// The bifurcation curves over the open window (`C`), kept apart from
    /// the cells.
    pub curves: curves::CurvesState,
}

/// What a key did in the map view.
#[derive(Debug, Clone, PartialEq)]
pub enum MapKey {
    /// Not a key of the view: nothing changed.
    Ignored,
    /// The cursor moved.
    Moved,
    /// Quit the explorer.
    Quit,
    /// The view closed or changed its axes: these commands for the runtime.
    Jobs(Vec<Command<MapJob>>),
    /// Load the cursor's point: (slider, value) for x, then y.
    Load([(usize, f64); 2]),
}

/// Rows in the order computed: every 8th, then every 4th, … (coarse to fine).
pub fn row_order(n: usize) -> Vec<usize> {
    let mut order = Vec::with_capacity(n);
    let mut stride = n.next_power_of_two().max(1);
    while stride >= 1 {
        for i in (0..n).step_by(stride) {
            if !order.contains(&i) {
                order.push(i);
            }
        }
        stride /= 2;
    }
    order
}

/// An axis over slider `i`'s explore range.
fn axis(i: usize, n: usize) -> Axis {
    let def = &table()[i];
    let (from, to) = crate::tui::sliders::swept(def);
    Axis {
        key: def.key.to_string(),
        from,
        to,
        n,
    }
}

impl MapState {
    /// A new map over sliders `xi` × `yi` of `preset`, as job `gen_`.
    pub fn new(gen_: u64, xi: usize, yi: usize, preset: &Preset) -> Self {
        let spec = MapSpec {
            x: axis(xi, MAP_NX),
            y: axis(yi, MAP_NY),
            direction: Branch::Up,
        };
        Self::with_spec(gen_, xi, yi, spec, preset)
    }

    /// A new map of `spec` over sliders `xi` × `yi` of `preset`, as job `gen_`.
    pub fn with_spec(gen_: u64, xi: usize, yi: usize, spec: MapSpec, preset: &Preset) -> Self {
        let n = spec.x.n * spec.y.n;
        let cursor = (
            nearest(&spec.x, preset.get_f64(&spec.x.key)),
            nearest(&spec.y, preset.get_f64(&spec.y.key)),
        );
        MapState {
            job: Job::started(gen_),
            xi,
            yi,
            spec,
            base: preset.clone(),
            cells: vec![None; n],
            rows_done: 0,
            cursor,
        }
    }

    /// The job for the runtime.
    pub fn command(&self) -> Command<MapJob> {
        Command::Start {
            gen_: self.job.gen_,
            job: Box::new(MapJob {
                preset: self.base.clone(),
                spec: self.spec.clone(),
                rows: row_order(self.spec.y.n),
            }),
        }
    }

    /// The cell under the cursor, when computed.
    pub fn cursor_cell(&self) -> Option<&Cell> {
        let (ix, iy) = self.cursor;
        self.cells.get(iy * self.spec.x.n + ix)?.as_ref()
    }

    /// Fraction of the rows done.
    pub fn progress(&self) -> f64 {
        self.rows_done as f64 / self.spec.y.n.max(1) as f64
    }

    /// The cursor's (slider, value) for x and y.
    pub fn cursor_point(&self) -> [(usize, f64); 2] {
        [
            (self.xi, self.spec.x.values()[self.cursor.0]),
            (self.yi, self.spec.y.values()[self.cursor.1]),
        ]
    }

    /// Apply a worker message; returns whether anything changed.
    fn update(&mut self, msg: MapMsg) -> bool {
        if msg.gen_ != self.job.gen_ {
            return false; // stale
        }
        match msg.event {
            JobEvent::Update(row) => {
                let nx = self.spec.x.n;
                for c in row.cells {
                    if c.ix < nx && c.iy < self.spec.y.n {
                        let i = c.iy * nx + c.ix;
                        self.cells[i] = Some(c);
                    }
                }
                self.rows_done += 1;
            }
            JobEvent::Done { result, elapsed_ms } => self.job.finish(result, elapsed_ms),
        }
        true
    }
}

/// Whether `preset` differs from the map's base only in the map's two keys.
pub fn fits(m: &MapState, preset: &Preset) -> bool {
    let mut p = preset.clone();
    for key in [&m.spec.x.key, &m.spec.y.key] {
        if let Some(v) = m.base.get_f64(key)
            && p.set_f64(key, v).is_err()
        {
            return false;
        }
    }
    p == m.base
}

/// Index of the axis value nearest `v` (0 when unknown).
pub fn nearest(a: &Axis, v: Option<f64>) -> usize {
    let Some(v) = v.filter(|v| v.is_finite()) else {
        return 0;
    };
    a.values()
        .iter()
        .enumerate()
        .min_by(|(_, p), (_, q)| (*p - v).abs().total_cmp(&(*q - v).abs()))
        .map_or(0, |(i, _)| i)
}

/// The slider after `i` that is not `other`.
fn bump(i: usize, other: usize) -> usize {
    let n = (i + 1) % table().len();
    if n == other {
        (n + 1) % table().len()
    } else {
        n
    }
}

impl MapViews {
    /// Open the map over slider `focus` and the next one (or reuse the map
    /// shown last when `preset` still fits it).
    pub fn open(&mut self, focus: usize, preset: &Preset) -> Vec<Command<MapJob>> {
        let xi = focus.min(table().len() - 1);
        self.open_axes(xi, (xi + 1) % table().len(), preset)
    }

    /// Open the map over sliders `xi` × `yi` (or reuse the map shown last
    /// when it has these axes and `preset` still fits it).
    pub fn open_axes(&mut self, xi: usize, yi: usize, preset: &Preset) -> Vec<Command<MapJob>> {
        let n = table().len();
        let (xi, yi) = (xi.min(n - 1), yi.min(n - 1));
        let yi = if yi == xi { (xi + 1) % n } else { yi };
        if let Some(m) = &self.last
            && m.xi == xi
            && m.yi == yi
            && m.job.error.is_none()
            && fits(m, preset)
        {
            self.open = self.last.take();
            return Vec::new();
        }
        vec![self.start(xi, yi, preset)]
    }

    /// Start a map over sliders `xi` × `yi`.
    fn start(&mut self, xi: usize, yi: usize, preset: &Preset) -> Command<MapJob> {
        self.zooms.clear();
        self.gen_ += 1;
        let m = MapState::new(self.gen_, xi, yi, preset);
        let start = m.command();
        self.open = Some(m);
        start
    }

    /// Replace the open map by one of `spec` (same sliders), cancelling a
    /// running job; the old window goes on the zoom stack when `push`.
    fn restart(&mut self, spec: MapSpec, preset: &Preset, push: bool) -> Vec<Command<MapJob>> {
        let Some(old) = self.open.take() else {
            return Vec::new();
        };
        let mut jobs = Vec::new();
        if old.job.running {
            jobs.push(Command::Cancel);
        }
        if push {
            self.zooms.push(old.spec.clone());
        }
        self.gen_ += 1;
        let m = MapState::with_spec(self.gen_, old.xi, old.yi, spec, preset);
        jobs.push(m.command());
        self.open = Some(m);
        jobs
    }

    /// `z`: both axes a quarter as wide around the cursor cell.
    pub fn zoom(&mut self, preset: &Preset) -> Vec<Command<MapJob>> {
        let Some(m) = &self.open else {
            return Vec::new();
        };
        let narrow = |a: &Axis, i: usize| {
            let w = crate::tui::sweep::Window {
                from: a.from,
                to: a.to,
                steps: a.n,
            }
            .zoomed(a.values()[i]);
            Axis {
                key: a.key.clone(),
                from: w.from,
                to: w.to,
                n: a.n,
            }
        };
        let spec = MapSpec {
            x: narrow(&m.spec.x, m.cursor.0),
            y: narrow(&m.spec.y, m.cursor.1),
            direction: m.spec.direction,
        };
        self.restart(spec, preset, true)
    }

    /// `Z`: back to the window before the last zoom (empty when none).
    pub fn unzoom(&mut self, preset: &Preset) -> Vec<Command<MapJob>> {
        match self.zooms.pop() {
            Some(spec) if self.open.is_some() => self.restart(spec, preset, false),
            _ => Vec::new(),
        }
    }

    /// The open map's window as the range dialog shows it.
    pub fn window_text(&self) -> Option<String> {
        let m = self.open.as_ref()?;
        let (x, y) = (&m.spec.x, &m.spec.y);
        Some(format!(
            "{} {} {} {} {} {}",
            x.from, x.to, y.from, y.to, x.n, y.n
        ))
    }

    /// A typed window `[x_from, x_to, y_from, y_to, (nx, ny)]`, checked
    /// against both keys' ranges; the map restarts on it.
    pub fn set_window(
        &mut self,
        nums: &[f64],
        preset: &Preset,
    ) -> Result<Vec<Command<MapJob>>, String> {
        let Some(m) = &self.open else {
            return Err("no map is open".into());
        };
        let count = |v: Option<&f64>, now: usize, what: &str| match v {
            None => Ok(now),
            Some(&n) if n.fract() == 0.0 && (2.0..=MAX_CELLS as f64).contains(&n) => Ok(n as usize),
            Some(n) => Err(format!(
                "{n} cells along {what} is not allowed: expected a whole number from 2 to {MAX_CELLS}"
            )),
        };
        let nx = count(nums.get(4), m.spec.x.n, "x")?;
        let ny = count(nums.get(5), m.spec.y.n, "y")?;
        let check = |a: &Axis, from: f64, to: f64, n: usize| {
            crate::tui::sweep::validate_window(
                preset,
                &a.key,
                crate::tui::sweep::Window { from, to, steps: n },
            )
            .map(|w| Axis {
                key: a.key.clone(),
                from: w.from,
                to: w.to,
                n,
            })
        };
        let spec = MapSpec {
            x: check(&m.spec.x, nums[0], nums[1], nx)?,
            y: check(&m.spec.y, nums[2], nums[3], ny)?,
            direction: m.spec.direction,
        };
        Ok(self.restart(spec, preset, true))
    }

    /// Close the view, cancelling a running job (the finished map is kept
    /// for reopening).
    pub fn close(&mut self) -> Option<Command<MapJob>> {
        let m = self.open.take()?;
        if m.job.running {
            Some(Command::Cancel)
        } else {
            self.last = Some(m);
            None
        }
    }

    /// `C`: turn the curves overlay on or off (then [`MapViews::sync_curves`]).
    pub fn toggle_curves(&mut self) {
        self.curves.on = !self.curves.on;
    }

    /// The curves job the open window needs: start its curves, or cancel
    /// a job no longer wanted (see [`curves::CurvesState::sync`]).
    pub fn sync_curves(&mut self) -> Option<Command<curves::CurvesJob>> {
        self.curves.sync(self.open.as_ref())
    }

    /// Apply a worker message to the open map; returns whether anything changed.
    pub fn update(&mut self, msg: MapMsg) -> bool {
        self.open.as_mut().is_some_and(|m| m.update(msg))
    }

    /// A key in the map view (of the map on `base`, the current preset).
    pub fn key(&mut self, key: KeyEvent, preset: &Preset) -> MapKey {
        let Some(m) = self.open.as_mut() else {
            return MapKey::Ignored;
        };
        let (nx, ny) = (m.spec.x.n, m.spec.y.n);
        let (ix, iy) = m.cursor;
        match key.code {
            KeyCode::Esc | KeyCode::Char('M') => {
                return MapKey::Jobs(self.close().into_iter().collect());
            }
            KeyCode::Char('q') => return MapKey::Quit,
            KeyCode::Left | KeyCode::Char('h') => m.cursor.0 = ix.saturating_sub(1),
            KeyCode::Right | KeyCode::Char('l') => m.cursor.0 = (ix + 1).min(nx - 1),
            KeyCode::Down | KeyCode::Char('j') => m.cursor.1 = iy.saturating_sub(1),
            KeyCode::Up | KeyCode::Char('k') => m.cursor.1 = (iy + 1).min(ny - 1),
            KeyCode::Char('x') | KeyCode::Char('y') => {
                let (mut xi, mut yi) = (m.xi, m.yi);
                if key.code == KeyCode::Char('x') {
                    xi = bump(xi, yi);
                } else {
                    yi = bump(yi, xi);
                }
                let mut jobs = if m.job.running {
                    vec![Command::Cancel]
                } else {
                    Vec::new()
                };
                jobs.push(self.start(xi, yi, preset));
                return MapKey::Jobs(jobs);
            }
            KeyCode::Enter => return MapKey::Load(m.cursor_point()),
            _ => return MapKey::Ignored,
        }
        MapKey::Moved
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::tui::app::{App, Effect, Msg};
    use crate::tui::job::{Command, JobMsg};
    use crossterm::event::KeyModifiers;
    use gearscope::analysis::{ImpactClass, RegimeKind};
    use gearscope::regime_map::RowStats;

    pub fn press(code: KeyCode) -> Msg {
        Msg::Key(KeyEvent::new(code, KeyModifiers::NONE))
    }

    /// A row of cells: period-1 left of the middle, chaotic right of it.
    pub fn fake_row(spec: &MapSpec, iy: usize) -> Row {
        let y = spec.y.values()[iy];
        let cells = spec
            .x
            .values()
            .into_iter()
            .enumerate()
            .map(|(ix, x)| Cell {
                ix,
                iy,
                x,
                y,
                direction: Branch::Up,
                regime: if ix < spec.x.n / 2 {
                    RegimeKind::Periodic
                } else {
                    RegimeKind::Chaotic
                },
                period: (ix < spec.x.n / 2).then_some(1),
                lyapunov: Some(if ix < spec.x.n / 2 { -0.06 } else { 0.05 }),
                zero_one_k: Some(0.0),
                impact: ImpactClass::SingleSided,
                dead_zone_fraction: 0.25,
                poincare_x_mean: Some(1.0),
            })
            .collect();
        Row {
            stats: RowStats {
                iy,
                steps: 0,
                rhs_evaluations: 0,
            },
            cells,
        }
    }

    /// An app with the map over the focused slider and the next one open,
    /// every row delivered.
    pub fn app_with_map() -> App {
        let mut app = App::new(Preset::default());
        app.start();
        let fx = app.update(press(KeyCode::Char('M')));
        let Some(Effect::Map(Command::Start { gen_, job })) = fx.into_iter().next() else {
            panic!("M starts a map job");
        };
        let MapJob { spec, rows, .. } = *job;
        for iy in rows {
            app.update(Msg::Map(JobMsg::update(
                gen_,
                Box::new(fake_row(&spec, iy)),
            )));
        }
        app.update(Msg::Map(JobMsg::done(gen_, Ok(()), 1234)));
        app
    }

    #[test]
    fn m_maps_the_focused_slider_and_the_next_and_enter_loads_a_cell() {
        let mut app = App::new(Preset::default());
        app.start();
        app.focus = 1; // error amplitude
        let fx = app.update(press(KeyCode::Char('M')));
        let Some(Effect::Map(Command::Start { gen_, job })) = fx.first().cloned() else {
            panic!("M starts a map job: {fx:?}");
        };
        let MapJob { spec, rows, .. } = *job;
        assert_eq!(spec.x.key, table()[1].key);
        assert_eq!(spec.y.key, table()[2].key);
        assert_eq!(rows.len(), MAP_NY);
        // A stale row is ignored, a current one fills its cells.
        app.update(Msg::Map(JobMsg::update(
            gen_ + 7,
            Box::new(fake_row(&spec, 0)),
        )));
        assert!(
            app.map
                .open
                .as_ref()
                .unwrap()
                .cells
                .iter()
                .all(Option::is_none)
        );
        app.update(Msg::Map(JobMsg::update(gen_, Box::new(fake_row(&spec, 3)))));
        let m = app.map.open.as_ref().unwrap();
        assert_eq!(m.rows_done, 1);
        assert!(m.cells[3 * MAP_NX + 5].is_some());
        // The cursor starts at the preset's point; move it and load the cell.
        app.map.open.as_mut().unwrap().cursor = (0, 3);
        app.update(press(KeyCode::Right));
        assert_eq!(app.map.open.as_ref().unwrap().cursor, (1, 3));
        let fx = app.update(press(KeyCode::Enter));
        assert!(fx.iter().any(|e| matches!(e, Effect::Sim(_))), "{fx:?}");
        // The sliders round the value to 10 significant digits.
        let near = |key: &str, v: f64| {
            let got = app.preset.get_f64(key).unwrap();
            assert!(
                (got - v).abs() <= 1e-9 * v.abs(),
                "{key} = {got}, expected {v}"
            );
        };
        near(&spec.x.key, spec.x.values()[1]);
        near(&spec.y.key, spec.y.values()[3]);
        // Esc while running cancels the job and closes the view.
        let fx = app.update(press(KeyCode::Esc));
        assert_eq!(fx, vec![Effect::Map(Command::Cancel)]);
        assert!(app.map.open.is_none());
    }

    #[test]
    fn a_finished_map_reopens_without_recomputing_and_x_changes_the_axis() {
        let mut app = app_with_map();
        assert!(!app.map.open.as_ref().unwrap().job.running);
        assert!(app.update(press(KeyCode::Char('M'))).is_empty());
        assert!(app.map.open.is_none());
        assert!(app.update(press(KeyCode::Char('M'))).is_empty(), "reused");
        assert!(app.map.open.is_some());
        let fx = app.update(press(KeyCode::Char('x')));
        let Some(Effect::Map(Command::Start { job, .. })) = fx.first() else {
            panic!("x restarts the map: {fx:?}");
        };
        let spec = &job.spec;
        // x moves to the next slider that is not y: backlash → (fe is y) → speed.
        assert_eq!(spec.x.key, table()[2].key);
        assert_eq!(spec.y.key, table()[1].key);
    }

    #[test]
    fn a_typed_window_takes_up_to_100_cells_an_axis_and_names_the_limit() {
        let mut app = app_with_map();
        let preset = app.preset.clone();
        let now = app.map.open.as_ref().unwrap().spec.clone();
        let ends = [now.x.from, now.x.to, now.y.from, now.y.to];
        let mut nums = ends.to_vec();
        nums.extend([100.0, 100.0]);
        let cmds = app.map.set_window(&nums, &preset).unwrap();
        let spec = &app.map.open.as_ref().unwrap().spec;
        assert_eq!((spec.x.n, spec.y.n), (100, 100));
        assert!(
            matches!(cmds.last(), Some(Command::Start { .. })),
            "{cmds:?}"
        );
        for (nx, ny, what, n) in [
            (101.0, 50.0, "x", "101"),
            (50.0, 1.0, "y", "1"),
            (2.5, 9.0, "x", "2.5"),
        ] {
            let mut nums = ends.to_vec();
            nums.extend([nx, ny]);
            let e = app.map.set_window(&nums, &preset).unwrap_err();
            assert_eq!(
                e,
                format!(
                    "{n} cells along {what} is not allowed: expected a whole number from 2 to 100"
                )
            );
        }
    }

    #[test]
    fn row_order_visits_every_row_once_coarse_first() {
        let o = row_order(20);
        assert_eq!(&o[..3], &[0, 16, 8]);
        let mut s = o.clone();
        s.sort();
        assert_eq!(s, (0..20).collect::<Vec<_>>());
        assert_eq!(row_order(1), vec![0]);
    }

    #[test]
    fn nearest_picks_the_closest_value() {
        let a = Axis {
            key: "operating.speed_rpm".into(),
            from: 0.0,
            to: 10.0,
            n: 11,
        };
        assert_eq!(nearest(&a, Some(3.4)), 3);
        assert_eq!(nearest(&a, Some(99.0)), 10);
        assert_eq!(nearest(&a, None), 0);
    }
}
