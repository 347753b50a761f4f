//! Time response of a rotor whose spin speed may change and whose cracks breathe as it turns.
//!
//! Equation of motion on the free DOFs (our sign convention, see the crate docs):
//! $$M\ddot q + (C + C_s + \Omega G)\dot q + (K(\varphi) + \dot\Omega K_{st})q = F_u + F_g + F_{ext},$$
//! * $\varphi(t) = \int\Omega\,dt$, the shaft angle; every crack's orientation is $\theta_0 + \varphi$
//!   and $K(\varphi)$ follows the rotor's breathing law ([`breathing`]);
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

pub mod breathing;
pub mod exact;
pub mod modal_step;
pub mod record;
pub mod reduction;
pub mod ring_down;
pub mod sensors;
pub mod spin_drive;

pub use record::{Impulse, Propagation, TransientOptions, TransientRun, run, run_with_progress};

use nalgebra::Matrix4;
use serde::{Deserialize, Serialize};

use crate::analysis::damping::RayleighDamping;
pub use crate::analysis::unbalance::Unbalance;
use crate::element::DOF_PER_NODE;
use crate::element::bearing::BearingCoefficients;
use crate::error::{Error, Result};
use crate::linalg::banded::{Banded, BandedLu, mul_add_pair};
use crate::model::rotor::Rotor;
use breathing::Breathing;
use reduction::Reduction;

/// Internal steps shorter than this \[s\] are taken as a Taylor step of the current motion
/// instead of a Newmark step: below it the effective matrix's $(4/h^2)M$ exceeds the stiffness
/// of the paper rotor's mesh by more than 10¹⁷, so K and D no longer change the solution, and
/// below 1e-154 s it overflows. Over such a step the state moves by less than 1e-12 of its
/// velocity and acceleration terms: the Taylor step's error, O(h³), is below rounding.
pub const SHORTEST_IMPLICIT_STEP_S: f64 = 1e-12;

/// Standard gravity [m/s²].
pub const GRAVITY_M_S2: f64 = 9.80665;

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
    /// Rayleigh damping ratio (0: only the bearings' damping).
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

impl LoadInputs {
    /// The same speed, rate and probe force (the speed up to the rounding of a speed ramp's end
    /// point, 1e-12 relative); the external loads are compared by the simulator.
    pub fn agrees_with(
        &self,
        speed_rad_s: f64,
        acceleration_rad_s2: f64,
        probe_force_n: [f64; 2],
    ) -> bool {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0);
        close(self.speed_rad_s, speed_rad_s)
            && self.acceleration_rad_s2 == acceleration_rad_s2
            && self.probe_force_n == probe_force_n
    }
}

/// The inputs at one instant: what the equation of motion needs besides the state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoadInputs {
    /// Spin speed [rad/s].
    pub speed_rad_s: f64,
    /// Angular acceleration [rad/s²].
    pub acceleration_rad_s2: f64,
    /// External force at the probe node along Y and Z \[N\].
    pub probe_force_n: [f64; 2],
    /// External loads: the force at each bearing node along Y and Z \[N\], then the moment
    /// at the probe node about Y and Z \[N m\] (empty: none).
    #[serde(default)]
    pub external: Vec<[f64; 2]>,
}

/// One external load pair: its value at `origin_s` and its rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Forcing {
    value: [f64; 2],
    rate: [f64; 2],
    origin_s: f64,
}

impl Forcing {
    fn new(value: [f64; 2], rate: [f64; 2], origin_s: f64) -> Self {
        Self {
            value,
            rate,
            origin_s,
        }
    }

    fn at(&self, t_s: f64) -> [f64; 2] {
        let dt = t_s - self.origin_s;
        [
            self.value[0] + self.rate[0] * dt,
            self.value[1] + self.rate[1] * dt,
        ]
    }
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

/// Factorised effective matrix at one (Ω, Ω̇, h).
#[derive(Debug, Clone)]
struct Effective {
    key: [f64; 3],
    /// solves with the effective matrix S
    solver: StepSolver,
    /// $W = S^{-1}U$ (columns)
    w: Vec<Vec<f64>>,
    /// $Z = U^TW$, row-major 4m × 4m
    z: Vec<f64>,
    bearings: Vec<BearingCoefficients>,
}

/// How a step solves with S: band LU for the full model; dense products for a reduced model,
/// whose matrices are full (dense products beat band sweeps and triangular solves there).
#[derive(Debug, Clone)]
enum StepSolver {
    Band {
        lu: Box<BandedLu>,
        /// $D = C + C_s + \Omega G$
        damping: Banded,
    },
    Dense(DenseStep),
}

impl StepSolver {
    /// `b` ← $S^{-1}b$.
    fn solve(&self, b: &mut [f64]) {
        match self {
            StepSolver::Band { lu, .. } => lu.solve_in_place(b),
            StepSolver::Dense(d) => d.solve_alone(b),
        }
    }
}

/// A reduced model's matrices as dense row-major ones, the speed-independent parts of S and D
/// made once per step length (and per speed when a bearing is tabulated against it).
#[derive(Debug, Clone)]
struct DenseParts {
    key: [f64; 2],
    r: usize,
    /// K + (2/h)(C + C_s) + (4/h²)M (r × r)
    base: Vec<f64>,
    /// $[M\;\; C + C_s]$ (r × 2r)
    mass_damping: Vec<f64>,
    gyroscopic: Vec<f64>,
    k_st: Vec<f64>,
}

impl DenseParts {
    fn new(
        key: [f64; 2],
        base: &Banded,
        damping: &Banded,
        mass: &Banded,
        g: &Banded,
        k_st: &Banded,
    ) -> Self {
        let r = base.size();
        let dense = |m: &Banded| {
            let mut a = vec![0.0; r * r];
            for i in 0..r {
                let (lo, row) = m.row(i);
                a[i * r + lo..i * r + lo + row.len()].copy_from_slice(row);
            }
            a
        };
        let (m, c) = (dense(mass), dense(damping));
        let mut mass_damping = vec![0.0; 2 * r * r];
        for i in 0..r {
            mass_damping[2 * i * r..(2 * i + 1) * r].copy_from_slice(&m[i * r..(i + 1) * r]);
            mass_damping[(2 * i + 1) * r..(2 * i + 2) * r].copy_from_slice(&c[i * r..(i + 1) * r]);
        }
        Self {
            key,
            r,
            base: dense(base),
            mass_damping,
            gyroscopic: dense(g),
            k_st: dense(k_st),
        }
    }
}

/// A reduced model's step as two dense matrix–vector products (faer's, vectorised for the CPU
/// it runs on): the right-hand side $f + [M\;\; D](x_1, x_2)$, then $S^{-1}$ times it, with
/// $S^{-1}$ formed once per (Ω, Ω̇, h) by Gauss–Jordan elimination. A new speed costs one
/// r × r inversion and no r × r × r products.
#[derive(Debug, Clone)]
struct DenseStep {
    /// $S^{-1}$, row-major (r × r): each product is r dot products over contiguous rows
    /// (faster than column updates at these sizes, measured)
    inverse: Vec<f64>,
    /// $[M\;\; D]$, row-major (r × 2r)
    mass_damping: Vec<f64>,
    /// (x₁, x₂), then the right-hand side
    input: Vec<f64>,
}

impl DenseStep {
    fn new(parts: &DenseParts, speed: f64, accel: f64, h: f64) -> Result<Self> {
        let r = parts.r;
        let g = 2.0 * speed / h;
        let mut inverse: Vec<f64> = parts
            .base
            .iter()
            .zip(&parts.gyroscopic)
            .zip(&parts.k_st)
            .map(|((b, gy), k)| b + g * gy + accel * k)
            .collect();
        crate::linalg::small_dense::invert_in_place(&mut inverse, r).map_err(|_| {
            Error::numerical("reduced time step", "the effective matrix is singular")
        })?;
        let mut mass_damping = parts.mass_damping.clone();
        if speed != 0.0 {
            for (i, gy) in parts.gyroscopic.chunks_exact(r).enumerate() {
                let d = &mut mass_damping[(2 * i + 1) * r..(2 * i + 2) * r];
                for (x, y) in d.iter_mut().zip(gy) {
                    *x += speed * y;
                }
            }
        }
        Ok(Self {
            inverse,
            mass_damping,
            input: vec![0.0; 2 * r],
        })
    }

