//! Computed order tracking: the 1X … KX vectors of sampled sensor signals against speed, from the
//! shaft angle (recorded, integrated from a speed signal, or interpolated between keyphasor
//! pulses), in the tracks format of [`crate::analysis::order_tracks`].
//!
//! **Method.** The record is cut into windows of R whole revolutions of the shaft angle φ. In
//! each window every channel is fitted by least squares with
//! $x(t_j) = c_0 + \sum_{k=1}^{K} (a_k\cos k\varphi_j + b_k\sin k\varphi_j)$ at its own samples:
//! with samples uniform in angle this is the DFT over whole revolutions of resampled data, and
//! it needs no resampling (no interpolation error) when they are not (with the default linear
//! envelope every coefficient also has a slope across the window, see **Ramp rate**). The kX
//! vector is
//! $X_k = a_k - ib_k$, so the component is $|X_k|\cos(k\varphi + \arg X_k)$, the phase convention
//! of [`crate::analysis::order_tracks::PHASE_CONVENTION`]; $c_0$ (the probe gap) is not reported.
//! A window's speed is its angle span over its time span.
//!
//! **Noise.** The residual variance $\hat\sigma^2 = \mathrm{RSS}/(N - 2K - 1)$ and the diagonal of
//! $(A^TA)^{-1}$ give each vector part's standard deviation, about $\hat\sigma\sqrt{2/N}$ for N
//! samples (the reported `std_m`). It counts the broadband noise and whatever the K orders do not
//! explain (orders above K, resonances not locked to the speed).
//!
//! **Ramp rate.** On a run-up a vector changes by about $|dX/d\Omega|\,\dot\Omega\,T_w$ over
//! the window's duration $T_w$. A fit that takes the vectors as constant over the window
//! ([`Envelope::Constant`]) then leaks: over whole revolutions
//! $\int_0^{2\pi R}\varphi\cos\varphi\,\sin k\varphi\,d\varphi = -\pi R\,(\tfrac1{k+1}+\tfrac1{k-1}) \ne 0$
//! for every k ≠ 1, so a changing 1X puts a false part into 0X, 2X, 3X … of the order of its
//! change over the window (a small crack's 2X is of that size on a run-up). The default
//! ([`Envelope::Linear`]) fits every coefficient as $c + c'u$, u the angle from the window's
//! centre in windows, and reports $c$: the leak of a linear change is gone, what is left is of
//! the order of its curvature. The tracks follow a resonance of half-power width $2\zeta\omega$
//! when that width is crossed in many windows. The documentation (docs/orders.md) gives the
//! numbers for the embedded rotor.

use crate::analysis::order_tracks::{Direction, OrderTracks, Sensor, TrackPoint};
use crate::analysis::unbalance::Phasor;
use crate::error::{Error, Result};
use crate::linalg::small_dense::invert_in_place;
use crate::units::rpm_of_rad_s;

/// One sensor channel: a displacement along v or w.
#[derive(Debug, Clone)]
pub struct Channel {
    /// Sensor name (`disk1`, `bearing1`, …).
    pub sensor: String,
    /// Direction.
    pub direction: Direction,
    /// Samples \[m\], one per time sample.
    pub samples_m: Vec<f64>,
}

/// How a vector may change inside one window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Envelope {
    /// Constant over the window.
    Constant,
    /// Linear in the shaft angle over the window (the value at the window's centre is
    /// reported). Default: on a run-up a constant fit leaks a changing 1X into the quadrature
    /// part of its neighbours 0X and 2X; the linear term takes that change up.
    #[default]
    Linear,
}

/// Options of the tracking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingOptions {
    /// Whole revolutions per window (≥ 1).
    pub revolutions: usize,
    /// Highest order fitted and reported (≥ 1).
    pub max_order: u32,
    /// The vectors' model inside a window.
    pub envelope: Envelope,
}

impl Default for TrackingOptions {
    fn default() -> Self {
        Self {
            revolutions: 4,
            max_order: 5,
            envelope: Envelope::Linear,
        }
    }
}

