//! Steady-state unbalance response in the frequency domain (what ROSS calls the unbalance
//! response): at constant spin speed Ω the unbalance force is harmonic at Ω,
//! $F = \mathrm{Re}(\hat F e^{i\Omega t})$ with $\hat F_v = u\Omega^2 e^{i\varphi_u}$ and
//! $\hat F_w = -iu\Omega^2 e^{i\varphi_u}$, and the linear steady response solves
//! $$\left(K - \Omega^2 M + i\Omega(C + C_s + \Omega G)\right)\hat q = \hat F,$$
//! one complex band LU per speed. A DOF then moves as $|\hat q|\cos(\Omega t + \arg\hat q)$.
//!
//! This is exact for an uncracked rotor (or one whose stiffness does not turn with the shaft)
//! and the oracle the time integrator ([`crate::analysis::transient`]) is tested against. A cracked shaft's
//! stiffness rotates with it, so its steady response is periodic, not harmonic: here its cracks
//! are frozen at their orientation, and [`steady_state`] says so in its warning.

use faer::c64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::analysis::columns::Column;
use crate::analysis::stations::{self, Station};
use crate::error::{Error, Result};
use crate::linalg::banded::Banded;
use crate::linalg::complex_band::QuadraticBand;
use crate::model::rotor::Rotor;

/// An unbalance at one node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Unbalance {
    /// Node index.
    pub node: usize,
    /// Mass times eccentricity $me$ [kg m].
    pub amount_kg_m: f64,
    /// Angle of the unbalance from +Y towards +Z at zero shaft angle \[rad\].
    pub phase_rad: f64,
}

/// Amplitude and phase of a harmonic quantity $A\cos(\Omega t + \phi)$.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Phasor {
    /// Amplitude $A \ge 0$ (unit of the quantity).
    pub amplitude: f64,
    /// Phase φ \[deg\] in (−180, 180].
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
/// `structural` ($C_s$, e.g. [`crate::analysis::damping::RayleighDamping::matrix`]).
pub fn steady_state(
    rotor: &Rotor,
    unbalance: &[Unbalance],
    structural: Option<&Banded>,
    speed_rad_s: f64,
) -> Result<SteadyState> {
    let t = quadratic(rotor, structural, speed_rad_s)?;
    solve(rotor, unbalance, &t, &[], speed_rad_s)
}

/// $T$ at `speed_rad_s`: M, $C + C_s + \Omega G$, K.
pub(crate) fn quadratic(
    rotor: &Rotor,
    structural: Option<&Banded>,
    speed_rad_s: f64,
) -> Result<QuadraticBand> {
    let t = rotor.quadratic_band(speed_rad_s)?;
    Ok(match structural {
        Some(s) => QuadraticBand::new(
            t.mass.clone(),
            Banded::combination(&[(1.0, &t.damping), (1.0, s)])?,
            t.stiffness.clone(),
        )?,
        None => t,
    })
}

