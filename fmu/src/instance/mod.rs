//! One FMU instance in safe Rust: the FMI state machine, parameters and inputs by value
//! reference, the model built from them, stepping, and FMU states. The C entry points in
//! [`crate::ffi`] only translate pointers and statuses to and from this.
//!
//! Rooms: this file holds the instance and its life cycle (instantiate, experiment,
//! initialisation, terminate, reset); [`parameters`] the fixed parameters, [`inputs`] the Real
//! inputs with their rates, [`model`] the model built from them, [`access`] the getters and
//! setters by value reference, [`step`] `doStep`, [`snapshot`] FMU states.

use std::path::PathBuf;

use crate::calling_sequence::{Abi, Call, Mode};
use crate::status::{CallResult, Failure, LogLine, Status, shown};

pub mod access;
pub mod inputs;
pub mod model;
pub mod parameters;
pub mod snapshot;
pub mod step;

use inputs::Inputs;
use model::Model;
use parameters::Parameters;

/// One FMU instance.
#[derive(Debug)]
pub struct Instance {
    /// Instance name given by the master.
    pub name: String,
    resources: Option<PathBuf>,
    mode: Mode,
    params: Parameters,
    inputs: Inputs,
    model: Option<Model>,
    time_s: f64,
    stop_time_s: Option<f64>,
    /// Messages for the master's logger, collected during a call.
    pub log: Vec<LogLine>,
    /// The FMI version the instance answers as (names in messages).
    pub abi: Abi,
}

impl Instance {
    /// A new instance in the Instantiated mode, answering as `abi`; `resources` is the
    /// unpacked `resources/` folder.
    pub fn new(name: &str, resources: Option<PathBuf>, abi: Abi) -> Self {
        Self {
            name: name.to_string(),
            resources,
            mode: Mode::Instantiated,
            params: Parameters::default(),
            inputs: Inputs::default(),
            model: None,
            time_s: 0.0,
            stop_time_s: None,
            log: Vec::new(),
            abi,
        }
    }

    /// Current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Enter the error mode with `message` (every later call but reset, free and a state
    /// restore is refused with it).
    pub fn fail(&mut self, message: impl Into<String>) -> Failure {
        self.mode = Mode::Error;
        Failure::error(message)
    }

    /// Check `call`, made as the entry point `name`, against the calling-sequence table
    /// ([`crate::calling_sequence`]); a refused call
    /// puts the instance into the error state, as the standard's reference implementation does.
    pub fn check(&mut self, call: Call, name: &str) -> CallResult {
        if call.allowed_in(self.mode) {
            return Ok(());
        }
        let why = call.refusal(self.mode, self.abi, name);
        if self.mode == Mode::Fatal {
            return Err(Failure {
                status: Status::Fatal,
                message: why,
            });
        }
        Err(self.fail(why))
    }

    /// Enter the fatal state after an internal error: every later call but free is refused.
    pub fn fatal(&mut self) {
        self.mode = Mode::Fatal;
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start_s: f64, stop_s: Option<f64>) -> CallResult {
        if !start_s.is_finite() {
            return Err(self.fail(format!("startTime {} is not finite", shown(start_s))));
        }
        if let Some(stop) = stop_s
            && !(stop.is_finite() && stop >= start_s)
        {
            return Err(self.fail(format!(
                "stopTime {} must be finite and not before startTime {}",
                shown(stop),
                shown(start_s)
            )));
        }
        self.time_s = start_s;
        self.stop_time_s = stop_s;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> CallResult {
        self.mode = Mode::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: builds the model (parameters are fixed from here on).
    pub fn exit_initialization(&mut self) -> CallResult {
        self.ensure_model()?;
        self.mode = Mode::StepComplete;
        self.log.push((
            Status::Ok,
            "logEvents",
            format!(
                "{}: initialised with {} free DOFs",
                self.name,
                self.model.as_ref().map_or(0, |m| m.sim.rotor().dof_count())
            ),
        ));
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> CallResult {
        self.mode = Mode::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to Instantiated with the start values.
    pub fn reset(&mut self) {
        let name = std::mem::take(&mut self.name);
        let resources = self.resources.take();
        *self = Self::new(&name, resources, self.abi);
    }

    /// Build (or rebuild after a parameter change) the model.
    fn ensure_model(&mut self) -> CallResult {
        if self
            .model
            .as_ref()
            .is_some_and(|m| m.built_from == self.params)
        {
            return Ok(());
        }
        match Model::build(
            &self.params,
            self.resources.as_deref(),
            self.inputs.speed_rad_s.value,
            &mut self.log,
        ) {
            Ok(m) => {
                self.model = Some(m);
                Ok(())
            }
            Err(e) => Err(self.fail(e.to_string())),
        }
    }

    /// Communication time \[s\].
    pub fn time_s(&self) -> f64 {
        self.time_s
    }
}
