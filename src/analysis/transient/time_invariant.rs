//! Exact time response of a rotor whose equations do not change in time: at rest (a breathing
//! crack then keeps its state) or at a constant speed without cracks, with no unbalance. The
//! equations $M\ddot q + D\dot q + Kq = F_g + b\,f(t)$ are written as one linear system
//! $\dot x = Ax$ in $x = (q, \dot q, s, c, 1)$, where $(s, c) = (\sin, \cos)(\pi t/\tau)$ is an
//! oscillator that plays the hammer's half-sine pulse $f = \frac{\pi J}{2\tau}s$ while
//! $t < \tau$ (and is switched off at τ) and the constant 1 carries gravity. Then
//! $x(t + \Delta) = e^{A\Delta}x(t)$ holds exactly, whatever Δ: samples come without the
//! integrator's period error (Newmark's average acceleration rings at $(2/h)\arctan(\omega h/2)$,
//! 1.6e-4 low at 350 Hz with a 2e-5 s step) and at the sample interval directly. That is what a
//! synthetic tap test needs: its peaks must be the model's natural frequencies, to be compared
//! with the eigen-solver or fed to identification.
//!
//! The matrix exponential is nalgebra's (scaling and squaring with a Padé approximant), of the
//! dense $2n + 3$ system: cheap for the models a tap test is run on (a few hundred DOFs); the cost
//! grows as $n^3$ once and $n^2$ per sample.

use nalgebra::{DMatrix, DVector};

use super::{Impulse, Simulator, TransientOptions};
use crate::analysis::Progress;
use crate::error::{Error, Result};
use crate::linalg::banded::BandedLu;
use crate::model::rotor::Rotor;

/// Largest free-DOF count the dense propagation takes; larger rotors are integrated by Newmark
/// (with its period error stated). At 600 DOFs the 1203-state matrices are 12 MB each, the
/// exponential takes about a second and a 20 000-sample record some 15 s; the cost grows as n²
/// per sample and n³ once.
pub const MAX_DOFS: usize = 600;

/// Whether a run with `options` on `rotor` is time-invariant: constant speed, no unbalance, and
/// either at rest or without cracks (a crack breathes as the shaft turns).
pub fn is_time_invariant(rotor: &Rotor, options: &TransientOptions) -> bool {
    let s = &options.simulation;
    options.final_speed_rad_s == s.initial_speed_rad_s
        && s.unbalance.iter().all(|u| u.amount_kg_m == 0.0)
        && (s.initial_speed_rad_s == 0.0 || rotor.cracks.is_empty())
        && rotor.dof_count() <= MAX_DOFS
}