    /// `b` ← $S^{-1}b$ (for the Woodbury columns, not per step).
    fn solve_alone(&self, b: &mut [f64]) {
        let x: Vec<f64> = self
            .inverse
            .chunks_exact(b.len())
            .map(|row| row.iter().zip(b.iter()).map(|(a, y)| a * y).sum())
            .collect();
        b.copy_from_slice(&x);
    }

    /// `rhs` ← $S^{-1}(\mathrm{rhs} + Mx_1 + Dx_2)$.
    fn solve(&mut self, x1: &[f64], x2: &[f64], rhs: &mut [f64]) {
        use faer::linalg::matmul::matmul;
        let r = rhs.len();
        self.input[..r].copy_from_slice(x1);
        self.input[r..].copy_from_slice(x2);
        // a row-major matrix is the column-major storage of its transpose
        matmul(
            faer::ColMut::from_slice_mut(rhs).as_mat_mut(),
            faer::Accum::Add,
            faer::MatRef::from_column_major_slice(&self.mass_damping, 2 * r, r).transpose(),
            faer::ColRef::from_slice(&self.input).as_mat(),
            1.0,
            faer::Par::Seq,
        );
        let b = &mut self.input[..r];
        b.copy_from_slice(rhs);
        matmul(
            faer::ColMut::from_slice_mut(rhs).as_mat_mut(),
            faer::Accum::Replace,
            faer::MatRef::from_column_major_slice(&self.inverse, r, r).transpose(),
            faer::ColRef::from_slice(b).as_mat(),
            1.0,
            faer::Par::Seq,
        );
    }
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
    // work space
    rhs: Vec<f64>,
    tmp: Vec<f64>,
    kernels: Vec<Matrix4<f64>>,
    small: Vec<f64>,
}

/// The equal internal steps that fill a communication step of `duration_s`: as few as keep
/// each no longer than `max_step_s`, and exactly `max_step_s` long when that divides the
/// duration (to 1e-9), so that results do not depend on the communication step. Returns
/// (count, length).
fn internal_steps(duration_s: f64, max_step_s: f64) -> Result<(usize, f64)> {
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(Error::invalid(
            "step size",
            duration_s,
            "must be positive and finite",
        ));
    }
    if !(max_step_s.is_finite() && max_step_s > 0.0) {
        return Err(Error::invalid(
            "max_internal_step_s",
            max_step_s,
            "must be positive and finite",
        ));
    }
    let steps = (duration_s / max_step_s * (1.0 - 1e-9)).ceil().max(1.0);
    if steps > 1e9 {
        return Err(Error::invalid(
            "step size",
            duration_s,
            format!("needs {steps:e} internal steps of {max_step_s} s"),
        ));
    }
    let steps = steps as usize;
    let mut h = duration_s / steps as f64;
    if (h - max_step_s).abs() <= 1e-9 * max_step_s {
        h = max_step_s;
    }
    Ok((steps, h))
}

fn finite(name: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(name, v, "must be finite"))
    }
}

