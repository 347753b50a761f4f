//! Advancing in time: one Newmark step at constant speed or over a speed ramp, and whole
//! communication intervals divided into internal steps.

use super::*;
use crate::error::{Error, Result};
use crate::linalg::banded::mul_add_pair;

impl Simulator {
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
    pub(super) fn adopt_inputs(
        &mut self,
        segment: SpeedSegment,
        force_start_n: [f64; 2],
    ) -> Result<()> {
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
    pub(super) fn solve_step(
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
        // (ΔΩ, ΔΩ̇) of this step from the factorised ones (zero but on a ramp, [`Effective`])
        let change = [eff.solving[0] - eff.key[0], eff.solving[1] - eff.key[1]];
        match &mut eff.solver {
            StepSolver::Dense(d) => d.solve(x1, x2, rhs),
            StepSolver::Band { lu, damping } => {
                mul_add_pair(&self.mass, x1, damping, x2, rhs);
                if change[0] != 0.0 {
                    // D = C + C_s + ΩG at this step's speed (kept out of the first correction,
                    // whose size estimates the series' ratio)
                    self.gyroscopic.mul_add(change[0], x2, rhs);
                }
                lu.solve_in_place(rhs);
            }
        }
        let eff = self.effective.as_ref().expect("factorised above");
        if !self.breathing.is_empty() {
            self.breathing.kernel_changes(angle1, &mut self.kernels)?;
            eff.breathe(&self.breathing, &self.kernels, &mut self.small, rhs)?;
        }
        if change != [0.0, 0.0] && !self.correct_ramp(h, change, rhs)? {
            // too far from the factorised speed: factorise at this one and solve again
            self.factorise(speed1, accel, h)?;
            return self.solve_step(h, angle1, speed1, accel, probe_force_n, external, rhs, tmp);
        }
        if rhs.iter().any(|v| !v.is_finite()) {
            return Err(Error::numerical(
                "time step",
                "the response is no longer finite",
            ));
        }
        Ok(())
    }

    /// Add to `x` = $A_0^{-1}b$ the Neumann terms $\delta_k = -A_0^{-1}\Delta S\,\delta_{k-1}$ of a
    /// step solved with the factorisation of a nearby (Ω₀, Ω̇₀), `change` = (ΔΩ, ΔΩ̇) (see
    /// [`Effective`]); false when the series did not reach the tolerance in
    /// [`MAX_CORRECTIONS`] terms.
    fn correct_ramp(&mut self, h: f64, change: [f64; 2], x: &mut [f64]) -> Result<bool> {
        let n = x.len();
        let eff = self.effective.as_mut().expect("factorised above");
        let StepSolver::Band { lu, .. } = &eff.solver else {
            return Ok(false);
        };
        let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let (prev, next) = self.correction.split_at_mut(n);
        let (mut prev, mut next) = (&mut prev[..], &mut next[..n]);
        prev.copy_from_slice(x);
        let mut prev_norm = norm(prev);
        for k in 1..=MAX_CORRECTIONS {
            next.iter_mut().for_each(|v| *v = 0.0);
            self.gyroscopic.mul_add(-2.0 * change[0] / h, prev, next);
            if change[1] != 0.0 {
                self.k_st.mul_add(-change[1], prev, next);
            }
            lu.solve_in_place(next);
            eff.breathe(&self.breathing, &self.kernels, &mut self.small, next)?;
            x.iter_mut().zip(next.iter()).for_each(|(a, d)| *a += d);
            let next_norm = norm(next);
            if !next_norm.is_finite() {
                break;
            }
            // the next term is about ρ‖δ_k‖ with ρ ≈ ‖δ_k‖/‖δ_{k-1}‖
            if next_norm * next_norm <= REUSE_TOLERANCE * norm(x) * prev_norm {
                eff.corrections = k;
                return Ok(true);
            }
            std::mem::swap(&mut prev, &mut next);
            prev_norm = next_norm;
        }
        eff.corrections = MAX_CORRECTIONS + 1;
        Ok(false)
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
}
