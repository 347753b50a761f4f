//! A whole time simulation in one call: constant speed or a linear ramp, fixed step, outputs
//! kept every `sample_every` steps. The step-by-step interface ([`Simulator`]) is what the FMU
//! drives; this is what `rotorcrack simulate` and library users call.

use serde::Serialize;

use super::{Outputs, SimulationOptions, Simulator, SpeedSegment};
use crate::analysis::{Progress, no_progress};
use crate::error::{Error, Result};
use crate::rotor::Rotor;

/// Most integration steps one call takes (a run of 10⁹ steps is a mistake in the step size).
pub const MAX_STEPS: f64 = 1e9;

/// Options of a recorded simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct TransientOptions {
    /// Loads, damping, initial state and the speed at t = 0.
    pub simulation: SimulationOptions,
    /// Speed at the end [rad/s]: equal to the initial speed for a constant-speed run, else a
    /// linear ramp between the two.
    pub final_speed_rad_s: f64,
    /// Simulated time \[s\] (> 0).
    pub duration_s: f64,
    /// Requested integration step \[s\] (> 0; rounded so that a whole number of steps fills the
    /// duration).
    pub step_s: f64,
    /// Keep every this many steps (≥ 1).
    pub sample_every: usize,
}

/// A recorded simulation.
#[derive(Debug, Clone, Serialize)]
pub struct TransientRun {
    /// The integration step used \[s\].
    pub step_s: f64,
    /// Steps taken.
    pub steps: usize,
    /// Angular acceleration of the ramp [rad/s²] (0: constant speed).
    pub acceleration_rad_s2: f64,
    /// The kept outputs, from t = 0.
    pub samples: Vec<Outputs>,
}

/// Simulate `rotor` as `options` say.
pub fn run(rotor: &Rotor, options: &TransientOptions) -> Result<TransientRun> {
    run_with_progress(rotor, options, &no_progress)
}

/// [`run`], reporting (steps done, steps planned) every thousand steps.
pub fn run_with_progress(
    rotor: &Rotor,
    options: &TransientOptions,
    progress: Progress,
) -> Result<TransientRun> {
    let o = options;
    if !(o.duration_s.is_finite() && o.duration_s > 0.0) {
        return Err(Error::invalid(
            "duration_s",
            o.duration_s,
            "must be finite and > 0",
        ));
    }
    if !(o.step_s.is_finite() && o.step_s > 0.0) {
        return Err(Error::invalid("step_s", o.step_s, "must be finite and > 0"));
    }
    if o.sample_every == 0 {
        return Err(Error::invalid("sample_every", 0, "must be at least 1"));
    }
    let (w0, w1) = (o.simulation.initial_speed_rad_s, o.final_speed_rad_s);
    for (name, w) in [("initial_speed_rad_s", w0), ("final_speed_rad_s", w1)] {
        if !(w.is_finite() && w >= 0.0) {
            return Err(Error::invalid(name, w, "speed must be finite and >= 0"));
        }
    }
    let steps = (o.duration_s / o.step_s).round();
    if steps > MAX_STEPS {
        return Err(Error::invalid(
            "step_s",
            o.step_s,
            format!("{steps:e} steps are too many"),
        ));
    }
    let steps = steps.max(1.0) as usize;
    let h = o.duration_s / steps as f64;
    let kept = steps / o.sample_every + 1;
    // every kept sample is an `Outputs` with its bearing and crack vectors (and the caller
    // usually copies it once more into signal columns)
    let per_sample = std::mem::size_of::<Outputs>() as f64
        + 16.0 * (rotor.bearing_nodes.len() + rotor.cracks.len()) as f64
        + 64.0;
    crate::memory::check(
        "sample_every",
        o.sample_every,
        &format!("keeping {kept} samples of {steps} steps"),
        per_sample * kept as f64,
    )?;
    let accel = (w1 - w0) / o.duration_s;
    let mut sim = Simulator::new(rotor, o.simulation.clone())?;
    let mut samples = Vec::with_capacity(kept);
    samples.push(sim.outputs());
    for k in 0..steps {
        let seg = SpeedSegment {
            start_rad_s: w0 + accel * (k as f64 * h),
            acceleration_rad_s2: accel,
        };
        sim.step(h, seg, [0.0, 0.0])?;
        if (k + 1) % o.sample_every == 0 {
            samples.push(sim.outputs());
        }
        if k % 1000 == 0 {
            progress(k, steps);
        }
    }
    progress(steps, steps);
    Ok(TransientRun {
        step_s: h,
        steps,
        acceleration_rad_s2: accel,
        samples,
    })
}
