//! A spin driven by a torque instead of prescribed: the spin speed Ω becomes a state, and the
//! shaft angle's equation of motion comes from the same Lagrangian as the lateral equations
//! (docs/physics.md §8):
//!
//! $L = \tfrac12 J\Omega^2 + \tfrac12\dot q^TM\dot q - \tfrac12 q^TK(\varphi)q + F_g^Tq
//!      + \Omega\,\dot q^TK_{st}q + \Omega\,u(-\dot v\sin\theta + \dot w\cos\theta) - u g\cos\theta$
//!
//! with J the polar inertia of the rotor and what the drive adds, $K_{st}$ the V-plane rows of G
//! (so that $G = K_{st} - K_{st}^T$ and the lateral equations hold the $\dot\Omega K_{st}q$ term),
//! u = me each unbalance at θ = φ + its phase, and K(φ) the breathing cracks' stiffness. The
//! angle's Euler–Lagrange equation is a momentum balance,
//!
//! $\frac{d}{dt}\big(J\Omega + c\big) = T + u\Omega(-\dot v\cos\theta - \dot w\sin\theta)
//!      + u g\sin\theta - \tfrac12 q^T\frac{\partial K}{\partial\varphi}q$,
//! $c = \dot q^TK_{st}q + u(-\dot v\sin\theta + \dot w\cos\theta)$,
//!
//! in which the lateral motion acts back on the spin: the gyroscopic and unbalance reactions and
//! the torque of a crack whose stiffness turns with the shaft. The energy
//! $E = \tfrac12J\Omega^2 + \tfrac12\dot q^TM\dot q + \tfrac12q^TK(\varphi)q - F_g^Tq + \Omega c
//!      + u g\cos\theta$
//! then changes only by the drive's power TΩ less the damping's $\dot q^TC\dot q$, which a test
//! checks (bearing coefficients tabulated against speed would add an Ω-dependent potential the
//! balance leaves out).
//!
//! Each step integrates the balance by the trapezoidal rule,
//! $J\Omega_1 + c_1 = J\Omega_0 + c_0 + \frac h2(R_0 + R_1)$, coupled to the lateral Newmark step
//! over the linear speed ramp Ω₀ → Ω₁ it implies: a fixed-point iteration on Ω₁ (the coupling
//! is weak: two or three passes).

use super::{Simulator, SpeedSegment, finite, internal_steps};
use crate::error::{Error, Result};

