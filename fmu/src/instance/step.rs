//! `doStep`: one communication step of the simulator with the inputs held or ramped over it;
//! a step that cannot be completed leaves the state of its start (`fmi2Discard`).

use rotorcrack::analysis::transient::SpeedSegment;

use crate::calling_sequence::Mode;
use crate::instance::Instance;
use crate::status::{CallResult, Failure, shown};

/// Start-time tolerance of `fmi2DoStep` and stop-time overshoot allowance (relative).
const TIME_TOLERANCE: f64 = 1e-9;

impl Instance {
    /// `fmi2DoStep` from `t_s` over `h_s`.
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> CallResult {
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(self.fail(format!(
                "communicationStepSize {} must be positive and finite",
                shown(h_s)
            )));
        }
        let tol = TIME_TOLERANCE * self.time_s.abs().max(1.0);
        if !t_s.is_finite() || (t_s - self.time_s).abs() > tol {
            return Err(self.fail(format!(
                "currentCommunicationPoint {t_s} is not the end of the last step ({})",
                self.time_s
            )));
        }
        if let Some(stop) = self.stop_time_s
            && t_s + h_s > stop + TIME_TOLERANCE * stop.abs().max(1.0)
        {
            return Err(self.fail(format!(
                "the step to {} goes past stopTime {stop}",
                t_s + h_s
            )));
        }
        let inputs = self.inputs;
        let segment = SpeedSegment {
            start_rad_s: inputs.speed_rad_s.value,
            acceleration_rad_s2: inputs.speed_rad_s.rate,
        };
        let force = inputs.disk_force_n.map(|f| f.value);
        let force_rate = inputs.disk_force_n.map(|f| f.rate);
        let max_step = self.params.max_internal_step_s;
        let m = self.model.as_mut().expect("built at initialisation");
        let count = m.sim.rotor().bearing_nodes.len().min(2);
        let bearing = &inputs.bearing_force_n;
        let mut forces: Vec<[f64; 2]> = (0..count)
            .map(|i| [bearing[2 * i].value, bearing[2 * i + 1].value])
            .collect();
        let mut rates: Vec<[f64; 2]> = (0..count)
            .map(|i| [bearing[2 * i].rate, bearing[2 * i + 1].rate])
            .collect();
        forces.resize(m.sim.rotor().bearing_nodes.len(), [0.0; 2]);
        rates.resize(forces.len(), [0.0; 2]);
        if let Err(e) = m.sim.set_bearing_forces(&forces, &rates) {
            return Err(self.fail(format!("external bearing forces: {e}")));
        }
        if let Err(e) = m.sim.set_probe_moment(
            inputs.disk_moment_n_m.map(|m| m.value),
            inputs.disk_moment_n_m.map(|m| m.rate),
        ) {
            return Err(self.fail(format!("disk moment: {e}")));
        }
        let before = m.sim.state().clone();
        let advanced = if self.params.torque_driven {
            let inertia = m.sim.polar_inertia_kg_m2() + self.params.added_inertia_kg_m2;
            m.sim.advance_torque(
                h_s,
                max_step,
                inertia,
                inputs.drive_torque_n_m.pair(),
                (force, force_rate),
            )
        } else {
            m.sim
                .advance_ramp(h_s, max_step, segment, force, force_rate)
        };
        if let Err(e) = advanced {
            // the step could not be completed: back to its start, so that the master can
            // retry with a shorter step or restore a saved state (fmi2Discard, stepFailed)
            return match m.sim.set_state(before) {
                Ok(()) => {
                    self.mode = Mode::StepFailed;
                    Err(Failure::discard(format!(
                        "the step from t = {t_s} s over {h_s} s could not be completed ({e}); \
                         the state is that of t = {t_s} s"
                    )))
                }
                Err(restore) => Err(self.fail(format!(
                    "step from t = {t_s} s failed: {e}; the state could not be restored: {restore}"
                ))),
            };
        }
        // the inputs are continuous: after a ramp each holds the value reached
        let speed_reached_rad_s = m.sim.state().speed_rad_s;
        self.inputs
            .advance(h_s, speed_reached_rad_s, self.params.torque_driven);
        self.time_s = t_s + h_s;
        Ok(())
    }
}
