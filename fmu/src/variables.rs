//! The FMU's variables: one table that the instance reads and writes by value reference and
//! that [`crate::model_description`] turns into `modelDescription.xml`, so the two can never
//! drift.

/// Model identifier: the binary is `binaries/linux64/RotorCrack.so` (FMI 2.0) and
/// `binaries/x86_64-linux/RotorCrack.so` (FMI 3.0), one library exporting both APIs.
pub const MODEL_IDENTIFIER: &str = "RotorCrack";

/// Value type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `fmi2Real`.
    Real,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Fixed parameter (settable until the end of initialisation).
    Parameter,
    /// Continuous input (settable at any time; start 0).
    Input,
    /// Continuous output (calculated).
    Output,
}

/// Start value of a parameter or input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// Real start.
    Real(f64),
    /// Boolean start.
    Boolean(bool),
    /// String start.
    String(&'static str),
}

/// One scalar variable.
#[derive(Debug, Clone, Copy)]
pub struct Variable {
    /// Structured name.
    pub name: &'static str,
    /// Value reference (unique over all variables).
    pub vr: u32,
    /// Type.
    pub kind: Kind,
    /// Causality.
    pub causality: Causality,
    /// Unit (a name from [`UNITS`]), if any.
    pub unit: Option<&'static str>,
    /// Start value (parameters and inputs).
    pub start: Option<Start>,
    /// Inclusive bounds (Real only).
    pub min: Option<f64>,
    /// Inclusive bounds (Real only).
    pub max: Option<f64>,
    /// A temperature difference or similar (`relativeQuantity`).
    pub relative: bool,
    /// Description with conventions.
    pub description: &'static str,
}

/// Value references, by name (the table below is the one source of their numbers).
pub mod vr {
    #![allow(missing_docs)]
    pub const MODEL_FILE: u32 = 0;
    pub const CRACK1_DEPTH: u32 = 1;
    pub const CRACK1_POSITION: u32 = 2;
    pub const CRACK1_ORIENTATION: u32 = 3;
    pub const CRACK2_DEPTH: u32 = 4;
    pub const CRACK2_POSITION: u32 = 5;
    pub const CRACK2_ORIENTATION: u32 = 6;
    pub const GRADIENT_INDEX: u32 = 7;
    pub const TEMPERATURE_RISE: u32 = 8;
    pub const UNBALANCE: u32 = 9;
    pub const GRAVITY: u32 = 10;
    pub const DAMPING_RATIO: u32 = 11;
    pub const MAX_STEP: u32 = 12;
    pub const START_AT_REST: u32 = 13;
    pub const BEARING1_EXTERNAL: u32 = 14;
    pub const BEARING2_EXTERNAL: u32 = 15;
    pub const TORQUE_DRIVEN: u32 = 16;
    pub const ADDED_INERTIA: u32 = 17;
    pub const REDUCED_MODES: u32 = 18;
    pub const SPEED: u32 = 20;
    pub const FORCE_V: u32 = 21;
    pub const FORCE_W: u32 = 22;
    pub const BEARING1_EXT_FV: u32 = 23;
    pub const BEARING1_EXT_FW: u32 = 24;
    pub const BEARING2_EXT_FV: u32 = 25;
    pub const BEARING2_EXT_FW: u32 = 26;
    pub const DISK_MOMENT_Y: u32 = 27;
    pub const DISK_MOMENT_Z: u32 = 28;
    pub const DRIVE_TORQUE: u32 = 29;
    pub const DISK_V: u32 = 30;
    pub const DISK_W: u32 = 31;
    pub const DISK_VDOT: u32 = 32;
    pub const DISK_WDOT: u32 = 33;
    pub const BEARING1_FV: u32 = 34;
    pub const BEARING1_FW: u32 = 35;
    pub const BEARING2_FV: u32 = 36;
    pub const BEARING2_FW: u32 = 37;
    pub const ANGLE: u32 = 38;
    pub const CRACK1_OPENING: u32 = 39;
    pub const CRACK2_OPENING: u32 = 40;
    pub const BEARING1_V: u32 = 41;
    pub const BEARING1_W: u32 = 42;
    pub const BEARING1_VDOT: u32 = 43;
    pub const BEARING1_WDOT: u32 = 44;
    pub const BEARING2_V: u32 = 45;
    pub const BEARING2_W: u32 = 46;
    pub const BEARING2_VDOT: u32 = 47;
    pub const BEARING2_WDOT: u32 = 48;
    pub const DISK_VDDOT: u32 = 49;
    pub const DISK_WDDOT: u32 = 50;
    pub const DISK_BETA: u32 = 51;
    pub const DISK_GAMMA: u32 = 52;
    pub const SPIN_SPEED: u32 = 53;
    pub const SPIN_INERTIA: u32 = 54;
    /// `probeN.position` is `PROBE_POSITION[N - 1]`.
    pub const PROBE_POSITION: [u32; 4] = [60, 61, 62, 63];
    /// `probeN.v_m`, `probeN.w_m` are `PROBE_V[N - 1]`, `PROBE_W[N - 1]`.
    pub const PROBE_V: [u32; 4] = [64, 66, 68, 70];
    pub const PROBE_W: [u32; 4] = [65, 67, 69, 71];
    /// The independent variable `time` \[s\] of the FMI 3.0 description (FMI 3.0 requires
    /// one; `fmi3GetFloat64` reads the communication time from it).
    pub const TIME: u32 = 1000;
}

