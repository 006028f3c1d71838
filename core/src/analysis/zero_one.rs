//! Gottwald–Melbourne 0–1 test for chaos (correlation method) on a scalar
//! series, typically the stroboscopic (Poincaré) displacement `x_k`.
//!
//! Reference: G. A. Gottwald & I. Melbourne, "On the implementation of the
//! 0–1 test for chaos", SIAM J. Appl. Dyn. Syst. 8 (2009) 129–145.
//!
//! # Algorithm and conventions
//!
//! For the series `φ(j)`, `j = 1..N`, and a frequency `c`:
//!
//! * translation variables `p_c(n) = Σ_{j≤n} φ(j) cos(jc)`,
//!   `q_c(n) = Σ_{j≤n} φ(j) sin(jc)`;
//! * mean-square displacement, averaged over all available pairs,
//!   `M_c(n) = 1/(N−n) Σ_{j=1}^{N−n} [(p_c(j+n)−p_c(j))² + (q_c(j+n)−q_c(j))²]`
//!   for `n = 1..=n_cut`, `n_cut = N/10` (computed for all `n` at once from
//!   the FFT autocorrelation of `p_c + i q_c`, so the cost is `O(N log N)`
//!   per `c`);
//! * modified MSD `D_c(n) = M_c(n) − (Eφ)² (1 − cos nc)/(1 − cos c)`, with
//!   `Eφ` the sample mean (the paper's eq. 3.4: removes the bounded
//!   oscillatory term that the mean of φ contributes). It is computed as the
//!   MSD of the mean-free series `φ − Eφ`, where that term is zero: this is
//!   the same quantity up to end effects, without the cancellation of large
//!   prefix sums that the raw series (mean ≫ spread, e.g. Poincaré x ≈ 0.9
//!   with a spread of 1e-8) would suffer;
//! * `K_c = corr(n, D_c(n))` (Pearson, over `n = 1..=n_cut`);
//! * `K = median of K_c` over [`N_FREQUENCIES`] values of `c` drawn uniformly
//!   from `(π/5, 4π/5)` by a SplitMix64 generator with the fixed seed
//!   [`SEED`]. The result is therefore deterministic: the same series always
//!   gives bit-identical `K`.
//!
//! `K ≈ 1` indicates chaos, `K ≈ 0` regular (periodic or quasi-periodic)
//! dynamics. `K` is clamped to `[−1, 1]` by construction (a correlation).
//!
//! # Regular series and resonances
//!
//! * **Constant series** (a period-1 Poincaré sequence): `φ − Eφ ≡ 0`, so
//!   `D_c ≡ 0` up to round-off and the correlation is undefined. We return
//!   `Some(0.0)`: `K → 0` is the correct limit for regular dynamics, and a
//!   period-1 orbit is the most regular case. "Constant" means
//!   `max φ − min φ ≤ CONSTANT_REL_SPREAD · max(|φ|_max, 1e-300)`.
//!   Note the test is scale-invariant: a series that is constant up to
//!   solver noise larger than this is analysed as is, and noise reads as
//!   chaos (`K ≈ 1`). Decide periodicity with
//!   [`detect_period`](super::detect_period) first.
//! * **Period-p series:** for `c` near a resonance `2πj/p` the translation
//!   variables grow linearly and `K_c ≈ 1`; these are a minority of the `c`
//!   values in `(π/5, 4π/5)` and the median rejects them (no exclusion
//!   window and no noise regularisation `σ η_n` are used, so the test needs
//!   no tuning parameter). The same holds for quasi-periodic series.
//! * Individual `c` values whose `D_c` has zero variance are skipped; if all
//!   are skipped the series is treated as constant (`Some(0.0)`).
//!
//! `None` is returned for series shorter than [`MIN_LEN`] or containing a
//! non-finite value.

use rustfft::{FftPlanner, num_complex::Complex};
use std::f64::consts::PI;

