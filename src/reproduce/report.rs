//! The Markdown documents of a reproduction: REPRODUCTION.md (claims, studies,
//! named points, discussion) and CALIBRATION.md (the inertia scan).
//!
//! Conventions: the prose lives in the templates `report.md.tmpl` and
//! `calibration.md.tmpl` beside this file (format: [`super::template`]); this
//! module computes the values and the table rows that fill them. Numbers are
//! formatted as in [`super::evidence`]; table cells escape `|` and newlines.

use super::claims::{ClaimResult, claims};
use super::evidence::{census, coexisting, intervals, k_text, num, opt};
use super::template::{block, fill, inline};
use super::{CalibrationRow, Reproduction, Resolution, StudyRun, study};
use crate::bifurcation::{Direction, SweepPoint};

/// The report's template file.
const REPORT: &str = include_str!("report.md.tmpl");
/// The calibration table's template file.
const CALIBRATION: &str = include_str!("calibration.md.tmpl");
/// Coexisting values listed per study before "…".
const MAX_COEXISTING: usize = 16;

/// What the report says about how it was made.
#[derive(Debug, Clone, Default)]
pub struct ReportInfo {
    /// The command that generated the report.
    pub command: String,
    /// The calibration command.
    pub calibration_command: String,
    /// Whether a calibration table (CALIBRATION.md) sits beside the report.
    pub calibration_file: bool,
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The Markdown report.
pub fn report_markdown(r: &Reproduction, results: &[ClaimResult], info: &ReportInfo) -> String {
    let matched = results.iter().filter(|c| c.matches).count();
    let studies: String = r.studies.iter().map(|st| study_section(r, st)).collect();
    let link = if info.calibration_file {
        inline(REPORT, "calibration-link")
    } else {
        ""
    };
    let mut vars = vec![
        ("command", info.command.clone()),
        ("resolution", r.resolution.name.to_string()),
        ("matched", matched.to_string()),
        ("total", results.len().to_string()),
        ("calibration_command", info.calibration_command.clone()),
        ("calibration_link", link.to_string()),
        ("claim_rows", claim_rows(results)),
        ("studies", studies),
        ("point_rows", point_rows(r)),
        ("mismatches", mismatches(results)),
    ];
    vars.extend(model_values(r));
    render(block(REPORT, "report"), &vars)
}

/// Fill `template` from owned values.
fn render(template: &str, vars: &[(&str, String)]) -> String {
    let refs: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (*k, v.as_str())).collect();
    fill(template, &refs)
}

/// The base model's numbers of the "Model and calibration" paragraph.
fn model_values(r: &Reproduction) -> Vec<(&'static str, String)> {
    let d = &r.model.derived;
    let p = &r.model.params;
    vec![
        ("base", r.base.name.clone()),
        ("km", format!("{:.4e}", d.km_n_per_m)),
        ("stiffness_source", d.stiffness_source.clone()),
        ("k1", format!("{:.4}", p.k1)),
        ("phi", num(p.phi)),
        ("c", format!("{:.4}", p.c)),
        ("fn", format!("{:.4}", p.fn_)),
        ("backlash", num(p.backlash)),
        (
            "driver_attached",
            format!("{:.4e}", r.base.inertia.driver_kg_m2),
        ),
        (
            "driven_attached",
            format!("{:.4e}", r.base.inertia.driven_kg_m2),
        ),
        ("driver_total", format!("{:.4e}", d.inertia_driver_kg_m2)),
        ("driven_total", format!("{:.4e}", d.inertia_driven_kg_m2)),
        ("me", format!("{:.4}", d.equivalent_mass_kg)),
        ("omega_n", format!("{:.2}", d.natural_frequency_rad_s)),
        ("omega", format!("{:.4}", p.omega)),
    ]
}

/// One row per claim of the claims table.
fn claim_rows(results: &[ClaimResult]) -> String {
    results
        .iter()
        .map(|c| {
            format!(
                "| {} | {} | {} | {} | {} |\n",
                c.id,
                md_cell(&c.claim),
                md_cell(&c.check),
                md_cell(&c.result),
                if c.matches { "**match**" } else { "no" }
            )
        })
        .collect()
}

