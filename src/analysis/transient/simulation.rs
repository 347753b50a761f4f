//! A whole time simulation in one call: constant speed or a linear ramp, fixed step, outputs
//! kept every `sample_every` steps. The step-by-step interface ([`Simulator`]) is what the FMU
//! drives; this is what `rotorcrack simulate` and library users call.

use serde::Serialize;

use super::{Outputs, SimulationOptions, Simulator, SpeedSegment};
use crate::analysis::{Progress, no_progress};
use crate::error::{Error, Result};
use crate::model::rotor::Rotor;

/// What a recorded run takes when a face (`rotorcrack simulate`, the Python package's
/// `Rotor.simulate`) leaves a value out: [`RunDefaults::RUN`] for a run, [`RunDefaults::TAP`]
/// for a tap test. The faces take them from here and leave the checks to [`run`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunDefaults {
    /// Simulated time \[s\].
    pub duration_s: f64,
    /// Integration step \[s\].
    pub step_s: f64,
    /// Steps per kept sample.
    pub sample_every: usize,
    /// Unbalance at "the disk" \[kg m\].
    pub unbalance_kg_m: f64,
    /// Spin speed of a constant-speed run \[rpm\].
    pub speed_rpm: f64,
}

impl RunDefaults {
    /// A run: one second at 10 kHz, every step kept, 1e-4 kg m of unbalance, 3000 rpm.
    pub const RUN: Self = Self {
        duration_s: 1.0,
        step_s: 1e-4,
        sample_every: 1,
        unbalance_kg_m: 1e-4,
        speed_rpm: 3000.0,
    };

    /// A tap test: a longer decay, a step of 2e-5 s (Newmark's period error below 1e-4 up to
    /// 300 Hz), every tenth step kept, no unbalance, at rest.
    pub const TAP: Self = Self {
        duration_s: 4.0,
        step_s: 2e-5,
        sample_every: 10,
        unbalance_kg_m: 0.0,
        speed_rpm: 0.0,
    };

    /// The defaults of a tap test (`tap`) or of a run.
    pub fn of(tap: bool) -> Self {
        if tap { Self::TAP } else { Self::RUN }
    }
}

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
    /// A hammer blow from t = 0 (a tap test), if any. A tap on a time-invariant run (at rest,
    /// or at a constant speed without cracks; no unbalance) is propagated exactly
    /// ([`super::time_invariant`]), with samples every `step_s × sample_every`.
    pub impulse: Option<Impulse>,
}

/// A hammer blow at a mesh node: a half-sine force pulse $F(t) = \frac{\pi J}{2\tau}\sin(\pi t/\tau)$
/// of total impulse J over τ, as a real hammer tip gives (its spectrum falls off above about
/// 1.5/τ, so the mesh's highest modes, which an ideal blow would ring as hard as the lowest and
/// a sampled record would alias, stay quiet). Newmark runs apply it as ideal impulses
/// ([`Simulator::apply_impulse`]) at the steps' ends, each step's momentum split half and half
/// between its two ends, so the total is exactly J and the timing second-order; the exact
/// propagation plays it as a forcing. τ = 0 is one ideal impulse at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impulse {
    /// Mesh node (0-based).
    pub node: usize,
    /// Impulse along Y and Z \[N s\].
    pub impulse_n_s: [f64; 2],
    /// Duration τ of the pulse \[s\] (≥ 0).
    pub duration_s: f64,
}

