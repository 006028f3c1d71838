//! Codimension-two points along a curve: the test functions monitored
//! between consecutive points, and their location on the curve.
//!
//! | curve | point | test function |
//! |---|---|---|
//! | LP | cusp (CP) | the fold's normal-form coefficient `a = wᵀ F_YY(v, v)` |
//! | LP | fold–flip | `1 + μ₁` (the other multiplier reaches −1) |
//! | PD | 1:2 resonance | `det M − 1` (the other multiplier `−det M` reaches −1) |
//! | PD | fold–flip | `1 − μ₁` (the other multiplier reaches +1) |
//! | LP, PD | fold– / flip–grazing | the extremum that moves across `±β_b` |
//! | GR | fold– / flip–grazing | `det(M − I)`, `det(M + I)` |
//!
//! (Kuznetsov 2004, §8–9 and §10.3 for the smooth points; di Bernardo et
//! al. 2008 for the grazing ones.) With damping `det M = e^{−2ζc·pT} ∈ (0, 1)`
//! (Liouville), so the other multiplier of a fold is `det M > 0` and of a
//! flip `−det M > −1`: fold–flip and 1:2 resonance cannot occur for
//! `ζc > 0`. Their test functions are still evaluated, so the output says
//! so from the computation, not by assumption. A sign change between two
//! points is located by Illinois on the step length, every trial a
//! converged point of the curve.

use serde::Serialize;

use crate::orbit::continuation::SpecialKind;
use crate::orbit::floquet::{flip_test, fold_test};
use crate::orbit::linalg::axpy;
use crate::orbit::locate::{Bracket, illinois};
use crate::orbit::multishoot::shoot;

use super::extended::{Extended, nodes_of, params_of};
use super::trace::State;
use crate::orbit::step_failure::StepFailure;

/// Kind of a codimension-two point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Codim2Kind {
    /// Cusp: two folds meet.
    Cusp,
    /// Fold–flip: multipliers +1 and −1.
    FoldFlip,
    /// 1:2 resonance: a double multiplier −1.
    #[serde(rename = "1:2-resonance")]
    Resonance12,
    /// A fold curve meets a grazing curve.
    FoldGrazing,
    /// A flip curve meets a grazing curve.
    FlipGrazing,
}

impl Codim2Kind {
    /// Short label.
    pub fn label(self) -> &'static str {
        match self {
            Codim2Kind::Cusp => "CP",
            Codim2Kind::FoldFlip => "LPPD",
            Codim2Kind::Resonance12 => "R2",
            Codim2Kind::FoldGrazing => "LPGR",
            Codim2Kind::FlipGrazing => "PDGR",
        }
    }
}

/// The multiplier of a fold or flip point other than the critical one.
fn other(st: &State, critical: f64) -> f64 {
    let mu = st.multipliers();
    if (mu[0][0] - critical).abs() <= (mu[1][0] - critical).abs() {
        mu[1][0]
    } else {
        mu[0][0]
    }
}