/// Largest `reduced_modes` accepted.
pub const MAX_REDUCED_MODES: f64 = 400.0;

/// Start value of `probeN.position`: the probe's default place, probe 1 at the first disk
/// (midspan without disks), probes 2–4 at bearings 1–3 (midspan when the model has fewer).
pub const PROBE_DEFAULT: f64 = -1.0;

const fn real(
    name: &'static str,
    vr: u32,
    causality: Causality,
    unit: Option<&'static str>,
    start: Option<f64>,
    bounds: (Option<f64>, Option<f64>),
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr,
        kind: Kind::Real,
        causality,
        unit,
        start: match start {
            Some(v) => Some(Start::Real(v)),
            None => None,
        },
        min: bounds.0,
        max: bounds.1,
        relative: false,
        description,
    }
}

const P: Causality = Causality::Parameter;
const I: Causality = Causality::Input;
const O: Causality = Causality::Output;
const NONE: (Option<f64>, Option<f64>) = (None, None);

/// Every variable of the FMU.
pub const VARIABLES: &[Variable] = &[
    Variable {
        name: "model_file",
        vr: vr::MODEL_FILE,
        kind: Kind::String,
        causality: P,
        unit: None,
        start: Some(Start::String("")),
        min: None,
        max: None,
        relative: false,
        description: "Rotor model file: rotorcrack TOML, JSON (by the .json extension) or a ROSS saved rotor (TOML); a relative name is a file inside the FMU's resources folder and may not leave it (no ..), an absolute path names a file anywhere (on Windows C:\\... as well); empty: the embedded default rotor (resources/paper_rotor.toml)",
    },
    real(
        "crack1.depth_ratio",
        vr::CRACK1_DEPTH,
        P,
        Some("1"),
        Some(0.0),
        (Some(0.0), Some(rotorcrack::crack::MAX_DEPTH_RATIO)),
        "Depth α/R of crack 1 (0: no crack); added to the model file's cracks",
    ),
    real(
        "crack1.position",
        vr::CRACK1_POSITION,
        P,
        Some("1"),
        Some(0.35),
        (Some(0.0), Some(1.0)),
        "Position of crack 1 as a fraction of the shaft length, strictly inside (0, 1)",
    ),
    real(
        "crack1.orientation_deg",
        vr::CRACK1_ORIENTATION,
        P,
        Some("deg"),
        Some(0.0),
        NONE,
        "Angle θ0 of crack 1's mouth at t = 0, from +Y towards +Z: 0 = closed by gravity, 180 = fully open",
    ),
    real(
        "crack2.depth_ratio",
        vr::CRACK2_DEPTH,
        P,
        Some("1"),
        Some(0.0),
        (Some(0.0), Some(rotorcrack::crack::MAX_DEPTH_RATIO)),
        "Depth α/R of crack 2 (0: no crack)",
    ),
    real(
        "crack2.position",
        vr::CRACK2_POSITION,
        P,
        Some("1"),
        Some(0.65),
        (Some(0.0), Some(1.0)),
        "Position of crack 2 as a fraction of the shaft length, strictly inside (0, 1)",
    ),
    real(
        "crack2.orientation_deg",
        vr::CRACK2_ORIENTATION,
        P,
        Some("deg"),
        Some(0.0),
        NONE,
        "Angle θ0 of crack 2's mouth at t = 0",
    ),
    real(
        "gradient_index",
        vr::GRADIENT_INDEX,
        P,
        Some("1"),
        Some(5.0),
        (Some(0.0), None),
        "Gradient index k of a graded shaft; overrides the model file's value only when set (the start value is the embedded rotor's)",
    ),
    Variable {
        relative: true,
        ..real(
            "temperature_rise_k",
            vr::TEMPERATURE_RISE,
            P,
            Some("K"),
            Some(0.0),
            (Some(-299.0), None),
            "Uniform temperature rise above 300 K of a graded shaft; overrides the model file's value only when set",
        )
    },
    real(
        "unbalance_kg_m",
        vr::UNBALANCE,
        P,
        Some("kg.m"),
        Some(0.0),
        (Some(0.0), None),
        "Unbalance m·e at the disk (the first disk; midspan without disks), at angle 0 from +Y at t = 0",
    ),
    Variable {
        name: "gravity",
        vr: vr::GRAVITY,
        kind: Kind::Boolean,
        causality: P,
        unit: None,
        start: Some(Start::Boolean(true)),
        min: None,
        max: None,
        relative: false,
        description: "Gravity along −Y (what makes a crack breathe)",
    },
    real(
        "damping_ratio",
        vr::DAMPING_RATIO,
        P,
        Some("1"),
        Some(0.0),
        (Some(0.0), Some(1.0)),
        "Rayleigh damping ratio at the first two bending frequencies (0: the model file's [damping] section, else the bearings' damping only)",
    ),
    real(
        "max_internal_step_s",
        vr::MAX_STEP,
        P,
        Some("s"),
        Some(1e-4),
        (Some(1e-7), Some(1.0)),
        "Longest internal (Newmark) step; each communication step is cut into equal steps no longer than this (exactly this when it is a multiple)",
    ),
    Variable {
        name: "start_at_rest",
        vr: vr::START_AT_REST,
        kind: Kind::Boolean,
        causality: P,
        unit: None,
        start: Some(Start::Boolean(false)),
        min: None,
        max: None,
        relative: false,
        description: "Start from zero displacement (true) or from the static equilibrium under gravity (false)",
    },
    Variable {
        name: "bearing1.external",
        vr: vr::BEARING1_EXTERNAL,
        kind: Kind::Boolean,
        causality: P,
        unit: None,
        start: Some(Start::Boolean(false)),
        min: None,
        max: None,
        relative: false,
        description: "Remove the model's own bearing 1 (its node stays): an external bearing model carries the shaft there through bearing1.external_force_v_n/w_n (the static start is still the equilibrium on the model's own bearings)",
    },
    Variable {
        name: "bearing2.external",
        vr: vr::BEARING2_EXTERNAL,
        kind: Kind::Boolean,
        causality: P,
        unit: None,
        start: Some(Start::Boolean(false)),
        min: None,
        max: None,
        relative: false,
        description: "Remove the model's own bearing 2 (see bearing1.external)",
    },
    Variable {
        name: "drive.torque_driven",
        vr: vr::TORQUE_DRIVEN,
        kind: Kind::Boolean,
        causality: P,
        unit: None,
        start: Some(Start::Boolean(false)),
        min: None,
        max: None,
        relative: false,
        description: "Spin driven by the input drive_torque_n_m, with the spin speed a state (J dΩ/dt = torque plus the lateral motion's reaction; docs/physics.md §8): speed_rad_s is then the speed at the start only. False: the speed is prescribed by speed_rad_s",
    },
    real(
        "drive.added_inertia_kg_m2",
        vr::ADDED_INERTIA,
        P,
        Some("kg.m2"),
        Some(0.0),
        (Some(0.0), None),
        "Polar inertia the drive adds to the rotor's own (motor rotor, coupling), torque-driven spin",
    ),
    real(
        "reduced_modes",
        vr::REDUCED_MODES,
        P,
        None,
        Some(0.0),
        (Some(0.0), Some(MAX_REDUCED_MODES)),
        "0: the full finite-element model; N (a whole number): a Craig-Bampton reduced model with N fixed-interface modes, the cracked elements, bearings, unbalance, disk and probe elements kept as physical DOFs (breathing, bearing forces and probe outputs exact there); 1X/2X/3X amplitudes within 0.5 % of the full model up to half its N-th natural frequency",
    ),
    real(
        "speed_rad_s",
        vr::SPEED,
        I,
        Some("rad/s"),
        Some(0.0),
        NONE,
        "Spin speed Ω about +X, held over a communication step unless its first derivative is set (then a ramp)",
    ),
    real(
        "disk.force_v_n",
        vr::FORCE_V,
        I,
        Some("N"),
        Some(0.0),
        NONE,
        "External force on the disk along +Y, held over a communication step",
    ),
    real(
        "disk.force_w_n",
        vr::FORCE_W,
        I,
        Some("N"),
        Some(0.0),
        NONE,
        "External force on the disk along +Z, held over a communication step",
    ),
    real(
        "disk.moment_y_n_m",
        vr::DISK_MOMENT_Y,
        I,
        Some("N.m"),
        Some(0.0),
        NONE,
        "External moment on the disk about +Y (turns it through β), held over a communication step",
    ),
    real(
        "disk.moment_z_n_m",
        vr::DISK_MOMENT_Z,
        I,
        Some("N.m"),
        Some(0.0),
        NONE,
        "External moment on the disk about +Z (turns it through Γ), held over a communication step",
    ),
    real(
        "drive_torque_n_m",
        vr::DRIVE_TORQUE,
        I,
        Some("N.m"),
        Some(0.0),
        NONE,
        "Drive torque about +X on the shaft (drive.torque_driven), held over a communication step unless its first derivative is set",
    ),
    real(
        "bearing1.external_force_v_n",
        vr::BEARING1_EXT_FV,
        I,
        Some("N"),
        Some(0.0),
        NONE,
        "External force on the shaft at bearing 1's node along +Y (an external bearing's reaction), held over a communication step",
    ),
    real(
        "bearing1.external_force_w_n",
        vr::BEARING1_EXT_FW,
        I,
        Some("N"),
        Some(0.0),
        NONE,
        "External force on the shaft at bearing 1's node along +Z",
    ),
    real(
        "bearing2.external_force_v_n",
        vr::BEARING2_EXT_FV,
        I,
        Some("N"),
        Some(0.0),
        NONE,
        "External force on the shaft at bearing 2's node along +Y",
    ),
    real(
        "bearing2.external_force_w_n",
        vr::BEARING2_EXT_FW,
        I,
        Some("N"),
        Some(0.0),
        NONE,
        "External force on the shaft at bearing 2's node along +Z",
    ),
    real(
        "disk.v_m",
        vr::DISK_V,
        O,
        Some("m"),
        None,
        NONE,
        "Disk displacement along Y",
    ),
    real(
        "disk.w_m",
        vr::DISK_W,
        O,
        Some("m"),
        None,
        NONE,
        "Disk displacement along Z",
    ),
    real(
        "disk.vdot_m_s",
        vr::DISK_VDOT,
        O,
        Some("m/s"),
        None,
        NONE,
        "Disk velocity along Y",
    ),
    real(
        "disk.wdot_m_s",
        vr::DISK_WDOT,
        O,
        Some("m/s"),
        None,
        NONE,
        "Disk velocity along Z",
    ),
    real(
        "bearing1.force_v_n",
        vr::BEARING1_FV,
        O,
        Some("N"),
        None,
        NONE,
        "Force bearing 1 transmits to its support along Y (K q + C q')",
    ),
    real(
        "bearing1.force_w_n",
        vr::BEARING1_FW,
        O,
        Some("N"),
        None,
        NONE,
        "Force bearing 1 transmits to its support along Z",
    ),
    real(
        "bearing2.force_v_n",
        vr::BEARING2_FV,
        O,
        Some("N"),
        None,
        NONE,
        "Force bearing 2 transmits to its support along Y",
    ),
    real(
        "bearing2.force_w_n",
        vr::BEARING2_FW,
        O,
        Some("N"),
        None,
        NONE,
        "Force bearing 2 transmits to its support along Z",
    ),
    real(
        "bearing1.v_m",
        vr::BEARING1_V,
        O,
        Some("m"),
        None,
        NONE,
        "Journal displacement at bearing 1 along Y (to couple an external bearing model)",
    ),
    real(
        "bearing1.w_m",
        vr::BEARING1_W,
        O,
        Some("m"),
        None,
        NONE,
        "Journal displacement at bearing 1 along Z (to couple an external bearing model)",
    ),
    real(
        "bearing1.vdot_m_s",
        vr::BEARING1_VDOT,
        O,
        Some("m/s"),
        None,
        NONE,
        "Journal velocity at bearing 1 along Y (to couple an external bearing model)",
    ),
    real(
        "bearing1.wdot_m_s",
        vr::BEARING1_WDOT,
        O,
        Some("m/s"),
        None,
        NONE,
        "Journal velocity at bearing 1 along Z (to couple an external bearing model)",
    ),
    real(
        "bearing2.v_m",
        vr::BEARING2_V,
        O,
        Some("m"),
        None,
        NONE,
        "Journal displacement at bearing 2 along Y (to couple an external bearing model)",
    ),
    real(
        "bearing2.w_m",
        vr::BEARING2_W,
        O,
        Some("m"),
        None,
        NONE,
        "Journal displacement at bearing 2 along Z (to couple an external bearing model)",
    ),
    real(
        "bearing2.vdot_m_s",
        vr::BEARING2_VDOT,
        O,
        Some("m/s"),
        None,
        NONE,
        "Journal velocity at bearing 2 along Y (to couple an external bearing model)",
    ),
    real(
        "bearing2.wdot_m_s",
        vr::BEARING2_WDOT,
        O,
        Some("m/s"),
        None,
        NONE,
        "Journal velocity at bearing 2 along Z (to couple an external bearing model)",
    ),
    real(
        "disk.vddot_m_s2",
        vr::DISK_VDDOT,
        O,
        Some("m/s2"),
        None,
        NONE,
        "Disk acceleration along Y (as an accelerometer on the disk reads it)",
    ),
    real(
        "disk.wddot_m_s2",
        vr::DISK_WDDOT,
        O,
        Some("m/s2"),
        None,
        NONE,
        "Disk acceleration along Z",
    ),
    real(
        "disk.beta_rad",
        vr::DISK_BETA,
        O,
        Some("rad"),
        None,
        NONE,
        "Disk tilt β: rotation about Y (β = −dw/dx)",
    ),
    real(
        "disk.gamma_rad",
        vr::DISK_GAMMA,
        O,
        Some("rad"),
        None,
        NONE,
        "Disk tilt Γ: rotation about Z (Γ = dv/dx)",
    ),
    real(
        "spin_speed_rad_s",
        vr::SPIN_SPEED,
        O,
        Some("rad/s"),
        None,
        NONE,
        "Spin speed Ω at the communication point: the state of a torque-driven spin, else the prescribed speed",
    ),
    real(
        "drive.inertia_kg_m2",
        vr::SPIN_INERTIA,
        O,
        Some("kg.m2"),
        None,
        NONE,
        "Polar inertia J the drive torque accelerates: the rotor's shaft and disks plus drive.added_inertia_kg_m2",
    ),
    real(
        "angle_rad",
        vr::ANGLE,
        O,
        Some("rad"),
        None,
        NONE,
        "Shaft angle φ = ∫Ω dt",
    ),
    real(
        "crack1.opening",
        vr::CRACK1_OPENING,
        O,
        Some("1"),
        None,
        (Some(0.0), Some(1.0)),
        "Breathing state of crack 1 in [0, 1] (0 closed, 1 fully open; 0 without crack)",
    ),
    real(
        "crack2.opening",
        vr::CRACK2_OPENING,
        O,
        Some("1"),
        None,
        (Some(0.0), Some(1.0)),
        "Breathing state of crack 2 in [0, 1]",
    ),
    real(
        "probe1.position",
        vr::PROBE_POSITION[0],
        P,
        Some("1"),
        Some(PROBE_DEFAULT),
        (Some(-1.0), Some(1.0)),
        "Axial place of probe 1 as a fraction of the shaft length in [0, 1]; -1 (the start value): the first disk (midspan without disks)",
    ),
    real(
        "probe2.position",
        vr::PROBE_POSITION[1],
        P,
        Some("1"),
        Some(PROBE_DEFAULT),
        (Some(-1.0), Some(1.0)),
        "Axial place of probe 2 as a fraction of the shaft length in [0, 1]; -1 (the start value): bearing 1 (midspan when the model has fewer bearings)",
    ),
    real(
        "probe3.position",
        vr::PROBE_POSITION[2],
        P,
        Some("1"),
        Some(PROBE_DEFAULT),
        (Some(-1.0), Some(1.0)),
        "Axial place of probe 3 as a fraction of the shaft length in [0, 1]; -1 (the start value): bearing 2 (midspan when the model has fewer bearings)",
    ),
    real(
        "probe4.position",
        vr::PROBE_POSITION[3],
        P,
        Some("1"),
        Some(PROBE_DEFAULT),
        (Some(-1.0), Some(1.0)),
        "Axial place of probe 4 as a fraction of the shaft length in [0, 1]; -1 (the start value): bearing 3 (midspan when the model has fewer bearings)",
    ),
    real(
        "probe1.v_m",
        vr::PROBE_V[0],
        O,
        Some("m"),
        None,
        NONE,
        "Shaft displacement along Y at probe 1 (between nodes: the Timoshenko element's shape functions)",
    ),
    real(
        "probe1.w_m",
        vr::PROBE_W[0],
        O,
        Some("m"),
        None,
        NONE,
        "Shaft displacement along Z at probe 1 (between nodes: the Timoshenko element's shape functions)",
    ),
    real(
        "probe2.v_m",
        vr::PROBE_V[1],
        O,
        Some("m"),
        None,
        NONE,
        "Shaft displacement along Y at probe 2 (between nodes: the Timoshenko element's shape functions)",
    ),
    real(
        "probe2.w_m",
        vr::PROBE_W[1],
        O,
        Some("m"),
        None,
        NONE,
        "Shaft displacement along Z at probe 2 (between nodes: the Timoshenko element's shape functions)",
    ),
    real(
        "probe3.v_m",
        vr::PROBE_V[2],
        O,
        Some("m"),
        None,
        NONE,
        "Shaft displacement along Y at probe 3 (between nodes: the Timoshenko element's shape functions)",
    ),
    real(
        "probe3.w_m",
        vr::PROBE_W[2],
        O,
        Some("m"),
        None,
        NONE,
        "Shaft displacement along Z at probe 3 (between nodes: the Timoshenko element's shape functions)",
    ),
    real(
        "probe4.v_m",
        vr::PROBE_V[3],
        O,
        Some("m"),
        None,
        NONE,
        "Shaft displacement along Y at probe 4 (between nodes: the Timoshenko element's shape functions)",
    ),
    real(
        "probe4.w_m",
        vr::PROBE_W[3],
        O,
        Some("m"),
        None,
        NONE,
        "Shaft displacement along Z at probe 4 (between nodes: the Timoshenko element's shape functions)",
    ),
];