/// Minimum series length accepted by [`zero_one_k`].
pub const MIN_LEN: usize = 100;
/// Number of frequencies `c` whose `K_c` enter the median.
pub const N_FREQUENCIES: usize = 100;
/// Fixed seed of the SplitMix64 generator that draws the `c` values.
pub const SEED: u64 = 0x0123_4567_89AB_CDEF;
/// Relative peak-to-peak spread below which a series counts as constant.
pub const CONSTANT_REL_SPREAD: f64 = 1e-12;

/// SplitMix64 (Steele, Lea & Flood 2014): tiny, fast, good enough for
/// drawing test frequencies reproducibly.
#[derive(Debug, Clone)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in the open interval (0, 1).
    fn next_open01(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
}

/// The `c` values used by [`zero_one_k`], in draw order.
pub fn test_frequencies() -> Vec<f64> {
    let mut rng = SplitMix64(SEED);
    (0..N_FREQUENCIES)
        .map(|_| PI / 5.0 + 0.6 * PI * rng.next_open01())
        .collect()
}

/// Gottwald–Melbourne `K` (median of the correlation-method `K_c`); see the
/// [module docs](self). `None` if `series.len() < MIN_LEN` or any value is
/// non-finite; `Some(0.0)` for a constant series.
pub fn zero_one_k(series: &[f64]) -> Option<f64> {
    zero_one_k_tol(series, CONSTANT_REL_SPREAD)
}

/// [`zero_one_k`] for a series known only to relative accuracy `rel_tol` (e.g.
/// stroboscopic points of an ODE solved at some tolerance): a series whose
/// spread is within `rel_tol · max|φ|` is constant to that accuracy, a
/// period-1 orbit, and gets `Some(0.0)` instead of a K of round-off noise.
pub fn zero_one_k_tol(series: &[f64], rel_tol: f64) -> Option<f64> {
    let n = series.len();
    if n < MIN_LEN || series.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (lo, hi) = series
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let mag = lo.abs().max(hi.abs()).max(1e-300);
    if hi - lo <= rel_tol.max(CONSTANT_REL_SPREAD) * mag {
        return Some(0.0);
    }

    let mut ws = Workspace::new(n);
    let mut ks: Vec<f64> = test_frequencies()
        .into_iter()
        .filter_map(|c| ws.k_c(series, c))
        .collect();
    if ks.is_empty() {
        return Some(0.0);
    }
    ks.sort_by(f64::total_cmp);
    let mid = ks.len() / 2;
    let median = if ks.len() % 2 == 1 {
        ks[mid]
    } else {
        0.5 * (ks[mid - 1] + ks[mid])
    };
    Some(median.clamp(-1.0, 1.0))
}

/// `K_c` for a single frequency `c` (diagnostics: resonances show up as
/// `K_c ≈ 1` at isolated `c`). `None` under the same conditions as
/// [`zero_one_k`], and also for a constant series or a `D_c` of zero variance.
pub fn zero_one_k_c(series: &[f64], c: f64) -> Option<f64> {
    if series.len() < MIN_LEN || series.iter().any(|v| !v.is_finite()) || !c.is_finite() {
        return None;
    }
    Workspace::new(series.len()).k_c(series, c)
}

/// Terms of the translation variables between two exact `sin_cos` of the
/// phase `(j+1)c` (in between: one complex rotation per term).
const ROTATION_RUN: usize = 32;

/// FFT plans and buffers reused across the `c` values of one series.
struct Workspace {
    fwd: std::sync::Arc<dyn rustfft::Fft<f64>>,
    inv: std::sync::Arc<dyn rustfft::Fft<f64>>,
    buf: Vec<Complex<f64>>,
    sq_prefix: Vec<f64>,
    d: Vec<f64>,
}

impl Workspace {
    fn new(n: usize) -> Self {
        let fft_len = (2 * n).next_power_of_two();
        let mut planner = FftPlanner::new();
        Self {
            fwd: planner.plan_fft_forward(fft_len),
            inv: planner.plan_fft_inverse(fft_len),
            buf: vec![Complex::new(0.0, 0.0); fft_len],
            sq_prefix: vec![0.0; n + 1],
            d: vec![0.0; n / 10],
        }
    }

