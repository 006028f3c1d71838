//! One-sided amplitude spectrum of a uniformly sampled response, with the
//! frequency axis in multiples of the mesh frequency.
//!
//! # Conventions
//!
//! * **Input.** `x[j]`, `j = 0..N`, sampled uniformly with
//!   `samples_per_period` samples per mesh period. The record should span an
//!   integer number of mesh periods `P = N / samples_per_period`; then every
//!   harmonic and every sub-harmonic `m/P` of the mesh frequency falls on an
//!   exact bin. (A non-integer record is accepted: the axis is still
//!   `j · samples_per_period / N`, only the exact-bin guarantee is lost.)
//! * **Processing.** The mean is removed, the record is multiplied by a
//!   *periodic* Hann window `w_j = ½(1 − cos(2πj/N))`, and transformed with
//!   RustFFT (forward, unnormalised: `X_k = Σ_j x_j w_j e^{−2πi jk/N}`).
//! * **Output order.** Bins `k = 0, 1, …, ⌊N/2⌋` (DC to Nyquist), ascending
//!   frequency. `frequency[k] = k · samples_per_period / N` in multiples of
//!   the mesh frequency (so `1.0` is the mesh frequency, `0.5` its first
//!   sub-harmonic). Multiply by the mesh frequency in Hz for a Hz axis
//!   ([`Spectrum::frequency_hz`]).
//! * **Normalisation.** Amplitude (not power, not dB): a pure cosine
//!   `A cos(2π f t + φ)` whose frequency is an exact bin reads `A` at that bin.
//!   For `0 < k < N/2`: `amplitude[k] = 2 |X_k| / Σw`; at the Nyquist bin
//!   (even `N`) there is no mirror image, so `amplitude[N/2] = |X_{N/2}| / Σw`.
//!   `Σw / N = ½` is the Hann window's coherent gain. A Hann window spreads an
//!   exact-bin line over the bin and its two neighbours (at half height), so
//!   lines closer than three bins interfere.
//! * **DC.** Bin 0 is *not* taken from the FFT (the mean was removed): it
//!   holds `|mean(x)|`, and the signed mean is in [`Spectrum::mean`]. For the
//!   gear response the mean is the static deflection and would otherwise
//!   dwarf every line.
//! * **Degenerate input.** Fewer than 2 samples, `samples_per_period == 0`, or
//!   any non-finite sample: an empty spectrum (`Spectrum::is_empty`), no
//!   panic.

use rustfft::{FftPlanner, num_complex::Complex};
use serde::{Deserialize, Serialize};

/// One-sided amplitude spectrum; see the [module docs](self) for conventions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Spectrum {
    /// Bin frequencies in multiples of the mesh frequency, ascending from 0.
    pub frequency: Vec<f64>,
    /// Amplitude per bin, same length as `frequency`; bin 0 is `|mean|`.
    pub amplitude: Vec<f64>,
    /// Signed mean of the input (0 for an empty spectrum).
    pub mean: f64,
}

impl Spectrum {
    /// Number of bins.
    pub fn len(&self) -> usize {
        self.frequency.len()
    }

    /// True when no spectrum could be computed (degenerate input).
    pub fn is_empty(&self) -> bool {
        self.frequency.is_empty()
    }

    /// Frequency axis in Hz, given the mesh frequency in Hz.
    pub fn frequency_hz(&self, mesh_frequency_hz: f64) -> Vec<f64> {
        self.frequency
            .iter()
            .map(|f| f * mesh_frequency_hz)
            .collect()
    }

    /// The largest non-DC line as `(frequency, amplitude)`, if any.
    pub fn dominant(&self) -> Option<(f64, f64)> {
        self.frequency
            .iter()
            .zip(&self.amplitude)
            .skip(1)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(&f, &a)| (f, a))
    }
}

