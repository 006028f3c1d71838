//! Least-squares fit of the effective loaded width
//! ([`gearscope_core::stiffness::load_width::WidthLaw`]) to cached 3-D FE compliances
//! of crossed-pair gears ([`crate::solid_gear`], `tests/data/fe3d/`).
//!
//! Residuals: PEM / FE − 1 of the gear's compliance at each point (the
//! relative error the PEM is judged by). Solver: Levenberg–Marquardt
//! (`levenberg-marquardt`, nalgebra) on the seven coefficients, with a
//! central-difference Jacobian (step 1e-6 relative). Inputs in mm and µm/N.

use gearscope_core::stiffness::load_width::{WidthLaw, WidthSample};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};

/// One fitted point: the gear contact and its FE compliance, µm/N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WidthPoint {
    /// The PEM side.
    pub sample: WidthSample,
    /// The FE compliance, µm/N.
    pub fe_um_per_n: f64,
}

impl WidthPoint {
    /// PEM / FE − 1 under `law`.
    pub fn error(&self, law: &WidthLaw) -> f64 {
        self.sample.compliance(law) / self.fe_um_per_n - 1.0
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

struct Problem<'a> {
    points: &'a [WidthPoint],
    x: DVector<f64>,
}

impl Problem<'_> {
    fn residuals_at(&self, x: &DVector<f64>) -> DVector<f64> {
        let law = law_of(x);
        DVector::from_iterator(self.points.len(), self.points.iter().map(|p| p.error(&law)))
    }
}

fn law_of(x: &DVector<f64>) -> WidthLaw {
    WidthLaw::from_array(std::array::from_fn(|i| x[i]))
}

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
        let mut j = DMatrix::zeros(self.points.len(), n);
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

/// Fit the seven coefficients to `points` starting from `start`. None when
/// the solver fails (a non-finite residual or no convergence).
pub fn fit(points: &[WidthPoint], start: &WidthLaw) -> Option<WidthFit> {
    let problem = Problem {
        points,
        x: DVector::from_row_slice(&start.to_array()),
    };
    let (done, report) = LevenbergMarquardt::new().minimize(problem);
    if !report.termination.was_successful() {
        return None;
    }
    let law = law_of(&done.x);
    let errors: Vec<f64> = points.iter().map(|p| p.error(&law)).collect();
    let n = errors.len().max(1) as f64;
    Some(WidthFit {
        law,
        rms: (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
        max_abs: errors.iter().fold(0.0f64, |m, e| m.max(e.abs())),
        evaluations: report.number_of_evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearscope_core::stiffness::load_width::{FITTED, WidthInputs};

    /// Synthetic points made by a known law are fitted back to it from a
    /// start 20 % off.
    #[test]
    fn recovers_a_known_law() {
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
                };
                let sample = WidthSample {
                    inputs,
                    tooth_um_mm: 0.5 + h,
                    foundation_um_mm: 1.8,
                };
                let fe_um_per_n = sample.compliance(&truth);
                points.push(WidthPoint {
                    sample,
                    fe_um_per_n,
                });
            }
        }
        let start = WidthLaw::from_array(truth.to_array().map(|c| 1.2 * c));
        let got = fit(&points, &start).expect("converges");
        assert!(got.max_abs < 1e-8, "{got:?}");
        for (a, b) in got.law.to_array().iter().zip(truth.to_array()) {
            assert!((a / b - 1.0).abs() < 1e-5, "{:?}", got.law);
        }
    }
}