impl Simulator {
    /// Prepare a simulation of `rotor` (tabulates the breathing cracks, fits the damping,
    /// computes the initial state).
    pub fn new(rotor: &Rotor, options: SimulationOptions) -> Result<Self> {
        finite("initial_speed_rad_s", options.initial_speed_rad_s)?;
        for (i, u) in options.unbalance.iter().enumerate() {
            if u.node >= rotor.node_count() {
                return Err(Error::invalid(
                    format!("unbalance[{i}].node"),
                    u.node,
                    format!("the mesh has nodes 0..{}", rotor.node_count() - 1),
                ));
            }
            finite(&format!("unbalance[{i}].amount_kg_m"), u.amount_kg_m)?;
            finite(&format!("unbalance[{i}].phase_rad"), u.phase_rad)?;
        }
        let n = rotor.dof_count();
        let structural = if options.damping_ratio != 0.0 || !options.damping_ratio.is_finite() {
            Some(RayleighDamping::fit(rotor, options.damping_ratio)?.matrix(rotor)?)
        } else {
            None
        };
        if rotor.has_speed_dependent_mass() {
            return Err(Error::invalid(
                "bearing added mass",
                "tabulated against speed",
                "the time response takes a speed-independent mass matrix: give the bearings' \
                 and seals' added mass as one value each",
            ));
        }
        let mass = rotor.mass_band().clone();
        let gyroscopic = rotor.gyroscopic_band().clone();
        let mut k_st = Banded::zeros(n, gyroscopic.band());
        for (r, &g) in rotor.free_dofs.iter().enumerate() {
            if matches!(g % DOF_PER_NODE, 0 | 3) {
                let (lo, row) = gyroscopic.row(r);
                for (t, v) in row.iter().enumerate() {
                    if *v != 0.0 {
                        k_st.add(r, lo + t, *v)?;
                    }
                }
            }
        }
        let mut gravity_force = vec![0.0; n];
        if options.gravity {
            let ones: Vec<f64> = rotor
                .free_dofs
                .iter()
                .map(|&g| if g % DOF_PER_NODE == 0 { 1.0 } else { 0.0 })
                .collect();
            mass.mul_add(-GRAVITY_M_S2, &ones, &mut gravity_force);
        }
        let probe_node = crate::analysis::stations::reference_node(rotor);
        let mut breathing = Breathing::new(rotor)?;
        let (mut mass, mut gyroscopic, mut k_st, mut structural, mut gravity_force) =
            (mass, gyroscopic, k_st, structural, gravity_force);
        let reduction = if options.reduced_modes > 0 {
            let red = Self::basis_for(rotor, &options, probe_node, &gravity_force)?;
            mass = red.project(&mass)?;
            gyroscopic = red.project(&gyroscopic)?;
            k_st = red.project(&k_st)?;
            if let Some(s) = &structural {
                structural = Some(red.project(s)?);
            }
            gravity_force = red.project_vector(&gravity_force);
            breathing = breathing.remapped(|d| red.kept(d))?;
            Some(std::sync::Arc::new(red))
        } else {
            None
        };
        let n = reduction.as_ref().map_or(n, |r| r.size());
        let index = |node: usize, local: usize| match &reduction {
            Some(r) => rotor.reduced(node, local).and_then(|d| r.kept(d)),
            None => rotor.reduced(node, local),
        };
        let basis = breathing.basis(n);
        let m4 = 4 * breathing.element_count();
        let mut sim = Self {
            options,
            mass,
            gyroscopic,
            k_st,
            structural,
            basis,
            gravity_force,
            probe_node,
            probe_dofs: [index(probe_node, 0), index(probe_node, 1)],
            bearing_dofs: rotor
                .bearing_nodes
                .iter()
                .map(|&b| [index(b, 0), index(b, 1)])
                .collect(),
            kernels: vec![Matrix4::zeros(); breathing.element_count()],
            breathing,
            state: State {
                time_s: 0.0,
                angle_rad: 0.0,
                speed_rad_s: 0.0,
                displacement: vec![0.0; n],
                velocity: vec![0.0; n],
                acceleration: vec![0.0; n],
                inputs: None,
            },
            effective: None,
            mass_lu: None,
            external: vec![Forcing::default(); rotor.bearing_nodes.len() + 1],
            external_dofs: rotor
                .bearing_nodes
                .iter()
                .map(|&b| [index(b, 0), index(b, 1)])
                .chain([[index(probe_node, 2), index(probe_node, 3)]])
                .collect(),
            static_part: None,
            dense_parts: None,
            modal: None,
            speed_dependent: rotor
                .definition
                .bearings
                .iter()
                .any(|(_, b)| !b.speeds_rad_s.is_empty()),
            rhs: vec![0.0; n],
            tmp: vec![0.0; 2 * n],
            small: vec![0.0; m4 * (m4 + 2)],
            rotor: rotor.clone(),
            reduced_kc: None,
            reduction,
        };
        if let Some(red) = &sim.reduction {
            let speed = sim.options.initial_speed_rad_s;
            let (k, c) = rotor.stiffness_damping_band(speed)?;
            let bearings = rotor
                .definition
                .bearings
                .iter()
                .map(|(_, b)| b.at(speed))
                .collect::<Result<Vec<_>>>()?;
            sim.reduced_kc = Some(std::sync::Arc::new((
                red.project(&k)?,
                red.project(&c)?,
                bearings,
            )));
        }
        sim.initialise()?;
        Ok(sim)
    }

    /// The Craig–Bampton basis of a reduced simulation: every DOF of the cracked elements'
    /// nodes, the probe node and the options' extra nodes kept, and v, w of the bearings and
    /// seals (their forces act there) and of the unbalances; `options.reduced_modes`
    /// fixed-interface modes; gravity's static vector and the residual-inertia vectors.
    fn basis_for(
        rotor: &Rotor,
        options: &SimulationOptions,
        probe_node: usize,
        gravity_force: &[f64],
    ) -> Result<Reduction> {
        for (i, &node) in options.kept_nodes.iter().enumerate() {
            if node >= rotor.node_count() {
                return Err(Error::invalid(
                    format!("kept_nodes[{i}]"),
                    node,
                    format!("the mesh has nodes 0..{}", rotor.node_count() - 1),
                ));
            }
        }
        let all = |node: usize| (0..DOF_PER_NODE).map(move |local| (node, local));
        let translations = |node: usize| [(node, 0), (node, 1)];
        let kept: Vec<(usize, usize)> = rotor
            .cracks
            .iter()
            .flat_map(|c| all(c.element).chain(all(c.element + 1)))
            .chain(all(probe_node))
            .chain(options.kept_nodes.iter().flat_map(|&n| all(n)))
            .chain(rotor.bearing_nodes.iter().flat_map(|&n| translations(n)))
            .chain(options.unbalance.iter().flat_map(|u| translations(u.node)))
            .collect();
        let loads: Vec<&[f64]> = if options.gravity {
            vec![gravity_force]
        } else {
            Vec::new()
        };
        Reduction::craig_bampton(rotor, &kept, options.reduced_modes, &loads)
    }

    /// The number of coordinates integrated: the free DOFs, or the reduced model's size.
    pub fn dof_count(&self) -> usize {
        self.reduction
            .as_ref()
            .map_or(self.rotor.dof_count(), |r| r.size())
    }

    /// The Craig–Bampton basis when the model is reduced.
    pub fn reduction(&self) -> Option<&Reduction> {
        self.reduction.as_deref()
    }

    /// The coordinate of DOF `local` (0–3: v, w, β, Γ) of mesh node `node`: its free-DOF index,
    /// or in a reduced model its reduced index when the node is kept (None: constrained, or an
    /// interior DOF of a reduced model).
    pub fn index(&self, node: usize, local: usize) -> Option<usize> {
        let d = self.rotor.reduced(node, local)?;
        match &self.reduction {
            Some(r) => r.kept(d),
            None => Some(d),
        }
    }

