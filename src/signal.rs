//! Spectra of sampled signals: one-sided amplitude spectrum with a Hann window (realfft), so
//! that a component $A\cos(2\pi f t + \phi)$ shows as a peak of height ≈ A at f.

use realfft::RealFftPlanner;

use crate::error::{Error, Result};

/// One-sided amplitude spectrum.
#[derive(Debug, Clone)]
pub struct Spectrum {
    /// Bin frequencies [Hz], from 0 to the Nyquist frequency.
    pub frequencies_hz: Vec<f64>,
    /// Amplitude per bin (unit of the signal), Hann window with its coherent gain removed.
    pub amplitudes: Vec<f64>,
}

/// Amplitude spectrum of `samples` taken every `sample_interval_s` (mean removed first).
pub fn amplitude_spectrum(samples: &[f64], sample_interval_s: f64) -> Result<Spectrum> {
    let n = samples.len();
    if n < 8 {
        return Err(Error::invalid(
            "signal",
            n,
            "a spectrum needs at least 8 samples",
        ));
    }
    if !(sample_interval_s.is_finite() && sample_interval_s > 0.0) {
        return Err(Error::invalid(
            "sample interval",
            sample_interval_s,
            "must be positive and finite",
        ));
    }
    if samples.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "signal",
            "non-finite sample",
            "must be finite",
        ));
    }
    let mean = samples.iter().sum::<f64>() / n as f64;
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        .collect();
    let gain: f64 = window.iter().sum();
    let mut input: Vec<f64> = samples
        .iter()
        .zip(&window)
        .map(|(s, w)| (s - mean) * w)
        .collect();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut output = fft.make_output_vec();
    fft.process(&mut input, &mut output)
        .map_err(|e| Error::numerical("FFT", e.to_string()))?;
    let df = 1.0 / (n as f64 * sample_interval_s);
    let frequencies_hz = (0..output.len()).map(|k| k as f64 * df).collect();
    let amplitudes = output
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let one_sided = if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                1.0
            } else {
                2.0
            };
            one_sided * c.norm() / gain
        })
        .collect();
    Ok(Spectrum {
        frequencies_hz,
        amplitudes,
    })
}

/// Amplitude of the component of order `order` of the shaft rotation in `samples`, taken at
/// shaft angles `angles_rad`: $|\frac{2}{N}\sum_j (y_j - \bar y) e^{-i\,k\varphi_j}|$. Exact for a
/// steady signal sampled uniformly in angle over a whole number of revolutions (a constant
/// speed); no window, no leakage.
pub fn order_amplitude(angles_rad: &[f64], samples: &[f64], order: f64) -> f64 {
    let n = samples.len().min(angles_rad.len());
    if n == 0 {
        return 0.0;
    }
    let mean = samples[..n].iter().sum::<f64>() / n as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (&p, &v) in angles_rad.iter().zip(samples) {
        let (s, c) = (order * p).sin_cos();
        re += c * (v - mean);
        im -= s * (v - mean);
    }
    2.0 * re.hypot(im) / n as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cosine_on_a_bin_shows_its_amplitude() {
        let dt = 1e-3;
        let n = 4000;
        // 25 Hz and 75 Hz fall on bins (df = 0.25 Hz)
        let s: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                3.0 + 2.0 * (2.0 * std::f64::consts::PI * 25.0 * t + 0.4).cos()
                    + 0.5 * (2.0 * std::f64::consts::PI * 75.0 * t).sin()
            })
            .collect();
        let sp = amplitude_spectrum(&s, dt).unwrap();
        let at = |f: f64| sp.amplitudes[(f / 0.25).round() as usize];
        assert!((at(25.0) - 2.0).abs() < 1e-9, "{}", at(25.0));
        assert!((at(75.0) - 0.5).abs() < 1e-9, "{}", at(75.0));
        assert!(at(0.0) < 1e-9 && at(50.0) < 1e-9);
    }
}
