//! Dense output: Shampine's continuous extension of the pair (Shampine
//! 1986; Hairer's `CONTD5`), 4th order inside a step, and the samples and
//! step ends served from it.

// Stage loops index several arrays by component: ranges are the clear form.
#![allow(clippy::needless_range_loop)]

use super::Dopri5;
use super::options::{SampleGrid, SolverError};
use super::system::OdeSystem;
use super::tableau::Trial;

// Shampine's continuous extension (Hairer's CONTD5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

impl<const N: usize> Trial<N> {
    /// Dense output coefficients (Hairer's `rcont2..5`; `rcont1` is `y0`).
    #[inline]
    pub(super) fn dense(&self, y0: &[f64; N]) -> [[f64; N]; 4] {
        let h = self.h;
        let k = &self.k;
        let mut r = [[0.0; N]; 4];
        for i in 0..N {
            let ydiff = self.y1[i] - y0[i];
            let bspl = h * k[0][i] - ydiff;
            r[0][i] = ydiff;
            r[1][i] = bspl;
            r[2][i] = ydiff - h * k[6][i] - bspl;
            r[3][i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
        r
    }
}

/// `a` and `b` agree to rounding (a sample time this close to a stop time is that stop time).
#[inline]
pub(super) fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= 8.0 * f64::EPSILON * a.abs().max(b.abs())
}

#[inline]
pub(super) fn dense_eval<const N: usize>(y0: &[f64; N], r: &[[f64; N]; 4], theta: f64) -> [f64; N] {
    let th1 = 1.0 - theta;
    let mut y = [0.0; N];
    for i in 0..N {
        y[i] = y0[i] + theta * (r[0][i] + th1 * (r[1][i] + theta * (r[2][i] + th1 * r[3][i])));
    }
    y
}

impl<S: OdeSystem<N>, const N: usize> Dopri5<S, N> {
    /// Index `j` of the first sample time `first + j·step` after the current `t`.
    pub(super) fn first_sample_index(
        &self,
        samples: Option<SampleGrid>,
    ) -> Result<f64, SolverError> {
        let Some(sg) = samples else { return Ok(0.0) };
        if !(sg.step > 0.0 && sg.step.is_finite() && sg.first.is_finite()) {
            return Err(SolverError::InvalidOption {
                field: "samples.step",
                value: sg.step,
                range: "(0, inf), finite first",
            });
        }
        let mut next_j = ((self.t - sg.first) / sg.step).floor().max(-1.0) + 1.0;
        while next_j > 0.0 && sg.first + (next_j - 1.0) * sg.step > self.t {
            next_j -= 1.0;
        }
        while {
            let ts = sg.first + next_j * sg.step;
            ts <= self.t || near(ts, self.t)
        } {
            next_j += 1.0;
        }
        Ok(next_j)
    }

    /// Time and state where the accepted trial ends: its end, or the dense
    /// value at `end_theta < 1`.
    pub(super) fn step_end_state(
        &self,
        tr: &Trial<N>,
        end_theta: f64,
        rcoef: &mut Option<[[f64; N]; 4]>,
    ) -> (f64, [f64; N]) {
        if end_theta < 1.0 {
            let rr = *rcoef.get_or_insert_with(|| tr.dense(&self.y));
            (
                self.t + end_theta * tr.h,
                dense_eval(&self.y, &rr, end_theta),
            )
        } else {
            (tr.t1, tr.y1)
        }
    }

    /// Report the samples in `(t, t_new]` of the accepted trial (before the
    /// solver moves): `end = (t_new, y_new, t_end)`.
    pub(super) fn emit_samples(
        &self,
        sg: SampleGrid,
        next_j: &mut f64,
        tr: &Trial<N>,
        rcoef: &mut Option<[[f64; N]; 4]>,
        end: (f64, &[f64; N], f64),
        on_sample: &mut impl FnMut(f64, &[f64; N]),
    ) {
        let (t_new, y_new, t_end) = end;
        let (t0, y0) = (self.t, &self.y);
        loop {
            let ts = sg.first + *next_j * sg.step;
            let at_end = ts == t_new || (t_new == t_end && near(ts, t_end));
            if ts > t_new && !at_end {
                break;
            }
            if at_end {
                on_sample(t_new, y_new);
            } else {
                let rr = *rcoef.get_or_insert_with(|| tr.dense(y0));
                on_sample(ts, &dense_eval(y0, &rr, (ts - t0) / tr.h));
            }
            *next_j += 1.0;
        }
    }
}