    /// K and C (bearings, seals) at `speed_rad_s` in the simulated coordinates.
    pub(super) fn stiffness_damping(&self, speed_rad_s: f64) -> Result<(Banded, Banded)> {
        let Some(base) = &self.reduced_kc else {
            return self.rotor.stiffness_damping_band(speed_rad_s);
        };
        let (k0, c0, bearings0) = base.as_ref();
        let (mut k, mut c) = (k0.clone(), c0.clone());
        if self.speed_dependent && speed_rad_s != self.options.initial_speed_rad_s {
            let bearings = self.rotor.definition.bearings.iter().map(|(_, b)| b);
            for ((b, at0), &node) in bearings.zip(bearings0).zip(&self.rotor.bearing_nodes) {
                let now = b.at(speed_rad_s)?;
                for (r, ra) in (0..2).filter_map(|a| Some((a, self.index(node, a)?))) {
                    for (s, sb) in (0..2).filter_map(|a| Some((a, self.index(node, a)?))) {
                        let dk = now.stiffness_n_m[(r, s)] - at0.stiffness_n_m[(r, s)];
                        let dc = now.damping_ns_m[(r, s)] - at0.damping_ns_m[(r, s)];
                        k.add(ra, sb, dk)?;
                        c.add(ra, sb, dc)?;
                    }
                }
            }
        }
        Ok((k, c))
    }

