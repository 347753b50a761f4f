//! Time response of a rotor whose spin speed may change and whose cracks breathe as it turns.
//!
//! Equation of motion on the free DOFs (our sign convention, see the crate docs):
//! $$M\ddot q + (C + C_s + \Omega G)\dot q + (K(\varphi) + \dot\Omega K_{st})q = F_u + F_g + F_{ext},$$
//! * $\varphi(t) = \int\Omega\,dt$, the shaft angle; every crack's orientation is $\theta_0 + \varphi$
//!   and $K(\varphi)$ follows the rotor's breathing law ([`breathing_update`]);
//! * $K_{st}$: the gyroscopic term comes from the kinetic energy $-\Omega\int\rho I_p\dot\Gamma\beta\,dx$
//!   (plus $-\Omega I_p\dot\Gamma\beta$ per disk); Lagrange's equations of the V-plane DOFs
//!   $(v, \Gamma)$ get $\frac{d}{dt}(-\Omega\,\cdot\,\beta) = -\Omega\dot\beta - \dot\Omega\beta$, so $K_{st}$ is the
//!   V-plane rows of $G$ (Lalanne & Ferraris, *Rotordynamics Prediction in Engineering*, ch. 2);
//! * unbalance $u = me$ at angle $\varphi + \varphi_u$ from +Y towards +Z:
//!   $F_v = u(\Omega^2\cos\phi + \dot\Omega\sin\phi)$, $F_w = u(\Omega^2\sin\phi - \dot\Omega\cos\phi)$
//!   (the eccentric mass's acceleration);
//! * gravity along −Y: $F_g = -g\,M\,\mathbf 1_v$ (consistent mass times g on every v DOF);
//! * $C_s$: optional Rayleigh damping ([`crate::analysis::damping`]).
//!
//! **Integrator**: Newmark's average acceleration ($\beta = 1/4$, $\gamma = 1/2$), chosen because it
//! is unconditionally stable, second order and adds no numerical damping: with $C = 0$ and
//! constant Ω and K the energy $\frac12\dot q^TM\dot q + \frac12 q^TKq$ is conserved to round-off
//! ($\dot q^T G\dot q = 0$), which a test checks over 10⁵ steps. Its price, high mesh modes that
//! ring undamped, is paid by the optional Rayleigh damping (which grows with frequency).
//! Generalised-α would damp them numerically but would also make the energy test meaningless.
//!
//! **Linear algebra**: the effective matrix $S = K + \dot\Omega K_{st} + \frac{2}{h}D + \frac{4}{h^2}M$
//! is banded and factorised (band LU) only when Ω, $\dot\Omega$ or h change. Breathing changes
//! $K$ by $U\Delta X(\varphi)U^T$ (rank 4 per cracked element), which each step applies by the
//! Woodbury identity on top of the one factorisation: with $y = S_0^{-1}b$, $W = S_0^{-1}U$,
//! $Z = U^TW$: $(I + \Delta X Z)c = \Delta X U^Ty$, $x = y - Wc$.
//!
//! **Rooms**: this file holds the vocabulary (options, state, speed segment, outputs, the
//! [`Simulator`] itself); `simulator` builds it and holds its state, `loads` the forces of an
//! instant, `step_solver` the factorised effective matrix and the Woodbury update, `stepping`
//! the Newmark steps and intervals, `outputs` what is reported. Around them: [`breathing_update`]
//! (the rank-4 crack updates), [`simulation`] (a whole run), [`time_invariant`], [`ring_down`],
//! [`reduction`] and [`modal_step`] (the Craig–Bampton model), [`spin_drive`], [`sensors`].

mod loads;
mod outputs;
mod simulator;
mod step_solver;
mod stepping;

pub mod breathing_update;
pub mod modal_step;
pub mod reduction;
pub mod ring_down;
pub mod sensors;
pub mod simulation;
pub mod spin_drive;
pub mod time_invariant;

pub use loads::LoadInputs;
pub use simulation::{
    Impulse, Propagation, TransientOptions, TransientRun, run, run_with_progress,
};

use nalgebra::Matrix4;
use serde::{Deserialize, Serialize};

