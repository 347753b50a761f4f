//! The loads on the rotor at one instant: unbalance, gravity, probe forces, external bearing
//! forces and moments with their rates, impulses.

use serde::{Deserialize, Serialize};

use super::*;
use crate::error::{Error, Result};
use crate::linalg::banded::BandedLu;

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

/// One external load pair: its value at `origin_s` and its rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Forcing {
    pub(super) value: [f64; 2],
    pub(super) rate: [f64; 2],
    pub(super) origin_s: f64,
}

impl Forcing {
    pub(super) fn new(value: [f64; 2], rate: [f64; 2], origin_s: f64) -> Self {
        Self {
            value,
            rate,
            origin_s,
        }
    }

    pub(super) fn at(&self, t_s: f64) -> [f64; 2] {
        let dt = t_s - self.origin_s;
        [
            self.value[0] + self.rate[0] * dt,
            self.value[1] + self.rate[1] * dt,
        ]
    }
}

impl Simulator {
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
    pub(super) fn external_at(&self, t_s: f64) -> Vec<[f64; 2]> {
        self.external.iter().map(|e| e.at(t_s)).collect()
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

    /// Unbalance, gravity and external probe force at angle `angle`, speed `speed`,
    /// acceleration `accel`, written into `f`.
    pub(super) fn load(
        &self,
        angle: f64,
        speed: f64,
        accel: f64,
        probe_force_n: [f64; 2],
        f: &mut [f64],
    ) {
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
    pub(super) fn add_external(&self, loads: &[[f64; 2]], f: &mut [f64]) {
        for (dofs, force) in self.external_dofs.iter().zip(loads) {
            for (d, v) in dofs.iter().zip(force) {
                if let Some(r) = d {
                    f[*r] += v;
                }
            }
        }
    }
}