    /// The displacement of every free DOF [m, rad] (the state itself for the full model, its
    /// expansion $Tp$ for a reduced one).
    pub fn free_displacement(&self) -> std::borrow::Cow<'_, [f64]> {
        match &self.reduction {
            Some(r) => std::borrow::Cow::Owned(r.expand(&self.state.displacement)),
            None => std::borrow::Cow::Borrowed(&self.state.displacement),
        }
    }

    fn initialise(&mut self) -> Result<()> {
        let n = self.dof_count();
        let speed = self.options.initial_speed_rad_s;
        self.state = State {
            time_s: 0.0,
            angle_rad: 0.0,
            speed_rad_s: speed,
            displacement: vec![0.0; n],
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            inputs: None,
        };
        if self.options.initial == InitialState::Static && self.options.gravity {
            let (k, _) = self.stiffness_damping(speed)?;
            let lu = BandedLu::factor(&k).map_err(|_| {
                Error::Unsolvable(
                    "no static equilibrium under gravity: nothing supports the shaft \
                     (start from rest instead)"
                        .into(),
                )
            })?;
            let mut u = self.gravity_force.clone();
            lu.solve_in_place(&mut u);
            self.state.displacement = u;
        }
        self.external = vec![Forcing::default(); self.external_dofs.len()];
        self.consistent_acceleration(LoadInputs {
            speed_rad_s: speed,
            acceleration_rad_s2: 0.0,
            probe_force_n: [0.0, 0.0],
            external: self.external_at(0.0),
        })
    }

    /// External forces at the bearing nodes along Y and Z \[N\], one pair per bearing (an
    /// external bearing model's reaction on the journal), from now on changing at `rates_n_s`
    /// [N/s]; they act from the current instant (see [`Simulator::step_ramp`]).
    pub fn set_bearing_forces(
        &mut self,
        forces_n: &[[f64; 2]],
        rates_n_s: &[[f64; 2]],
    ) -> Result<()> {
        let count = self.rotor.bearing_nodes.len();
        if forces_n.len() != count || rates_n_s.len() != count {
            return Err(Error::invalid(
                "bearing forces",
                forces_n.len(),
                format!("the model has {count} bearing(s): one force pair (and rate) each"),
            ));
        }
        for f in forces_n.iter().chain(rates_n_s) {
            finite("bearing force", f[0])?;
            finite("bearing force", f[1])?;
        }
        let t = self.state.time_s;
        for ((e, f), r) in self.external.iter_mut().zip(forces_n).zip(rates_n_s) {
            *e = Forcing::new(*f, *r, t);
        }
        Ok(())
    }

    /// An external moment at the probe node about Y and Z \[N m\] (it bends the V plane through
    /// Γ and the W plane through β), from now on changing at `rates_n_m_s` [N m/s].
    pub fn set_probe_moment(&mut self, moment_n_m: [f64; 2], rates_n_m_s: [f64; 2]) -> Result<()> {
        for v in moment_n_m.iter().chain(&rates_n_m_s) {
            finite("probe moment", *v)?;
        }
        let t = self.state.time_s;
        if let Some(e) = self.external.last_mut() {
            *e = Forcing::new(moment_n_m, rates_n_m_s, t);
        }
        Ok(())
    }

    /// The external loads at time `t_s`.
    fn external_at(&self, t_s: f64) -> Vec<[f64; 2]> {
        self.external.iter().map(|e| e.at(t_s)).collect()
    }

    /// Make the acceleration consistent with the current displacement, velocity and the inputs
    /// it was last computed with (after a state from another model was set, e.g. a static
    /// equilibrium found with other bearings).
    pub fn recompute_acceleration(&mut self) -> Result<()> {
        let inputs = self.state.inputs.clone().unwrap_or(LoadInputs {
            speed_rad_s: self.state.speed_rad_s,
            acceleration_rad_s2: 0.0,
            probe_force_n: [0.0, 0.0],
            external: self.external_at(self.state.time_s),
        });
        self.consistent_acceleration(inputs)
    }

    /// Set the acceleration from the equation of motion at the current displacement, velocity
    /// and angle with the inputs `inputs`:
    /// $M a = F(\varphi, \Omega, \dot\Omega) - (C + C_s + \Omega G)\dot q - (K(\varphi) + \dot\Omega K_{st}) q$.
    /// A step whose inputs differ from those the acceleration was computed with starts from
    /// this one (one band solve with M), so that an input acts from the instant it is set
    /// rather than half a step later (the trapezoidal rule would average the old and new
    /// forces over the first step).
    fn consistent_acceleration(&mut self, inputs: LoadInputs) -> Result<()> {
        let n = self.dof_count();
        let (speed, accel) = (inputs.speed_rad_s, inputs.acceleration_rad_s2);
        let angle = self.state.angle_rad;
        let mut f = vec![0.0; n];
        self.load(angle, speed, accel, inputs.probe_force_n, &mut f);
        self.add_external(&inputs.external, &mut f);
        let (k, c) = self.stiffness_damping(speed)?;
        let (u, v) = (&self.state.displacement, &self.state.velocity);
        k.mul_add(-1.0, u, &mut f);
        if accel != 0.0 {
            self.k_st.mul_add(-accel, u, &mut f);
        }
        c.mul_add(-1.0, v, &mut f);
        if let Some(s) = &self.structural {
            s.mul_add(-1.0, v, &mut f);
        }
        if speed != 0.0 {
            self.gyroscopic.mul_add(-speed, v, &mut f);
        }
        if !self.breathing.is_empty() {
            self.breathing.kernel_changes(angle, &mut self.kernels)?;
            let m4 = 4 * self.kernels.len();
            let mut p = vec![0.0; m4];
            self.breathing.project(u, &mut p);
            let mut dk = vec![0.0; m4];
            for (e, k) in self.kernels.iter().enumerate() {
                for i in 0..4 {
                    dk[4 * e + i] = -(0..4).map(|j| k[(i, j)] * p[4 * e + j]).sum::<f64>();
                }
            }
            self.breathing.lift_add(&dk, &mut f);
        }
        if self.mass_lu.is_none() {
            self.mass_lu = Some(BandedLu::factor(&self.mass)?);
        }
        self.mass_lu
            .as_ref()
            .expect("factorised above")
            .solve_in_place(&mut f);
        if f.iter().any(|x| !x.is_finite()) {
            return Err(Error::numerical(
                "time step",
                "the acceleration is no longer finite",
            ));
        }
        self.state.acceleration = f;
        self.state.inputs = Some(inputs);
        Ok(())
    }

    /// An ideal impulse (a hammer blow shorter than any step) of `impulse_n_s` along Y and Z
    /// \[N s\] at mesh node `node`, now: the velocity jumps by $M^{-1} J$ (momentum balance over
    /// a vanishing duration, displacements unchanged) and the acceleration is made consistent
    /// with the new velocity. An impulse on a constrained DOF (a rigid support) does nothing
    /// there.
    pub fn apply_impulse(&mut self, node: usize, impulse_n_s: [f64; 2]) -> Result<()> {
        if node >= self.rotor.node_count() {
            return Err(Error::invalid(
                "impulse node",
                node,
                format!("the mesh has nodes 0..{}", self.rotor.node_count() - 1),
            ));
        }
        if impulse_n_s.iter().any(|j| !j.is_finite()) {
            return Err(Error::invalid(
                "impulse_n_s",
                format!("{impulse_n_s:?}"),
                "must be finite",
            ));
        }
        let mut jump = self.translation_load(node, impulse_n_s);
        if self.mass_lu.is_none() {
            self.mass_lu = Some(BandedLu::factor(&self.mass)?);
        }
        self.mass_lu
            .as_ref()
            .expect("factorised above")
            .solve_in_place(&mut jump);
        for (v, dv) in self.state.velocity.iter_mut().zip(&jump) {
            *v += dv;
        }
        self.recompute_acceleration()
    }

    /// A load `force` along Y and Z at mesh node `node` as a vector of the simulated
    /// coordinates: on the free DOFs, or $T^Tf$ in a reduced model (a kept node's DOFs are
    /// coordinates themselves; an interior node loads the modes through its rows of T).
    pub fn translation_load(&self, node: usize, force: [f64; 2]) -> Vec<f64> {
        let mut f = vec![0.0; self.dof_count()];
        let mut full = self
            .reduction
            .as_ref()
            .map(|red| vec![0.0; red.full_size()]);
        for (axis, value) in force.iter().enumerate() {
            if let Some(d) = self.rotor.reduced(node, axis) {
                match &mut full {
                    Some(v) => v[d] += value,
                    None => f[d] += value,
                }
            }
        }
        if let (Some(red), Some(v)) = (&self.reduction, full) {
            f = red.project_vector(&v);
        }
        f
    }

    /// The rotor being simulated.
    pub fn rotor(&self) -> &Rotor {
        &self.rotor
    }

    /// The options.
    pub fn options(&self) -> &SimulationOptions {
        &self.options
    }

    /// Current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Restore a state (from [`Simulator::state`] of this simulator or one built alike).
    pub fn set_state(&mut self, state: State) -> Result<()> {
        let n = self.dof_count();
        if [&state.displacement, &state.velocity, &state.acceleration]
            .iter()
            .any(|v| v.len() != n)
        {
            return Err(Error::invalid(
                "state",
                "vectors of the wrong length",
                format!(
                    "this simulation has {n} coordinates ({})",
                    if self.reduction.is_some() {
                        "a reduced model"
                    } else {
                        "the free DOFs"
                    }
                ),
            ));
        }
        let all = [state.time_s, state.angle_rad, state.speed_rad_s];
        if all
            .iter()
            .chain(&state.displacement)
            .chain(&state.velocity)
            .chain(&state.acceleration)
            .any(|v| !v.is_finite())
        {
            return Err(Error::invalid("state", "non-finite", "must be finite"));
        }
        self.state = state;
        Ok(())
    }

    /// Back to the initial state.
    pub fn reset(&mut self) -> Result<()> {
        self.initialise()
    }

    /// The probe node (first disk, else midspan).
    pub fn probe_node(&self) -> usize {
        self.probe_node
    }

    /// Unbalance, gravity and external probe force at angle `angle`, speed `speed`,
    /// acceleration `accel`, written into `f`.
    fn load(&self, angle: f64, speed: f64, accel: f64, probe_force_n: [f64; 2], f: &mut [f64]) {
        f.copy_from_slice(&self.gravity_force);
        for u in &self.options.unbalance {
            let (s, c) = (angle + u.phase_rad).sin_cos();
            let fv = u.amount_kg_m * (speed * speed * c + accel * s);
            let fw = u.amount_kg_m * (speed * speed * s - accel * c);
            if let Some(r) = self.index(u.node, 0) {
                f[r] += fv;
            }
            if let Some(r) = self.index(u.node, 1) {
                f[r] += fw;
            }
        }
        for (d, v) in self.probe_dofs.iter().zip(probe_force_n) {
            if let Some(r) = d {
                f[*r] += v;
            }
        }
    }

    /// Add the external loads `loads` (see [`LoadInputs::external`]) to `f`.
    fn add_external(&self, loads: &[[f64; 2]], f: &mut [f64]) {
        for (dofs, force) in self.external_dofs.iter().zip(loads) {
            for (d, v) in dofs.iter().zip(force) {
                if let Some(r) = d {
                    f[*r] += v;
                }
            }
        }
    }

    fn effective(&mut self, speed: f64, accel: f64, h: f64) -> Result<()> {
        let key = [speed, accel, h];
        if self.effective.as_ref().is_some_and(|e| e.key == key) {
            return Ok(());
        }
        // K + (2/h)(C + C_s) + (4/h²)M and C + C_s change only with h, and with the speed when
        // a bearing's coefficients are tabulated against it
        let static_key = [if self.speed_dependent { speed } else { 0.0 }, h];
        if self.static_part.as_ref().is_none_or(|s| s.0 != static_key) {
            let (k, c) = self.stiffness_damping(speed)?;
            let c_total = match &self.structural {
                Some(s) => Banded::combination(&[(1.0, &c), (1.0, s)])?,
                None => c,
            };
            let base = Banded::combination(&[
                (1.0, &k),
                (2.0 / h, &c_total),
                (4.0 / (h * h), &self.mass),
            ])?;
            self.static_part = Some((static_key, base, c_total));
        }
        let (_, base, c_total) = self.static_part.as_ref().expect("built above");
        let solver = match self.reduction {
            Some(_) => {
                if self
                    .dense_parts
                    .as_ref()
                    .is_none_or(|d| d.key != static_key)
                {
                    self.dense_parts = Some(DenseParts::new(
                        static_key,
                        base,
                        c_total,
                        &self.mass,
                        &self.gyroscopic,
                        &self.k_st,
                    ));
                }
                let parts = self.dense_parts.as_ref().expect("built above");
                StepSolver::Dense(DenseStep::new(parts, speed, accel, h)?)
            }
            None => StepSolver::Band {
                lu: Box::new(BandedLu::factor_terms(&[
                    (1.0, base),
                    (2.0 * speed / h, &self.gyroscopic),
                    (accel, &self.k_st),
                ])?),
                damping: Banded::combination(&[(1.0, c_total), (speed, &self.gyroscopic)])?,
            },
        };
        let w: Vec<Vec<f64>> = self
            .basis
            .iter()
            .map(|u| {
                let mut x = u.clone();
                solver.solve(&mut x);
                x
            })
            .collect();
        let m4 = w.len();
        let mut z = vec![0.0; m4 * m4];
        let mut col = vec![0.0; m4];
        for (j, wj) in w.iter().enumerate() {
            self.breathing.project(wj, &mut col);
            for i in 0..m4 {
                z[i * m4 + j] = col[i];
            }
        }
        let bearings = self
            .rotor
            .definition
            .bearings
            .iter()
            .map(|(_, b)| b.at(speed))
            .collect::<Result<Vec<_>>>()?;
        self.effective = Some(Effective {
            key,
            solver,
            w,
            z,
            bearings,
        });
        Ok(())
    }

    /// One internal step of length `h_s` with the speed `segment` over it and an external force
    /// at the probe node held over the step.
    pub fn step(&mut self, h_s: f64, segment: SpeedSegment, probe_force_n: [f64; 2]) -> Result<()> {
        self.step_ramp(h_s, segment, probe_force_n, probe_force_n)
    }

    /// One internal step of length `h_s` with the speed `segment` over it and an external force
    /// at the probe node going linearly from `force_start_n` to `force_end_n`. Inputs that differ
    /// from those of the state's acceleration (a value set at a communication point) act from
    /// the start of the step: the acceleration is first made consistent with them.
    pub fn step_ramp(
        &mut self,
        h_s: f64,
        segment: SpeedSegment,
        force_start_n: [f64; 2],
        force_end_n: [f64; 2],
    ) -> Result<()> {
        let probe_force_n = force_end_n;
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(Error::invalid(
                "time step",
                h_s,
                "must be positive and finite",
            ));
        }
        finite("speed_rad_s", segment.start_rad_s)?;
        finite("acceleration_rad_s2", segment.acceleration_rad_s2)?;
        for f in [force_start_n, force_end_n] {
            finite("force_v_n", f[0])?;
            finite("force_w_n", f[1])?;
        }
        let h = h_s;
        let accel = segment.acceleration_rad_s2;
        self.adopt_inputs(segment, force_start_n)?;
        let end = LoadInputs {
            speed_rad_s: segment.start_rad_s + accel * h,
            acceleration_rad_s2: accel,
            probe_force_n,
            external: self.external_at(self.state.time_s + h),
        };
        let speed1 = segment.start_rad_s + accel * h;
        let angle1 = self.state.angle_rad + segment.start_rad_s * h + 0.5 * accel * h * h;
        if h < SHORTEST_IMPLICIT_STEP_S {
            // (4/h²)M would swamp K and D below rounding, and overflows for h < 1e-154: a
            // step this short moves the state by the Taylor terms of its current motion
            let st = &mut self.state;
            let current = st
                .displacement
                .iter_mut()
                .zip(st.velocity.iter_mut())
                .zip(&st.acceleration);
            for ((u, v), a) in current {
                *u += h * *v + 0.5 * h * h * a;
                *v += h * a;
            }
            st.time_s += h;
            st.angle_rad = angle1;
            st.speed_rad_s = speed1;
            st.inputs = Some(end);
            return Ok(());
        }
        self.effective(speed1, accel, h)?;
        let mut rhs = std::mem::take(&mut self.rhs);
        let mut tmp = std::mem::take(&mut self.tmp);
        let solved = self.solve_step(
            h,
            angle1,
            speed1,
            accel,
            probe_force_n,
            &end.external,
            &mut rhs,
            &mut tmp,
        );
        if solved.is_ok() {
            let (a0, a1) = (4.0 / (h * h), 2.0 / h);
            let st = &mut self.state;
            let current = st
                .displacement
                .iter_mut()
                .zip(st.velocity.iter_mut())
                .zip(st.acceleration.iter_mut());
            for (x, ((u, v), a)) in rhs.iter().zip(current) {
                let a_new = a0 * (x - *u) - 2.0 * a1 * *v - *a;
                *v += 0.5 * h * (*a + a_new);
                *a = a_new;
                *u = *x;
            }
            st.time_s += h;
            st.angle_rad = angle1;
            st.speed_rad_s = speed1;
            st.inputs = Some(end);
        }
        self.rhs = rhs;
        self.tmp = tmp;
        solved
    }

    /// Make the acceleration consistent with the inputs at the start of a step (`segment`'s
    /// start speed and rate, the probe force `force_start_n`, the external loads now) when they
    /// differ from those it was computed with; on failure nothing changes.
    fn adopt_inputs(&mut self, segment: SpeedSegment, force_start_n: [f64; 2]) -> Result<()> {
        let accel = segment.acceleration_rad_s2;
        let t0 = self.state.time_s;
        let changed = self.state.inputs.as_ref().is_some_and(|i| {
            !i.agrees_with(segment.start_rad_s, accel, force_start_n)
                || i.external.len() != self.external.len()
                || i.external
                    .iter()
                    .zip(&self.external)
                    .any(|(a, e)| *a != e.at(t0))
        });
        if changed {
            let now = LoadInputs {
                speed_rad_s: segment.start_rad_s,
                acceleration_rad_s2: accel,
                probe_force_n: force_start_n,
                external: self.external_at(t0),
            };
            let kept = (self.state.acceleration.clone(), self.state.inputs.clone());
            if let Err(e) = self.consistent_acceleration(now) {
                (self.state.acceleration, self.state.inputs) = kept;
                return Err(e);
            }
        }
        Ok(())
    }

    /// Displacement at the end of the step into `rhs` (`tmp` is work space); the state is
    /// left untouched, so a failed step changes nothing.
    #[allow(clippy::too_many_arguments)]
    fn solve_step(
        &mut self,
        h: f64,
        angle1: f64,
        speed1: f64,
        accel: f64,
        probe_force_n: [f64; 2],
        external: &[[f64; 2]],
        rhs: &mut [f64],
        tmp: &mut [f64],
    ) -> Result<()> {
        let (a0, a1) = (4.0 / (h * h), 2.0 / h);
        self.load(angle1, speed1, accel, probe_force_n, rhs);
        self.add_external(external, rhs);
        let st = &self.state;
        // M (a0 u + (4/h) v + a) + D (a1 u + v)
        let current = st
            .displacement
            .iter()
            .zip(&st.velocity)
            .zip(&st.acceleration);
        let (x1, x2) = tmp.split_at_mut(st.displacement.len());
        for ((t1, t2), ((u, v), a)) in x1.iter_mut().zip(x2.iter_mut()).zip(current) {
            *t1 = a0 * u + 2.0 * a1 * v + a;
            *t2 = a1 * u + v;
        }
        let eff = self.effective.as_mut().expect("factorised above");
        match &mut eff.solver {
            StepSolver::Dense(d) => d.solve(x1, x2, rhs),
            StepSolver::Band { lu, damping } => {
                mul_add_pair(&self.mass, x1, damping, x2, rhs);
                lu.solve_in_place(rhs);
            }
        }
        let eff = self.effective.as_ref().expect("factorised above");
        if !self.breathing.is_empty() {
            self.breathing.kernel_changes(angle1, &mut self.kernels)?;
            woodbury(
                &self.breathing,
                &self.kernels,
                &eff.w,
                &eff.z,
                &mut self.small,
                rhs,
            )?;
        }
        if rhs.iter().any(|v| !v.is_finite()) {
            return Err(Error::numerical(
                "time step",
                "the response is no longer finite",
            ));
        }
        Ok(())
    }

    /// Advance by `duration_s` in equal internal steps no longer than `max_step_s` (exactly
    /// `max_step_s` when the duration is a multiple of it, so that results do not depend on
    /// how a run is cut into intervals), with the speed `segment` and the probe force held.
    pub fn advance(
        &mut self,
        duration_s: f64,
        max_step_s: f64,
        segment: SpeedSegment,
        probe_force_n: [f64; 2],
    ) -> Result<()> {
        self.advance_ramp(duration_s, max_step_s, segment, probe_force_n, [0.0, 0.0])
    }

    /// [`Simulator::advance`] with the probe force starting at `probe_force_n` and changing at
    /// `probe_force_rate_n_s` [N/s] over the interval (an input with its first derivative).
    pub fn advance_ramp(
        &mut self,
        duration_s: f64,
        max_step_s: f64,
        segment: SpeedSegment,
        probe_force_n: [f64; 2],
        probe_force_rate_n_s: [f64; 2],
    ) -> Result<()> {
        finite("force_v_n derivative", probe_force_rate_n_s[0])?;
        finite("force_w_n derivative", probe_force_rate_n_s[1])?;
        let (steps, h) = internal_steps(duration_s, max_step_s)?;
        let t_end = self.state.time_s + duration_s;
        for k in 0..steps {
            let seg = SpeedSegment {
                start_rad_s: segment.start_rad_s + segment.acceleration_rad_s2 * (k as f64 * h),
                acceleration_rad_s2: segment.acceleration_rad_s2,
            };
            let force_at = |t: f64| {
                [
                    probe_force_n[0] + probe_force_rate_n_s[0] * t,
                    probe_force_n[1] + probe_force_rate_n_s[1] * t,
                ]
            };
            self.step_ramp(h, seg, force_at(k as f64 * h), force_at((k + 1) as f64 * h))?;
        }
        self.state.time_s = t_end;
        Ok(())
    }

    /// Outputs at the current state.
    pub fn outputs(&self) -> Outputs {
        let st = &self.state;
        let get = |v: &[f64], d: Option<usize>| d.map_or(0.0, |r| v[r]);
        let bearings: Vec<BearingCoefficients> = match &self.effective {
            Some(e) if e.key[0] == st.speed_rad_s => e.bearings.clone(),
            _ => self
                .rotor
                .definition
                .bearings
                .iter()
                .map(|(_, b)| b.at(st.speed_rad_s).unwrap_or(b.coefficients[0]))
                .collect(),
        };
        let bearing_force_n = self
            .bearing_dofs
            .iter()
            .zip(&bearings)
            .map(|(dofs, b)| {
                let q = [
                    get(&st.displacement, dofs[0]),
                    get(&st.displacement, dofs[1]),
                ];
                let qd = [get(&st.velocity, dofs[0]), get(&st.velocity, dofs[1])];
                let mut f = [0.0; 2];
                for (a, fa) in f.iter_mut().enumerate() {
                    for b2 in 0..2 {
                        *fa += b.stiffness_n_m[(a, b2)] * q[b2] + b.damping_ns_m[(a, b2)] * qd[b2];
                    }
                }
                f
            })
            .collect();
        Outputs {
            time_s: st.time_s,
            angle_rad: st.angle_rad,
            speed_rad_s: st.speed_rad_s,
            probe_displacement_m: [
                get(&st.displacement, self.probe_dofs[0]),
                get(&st.displacement, self.probe_dofs[1]),
            ],
            probe_velocity_m_s: [
                get(&st.velocity, self.probe_dofs[0]),
                get(&st.velocity, self.probe_dofs[1]),
            ],
            probe_acceleration_m_s2: [
                get(&st.acceleration, self.probe_dofs[0]),
                get(&st.acceleration, self.probe_dofs[1]),
            ],
            probe_tilt_rad: [
                get(&st.displacement, self.index(self.probe_node, 2)),
                get(&st.displacement, self.index(self.probe_node, 3)),
            ],
            bearing_force_n,
            bearing_displacement_m: self
                .bearing_dofs
                .iter()
                .map(|d| [get(&st.displacement, d[0]), get(&st.displacement, d[1])])
                .collect(),
            bearing_velocity_m_s: self
                .bearing_dofs
                .iter()
                .map(|d| [get(&st.velocity, d[0]), get(&st.velocity, d[1])])
                .collect(),
            crack_opening: self.breathing.openings(st.angle_rad),
        }
    }

    /// $K(\varphi)x$ at the current angle and speed (without $\dot\Omega K_{st}$).
    pub fn stiffness_product(&self, x: &[f64]) -> Result<Vec<f64>> {
        let (k, _) = self.stiffness_damping(self.state.speed_rad_s)?;
        let mut y = vec![0.0; x.len()];
        k.mul_add(1.0, x, &mut y);
        if !self.breathing.is_empty() {
            let mut kernels = vec![Matrix4::zeros(); self.breathing.element_count()];
            self.breathing
                .kernel_changes(self.state.angle_rad, &mut kernels)?;
            let m4 = 4 * kernels.len();
            let mut p = vec![0.0; m4];
            self.breathing.project(x, &mut p);
            let mut c = vec![0.0; m4];
            for (e, x4) in kernels.iter().enumerate() {
                for i in 0..4 {
                    c[4 * e + i] = (0..4).map(|j| x4[(i, j)] * p[4 * e + j]).sum();
                }
            }
            self.breathing.lift_add(&c, &mut y);
        }
        Ok(y)
    }

    /// Mechanical energy $\frac12\dot q^TM\dot q + \frac12 q^TK(\varphi)q$ \[J\] (gravity's work excluded).
    pub fn energy(&self) -> Result<f64> {
        let st = &self.state;
        let mut mv = vec![0.0; st.velocity.len()];
        self.mass.mul_add(1.0, &st.velocity, &mut mv);
        let ku = self.stiffness_product(&st.displacement)?;
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        Ok(0.5 * dot(&st.velocity, &mv) + 0.5 * dot(&st.displacement, &ku))
    }
}

