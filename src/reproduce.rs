//! Reproduction of the source's four parameter studies (docs/model.md §14): the
//! study definitions, the named points, the claims with machine-checkable
//! predicates, the inertia calibration and the Markdown report.
//!
//! Conventions:
//! - Every study runs on a base preset (normally `default`) with the source's
//!   nominal values ([`NOMINAL`]: b 0.5 mm, f_e 0.04, n 1000 rpm, ζ 0.1,
//!   T 0.059 N·m) and one key swept, up and down ([`Direction::Both`]), each
//!   direction its own continuation (coexisting attractors show up as
//!   different branches).
//! - A named point is one simulation of the base preset with the nominal
//!   values and one key changed, started at the static equilibrium: exactly
//!   what loading its `point-*` preset in the explorer gives.
//! - A claim's predicate reads only the regime labels and their evidence
//!   (period, λ1, 0–1 K, impact) and, for the clearance study, the amplitude
//!   of x; it is stated in [`Claim::check`]'s text in the report.
//! - "Regular" means periodic or quasi-periodic; "unresolved" points count as
//!   neither regular nor chaotic.
//! - The calibration scans the attached inertia, expressed as the frequency
//!   ratio ω at 1000 rpm (only the equivalent mass m_e enters the equation, so
//!   it is one number); both attached inertias are scaled by the same factor.
//! - The prose is data: the report's and the calibration table's text are
//!   templates (`reproduce/report.md.tmpl`, `reproduce/calibration.md.tmpl`,
//!   filled by [`report`]), the claim texts are `reproduce/claims.md` (joined
//!   with their predicates by [`claims`]).
//! - The module is pure: no printing, no files; the CLI writes what it returns.

use std::time::Instant;

use rayon::prelude::*;

use crate::bifurcation::{Direction, Sweep, SweepControl, SweepError, SweepSpec, sweep};
use crate::physical::{Model, ModelError, StiffnessCache};
use crate::preset::{Preset, PresetError};
use crate::simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};
use crate::stiffness::quadrature::Guard;

mod claims;
mod evidence;
mod report;
mod template;

pub use claims::{
    Claim, ClaimResult, ClaimText, PREDICATES, Predicate, claim_texts, claims, evaluate,
};
pub use evidence::{coexisting, evidence};
pub use report::{ReportInfo, calibration_markdown, report_markdown};

/// The source's nominal values that each study keeps fixed (docs/model.md §14).
pub const NOMINAL: [(&str, f64); 5] = [
    ("operating.backlash_mm", 0.5),
    ("operating.error_amplitude", 0.04),
    ("operating.speed_rpm", 1000.0),
    ("operating.damping_ratio", 0.1),
    ("operating.torque_nm", 0.059),
];

/// Which of the four studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StudyId {
    /// Flank clearance b, 0–0.8 mm.
    Clearance,
    /// Error amplitude f_e, 0–0.3.
    ErrorAmplitude,
    /// Worm speed n, 100–9000 rpm.
    Speed,
    /// Damping ratio ζ, 0.05–0.2.
    Damping,
}

/// One parameter study of the source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Study {
    /// Which study.
    pub id: StudyId,
    /// Short name, also the preset `study-<name>` and the figure file stem.
    pub name: &'static str,
    /// Title in the report.
    pub title: &'static str,
    /// The swept preset key.
    pub key: &'static str,
    /// Symbol and unit for text, e.g. "b (mm)".
    pub symbol: &'static str,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
}

impl Study {
    /// The built-in preset of this study.
    pub fn preset_name(&self) -> String {
        format!("study-{}", self.name)
    }

    /// The figure file, relative to the report.
    pub fn figure_file(&self) -> String {
        format!("figures/study-{}.svg", self.name)
    }

