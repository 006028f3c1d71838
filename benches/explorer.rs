//! Benchmarks of the terminal explorer (`cargo bench --features bench --bench
//! explorer`): how fast a chaotic point's Poincaré section fills in the
//! background (the time to 5 000 points, and the points reached in 5 s,
//! printed once), and how long a key press takes to redraw (update + draw of
//! the 80×24 screen) while the section is filling on another thread and
//! its density is on screen, the same while a basins grid is computed
//! on both cores with the basins view (`B`) on screen, and while the map's
//! bifurcation curves (`C`) are computed with the map and its curves on
//! screen (goal ≤ 16 ms each). The explorer lives in the binary, so its
//! module tree is compiled into this bench as it is.
#![allow(dead_code, unused_imports, unused_macros)]

#[path = "../src/cli/mod.rs"]
mod cli;
#[cfg(feature = "serve")]
#[path = "../src/serve/mod.rs"]
mod serve;
#[path = "../src/tui/mod.rs"]
mod tui;

use std::hint::black_box;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use gearscope::physical::StiffnessCache;
use gearscope::preset::Preset;
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use tui::app::{App, Effect, Msg};
use tui::dense::worker::fill;
use tui::dense::{DENSE_TARGET, DenseJob, DenseMsg};
use tui::job::Command;
use tui::job::JobMsg;
use tui::job::{JobCtx, Task};
use tui::simulation::worker::compute_response;

/// The source's pair at 1900 rpm, f_e 0.04: chaotic (the lesson's step 9).
fn chaos() -> Preset {
    let mut p = Preset::default();
    p.operating.speed_rpm = 1900.0;
    p
}

/// A chaotic point's response and its final state.
fn response(p: &Preset) -> tui::simulation::view_model::Response {
    let cancel = AtomicBool::new(false);
    compute_response(p, &StiffnessCache::new(), &cancel, &|_| {})
        .expect("simulates")
        .expect("not cancelled")
}

fn dense_fill(c: &mut Criterion) {
    let p = chaos();
    let r = response(&p);
    assert_eq!(
        r.regime.kind,
        gearscope::analysis::RegimeKind::Chaotic,
        "the bench point must be chaotic"
    );
    // Points reached in 5 s, once.
    let cache = StiffnessCache::new();
    let cancel = AtomicBool::new(false);
    let n = AtomicUsize::new(0);
    let t0 = Instant::now();
    let job = DenseJob {
        preset: p.clone(),
        start: r.final_state,
        target: DENSE_TARGET,
    };
    let post = |v: Vec<(f64, f64)>| {
        n.fetch_add(v.len(), Ordering::Relaxed);
        if t0.elapsed() >= Duration::from_secs(5) {
            cancel.store(true, Ordering::Relaxed);
        }
    };
    fill(&job, &cache, &cancel, &post).expect("fills");
    eprintln!(
        "dense: {} Poincaré points in {:.2} s",
        n.load(Ordering::Relaxed),
        t0.elapsed().as_secs_f64()
    );
    let mut g = c.benchmark_group("dense");
    g.sample_size(10);
    g.bench_function("time to 5000 points", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let job = DenseJob {
                    target: 5000,
                    ..job.clone()
                };
                let cancel = AtomicBool::new(false);
                let t = Instant::now();
                fill(&job, &cache, &cancel, &|v| {
                    black_box(v);
                })
                .expect("fills");
                total += t.elapsed();
            }
            total
        })
    });
    g.finish();
}

fn key_redraw(c: &mut Criterion) {
    let p = chaos();
    let r = response(&p);
    let mut app = App::new(p.clone());
    let start = app.start();
    drop(start);
    app.update(Msg::Sim(JobMsg::done(1, Ok(Box::new(r.clone())), 1)));
    // The section as the worker fills it, so the density is drawn.
    let gen_ = app.dense.job.gen_;
    let pts = std::sync::Mutex::new(Vec::new());
    let cache = StiffnessCache::new();
    let stop = AtomicBool::new(false);
    fill(
        &DenseJob {
            preset: p.clone(),
            start: r.final_state,
            target: DENSE_TARGET,
        },
        &cache,
        &stop,
        &|v| pts.lock().unwrap().extend(v),
    )
    .expect("fills");
    let pts = pts.into_inner().unwrap();
    app.update(Msg::Dense(DenseMsg::update(gen_, Box::new(pts))));
    // Meanwhile another section fills on a second thread, as in the explorer.
    let busy = std::sync::Arc::new(AtomicBool::new(false));
    let worker = {
        let busy = busy.clone();
        let p = p.clone();
        let start = r.final_state;
        std::thread::spawn(move || {
            let cache = StiffnessCache::new();
            while !busy.load(Ordering::Relaxed) {
                let job = DenseJob {
                    preset: p.clone(),
                    start,
                    target: DENSE_TARGET,
                };
                let _ = fill(&job, &cache, &busy, &|v| {
                    black_box(v);
                });
            }
        })
    };
    time_key_presses(
        c,
        "key press to redraw, 80x24, dense section on screen",
        &mut app,
    );
    busy.store(true, Ordering::Relaxed);
    let _ = worker.join();
}

/// The benchmark `name`: one key press (`v` and `m` in turn) through
/// `app.update`, then the whole 80×24 screen drawn.
fn time_key_presses(c: &mut Criterion, name: &str, app: &mut App) {
    time_keys(c, name, app, [KeyCode::Char('v'), KeyCode::Char('m')]);
}

