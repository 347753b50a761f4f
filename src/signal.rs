//! Spectra of sampled signals: one-sided amplitude spectrum with a Hann window (realfft), so
//! that a component $A\cos(2\pi f t + \phi)$ shows as a peak of height ≈ A at f; resonance
//! peaks with a sub-bin frequency and an uncertainty ([`find_peaks`]).

use realfft::RealFftPlanner;

use crate::error::{Error, Result};

/// One-sided amplitude spectrum.
#[derive(Debug, Clone)]
pub struct Spectrum {
    /// Bin frequencies \[Hz\], from 0 to the Nyquist frequency.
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

/// One spectral peak.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Peak {
    /// Interpolated frequency \[Hz\].
    pub frequency_hz: f64,
    /// Standard deviation of the frequency \[Hz\]: noise (from the spectrum's noise floor) and
    /// the interpolation's bias bound, added in quadrature.
    pub std_hz: f64,
    /// Amplitude of the component, corrected for the window's scalloping (unit of the signal).
    pub amplitude: f64,
    /// Peak amplitude over the noise floor (median bin amplitude).
    pub snr: f64,
}

/// Resonance peaks per named sensor: (sensor name, [(frequency \[Hz\], standard deviation \[Hz\])]).
pub type SensorPeaks = Vec<(String, Vec<(f64, f64)>)>;

/// Which local maxima count as peaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakOptions {
    /// Ignore peaks lower than this fraction of the largest (Hann side lobes are below 0.03).
    pub min_relative: f64,
    /// Ignore peaks below this frequency \[Hz\] (the mean and slow drift).
    pub min_frequency_hz: f64,
    /// Keep at most this many, the highest.
    pub max_peaks: usize,
}

impl Default for PeakOptions {
    fn default() -> Self {
        Self {
            min_relative: 0.05,
            min_frequency_hz: 0.0,
            max_peaks: 16,
        }
    }
}

/// Interpolation bias bound of [`find_peaks`] in bins, added to every peak's uncertainty. The
/// Hann two-bin formula is exact for a steady sinusoid; measured: 1e-3 bin for three steady
/// tones, 0.004 bin for a simulated free decay at 0.02 % damping (tests). It assumes
/// well-separated peaks (more than about four bins apart: closer main lobes overlap, 0.2 bin
/// measured at 2.4 bins) and a record short against the decay (a mode that decays by e⁻⁴ over
/// the record, ζ·f·T ≈ 0.65, was biased by 0.08 bin): outside these the reported uncertainty is
/// too small.
pub const INTERPOLATION_BIAS_BINS: f64 = 0.03;

