//! A preset against its own claims (`gearscope presets check`): simulate it,
//! and for `[expect] hysteresis` sweep its `[explore]` focus up and down over
//! the range, then compare each claim of `[expect]` with what was found
//! ([`check`], [`Claim`]).
//!
//! Conventions: λ1 per unit τ; two sweep points at one value "differ" when
//! their labels differ or their sorted Poincaré x differ by more than
//! [`BRANCH_TOLERANCE`] (in x = X/b_c).

use crate::analysis::RegimeKind;
use crate::bifurcation::{Direction, SweepError, SweepPoint, SweepSpec, sweep};
use crate::model::{Model, ModelError};
use crate::preset::Preset;
use crate::simulate::{Control, Simulation, SimulationError, SimulationSettings, simulate};

/// How far apart (in x) two branches' Poincaré points must be to count as
/// different branches.
pub const BRANCH_TOLERANCE: f64 = 1e-3;
/// Sweep values of a hysteresis check when `[explore] steps` is not set.
pub const DEFAULT_HYSTERESIS_STEPS: usize = 41;

/// One claim of `[expect]` and what the simulation found.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Which claim (`regime`, `period`, `impact`, `lambda1_min`, `k_min`, `hysteresis`).
    pub what: &'static str,
    /// What the preset says.
    pub expected: String,
    /// What was found.
    pub found: String,
    /// Whether it holds.
    pub holds: bool,
}

/// The claims of one preset, checked.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The simulation at the preset's own values.
    pub simulation: Simulation,
    /// Each claim, in `[expect]` order.
    pub claims: Vec<Claim>,
}

impl Checked {
    /// Whether every claim holds.
    pub fn holds(&self) -> bool {
        self.claims.iter().all(|c| c.holds)
    }
}

/// Why a check could not run.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// The model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The simulation failed.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// The hysteresis sweep failed.
    #[error("hysteresis sweep: {0}")]
    Sweep(#[from] SweepError),
}

/// Simulate `preset` (and sweep it for a hysteresis claim) and compare with
/// its `[expect]`. A preset without claims gives no claims.
pub fn check(preset: &Preset, control: &Control) -> Result<Checked, CheckError> {
    let model = Model::from_preset(preset)?;
    let settings = SimulationSettings::from_preset(preset);
    let sim = simulate(&model.params, &settings, control)?;
    let e = &preset.expect;
    let r = &sim.regime;
    let mut claims = Vec::new();
    let mut claim = |what, expected: String, found: String, holds| {
        claims.push(Claim {
            what,
            expected,
            found,
            holds,
        })
    };
    if let Some(kind) = e.regime {
        claim(
            "regime",
            kind.to_string(),
            r.kind.to_string(),
            r.kind == kind,
        );
    }
    if let Some(p) = e.period {
        let found = r.evidence.period.filter(|_| r.kind == RegimeKind::Periodic);
        let text = found.map_or("none".into(), |f| f.to_string());
        claim("period", p.to_string(), text, found == Some(p as usize));
    }
    if let Some(i) = e.impact {
        let found = r.evidence.impact;
        claim("impact", i.to_string(), found.to_string(), found == i);
    }
    let at_least = |v: Option<f64>, min: f64| (fmt(v), v.is_some_and(|v| v >= min));
    if let Some(min) = e.lambda1_min {
        let (found, holds) = at_least(r.evidence.lyapunov, min);
        claim(
            "lambda1_min",
            format!("λ1 ≥ {}", crate::numfmt::msg_num(min)),
            found,
            holds,
        );
    }
    if let Some(min) = e.k_min {
        let (found, holds) = at_least(r.evidence.zero_one_k, min);
        claim(
            "k_min",
            format!("K ≥ {}", crate::numfmt::msg_num(min)),
            found,
            holds,
        );
    }
    if e.hysteresis == Some(true) {
        let (found, holds) = hysteresis(preset, control)?;
        claim(
            "hysteresis",
            "up and down sweeps differ".into(),
            found,
            holds,
        );
    }
    Ok(Checked {
        simulation: sim,
        claims,
    })
}

fn fmt(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| crate::numfmt::sig(v, 4))
}

