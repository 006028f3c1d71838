//! Reproduction of the source's four parameter studies (MODEL.md §5): the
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
//! - The module is pure: no printing, no files; the CLI writes what it returns.

use std::fmt::Write as _;
use std::time::Instant;

use rayon::prelude::*;

use crate::analysis::{Regime, RegimeKind};
use crate::bifurcation::{Direction, Sweep, SweepError, SweepPoint, SweepSpec, sweep};
use crate::physical::{Model, ModelError};
use crate::preset::{Preset, PresetError};
use crate::simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};

/// The source's nominal values that each study keeps fixed (MODEL.md §5).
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

/// The four studies of MODEL.md §5.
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

/// The named points of MODEL.md §5, each a built-in preset.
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

/// A value as `--set` text.
fn value_text(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

/// `base` with the source's nominal values applied.
pub fn nominal(base: &Preset) -> Result<Preset, PresetError> {
    let mut p = base.clone();
    for (k, v) in NOMINAL {
        p.set(k, &value_text(v))?;
    }
    Ok(p)
}

/// The preset of a named point: `base`, nominal values, the point's value.
pub fn point_preset(base: &Preset, point: &NamedPoint) -> Result<Preset, PresetError> {
    let mut p = nominal(base)?;
    p.set(study(point.study).key, &value_text(point.value))?;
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
    let model = Model::from_preset(&base)?;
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
        let inner = Control {
            cancel: control.cancel,
            progress: Some(&inner_progress),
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
            let values = crate::bifurcation::values(s.from, s.to, resolution.amplitude_points);
            let r: Result<Vec<_>, ReproduceError> = values
                .par_iter()
                .map(|&b| {
                    let mut p = base.clone();
                    p.set(s.key, &value_text(b))?;
                    let sim = simulate_preset(&p, control)?;
                    let mean = sim.spectrum.mean;
                    Ok((b, 0.5 * (sim.x_range[1] - sim.x_range[0]), mean))
                })
                .collect();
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
    let sims: Result<Vec<_>, ReproduceError> = POINTS
        .par_iter()
        .map(|pt| {
            let p = point_preset(&base, pt)?;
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
        .collect();
    let points = sims?;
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

fn simulate_preset(p: &Preset, control: &Control) -> Result<Simulation, ReproduceError> {
    let model = Model::from_preset(p)?;
    let settings = SimulationSettings::from_preset(p);
    let inner = Control {
        cancel: control.cancel,
        progress: None,
    };
    simulate(&model.params, &settings, &inner).map_err(|source| ReproduceError::Simulation {
        preset: p.name.clone(),
        source,
    })
}

// ---------------------------------------------------------------------------
// Claims

/// One claim of the source with its predicate.
pub struct Claim {
    /// Stable id, e.g. "2.3".
    pub id: &'static str,
    /// The study it belongs to.
    pub study: StudyId,
    /// The claim, as the source makes it.
    pub claim: &'static str,
    /// What the predicate checks, precisely.
    pub check: &'static str,
    /// Why the model may disagree (printed only for a mismatch).
    pub discussion: &'static str,
    /// The predicate: result text with evidence, and whether it holds.
    pub eval: fn(&Reproduction) -> (String, bool),
}

/// The evaluated claim.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimResult {
    /// Claim id.
    pub id: &'static str,
    /// Study.
    pub study: StudyId,
    /// The claim, as the source makes it.
    pub claim: String,
    /// What was checked.
    pub check: String,
    /// Our result with its evidence (period, λ1, K).
    pub result: String,
    /// Whether our result matches.
    pub matches: bool,
}

fn num(v: f64) -> String {
    let a = v.abs();
    if v.fract() == 0.0 && (1.0..1e6).contains(&a) {
        return format!("{v:.0}").replace('-', "\u{2212}");
    }
    let s = if v == 0.0 {
        "0".to_string()
    } else if (0.01..1e4).contains(&a) {
        format!("{v:.3}")
    } else {
        format!("{v:.2e}")
    };
    s.replace('-', "\u{2212}")
}

fn k_text(k: f64) -> String {
    format!("{k:.2}").replace('-', "\u{2212}")
}

fn opt(v: Option<f64>) -> String {
    v.map_or("—".into(), num)
}

/// "period-2 (λ1 = −0.061, K = 0.02, single-sided)".
pub fn evidence(r: &Regime) -> String {
    format!(
        "{} (λ1 = {}, K = {}, {} impact)",
        r.label(),
        opt(r.lyapunov),
        r.zero_one_k.map_or("—".into(), k_text),
        r.impact
    )
}

fn is_regular(k: RegimeKind) -> bool {
    matches!(k, RegimeKind::Periodic | RegimeKind::QuasiPeriodic)
}

/// Points of a sweep with value in [lo, hi] (a relative tolerance on the ends).
fn within(sw: &Sweep, lo: f64, hi: f64) -> Vec<&SweepPoint> {
    let tol = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
    sw.points
        .iter()
        .filter(|p| p.value >= lo - tol && p.value <= hi + tol)
        .collect()
}

/// Counts of each regime among `pts`: "12 P1, 3 P2, 5 chaotic".
fn census(pts: &[&SweepPoint]) -> String {
    let mut labels: Vec<(String, usize)> = Vec::new();
    for p in pts {
        let l = short_label(&p.regime);
        match labels.iter_mut().find(|(n, _)| *n == l) {
            Some((_, c)) => *c += 1,
            None => labels.push((l, 1)),
        }
    }
    labels.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    labels
        .iter()
        .map(|(l, c)| format!("{c} {l}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn short_label(r: &Regime) -> String {
    match (r.kind, r.period) {
        (RegimeKind::Periodic, Some(p)) => format!("P{p}"),
        (RegimeKind::QuasiPeriodic, _) => "QP".into(),
        (k, _) => k.as_str().into(),
    }
}

fn count(pts: &[&SweepPoint], kind: RegimeKind) -> usize {
    pts.iter().filter(|p| p.regime.kind == kind).count()
}

/// The sweep labels at one value, both directions: "up P2, down P2".
fn branches_at(sw: &Sweep, v: f64) -> String {
    let pts = within(sw, v, v);
    if pts.is_empty() {
        return "not on the sweep grid".into();
    }
    pts.iter()
        .map(|p| format!("{} {}", p.direction.as_str(), short_label(&p.regime)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn point_claim(r: &Reproduction, preset: &str, ok: impl Fn(&Simulation) -> bool) -> (String, bool) {
    let pr = r.point(preset);
    let s = &pr.simulation;
    let sw = &r.study(pr.point.study).sweep;
    (
        format!(
            "{}: {}; sweep branches there: {}",
            preset,
            evidence(&s.regime),
            branches_at(sw, pr.point.value)
        ),
        ok(s),
    )
}

fn periodic_with(s: &Simulation, p: usize) -> bool {
    s.regime.kind == RegimeKind::Periodic && s.regime.period == Some(p)
}

/// Spearman rank correlation (ties get their mean rank).
fn spearman(xs: &[f64], ys: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        let mut i = 0;
        while i < idx.len() {
            let mut j = i;
            while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
                j += 1;
            }
            for &k in &idx[i..=j] {
                r[k] = 0.5 * (i + j) as f64;
            }
            i = j + 1;
        }
        r
    }
    let (a, b) = (ranks(xs), ranks(ys));
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(&b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    if va == 0.0 || vb == 0.0 {
        0.0
    } else {
        cov / (va * vb).sqrt()
    }
}

/// Chaotic fraction of the points in [lo, hi], with a census.
fn chaos_fraction(sw: &Sweep, lo: f64, hi: f64) -> (f64, String) {
    let pts = within(sw, lo, hi);
    let f = count(&pts, RegimeKind::Chaotic) as f64 / pts.len().max(1) as f64;
    (f, census(&pts))
}

/// The claims of MODEL.md §5, in order.
pub fn claims() -> Vec<Claim> {
    vec![
        Claim {
            id: "1.1",
            study: StudyId::Clearance,
            claim: "b 0 → 0.8 mm: the vibration amplitude grows with b",
            check: "half peak-to-peak amplitude of x (own simulations on an even b grid): Spearman ρ(b, A) ≥ 0.8 and A(0.8 mm) > 1.05 A(0)",
            discussion: "Exact in this model: while the motion touches only the drive flank (single-sided impacts, x > −β_b), y = x − β_b obeys an equation in which β_b does not appear, so every b > 0 gives the same orbit shifted by β_b: the amplitude is independent of b (b = 0 differs only because there is no dead zone there). What grows with b is the displacement x itself (mean x, ρ = 1), which is presumably what the source's bifurcation diagram shows.",
            eval: |r| {
                let a = &r.study(StudyId::Clearance).amplitude;
                let xs: Vec<f64> = a.iter().map(|q| q.0).collect();
                let ys: Vec<f64> = a.iter().map(|q| q.1).collect();
                let rho = spearman(&xs, &ys);
                let (first, last) = (ys[0], ys[ys.len() - 1]);
                let list = a
                    .iter()
                    .step_by((a.len() / 5).max(1))
                    .map(|q| format!("A({}) = {:.4}", num(q.0), q.1))
                    .collect::<Vec<_>>()
                    .join(", ");
                let mean_rho = spearman(&xs, &a.iter().map(|q| q.2).collect::<Vec<_>>());
                (
                    format!(
                        "ρ = {:.2}; {list}, A(0.8) = {last:.4}; mean x: ρ = {mean_rho:.2}",
                        rho
                    ),
                    rho >= 0.8 && last > 1.05 * first,
                )
            },
        },
        Claim {
            id: "1.2",
            study: StudyId::Clearance,
            claim: "b 0 → 0.8 mm: no chaos",
            check: "no chaotic point in either sweep direction",
            discussion: "",
            eval: |r| {
                let pts = within(&r.study(StudyId::Clearance).sweep, 0.0, 0.8);
                (
                    format!("up + down: {}", census(&pts)),
                    count(&pts, RegimeKind::Chaotic) == 0,
                )
            },
        },
        Claim {
            id: "1.3",
            study: StudyId::Clearance,
            claim: "b 0 → 0.8 mm: a stable quasi-periodic motion throughout",
            check: "at least half of the points (both directions) quasi-periodic",
            discussion: "Our engine labels a motion quasi-periodic only when the Poincaré points do not repeat and λ1 ≈ 0. At f_e = 0.04 the motion is a stable periodic orbit (λ1 < 0, repeating Poincaré points): the source's \"concentrated point set\" is what a periodic orbit looks like, and its \"quasi-periodic\" is most likely a loose name for it.",
            eval: |r| {
                let pts = within(&r.study(StudyId::Clearance).sweep, 0.0, 0.8);
                let q = count(&pts, RegimeKind::QuasiPeriodic);
                (
                    format!("{q} of {} quasi-periodic ({})", pts.len(), census(&pts)),
                    2 * q >= pts.len(),
                )
            },
        },
        Claim {
            id: "1.4",
            study: StudyId::Clearance,
            claim: "b = 0.4 mm: a concentrated Poincaré point set",
            check: "point simulation not chaotic, and its Poincaré x spread ≤ 25 % of the peak-to-peak x",
            discussion: "",
            eval: |r| {
                let s = &r.point("point-clearance-0.4mm").simulation;
                let (lo, hi) = s
                    .poincare
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                        (a.min(q[0]), b.max(q[0]))
                    });
                let spread = hi - lo;
                let pp = s.x_range[1] - s.x_range[0];
                let (text, _) = point_claim(r, "point-clearance-0.4mm", |_| true);
                (
                    format!(
                        "{text}; Poincaré x spread {} vs peak-to-peak x {}",
                        num(spread),
                        num(pp)
                    ),
                    s.regime.kind != RegimeKind::Chaotic && spread <= 0.25 * pp,
                )
            },
        },
        Claim {
            id: "2.1",
            study: StudyId::ErrorAmplitude,
            claim: "f_e 0.01–0.06: periodic or quasi-periodic",
            check: "every point with 0.01 ≤ f_e ≤ 0.06, both directions, periodic or quasi-periodic",
            discussion: "",
            eval: |r| {
                let pts = within(&r.study(StudyId::ErrorAmplitude).sweep, 0.01, 0.06);
                let ok = pts.iter().all(|p| is_regular(p.regime.kind));
                (format!("up + down: {}", census(&pts)), ok)
            },
        },
        Claim {
            id: "2.2",
            study: StudyId::ErrorAmplitude,
            claim: "f_e = 0.04: stable period-1",
            check: "point simulation (preset point-fe-0.04) period-1",
            discussion: "The calibration trades this claim against the onset of chaos just above 0.065 (claim 2.3): in our model the route to chaos is a period-doubling cascade that needs a range of f_e, so a period-1 orbit at 0.04 and chaos at 0.07 cannot both hold at one inertia.",
            eval: |r| point_claim(r, "point-fe-0.04", |s| periodic_with(s, 1)),
        },
        Claim {
            id: "2.3",
            study: StudyId::ErrorAmplitude,
            claim: "f_e above ≈ 0.065: chaos",
            check: "first chaotic f_e of the up sweep in [0.055, 0.08], and at least half of the points in (0.065, 0.19] chaotic (both directions)",
            discussion: "In our model chaos is reached through a period-doubling cascade out of the period-1 orbit (period-2 from f_e ≈ 0.05 at the calibrated inertia, then period-4, period-8, chaos); where it begins depends on ω. The onset the source reports (0.065) and its period-1 at 0.04 (claim 2.2) are too close together for a cascade to fit between them: in the calibration scan no candidate satisfies both 2.2 and 2.3, and the calibration keeps 2.2 because it comes with more matching claims.",
            eval: |r| {
                let sw = &r.study(StudyId::ErrorAmplitude).sweep;
                let onset = sw
                    .points
                    .iter()
                    .filter(|p| p.direction == Direction::Up)
                    .find(|p| p.regime.kind == RegimeKind::Chaotic)
                    .map(|p| p.value);
                let (f, c) = chaos_fraction(sw, 0.0650001, 0.19);
                let pt = &r.point("point-fe-0.1").simulation;
                (
                    format!(
                        "first chaotic f_e (up) {}; chaotic fraction in (0.065, 0.19] {:.0} % ({c}); point-fe-0.1: {}",
                        opt(onset),
                        100.0 * f,
                        evidence(&pt.regime)
                    ),
                    onset.is_some_and(|o| (0.055..=0.08).contains(&o)) && f >= 0.5,
                )
            },
        },
        Claim {
            id: "2.4",
            study: StudyId::ErrorAmplitude,
            claim: "f_e = 0.2: back to quasi-periodic",
            check: "point simulation (preset point-fe-0.2) quasi-periodic",
            discussion: "A strict quasi-periodic label needs an invariant torus (no repeating Poincaré points and λ1 ≈ 0), which this one-degree-of-freedom forced equation reaches only through a Neimark–Sacker bifurcation. What our model shows around f_e = 0.2 is the structure the source describes, regular motion between two chaotic ranges, but the regular motion is a periodic window (period-3 and its doublings, see the study's regime intervals) that ends just below 0.2, where the labels are unresolved or chaotic. The source's \"quasi-periodic\" is most likely that window.",
            eval: |r| {
                let (text, ok) = point_claim(r, "point-fe-0.2", |s| {
                    s.regime.kind == RegimeKind::QuasiPeriodic
                });
                let sw = &r.study(StudyId::ErrorAmplitude).sweep;
                let step = (0.3 - 0.0) / (r.resolution.error_steps - 1) as f64;
                (
                    format!(
                        "{text}; neighbours f_e = {}: {}, f_e = {}: {}",
                        num(0.2 - step),
                        branches_at(sw, 0.2 - step),
                        num(0.2 + step),
                        branches_at(sw, 0.2 + step)
                    ),
                    ok,
                )
            },
        },
        Claim {
            id: "2.5",
            study: StudyId::ErrorAmplitude,
            claim: "beyond f_e ≈ 0.2: chaos again",
            check: "at least half of the points in [0.22, 0.3] chaotic (both directions)",
            discussion: "",
            eval: |r| {
                let (f, c) = chaos_fraction(&r.study(StudyId::ErrorAmplitude).sweep, 0.22, 0.3);
                (
                    format!("chaotic fraction {:.0} % ({c})", 100.0 * f),
                    f >= 0.5,
                )
            },
        },
        Claim {
            id: "3.1",
            study: StudyId::Speed,
            claim: "n 100 → 9000 rpm: chaotic at most speeds",
            check: "more than half of all points (both directions) chaotic",
            discussion: "Not reproducible with this equation at any inertia: far above the primary resonance the excitation f_e ω² cos ωτ is balanced by inertia, x″ ≈ f_e ω² cos ωτ, so the motion is a period-1 orbit of amplitude ≈ f_e around the loaded flank; far below it the response is quasi-static. Chaos needs the resonance band, which covers a limited speed range. Claim 3.1 also contradicts the period-1 motion at 1000 rpm of claim 2.2 (MODEL.md §5).",
            eval: |r| {
                let sw = &r.study(StudyId::Speed).sweep;
                let (f, c) = chaos_fraction(sw, 100.0, 9000.0);
                let chaotic: Vec<f64> = sw
                    .points
                    .iter()
                    .filter(|p| p.regime.kind == RegimeKind::Chaotic)
                    .map(|p| p.value)
                    .collect();
                let span = match (
                    chaotic.iter().copied().reduce(f64::min),
                    chaotic.iter().copied().reduce(f64::max),
                ) {
                    (Some(a), Some(b)) => format!("; chaos only within {a:.0}–{b:.0} rpm"),
                    _ => String::new(),
                };
                (
                    format!("chaotic fraction {:.0} % ({c}){span}", 100.0 * f),
                    f > 0.5,
                )
            },
        },
        Claim {
            id: "3.2",
            study: StudyId::Speed,
            claim: "n 3400–5100 rpm: periodic or quasi-periodic",
            check: "every point with 3400 ≤ n ≤ 5100 rpm, both directions, periodic or quasi-periodic",
            discussion: "",
            eval: |r| {
                let pts = within(&r.study(StudyId::Speed).sweep, 3400.0, 5100.0);
                let ok = pts.iter().all(|p| is_regular(p.regime.kind));
                (format!("up + down: {}", census(&pts)), ok)
            },
        },
        Claim {
            id: "3.3",
            study: StudyId::Speed,
            claim: "n = 3400 rpm: period-2 (out of chaos)",
            check: "point simulation (preset point-speed-3400) period-2",
            discussion: "At the calibrated inertia 3400 rpm lies well above the resonance band, where the orbit is period-1. The subharmonic (period-2, period-5) windows of our model lie inside the resonance band, at lower speeds.",
            eval: |r| point_claim(r, "point-speed-3400", |s| periodic_with(s, 2)),
        },
        Claim {
            id: "3.4",
            study: StudyId::Speed,
            claim: "n = 3500 rpm: period-5",
            check: "point simulation (preset point-speed-3500) period-5",
            discussion: "As for 3.3: above the resonance band the orbit is period-1.",
            eval: |r| point_claim(r, "point-speed-3500", |s| periodic_with(s, 5)),
        },
        Claim {
            id: "3.5",
            study: StudyId::Speed,
            claim: "n = 4400 rpm: period-2",
            check: "point simulation (preset point-speed-4400) period-2",
            discussion: "As for 3.3: above the resonance band the orbit is period-1.",
            eval: |r| point_claim(r, "point-speed-4400", |s| periodic_with(s, 2)),
        },
        Claim {
            id: "4.1",
            study: StudyId::Damping,
            claim: "ζ 0.05 → 0.2: more damping suppresses chaos (lower damping: irregular oscillations)",
            check: "some chaotic point with ζ < 0.1 and none with ζ ≥ 0.15 (both directions)",
            discussion: "The study runs at the nominal f_e = 0.04 and 1000 rpm, where the source itself reports period-1 motion at ζ = 0.1 (claim 2.2). Irregular motion at low damping then needs the nominal point to sit close to the period-doubling cascade; in the calibration scan no candidate satisfies both 4.1 and 2.2. Here lower damping only doubles the period (period-2 for ζ below ≈ 0.065), and more damping does return period-1, the trend the source describes, but without chaos to suppress.",
            eval: |r| {
                let sw = &r.study(StudyId::Damping).sweep;
                let low = within(sw, 0.05, 0.0999999);
                let high = within(sw, 0.15, 0.2);
                (
                    format!("ζ < 0.1: {}; ζ ≥ 0.15: {}", census(&low), census(&high)),
                    count(&low, RegimeKind::Chaotic) > 0 && count(&high, RegimeKind::Chaotic) == 0,
                )
            },
        },
        Claim {
            id: "4.2",
            study: StudyId::Damping,
            claim: "ζ = 0.15: period-1",
            check: "point simulation (preset point-damping-0.15) period-1",
            discussion: "",
            eval: |r| point_claim(r, "point-damping-0.15", |s| periodic_with(s, 1)),
        },
    ]
}

/// Evaluate every claim on a reproduction.
pub fn evaluate(r: &Reproduction) -> Vec<ClaimResult> {
    claims()
        .into_iter()
        .map(|c| {
            let (result, matches) = (c.eval)(r);
            ClaimResult {
                id: c.id,
                study: c.study,
                claim: c.claim.into(),
                check: c.check.into(),
                result,
                matches,
            }
        })
        .collect()
}

/// Values where the up and down branches disagree (label, or the Poincaré
/// mean of two periodic orbits): coexisting attractors.
pub fn coexisting(sw: &Sweep) -> Vec<(f64, String, String)> {
    let up: Vec<&SweepPoint> = sw
        .points
        .iter()
        .filter(|p| p.direction == Direction::Up)
        .collect();
    let mut out = Vec::new();
    for d in sw.points.iter().filter(|p| p.direction == Direction::Down) {
        let Some(u) = up
            .iter()
            .find(|u| (u.value - d.value).abs() <= 1e-9 * (1.0 + d.value.abs()))
        else {
            continue;
        };
        let (mut lu, mut ld) = (short_label(&u.regime), short_label(&d.regime));
        let mean = |p: &SweepPoint| p.poincare_x.iter().sum::<f64>() / p.poincare_x.len() as f64;
        if lu != ld {
            out.push((d.value, lu, ld));
        } else if u.regime.kind == RegimeKind::Periodic && different_orbits(u, d) {
            lu.push_str(&format!(" at x̄ {:.4}", mean(u)));
            ld.push_str(&format!(" at x̄ {:.4}", mean(d)));
            out.push((d.value, lu, ld));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Whether two periodic points of equal period are different orbits: the
/// sorted x of one period of each differ by more than 1e-3 (relative).
fn different_orbits(a: &SweepPoint, b: &SweepPoint) -> bool {
    let p = a.regime.period.unwrap_or(1).max(1);
    let last = |q: &SweepPoint| {
        let n = q.poincare_x.len();
        let mut v: Vec<f64> = q.poincare_x[n.saturating_sub(p)..].to_vec();
        v.sort_by(f64::total_cmp);
        v
    };
    let (x, y) = (last(a), last(b));
    let scale = 1.0 + x.iter().chain(&y).fold(0.0f64, |m, v| m.max(v.abs()));
    x.len() != y.len() || x.iter().zip(&y).any(|(u, v)| (u - v).abs() > 1e-3 * scale)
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

/// The calibration scan as Markdown.
pub fn calibration_markdown(rows: &[CalibrationRow], resolution: &Resolution, cmd: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Calibration of the attached inertia\n");
    let _ = writeln!(
        s,
        "Generated by `{cmd}`. Each candidate scales both attached inertias of the base preset by one factor so that ω = Ω_h/ω_n at 1000 rpm takes the listed value, runs the four studies and the named points at the `{}` resolution and counts the claims of MODEL.md §5 that hold (see REPRODUCTION.md for the predicates).\n",
        resolution.name
    );
    let _ = writeln!(
        s,
        "| ω at 1000 rpm | driver kg·m² | driven kg·m² | score | matched claims |"
    );
    let _ = writeln!(s, "|---:|---:|---:|---:|---|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {:.2} | {:.4e} | {:.4e} | {}/{} | {} |",
            r.omega_1000,
            r.driver_kg_m2,
            r.driven_kg_m2,
            r.score,
            r.total,
            r.matched.join(", ")
        );
    }
    if let Some(b) = best(rows) {
        let _ = writeln!(
            s,
            "\nBest score {}/{}. Chosen: ω = {:.2} at 1000 rpm (driver {:.4e}, driven {:.4e} kg·m²), the middle of the longest run of consecutive best-scoring candidates that match the same claims ({}), i.e. the choice least sensitive to the inertia.",
            b.score,
            b.total,
            b.omega_1000,
            b.driver_kg_m2,
            b.driven_kg_m2,
            b.matched.join(", ")
        );
    }
    s
}

// ---------------------------------------------------------------------------
// Report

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
    let mut s = String::new();
    let m = &r.model;
    let d = &m.derived;
    let p = &m.params;
    let matched = results.iter().filter(|c| c.matches).count();
    let _ = writeln!(s, "# Reproduction of the source's parameter studies\n");
    let _ = writeln!(
        s,
        "Generated by `{}` ({} resolution, {:.1} s). Do not edit by hand: rerun the command.\n",
        info.command, r.resolution.name, r.seconds
    );
    let _ = writeln!(
        s,
        "**{matched} of {} claims of MODEL.md §5 match.** The source's claims are not all mutually consistent (MODEL.md §5); below, each is checked by a stated predicate on the regime labels of `gearscope` and their evidence (period of the Poincaré points, largest Lyapunov exponent λ1 per unit τ, 0–1 test K, impact class).\n",
        results.len()
    );
    let _ = writeln!(s, "## Model and calibration\n");
    let _ = writeln!(
        s,
        "Base preset `{}` at the source's nominal values (b 0.5 mm, f_e 0.04, n 1000 rpm, ζ 0.1, T 0.059 N·m): k_m = {:.4e} N/m ({}), k1 = {:.4}, φ = {} rad, c = {:.4}, f_n = {:.4}, β_b = {}, attached inertia driver {:.4e} kg·m², driven {:.4e} kg·m² (with blanks: {:.4e}, {:.4e}), m_e = {:.4} kg, ω_n = {:.2} rad/s, **ω = {:.4} at 1000 rpm**.\n",
        r.base.name,
        d.km_n_per_m,
        d.stiffness_source,
        p.k1,
        num(p.phi),
        p.c,
        p.fn_,
        num(p.backlash),
        r.base.inertia.driver_kg_m2,
        r.base.inertia.driven_kg_m2,
        d.inertia_driver_kg_m2,
        d.inertia_driven_kg_m2,
        d.equivalent_mass_kg,
        d.natural_frequency_rad_s,
        p.omega
    );
    let _ = writeln!(
        s,
        "The source leaves the attached motor/load inertia open (MODEL.md §3). Only the equivalent mass m_e enters the equation, through ω = Ω_h/ω_n, so the calibration is one number: ω at 1000 rpm (speed n scales it linearly). `{}` scales both attached inertias of the base preset by one factor over ω(1000 rpm) = 0.30 … 2.00 in steps of 0.05, runs all four studies and named points at the reduced resolution for each candidate, and counts the claims below that hold. The default preset carries the chosen value: among the best-scoring candidates, the middle of the longest run of consecutive candidates that match the same claims (the value least sensitive to the inertia){}.\n",
        info.calibration_command,
        if info.calibration_file {
            " (scan: [CALIBRATION.md](CALIBRATION.md))"
        } else {
            ""
        }
    );
    let _ = writeln!(s, "## Claims\n");
    let _ = writeln!(
        s,
        "| # | claim (source) | checked as | our result (evidence) | match |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for c in results {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            c.id,
            md_cell(&c.claim),
            md_cell(&c.check),
            md_cell(&c.result),
            if c.matches { "**match**" } else { "no" }
        );
    }
    let _ = writeln!(s, "\n## Studies\n");
    for st in &r.studies {
        let sw = &st.sweep;
        let _ = writeln!(s, "### {}\n", st.study.title);
        let _ = writeln!(
            s,
            "Preset `{}`; key `{}`, {} values, up and down (each its own continuation); fixed: {}.\n",
            st.study.preset_name(),
            st.study.key,
            r.resolution.steps(st.study.id),
            st.study.fixed_text()
        );
        let _ = writeln!(s, "![{}]({})\n", st.study.title, st.study.figure_file());
        for dir in [Direction::Up, Direction::Down] {
            let pts: Vec<&SweepPoint> = sw.points.iter().filter(|p| p.direction == dir).collect();
            let _ = writeln!(s, "- {}: {}", dir.as_str(), census(&pts));
        }
        let _ = writeln!(
            s,
            "- regime intervals (up): {}",
            intervals(sw, Direction::Up)
        );
        let _ = writeln!(
            s,
            "- regime intervals (down): {}",
            intervals(sw, Direction::Down)
        );
        let co = coexisting(sw);
        if co.is_empty() {
            let _ = writeln!(
                s,
                "- up and down branches agree at every value: no coexisting attractors found."
            );
        } else {
            let list = co
                .iter()
                .take(16)
                .map(|(v, u, d)| format!("{} (up {u} / down {d})", num(*v)))
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(
                s,
                "- **coexisting attractors** (up and down branches differ) at {} values: {list}{}",
                co.len(),
                if co.len() > 16 { ", …" } else { "" }
            );
        }
        if !st.amplitude.is_empty() {
            let list = st
                .amplitude
                .iter()
                .map(|q| format!("{}: {:.4}", num(q.0), q.1))
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(s, "- half peak-to-peak amplitude of x by b (mm): {list}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Named points\n");
    let _ = writeln!(
        s,
        "Each is a built-in preset (load it in the explorer, or `gearscope simulate --preset NAME`), simulated from the static equilibrium.\n"
    );
    let _ = writeln!(
        s,
        "| preset | value | source says | ours | period | λ1 | λ1+λ2 (= −2ζc) | K | impact | figure |"
    );
    let _ = writeln!(s, "|---|---:|---|---|---:|---:|---:|---:|---|---|");
    for pr in &r.points {
        let g = &pr.simulation.regime;
        let _ = writeln!(
            s,
            "| `{}` | {} = {} | {} | {} | {} | {} | {} | {} | {} | [svg]({}) |",
            pr.point.preset,
            study(pr.point.study).symbol,
            num(pr.point.value),
            pr.point.source_says,
            g.label(),
            g.period.map_or("—".into(), |p| p.to_string()),
            opt(g.lyapunov),
            opt(g.lyapunov_sum),
            g.zero_one_k.map_or("—".into(), k_text),
            g.impact,
            pr.point.figure_file()
        );
    }
    let _ = writeln!(s, "\n## Discussion of the mismatches\n");
    let all = claims();
    let mut any = false;
    for c in results.iter().filter(|c| !c.matches) {
        any = true;
        let text = all
            .iter()
            .find(|k| k.id == c.id)
            .map_or("", |k| k.discussion);
        let _ = writeln!(
            s,
            "- **{} {}** — {}",
            c.id,
            c.claim,
            if text.is_empty() {
                "see the evidence in the table."
            } else {
                text
            }
        );
    }
    if !any {
        let _ = writeln!(s, "Every claim matches.");
    }
    let _ = writeln!(
        s,
        "\nOverall: the source's claims pull the one free number in opposite directions. Chaos just above f_e = 0.065 and irregular motion at low damping ask for the nominal point close to the primary resonance (ω near √c at 1000 rpm), while period-1 at f_e = 0.04 asks for it further away; the speed claims (chaos at most speeds, subharmonic windows at 3400–4400 rpm) cannot hold together with any claim at 1000 rpm, because the chaotic band of this one-degree-of-freedom equation is confined to the resonance region."
    );
    s
}

/// Regime intervals along one direction: "0–0.06 P1, 0.065–0.08 P2, …".
fn intervals(sw: &Sweep, dir: Direction) -> String {
    let mut pts: Vec<&SweepPoint> = sw.points.iter().filter(|p| p.direction == dir).collect();
    pts.sort_by(|a, b| a.value.total_cmp(&b.value));
    let mut out: Vec<(f64, f64, String)> = Vec::new();
    for p in pts {
        let l = short_label(&p.regime);
        match out.last_mut() {
            Some((_, hi, last)) if *last == l => *hi = p.value,
            _ => out.push((p.value, p.value, l)),
        }
    }
    let n = out.len();
    let text: Vec<String> = out
        .iter()
        .take(40)
        .map(|(a, b, l)| {
            if a == b {
                format!("{} {l}", num(*a))
            } else {
                format!("{}–{} {l}", num(*a), num(*b))
            }
        })
        .collect();
    format!("{}{}", text.join(", "), if n > 40 { ", …" } else { "" })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_basic() {
        assert!((spearman(&[1.0, 2.0, 3.0], &[2.0, 4.0, 9.0]) - 1.0).abs() < 1e-12);
        assert!((spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        assert_eq!(spearman(&[1.0, 2.0], &[1.0, 1.0]), 0.0);
    }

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
            assert_eq!(builtin, expected, "{}", pt.preset);
        }
        for st in STUDIES {
            let builtin = Preset::builtin(&st.preset_name()).unwrap();
            let mut expected = nominal(&base).unwrap();
            expected.name = builtin.name.clone();
            expected.description = builtin.description.clone();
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