    /// The values held fixed, as `key = value` text.
    pub fn fixed_text(&self) -> String {
        NOMINAL
            .iter()
            .filter(|(k, _)| *k != self.key)
            .map(|(k, v)| format!("{} = {v}", k.trim_start_matches("operating.")))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The four studies of docs/model.md §14.
pub const STUDIES: [Study; 4] = [
    Study {
        id: StudyId::Clearance,
        name: "clearance",
        title: "Study 1: flank clearance b from 0 to 0.8 mm",
        key: "operating.backlash_mm",
        symbol: "b (mm)",
        from: 0.0,
        to: 0.8,
    },
    Study {
        id: StudyId::ErrorAmplitude,
        name: "error-amplitude",
        title: "Study 2: error amplitude f_e from 0 to 0.3",
        key: "operating.error_amplitude",
        symbol: "f_e",
        from: 0.0,
        to: 0.3,
    },
    Study {
        id: StudyId::Speed,
        name: "speed",
        title: "Study 3: worm speed n from 100 to 9000 rpm",
        key: "operating.speed_rpm",
        symbol: "n (rpm)",
        from: 100.0,
        to: 9000.0,
    },
    Study {
        id: StudyId::Damping,
        name: "damping",
        title: "Study 4: damping ratio ζ from 0.05 to 0.2",
        key: "operating.damping_ratio",
        symbol: "ζ",
        from: 0.05,
        to: 0.2,
    },
];

/// The study of an id.
pub fn study(id: StudyId) -> &'static Study {
    STUDIES
        .iter()
        .find(|s| s.id == id)
        .expect("every id has a study")
}

/// A named operating point of the source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NamedPoint {
    /// The built-in preset that loads it (`point-…`).
    pub preset: &'static str,
    /// The study it belongs to.
    pub study: StudyId,
    /// The value of the study's key.
    pub value: f64,
    /// What the source says about it.
    pub source_says: &'static str,
}

impl NamedPoint {
    /// The figure file, relative to the report.
    pub fn figure_file(&self) -> String {
        format!("figures/{}.svg", self.preset)
    }
}

/// The named points of docs/model.md §14, each a built-in preset.
pub const POINTS: [NamedPoint; 8] = [
    NamedPoint {
        preset: "point-clearance-0.4mm",
        study: StudyId::Clearance,
        value: 0.4,
        source_says: "concentrated Poincaré point set (\"quasi-periodic\")",
    },
    NamedPoint {
        preset: "point-fe-0.04",
        study: StudyId::ErrorAmplitude,
        value: 0.04,
        source_says: "stable period-1",
    },
    NamedPoint {
        preset: "point-fe-0.1",
        study: StudyId::ErrorAmplitude,
        value: 0.1,
        source_says: "chaos (f_e above 0.065)",
    },
    NamedPoint {
        preset: "point-fe-0.2",
        study: StudyId::ErrorAmplitude,
        value: 0.2,
        source_says: "quasi-periodic again",
    },
    NamedPoint {
        preset: "point-speed-3400",
        study: StudyId::Speed,
        value: 3400.0,
        source_says: "period-2 (out of chaos)",
    },
    NamedPoint {
        preset: "point-speed-3500",
        study: StudyId::Speed,
        value: 3500.0,
        source_says: "period-5",
    },
    NamedPoint {
        preset: "point-speed-4400",
        study: StudyId::Speed,
        value: 4400.0,
        source_says: "period-2",
    },
    NamedPoint {
        preset: "point-damping-0.15",
        study: StudyId::Damping,
        value: 0.15,
        source_says: "period-1",
    },
];

/// How finely the studies are resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Name shown in the report ("full", "reduced", …).
    pub name: &'static str,
    /// Values of b (0–0.8 mm).
    pub clearance_steps: usize,
    /// Values of f_e (0–0.3).
    pub error_steps: usize,
    /// Values of n (100–9000 rpm).
    pub speed_steps: usize,
    /// Values of ζ (0.05–0.2).
    pub damping_steps: usize,
    /// Values of b at which the amplitude is measured (own simulations).
    pub amplitude_points: usize,
}

impl Resolution {
    /// The report's resolution: Δb 0.01 mm, Δf_e 0.0025, Δn 50 rpm, Δζ 0.0025.
    pub const FULL: Resolution = Resolution {
        name: "full",
        clearance_steps: 81,
        error_steps: 121,
        speed_steps: 179,
        damping_steps: 61,
        amplitude_points: 17,
    };
    /// The test's and the calibration's resolution: Δb 0.05 mm, Δf_e 0.005,
    /// Δn 100 rpm, Δζ 0.01 (every named point is on the grid).
    pub const REDUCED: Resolution = Resolution {
        name: "reduced",
        clearance_steps: 17,
        error_steps: 61,
        speed_steps: 90,
        damping_steps: 16,
        amplitude_points: 9,
    };