/// One-sided, Hann-windowed amplitude spectrum of `x`, sampled with
/// `samples_per_period` samples per mesh period.
///
/// See the [module docs](self) for the normalisation and output order.
pub fn amplitude_spectrum(x: &[f64], samples_per_period: usize) -> Spectrum {
    let n = x.len();
    if n < 2 || samples_per_period == 0 || x.iter().any(|v| !v.is_finite()) {
        return Spectrum::default();
    }
    let nf = n as f64;
    let mean = x.iter().sum::<f64>() / nf;
    let window: Vec<f64> = (0..n)
        .map(|j| 0.5 * (1.0 - (std::f64::consts::TAU * j as f64 / nf).cos()))
        .collect();
    let window_sum: f64 = window.iter().sum();
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .zip(&window)
        .map(|(&v, &w)| Complex::new((v - mean) * w, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);

    let half = n / 2;
    let spp = samples_per_period as f64;
    let frequency = (0..=half).map(|k| k as f64 * spp / nf).collect();
    let amplitude = (0..=half)
        .map(|k| {
            if k == 0 {
                mean.abs()
            } else if 2 * k == n {
                buf[k].norm() / window_sum
            } else {
                2.0 * buf[k].norm() / window_sum
            }
        })
        .collect();
    Spectrum {
        frequency,
        amplitude,
        mean,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use std::f64::consts::TAU;

    fn signal(spp: usize, periods: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
        (0..spp * periods)
            .map(|j| f(j as f64 / spp as f64)) // t in mesh periods
            .collect()
    }

    fn bin_of(s: &Spectrum, f: f64) -> usize {
        s.frequency
            .iter()
            .position(|&g| (g - f).abs() < 1e-12)
            .expect("frequency on the axis")
    }

    #[test]
    fn two_cosines_read_their_amplitudes() {
        let (spp, periods) = (64, 40);
        let x = signal(spp, periods, |t| {
            1.7 + 0.3 * (TAU * 2.0 * t + 0.4).cos() + 0.05 * (TAU * 0.5 * t - 1.1).cos()
        });
        let s = amplitude_spectrum(&x, spp);
        assert_eq!(s.len(), spp * periods / 2 + 1);
        assert_abs_diff_eq!(s.frequency[1], 1.0 / periods as f64, epsilon = 1e-15);
        let k2 = bin_of(&s, 2.0);
        let kh = bin_of(&s, 0.5);
        assert_abs_diff_eq!(s.amplitude[k2], 0.3, epsilon = 1e-9);
        assert_abs_diff_eq!(s.amplitude[kh], 0.05, epsilon = 1e-9);
        assert_abs_diff_eq!(s.mean, 1.7, epsilon = 1e-12);
        assert_abs_diff_eq!(s.amplitude[0], 1.7, epsilon = 1e-12);
        // Away from the lines and their Hann neighbours: nothing.
        for (k, a) in s.amplitude.iter().enumerate().skip(1) {
            if k.abs_diff(k2) > 1 && k.abs_diff(kh) > 1 {
                assert!(*a < 1e-12, "bin {k}: {a}");
            }
        }
        assert_eq!(s.dominant().map(|d| d.0), Some(2.0));
        assert_abs_diff_eq!(s.frequency_hz(150.0)[k2], 300.0, epsilon = 1e-9);
    }

    #[test]
    fn nyquist_line_is_not_doubled() {
        let x: Vec<f64> = (0..64)
            .map(|j| if j % 2 == 0 { 0.2 } else { -0.2 })
            .collect();
        let s = amplitude_spectrum(&x, 4);
        // Hann at Nyquist: X = Σ w (−1)^j (−1)^j ·0.2 … exact reading.
        assert_abs_diff_eq!(*s.amplitude.last().unwrap(), 0.2, epsilon = 1e-12);
        assert_abs_diff_eq!(*s.frequency.last().unwrap(), 2.0, epsilon = 1e-15);
    }

    #[test]
    fn degenerate_input_gives_empty_spectrum() {
        assert!(amplitude_spectrum(&[], 16).is_empty());
        assert!(amplitude_spectrum(&[1.0], 16).is_empty());
        assert!(amplitude_spectrum(&[1.0, 2.0, 3.0], 0).is_empty());
        assert!(amplitude_spectrum(&[1.0, f64::NAN, 3.0], 4).is_empty());
        let s = amplitude_spectrum(&[1.0, 2.0], 2);
        assert_eq!(s.len(), 2);
        assert!(s.amplitude.iter().all(|a| a.is_finite()));
        assert!(amplitude_spectrum(&[], 16).dominant().is_none());
    }

    #[test]
    fn serialises_with_field_names() {
        let s = amplitude_spectrum(&[0.0, 1.0, 0.0, -1.0], 4);
        let j = serde_json::to_string(&s).unwrap();
        assert!(j.contains("\"frequency\"") && j.contains("\"amplitude\""));
    }
}
