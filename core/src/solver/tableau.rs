//! The Dormand–Prince 5(4) tableau (Dormand & Prince 1980, as Hairer's
//! `DOPRI5`) and one trial step: the seven stages, the 5th-order end state
//! and the embedded error estimate in the norm of the parent module.

// Stage loops index several arrays by component: ranges are the clear form.
#![allow(clippy::needless_range_loop)]

use super::Dopri5;
use super::system::{OdeSystem, Stage};

// Dormand–Prince 5(4) tableau.
const C2: f64 = 0.2;
const C3: f64 = 0.3;
const C4: f64 = 0.8;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 0.2;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// One trial step: stages, end state, error estimate.
pub(super) struct Trial<const N: usize> {
    pub(super) h: f64,
    pub(super) t1: f64,
    pub(super) y1: [f64; N],
    pub(super) k: [[f64; N]; 7],
    pub(super) err: f64,
}

impl<S: OdeSystem<N>, const N: usize> Dopri5<S, N> {
    /// Stages of one step of size `h` ending at `t1`.
    #[inline]
    pub(super) fn trial(&self, h: f64, t1: f64) -> Trial<N> {
        let (t, y, sys) = (self.t, &self.y, &self.system);
        let mode = self.mode();
        let mode = &mode;
        let an = sys.step_anchor(t);
        macro_rules! st {
            ($y:expr, $k:expr) => {
                Stage {
                    y: &$y,
                    mode,
                    dydt: &mut $k,
                }
            };
        }
        let mut k = [[0.0; N]; 7];
        k[0] = self.f;
        let mut ys = [0.0; N];
        for i in 0..N {
            ys[i] = y[i] + h * A21 * k[0][i];
        }
        sys.rhs_stage(&an, C2 * h, t + C2 * h, st!(ys, k[1]));
        for i in 0..N {
            ys[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
        }
        sys.rhs_stage(&an, C3 * h, t + C3 * h, st!(ys, k[2]));
        for i in 0..N {
            ys[i] = y[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
        }
        sys.rhs_stage(&an, C4 * h, t + C4 * h, st!(ys, k[3]));
        for i in 0..N {
            ys[i] = y[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
        }
        sys.rhs_stage(&an, C5 * h, t + C5 * h, st!(ys, k[4]));
        for i in 0..N {
            ys[i] = y[i]
                + h * (A61 * k[0][i]
                    + A62 * k[1][i]
                    + A63 * k[2][i]
                    + A64 * k[3][i]
                    + A65 * k[4][i]);
        }
        sys.rhs_stage(&an, t1 - t, t1, st!(ys, k[5]));
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = y[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        sys.rhs_stage(&an, t1 - t, t1, st!(y1, k[6]));
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let mut err = 0.0;
        for i in 0..N {
            let e = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
            let sk = atol + rtol * y[i].abs().max(y1[i].abs());
            err += (e / sk) * (e / sk);
        }
        let mut err = (err / N as f64).sqrt();
        if y1.iter().chain(k[6].iter()).any(|v| !v.is_finite()) {
            err = f64::NAN;
        }
        Trial { h, t1, y1, k, err }
    }
}