impl Extended<'_> {
    /// The smooth test functions of this curve's kind at `st`.
    pub(super) fn tests(&self, st: &State) -> Result<Vec<(Codim2Kind, f64)>, StepFailure> {
        Ok(match self.kind {
            SpecialKind::Fold => vec![
                (Codim2Kind::Cusp, self.cusp_coefficient(st)?),
                (Codim2Kind::FoldFlip, 1.0 + other(st, 1.0)),
            ],
            SpecialKind::PeriodDoubling => {
                let mu = st.multipliers();
                let det = mu[0][0] * mu[1][0] - mu[0][1] * mu[1][1];
                vec![
                    (Codim2Kind::Resonance12, det - 1.0),
                    (Codim2Kind::FoldFlip, 1.0 - other(st, -1.0)),
                ]
            }
            SpecialKind::Grazing => vec![
                (Codim2Kind::FoldGrazing, fold_test(st.orbit.monodromy)),
                (Codim2Kind::FlipGrazing, flip_test(st.orbit.monodromy)),
            ],
            SpecialKind::NeimarkSacker => Vec::new(),
        })
    }

    /// `wᵀ F_YY(v, v)`: central differences of the blocks along `v`.
    fn cusp_coefficient(&self, st: &State) -> Result<f64, StepFailure> {
        let h = 1e-5;
        let p = self.plane.params(st.s()).map_err(StepFailure::Family)?;
        let nodes = nodes_of(&st.z);
        let moved = |sign: f64| -> Vec<[f64; 2]> {
            nodes
                .iter()
                .enumerate()
                .map(|(j, y)| {
                    [
                        y[0] + sign * h * st.v[2 * j],
                        y[1] + sign * h * st.v[2 * j + 1],
                    ]
                })
                .collect()
        };
        let plus = shoot(&p, &st.seg, &moved(1.0), &self.opts, self.cancel)?;
        let minus = shoot(&p, &st.seg, &moved(-1.0), &self.opts, self.cancel)?;
        let mut a = 0.0;
        for (j, (mp, mm)) in plus.maps.iter().zip(&minus.maps).enumerate() {
            for r in 0..2 {
                for c in 0..2 {
                    let d = (mp.monodromy[r][c] - mm.monodromy[r][c]) / (2.0 * h);
                    a += st.w[2 * j + r] * d * st.v[2 * j + c];
                }
            }
        }
        Ok(a)
    }

    /// The converged point at step `sigma` from `cur` along its tangent.
    pub(super) fn at_step(&self, cur: &State, sigma: f64) -> Result<State, StepFailure> {
        self.correct(
            axpy(&cur.z, sigma, &cur.tz),
            &cur.seg,
            &cur.def,
            cur.t,
            cur.t,
        )
    }

    /// Locate a zero of `test` between `cur` (value `t0`) and the point at
    /// step `sigma` (value `t1`, opposite sign).
    pub(super) fn locate(
        &self,
        cur: &State,
        next: &State,
        sigma: f64,
        (t0, t1): (f64, f64),
        test: impl Fn(&Extended, &State) -> Result<f64, StepFailure>,
    ) -> Result<State, StepFailure> {
        let br = Bracket {
            a: 0.0,
            fa: t0,
            sa: cur.clone(),
            b: sigma,
            fb: t1,
            sb: next.clone(),
        };
        let gap = |br: &Bracket<State>| {
            let (a, b) = (params_of(&br.sa.z), params_of(&br.sb.z));
            (a[0] - b[0]).abs().max((a[1] - b[1]).abs())
        };
        let br = illinois(
            br,
            |c| {
                let st = self.at_step(cur, c)?;
                let f = test(self, &st)?;
                Ok::<_, StepFailure>((st, f))
            },
            |br| gap(br) <= 1e-9 || br.b - br.a <= 1e-10,
        )?;
        Ok(br.best())
    }

    /// The extremum of `cur` (phase, kind, level) whose match in `next` lies
    /// on the other side of `+β_b` or `−β_b`, when exactly one does.
    pub(super) fn moved_extremum(
        &self,
        cur: &State,
        next: &State,
    ) -> Result<Option<(f64, f64, f64)>, StepFailure> {
        let beta = self
            .plane
            .params(cur.s())
            .map_err(StepFailure::Family)?
            .backlash;
        let mut found = Vec::new();
        for q in &cur.turning {
            let Some(xb) = nearest3(&next.turning, q[0], q[2]) else {
                continue;
            };
            for level in [beta, -beta] {
                if (q[1] - level) * (xb - level) < 0.0 {
                    found.push((q[0], q[2], level));
                }
            }
        }
        Ok((found.len() == 1).then(|| found[0]))
    }
}

/// The x of the turning point of `kind` nearest (cyclically) to `phase`.
pub(super) fn nearest3(turning: &[[f64; 3]], phase: f64, kind: f64) -> Option<f64> {
    let gap = |t: f64| {
        let d = (t - phase).rem_euclid(1.0);
        d.min(1.0 - d)
    };
    turning
        .iter()
        .filter(|q| q[2] == kind)
        .min_by(|a, b| gap(a[0]).total_cmp(&gap(b[0])))
        .map(|q| q[1])
}