pub use crate::analysis::unbalance::Unbalance;
use crate::element::bearing::BearingCoefficients;
use crate::linalg::banded::{Banded, BandedLu};
use crate::model::rotor::Rotor;
use breathing_update::Breathing;
use loads::Forcing;
use reduction::Reduction;
use simulator::{finite, internal_steps};
use step_solver::{
    DenseParts, Effective, MAX_CORRECTIONS, REUSE_TOLERANCE, StepSolver, solve_small,
};

/// Internal steps shorter than this \[s\] are taken as a Taylor step of the current motion
/// instead of a Newmark step: below it the effective matrix's $(4/h^2)M$ exceeds the stiffness
/// of the paper rotor's mesh by more than 10¹⁷, so K and D no longer change the solution, and
/// below 1e-154 s it overflows. Over such a step the state moves by less than 1e-12 of its
/// velocity and acceleration terms: the Taylor step's error, O(h³), is below rounding.
pub const SHORTEST_IMPLICIT_STEP_S: f64 = 1e-12;

/// Standard gravity [m/s²].
pub const GRAVITY_M_S2: f64 = 9.80665;

/// The weight on the free DOFs of `rotor`: gravity along −Y, $F_g = -g\,M\,\mathbf 1_v$ (the
/// consistent mass times g on every v DOF; the same load in the time core and in harmonic
/// balance).
pub fn gravity_load(rotor: &Rotor) -> Vec<f64> {
    let mass = rotor.mass_band();
    let ones: Vec<f64> = rotor
        .free_dofs
        .iter()
        .map(|&g| {
            if g % crate::element::DOF_PER_NODE == 0 {
                1.0
            } else {
                0.0
            }
        })
        .collect();
    let mut f = vec![0.0; rotor.dof_count()];
    mass.mul_add(-GRAVITY_M_S2, &ones, &mut f);
    f
}

/// How the simulation starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InitialState {
    /// Static equilibrium under gravity (if on) at zero shaft angle, at rest: no drop transient.
    #[default]
    Static,
    /// Zero displacement and velocity.
    Rest,
}

/// Options of a time simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationOptions {
    /// Gravity along −Y on or off.
    pub gravity: bool,
    /// Unbalances.
    pub unbalance: Vec<Unbalance>,
    /// Rayleigh damping ratio fitted at the first two bending modes (0: the model file's
    /// `[damping]` section, else only the bearings' damping; [`crate::analysis::damping`]).
    pub damping_ratio: f64,
    /// Initial state.
    pub initial: InitialState,
    /// Spin speed at t = 0 [rad/s].
    pub initial_speed_rad_s: f64,
    /// 0: the full finite-element model; N > 0: a Craig–Bampton model with N fixed-interface
    /// modes ([`reduction`]), every DOF of the cracked elements, bearings, disks, unbalances,
    /// the probe node and `kept_nodes` kept physically.
    #[serde(default)]
    pub reduced_modes: usize,
    /// Further mesh nodes kept physically by a reduced model (e.g. where probes read).
    #[serde(default)]
    pub kept_nodes: Vec<usize>,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        Self {
            gravity: true,
            unbalance: Vec::new(),
            damping_ratio: 0.0,
            initial: InitialState::Static,
            initial_speed_rad_s: 0.0,
            reduced_modes: 0,
            kept_nodes: Vec::new(),
        }
    }
}

/// The integrator's state: everything a rollback needs (the factorisation is derived from it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Time \[s\].
    pub time_s: f64,
    /// Shaft angle φ \[rad\].
    pub angle_rad: f64,
    /// Spin speed at `time_s` [rad/s].
    pub speed_rad_s: f64,
    /// Displacements on the free DOFs [m, rad].
    pub displacement: Vec<f64>,
    /// Velocities [m/s, rad/s].
    pub velocity: Vec<f64>,
    /// Accelerations [m/s², rad/s²].
    pub acceleration: Vec<f64>,
    /// The inputs `acceleration` satisfies the equation of motion with (None: a state saved
    /// before this was recorded, taken as consistent with whatever comes next).
    #[serde(default)]
    pub inputs: Option<LoadInputs>,
}

/// Speed over one interval: $\Omega(t) = \Omega_0 + \dot\Omega (t - t_0)$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedSegment {
    /// Speed at the start of the interval [rad/s].
    pub start_rad_s: f64,
    /// Angular acceleration [rad/s²] (0: speed held).
    pub acceleration_rad_s2: f64,
}

