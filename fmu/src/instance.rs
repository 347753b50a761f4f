//! One FMU instance in safe Rust: the FMI 2.0 state machine, parameters and inputs by value
//! reference, the model built from them, stepping, and FMU states. The C entry points in
//! [`crate::ffi`] only translate pointers and statuses to and from this.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use rotorcrack::analysis::stations::{self, Probe};
use rotorcrack::analysis::transient::{
    InitialState, Outputs, SimulationOptions, Simulator, SpeedSegment, State,
};
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;

use crate::calls::{Abi, Call};
use crate::variables::{self, Causality, Kind, Start, vr};

/// FMI 2.0 status codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// `fmi2OK`.
    Ok = 0,
    /// `fmi2Warning`.
    Warning = 1,
    /// `fmi2Discard`.
    Discard = 2,
    /// `fmi2Error`.
    Error = 3,
    /// `fmi2Fatal`.
    Fatal = 4,
}

/// A failed call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Status (Error or Discard).
    pub status: Status,
    /// What went wrong, for the master's logger.
    pub message: String,
}

impl Failure {
    /// An `fmi2Error`.
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: Status::Error,
            message: message.into(),
        }
    }

    /// An `fmi2Discard`: the call could not be completed, the instance's state is intact.
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: Status::Discard,
            message: message.into(),
        }
    }
}

/// Result of an instance call.
pub type CallResult<T = ()> = Result<T, Failure>;

