//! `gearscope map --curves`: the curves of bifurcations drawn over a regime
//! map separate its cells as they should. Across a period-doubling curve of
//! period p the brute-force cells next to it have periods p and 2p (in
//! either order: a flip curve can turn back across a row); the fold
//! curves bound the band where the up and down sweeps differ (coexisting
//! attractors). The curves are converged solutions of extended systems and
//! the cells are independent brute-force sweeps, so each checks the other.

use serde_json::Value;

use crate::common;

/// Where the polyline through `points` crosses `y = level`: x values.
fn crossings(points: &[Value], level: f64) -> Vec<f64> {
    let xy: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap()))
        .collect();
    // Points on the level (a curve's seed row is one) and strict sign
    // changes between neighbours.
    let on = xy.iter().filter(|p| p.1 == level).map(|p| p.0);
    let between = xy
        .windows(2)
        .filter(|w| (w[0].1 - level) * (w[1].1 - level) < 0.0)
        .map(|w| w[0].0 + (level - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0));
    on.chain(between).collect()
}

/// Curves of `kind` (and period) in a `map --curves` document.
fn curves<'a>(doc: &'a Value, kind: &'a str) -> impl Iterator<Item = &'a Value> {
    doc["bifurcation_curves"]["curves"]
        .as_array()
        .expect("the map has bifurcation_curves")
        .iter()
        .filter(move |c| c["kind"] == kind)
}

/// Cells of one direction in row `iy`, ordered by `ix`.
fn row<'a>(doc: &'a Value, iy: u64, direction: &str) -> Vec<&'a Value> {
    let mut r: Vec<&Value> = doc["cells"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["iy"] == iy && c["direction"] == direction)
        .collect();
    r.sort_by_key(|c| c["ix"].as_u64());
    r
}

fn y_values(doc: &Value) -> Vec<f64> {
    let a = &doc["header"]["map"]["y"];
    let (from, to, n) = (
        a["from"].as_f64().unwrap(),
        a["to"].as_f64().unwrap(),
        a["n"].as_u64().unwrap(),
    );
    (0..n)
        .map(|i| from + (to - from) * i as f64 / (n - 1).max(1) as f64)
        .collect()
}

#[test]
fn cells_beside_a_pd_curve_have_periods_p_and_2p() {
    // Default preset: the period-1 flip of the error amplitude (near 0.049
    // at 1000 rpm) and the period-2 flip (near 0.066), continued in the worm
    // speed; the range ends before the period-4 window's grazing (0.072).
    // Cells 0.003 apart in f_e.
    let doc = common::json(&[
        "map",
        "--x",
        "operating.error_amplitude",
        "--x-range",
        "0.02:0.074:19",
        "--y",
        "operating.speed_rpm",
        "--y-range",
        "900:1100:3",
        "--curves",
        "pd",
        "--curves-max-period",
        "2",
        "--format",
        "json",
    ]);
    let mut checked = 0;
    for (iy, y) in y_values(&doc).into_iter().enumerate() {
        let cells = row(&doc, iy as u64, "up");
        let dx = cells[1]["x"].as_f64().unwrap() - cells[0]["x"].as_f64().unwrap();
        for c in curves(&doc, "PD") {
            let p = c["period"].as_u64().unwrap();
            for xc in crossings(c["points"].as_array().unwrap(), y) {
                // The nearest cells at least 0.3 of a step away on each side
                // (closer ones are still in the slow transient of |μ| ≈ 1).
                let x = |c: &&Value| c["x"].as_f64().unwrap();
                let below = cells.iter().rev().find(|c| x(c) < xc - 0.3 * dx);
                let above = cells.iter().find(|c| x(c) > xc + 0.3 * dx);
                let (Some(b), Some(a)) = (below, above) else {
                    continue;
                };
                // Either order: the flip curve may turn back (period 2p
                // below, p above on a row that crosses it twice).
                let period = |c: &Value| c["period"].as_u64();
                let mut sides = [period(b), period(a)];
                sides.sort();
                assert_eq!(
                    sides,
                    [Some(p), Some(2 * p)],
                    "cells at {} and {} beside the PD curve of period {p} at x = {xc}, y = {y}",
                    x(b),
                    x(a)
                );
                checked += 1;
            }
        }
    }
    // The period-1 flip crosses every row, the period-2 flip the upper two.
    assert!(checked >= 5, "{checked} crossings checked");
}

#[test]
fn fold_curves_bound_the_band_where_up_and_down_differ() {
    // jump-hysteresis: the fold curve in (ω, f_e) is one curve through a
    // cusp near f_e = 0.0125; above it each row crosses it twice.
    let doc = common::json(&[
        "map",
        "--preset",
        "jump-hysteresis",
        "--x",
        "dimensionless.omega",
        "--x-range",
        "0.6:1.0:21",
        "--y",
        "dimensionless.fe",
        "--y-range",
        "0.02:0.08:4",
        "--direction",
        "both",
        "--curves",
        "lp",
        "--curves-max-period",
        "1",
        "--format",
        "json",
    ]);
    let mut inside = 0;
    for (iy, y) in y_values(&doc).into_iter().enumerate() {
        let (up, down) = (row(&doc, iy as u64, "up"), row(&doc, iy as u64, "down"));
        let dx = up[1]["x"].as_f64().unwrap() - up[0]["x"].as_f64().unwrap();
        let mut folds: Vec<f64> = curves(&doc, "LP")
            .flat_map(|c| crossings(c["points"].as_array().unwrap(), y))
            .collect();
        folds.sort_by(f64::total_cmp);
        assert!(folds.len() >= 2, "two folds at f_e = {y}: {folds:?}");
        let (lo, hi) = (folds[0], folds[folds.len() - 1]);
        // The two sweeps differ when the stroboscopic means are apart by more
        // than 1 % of the row's spread (the same period-1 class on both).
        let mean = |c: &Value| c["poincare_x_mean"].as_f64().unwrap();
        let all: Vec<f64> = up.iter().chain(&down).map(|c| mean(c)).collect();
        let spread = all.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - all.iter().cloned().fold(f64::INFINITY, f64::min);
        for (u, d) in up.iter().zip(&down) {
            let x = u["x"].as_f64().unwrap();
            let differ = (mean(u) - mean(d)).abs() > 0.01 * spread;
            if x < lo - dx || x > hi + dx {
                assert!(
                    !differ,
                    "up ≠ down at ω = {x}, f_e = {y}, outside the folds {lo}–{hi}"
                );
            }
            if x > lo + dx && x < hi - dx {
                assert!(
                    differ,
                    "up = down at ω = {x}, f_e = {y}, inside the folds {lo}–{hi}"
                );
                inside += 1;
            }
        }
    }
    assert!(inside >= 4, "{inside} cells well inside the band");
}