/// Units: name and SI base-unit exponents (kg, m, s, K, rad).
pub const UNITS: &[(&str, [i32; 5], f64)] = &[
    ("1", [0, 0, 0, 0, 0], 1.0),
    ("m", [0, 1, 0, 0, 0], 1.0),
    ("m/s", [0, 1, -1, 0, 0], 1.0),
    ("m/s2", [0, 1, -2, 0, 0], 1.0),
    ("N.m", [1, 2, -2, 0, 0], 1.0),
    ("N", [1, 1, -2, 0, 0], 1.0),
    ("rad", [0, 0, 0, 0, 1], 1.0),
    ("rad/s", [0, 0, -1, 0, 1], 1.0),
    ("deg", [0, 0, 0, 0, 1], std::f64::consts::PI / 180.0),
    ("K", [0, 0, 0, 1, 0], 1.0),
    ("kg.m", [1, 1, 0, 0, 0], 1.0),
    ("kg.m2", [1, 2, 0, 0, 0], 1.0),
    ("s", [0, 0, 1, 0, 0], 1.0),
];

/// Log categories the FMU declares.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusError",
        "Errors: invalid arguments, illegal call sequences, failed steps",
    ),
    (
        "logStatusWarning",
        "Warnings about the model (cracks close together, missing bearings)",
    ),
    (
        "logEvents",
        "Instantiation, initialisation, reset and termination",
    ),
];