/// Resonance peaks of `samples` taken every `sample_interval_s`, highest first, with the
/// spectrum they come from.
///
/// A peak is a local maximum of the Hann amplitude spectrum. Its frequency is interpolated from
/// the peak bin k and its larger neighbour by the two-bin formula for the Hann window (Grandke
/// 1983), exact for a steady sinusoid: with α = a_{k±1}/a_k, the offset is ±(2α − 1)/(α + 1) bins.
/// The amplitude is corrected by the window's response at that offset,
/// $\pi\delta(1-\delta^2)/\sin\pi\delta$. The uncertainty propagates white noise through the
/// formula: with s the in-phase noise of one bin (the median bin amplitude over
/// $\sqrt{2\ln 2}$, a Rayleigh median) and the +2/3 correlation of neighbouring Hann bins,
/// $\sigma_\alpha = \sqrt{1+\alpha^2-4\alpha/3}\,s/a_k$ and $\sigma_\delta = 3\sigma_\alpha/(1+\alpha)^2$
/// bins (checked by Monte Carlo: normalised errors of unit RMS); [`INTERPOLATION_BIAS_BINS`] is
/// added in quadrature.
pub fn find_peaks(
    samples: &[f64],
    sample_interval_s: f64,
    options: &PeakOptions,
) -> Result<(Spectrum, Vec<Peak>)> {
    if !(options.min_relative.is_finite() && (0.0..1.0).contains(&options.min_relative)) {
        return Err(Error::invalid(
            "min_relative",
            options.min_relative,
            "must lie in [0, 1)",
        ));
    }
    let spectrum = amplitude_spectrum(samples, sample_interval_s)?;
    let a = &spectrum.amplitudes;
    let df = spectrum.frequencies_hz.get(1).copied().unwrap_or(0.0);
    let mut sorted = a.clone();
    sorted.sort_by(f64::total_cmp);
    let noise = sorted[sorted.len() / 2].max(f64::MIN_POSITIVE);
    let largest = sorted.last().copied().unwrap_or(0.0);
    let mut peaks = Vec::new();
    for k in 1..a.len().saturating_sub(1) {
        let (lo, mid, hi) = (a[k - 1], a[k], a[k + 1]);
        if !(mid > lo && mid >= hi) || mid < options.min_relative * largest {
            continue;
        }
        let (alpha, side) = if hi >= lo {
            (hi / mid, 1.0)
        } else {
            (lo / mid, -1.0)
        };
        let delta = side * (2.0 * alpha - 1.0) / (alpha + 1.0);
        let frequency_hz = (k as f64 + delta) * df;
        if frequency_hz < options.min_frequency_hz {
            continue;
        }
        let d = delta.abs();
        let gain = if d < 1e-9 {
            1.0
        } else {
            std::f64::consts::PI * d * (1.0 - d * d) / (std::f64::consts::PI * d).sin()
        };
        // in-phase noise of one bin: the median of a Rayleigh amplitude is 1.177 s; Hann bins
        // next to each other carry noise correlated by +2/3 in that component
        let s_bin = noise / (2.0 * 2f64.ln()).sqrt();
        let sigma_alpha = (1.0 + alpha * alpha - 4.0 / 3.0 * alpha).max(0.0).sqrt() * s_bin / mid;
        let noise_bins = 3.0 / (1.0 + alpha).powi(2) * sigma_alpha;
        peaks.push(Peak {
            frequency_hz,
            std_hz: df * noise_bins.hypot(INTERPOLATION_BIAS_BINS),
            amplitude: mid * gain,
            snr: mid / noise,
        });
    }
    peaks.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
    peaks.truncate(options.max_peaks);
    Ok((spectrum, peaks))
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

    /// Off-bin tones (frequency [Hz], amplitude) of the peak tests.
    const TONES: [(f64, f64); 3] = [(31.37, 1.0), (77.81, 0.4), (140.12, 0.2)];

    /// 2 s of [`TONES`] sampled at 1 kHz (0.5 Hz bins): (sample interval, samples).
    fn three_tones() -> (f64, Vec<f64>) {
        let dt = 1e-3;
        let samples = (0..2000)
            .map(|i| {
                let t = i as f64 * dt;
                TONES
                    .iter()
                    .map(|(f, a)| a * (2.0 * std::f64::consts::PI * f * t + 0.3 * f).cos())
                    .sum::<f64>()
            })
            .collect();
        (dt, samples)
    }

    /// The peak closest to `f` [Hz].
    fn nearest(peaks: &[Peak], f: f64) -> &Peak {
        peaks
            .iter()
            .min_by(|a, b| {
                (a.frequency_hz - f)
                    .abs()
                    .total_cmp(&(b.frequency_hz - f).abs())
            })
            .expect("at least one peak")
    }

    /// Deterministic Gaussian noise (xorshift + Box–Muller).
    fn noise(seed: &mut u64) -> f64 {
        let mut uniform = || {
            *seed ^= *seed << 13;
            *seed ^= *seed >> 7;
            *seed ^= *seed << 17;
            ((*seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (u, v) = (uniform(), uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }

    /// Off-bin sinusoids: noise-free frequencies within 1e-3 bin and amplitudes within 1e-3; with
    /// noise, the truth inside ±2 reported standard deviations in ≥ 90 % of 200 trials.
    #[test]
    fn peaks_of_off_bin_sinusoids_and_their_uncertainty() {
        let (dt, clean) = three_tones();
        let (_, peaks) = find_peaks(&clean, dt, &PeakOptions::default()).unwrap();
        assert_eq!(peaks.len(), 3, "{peaks:?}");
        for (p, (f, a)) in peaks.iter().zip(TONES) {
            assert!((p.frequency_hz - f).abs() < 1e-3 * 0.5, "{p:?} vs {f}");
            assert!((p.amplitude - a).abs() < 1e-3 * a, "{p:?} vs {a}");
        }
        let mut seed = 0x9e3779b97f4a7c15u64;
        let (mut inside, mut trials) = (0, 0);
        for _ in 0..200 {
            let noisy: Vec<f64> = clean.iter().map(|x| x + 0.05 * noise(&mut seed)).collect();
            let (_, peaks) = find_peaks(&noisy, dt, &PeakOptions::default()).unwrap();
            for (f, _) in TONES {
                let p = nearest(&peaks, f);
                trials += 1;
                if (p.frequency_hz - f).abs() <= 2.0 * p.std_hz {
                    inside += 1;
                }
            }
        }
        assert!(inside as f64 >= 0.9 * trials as f64, "{inside} of {trials}");
    }

    /// The noise part of the reported uncertainty is calibrated: over 300 noisy records at two
    /// noise levels, the frequency errors divided by it have an RMS within 20 % of one
    /// (measured 0.92–0.98).
    #[test]
    fn noise_uncertainty_is_calibrated() {
        let (dt, clean) = three_tones();
        let mut seed = 12345u64;
        let bias_hz = 0.5 * INTERPOLATION_BIAS_BINS;
        for sigma in [0.05, 0.3] {
            let mut z2 = [0.0; 3];
            for _ in 0..300 {
                let noisy: Vec<f64> = clean.iter().map(|x| x + sigma * noise(&mut seed)).collect();
                let (_, peaks) = find_peaks(&noisy, dt, &PeakOptions::default()).unwrap();
                for (j, (f, _)) in TONES.iter().enumerate() {
                    let p = nearest(&peaks, *f);
                    let noise_std = (p.std_hz.powi(2) - bias_hz.powi(2)).max(1e-300).sqrt();
                    z2[j] += ((p.frequency_hz - f) / noise_std).powi(2);
                }
            }
            for (j, v) in z2.iter().enumerate() {
                let rms = (v / 300.0).sqrt();
                assert!(
                    (0.8..1.2).contains(&rms),
                    "σ = {sigma}, tone {j}: RMS {rms}"
                );
            }
        }
    }
}