/// The steady response with $T(i\Omega) + \sum_j c_jA_j$ (`t` and `extra` hold the speed's
/// matrices together).
fn solve(
    rotor: &Rotor,
    unbalance: &[Unbalance],
    t: &QuadraticBand,
    extra: &[(c64, &Banded)],
    speed_rad_s: f64,
) -> Result<SteadyState> {
    let mut f = unbalance_load(rotor, unbalance, speed_rad_s)?;
    let lu = t
        .factor_with(c64::new(0.0, speed_rad_s), extra)
        .map_err(|_| {
            Error::unsolvable(format!(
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

/// M, C + C_s and K once for every speed when no bearing or mass is tabulated against speed
/// (the speed's iΩ·ΩG is then added while each LU is filled), else None: the unbalance response
/// and harmonic balance share it.
pub(crate) fn speed_independent_band(
    rotor: &Rotor,
    structural: Option<&Banded>,
) -> Result<Option<QuadraticBand>> {
    let speed_independent = !rotor.has_speed_dependent_mass()
        && rotor
            .definition
            .bearings
            .iter()
            .all(|(_, b)| b.speeds_rad_s.is_empty());
    if !speed_independent {
        return Ok(None);
    }
    let (k, c) = rotor.stiffness_damping_band(0.0)?;
    let c = match structural {
        Some(s) => Banded::combination(&[(1.0, &c), (1.0, s)])?,
        None => c,
    };
    Ok(Some(QuadraticBand::new(rotor.mass_band().clone(), c, k)?))
}

/// The complex amplitude $\hat F$ of the unbalance force on the free DOFs at `speed_rad_s`
/// (module docs: $F = \mathrm{Re}(\hat F e^{i\Omega t})$, $\hat F_v = u\Omega^2e^{i\varphi_u}$,
/// $\hat F_w = -iu\Omega^2e^{i\varphi_u}$).
pub fn unbalance_load(
    rotor: &Rotor,
    unbalance: &[Unbalance],
    speed_rad_s: f64,
) -> Result<Vec<c64>> {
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
    Ok(f)
}

/// Unwrap phases along a speed grid \[deg\] in place: a continuous lag instead of jumps at
/// ±180° (each value moved by whole turns to within 180° of the one before). One step per value,
/// whatever its size (no loop of turns that a huge or infinite value would never leave); a
/// non-finite value is left as it is and the next one unwraps against it unchanged.
pub fn unwrap_phase_deg(phases: &mut [f64]) {
    for i in 1..phases.len() {
        let prev = phases[i - 1];
        let p = phases[i];
        if !(prev.is_finite() && p.is_finite()) {
            continue;
        }
        let d = p - prev;
        if d.abs() > 180.0 {
            phases[i] = p - 360.0 * ((d + 180.0) / 360.0).floor();
        }
    }
}

/// Options of an unbalance-response sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct UnbalanceOptions {
    /// Spin speeds [rad/s] (finite, ≥ 0; any order).
    pub speeds_rad_s: Vec<f64>,
    /// The unbalances (empty: none, a zero response).
    pub unbalance: Vec<Unbalance>,
    /// Structural Rayleigh damping ratio fitted at the first two bending modes (0: the model
    /// file's `[damping]` section, none without one; [`crate::analysis::damping`]).
    pub damping_ratio: f64,
    /// Mesh nodes to report besides the disks and bearings (stations `node<N>`).
    pub extra_nodes: Vec<usize>,
}

impl UnbalanceOptions {
    /// `amount_kg_m` at angle 0 on "the disk" ([`stations::reference_node`]) over `speeds_rad_s`.
    pub fn at_reference_node(
        rotor: &Rotor,
        speeds_rad_s: Vec<f64>,
        amount_kg_m: f64,
        damping_ratio: f64,
    ) -> Self {
        Self {
            speeds_rad_s,
            unbalance: vec![Unbalance {
                node: stations::reference_node(rotor),
                amount_kg_m,
                phase_rad: 0.0,
            }],
            damping_ratio,
            extra_nodes: Vec::new(),
        }
    }
}

/// The response of one station at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StationResponse {
    /// Displacement along Y \[m\].
    pub v: Phasor,
    /// Displacement along Z \[m\].
    pub w: Phasor,
    /// Bearing force along Y \[N\] (zero amplitude at stations without a bearing).
    pub force_v: Phasor,
    /// Bearing force along Z \[N\].
    pub force_w: Phasor,
}

/// The response of a sweep at the named stations ([`stations::named`]).
#[derive(Debug, Clone)]
pub struct UnbalanceResponse {
    /// Spin speeds [rad/s], as asked.
    pub speeds_rad_s: Vec<f64>,
    /// The stations reported: the disks (or midspan) and the bearings.
    pub stations: Vec<Station>,
    /// `response[speed][station]`.
    pub response: Vec<Vec<StationResponse>>,
    /// Remarks: the rotor's, frozen cracks, no damping at all.
    pub warnings: Vec<String>,
}

impl UnbalanceResponse {
    /// The response as columns (the CSV of `rotorcrack unbalance`, the Python package's
    /// arrays): `speed_rpm` (`speeds_rpm`, the sweep's speeds as the caller wrote them), then per
    /// station `<s>_v_amplitude_m`, `<s>_v_phase_deg`, `<s>_w_amplitude_m`, `<s>_w_phase_deg`
    /// and, at a bearing, `<s>_force_v_amplitude_n`, `<s>_force_w_amplitude_n`.
    pub fn columns(&self, speeds_rpm: &[f64]) -> Vec<Column> {
        let mut out = vec![Column::new("speed_rpm", speeds_rpm.to_vec())];
        for (k, st) in self.stations.iter().enumerate() {
            let column = |what: &str, f: &dyn Fn(&StationResponse) -> f64| {
                Column::new(
                    format!("{}_{what}", st.name),
                    self.response.iter().map(|row| f(&row[k])).collect(),
                )
            };
            out.push(column("v_amplitude_m", &|r| r.v.amplitude));
            out.push(column("v_phase_deg", &|r| r.v.phase_deg));
            out.push(column("w_amplitude_m", &|r| r.w.amplitude));
            out.push(column("w_phase_deg", &|r| r.w.phase_deg));
            if st.bearing.is_some() {
                out.push(column("force_v_amplitude_n", &|r| r.force_v.amplitude));
                out.push(column("force_w_amplitude_n", &|r| r.force_w.amplitude));
            }
        }
        out
    }
}

/// Steady unbalance response of `rotor` over `options.speeds_rad_s` at the named stations, with
/// the bearing forces $\hat f = (K_b + i\Omega C_b)\hat q$ at the bearing stations.
pub fn run(rotor: &Rotor, options: &UnbalanceOptions) -> Result<UnbalanceResponse> {
    crate::analysis::grid::check_speeds_rad_s(&options.speeds_rad_s)?;
    let ratio = options.damping_ratio;
    if !ratio.is_finite() {
        return Err(Error::invalid("damping_ratio", ratio, "must be finite"));
    }
    let structural = crate::analysis::damping::structural_matrix(rotor, ratio)?;
    let mut stations = stations::named(rotor);
    for &node in &options.extra_nodes {
        if node >= rotor.node_count() {
            return Err(Error::invalid(
                "extra_nodes",
                node,
                format!("the mesh has nodes 0..{}", rotor.node_count() - 1),
            ));
        }
        stations.push(Station {
            name: format!("node{node}"),
            node,
            bearing: None,
        });
    }
    let mut warnings = rotor.warnings.clone();
    warnings.extend(rotor.speed_warnings(&options.speeds_rad_s));
    let fixed = speed_independent_band(rotor, structural.as_ref())?;
    let gyroscopic = rotor.gyroscopic_band();
    // every speed is its own problem: solved in parallel, collected in speed order
    // (the first error in speed order is the one reported, whichever thread met it first)
    let rows: Vec<Result<(Vec<StationResponse>, Vec<String>)>> = options
        .speeds_rad_s
        .par_iter()
        .map(|&speed| {
            let res = match &fixed {
                Some(t) => solve(
                    rotor,
                    &options.unbalance,
                    t,
                    &[(c64::new(0.0, speed * speed), gyroscopic)],
                    speed,
                )?,
                None => steady_state(rotor, &options.unbalance, structural.as_ref(), speed)?,
            };
            let bearings = rotor.bearing_coefficients_at(speed)?;
            let at = |n: usize, d: usize| {
                rotor
                    .reduced(n, d)
                    .map_or(c64::new(0.0, 0.0), |r| res.displacement[r])
            };
            let row = stations
                .iter()
                .map(|st| {
                    let q = [at(st.node, 0), at(st.node, 1)];
                    let f = st.bearing.map_or([c64::new(0.0, 0.0); 2], |i| {
                        let c = &bearings[i];
                        [0, 1].map(|r| {
                            (0..2)
                                .map(|s| {
                                    q[s] * c64::new(
                                        c.stiffness_n_m[(r, s)],
                                        speed * c.damping_ns_m[(r, s)],
                                    )
                                })
                                .sum::<c64>()
                        })
                    });
                    StationResponse {
                        v: Phasor::of(q[0]),
                        w: Phasor::of(q[1]),
                        force_v: Phasor::of(f[0]),
                        force_w: Phasor::of(f[1]),
                    }
                })
                .collect();
            Ok((row, res.warnings))
        })
        .collect();
    let mut response = Vec::with_capacity(rows.len());
    for r in rows {
        let (row, notes) = r?;
        for w in notes {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
        response.push(row);
    }
    let undamped_bearings = rotor.definition.bearings.iter().all(|(_, b)| {
        b.coefficients
            .iter()
            .all(|c| c.damping_ns_m.iter().all(|v| *v == 0.0))
    });
    if !crate::analysis::damping::has_structural(rotor, ratio) && undamped_bearings {
        warnings.push(
            "the model has no damping: amplitudes near critical speeds are unbounded \
             (use --damping-ratio)"
                .into(),
        );
    }
    Ok(UnbalanceResponse {
        speeds_rad_s: options.speeds_rad_s.clone(),
        stations,
        response,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::unwrap_phase_deg;

    /// Phases unwrap to within 180° of their neighbour in one step each; a huge value (where
    /// subtracting whole turns one by one never changed it) and non-finite values end at once.
    #[test]
    fn phases_unwrap_in_one_step_even_when_absurd() {
        let mut p = vec![170.0, -170.0, -10.0, 175.0, -175.0];
        unwrap_phase_deg(&mut p);
        assert_eq!(p, vec![170.0, 190.0, 350.0, 175.0, 185.0]);
        // (1e300 has no meaningful turn count: that it returns is the point)
        let mut odd = vec![0.0, 1e300, f64::INFINITY, f64::NAN, 10.0];
        unwrap_phase_deg(&mut odd);
        assert_eq!(odd[2], f64::INFINITY);
        assert!(odd[3].is_nan());
        assert_eq!(odd[4], 10.0);
    }
}