    /// Number of values of a study.
    pub fn steps(&self, id: StudyId) -> usize {
        match id {
            StudyId::Clearance => self.clearance_steps,
            StudyId::ErrorAmplitude => self.error_steps,
            StudyId::Speed => self.speed_steps,
            StudyId::Damping => self.damping_steps,
        }
    }

    /// Simulations one run needs (for progress).
    pub fn simulations(&self) -> usize {
        2 * (self.clearance_steps + self.error_steps + self.speed_steps + self.damping_steps)
            + self.amplitude_points
            + POINTS.len()
    }
}

/// Why a reproduction could not run.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// A preset value was refused.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// A sweep failed.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// The physical model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A simulation failed.
    #[error("{preset}: {source}")]
    Simulation {
        /// Which point.
        preset: String,
        /// Cause.
        #[source]
        source: SimulationError,
    },
    /// No inertia gives the requested ω at 1000 rpm.
    #[error("no attached inertia gives omega = {0} at 1000 rpm")]
    Calibration(f64),
}

impl ReproduceError {
    /// Whether the run was cancelled.
    pub fn is_cancelled(&self) -> bool {
        match self {
            ReproduceError::Sweep(e) => e.is_cancelled(),
            ReproduceError::Simulation { source, .. } => source.is_cancelled(),
            _ => false,
        }
    }
}

/// A study's result.
#[derive(Debug, Clone)]
pub struct StudyRun {
    /// The study.
    pub study: Study,
    /// The sweep, both directions.
    pub sweep: Sweep,
    /// (b, half peak-to-peak of x, mean x) for the clearance study; empty otherwise.
    pub amplitude: Vec<(f64, f64, f64)>,
}

/// A named point's result.
#[derive(Debug, Clone)]
pub struct PointRun {
    /// The point.
    pub point: NamedPoint,
    /// Its simulation.
    pub simulation: Simulation,
}

/// Everything one reproduction computed.
#[derive(Debug, Clone)]
pub struct Reproduction {
    /// The base preset (nominal values applied).
    pub base: Preset,
    /// Its model at the nominal point (ω at 1000 rpm, k_m, f_n, …).
    pub model: Model,
    /// The resolution used.
    pub resolution: Resolution,
    /// The four studies, in [`STUDIES`] order.
    pub studies: Vec<StudyRun>,
    /// The named points, in [`POINTS`] order.
    pub points: Vec<PointRun>,
    /// Wall time, seconds.
    pub seconds: f64,
}

impl Reproduction {
    /// The run of a study.
    pub fn study(&self, id: StudyId) -> &StudyRun {
        self.studies
            .iter()
            .find(|s| s.study.id == id)
            .expect("every study is run")
    }

    /// The run of a named point (by preset name).
    pub fn point(&self, preset: &str) -> &PointRun {
        self.points
            .iter()
            .find(|p| p.point.preset == preset)
            .expect("every named point is run")
    }
}

/// `base` with the source's nominal values applied.
pub fn nominal(base: &Preset) -> Result<Preset, PresetError> {
    let mut p = base.clone();
    for (k, v) in NOMINAL {
        p.set(k, &crate::numfmt::literal(v))?;
    }
    Ok(p)
}

/// The preset of a named point: `base`, nominal values, the point's value.
pub fn point_preset(base: &Preset, point: &NamedPoint) -> Result<Preset, PresetError> {
    let mut p = nominal(base)?;
    p.set(study(point.study).key, &crate::numfmt::literal(point.value))?;
    Ok(p)
}

/// ω = Ω_h/ω_n of `preset` at 1000 rpm.
pub fn omega_at_1000(preset: &Preset) -> Result<f64, ReproduceError> {
    let mut p = preset.clone();
    p.set("operating.speed_rpm", "1000")?;
    Ok(Model::from_preset(&p)?.params.omega)
}

