//! The source's four parameter studies at the reduced resolution: every claim
//! that the committed report (reproduction/REPRODUCTION.md) marks as a match
//! must hold here too, and every claim must appear in the report.
//!
//! Run with `cargo test --release` (a few seconds; the byte-for-byte
//! regeneration of the whole report ≈ 10 s); in a debug build the
//! studies take minutes, so the study test is skipped there.

use std::path::Path;

use gearscope::preset::Preset;
use gearscope::reproduce::{
    self, ReportInfo, Resolution, claims, evaluate, omega_at_1000, report_markdown,
};
use gearscope::simulate::Control;

mod common;
use common::{command, ok, read, repo};

fn committed_report() -> String {
    read(repo("reproduction/REPRODUCTION.md"))
}

/// (id, match) of each row of the report's claims table.
fn report_rows(md: &str) -> Vec<(String, bool)> {
    md.lines()
        .skip_while(|l| !l.starts_with("## Claims"))
        .filter(|l| l.starts_with("| ") && !l.starts_with("| #"))
        .take_while(|l| !l.starts_with("## "))
        .filter_map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split(" | ").collect();
            let id = cells.first()?.trim();
            let last = cells.last()?.trim().trim_end_matches('|').trim();
            id.chars()
                .next()
                .filter(char::is_ascii_digit)
                .map(|_| (id.to_string(), last == "**match**"))
        })
        .collect()
}

#[test]
fn report_lists_every_claim_once() {
    let rows = report_rows(&committed_report());
    let ids: Vec<&str> = claims().iter().map(|c| c.id).collect();
    let got: Vec<&str> = rows.iter().map(|(i, _)| i.as_str()).collect();
    assert_eq!(
        got, ids,
        "the committed report is out of date: rerun `gearscope reproduce`"
    );
}

#[test]
fn default_preset_carries_the_calibrated_inertia() {
    let md = committed_report();
    let w = omega_at_1000(&Preset::default()).unwrap();
    let shown = format!("**ω = {w:.4} at 1000 rpm**");
    assert!(
        md.contains(&shown),
        "report does not say {shown}: rerun `gearscope reproduce`"
    );
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run cargo test --release"
)]
fn reduced_studies_reproduce_the_matching_claims() {
    let r = reproduce::run(
        &Preset::default(),
        &Resolution::REDUCED,
        &Control::default(),
    )
    .unwrap();
    let results = evaluate(&r);
    let expected: Vec<String> = report_rows(&committed_report())
        .into_iter()
        .filter(|(_, m)| *m)
        .map(|(id, _)| id)
        .collect();
    assert!(!expected.is_empty());
    for id in &expected {
        let c = results.iter().find(|c| c.id == id).unwrap();
        assert!(
            c.matches,
            "claim {id} ({}) matches in the report but not at the reduced resolution: {}",
            c.claim, c.result
        );
    }
    // The report writer renders every claim with its verdict.
    let md = report_markdown(&r, &results, &ReportInfo::default());
    let rows = report_rows(&md);
    assert_eq!(rows.len(), results.len());
    for (row, c) in rows.iter().zip(&results) {
        assert_eq!((row.0.as_str(), row.1), (c.id, c.matches));
    }
    // Each sweep ran both ways on the same grid.
    for st in &r.studies {
        let n = Resolution::REDUCED.steps(st.study.id);
        assert_eq!(st.sweep.points.len(), 2 * n, "{}", st.study.name);
    }
    // Lyapunov sums obey the trace identity at every named point.
    for p in &r.points {
        let s = &p.simulation;
        let sum = s.regime.evidence.lyapunov_sum.unwrap();
        let expect = -2.0 * s.params.zeta * s.params.c;
        assert!(
            (sum - expect).abs() < 1e-6 * expect.abs().max(1.0),
            "{}",
            p.point.preset
        );
    }
}

/// `gearscope reproduce` regenerates the committed report and every figure
/// byte for byte (the full resolution, ≈ 10 s in a release build): nothing in
/// them depends on the wall time, the output folder, the thread count or a
/// hash order. The committed CALIBRATION.md is copied in first, as the report
/// links the scan when the folder holds one.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run cargo test --release"
)]
fn reproduce_regenerates_the_committed_report_byte_for_byte() {
    let committed = repo("reproduction");
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        committed.join("CALIBRATION.md"),
        dir.path().join("CALIBRATION.md"),
    )
    .unwrap();
    ok(&command()
        .args(["reproduce", "--output"])
        .arg(dir.path())
        .output()
        .unwrap());
    let mut files = vec![std::path::PathBuf::from("REPRODUCTION.md")];
    for e in std::fs::read_dir(committed.join("figures")).unwrap() {
        files.push(Path::new("figures").join(e.unwrap().file_name()));
    }
    let new_figures = std::fs::read_dir(dir.path().join("figures"))
        .unwrap()
        .count();
    assert_eq!(new_figures, files.len() - 1, "figure count");
    for f in &files {
        let (a, b) = (
            std::fs::read(committed.join(f)).unwrap(),
            std::fs::read(dir.path().join(f)).unwrap(),
        );
        assert!(
            a == b,
            "{} differs from the committed one: rerun `gearscope reproduce` and commit",
            f.display()
        );
    }
}