/// The section of one study: its sweep's censuses, intervals, coexisting
/// attractors and (clearance) amplitudes.
fn study_section(r: &Reproduction, st: &StudyRun) -> String {
    let sw = &st.sweep;
    let census_of = |dir: Direction| {
        let pts: Vec<&SweepPoint> = sw.points.iter().filter(|p| p.direction == dir).collect();
        census(&pts)
    };
    let co = coexisting(sw);
    let coexisting_text = if co.is_empty() {
        inline(REPORT, "no-coexisting").to_string()
    } else {
        let list = co
            .iter()
            .take(MAX_COEXISTING)
            .map(|(v, u, d)| format!("{} (up {u} / down {d})", num(*v)))
            .collect::<Vec<_>>()
            .join(", ");
        let more = if co.len() > MAX_COEXISTING {
            ", …"
        } else {
            ""
        };
        let count = co.len().to_string();
        fill(
            inline(REPORT, "coexisting"),
            &[("count", &count), ("list", &list), ("more", more)],
        )
    };
    let amplitude = if st.amplitude.is_empty() {
        String::new()
    } else {
        let list = st
            .amplitude
            .iter()
            .map(|q| format!("{}: {:.4}", num(q.0), q.1))
            .collect::<Vec<_>>()
            .join(", ");
        fill(block(REPORT, "amplitude"), &[("list", &list)])
    };
    let vars = [
        ("title", st.study.title.to_string()),
        ("preset", st.study.preset_name()),
        ("key", st.study.key.to_string()),
        ("steps", r.resolution.steps(st.study.id).to_string()),
        ("fixed", st.study.fixed_text()),
        ("figure", st.study.figure_file()),
        ("census_up", census_of(Direction::Up)),
        ("census_down", census_of(Direction::Down)),
        ("intervals_up", intervals(sw, Direction::Up)),
        ("intervals_down", intervals(sw, Direction::Down)),
        ("coexisting", coexisting_text),
        ("amplitude", amplitude),
    ];
    render(block(REPORT, "study"), &vars)
}

/// One row per named point of the named-points table.
fn point_rows(r: &Reproduction) -> String {
    r.points
        .iter()
        .map(|pr| {
            let g = &pr.simulation.regime;
            format!(
                "| `{}` | {} = {} | {} | {} | {} | {} | {} | {} | {} | [svg]({}) |\n",
                pr.point.preset,
                study(pr.point.study).symbol,
                num(pr.point.value),
                pr.point.source_says,
                g.label(),
                g.evidence.period.map_or("—".into(), |p| p.to_string()),
                opt(g.evidence.lyapunov),
                opt(g.evidence.lyapunov_sum),
                g.evidence.zero_one_k.map_or("—".into(), k_text),
                g.evidence.impact,
                pr.point.figure_file()
            )
        })
        .collect()
}

/// One bullet per mismatched claim with its discussion, or the all-match line.
fn mismatches(results: &[ClaimResult]) -> String {
    let all = claims();
    let text: String = results
        .iter()
        .filter(|c| !c.matches)
        .map(|c| {
            let discussion = all
                .iter()
                .find(|k| k.id == c.id)
                .map_or("", |k| k.discussion);
            let discussion = if discussion.is_empty() {
                inline(REPORT, "no-discussion")
            } else {
                discussion
            };
            fill(
                block(REPORT, "mismatch"),
                &[
                    ("id", c.id),
                    ("claim", &c.claim),
                    ("discussion", discussion),
                ],
            )
        })
        .collect();
    if text.is_empty() {
        block(REPORT, "no-mismatch").to_string()
    } else {
        text
    }
}

/// The calibration scan as Markdown.
pub fn calibration_markdown(rows: &[CalibrationRow], resolution: &Resolution, cmd: &str) -> String {
    let table: String = rows
        .iter()
        .map(|r| {
            format!(
                "| {:.2} | {:.4e} | {:.4e} | {}/{} | {} |\n",
                r.omega_1000,
                r.driver_kg_m2,
                r.driven_kg_m2,
                r.score,
                r.total,
                r.matched.join(", ")
            )
        })
        .collect();
    let best = super::best(rows).map_or(String::new(), |b| {
        let vars = [
            ("score", b.score.to_string()),
            ("total", b.total.to_string()),
            ("omega", format!("{:.2}", b.omega_1000)),
            ("driver", format!("{:.4e}", b.driver_kg_m2)),
            ("driven", format!("{:.4e}", b.driven_kg_m2)),
            ("matched", b.matched.join(", ")),
        ];
        render(block(CALIBRATION, "best"), &vars)
    });
    let vars = [
        ("command", cmd.to_string()),
        ("resolution", resolution.name.to_string()),
        ("rows", table),
        ("best", best),
    ];
    render(inline(CALIBRATION, "calibration"), &vars)
}

#[cfg(test)]
mod tests {
    use super::super::{PREDICATES, STUDIES};
    use super::*;
    use crate::analysis::{ImpactClass, Regime, RegimeEvidence, RegimeKind};
    use crate::bifurcation::Sweep;
    use crate::physical::Model;
    use crate::preset::Preset;

    fn regime(kind: RegimeKind, period: Option<usize>) -> Regime {
        Regime {
            kind,
            evidence: RegimeEvidence {
                period,
                lyapunov: Some(-0.1),
                lyapunov_sum: Some(-0.2449),
                zero_one_k: Some(0.0),
                impact: ImpactClass::SingleSided,
                dead_zone_fraction: 0.5,
                converging: None,
            },
            reason: String::new(),
        }
    }