    /// Fill `self.d` with `D_c(n)`, `n = 1..=N/10`.
    fn modified_msd(&mut self, series: &[f64], c: f64) {
        let n = series.len();
        let mean = series.iter().sum::<f64>() / n as f64;
        // Translation variables z(j) = p_c(j) + i q_c(j), j = 1..N (stored at
        // j−1), of the mean-free series (see the module docs).
        // e^{i(j+1)c} by rotation with e^{ic}, re-anchored to sin_cos every
        // ROTATION_RUN terms (rounding drift ≤ ~ROTATION_RUN ulp).
        let (sc, cc) = c.sin_cos();
        let mut rot = Complex::new(0.0, 0.0);
        let mut z = Complex::new(0.0, 0.0);
        for (j, &raw) in series.iter().enumerate() {
            let phi = raw - mean;
            rot = if j % ROTATION_RUN == 0 {
                let (s, co) = ((j + 1) as f64 * c).sin_cos();
                Complex::new(co, s)
            } else {
                rot * Complex::new(cc, sc)
            };
            z += rot * phi;
            self.buf[j] = z;
            self.sq_prefix[j + 1] = self.sq_prefix[j] + z.norm_sqr();
        }
        self.buf[n..].fill(Complex::new(0.0, 0.0));
        // Autocorrelation R(m) = Σ_j z(j+m) conj z(j) via |FFT|² (zero-padded ≥ 2N).
        self.fwd.process(&mut self.buf);
        for b in self.buf.iter_mut() {
            *b = Complex::new(b.norm_sqr(), 0.0);
        }
        self.inv.process(&mut self.buf);
        let scale = 1.0 / self.buf.len() as f64;
        let sq = &self.sq_prefix;
        for (idx, dm) in self.d.iter_mut().enumerate() {
            let m = idx + 1;
            // Σ_{j<N−m} |z(j+m) − z(j)|² = Σ_{j≥m}|z|² + Σ_{j<N−m}|z|² − 2 Re R(m)
            let sum = (sq[n] - sq[m]) + sq[n - m] - 2.0 * self.buf[m].re * scale;
            let msd = sum / (n - m) as f64;
            // The (Eφ)² (1 − cos mc)/(1 − cos c) term of the 2009 paper is zero
            // for the mean-free series.
            *dm = msd;
        }
    }

    fn k_c(&mut self, series: &[f64], c: f64) -> Option<f64> {
        self.modified_msd(series, c);
        correlation_with_index(&self.d)
    }
}

