//! Free decay at standstill: a short force pulse at the probe node, then the rotor rings down and
//! the probe's v and w are sampled — the synthetic counterpart of an impact (tap) test, whose
//! spectrum peaks are the natural frequencies.

use super::{InitialState, SimulationOptions, Simulator, SpeedSegment};
use crate::error::{Error, Result};
use crate::model::rotor::Rotor;
use crate::signal::{PeakOptions, SensorPeaks, find_peaks};

/// The test: pulse, record length and sampling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingDown {
    /// Rayleigh damping ratio of the two lowest modes.
    pub damping_ratio: f64,
    /// Force of the pulse at the probe node along Y and Z \[N\].
    pub pulse_n: [f64; 2],
    /// Duration of the pulse \[s\] (a whole number of steps).
    pub pulse_s: f64,
    /// Length of the record after the pulse \[s\].
    pub record_s: f64,
    /// Integration step \[s\].
    pub step_s: f64,
    /// Keep every this many steps.
    pub sample_every: usize,
}

impl Default for RingDown {
    /// 2 kN / 1.5 kN for 0.5 ms, 8 s at 2.5 kHz (0.125 Hz resolution), 0.02 % damping.
    fn default() -> Self {
        Self {
            damping_ratio: 0.0002,
            pulse_n: [2000.0, 1500.0],
            pulse_s: 5e-4,
            record_s: 8.0,
            step_s: 1e-4,
            sample_every: 4,
        }
    }
}

/// The sampled probe signals.
#[derive(Debug, Clone, PartialEq)]
pub struct RingDownSignals {
    /// Sample interval \[s\].
    pub sample_interval_s: f64,
    /// Probe displacement along Y \[m\].
    pub v_m: Vec<f64>,
    /// Probe displacement along Z \[m\].
    pub w_m: Vec<f64>,
}

impl RingDown {
    /// Run the test on `rotor` (gravity off, at rest, from rest).
    pub fn run(&self, rotor: &Rotor) -> Result<RingDownSignals> {
        let h = self.step_s;
        if !(h.is_finite() && h > 0.0) || self.sample_every == 0 {
            return Err(Error::invalid(
                "ring-down step",
                h,
                "needs a positive step and sample_every >= 1",
            ));
        }
        let pulse_steps = (self.pulse_s / h).round() as usize;
        let record_steps = (self.record_s / h).round();
        if !(1.0..=1e9).contains(&record_steps) {
            return Err(Error::invalid(
                "ring-down record",
                self.record_s,
                "must be at least one step and at most 1e9 steps",
            ));
        }
        let record_steps = record_steps as usize;
        let samples = record_steps / self.sample_every + 1;
        crate::memory::check(
            "ring-down record",
            self.record_s,
            "the samples",
            16.0 * samples as f64,
        )?;
        let mut sim = Simulator::new(
            rotor,
            SimulationOptions {
                gravity: false,
                unbalance: vec![],
                damping_ratio: self.damping_ratio,
                initial: InitialState::Rest,
                initial_speed_rad_s: 0.0,
                ..Default::default()
            },
        )?;
        let still = SpeedSegment::constant(0.0);
        for _ in 0..pulse_steps {
            sim.step(h, still, self.pulse_n)?;
        }
        let (mut v, mut w) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
        for k in 0..record_steps {
            sim.step(h, still, [0.0, 0.0])?;
            if k % self.sample_every == 0 {
                let o = sim.outputs();
                v.push(o.probe_displacement_m[0]);
                w.push(o.probe_displacement_m[1]);
            }
        }
        Ok(RingDownSignals {
            sample_interval_s: h * self.sample_every as f64,
            v_m: v,
            w_m: w,
        })
    }

    /// The resonance peaks of `signals` per sensor (`disk.v_m`, `disk.w_m`: the V and H planes)
    /// as (frequency \[Hz\], standard deviation \[Hz\]), each frequency corrected to the natural
    /// frequency behind it ([`RingDown::natural_frequency_hz`]) and its deviation scaled alike.
    pub fn sensor_peaks(
        &self,
        signals: &RingDownSignals,
        options: &PeakOptions,
    ) -> Result<SensorPeaks> {
        let mut out = Vec::new();
        for (name, signal) in [("disk.v_m", &signals.v_m), ("disk.w_m", &signals.w_m)] {
            let (_, peaks) = find_peaks(signal, signals.sample_interval_s, options)?;
            let peaks = peaks
                .iter()
                .map(|p| {
                    let f = self.natural_frequency_hz(p.frequency_hz);
                    (f, p.std_hz * f / p.frequency_hz)
                })
                .collect();
            out.push((name.to_string(), peaks));
        }
        Ok(out)
    }

    /// The natural frequency \[Hz\] behind a peak of this test's signals at `peak_hz`: average
    /// acceleration rings at (2/h)·atan(ωh/2) instead of ω, so ω = (2/h)·tan(ω_peak h/2). A real
    /// measurement has no such error; synthetic signals must have it taken out.
    pub fn natural_frequency_hz(&self, peak_hz: f64) -> f64 {
        let tau = std::f64::consts::TAU;
        let h = self.step_s;
        (2.0 / h) * (tau * peak_hz * h / 2.0).tan() / tau
    }
}