/// $x \leftarrow x - Wc$ with $(I + \Delta X Z)c = \Delta X U^T x$ ($\Delta X$ block diagonal).
fn woodbury(
    breathing: &Breathing,
    kernels: &[Matrix4<f64>],
    w: &[Vec<f64>],
    z: &[f64],
    work: &mut [f64],
    x: &mut [f64],
) -> Result<()> {
    let m4 = w.len();
    if kernels.iter().all(|k| k.iter().all(|v| *v == 0.0)) {
        return Ok(());
    }
    let (a, rest) = work.split_at_mut(m4 * m4);
    let (p, c) = rest.split_at_mut(m4);
    breathing.project(x, p);
    // A = I + ΔX Z, c = ΔX p
    for i in 0..m4 {
        let (e, li) = (i / 4, i % 4);
        let k = &kernels[e];
        c[i] = (0..4).map(|j| k[(li, j)] * p[4 * e + j]).sum();
        for j in 0..m4 {
            let s: f64 = (0..4).map(|t| k[(li, t)] * z[(4 * e + t) * m4 + j]).sum();
            a[i * m4 + j] = s + if i == j { 1.0 } else { 0.0 };
        }
    }
    solve_small(a, c, m4)?;
    for (wj, cj) in w.iter().zip(c.iter()) {
        if *cj != 0.0 {
            for (xi, wi) in x.iter_mut().zip(wj) {
                *xi -= cj * wi;
            }
        }
    }
    Ok(())
}