impl SpeedSegment {
    /// Constant speed.
    pub fn constant(speed_rad_s: f64) -> Self {
        Self {
            start_rad_s: speed_rad_s,
            acceleration_rad_s2: 0.0,
        }
    }
}

/// What the simulator reports at one instant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outputs {
    /// Time \[s\].
    pub time_s: f64,
    /// Shaft angle \[rad\].
    pub angle_rad: f64,
    /// Spin speed [rad/s].
    pub speed_rad_s: f64,
    /// Probe node (the first disk, else the node nearest midspan): $v, w$ \[m\].
    pub probe_displacement_m: [f64; 2],
    /// Probe node: $\dot v, \dot w$ [m/s].
    pub probe_velocity_m_s: [f64; 2],
    /// Probe node: $\ddot v, \ddot w$ [m/s²] (the integrator's acceleration).
    pub probe_acceleration_m_s2: [f64; 2],
    /// Probe node: tilts $\beta, \Gamma$ \[rad\] (rotations about Y and Z; docs/physics.md §3).
    pub probe_tilt_rad: [f64; 2],
    /// Force each bearing transmits to its support along Y and Z, $K_b q + C_b\dot q$ \[N\]
    /// (positive along +Y/+Z when the journal moves that way).
    pub bearing_force_n: Vec<[f64; 2]>,
    /// Journal displacement at each bearing node along Y and Z \[m\].
    pub bearing_displacement_m: Vec<[f64; 2]>,
    /// Journal velocity at each bearing node along Y and Z [m/s].
    pub bearing_velocity_m_s: Vec<[f64; 2]>,
    /// Opening of each crack in [0, 1] (rotor order).
    pub crack_opening: Vec<f64>,
}

/// Time integrator for one rotor.
#[derive(Debug, Clone)]
pub struct Simulator {
    rotor: Rotor,
    options: SimulationOptions,
    /// the Craig–Bampton basis when the model is reduced: then every matrix, vector and index
    /// below is in reduced coordinates
    reduction: Option<std::sync::Arc<Reduction>>,
    /// a reduced model's $T^TKT$ and $T^TCT$ with the bearings at `initial_speed_rad_s`, and
    /// those bearings' coefficients: bearings act on kept DOFs only, so at another speed the
    /// reduced K and C are these plus the bearings' change at their coordinates (no projection
    /// per speed)
    reduced_kc: Option<std::sync::Arc<(Banded, Banded, Vec<BearingCoefficients>)>>,
    mass: Banded,
    gyroscopic: Banded,
    /// V-plane rows of G
    k_st: Banded,
    structural: Option<Banded>,
    breathing: Breathing,
    basis: Vec<Vec<f64>>,
    gravity_force: Vec<f64>,
    probe_node: usize,
    probe_dofs: [Option<usize>; 2],
    bearing_dofs: Vec<[Option<usize>; 2]>,
    state: State,
    effective: Option<Effective>,
    /// (key, K + (2/h)(C + C_s) + (4/h²)M, C + C_s) for the current step and speed
    static_part: Option<([f64; 2], Banded, Banded)>,
    /// the same and M, G, K_st as dense matrices, for a reduced model
    dense_parts: Option<DenseParts>,
    /// a reduced model's step in complex modal coordinates at one (Ω, h), for held speeds
    /// (None inside: no usable modal basis there)
    modal: Option<(
        [f64; 2],
        Option<std::sync::Arc<modal_step::ModalPropagator>>,
    )>,
    /// some bearing's coefficients depend on the speed
    speed_dependent: bool,
    /// factorised mass matrix, for accelerations consistent with new inputs
    mass_lu: Option<BandedLu>,
    /// external loads (each bearing node's force, then the probe node's moment), each a value
    /// at its time of setting and a rate
    external: Vec<Forcing>,
    /// the two DOFs each external load acts on
    external_dofs: Vec<[Option<usize>; 2]>,
    /// over a speed ramp, solve with the factorisation of a nearby speed and correct
    /// (`step_solver::Effective`); off: factorise at every new speed
    reuse_factorisation: bool,
    /// effective matrices factorised so far (a diagnostic)
    factorisations: usize,
    // work space
    rhs: Vec<f64>,
    tmp: Vec<f64>,
    /// two vectors for the ramp's corrections
    correction: Vec<f64>,
    kernels: Vec<Matrix4<f64>>,
    small: Vec<f64>,
}