/// The FMI 2.0 co-simulation state machine (the states of the calling-sequence table that a
/// synchronous FMU reaches; which call is allowed where is [`crate::calls`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Ready for the next `fmi2DoStep` (the standard's stepComplete).
    StepComplete,
    /// After `fmi2DoStep` returned `fmi2Discard`: the state is that of the step's start.
    StepFailed,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`: getters, reset, free or a state restore.
    Error,
    /// After an internal error (a caught panic): only free.
    Fatal,
}

impl Mode {
    /// The standard's name of the state.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::Initialization => "Initialization Mode",
            Mode::StepComplete => "stepComplete",
            Mode::StepFailed => "stepFailed",
            Mode::Terminated => "Terminated",
            Mode::Error => "Error",
            Mode::Fatal => "Fatal",
        }
    }
}

/// One crack given by parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrackParameters {
    /// α/R (0: no crack).
    pub depth_ratio: f64,
    /// Fraction of the shaft length.
    pub position: f64,
    /// θ₀ \[deg\].
    pub orientation_deg: f64,
}

/// The fixed parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Model file ("" = embedded default).
    pub model_file: String,
    /// Cracks 1 and 2.
    pub cracks: [CrackParameters; 2],
    /// Gradient index override (None: the model file's).
    pub gradient_index: Option<f64>,
    /// Temperature rise override \[K\] (None: the model file's).
    pub temperature_rise_k: Option<f64>,
    /// Unbalance [kg m].
    pub unbalance_kg_m: f64,
    /// Gravity on.
    pub gravity: bool,
    /// Rayleigh damping ratio.
    pub damping_ratio: f64,
    /// Longest internal step \[s\].
    pub max_internal_step_s: f64,
    /// Start from rest instead of the static equilibrium.
    pub start_at_rest: bool,
    /// Bearings 1 and 2 carried by an external model (their own coefficients removed).
    #[serde(default)]
    pub external_bearings: [bool; 2],
    /// Spin driven by the drive torque input (speed a state) instead of prescribed.
    #[serde(default)]
    pub torque_driven: bool,
    /// Polar inertia the drive adds [kg m²].
    #[serde(default)]
    pub added_inertia_kg_m2: f64,
    /// Probes 1–4 as fractions of the length (−1: the default place).
    #[serde(default = "default_probes")]
    pub probe_positions: [f64; 4],
    /// Fixed-interface modes of the Craig–Bampton model (0: the full model).
    #[serde(default)]
    pub reduced_modes: usize,
}

fn default_probes() -> [f64; 4] {
    [variables::PROBE_DEFAULT; 4]
}

fn start_real(v: u32) -> f64 {
    match variables::by_vr(v).and_then(|v| v.start) {
        Some(Start::Real(x)) => x,
        _ => f64::NAN,
    }
}

fn start_bool(v: u32) -> bool {
    matches!(
        variables::by_vr(v).and_then(|v| v.start),
        Some(Start::Boolean(true))
    )
}

impl Default for Parameters {
    /// The start values of the variable table.
    fn default() -> Self {
        let crack = |d, p, o| CrackParameters {
            depth_ratio: start_real(d),
            position: start_real(p),
            orientation_deg: start_real(o),
        };
        Self {
            model_file: String::new(),
            cracks: [
                crack(
                    vr::CRACK1_DEPTH,
                    vr::CRACK1_POSITION,
                    vr::CRACK1_ORIENTATION,
                ),
                crack(
                    vr::CRACK2_DEPTH,
                    vr::CRACK2_POSITION,
                    vr::CRACK2_ORIENTATION,
                ),
            ],
            gradient_index: None,
            temperature_rise_k: None,
            unbalance_kg_m: start_real(vr::UNBALANCE),
            gravity: start_bool(vr::GRAVITY),
            damping_ratio: start_real(vr::DAMPING_RATIO),
            max_internal_step_s: start_real(vr::MAX_STEP),
            start_at_rest: start_bool(vr::START_AT_REST),
            external_bearings: [
                start_bool(vr::BEARING1_EXTERNAL),
                start_bool(vr::BEARING2_EXTERNAL),
            ],
            torque_driven: start_bool(vr::TORQUE_DRIVEN),
            added_inertia_kg_m2: start_real(vr::ADDED_INERTIA),
            probe_positions: vr::PROBE_POSITION.map(start_real),
            reduced_modes: start_real(vr::REDUCED_MODES) as usize,
        }
    }
}

/// Everything a rollback restores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// The parameters the state belongs to (a state of another model is refused).
    pub parameters: Parameters,
    /// Mode at the time of the snapshot.
    pub mode: Mode,
    /// Communication time \[s\].
    pub time_s: f64,
    /// Inputs (speed, force v, force w).
    pub inputs: [f64; 3],
    /// First derivative of the speed input [rad/s²].
    pub speed_derivative: f64,
    /// First derivatives of the force inputs [N/s].
    #[serde(default)]
    pub force_derivative: [f64; 2],
    /// External bearing force inputs (bearing 1 v, w, bearing 2 v, w) \[N\].
    #[serde(default)]
    pub bearing_inputs: [f64; 4],
    /// Their first derivatives [N/s].
    #[serde(default)]
    pub bearing_derivative: [f64; 4],
    /// Disk moment inputs about Y and Z \[N m\].
    #[serde(default)]
    pub disk_moment: [f64; 2],
    /// Their first derivatives [N m/s].
    #[serde(default)]
    pub disk_moment_derivative: [f64; 2],
    /// Drive torque input \[N m\] and its first derivative [N m/s].
    #[serde(default)]
    pub drive_torque: [f64; 2],
    /// Integrator state.
    pub state: State,
}

/// The model built at initialisation.
#[derive(Debug, Clone)]
struct Model {
    sim: Simulator,
    /// index in the rotor's crack list of the FMU's crack 1 and 2 (None: depth 0)
    crack_index: [Option<usize>; 2],
    /// the parameters it was built from
    built_from: Parameters,
    /// the effective gradient index and temperature rise (model file or override)
    material: (Option<f64>, Option<f64>),
    /// probes 1–4
    probes: [Probe; 4],
}

/// The probes of `positions` (fractions of the length; −1: the default place).
fn probes(rotor: &Rotor, positions: &[f64; 4]) -> Result<[Probe; 4], String> {
    let x = |n: usize| rotor.nodes_m[n];
    let midspan = 0.5 * rotor.definition.length_m;
    let mut out = Vec::with_capacity(4);
    for (k, &p) in positions.iter().enumerate() {
        let at_m = if p == crate::variables::PROBE_DEFAULT {
            if k == 0 {
                x(stations::reference_node(rotor))
            } else {
                rotor.bearing_nodes.get(k - 1).map_or(midspan, |&n| x(n))
            }
        } else {
            p * rotor.definition.length_m
        };
        out.push(Probe::at(rotor, at_m).map_err(|e| format!("probe{}.position: {e}", k + 1))?);
    }
    out.try_into().map_err(|_| "four probes".to_string())
}

/// A log line for the master: status, category, text.
pub type LogLine = (Status, &'static str, String);

/// One FMU instance.
#[derive(Debug)]
pub struct Instance {
    /// Instance name given by the master.
    pub name: String,
    resources: Option<PathBuf>,
    mode: Mode,
    params: Parameters,
    inputs: [f64; 3],
    speed_derivative: f64,
    force_derivative: [f64; 2],
    bearing_inputs: [f64; 4],
    bearing_derivative: [f64; 4],
    disk_moment: [f64; 2],
    disk_moment_derivative: [f64; 2],
    /// drive torque [N m] and its derivative [N m/s]
    drive_torque: [f64; 2],
    model: Option<Model>,
    time_s: f64,
    stop_time_s: Option<f64>,
    /// Messages for the master's logger, collected during a call.
    pub log: Vec<LogLine>,
    /// The FMI version the instance answers as (names in messages).
    pub abi: Abi,
}

/// A number for a message: plain where that reads well, else in exponent form (1e300 is not
/// written as 301 digits).
pub fn shown(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Start-time tolerance of `fmi2DoStep` and stop-time overshoot allowance (relative).
const TIME_TOLERANCE: f64 = 1e-9;

impl Instance {
    /// A new instance in the Instantiated mode; `resources` is the unpacked `resources/` folder.
    pub fn new(name: &str, resources: Option<PathBuf>) -> Self {
        Self {
            name: name.to_string(),
            resources,
            mode: Mode::Instantiated,
            params: Parameters::default(),
            inputs: [0.0; 3],
            speed_derivative: 0.0,
            force_derivative: [0.0; 2],
            bearing_inputs: [0.0; 4],
            bearing_derivative: [0.0; 4],
            disk_moment: [0.0; 2],
            disk_moment_derivative: [0.0; 2],
            drive_torque: [0.0; 2],
            model: None,
            time_s: 0.0,
            stop_time_s: None,
            log: Vec::new(),
            abi: Abi::Fmi2,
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
    /// ([`crate::calls`]); a refused call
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
        let abi = self.abi;
        *self = Self::new(&name, resources);
        self.abi = abi;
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
        match self.build_model() {
            Ok(m) => {
                self.model = Some(m);
                Ok(())
            }
            Err(e) => Err(self.fail(e)),
        }
    }

    fn build_model(&mut self) -> Result<Model, String> {
        let p = &self.params;
        let mut file = if p.model_file.is_empty() {
            ModelFile::default_model()
        } else {
            let path = PathBuf::from(&p.model_file);
            // a relative name is a file of the FMU's resources/ and must stay inside it (an
            // absolute path is the user's explicit choice)
            if !path.is_absolute()
                && path.components().any(|c| {
                    !matches!(
                        c,
                        std::path::Component::Normal(_) | std::path::Component::CurDir
                    )
                })
            {
                return Err(format!(
                    "model_file {:?}: a relative name must name a file inside the FMU's \
                     resources/ folder (no \"..\"); give an absolute path for a file elsewhere",
                    p.model_file
                ));
            }
            let path = match (&self.resources, path.is_absolute()) {
                (Some(dir), false) => dir.join(path),
                _ => path,
            };
            ModelFile::from_path(&path).map_err(|e| format!("model_file: {e}"))?
        };
        if let Some(k) = p.gradient_index {
            file.material.gradient_index = Some(k);
        }
        if let Some(t) = p.temperature_rise_k {
            file.material.temperature_rise_k = Some(t);
        }
        let material = (
            file.material.gradient_index,
            file.material.temperature_rise_k,
        );
        let mut def = file.definition().map_err(|e| e.to_string())?;
        let mut crack_index = [None, None];
        for (i, c) in p.cracks.iter().enumerate() {
            if c.depth_ratio > 0.0 {
                crack_index[i] = Some(def.cracks.len());
                def.cracks.push(CrackDefinition {
                    position_m: c.position * def.length_m,
                    depth_ratio: c.depth_ratio,
                    orientation_rad: c.orientation_deg.to_radians(),
                });
            }
        }
        let bearings_in_model = def.bearings.len();
        for (i, external) in p.external_bearings.iter().enumerate() {
            if *external && i >= bearings_in_model {
                return Err(format!(
                    "bearing{}.external: the model has {bearings_in_model} bearing(s)",
                    i + 1
                ));
            }
        }
        let any_external = p.external_bearings.iter().any(|e| *e);
        // the static start is the equilibrium on the model's own bearings
        let supported = any_external.then(|| def.clone());
        for (i, external) in p.external_bearings.iter().enumerate() {
            if *external {
                def.bearings[i].1 = Bearing::constant(BearingCoefficients::default());
            }
        }
        let rotor = Rotor::new(def).map_err(|e| e.to_string())?;
        let node = stations::reference_node(&rotor);
        let probes = probes(&rotor, &p.probe_positions)?;
        let options = SimulationOptions {
            gravity: p.gravity,
            unbalance: vec![Unbalance {
                node,
                amount_kg_m: p.unbalance_kg_m,
                phase_rad: 0.0,
            }],
            damping_ratio: p.damping_ratio,
            initial: if p.start_at_rest {
                InitialState::Rest
            } else {
                InitialState::Static
            },
            initial_speed_rad_s: self.inputs[0],
            reduced_modes: p.reduced_modes,
            // a reduced model keeps the nodes the probes read physical, so that their readings
            // stay exact: a probe on a node needs that node only, one inside an element both
            kept_nodes: probes.iter().flat_map(|probe| probe.nodes()).collect(),
        };
        let sim = match supported {
            None => Simulator::new(&rotor, options).map_err(|e| e.to_string())?,
            Some(own) => {
                let own = Rotor::new(own).map_err(|e| e.to_string())?;
                let start = Simulator::new(&own, options.clone())
                    .map_err(|e| e.to_string())?
                    .state()
                    .clone();
                let mut sim = Simulator::new(
                    &rotor,
                    SimulationOptions {
                        initial: InitialState::Rest,
                        ..options
                    },
                )
                .map_err(|e| e.to_string())?;
                sim.set_state(start).map_err(|e| e.to_string())?;
                sim.recompute_acceleration().map_err(|e| e.to_string())?;
                sim
            }
        };
        for w in &rotor.warnings {
            self.log
                .push((Status::Warning, "logStatusWarning", w.clone()));
        }
        if rotor.bearing_nodes.len() < 2 {
            self.log.push((
                Status::Warning,
                "logStatusWarning",
                format!(
                    "the model has {} bearing(s): the outputs of the missing ones stay 0",
                    rotor.bearing_nodes.len()
                ),
            ));
        }
        Ok(Model {
            sim,
            crack_index,
            built_from: self.params.clone(),
            material,
            probes,
        })
    }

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
            vr::SPEED => self.inputs[0] = value,
            vr::DRIVE_TORQUE => self.drive_torque[0] = value,
            vr::FORCE_V => self.inputs[1] = value,
            vr::FORCE_W => self.inputs[2] = value,
            vr::BEARING1_EXT_FV => self.bearing_inputs[0] = value,
            vr::BEARING1_EXT_FW => self.bearing_inputs[1] = value,
            vr::BEARING2_EXT_FV => self.bearing_inputs[2] = value,
            vr::BEARING2_EXT_FW => self.bearing_inputs[3] = value,
            vr::DISK_MOMENT_Y => self.disk_moment[0] = value,
            vr::DISK_MOMENT_Z => self.disk_moment[1] = value,
            _ => return Err(self.fail(format!("{} cannot be set", var.name))),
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
        let slot = match v {
            vr::SPEED => 0,
            vr::FORCE_V => 1,
            vr::FORCE_W => 2,
            vr::BEARING1_EXT_FV => 3,
            vr::BEARING1_EXT_FW => 4,
            vr::BEARING2_EXT_FV => 5,
            vr::BEARING2_EXT_FW => 6,
            vr::DISK_MOMENT_Y => 7,
            vr::DISK_MOMENT_Z => 8,
            vr::DRIVE_TORQUE => 9,
            _ => {
                return Err(self.fail(format!(
                    "input derivatives are defined for the Real inputs only (vr {}–{}), not vr {v}",
                    vr::SPEED,
                    vr::DRIVE_TORQUE
                )));
            }
        };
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
        match slot {
            0 => self.speed_derivative = value,
            1 | 2 => self.force_derivative[slot - 1] = value,
            3..=6 => self.bearing_derivative[slot - 3] = value,
            7 | 8 => self.disk_moment_derivative[slot - 7] = value,
            _ => self.drive_torque[1] = value,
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
            vr::DRIVE_TORQUE => Some(self.drive_torque[0]),
            vr::SPEED => Some(self.inputs[0]),
            vr::FORCE_V => Some(self.inputs[1]),
            vr::FORCE_W => Some(self.inputs[2]),
            vr::BEARING1_EXT_FV => Some(self.bearing_inputs[0]),
            vr::BEARING1_EXT_FW => Some(self.bearing_inputs[1]),
            vr::BEARING2_EXT_FV => Some(self.bearing_inputs[2]),
            vr::BEARING2_EXT_FW => Some(self.bearing_inputs[3]),
            vr::DISK_MOMENT_Y => Some(self.disk_moment[0]),
            vr::DISK_MOMENT_Z => Some(self.disk_moment[1]),
            _ => None,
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
        let segment = SpeedSegment {
            start_rad_s: self.inputs[0],
            acceleration_rad_s2: self.speed_derivative,
        };
        let force = [self.inputs[1], self.inputs[2]];
        let max_step = self.params.max_internal_step_s;
        let m = self.model.as_mut().expect("built at initialisation");
        let count = m.sim.rotor().bearing_nodes.len().min(2);
        let pair = |v: &[f64; 4], i: usize| [v[2 * i], v[2 * i + 1]];
        let mut forces: Vec<[f64; 2]> = (0..count).map(|i| pair(&self.bearing_inputs, i)).collect();
        let mut rates: Vec<[f64; 2]> = (0..count)
            .map(|i| pair(&self.bearing_derivative, i))
            .collect();
        forces.resize(m.sim.rotor().bearing_nodes.len(), [0.0; 2]);
        rates.resize(forces.len(), [0.0; 2]);
        if let Err(e) = m.sim.set_bearing_forces(&forces, &rates) {
            return Err(self.fail(format!("external bearing forces: {e}")));
        }
        if let Err(e) = m
            .sim
            .set_probe_moment(self.disk_moment, self.disk_moment_derivative)
        {
            return Err(self.fail(format!("disk moment: {e}")));
        }
        let before = m.sim.state().clone();
        let advanced = if self.params.torque_driven {
            let inertia = m.sim.polar_inertia_kg_m2() + self.params.added_inertia_kg_m2;
            m.sim.advance_torque(
                h_s,
                max_step,
                inertia,
                self.drive_torque,
                (force, self.force_derivative),
            )
        } else {
            m.sim
                .advance_ramp(h_s, max_step, segment, force, self.force_derivative)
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
        if self.speed_derivative != 0.0 && !self.params.torque_driven {
            self.inputs[0] = m.sim.state().speed_rad_s;
        }
        if self.drive_torque[1] != 0.0 {
            self.drive_torque[0] += self.drive_torque[1] * h_s;
        }
        for k in 0..2 {
            if self.force_derivative[k] != 0.0 {
                self.inputs[1 + k] += self.force_derivative[k] * h_s;
            }
        }
        for k in 0..4 {
            if self.bearing_derivative[k] != 0.0 {
                self.bearing_inputs[k] += self.bearing_derivative[k] * h_s;
            }
        }
        for k in 0..2 {
            if self.disk_moment_derivative[k] != 0.0 {
                self.disk_moment[k] += self.disk_moment_derivative[k] * h_s;
            }
        }
        self.time_s = t_s + h_s;
        Ok(())
    }

    /// Communication time \[s\].
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// `fmi2GetFMUstate` (in any state but Fatal; before initialisation the model is built
    /// from the parameters set so far).
    pub fn snapshot(&mut self) -> CallResult<Snapshot> {
        self.ensure_model()?;
        let m = self.model.as_ref().expect("built above");
        Ok(Snapshot {
            parameters: self.params.clone(),
            mode: self.mode,
            time_s: self.time_s,
            inputs: self.inputs,
            speed_derivative: self.speed_derivative,
            force_derivative: self.force_derivative,
            bearing_inputs: self.bearing_inputs,
            bearing_derivative: self.bearing_derivative,
            disk_moment: self.disk_moment,
            disk_moment_derivative: self.disk_moment_derivative,
            drive_torque: self.drive_torque,
            state: m.sim.state().clone(),
        })
    }

    /// `fmi2SetFMUstate` (in any state but Fatal): an FMU state is the whole state of the
    /// instance, its parameters included, so restoring one adopts them (rebuilding the model
    /// when they differ from the current ones).
    pub fn restore(&mut self, s: &Snapshot) -> CallResult {
        self.params = s.parameters.clone();
        self.ensure_model()?;
        let m = self.model.as_mut().expect("built above");
        if let Err(e) = m.sim.set_state(s.state.clone()) {
            return Err(self.fail(format!("restoring the FMU state: {e}")));
        }
        self.mode = s.mode;
        self.time_s = s.time_s;
        self.inputs = s.inputs;
        self.speed_derivative = s.speed_derivative;
        self.force_derivative = s.force_derivative;
        self.bearing_inputs = s.bearing_inputs;
        self.bearing_derivative = s.bearing_derivative;
        self.disk_moment = s.disk_moment;
        self.disk_moment_derivative = s.disk_moment_derivative;
        self.drive_torque = s.drive_torque;
        Ok(())
    }
}

impl Snapshot {
    /// Serialised form (JSON; floats round-trip exactly).
    pub fn to_bytes(&self) -> Vec<u8> {
        serde_json::to_vec(self).expect("plain data serialises")
    }

    /// Parse a serialised state.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        serde_json::from_slice(bytes).map_err(|e| format!("not a serialised RotorCrack state: {e}"))
    }
}