    /// A reproduction with hand-made sweeps: up and down differ at one value.
    fn reproduction() -> Reproduction {
        let base = Preset::default();
        let model = Model::from_preset(&base).unwrap();
        let point = |value, direction, kind, period| SweepPoint {
            value,
            direction,
            regime: regime(kind, period),
            poincare_x: vec![1.0, 1.0],
        };
        let studies = STUDIES
            .iter()
            .map(|st| StudyRun {
                study: *st,
                sweep: Sweep {
                    param: st.key.into(),
                    points: vec![
                        point(st.from, Direction::Up, RegimeKind::Periodic, Some(1)),
                        point(st.to, Direction::Up, RegimeKind::Chaotic, None),
                        point(st.to, Direction::Down, RegimeKind::Periodic, Some(2)),
                        point(st.from, Direction::Down, RegimeKind::Periodic, Some(1)),
                    ],
                    steps: 0,
                    rhs_evaluations: 0,
                    notes: Vec::new(),
                },
                amplitude: if st.id == crate::reproduce::StudyId::Clearance {
                    vec![(0.0, 0.14, 1.0), (0.8, 0.09, 2.6)]
                } else {
                    Vec::new()
                },
            })
            .collect();
        Reproduction {
            base,
            model,
            resolution: Resolution::REDUCED,
            studies,
            points: Vec::new(),
            seconds: 1.5,
        }
    }

    fn result(id: &'static str, matches: bool) -> ClaimResult {
        ClaimResult {
            id,
            study: crate::reproduce::StudyId::Clearance,
            claim: format!("claim {id}"),
            check: "a | b".into(),
            result: "ours".into(),
            matches,
        }
    }

    #[test]
    fn report_fills_every_placeholder() {
        let r = reproduction();
        let info = ReportInfo {
            command: "gearscope reproduce --quick".into(),
            calibration_command: "gearscope reproduce --calibrate".into(),
            calibration_file: true,
        };
        let md = report_markdown(&r, &[result("1.1", false), result("1.2", true)], &info);
        assert!(!md.contains("{{"), "unfilled placeholder:\n{md}");
        assert!(md.starts_with("# Reproduction of the source's parameter studies\n\n"));
        // No wall time in the report (it would not regenerate byte for byte).
        assert!(md.contains("`gearscope reproduce --quick` (reduced resolution). Do not edit"));
        assert!(!md.contains("1.5 s"));
        assert!(md.contains("**1 of 2 claims"));
        assert!(md.contains("(scan: [CALIBRATION.md](CALIBRATION.md))."));
        assert!(md.contains("| 1.2 | claim 1.2 | a \\| b | ours | **match** |\n"));
        assert!(md.contains("- **1.1 claim 1.1** — Exact in this model"));
        assert!(md.contains("**coexisting attractors** (up and down branches differ) at 1 values"));
        assert!(md.contains(
            "- half peak-to-peak amplitude of x by b (mm): 0: 0.1400, 0.800: 0.0900\n\n"
        ));
        assert_eq!(md.matches("### Study").count(), 4);
        assert!(md.ends_with("confined to the resonance region.\n"));
        let all = report_markdown(&r, &[result("1.2", true)], &ReportInfo::default());
        assert!(!all.contains("{{"));
        assert!(
            all.contains("## Discussion of the mismatches\n\nEvery claim matches.\n\nOverall:")
        );
        assert!(all.contains("the value least sensitive to the inertia).\n"));
    }

    /// The committed CALIBRATION.md is what `calibration_markdown` renders
    /// from its own table.
    #[test]
    fn committed_calibration_regenerates_from_its_table() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/reproduction/CALIBRATION.md");
        let committed = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let cell = |s: &str| s.trim().parse::<f64>().unwrap();
        let rows: Vec<CalibrationRow> = committed
            .lines()
            .filter(|l| l.starts_with("| ") && l.as_bytes()[2].is_ascii_digit())
            .map(|l| {
                let c: Vec<&str> = l.trim_matches('|').split('|').collect();
                let (score, total) = c[3].trim().split_once('/').unwrap();
                CalibrationRow {
                    omega_1000: cell(c[0]),
                    driver_kg_m2: cell(c[1]),
                    driven_kg_m2: cell(c[2]),
                    score: score.parse().unwrap(),
                    total: total.parse().unwrap(),
                    matched: c[4]
                        .split(',')
                        .map(|id| {
                            let id = id.trim();
                            PREDICATES.iter().find(|p| p.0 == id).unwrap().0
                        })
                        .collect(),
                }
            })
            .collect();
        assert!(rows.len() > 10);
        let md = calibration_markdown(
            &rows,
            &Resolution::REDUCED,
            "gearscope reproduce --calibrate",
        );
        assert_eq!(md, committed);
    }
}