/// `base` with both attached inertias scaled by one factor so that ω at
/// 1000 rpm is `omega` (bisection on the factor; the blanks stay), the
/// inertias rounded to 4 significant digits.
pub fn with_omega_at_1000(base: &Preset, omega: f64) -> Result<Preset, ReproduceError> {
    let (i1, i2) = (base.inertia.driver_kg_m2, base.inertia.driven_kg_m2);
    let scaled = |s: f64| -> Result<Preset, ReproduceError> {
        let mut p = base.clone();
        p.set("inertia.driver_kg_m2", &format!("{:.4e}", i1 * s))?;
        p.set("inertia.driven_kg_m2", &format!("{:.4e}", i2 * s))?;
        Ok(p)
    };
    let (mut lo, mut hi) = (-6.0f64, 6.0f64); // log10 of the factor
    if !(omega_at_1000(&scaled(10f64.powf(lo))?)? < omega
        && omega_at_1000(&scaled(10f64.powf(hi))?)? > omega)
    {
        return Err(ReproduceError::Calibration(omega));
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if omega_at_1000(&scaled(10f64.powf(mid))?)? < omega {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    scaled(10f64.powf(0.5 * (lo + hi)))
}

/// Run the four studies and the named points on `base` (normally `default`).
/// `control.progress` receives the overall fraction done.
pub fn run(
    base: &Preset,
    resolution: &Resolution,
    control: &Control,
) -> Result<Reproduction, ReproduceError> {
    let start = Instant::now();
    let base = nominal(base)?;
    // The studies and the named points share one stiffness cache (the
    // stiffness depends on the geometry and the load only).
    let cache = StiffnessCache::new();
    let shared = SweepControl {
        cancel: control.cancel,
        progress: None,
        stiffness: Some(&cache),
    };
    let model = Model::from_preset_cached(&base, Guard::default(), Some(&cache))?;
    let total = resolution.simulations() as f64;
    let mut done = 0.0;
    let report = |d: f64| {
        if let Some(f) = control.progress {
            f((d / total).min(1.0));
        }
    };
    let mut studies = Vec::new();
    for s in STUDIES {
        let steps = resolution.steps(s.id);
        let n = (2 * steps) as f64;
        let offset = done;
        let inner_progress = |f: f64| report(offset + f * n);
        let inner = SweepControl {
            cancel: control.cancel,
            progress: Some(&inner_progress),
            stiffness: Some(&cache),
        };
        let sw = sweep(
            &base,
            &SweepSpec {
                key: s.key.into(),
                from: s.from,
                to: s.to,
                steps,
                direction: Direction::Both,
                parallel: true,
            },
            &inner,
        )?;
        done += n;
        let amplitude = if s.id == StudyId::Clearance {
            let r = clearance_amplitudes(&base, &s, resolution, &shared);
            done += resolution.amplitude_points as f64;
            r?
        } else {
            Vec::new()
        };
        report(done);
        studies.push(StudyRun {
            study: s,
            sweep: sw,
            amplitude,
        });
    }
    let points = named_points(&base, &shared)?;
    report(total);
    Ok(Reproduction {
        base,
        model,
        resolution: *resolution,
        studies,
        points,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// (b, half peak-to-peak of x, mean x) at `amplitude_points` even values of
/// the clearance study, each its own simulation from the static equilibrium.
fn clearance_amplitudes(
    base: &Preset,
    s: &Study,
    resolution: &Resolution,
    control: &SweepControl,
) -> Result<Vec<(f64, f64, f64)>, ReproduceError> {
    let values = crate::bifurcation::values(s.from, s.to, resolution.amplitude_points);
    values
        .par_iter()
        .map(|&b| {
            let mut p = base.clone();
            p.set(s.key, &crate::numfmt::literal(b))?;
            let sim = simulate_preset(&p, control)?;
            let mean = sim.spectrum.mean;
            Ok((b, 0.5 * (sim.x_range[1] - sim.x_range[0]), mean))
        })
        .collect()
}

/// Every named point simulated, in [`POINTS`] order; an error names its preset.
fn named_points(base: &Preset, control: &SweepControl) -> Result<Vec<PointRun>, ReproduceError> {
    POINTS
        .par_iter()
        .map(|pt| {
            let p = point_preset(base, pt)?;
            simulate_preset(&p, control)
                .map(|simulation| PointRun {
                    point: *pt,
                    simulation,
                })
                .map_err(|e| match e {
                    ReproduceError::Simulation { source, .. } => ReproduceError::Simulation {
                        preset: pt.preset.into(),
                        source,
                    },
                    other => other,
                })
        })
        .collect()
}

fn simulate_preset(p: &Preset, control: &SweepControl) -> Result<Simulation, ReproduceError> {
    let model = Model::from_preset_cached(p, Guard::default(), control.stiffness)?;
    let settings = SimulationSettings::from_preset(p);
    let inner = Control {
        cancel: control.cancel,
        ..Control::default()
    };
    simulate(&model.params, &settings, &inner).map_err(|source| ReproduceError::Simulation {
        preset: p.name.clone(),
        source,
    })
}

// ---------------------------------------------------------------------------
// Calibration

/// One candidate of the calibration scan.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationRow {
    /// ω at 1000 rpm.
    pub omega_1000: f64,
    /// Attached driver inertia, kg·m².
    pub driver_kg_m2: f64,
    /// Attached driven inertia, kg·m².
    pub driven_kg_m2: f64,
    /// Claims matched.
    pub score: usize,
    /// Claims in all.
    pub total: usize,
    /// Ids of the matched claims.
    pub matched: Vec<&'static str>,
}

/// The default candidates: ω at 1000 rpm from 0.3 to 2.0 in steps of 0.05.
pub fn default_candidates() -> Vec<f64> {
    (0..=34).map(|i| 0.3 + 0.05 * i as f64).collect()
}

/// Score one candidate ω at 1000 rpm.
pub fn score_candidate(
    base: &Preset,
    omega_1000: f64,
    resolution: &Resolution,
    control: &Control,
) -> Result<CalibrationRow, ReproduceError> {
    let p = with_omega_at_1000(base, omega_1000)?;
    let r = run(&p, resolution, control)?;
    let results = evaluate(&r);
    let matched: Vec<&'static str> = results.iter().filter(|c| c.matches).map(|c| c.id).collect();
    Ok(CalibrationRow {
        omega_1000,
        driver_kg_m2: p.inertia.driver_kg_m2,
        driven_kg_m2: p.inertia.driven_kg_m2,
        score: matched.len(),
        total: results.len(),
        matched,
    })
}

/// The chosen candidate: among the best-scoring rows, the middle of the
/// longest run of consecutive candidates that match the same claims (the
/// most robust choice; ties go to the smaller ω).
pub fn best(rows: &[CalibrationRow]) -> Option<&CalibrationRow> {
    let top = rows.iter().map(|r| r.score).max()?;
    let mut best: Option<(usize, usize)> = None; // (start, len)
    let mut i = 0;
    while i < rows.len() {
        if rows[i].score != top {
            i += 1;
            continue;
        }
        let mut j = i;
        while j + 1 < rows.len()
            && rows[j + 1].score == top
            && rows[j + 1].matched == rows[i].matched
        {
            j += 1;
        }
        let len = j - i + 1;
        if best.is_none_or(|(_, l)| len > l) {
            best = Some((i, len));
        }
        i = j + 1;
    }
    best.map(|(start, len)| &rows[start + (len - 1) / 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_points_lie_on_both_grids() {
        for res in [Resolution::FULL, Resolution::REDUCED] {
            for pt in POINTS {
                let s = study(pt.study);
                let vals = crate::bifurcation::values(s.from, s.to, res.steps(pt.study));
                assert!(
                    vals.iter().any(|v| (v - pt.value).abs() < 1e-9 * (1.0 + v)),
                    "{} not on the {} grid",
                    pt.preset,
                    res.name
                );
            }
        }
    }

    #[test]
    fn point_presets_match_their_definition() {
        let base = Preset::default();
        for pt in POINTS {
            let builtin = Preset::builtin(pt.preset).unwrap_or_else(|e| panic!("{e}"));
            let mut expected = point_preset(&base, &pt).unwrap();
            expected.name = builtin.name.clone();
            expected.description = builtin.description.clone();
            expected.expect = builtin.expect.clone();
            assert_eq!(builtin, expected, "{}", pt.preset);
        }
        for st in STUDIES {
            let builtin = Preset::builtin(&st.preset_name()).unwrap();
            let mut expected = nominal(&base).unwrap();
            expected.name = builtin.name.clone();
            expected.description = builtin.description.clone();
            expected.explore = builtin.explore.clone();
            assert_eq!(builtin, expected, "{}", st.preset_name());
        }
    }

    #[test]
    fn omega_calibration_inverts() {
        let p = with_omega_at_1000(&Preset::default(), 1.3).unwrap();
        let w = omega_at_1000(&p).unwrap();
        assert!((w - 1.3).abs() < 1e-3, "{w}");
    }
}