/// The recorded samples of an exact run: `samples` outputs every `interval_s`, from t = 0.
pub(super) fn run(
    sim: &mut Simulator,
    options: &TransientOptions,
    interval_s: f64,
    count: usize,
    progress: Progress,
) -> Result<Vec<super::Outputs>> {
    let n = sim.dof_count();
    let size = 2 * n + 3;
    let (is, ic, one) = (2 * n, 2 * n + 1, 2 * n + 2);
    let speed = options.simulation.initial_speed_rad_s;
    if sim.mass_lu.is_none() {
        sim.mass_lu = Some(BandedLu::factor(&sim.mass)?);
    }
    // columns of M⁻¹K (breathing at the start angle included) and M⁻¹D
    let (_, c) = sim.stiffness_damping(speed)?;
    let mut a = DMatrix::<f64>::zeros(size, size);
    for j in 0..n {
        a[(j, n + j)] = 1.0;
    }
    let mut unit = vec![0.0; n];
    for j in 0..n {
        unit[j] = 1.0;
        let mut k = sim.stiffness_product(&unit)?;
        let mut d = vec![0.0; n];
        c.mul_add(1.0, &unit, &mut d);
        if let Some(s) = &sim.structural {
            s.mul_add(1.0, &unit, &mut d);
        }
        if speed != 0.0 {
            sim.gyroscopic.mul_add(speed, &unit, &mut d);
        }
        let lu = sim.mass_lu.as_ref().expect("factorised above");
        lu.solve_in_place(&mut k);
        lu.solve_in_place(&mut d);
        for i in 0..n {
            a[(n + i, j)] = -k[i];
            a[(n + i, n + j)] = -d[i];
        }
        unit[j] = 0.0;
    }
    let lu = sim.mass_lu.as_ref().expect("factorised above");
    let mut gravity = sim.gravity_force.clone();
    lu.solve_in_place(&mut gravity);
    for i in 0..n {
        a[(n + i, one)] = gravity[i];
    }
    // the pulse: an oscillator at π/τ driving the struck node (an ideal blow is a velocity jump)
    let pulse = options.impulse.filter(|i| i.duration_s > 0.0);
    if let Some(Impulse {
        node,
        impulse_n_s,
        duration_s,
    }) = pulse
    {
        let w = std::f64::consts::PI / duration_s;
        let mut b = sim.translation_load(node, impulse_n_s.map(|j| 0.5 * w * j));
        lu.solve_in_place(&mut b);
        for i in 0..n {
            a[(n + i, is)] = b[i];
        }
        a[(is, ic)] = w;
        a[(ic, is)] = -w;
    }
    if let Some(i) = options.impulse.filter(|i| i.duration_s == 0.0) {
        sim.apply_impulse(i.node, i.impulse_n_s)?;
    }
    let st = sim.state();
    let mut x = DVector::<f64>::zeros(size);
    for i in 0..n {
        x[i] = st.displacement[i];
        x[n + i] = st.velocity[i];
    }
    x[ic] = if pulse.is_some() { 1.0 } else { 0.0 };
    x[one] = 1.0;
    let propagator = |dt: f64| -> Result<DMatrix<f64>> {
        let e = (&a * dt).exp();
        if e.iter().all(|v| v.is_finite()) {
            Ok(e)
        } else {
            Err(Error::numerical(
                "matrix exponential",
                "the propagator of the linear system is not finite",
            ))
        }
    };
    let step = propagator(interval_s)?;
    let mut out = Vec::with_capacity(count);
    let mut tmp = DVector::<f64>::zeros(size);
    let pulse_end = pulse.map(|p| p.duration_s);
    for k in 0..count {
        let t = k as f64 * interval_s;
        if k > 0 {
            let t_prev = (k - 1) as f64 * interval_s;
            match pulse_end {
                // the pulse ends inside this interval: to its end, switch it off, then on
                Some(end) if t_prev < end && end < t => {
                    let first = propagator(end - t_prev)?;
                    tmp.gemv(1.0, &first, &x, 0.0);
                    tmp[is] = 0.0;
                    tmp[ic] = 0.0;
                    let second = propagator(t - end)?;
                    x.gemv(1.0, &second, &tmp, 0.0);
                }
                _ => {
                    tmp.gemv(1.0, &step, &x, 0.0);
                    std::mem::swap(&mut x, &mut tmp);
                    if pulse_end.is_some_and(|end| end == t) {
                        x[is] = 0.0;
                        x[ic] = 0.0;
                    }
                }
            }
        }
        tmp.gemv(1.0, &a, &x, 0.0);
        let state = &mut sim.state;
        state.time_s = t;
        state.angle_rad = speed * t;
        state.speed_rad_s = speed;
        for i in 0..n {
            state.displacement[i] = x[i];
            state.velocity[i] = x[n + i];
            state.acceleration[i] = tmp[n + i];
        }
        state.inputs = None;
        out.push(sim.outputs());
        if k % 1000 == 0 {
            progress(k, count);
        }
    }
    if out
        .iter()
        .any(|o| o.probe_displacement_m.iter().any(|v| !v.is_finite()))
    {
        return Err(Error::numerical(
            "exact propagation",
            "the response is no longer finite",
        ));
    }
    Ok(out)
}