/// Most fixed-point passes per step.
const MAX_PASSES: usize = 12;
/// Relative change of Ω₁ at which the passes stop.
const TOLERANCE: f64 = 1e-13;
/// Angle increment of the central difference for ∂K/∂φ \[rad\].
const ANGLE_STEP_RAD: f64 = 1e-5;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Simulator {
    /// The rotor's polar mass moment of inertia about its axis [kg m²]: the shaft's sections
    /// (bodies and layers, element by element) and the disks.
    pub fn polar_inertia_kg_m2(&self) -> f64 {
        let r = &self.rotor;
        let shaft: f64 = r
            .element_sections
            .iter()
            .enumerate()
            .map(|(e, s)| {
                let length = r.nodes_m[e + 1] - r.nodes_m[e];
                let per_length: f64 = std::iter::once(&s.body)
                    .chain(&s.layers)
                    .map(|x| x.polar_inertia_per_length_kg_m())
                    .sum();
                length * per_length
            })
            .sum();
        let disks: f64 = r
            .definition
            .disks
            .iter()
            .map(|(_, d)| d.polar_inertia_kg_m2)
            .sum();
        shaft + disks
    }

    /// Velocity (v', w') of the unbalance's node [m/s].
    fn unbalance_velocity(&self, u: &super::Unbalance) -> (f64, f64) {
        let at = |axis| {
            self.index(u.node, axis)
                .map_or(0.0, |r| self.state.velocity[r])
        };
        (at(0), at(1))
    }

    /// Gravity's acceleration in the model [m/s²] (0 with gravity off).
    fn gravity_m_s2(&self) -> f64 {
        if self.options.gravity {
            super::GRAVITY_M_S2
        } else {
            0.0
        }
    }

    /// The lateral part c of the spin momentum at the current state (see the module notes).
    fn spin_coupling(&self) -> f64 {
        let st = &self.state;
        let mut kq = vec![0.0; st.displacement.len()];
        self.k_st.mul_add(1.0, &st.displacement, &mut kq);
        let mut c = dot(&st.velocity, &kq);
        for u in &self.options.unbalance {
            let (s, co) = (st.angle_rad + u.phase_rad).sin_cos();
            let (vd, wd) = self.unbalance_velocity(u);
            c += u.amount_kg_m * (-vd * s + wd * co);
        }
        c
    }

    /// $q^T\Delta K(\varphi)q$, the breathing cracks' part of the strain energy (times two) at
    /// `angle_rad`.
    fn breathing_energy(&mut self, angle_rad: f64) -> Result<f64> {
        if self.breathing.is_empty() {
            return Ok(0.0);
        }
        self.breathing
            .kernel_changes(angle_rad, &mut self.kernels)?;
        let m4 = 4 * self.kernels.len();
        let mut p = vec![0.0; m4];
        self.breathing.project(&self.state.displacement, &mut p);
        let mut e = 0.0;
        for (k, x) in self.kernels.iter().enumerate() {
            for i in 0..4 {
                for j in 0..4 {
                    e += p[4 * k + i] * x[(i, j)] * p[4 * k + j];
                }
            }
        }
        Ok(e)
    }

    /// The right-hand side R of the spin balance at the current state with drive torque
    /// `torque_n_m` (see the module notes).
    fn spin_torque(&mut self, torque_n_m: f64) -> Result<f64> {
        let (angle, speed) = (self.state.angle_rad, self.state.speed_rad_s);
        let mut r = torque_n_m;
        let g = self.gravity_m_s2();
        for u in &self.options.unbalance {
            let (s, c) = (angle + u.phase_rad).sin_cos();
            let (vd, wd) = self.unbalance_velocity(u);
            r += u.amount_kg_m * (speed * (-vd * c - wd * s) + g * s);
        }
        if !self.breathing.is_empty() {
            let ahead = self.breathing_energy(angle + ANGLE_STEP_RAD)?;
            let behind = self.breathing_energy(angle - ANGLE_STEP_RAD)?;
            r -= 0.25 * (ahead - behind) / ANGLE_STEP_RAD;
        }
        Ok(r)
    }

    /// The energy E in joules of a torque-driven rotor with total polar inertia `inertia_kg_m2`
    /// (see the module notes): what the drive's work less the damping's dissipation changes.
    pub fn drive_energy(&mut self, inertia_kg_m2: f64) -> Result<f64> {
        let st = self.state.clone();
        let n = st.displacement.len();
        let mut mv = vec![0.0; n];
        self.mass.mul_add(1.0, &st.velocity, &mut mv);
        let ku = self.stiffness_product(&st.displacement)?;
        let gravity = dot(&self.gravity_force, &st.displacement);
        let g = self.gravity_m_s2();
        let unbalance_height: f64 = self
            .options
            .unbalance
            .iter()
            .map(|u| u.amount_kg_m * g * (st.angle_rad + u.phase_rad).cos())
            .sum();
        Ok(0.5 * inertia_kg_m2 * st.speed_rad_s.powi(2)
            + 0.5 * dot(&st.velocity, &mv)
            + 0.5 * dot(&st.displacement, &ku)
            - gravity
            + st.speed_rad_s * self.spin_coupling()
            + unbalance_height)
    }

    /// One internal step of length `h_s` with the spin driven by a torque going linearly from
    /// `torque_start_n_m` to `torque_end_n_m` \[N m\] on a rotor of total polar inertia
    /// `inertia_kg_m2` (the rotor's [`Simulator::polar_inertia_kg_m2`] plus the drive's), and
    /// the probe force going from `force_start_n` to `force_end_n`. The speed at the step's end
    /// is the state's `speed_rad_s`.
    pub fn step_torque(
        &mut self,
        h_s: f64,
        inertia_kg_m2: f64,
        torque_n_m: [f64; 2],
        force_start_n: [f64; 2],
        force_end_n: [f64; 2],
    ) -> Result<()> {
        if !(inertia_kg_m2.is_finite() && inertia_kg_m2 > 0.0) {
            return Err(Error::invalid(
                "spin inertia [kg m²]",
                inertia_kg_m2,
                "must be positive and finite (the rotor's polar inertia plus the drive's)",
            ));
        }
        finite("drive torque [N m]", torque_n_m[0])?;
        finite("drive torque [N m]", torque_n_m[1])?;
        // (step_ramp checks h_s before it changes anything)
        let start = self.state.clone();
        let speed0 = start.speed_rad_s;
        let r0 = self.spin_torque(torque_n_m[0])?;
        let momentum0 = inertia_kg_m2 * speed0 + self.spin_coupling();
        let mut speed1 = speed0 + h_s * r0 / inertia_kg_m2;
        for _ in 0..MAX_PASSES {
            self.state = start.clone();
            let segment = SpeedSegment {
                start_rad_s: speed0,
                acceleration_rad_s2: (speed1 - speed0) / h_s,
            };
            self.step_ramp(h_s, segment, force_start_n, force_end_n)?;
            let r1 = self.spin_torque(torque_n_m[1])?;
            let next = (momentum0 + 0.5 * h_s * (r0 + r1) - self.spin_coupling()) / inertia_kg_m2;
            if !next.is_finite() {
                self.state = start;
                return Err(Error::numerical(
                    "torque-driven spin",
                    "the spin speed is no longer finite",
                ));
            }
            let converged = (next - speed1).abs() <= TOLERANCE * next.abs().max(1.0);
            speed1 = next;
            if converged {
                return Ok(());
            }
        }
        self.state = start;
        Err(Error::numerical(
            "torque-driven spin",
            format!(
                "the spin balance did not converge in {MAX_PASSES} passes (the lateral motion \
                 drives the spin too hard for a {h_s} s step: take a shorter one)"
            ),
        ))
    }

    /// Advance by `duration_s` (a communication step) in internal steps of at most
    /// `max_step_s` ([`Simulator::advance_ramp`]'s division), the spin driven by a torque
    /// (value \[N m\], rate [N m/s]) and the probe force (value \[N\], rate [N/s]) ramped over
    /// it, on a rotor of total polar inertia `inertia_kg_m2`.
    pub fn advance_torque(
        &mut self,
        duration_s: f64,
        max_step_s: f64,
        inertia_kg_m2: f64,
        torque: [f64; 2],
        force: ([f64; 2], [f64; 2]),
    ) -> Result<()> {
        finite("drive torque derivative", torque[1])?;
        finite("force_v_n derivative", force.1[0])?;
        finite("force_w_n derivative", force.1[1])?;
        let (steps, h) = internal_steps(duration_s, max_step_s)?;
        let t_end = self.state.time_s + duration_s;
        let torque_at = |t: f64| torque[0] + torque[1] * t;
        let force_at = |t: f64| [force.0[0] + force.1[0] * t, force.0[1] + force.1[1] * t];
        for k in 0..steps {
            let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
            self.step_torque(
                h,
                inertia_kg_m2,
                [torque_at(t0), torque_at(t1)],
                force_at(t0),
                force_at(t1),
            )?;
        }
        self.state.time_s = t_end;
        Ok(())
    }
}