/// Default experiment: (start, stop, step) \[s\].
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 1.0, 1e-3);

/// Which probe (0–3) the parameter `probeN.position` with value reference `v` sets.
pub fn probe_of_position(v: u32) -> Option<usize> {
    vr::PROBE_POSITION.iter().position(|&r| r == v)
}

/// Which probe (0–3) and plane (0 = v, 1 = w) the output with value reference `v` reads.
pub fn probe_of_output(v: u32) -> Option<(usize, usize)> {
    let at = |table: &[u32; 4]| table.iter().position(|&r| r == v);
    at(&vr::PROBE_V)
        .map(|k| (k, 0))
        .or_else(|| at(&vr::PROBE_W).map(|k| (k, 1)))
}

/// The variable with value reference `vr`.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.vr == vr)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_unique_and_units_declared() {
        for (i, a) in VARIABLES.iter().enumerate() {
            for b in &VARIABLES[i + 1..] {
                assert_ne!(a.vr, b.vr, "{} and {}", a.name, b.name);
                assert_ne!(a.name, b.name);
            }
            if let Some(u) = a.unit {
                assert!(UNITS.iter().any(|(n, _, _)| *n == u), "unit {u}");
            }
            assert_eq!(
                a.start.is_some(),
                a.causality != Causality::Output,
                "{}",
                a.name
            );
        }
    }
}