/// The shaft angle at each sample from a speed signal [rad/s], by the trapezoidal rule
/// (0 at the first sample).
pub fn angle_from_speed(time_s: &[f64], speed_rad_s: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(time_s.len());
    let mut a = 0.0;
    for i in 0..time_s.len() {
        if i > 0 {
            a += 0.5 * (speed_rad_s[i] + speed_rad_s[i - 1]) * (time_s[i] - time_s[i - 1]);
        }
        out.push(a);
    }
    out
}

/// The shaft angle at each sample from a keyphasor signal: each rising crossing of the level
/// halfway between the signal's extremes is a pulse (its time interpolated between the two
/// samples on the cubic through four), the angle is 2π·p at pulse p, and between pulses a cubic Hermite curve
/// whose slopes at the pulses are those of the parabola through three neighbouring pulses
/// (exact for a constant angular acceleration). Samples before the first pulse and after the
/// last get NaN (no angle is known there).
pub fn angle_from_keyphasor(time_s: &[f64], pulse: &[f64]) -> Result<Vec<f64>> {
    let (lo, hi) = pulse
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(*v), h.max(*v))
        });
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return Err(Error::invalid(
            "keyphasor",
            "a constant signal",
            "the keyphasor column must pulse once per revolution",
        ));
    }
    let level = 0.5 * (lo + hi);
    let mut times = Vec::new();
    for i in 1..pulse.len() {
        if pulse[i - 1] < level && pulse[i] >= level {
            let f = crossing(pulse, i, level);
            times.push(time_s[i - 1] + f * (time_s[i] - time_s[i - 1]));
        }
    }
    if times.len() < 3 {
        return Err(Error::invalid(
            "keyphasor",
            format!("{} pulse(s)", times.len()),
            "at least 3 pulses (2 revolutions) are needed",
        ));
    }
    let two_pi = std::f64::consts::TAU;
    // slopes dφ/dt at the pulses: the parabola through the pulse and its neighbours
    let n = times.len();
    let slope = |p: usize| -> f64 {
        let (a, b, c) = if p == 0 {
            (0, 1, 2)
        } else if p == n - 1 {
            (n - 3, n - 2, n - 1)
        } else {
            (p - 1, p, p + 1)
        };
        let (ta, tb, tc) = (times[a], times[b], times[c]);
        let (ya, yb, yc) = (two_pi * a as f64, two_pi * b as f64, two_pi * c as f64);
        let t = times[p];
        // derivative of the Lagrange parabola at t
        ya * ((t - tb) + (t - tc)) / ((ta - tb) * (ta - tc))
            + yb * ((t - ta) + (t - tc)) / ((tb - ta) * (tb - tc))
            + yc * ((t - ta) + (t - tb)) / ((tc - ta) * (tc - tb))
    };
    let slopes: Vec<f64> = (0..n).map(slope).collect();
    let mut out = Vec::with_capacity(time_s.len());
    let mut p = 0;
    for &t in time_s {
        if t < times[0] || t > times[n - 1] {
            out.push(f64::NAN);
            continue;
        }
        while p + 2 < n && t > times[p + 1] {
            p += 1;
        }
        let h = times[p + 1] - times[p];
        let s = (t - times[p]) / h;
        let (h00, h10, h01, h11) = (
            2.0 * s * s * s - 3.0 * s * s + 1.0,
            s * s * s - 2.0 * s * s + s,
            -2.0 * s * s * s + 3.0 * s * s,
            s * s * s - s * s,
        );
        out.push(
            h00 * two_pi * p as f64
                + h10 * h * slopes[p]
                + h01 * two_pi * (p + 1) as f64
                + h11 * h * slopes[p + 1],
        );
    }
    Ok(out)
}

