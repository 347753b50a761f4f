//! Getters and setters by value reference: the variable table's kinds, causalities and
//! bounds checked, then the parameter or input set, or the output read.

use rotorcrack::analysis::transient::Outputs;

use crate::calling_sequence::{Abi, Mode};
use crate::instance::Instance;
use crate::instance::parameters::start_real;
use crate::status::{CallResult, shown};
use crate::variables::{self, Causality, Kind, vr};

impl Instance {
    fn variable(&mut self, v: u32, kind: Kind) -> CallResult<&'static variables::Variable> {
        match variables::by_vr(v) {
            Some(var) if var.kind == kind => Ok(var),
            Some(var) => Err(self.fail(format!(
                "value reference {v} ({}) is not a {kind:?} variable",
                var.name
            ))),
            None => Err(self.fail(format!("no variable has value reference {v}"))),
        }
    }

    /// Whether `var` may be set now. A fixed parameter may be set after initialisation only
    /// to the value it has (`unchanged`): a no-op, which lets a master that restores a saved
    /// state right after instantiation and then applies its start values again (fmusim's
    /// `--initial-fmu-state-file`) go on; any other value is refused, since it could not take
    /// effect. Ok(false): nothing to do.
    fn check_settable(
        &mut self,
        var: &variables::Variable,
        unchanged: bool,
        current: impl FnOnce() -> String,
    ) -> CallResult<bool> {
        match var.causality {
            Causality::Output => {
                Err(self.fail(format!("{} is an output: it cannot be set", var.name)))
            }
            Causality::Parameter => {
                if matches!(self.mode, Mode::Instantiated | Mode::Initialization) {
                    Ok(true)
                } else if unchanged {
                    Ok(false)
                } else {
                    let (name, state) = (var.name, self.abi.mode_name(self.mode));
                    Err(self.fail(format!(
                        "{name} is a fixed parameter: it can only be set before the end of \
                         initialisation (the instance is in the {state} state, where it keeps \
                         its value {}: it can be set only to that)",
                        current()
                    )))
                }
            }
            // the calling-sequence table already allowed the setter in this state
            Causality::Input => Ok(true),
        }
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, v: u32, value: f64) -> CallResult {
        let var = self.variable(v, Kind::Real)?;
        let current = if var.causality == Causality::Parameter {
            self.read_real(v, &mut None)?
        } else {
            f64::NAN
        };
        if !self.check_settable(var, value == current, || shown(current))? {
            return Ok(());
        }
        if !value.is_finite() {
            return Err(self.fail(format!("{} = {}: must be finite", var.name, shown(value))));
        }
        let out_of = |lo: Option<f64>, hi: Option<f64>| {
            lo.is_some_and(|l| value < l) || hi.is_some_and(|h| value > h)
        };
        if out_of(var.min, var.max) {
            return Err(self.fail(format!(
                "{} = {} is outside [{}, {}]",
                var.name,
                shown(value),
                var.min.map_or("-inf".into(), shown),
                var.max.map_or("inf".into(), shown)
            )));
        }
        let p = &mut self.params;
        match v {
            vr::CRACK1_DEPTH => p.cracks[0].depth_ratio = value,
            vr::CRACK1_POSITION => p.cracks[0].position = value,
            vr::CRACK1_ORIENTATION => p.cracks[0].orientation_deg = value,
            vr::CRACK2_DEPTH => p.cracks[1].depth_ratio = value,
            vr::CRACK2_POSITION => p.cracks[1].position = value,
            vr::CRACK2_ORIENTATION => p.cracks[1].orientation_deg = value,
            vr::GRADIENT_INDEX => p.gradient_index = Some(value),
            vr::TEMPERATURE_RISE => p.temperature_rise_k = Some(value),
            vr::UNBALANCE => p.unbalance_kg_m = value,
            vr::DAMPING_RATIO => p.damping_ratio = value,
            vr::MAX_STEP => p.max_internal_step_s = value,
            vr::ADDED_INERTIA => p.added_inertia_kg_m2 = value,
            vr::REDUCED_MODES => {
                // a count: a fraction is refused, not rounded
                if value.fract() != 0.0 {
                    return Err(self.fail(format!(
                        "reduced_modes = {}: give a whole number of modes (0: the full model)",
                        shown(value)
                    )));
                }
                p.reduced_modes = value as usize;
            }
            _ if variables::probe_of_position(v).is_some() => {
                // −1 is the default place; other negative values mean nothing
                if value < 0.0 && value != variables::PROBE_DEFAULT {
                    return Err(self.fail(format!(
                        "{} = {}: give a fraction of the length in [0, 1], or -1 for the default place",
                        var.name,
                        shown(value)
                    )));
                }
                if let Some(k) = variables::probe_of_position(v) {
                    p.probe_positions[k] = value;
                }
            }
            vr::SPEED
                if p.torque_driven
                    && !matches!(self.mode, Mode::Instantiated | Mode::Initialization) =>
            {
                return Err(self.fail(format!(
                    "speed_rad_s = {}: with drive.torque_driven the speed is a state (set by \
                     drive_torque_n_m); speed_rad_s gives its start value only, before the end \
                     of initialisation",
                    shown(value)
                )));
            }
            _ => match self.inputs.by_vr_mut(v) {
                Some(input) => input.value = value,
                None => return Err(self.fail(format!("{} cannot be set", var.name))),
            },
        }
        Ok(())
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, v: u32, value: bool) -> CallResult {
        let var = self.variable(v, Kind::Boolean)?;
        let current = self.get_boolean(v)?;
        if !self.check_settable(var, value == current, || current.to_string())? {
            return Ok(());
        }
        match v {
            vr::GRAVITY => self.params.gravity = value,
            vr::START_AT_REST => self.params.start_at_rest = value,
            vr::BEARING1_EXTERNAL => self.params.external_bearings[0] = value,
            vr::BEARING2_EXTERNAL => self.params.external_bearings[1] = value,
            vr::TORQUE_DRIVEN => self.params.torque_driven = value,
            _ => return Err(self.fail(format!("{} cannot be set", var.name))),
        }
        Ok(())
    }

    /// `fmi2SetString`.
    pub fn set_string(&mut self, v: u32, value: &str) -> CallResult {
        let var = self.variable(v, Kind::String)?;
        let current = self.get_string(v)?;
        if !self.check_settable(var, value == current, || format!("{current:?}"))? {
            return Ok(());
        }
        self.params.model_file = value.to_string();
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: order 1 of any Real input (`speed_rad_s`,
    /// `disk.force_v_n`, `disk.force_w_n`) makes the following steps a ramp of it, until set
    /// again (the input then goes on from the value the ramp reached).
    pub fn set_input_derivative(&mut self, v: u32, order: i32, value: f64) -> CallResult {
        if self.inputs.by_vr(v).is_none() {
            return Err(self.fail(format!(
                "input derivatives are defined for the Real inputs only (vr {}–{}), not vr {v}",
                vr::SPEED,
                vr::DRIVE_TORQUE
            )));
        }
        if order != 1 {
            return Err(self.fail(format!(
                "input derivatives of order 1 are supported (a ramp over the step), not \
                 order {order} of vr {v}"
            )));
        }
        if !value.is_finite() {
            return Err(self.fail(format!(
                "input derivative {} of vr {v} must be finite",
                shown(value)
            )));
        }
        if let Some(input) = self.inputs.by_vr_mut(v) {
            input.rate = value;
        }
        Ok(())
    }

    /// `fmi2GetReal`: the outputs are evaluated once for the whole call.
    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        let mut outputs = None;
        for (v, x) in vrs.iter().zip(values.iter_mut()) {
            *x = if *v == vr::TIME && self.abi == Abi::Fmi3 {
                self.time_s
            } else {
                self.read_real(*v, &mut outputs)?
            };
        }
        Ok(())
    }

    /// One Real variable; `outputs` holds the model's outputs once they were needed.
    fn read_real(&mut self, v: u32, outputs: &mut Option<Outputs>) -> CallResult<f64> {
        let var = self.variable(v, Kind::Real)?;
        let p = &self.params;
        let param = match v {
            vr::CRACK1_DEPTH => Some(p.cracks[0].depth_ratio),
            vr::CRACK1_POSITION => Some(p.cracks[0].position),
            vr::CRACK1_ORIENTATION => Some(p.cracks[0].orientation_deg),
            vr::CRACK2_DEPTH => Some(p.cracks[1].depth_ratio),
            vr::CRACK2_POSITION => Some(p.cracks[1].position),
            vr::CRACK2_ORIENTATION => Some(p.cracks[1].orientation_deg),
            vr::GRADIENT_INDEX => Some(
                p.gradient_index
                    .or(self.model.as_ref().and_then(|m| m.material.0))
                    .unwrap_or(start_real(vr::GRADIENT_INDEX)),
            ),
            vr::TEMPERATURE_RISE => Some(
                p.temperature_rise_k
                    .or(self.model.as_ref().and_then(|m| m.material.1))
                    .unwrap_or(start_real(vr::TEMPERATURE_RISE)),
            ),
            vr::UNBALANCE => Some(p.unbalance_kg_m),
            vr::DAMPING_RATIO => Some(p.damping_ratio),
            vr::MAX_STEP => Some(p.max_internal_step_s),
            vr::ADDED_INERTIA => Some(p.added_inertia_kg_m2),
            vr::REDUCED_MODES => Some(p.reduced_modes as f64),
            _ if variables::probe_of_position(v).is_some() => {
                variables::probe_of_position(v).map(|k| p.probe_positions[k])
            }
            _ => self.inputs.by_vr(v).map(|input| input.value),
        };
        if let Some(x) = param {
            return Ok(x);
        }
        if self.mode == Mode::Instantiated {
            return Err(self.fail(format!(
                "{} is an output: it is available from initialisation mode on",
                var.name
            )));
        }
        if self.mode != Mode::Error {
            self.ensure_model()?;
        }
        let Some(m) = self.model.as_ref() else {
            return Err(self.fail(format!(
                "{}: there is no model (it failed to build)",
                var.name
            )));
        };
        let o = outputs.get_or_insert_with(|| m.sim.outputs());
        let bearing = |i: usize, k: usize| o.bearing_force_n.get(i).map_or(0.0, |f| f[k]);
        let opening = |i: usize| m.crack_index[i].map_or(0.0, |c| o.crack_opening[c]);
        let journal = |v: &[[f64; 2]], i: usize, k: usize| v.get(i).map_or(0.0, |q| q[k]);
        Ok(match v {
            vr::DISK_V => o.probe_displacement_m[0],
            vr::DISK_W => o.probe_displacement_m[1],
            vr::DISK_VDOT => o.probe_velocity_m_s[0],
            vr::DISK_WDOT => o.probe_velocity_m_s[1],
            vr::DISK_VDDOT => o.probe_acceleration_m_s2[0],
            vr::DISK_WDDOT => o.probe_acceleration_m_s2[1],
            vr::DISK_BETA => o.probe_tilt_rad[0],
            vr::DISK_GAMMA => o.probe_tilt_rad[1],
            vr::SPIN_SPEED => o.speed_rad_s,
            vr::SPIN_INERTIA => {
                let m = self.model.as_ref().expect("outputs need the model");
                m.sim.polar_inertia_kg_m2() + self.params.added_inertia_kg_m2
            }
            vr::BEARING1_FV => bearing(0, 0),
            vr::BEARING1_FW => bearing(0, 1),
            vr::BEARING2_FV => bearing(1, 0),
            vr::BEARING2_FW => bearing(1, 1),
            vr::ANGLE => o.angle_rad,
            vr::CRACK1_OPENING => opening(0),
            vr::CRACK2_OPENING => opening(1),
            vr::BEARING1_V => journal(&o.bearing_displacement_m, 0, 0),
            vr::BEARING1_W => journal(&o.bearing_displacement_m, 0, 1),
            vr::BEARING1_VDOT => journal(&o.bearing_velocity_m_s, 0, 0),
            vr::BEARING1_WDOT => journal(&o.bearing_velocity_m_s, 0, 1),
            vr::BEARING2_V => journal(&o.bearing_displacement_m, 1, 0),
            vr::BEARING2_W => journal(&o.bearing_displacement_m, 1, 1),
            vr::BEARING2_VDOT => journal(&o.bearing_velocity_m_s, 1, 0),
            vr::BEARING2_WDOT => journal(&o.bearing_velocity_m_s, 1, 1),
            _ if variables::probe_of_output(v).is_some() => {
                let (k, plane) = variables::probe_of_output(v).unwrap_or((0, 0));
                m.probes[k].displacement_m(&m.sim.free_displacement())[plane]
            }
            _ => return Err(self.fail(format!("{} cannot be read", var.name))),
        })
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, v: u32) -> CallResult<bool> {
        self.variable(v, Kind::Boolean)?;
        Ok(match v {
            vr::GRAVITY => self.params.gravity,
            vr::BEARING1_EXTERNAL => self.params.external_bearings[0],
            vr::BEARING2_EXTERNAL => self.params.external_bearings[1],
            vr::TORQUE_DRIVEN => self.params.torque_driven,
            _ => self.params.start_at_rest,
        })
    }

    /// `fmi2GetString`.
    pub fn get_string(&mut self, v: u32) -> CallResult<String> {
        self.variable(v, Kind::String)?;
        Ok(self.params.model_file.clone())
    }
}