/// Gaussian elimination with partial pivoting on a small dense row-major system (in place).
fn solve_small(a: &mut [f64], b: &mut [f64], n: usize) -> Result<()> {
    if n == 4 {
        // one cracked element: nalgebra's fixed-size LU, the same partial pivoting (0.05 µs per
        // step against 0.09 µs for the loops below, measured with perf)
        let m = Matrix4::from_row_slice(a);
        let x = m
            .lu()
            .solve(&nalgebra::Vector4::from_column_slice(b))
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .ok_or_else(|| {
                Error::numerical("breathing update", "the low-rank correction is singular")
            })?;
        b.copy_from_slice(x.as_slice());
        return Ok(());
    }
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap_or(k);
        if a[p * n + k] == 0.0 || !a[p * n + k].is_finite() {
            return Err(Error::numerical(
                "breathing update",
                "the low-rank correction is singular",
            ));
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
        }
        for i in k + 1..n {
            let l = a[i * n + k] / a[k * n + k];
            if l != 0.0 {
                for j in k..n {
                    a[i * n + j] -= l * a[k * n + j];
                }
                b[i] -= l * b[k];
            }
        }
    }
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k * n + j] * b[j]).sum();
        b[k] = (b[k] - s) / a[k * n + k];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reduced_models_speed_dependent_bearings_equal_the_projection_at_every_speed() {
        // the stepped compressor's bearings and seal are tabulated against speed: the reduced
        // K(Ω), C(Ω) built from the projection at the start speed plus the bearings' change at
        // their kept coordinates must equal TᵀK(Ω)T, TᵀC(Ω)T projected afresh
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples/models/stepped_compressor.toml");
        let rotor = crate::model::file::ModelFile::from_path(&path)
            .unwrap()
            .build()
            .unwrap();
        let options = SimulationOptions {
            initial_speed_rad_s: 300.0,
            reduced_modes: 6,
            ..Default::default()
        };
        let sim = Simulator::new(&rotor, options).unwrap();
        assert!(sim.speed_dependent);
        let red = sim.reduction().unwrap();
        for speed in [0.0, 300.0, 555.0, 1100.0] {
            let (k, c) = sim.stiffness_damping(speed).unwrap();
            let (kf, cf) = rotor.stiffness_damping_band(speed).unwrap();
            for (got, full) in [(k, kf), (c, cf)] {
                let want = red.project(&full).unwrap();
                let scale = want.max_abs();
                let (a, b) = (got.to_dense().unwrap(), want.to_dense().unwrap());
                for i in 0..a.nrows() {
                    for j in 0..a.ncols() {
                        assert!(
                            (a[(i, j)] - b[(i, j)]).abs() <= 1e-12 * scale,
                            "{speed} rad/s ({i}, {j}): {} vs {}",
                            a[(i, j)],
                            b[(i, j)]
                        );
                    }
                }
            }
        }
    }
}