/// Pearson correlation of `(1, 2, …, len)` with `y`; `None` if `y` has
/// (numerically) zero variance.
fn correlation_with_index(y: &[f64]) -> Option<f64> {
    let len = y.len();
    if len < 2 {
        return None;
    }
    let lf = len as f64;
    let mean_x = (lf + 1.0) / 2.0;
    let mean_y = y.iter().sum::<f64>() / lf;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (i, &v) in y.iter().enumerate() {
        let dx = (i + 1) as f64 - mean_x;
        let dy = v - mean_y;
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    let y_scale = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if !syy.is_finite() || syy <= (1e-14 * y_scale).powi(2) * lf {
        return None;
    }
    let r = sxy / (sxx * syy).sqrt();
    r.is_finite().then_some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn logistic(r: f64, x0: f64, transient: usize, n: usize) -> Vec<f64> {
        let mut x = x0;
        for _ in 0..transient {
            x = r * x * (1.0 - x);
        }
        (0..n)
            .map(|_| {
                x = r * x * (1.0 - x);
                x
            })
            .collect()
    }

    #[test]
    fn logistic_map_is_chaotic() {
        let k4 = zero_one_k(&logistic(4.0, 0.3, 1000, 2000)).unwrap();
        let k39 = zero_one_k(&logistic(3.9, 0.3, 1000, 2000)).unwrap();
        assert!(k4 > 0.8, "r = 4: K = {k4}");
        assert!(k39 > 0.8, "r = 3.9: K = {k39}");
    }

    #[test]
    fn periodic_series_are_regular() {
        let p1 = vec![0.73; 2000];
        assert_eq!(zero_one_k(&p1), Some(0.0));
        let p2: Vec<f64> = (0..2000)
            .map(|j| if j % 2 == 0 { 1.2 } else { 0.4 })
            .collect();
        let p3: Vec<f64> = (0..2000).map(|j| [0.1, 0.9, 0.5][j % 3]).collect();
        let p5: Vec<f64> = (0..2000)
            .map(|j| [0.3, -0.2, 1.1, 0.7, 0.05][j % 5])
            .collect();
        // Logistic map in its stable period-2 and period-4 windows.
        let l2 = logistic(3.2, 0.3, 2000, 2000);
        let l4 = logistic(3.5, 0.3, 2000, 2000);
        for (name, s) in [
            ("p2", p2),
            ("p3", p3),
            ("p5", p5),
            ("logistic p2", l2),
            ("logistic p4", l4),
        ] {
            let k = zero_one_k(&s).unwrap();
            assert!(k.abs() < 0.2, "{name}: K = {k}");
        }
    }

    #[test]
    fn quasi_periodic_series_is_regular() {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let s: Vec<f64> = (0..2000)
            .map(|n| (std::f64::consts::TAU * n as f64 * g).cos())
            .collect();
        let k = zero_one_k(&s).unwrap();
        assert!(k.abs() < 0.2, "quasi-periodic: K = {k}");
    }

    #[test]
    fn fft_msd_matches_direct_sum() {
        let s = logistic(3.9, 0.4, 100, 300);
        let n = s.len();
        let mean = s.iter().sum::<f64>() / n as f64;
        for c in [0.7, 1.9, 2.4] {
            let (mut p, mut q) = (vec![0.0; n], vec![0.0; n]);
            let (mut ps, mut qs) = (0.0, 0.0);
            // The direct sums of the mean-free series (see `modified_msd`).
            for j in 0..n {
                ps += (s[j] - mean) * ((j + 1) as f64 * c).cos();
                qs += (s[j] - mean) * ((j + 1) as f64 * c).sin();
                p[j] = ps;
                q[j] = qs;
            }
            let direct: Vec<f64> = (1..=n / 10)
                .map(|m| {
                    (0..n - m)
                        .map(|j| (p[j + m] - p[j]).powi(2) + (q[j + m] - q[j]).powi(2))
                        .sum::<f64>()
                        / (n - m) as f64
                })
                .collect();
            let mut ws = Workspace::new(n);
            ws.modified_msd(&s, c);
            for (a, b) in ws.d.iter().zip(&direct) {
                assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
            }
            let k = zero_one_k_c(&s, c).unwrap();
            let k_direct = correlation_with_index(&direct).unwrap();
            assert!((k - k_direct).abs() < 1e-9, "{k} vs {k_direct}");
        }
        assert_eq!(zero_one_k_c(&s, f64::NAN), None);
    }

    #[test]
    fn deterministic_and_degenerate() {
        let s = logistic(4.0, 0.2, 100, 1500);
        assert_eq!(zero_one_k(&s), zero_one_k(&s));
        assert_eq!(test_frequencies(), test_frequencies());
        assert!(
            test_frequencies()
                .iter()
                .all(|&c| c > PI / 5.0 && c < 0.8 * PI)
        );
        assert_eq!(zero_one_k(&s[..99]), None);
        let mut bad = s.clone();
        bad[10] = f64::NAN;
        assert_eq!(zero_one_k(&bad), None);
        bad[10] = f64::INFINITY;
        assert_eq!(zero_one_k(&bad), None);
        assert_eq!(zero_one_k(&[0.0; 500]), Some(0.0));
    }
}
