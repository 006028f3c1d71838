//! Least-squares fit of the effective loaded width
//! ([`gearscope_core::stiffness::load_width::WidthLaw`]) to cached 3-D FE compliances
//! of crossed-pair gears ([`crate::solid_gear`], `tests/data/fe3d/`).
//!
//! Residuals: under [`BodyModel::Fitted`], PEM / FE − 1 of the gear's
//! compliance at each point (the relative error the PEM is judged by); under
//! [`BodyModel::Torsion`], two per point, PEM / FE − 1 of the tooth (the FE
//! clamped at the root circle) and of the body (bore-clamped minus
//! root-clamped), so that neither part's width can make up for the other's. Solver: Levenberg–Marquardt
//! (`levenberg-marquardt`, nalgebra) on the seven coefficients, with a
//! central-difference Jacobian (step 1e-6 relative). Inputs in mm and µm/N.
//!
//! The solver ([`fit`]) is behind the cargo feature `fit` (it alone needs
//! nalgebra and `levenberg-marquardt`): refitting the table is a maintainer's
//! step, so the default build leaves those crates out; [`WidthPoint`] is
//! always there (the CLI reads and checks the tables with it).

use gearscope_core::stiffness::BodyModel;
use gearscope_core::stiffness::load_width::{WidthLaw, WidthSample};
#[cfg(feature = "fit")]
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
#[cfg(feature = "fit")]
use nalgebra::{DMatrix, DVector, Dyn, Owned};

/// One fitted point: the gear contact and its FE compliances, µm/N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WidthPoint {
    /// The PEM side.
    pub sample: WidthSample,
    /// The FE compliance, µm/N.
    pub fe_um_per_n: f64,
    /// The FE's (tooth, body) parts, µm/N: clamped at the root circle, and
    /// bore-clamped minus that.
    pub fe_parts_um_per_n: (f64, f64),
}

impl WidthPoint {
    /// PEM / FE − 1 under `law` and the body model `body`.
    pub fn error(&self, law: &WidthLaw, body: BodyModel) -> f64 {
        self.sample.compliance_under(law, body) / self.fe_um_per_n - 1.0
    }

    /// PEM / FE − 1 of the (tooth, body) parts under `law` and `body`.
    pub fn part_errors(&self, law: &WidthLaw, body: BodyModel) -> (f64, f64) {
        let (t, b) = self.sample.parts_under(law, body);
        let (ft, fb) = self.fe_parts_um_per_n;
        (t / ft - 1.0, b / fb - 1.0)
    }
}

/// The result of [`fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct WidthFit {
    /// The fitted law.
    pub law: WidthLaw,
    /// Root-mean-square relative error over the points.
    pub rms: f64,
    /// Largest |relative error|.
    pub max_abs: f64,
    /// Residual evaluations the solver used.
    pub evaluations: usize,
}

#[cfg(feature = "fit")]
struct Problem<'a> {
    points: &'a [WidthPoint],
    body: BodyModel,
    x: DVector<f64>,
}

#[cfg(feature = "fit")]
impl Problem<'_> {
    fn residuals_at(&self, x: &DVector<f64>) -> DVector<f64> {
        let law = law_of(x);
        match self.body {
            BodyModel::Fitted => DVector::from_iterator(
                self.points.len(),
                self.points.iter().map(|p| p.error(&law, self.body)),
            ),
            BodyModel::Torsion => DVector::from_iterator(
                2 * self.points.len(),
                self.points.iter().flat_map(|p| {
                    let (t, b) = p.part_errors(&law, self.body);
                    [t, b]
                }),
            ),
        }
    }
}

#[cfg(feature = "fit")]
fn law_of(x: &DVector<f64>) -> WidthLaw {
    WidthLaw::from_array(std::array::from_fn(|i| x[i]))
}

#[cfg(feature = "fit")]
impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.x.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let r = self.residuals_at(&self.x);
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let n = self.x.len();
        let rows = match self.body {
            BodyModel::Fitted => self.points.len(),
            BodyModel::Torsion => 2 * self.points.len(),
        };
        let mut j = DMatrix::zeros(rows, n);
        for k in 0..n {
            let h = 1e-6 * self.x[k].abs().max(1e-3);
            let (mut up, mut dn) = (self.x.clone(), self.x.clone());
            up[k] += h;
            dn[k] -= h;
            let d = (self.residuals_at(&up) - self.residuals_at(&dn)) / (2.0 * h);
            j.set_column(k, &d);
        }
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

#[cfg(feature = "fit")]
/// Fit the seven coefficients to `points` under the body model `body`,
/// starting from `start`. None when the solver fails (a non-finite residual
/// or no convergence).
pub fn fit(points: &[WidthPoint], start: &WidthLaw, body: BodyModel) -> Option<WidthFit> {
    let problem = Problem {
        points,
        body,
        x: DVector::from_row_slice(&start.to_array()),
    };
    let (done, report) = LevenbergMarquardt::new().minimize(problem);
    if !report.termination.was_successful() {
        return None;
    }
    let law = law_of(&done.x);
    let errors: Vec<f64> = points.iter().map(|p| p.error(&law, body)).collect();
    let n = errors.len().max(1) as f64;
    Some(WidthFit {
        law,
        rms: (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
        max_abs: errors.iter().fold(0.0f64, |m, e| m.max(e.abs())),
        evaluations: report.number_of_evaluations,
    })
}

#[cfg(all(test, feature = "fit"))]
mod tests {
    use super::*;
    use gearscope_core::stiffness::load_width::{FITTED, WidthInputs};

    /// Synthetic points made by a known law are fitted back to it from a
    /// start 20 % off, under either body model.
    #[test]
    fn recovers_a_known_law() {
        for body in [BodyModel::Fitted, BodyModel::Torsion] {
            recovers_under(body);
        }
    }

    fn recovers_under(body: BodyModel) {
        let truth = FITTED;
        let mut points = Vec::new();
        for (i, b) in [1.5, 2.5, 4.0, 6.0].into_iter().enumerate() {
            for j in 0..6 {
                let h = 0.1 + 0.1 * j as f64;
                let inputs = WidthInputs {
                    whole_depth: 0.675,
                    height_above_root: h,
                    ellipse_width: 0.3 + 0.1 * i as f64 + 0.02 * j as f64,
                    normal_module: 0.3,
                    face_width: b,
                    axial_position: 0.5 * b + 0.15 - 0.06 * j as f64,
                    tan_base_helix: 0.25,
                    tooth_length: b / 0.966,
                    bore_radius: 1.5 + 0.5 * j as f64,
                    root_radius: 4.3,
                };
                let sample = WidthSample {
                    inputs,
                    tooth_um_mm: 0.5 + h,
                    foundation_um_mm: 1.8,
                    torsion_share: 0.2 + 0.05 * j as f64,
                    web_per_foundation: 0.01 * i as f64,
                };
                let fe_parts_um_per_n = sample.parts_under(&truth, body);
                points.push(WidthPoint {
                    sample,
                    fe_um_per_n: fe_parts_um_per_n.0 + fe_parts_um_per_n.1,
                    fe_parts_um_per_n,
                });
            }
        }
        let start = WidthLaw::from_array(truth.to_array().map(|c| 1.2 * c));
        let got = fit(&points, &start, body).expect("converges");
        assert!(got.max_abs < 1e-8, "{got:?}");
        for (a, b) in got.law.to_array().iter().zip(truth.to_array()) {
            assert!((a / b - 1.0).abs() < 1e-5, "{body:?}: {:?}", got.law);
        }
    }
}
