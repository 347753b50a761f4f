//! What the simulator reports at an instant: probe and bearing motion, bearing forces, crack
//! openings, and the mechanical energy.

use nalgebra::Matrix4;

use super::*;
use crate::element::bearing::BearingCoefficients;
use crate::error::Result;

impl Simulator {
    /// Outputs at the current state.
    pub fn outputs(&self) -> Outputs {
        let st = &self.state;
        let get = |v: &[f64], d: Option<usize>| d.map_or(0.0, |r| v[r]);
        let bearings: Vec<BearingCoefficients> = match &self.effective {
            // the factorisation's bearings, also when a ramp step was solved with it (bearings
            // tabulated against speed are always refactorised at the step's speed)
            Some(e) if e.solving[0] == st.speed_rad_s => e.bearings.clone(),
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
