//! Steady-state unbalance response in the frequency domain (what ROSS calls the unbalance
//! response): at constant spin speed Ω the unbalance force is harmonic at Ω,
//! $F = \mathrm{Re}(\hat F e^{i\Omega t})$ with $\hat F_v = u\Omega^2 e^{i\varphi_u}$ and
//! $\hat F_w = -iu\Omega^2 e^{i\varphi_u}$, and the linear steady response solves
//! $$\left(K - \Omega^2 M + i\Omega(C + C_s + \Omega G)\right)\hat q = \hat F,$$
//! one complex band LU per speed. A DOF then moves as $|\hat q|\cos(\Omega t + \arg\hat q)$.
//!
//! This is exact for an uncracked rotor (or one whose stiffness does not turn with the shaft)
//! and the oracle the time integrator ([`crate::transient`]) is tested against. A cracked shaft's
//! stiffness rotates with it, so its steady response is periodic, not harmonic: here its cracks
//! are frozen at their orientation, and [`steady_state`] says so in its warning.

use faer::c64;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::linalg::banded::Banded;
use crate::linalg::complex_band::QuadraticBand;
use crate::rotor::Rotor;

/// An unbalance at one node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Unbalance {
    /// Node index.
    pub node: usize,
    /// Mass times eccentricity $me$ [kg m].
    pub amount_kg_m: f64,
    /// Angle of the unbalance from +Y towards +Z at zero shaft angle [rad].
    pub phase_rad: f64,
}

/// Amplitude and phase of a harmonic quantity $A\cos(\Omega t + \phi)$.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Phasor {
    /// Amplitude $A \ge 0$ (unit of the quantity).
    pub amplitude: f64,
    /// Phase φ [deg] in (−180, 180].
    pub phase_deg: f64,
}

impl Phasor {
    /// From a complex amplitude.
    pub fn of(z: c64) -> Self {
        Self {
            amplitude: z.norm(),
            phase_deg: z.im.atan2(z.re).to_degrees(),
        }
    }
}

/// Steady response at one speed.
#[derive(Debug, Clone)]
pub struct SteadyState {
    /// Spin speed [rad/s].
    pub speed_rad_s: f64,
    /// Complex amplitudes on the free DOFs.
    pub displacement: Vec<c64>,
    /// Remarks (frozen cracks).
    pub warnings: Vec<String>,
}

/// Steady response of `rotor` to `unbalance` at `speed_rad_s`, with optional structural damping
/// `structural` ($C_s$, e.g. [`crate::damping::RayleighDamping::matrix`]).
pub fn steady_state(
    rotor: &Rotor,
    unbalance: &[Unbalance],
    structural: Option<&Banded>,
    speed_rad_s: f64,
) -> Result<SteadyState> {
    let t = rotor.quadratic_band(speed_rad_s)?;
    let t = match structural {
        Some(s) => QuadraticBand::new(
            t.mass.clone(),
            Banded::combination(&[(1.0, &t.damping), (1.0, s)])?,
            t.stiffness.clone(),
        )?,
        None => t,
    };
    let n = rotor.dof_count();
    let mut f = vec![c64::new(0.0, 0.0); n];
    let w2 = speed_rad_s * speed_rad_s;
    for (i, u) in unbalance.iter().enumerate() {
        if u.node >= rotor.node_count() || !u.amount_kg_m.is_finite() || !u.phase_rad.is_finite() {
            return Err(Error::invalid(
                format!("unbalance[{i}]"),
                format!("node {} amount {}", u.node, u.amount_kg_m),
                "node must exist and the amount be finite",
            ));
        }
        let e = c64::new(u.phase_rad.cos(), u.phase_rad.sin()) * (u.amount_kg_m * w2);
        if let Some(r) = rotor.reduced(u.node, 0) {
            f[r] += e;
        }
        if let Some(r) = rotor.reduced(u.node, 1) {
            f[r] += e * c64::new(0.0, -1.0);
        }
    }
    let lu = t.factor(c64::new(0.0, speed_rad_s)).map_err(|_| {
        Error::Unsolvable(format!(
            "the rotor has an undamped natural frequency at {speed_rad_s} rad/s: \
             the steady response is unbounded (add damping)"
        ))
    })?;
    lu.solve_in_place(&mut f);
    let mut warnings = Vec::new();
    if !rotor.cracks.is_empty() {
        warnings.push(
            "cracks are frozen at their orientation: the steady response of a rotating cracked \
             shaft is periodic, not harmonic (use `simulate` for it)"
                .to_string(),
        );
    }
    Ok(SteadyState {
        speed_rad_s,
        displacement: f,
        warnings,
    })
}