/// Where between samples i − 1 and i (as a fraction in [0, 1]) `signal` crosses `level`
/// upwards: on the cubic through samples i − 2 … i + 1 where they exist (found by bisection;
/// it crosses inside since sample i − 1 is below and sample i at or above), else on the line.
fn crossing(signal: &[f64], i: usize, level: f64) -> f64 {
    let (a, b) = (signal[i - 1] - level, signal[i] - level);
    if i < 2 || i + 1 >= signal.len() {
        return -a / (b - a);
    }
    let (ym, yp) = (signal[i - 2] - level, signal[i + 1] - level);
    // Lagrange cubic through s = −1, 0, 1, 2
    let p = |s: f64| {
        -ym * s * (s - 1.0) * (s - 2.0) / 6.0 + a * (s + 1.0) * (s - 1.0) * (s - 2.0) / 2.0
            - b * (s + 1.0) * s * (s - 2.0) / 2.0
            + yp * (s + 1.0) * s * (s - 1.0) / 6.0
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if p(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Order tracks of `channels` sampled at `time_s` with shaft angle `angle_rad` (unwrapped,
/// increasing; NaN where unknown), as the module docs say.
pub fn track(
    time_s: &[f64],
    angle_rad: &[f64],
    channels: &[Channel],
    options: &TrackingOptions,
    sensors: Vec<Sensor>,
    source: &str,
) -> Result<OrderTracks> {
    let n = time_s.len();
    if angle_rad.len() != n || channels.iter().any(|c| c.samples_m.len() != n) {
        return Err(Error::invalid(
            "signals",
            "columns of different lengths",
            "time, angle and every channel need one value per sample",
        ));
    }
    if channels.is_empty() {
        return Err(Error::invalid(
            "signals",
            "no sensor channel",
            "need at least one displacement column <sensor>_v_m or <sensor>_w_m",
        ));
    }
    if options.revolutions == 0 {
        return Err(Error::invalid("revolutions", 0, "must be at least 1"));
    }
    if !(1..=64).contains(&options.max_order) {
        return Err(Error::invalid(
            "max_order",
            options.max_order,
            "must be in 1..=64",
        ));
    }
    let known: Vec<usize> = (0..n).filter(|&i| angle_rad[i].is_finite()).collect();
    if known.len() < 2 {
        return Err(Error::invalid(
            "shaft angle",
            "unknown",
            "no sample has an angle",
        ));
    }
    if known.windows(2).any(|w| angle_rad[w[1]] < angle_rad[w[0]]) {
        return Err(Error::invalid(
            "shaft angle",
            "decreasing",
            "the angle must not decrease (unwrap it; a shaft turning backwards is not tracked)",
        ));
    }
    let two_pi = std::f64::consts::TAU;
    let window_rad = two_pi * options.revolutions as f64;
    let first = angle_rad[known[0]];
    let last = angle_rad[*known.last().expect("two or more")];
    let start = (first / two_pi).ceil() * two_pi;
    let windows = ((last - start) / window_rad).floor().max(0.0) as usize;
    if windows == 0 {
        return Err(Error::invalid(
            "signals",
            format!("{:.2} revolutions", (last - first) / two_pi),
            format!(
                "the record holds no window of {} whole revolution(s)",
                options.revolutions
            ),
        ));
    }
    let k_max = options.max_order as usize;
    // unknowns: c_0, a_k, b_k; with the linear envelope also their slopes in u
    let base = 2 * k_max + 1;
    let p = match options.envelope {
        Envelope::Constant => base,
        Envelope::Linear => 2 * base,
    };
    let mut points = Vec::new();
    let mut cursor = 0usize;
    for w in 0..windows {
        let (a0, a1) = (
            start + w as f64 * window_rad,
            start + (w + 1) as f64 * window_rad,
        );
        while cursor < known.len() && angle_rad[known[cursor]] < a0 {
            cursor += 1;
        }
        let mut end = cursor;
        while end < known.len() && angle_rad[known[end]] < a1 {
            end += 1;
        }
        let idx = &known[cursor..end];
        let samples_per_rev = idx.len() as f64 / options.revolutions as f64;
        if idx.len() < p + 2 || samples_per_rev < 2.0 * k_max as f64 + 2.0 {
            return Err(Error::invalid(
                "signals",
                format!("{samples_per_rev:.1} samples per revolution"),
                format!(
                    "tracking up to {k_max}X needs more than {} samples per revolution (the sample \
                     rate is too low for the speed; lower --orders)",
                    2 * k_max + 2
                ),
            ));
        }
        let (i0, i1) = (idx[0], idx[idx.len() - 1]);
        let speed_rad_s = (angle_rad[i1] - angle_rad[i0]) / (time_s[i1] - time_s[i0]);
        // normal equations of the harmonic fit
        let mut ata = vec![0.0; p * p];
        let mut rows = Vec::with_capacity(idx.len() * p);
        let centre = 0.5 * (a0 + a1);
        for &i in idx {
            let a = angle_rad[i];
            let mut row = vec![1.0; p];
            for k in 1..=k_max {
                let (s, c) = (k as f64 * a).sin_cos();
                row[2 * k - 1] = c;
                row[2 * k] = s;
            }
            if p > base {
                // u in [−1/2, 1/2] across the window
                let u = (a - centre) / window_rad;
                for r in 0..base {
                    row[base + r] = u * row[r];
                }
            }
            for r in 0..p {
                for c in 0..p {
                    ata[r * p + c] += row[r] * row[c];
                }
            }
            rows.extend(row);
        }
        invert_in_place(&mut ata, p)?;
        let inverse = ata;
        for ch in channels {
            let mut atb = vec![0.0; p];
            for (j, &i) in idx.iter().enumerate() {
                for r in 0..p {
                    atb[r] += rows[j * p + r] * ch.samples_m[i];
                }
            }
            let coef: Vec<f64> = (0..p)
                .map(|r| (0..p).map(|c| inverse[r * p + c] * atb[c]).sum())
                .collect();
            let rss: f64 = idx
                .iter()
                .enumerate()
                .map(|(j, &i)| {
                    let fit: f64 = (0..p).map(|r| rows[j * p + r] * coef[r]).sum();
                    (ch.samples_m[i] - fit).powi(2)
                })
                .sum();
            let variance = rss / (idx.len() - p) as f64;
            for k in 1..=k_max {
                let x = faer::c64::new(coef[2 * k - 1], -coef[2 * k]);
                let var_part = 0.5
                    * (inverse[(2 * k - 1) * p + 2 * k - 1] + inverse[2 * k * p + 2 * k])
                    * variance;
                // the slope's magnitude less what the noise alone gives it (its two parts each
                // have the variance of the slope's diagonal of (AᵀA)⁻¹ times σ̂²)
                let change_m = if p > base {
                    let (ia, ib) = (base + 2 * k - 1, base + 2 * k);
                    let slope = faer::c64::new(coef[ia], -coef[ib]).norm_sqr();
                    let noise = (inverse[ia * p + ia] + inverse[ib * p + ib]) * variance;
                    (slope - noise).max(0.0).sqrt()
                } else {
                    0.0
                };
                let ph = Phasor::of(x);
                points.push(TrackPoint {
                    speed_rpm: rpm_of_rad_s(speed_rad_s),
                    sensor: ch.sensor.clone(),
                    direction: ch.direction,
                    order: k as u32,
                    amplitude_m: ph.amplitude,
                    phase_deg: ph.phase_deg,
                    std_m: var_part.max(0.0).sqrt(),
                    change_m,
                });
            }
        }
        cursor = end;
    }
    let mut sensors = sensors;
    for ch in channels {
        if !sensors.iter().any(|s| s.name == ch.sensor) {
            sensors.push(Sensor {
                name: ch.sensor.clone(),
                position_m: None,
            });
        }
    }
    sensors.retain(|s| channels.iter().any(|c| c.sensor == s.name));
    Ok(OrderTracks::new(source, sensors, points))
}

/// A cascade (waterfall): the amplitude spectra of one channel over consecutive windows of
/// whole revolutions, against each window's speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Cascade {
    /// Each window's speed \[rpm\].
    pub speeds_rpm: Vec<f64>,
    /// The common frequency grid \[Hz\], from 0 to the largest asked.
    pub frequencies_hz: Vec<f64>,
    /// `amplitudes[window][frequency]`, zero to peak (unit of the channel).
    pub amplitudes: Vec<Vec<f64>>,
}

/// The cascade of `samples_m` (sampled uniformly in `time_s`, shaft angle `angle_rad`): windows
/// of `revolutions` whole revolutions, each window's Hann amplitude spectrum
/// ([`crate::signal::amplitude_spectrum`]) interpolated onto `points` frequencies from 0 to
/// `max_frequency_hz`.
pub fn cascade(
    time_s: &[f64],
    angle_rad: &[f64],
    samples_m: &[f64],
    revolutions: usize,
    points: usize,
    max_frequency_hz: f64,
) -> Result<Cascade> {
    if revolutions == 0 || points < 2 || !(max_frequency_hz.is_finite() && max_frequency_hz > 0.0) {
        return Err(Error::invalid(
            "cascade",
            format!("{revolutions} revolutions, {points} points, {max_frequency_hz} Hz"),
            "needs at least 1 revolution per window, 2 frequencies and a positive top frequency",
        ));
    }
    let n = time_s.len();
    if angle_rad.len() != n || samples_m.len() != n || n < 16 {
        return Err(Error::invalid(
            "cascade",
            n,
            "time, angle and channel need one value per sample, 16 or more",
        ));
    }
    let dt = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
    let two_pi = std::f64::consts::TAU;
    let window = two_pi * revolutions as f64;
    let known: Vec<usize> = (0..n).filter(|&i| angle_rad[i].is_finite()).collect();
    let (first, last) = match (known.first(), known.last()) {
        (Some(&a), Some(&b)) => (angle_rad[a], angle_rad[b]),
        _ => {
            return Err(Error::invalid(
                "shaft angle",
                "unknown",
                "no sample has an angle",
            ));
        }
    };
    let start = (first / two_pi).ceil() * two_pi;
    let windows = ((last - start) / window).floor().max(0.0) as usize;
    let frequencies_hz: Vec<f64> = (0..points)
        .map(|i| max_frequency_hz * i as f64 / (points - 1) as f64)
        .collect();
    let mut speeds_rpm = Vec::new();
    let mut amplitudes = Vec::new();
    for w in 0..windows {
        let (a0, a1) = (start + w as f64 * window, start + (w + 1) as f64 * window);
        let idx: Vec<usize> = known
            .iter()
            .copied()
            .filter(|&i| angle_rad[i] >= a0 && angle_rad[i] < a1)
            .collect();
        if idx.len() < 8 {
            continue;
        }
        let (i0, i1) = (idx[0], idx[idx.len() - 1]);
        let slice: Vec<f64> = idx.iter().map(|&i| samples_m[i]).collect();
        let spectrum = crate::signal::amplitude_spectrum(&slice, dt)?;
        let f = &spectrum.frequencies_hz;
        let row = frequencies_hz
            .iter()
            .map(|&x| {
                let k = f.partition_point(|v| *v < x);
                if k == 0 {
                    spectrum.amplitudes[0]
                } else if k >= f.len() {
                    0.0
                } else {
                    let t = (x - f[k - 1]) / (f[k] - f[k - 1]);
                    spectrum.amplitudes[k - 1] * (1.0 - t) + spectrum.amplitudes[k] * t
                }
            })
            .collect();
        speeds_rpm.push(rpm_of_rad_s(
            (angle_rad[i1] - angle_rad[i0]) / (time_s[i1] - time_s[i0]),
        ));
        amplitudes.push(row);
    }
    if amplitudes.is_empty() {
        return Err(Error::invalid(
            "cascade",
            format!("{revolutions} revolutions per window"),
            "the record holds no such window",
        ));
    }
    Ok(Cascade {
        speeds_rpm,
        frequencies_hz,
        amplitudes,
    })
}

/// The channel a column name stands for: `<sensor>_v_m` or `<sensor>_w_m` (the displacement
/// columns of `simulate --csv`).
pub fn channel_of_column(name: &str) -> Option<(String, Direction)> {
    let n = name.trim();
    for (suffix, d) in [("_v_m", Direction::V), ("_w_m", Direction::W)] {
        if let Some(sensor) = n.strip_suffix(suffix)
            && !sensor.is_empty()
        {
            return Some((sensor.to_string(), d));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1X whose amplitude grows linearly with the shaft angle (a run-up's vector, nothing
    /// else): the constant envelope leaks it into 2X and 3X by a fraction of its change per
    /// window, as the integral in the module docs says; the linear envelope reports 2X and 3X
    /// zero (to rounding), the 1X at each window's centre exactly, and its change across the
    /// window as `change_m`. (The constant fit's 1X is off too, by the same kind of integral.)
    #[test]
    fn a_changing_1x_leaks_only_without_the_linear_envelope() {
        let dt = 2e-4;
        let w = 200.0;
        let t: Vec<f64> = (0..20000).map(|i| i as f64 * dt).collect();
        let angle: Vec<f64> = t.iter().map(|t| w * t).collect();
        let growth = 1e-7; // m per radian of shaft angle
        let amplitude = |a: f64| 1e-5 + growth * a;
        let samples: Vec<f64> = angle
            .iter()
            .map(|a| amplitude(*a) * (a + 0.3).cos())
            .collect();
        let channels = vec![Channel {
            sensor: "disk1".into(),
            direction: Direction::V,
            samples_m: samples,
        }];
        let window = 4.0 * std::f64::consts::TAU;
        for (envelope, leaks) in [(Envelope::Constant, true), (Envelope::Linear, false)] {
            let options = TrackingOptions {
                revolutions: 4,
                max_order: 3,
                envelope,
            };
            let tracks = track(&t, &angle, &channels, &options, Vec::new(), "ramp").unwrap();
            let change = growth * window;
            for (i, p) in tracks.points.iter().enumerate() {
                let centre = (i / 3) as f64 * window + 0.5 * window;
                match p.order {
                    1 if envelope == Envelope::Linear => {
                        let e = (p.amplitude_m - amplitude(centre)).abs();
                        assert!(e < 1e-9 * amplitude(centre), "1X: {e:e}");
                        assert!((p.change_m - change).abs() < 1e-9 * change, "{p:?}");
                    }
                    1 => {}
                    _ => {
                        // ∫φ cos φ sin kφ over 4 turns against the fit's normalisation
                        if leaks {
                            assert!(p.amplitude_m > 0.02 * change, "{p:?}");
                        } else {
                            assert!(p.amplitude_m < 1e-9 * change, "{p:?}");
                        }
                    }
                }
            }
        }
    }

    /// Signals made of known orders on a run-up (angle from a constant acceleration), sampled
    /// at 2 kHz: every vector is recovered to 1e-9 of the largest from the recorded or integrated angle,
    /// and to 1e-6 from keyphasor pulses (the Hermite curve between them).
    #[test]
    fn known_orders_are_recovered() {
        let dt = 5e-4;
        let (w0, alpha) = (100.0, 40.0);
        let t: Vec<f64> = (0..8000).map(|i| i as f64 * dt).collect();
        let angle: Vec<f64> = t.iter().map(|t| w0 * t + 0.5 * alpha * t * t).collect();
        let speed: Vec<f64> = t.iter().map(|t| w0 + alpha * t).collect();
        let truth = [(1usize, 2e-6, 0.4), (2, 5e-7, -2.0), (3, 1e-7, 2.9)];
        let samples: Vec<f64> = angle
            .iter()
            .map(|a| {
                3e-5 + truth
                    .iter()
                    .map(|(k, amp, ph)| amp * (*k as f64 * a + ph).cos())
                    .sum::<f64>()
            })
            .collect();
        // a keyphasor whose rising crossing of its mid level is the mark (a smooth once-per-turn
        // signal, so that the crossing's linear interpolation between samples is nearly exact)
        let pulse: Vec<f64> = angle.iter().map(|a| a.sin()).collect();
        let channels = vec![Channel {
            sensor: "disk1".into(),
            direction: Direction::V,
            samples_m: samples,
        }];
        let options = TrackingOptions {
            revolutions: 2,
            max_order: 4,
            ..TrackingOptions::default()
        };
        let from_pulses = angle_from_keyphasor(&t, &pulse).unwrap();
        for (how, a, tol) in [
            ("angle", angle.clone(), 1e-9),
            ("speed", angle_from_speed(&t, &speed), 1e-9),
            ("keyphasor", from_pulses, 1e-6),
        ] {
            let tracks = track(&t, &a, &channels, &options, Vec::new(), how).unwrap();
            assert!(tracks.points.len() > 40);
            for p in &tracks.points {
                let expect = truth.iter().find(|(k, _, _)| *k as u32 == p.order);
                let (amp, ph) = expect.map_or((0.0, 0.0), |(_, a, p)| (*a, *p));
                let x = p.vector();
                let e = faer::c64::new(amp * ph.cos(), amp * ph.sin());
                assert!(
                    (x - e).norm() <= tol * 2e-6,
                    "{how}: order {} at {} rpm: {x} vs {e}",
                    p.order,
                    p.speed_rpm
                );
            }
        }
    }

    #[test]
    fn noise_estimate_matches_the_true_spread() {
        // white noise of σ on a 1X signal at constant speed; the spread of the fitted vector
        // parts over many windows against the reported std (within 20 %)
        let dt = 1e-3;
        let n = 200_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let angle: Vec<f64> = t.iter().map(|t| 60.0 * t).collect();
        let sigma = 1e-7;
        // a reproducible Gaussian stream (Box–Muller on a linear congruential generator)
        let mut state: u64 = 12345;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let samples: Vec<f64> = angle
            .iter()
            .map(|a| {
                let g = (-2.0 * uniform().ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos();
                1e-6 * a.cos() + sigma * g
            })
            .collect();
        let channels = vec![Channel {
            sensor: "s".into(),
            direction: Direction::W,
            samples_m: samples,
        }];
        let options = TrackingOptions {
            revolutions: 4,
            max_order: 3,
            ..TrackingOptions::default()
        };
        let tracks = track(&t, &angle, &channels, &options, Vec::new(), "noise").unwrap();
        let ones: Vec<_> = tracks.points.iter().filter(|p| p.order == 1).collect();
        let mean_re = ones.iter().map(|p| p.vector().re).sum::<f64>() / ones.len() as f64;
        let spread = (ones
            .iter()
            .map(|p| (p.vector().re - mean_re).powi(2))
            .sum::<f64>()
            / (ones.len() - 1) as f64)
            .sqrt();
        let reported = ones.iter().map(|p| p.std_m).sum::<f64>() / ones.len() as f64;
        assert!(ones.len() > 400);
        assert!(
            (reported / spread - 1.0).abs() < 0.2,
            "reported {reported:e}, spread {spread:e}"
        );
    }

    /// A 2X tone on a run-up shows in the cascade at twice each window's speed.
    #[test]
    fn cascade_puts_an_order_at_its_frequency() {
        let dt = 5e-4;
        let t: Vec<f64> = (0..40000).map(|i| i as f64 * dt).collect();
        let angle: Vec<f64> = t.iter().map(|t| 100.0 * t + 10.0 * t * t).collect();
        let x: Vec<f64> = angle.iter().map(|a| (2.0 * a).cos()).collect();
        let c = cascade(&t, &angle, &x, 16, 401, 200.0).unwrap();
        assert!(c.speeds_rpm.len() > 10);
        for (rpm, row) in c.speeds_rpm.iter().zip(&c.amplitudes) {
            let (k, _) = row
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap();
            let expect = 2.0 * rpm / 60.0;
            // the speed changes within a window: the peak is within the band it sweeps
            assert!(
                (c.frequencies_hz[k] - expect).abs() < 4.0,
                "{rpm}: {} vs {expect}",
                c.frequencies_hz[k]
            );
        }
        assert!(cascade(&t, &angle, &x, 0, 401, 200.0).is_err());
    }

    #[test]
    fn bad_records_are_refused() {
        let t: Vec<f64> = (0..100).map(|i| i as f64 * 1e-3).collect();
        let ch = vec![Channel {
            sensor: "s".into(),
            direction: Direction::V,
            samples_m: vec![0.0; 100],
        }];
        let slow: Vec<f64> = t.iter().map(|t| 10.0 * t).collect();
        // under one revolution
        assert!(track(&t, &slow, &ch, &TrackingOptions::default(), vec![], "x").is_err());
        // too few samples per revolution for 5X
        let fast: Vec<f64> = t.iter().map(|t| 3000.0 * t).collect();
        let e = track(&t, &fast, &ch, &TrackingOptions::default(), vec![], "x").unwrap_err();
        assert!(e.to_string().contains("samples per revolution"), "{e}");
        let back: Vec<f64> = t.iter().map(|t| -100.0 * t).collect();
        assert!(track(&t, &back, &ch, &TrackingOptions::default(), vec![], "x").is_err());
        assert!(angle_from_keyphasor(&t, &[1.0; 100]).is_err());
        assert_eq!(
            channel_of_column("bearing2_w_m"),
            Some(("bearing2".into(), Direction::W))
        );
        assert_eq!(channel_of_column("disk1_vdot_m_s"), None);
    }
}