/// Sweep the `[explore]` focus up and down over its range: at how many
/// values the branches differ, and the first and last such value.
fn hysteresis(preset: &Preset, control: &Control) -> Result<(String, bool), CheckError> {
    let x = &preset.explore;
    let (Some(key), Some([from, to])) = (x.focus.clone(), x.range) else {
        // Refused by validation; a preset built in memory may still lack them.
        return Ok(("no [explore] focus and range to sweep".into(), false));
    };
    let steps = x.steps.map_or(DEFAULT_HYSTERESIS_STEPS, |s| s as usize);
    let spec = SweepSpec {
        key,
        from,
        to,
        steps,
        direction: Direction::Both,
        parallel: true,
    };
    let s = sweep(preset, &spec, &control.into())?;
    let (up, down): (Vec<&SweepPoint>, Vec<&SweepPoint>) =
        s.points.iter().partition(|p| p.direction == Direction::Up);
    let differ: Vec<f64> = up
        .iter()
        .filter_map(|u| {
            let d = down.iter().find(|d| d.value == u.value)?;
            branches_differ(u, d).then_some(u.value)
        })
        .collect();
    let found = match (differ.first(), differ.last()) {
        (Some(a), Some(b)) => format!(
            "differ at {} of {steps} values ({}–{})",
            differ.len(),
            crate::numfmt::sig(*a, 4),
            crate::numfmt::sig(*b, 4)
        ),
        _ => format!("the same at all {steps} values"),
    };
    Ok((found, !differ.is_empty()))
}

/// Different labels, or Poincaré x sets further apart than [`BRANCH_TOLERANCE`].
fn branches_differ(a: &SweepPoint, b: &SweepPoint) -> bool {
    if a.regime.label() != b.regime.label() {
        return true;
    }
    let sorted = |p: &SweepPoint| {
        let mut v = p.poincare_x.clone();
        v.sort_by(f64::total_cmp);
        v
    };
    let (x, y) = (sorted(a), sorted(b));
    let span = |v: &[f64]| v.last().zip(v.first()).map_or(0.0, |(h, l)| h - l);
    // Compare the ranges of the sets (their point counts may differ).
    let lo = (x.first(), y.first());
    let far = |p: Option<&f64>, q: Option<&f64>| match (p, q) {
        (Some(p), Some(q)) => (p - q).abs() > BRANCH_TOLERANCE,
        _ => true,
    };
    far(lo.0, lo.1) || far(x.last(), y.last()) || (span(&x) - span(&y)).abs() > BRANCH_TOLERANCE
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The claims of the built-in presets hold: the teaching set covers a
    /// chaotic state, period-2 and period-4 orbits, double-sided impacts and
    /// the jump (these are the acceptance points, found by the
    /// program's own simulation).
    #[test]
    fn every_builtin_preset_keeps_its_word() {
        let mut seen = std::collections::BTreeSet::new();
        for name in crate::preset::builtin_names() {
            let p = Preset::builtin(name).unwrap();
            let c = check(&p, &Control::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
            for cl in &c.claims {
                assert!(
                    cl.holds,
                    "{name}: {} expected {} found {}",
                    cl.what, cl.expected, cl.found
                );
                seen.insert(match cl.what {
                    "period" => format!("period-{}", cl.expected),
                    "impact" => cl.expected.clone(),
                    "regime" => cl.expected.clone(),
                    other => other.to_string(),
                });
            }
        }
        for needed in [
            "chaotic",
            "period-2",
            "period-4",
            "double-sided",
            "hysteresis",
            "lambda1_min",
            "k_min",
        ] {
            assert!(
                seen.contains(needed),
                "no built-in preset claims {needed}: {seen:?}"
            );
        }
    }

    #[test]
    fn a_false_claim_fails() {
        let mut p = Preset::builtin("period-2").unwrap();
        p.expect.period = Some(4);
        let c = check(&p, &Control::default()).unwrap();
        let period = c.claims.iter().find(|c| c.what == "period").unwrap();
        assert!(!period.holds && period.found == "2", "{period:?}");
        assert!(!c.holds());
    }
}
