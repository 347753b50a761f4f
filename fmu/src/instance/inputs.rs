//! The Real inputs of an instance, each a value with the rate at which it ramps over a step
//! (`fmi2SetRealInputDerivatives`; 0: held).

use serde::{Deserialize, Serialize};

use crate::variables::vr;

/// One Real input: its value and its first time derivative.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Input {
    /// The value at the current communication point (SI unit of the variable).
    pub value: f64,
    /// Its rate over the following steps (unit per second; 0: held).
    pub rate: f64,
}

impl Input {
    /// The value and the rate as a pair, as the simulator takes them.
    pub fn pair(self) -> [f64; 2] {
        [self.value, self.rate]
    }

    /// Advance the value along its rate over `h_s`: an input is continuous, so after a ramp it
    /// holds the value reached.
    fn advance(&mut self, h_s: f64) {
        if self.rate != 0.0 {
            self.value += self.rate * h_s;
        }
    }
}

/// Every Real input of the FMU.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// `speed_rad_s` [rad/s] (with drive.torque_driven: the start value of the spin speed).
    pub speed_rad_s: Input,
    /// `disk.force_v_n`, `disk.force_w_n` \[N\].
    pub disk_force_n: [Input; 2],
    /// External bearing forces: bearing 1 v, w, bearing 2 v, w \[N\].
    pub bearing_force_n: [Input; 4],
    /// Disk moments about Y and Z \[N m\].
    pub disk_moment_n_m: [Input; 2],
    /// `drive_torque_n_m` \[N m\].
    pub drive_torque_n_m: Input,
}

impl Inputs {
    /// The input with value reference `v`, if `v` is a Real input.
    pub fn by_vr(&self, v: u32) -> Option<Input> {
        // one table of value references, in `by_vr_mut`, read through a copy (32 × f64)
        let mut copy = *self;
        copy.by_vr_mut(v).copied()
    }

    /// The input with value reference `v`, to change, if `v` is a Real input.
    pub fn by_vr_mut(&mut self, v: u32) -> Option<&mut Input> {
        Some(match v {
            vr::SPEED => &mut self.speed_rad_s,
            vr::FORCE_V => &mut self.disk_force_n[0],
            vr::FORCE_W => &mut self.disk_force_n[1],
            vr::BEARING1_EXT_FV => &mut self.bearing_force_n[0],
            vr::BEARING1_EXT_FW => &mut self.bearing_force_n[1],
            vr::BEARING2_EXT_FV => &mut self.bearing_force_n[2],
            vr::BEARING2_EXT_FW => &mut self.bearing_force_n[3],
            vr::DISK_MOMENT_Y => &mut self.disk_moment_n_m[0],
            vr::DISK_MOMENT_Z => &mut self.disk_moment_n_m[1],
            vr::DRIVE_TORQUE => &mut self.drive_torque_n_m,
            _ => return None,
        })
    }

    /// After a step of `h_s`: every input but the speed goes on along its rate; the speed takes
    /// `speed_reached_rad_s`, the simulator's speed at the step's end, when it was ramped (a
    /// torque-driven speed is a state, not an input, and is left alone).
    pub fn advance(&mut self, h_s: f64, speed_reached_rad_s: f64, torque_driven: bool) {
        if self.speed_rad_s.rate != 0.0 && !torque_driven {
            self.speed_rad_s.value = speed_reached_rad_s;
        }
        self.drive_torque_n_m.advance(h_s);
        for input in self
            .disk_force_n
            .iter_mut()
            .chain(&mut self.bearing_force_n)
            .chain(&mut self.disk_moment_n_m)
        {
            input.advance(h_s);
        }
    }
}