impl Impulse {
    /// A tap test's blow on `rotor`: at `position` (a fraction of the length; `None`: "the
    /// disk", [`crate::analysis::stations::reference_node`]), of `impulse_n_s` in the direction
    /// `direction_deg` from +Y towards +Z, as a half-sine pulse of `duration_s` within a run of
    /// `run_duration_s`. Errors name the arguments (`tap_position`, …).
    pub fn tap(
        rotor: &Rotor,
        position: Option<f64>,
        impulse_n_s: f64,
        duration_s: f64,
        direction_deg: f64,
        run_duration_s: f64,
    ) -> Result<Self> {
        let node = match position {
            None => crate::analysis::stations::reference_node(rotor),
            Some(p) if p.is_finite() && (0.0..=1.0).contains(&p) => {
                crate::model::mesh::nearest_node(&rotor.nodes_m, p * rotor.definition.length_m)
            }
            Some(p) => {
                return Err(Error::invalid(
                    "tap_position",
                    p,
                    "a fraction of the length in [0, 1]",
                ));
            }
        };
        for (name, v) in [
            ("tap_impulse_n_s", impulse_n_s),
            ("tap_direction_deg", direction_deg),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(name, v, "must be finite"));
            }
        }
        if !(duration_s.is_finite() && (0.0..=run_duration_s).contains(&duration_s)) {
            return Err(Error::invalid(
                "tap_duration_s",
                duration_s,
                "must lie in [0, the run's duration]",
            ));
        }
        let (s, c) = direction_deg.to_radians().sin_cos();
        Ok(Self {
            node,
            impulse_n_s: [impulse_n_s * c, impulse_n_s * s],
            duration_s,
        })
    }

    /// Fraction of the impulse delivered between `t0_s` and `t1_s`.
    fn share(&self, t0_s: f64, t1_s: f64) -> f64 {
        let tau = self.duration_s;
        if tau <= 0.0 {
            return if t0_s <= 0.0 && t1_s > 0.0 { 1.0 } else { 0.0 };
        }
        let c = |t: f64| (std::f64::consts::PI * t.clamp(0.0, tau) / tau).cos();
        0.5 * (c(t0_s) - c(t1_s))
    }
}

/// How a run was integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Propagation {
    /// Newmark's average acceleration with the fixed step `step_s` (period error ≈ (ωh)²/12).
    Newmark,
    /// The exact propagator of a time-invariant run ([`super::time_invariant`]), one step per sample.
    MatrixExponential,
}

/// A recorded simulation.
#[derive(Debug, Clone, Serialize)]
pub struct TransientRun {
    /// How the run was integrated.
    pub method: Propagation,
    /// The integration step used \[s\] (the sample interval for the exact propagation).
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
    if !(o.step_s.is_finite() && o.step_s > 0.0 && o.step_s <= o.duration_s) {
        return Err(Error::invalid(
            "step_s",
            o.step_s,
            "must be finite, > 0 and no longer than the simulated time",
        ));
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
    if let Some(i) = o.impulse
        && !(i.duration_s.is_finite() && i.duration_s >= 0.0 && i.duration_s <= o.duration_s)
    {
        return Err(Error::invalid(
            "impulse duration_s",
            i.duration_s,
            "must lie in [0, the simulated time]",
        ));
    }
    let mut sim = Simulator::new(rotor, o.simulation.clone())?;
    if o.impulse.is_some() && super::time_invariant::is_time_invariant(rotor, o) {
        // a tap on a time-invariant rotor: exact samples, no integrator error
        let interval = h * o.sample_every as f64;
        let count = steps / o.sample_every + 1;
        let samples = super::time_invariant::run(&mut sim, o, interval, count, progress)?;
        progress(count, count);
        return Ok(TransientRun {
            method: Propagation::MatrixExponential,
            step_s: interval,
            steps: count - 1,
            acceleration_rad_s2: 0.0,
            samples,
        });
    }
    let mut samples = Vec::with_capacity(kept);
    samples.push(sim.outputs());
    if accel == 0.0 && o.impulse.is_none() && sim.reduction().is_some() {
        // a reduced model at a held speed: the same Newmark steps in modal coordinates, in
        // runs of a thousand steps between progress reports
        let mut done = 0;
        while done < steps {
            let run = (steps - done).min(1000 * o.sample_every);
            sim.run_held(h, run, w0, [0.0, 0.0], o.sample_every, |out| {
                samples.push(out);
                Ok(())
            })?;
            done += run;
            progress(done, steps);
        }
        return Ok(TransientRun {
            method: Propagation::Newmark,
            step_s: h,
            steps,
            acceleration_rad_s2: 0.0,
            samples,
        });
    }
    for k in 0..steps {
        if let Some(i) = o.impulse {
            // each step's momentum half at its start, half at its end (second order in h;
            // all at the start would shift the pulse by h/2)
            let share = if i.duration_s == 0.0 {
                i.share(k as f64 * h, (k + 1) as f64 * h)
            } else {
                let half = |k: f64| 0.5 * i.share(k * h, (k + 1.0) * h);
                half(k as f64) + if k > 0 { half(k as f64 - 1.0) } else { 0.0 }
            };
            if share != 0.0 {
                sim.apply_impulse(i.node, i.impulse_n_s.map(|j| j * share))?;
            }
        }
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
        method: Propagation::Newmark,
        step_s: h,
        steps,
        acceleration_rad_s2: accel,
        samples,
    })
}
