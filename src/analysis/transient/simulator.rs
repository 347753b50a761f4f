//! Building a simulator (effective matrices, a reduced model's basis, the start state) and
//! its state: read, set, reset, the consistent acceleration.

use nalgebra::Matrix4;

use super::*;
use crate::element::DOF_PER_NODE;
use crate::error::{Error, Result};
use crate::linalg::banded::{Banded, BandedLu};
use crate::model::rotor::Rotor;
use breathing_update::Breathing;
use reduction::Reduction;

/// The equal internal steps that fill a communication step of `duration_s`: as few as keep
/// each no longer than `max_step_s`, and exactly `max_step_s` long when that divides the
/// duration (to 1e-9), so that results do not depend on the communication step. Returns
/// (count, length).
pub(super) fn internal_steps(duration_s: f64, max_step_s: f64) -> Result<(usize, f64)> {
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

pub(super) fn finite(name: &str, v: f64) -> Result<()> {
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
        let structural = crate::analysis::damping::structural_matrix(rotor, options.damping_ratio)?;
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
        let gravity_force = if options.gravity {
            gravity_load(rotor)
        } else {
            vec![0.0; n]
        };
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
            reuse_factorisation: true,
            factorisations: 0,
            rhs: vec![0.0; n],
            tmp: vec![0.0; 2 * n],
            correction: vec![0.0; 2 * n],
            small: vec![0.0; m4 * (m4 + 2)],
            rotor: rotor.clone(),
            reduced_kc: None,
            reduction,
        };
        if let Some(red) = &sim.reduction {
            let speed = sim.options.initial_speed_rad_s;
            let (k, c) = rotor.stiffness_damping_band(speed)?;
            let bearings = rotor.bearing_coefficients_at(speed)?;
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
    pub(super) fn basis_for(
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

    pub(super) fn initialise(&mut self) -> Result<()> {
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
            let lu = BandedLu::factor(&k).map_err(|e| {
                Error::unsolvable(format!(
                    "no static equilibrium under gravity: {}; add a support, or start from rest",
                    why_singular(&self.rotor, &k, &e)
                ))
            })?;
            let mut u = self.gravity_force.clone();
            lu.solve_in_place(&mut u);
            // a sag beyond the shaft's length is no small-displacement equilibrium: K is
            // singular but for rounding (a rigid-body rotation the LU did not flag), or the
            // supports are far too soft for the weight
            let length = self.rotor.nodes_m.last().copied().unwrap_or(0.0)
                - self.rotor.nodes_m.first().copied().unwrap_or(0.0);
            let free = match &self.reduction {
                Some(r) => r.expand(&u),
                None => u.clone(),
            };
            let sag = free
                .iter()
                .zip(&self.rotor.free_dofs)
                .filter(|(_, g)| *g % crate::element::DOF_PER_NODE < 2)
                .map(|(x, _)| x.abs())
                .fold(0.0, f64::max);
            if !(sag.is_finite() && sag <= length) {
                let short = |v: f64| crate::units::readable_digits(v, 3);
                return Err(Error::unsolvable(format!(
                    "no static equilibrium under gravity: the sag would be {} m on a shaft {} m \
                     long; the supports let the shaft move as a rigid body (one bearing alone, \
                     a pinned end alone) or are far too soft for its weight{}; add a support, \
                     or start from rest",
                    short(sag),
                    short(length),
                    conditioning(&self.rotor, &k)
                        .map(|c| format!(" ({c})"))
                        .unwrap_or_default()
                )));
            }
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
    pub(super) fn consistent_acceleration(&mut self, inputs: LoadInputs) -> Result<()> {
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

    /// Over a speed ramp, factorise the step's matrix at every new speed (`true`) instead of
    /// solving with the factorisation of a nearby speed and correcting for the difference to a
    /// relative 1e-12 (the default, `false`; docs/physics.md "Run-ups"). Either way the step
    /// solves the same Newmark equations; the exact way costs a band LU and the breathing
    /// update's solves at every step.
    pub fn factorise_every_speed(&mut self, every: bool) {
        self.reuse_factorisation = !every;
    }

    /// How often the step's effective matrix has been factorised so far (once per step length
    /// at constant speed; over a ramp, once per stretch of speeds the corrections cover).
    pub fn factorisation_count(&self) -> usize {
        self.factorisations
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
}

/// Why the stiffness matrix `k` of `rotor` (on its free DOFs) could not be factorised, for the
/// static start's message: nothing holds the shaft, an entry overflowed, stiffness scales too
/// far apart for double precision, or a rigid-body motion the supports leave free.
fn why_singular(
    rotor: &crate::model::rotor::Rotor,
    k: &crate::linalg::banded::Banded,
    e: &Error,
) -> String {
    if rotor.is_unsupported() {
        return "nothing supports the shaft (no bearing, no supported end)".into();
    }
    match conditioning(rotor, k) {
        Some(c) => format!("the stiffness matrix is singular to working precision: {c}"),
        None => format!(
            "the stiffness matrix is singular ({e}): the supports let the shaft move as a rigid \
             body (one bearing alone, a pinned end alone)"
        ),
    }
}

/// A diagnosis of `k` when its entries explain a failure: a non-finite entry (overflow), or
/// diagonal entries more than 1e12 apart (the largest and the smallest, and where they sit).
/// `None` when the entries are finite and of comparable scale.
fn conditioning(
    rotor: &crate::model::rotor::Rotor,
    k: &crate::linalg::banded::Banded,
) -> Option<String> {
    let n = k.size();
    if n == 0 || n != rotor.free_dofs.len() {
        return None;
    }
    let dpn = crate::element::DOF_PER_NODE;
    let place = |r: usize| {
        let g = rotor.free_dofs[r];
        let node = g / dpn;
        let x = rotor.nodes_m.get(node).copied().unwrap_or(f64::NAN);
        let unit = if g % dpn < 2 { "N/m" } else { "N m/rad" };
        (
            format!(
                "{} at node {node}, x = {} m",
                ["v", "w", "β", "Γ"][g % dpn],
                crate::units::readable_digits(x, 4)
            ),
            unit,
        )
    };
    let diag: Vec<f64> = (0..n).map(|i| k.diagonal(i)).collect();
    if let Some(r) = diag.iter().position(|d| !d.is_finite()) {
        return Some(format!(
            "it overflowed (a non-finite stiffness on {}): a stiffness, modulus or crack \
             flexibility is out of range",
            place(r).0
        ));
    }
    let (mut lo, mut hi) = (0, 0);
    for (i, d) in diag.iter().enumerate() {
        if d.abs() < diag[lo].abs() {
            lo = i;
        }
        if d.abs() > diag[hi].abs() {
            hi = i;
        }
    }
    let spread = diag[hi].abs() / diag[lo].abs().max(f64::MIN_POSITIVE);
    if spread < 1e12 {
        return None;
    }
    let short = |v: f64| crate::units::readable_digits(v, 3);
    let ((at_hi, unit_hi), (at_lo, unit_lo)) = (place(hi), place(lo));
    Some(format!(
        "its stiffness scales span {} (from {} {unit_lo} on {at_lo} to {} {unit_hi} on {at_hi}): \
         one part is far softer or stiffer than the rest",
        short(spread),
        short(diag[lo]),
        short(diag[hi])
    ))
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