/// The benchmark `name`: one of `keys` (in turn) through `app.update`,
/// then the whole 80×24 screen drawn.
fn time_keys(c: &mut Criterion, name: &str, app: &mut App, keys: [KeyCode; 2]) {
    let mut term = Terminal::new(TestBackend::new(80, 24)).expect("a test terminal");
    let mut i = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            i += 1;
            let fx = app.update(Msg::Key(KeyEvent::new(keys[i % 2], KeyModifiers::NONE)));
            black_box(fx);
            term.draw(|f| f.render_widget(&*app, f.area()))
                .expect("draws");
        })
    });
}

/// Key press → redraw with the basins view of jump-hysteresis inside its
/// hysteresis band on screen (two attractors), while the same grid is
/// computed again and again on the rayon pool (both cores), as the
/// explorer's basins worker does after a change of the point.
fn key_redraw_basins(c: &mut Criterion) {
    let mut p = Preset::builtin("jump-hysteresis").expect("built-in");
    p.set_f64("dimensionless.omega", 0.78).expect("in range");
    let r = response(&p);
    let mut app = App::new(p.clone());
    drop(app.start());
    app.update(Msg::Sim(JobMsg::done(1, Ok(Box::new(r)), 1)));
    let fx = app.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('B'),
        KeyModifiers::SHIFT,
    )));
    let Some((gen_, job)) = fx.into_iter().find_map(|e| match e {
        Effect::Basins(Command::Start { gen_, job }) => Some((gen_, job)),
        _ => None,
    }) else {
        panic!("B starts a basins grid");
    };
    let params = gearscope::physical::Model::from_preset(&p)
        .expect("a model")
        .params;
    let grid =
        || gearscope::basins::basins(&params, &job.spec, &Default::default()).expect("basins");
    let t0 = Instant::now();
    let result = grid();
    eprintln!(
        "basins view grid {}x{}: {} attractors in {:.2} s",
        job.spec.x0.2,
        job.spec.v0.2,
        result.attractors.len(),
        t0.elapsed().as_secs_f64()
    );
    app.update(Msg::Basins(JobMsg::done(gen_, Ok(Box::new(result)), 1)));
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    let worker = {
        let (stop, spec) = (stop.clone(), job.spec.clone());
        std::thread::spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                let control = gearscope::basins::BasinControl {
                    cancel: Some(&stop),
                    progress: None,
                };
                let _ = black_box(gearscope::basins::basins(&params, &spec, &control));
            }
        })
    };
    time_key_presses(
        c,
        "key press to redraw, 80x24, basins view while a grid runs",
        &mut app,
    );
    stop.store(true, Ordering::Relaxed);
    let _ = worker.join();
}

/// Run `task` as the explorer's runtime would, collecting what it posts.
fn run_task<T: Task>(task: &T, cancel: &AtomicBool) -> (Vec<T::Update>, Option<T::Output>) {
    let posted = std::sync::Mutex::new(Vec::new());
    let post = |u: T::Update| posted.lock().unwrap().push(u);
    let cache = StiffnessCache::new();
    let ctx = JobCtx {
        cancel,
        cache: &cache,
        post: &post,
        pool: None,
    };
    let out = task.run(&ctx).expect("the job runs");
    (posted.into_inner().unwrap(), out)
}

/// Key press → redraw with the default preset's map (backlash × f_e) and
/// its bifurcation curves on screen, while the same curves job (the
/// explorer's `CurvesJob`, seeds on the rayon pool) runs again and again on
/// another thread. The cursor moves (← and → in turn): the grid, the
/// curves over it and the evidence are drawn each time.
fn key_redraw_curves(c: &mut Criterion) {
    let mut app = App::new(Preset::default());
    drop(app.start());
    let key = |app: &mut App, code| app.update(Msg::Key(KeyEvent::new(code, KeyModifiers::SHIFT)));
    let fx = key(&mut app, KeyCode::Char('M'));
    let Some(Effect::Map(Command::Start { gen_, job })) = fx.into_iter().next() else {
        panic!("M starts a map");
    };
    let never = AtomicBool::new(false);
    let t0 = Instant::now();
    let (rows, _) = run_task(&*job, &never);
    let map_s = t0.elapsed().as_secs_f64();
    for row in rows {
        app.update(Msg::Map(JobMsg::update(gen_, row)));
    }
    app.update(Msg::Map(JobMsg::done(gen_, Ok(()), 1)));
    let fx = key(&mut app, KeyCode::Char('C'));
    let Some(Effect::Curves(Command::Start { gen_, job })) = fx.into_iter().next() else {
        panic!("C starts the map's curves");
    };
    let t0 = Instant::now();
    let (_, set) = run_task(&*job, &never);
    let set = set.expect("not cancelled");
    eprintln!(
        "map view 32x20 in {map_s:.1} s; its curves: {} curves, {} codimension-two points in {:.1} s",
        set.curves.len(),
        set.codim2.len(),
        t0.elapsed().as_secs_f64()
    );
    assert!(!set.curves.is_empty(), "the bench draws curves");
    app.update(Msg::Curves(JobMsg::done(gen_, Ok(set), 1)));
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    let worker = {
        let (stop, job) = (stop.clone(), job.clone());
        std::thread::spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                let cache = StiffnessCache::new();
                let post = |p: gearscope::orbit::curves::Progress| {
                    black_box(p);
                };
                let ctx = JobCtx {
                    cancel: &stop,
                    cache: &cache,
                    post: &post,
                    pool: None,
                };
                let _ = black_box(job.run(&ctx));
            }
        })
    };
    time_keys(
        c,
        "key press to redraw, 80x24, map curves while a curves job runs",
        &mut app,
        [KeyCode::Left, KeyCode::Right],
    );
    stop.store(true, Ordering::Relaxed);
    let _ = worker.join();
}

criterion_group!(
    benches,
    dense_fill,
    key_redraw,
    key_redraw_basins,
    key_redraw_curves
);
criterion_main!(benches);
