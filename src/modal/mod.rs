//! Modal analysis at one spin speed: natural whirl frequencies, log decrements, whirl directions
//! and mode shapes of $M\ddot q + (C + \Omega G)\dot q + Kq = 0$ (PHYSICS.md §5, paper Eq. 10).
//!
//! Eigenvalues are $\lambda = \xi \pm i\omega$; we keep $\omega > 0$, report the damped natural
//! frequency $\omega$, the log decrement $\delta = -2\pi\xi/\omega$ and the damping ratio
//! $\zeta = -\xi/|\lambda|$. Non-rotating undamped symmetric models go through the symmetric
//! generalised problem $K\phi = \omega^2 M\phi$; everything else through the state-space form.

pub mod dense;
pub mod refine;
pub mod whirl;

use faer::{Mat, c64};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::linalg::banded::{Banded, BandedLu};
use crate::linalg::complex_band::QuadraticBand;
use crate::linalg::krylov::{
    ComplexPairs, KrylovStart, SymmetricPairs, arnoldi_state_space, lanczos_shift_invert,
};
use crate::rotor::{Rotor, SystemMatrices};
pub use whirl::Whirl;

/// Plane of a planar mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Plane {
    /// Motion along Y (the paper's ω_V).
    V,
    /// Motion along Z (the paper's ω_H).
    H,
    /// Motion along another direction (e.g. a crack at an intermediate orientation).
    #[serde(rename = "inclined")]
    Inclined,
}

/// A planar mode within this angle [deg] of Y or Z is labelled V or H.
pub const PLANE_TOLERANCE_DEG: f64 = 0.5;

/// Which eigen-solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Solver {
    /// Banded shift-invert Krylov (Lanczos / Arnoldi); falls back to dense if it fails.
    #[default]
    Krylov,
    /// Dense faer eigen-solve of the whole problem (balanced state matrix); the reference.
    Dense,
}

/// One natural mode at a given spin speed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Mode {
    /// Real part $\xi$ of the eigenvalue [1/s].
    pub eigenvalue_re: f64,
    /// Damped natural frequency $\omega$ [rad/s].
    pub frequency_rad_s: f64,
    /// Damped natural frequency [Hz].
    pub frequency_hz: f64,
    /// Logarithmic decrement $\delta = -2\pi\xi/\omega$ [-].
    pub log_dec: f64,
    /// Damping ratio $\zeta = -\xi/|\lambda|$ [-].
    pub damping_ratio: f64,
    /// Whirl direction.
    pub whirl: Whirl,
    /// Whirl index in [-1, 1] (+1 circular forward, -1 circular backward, 0 planar).
    pub whirl_index: f64,
    /// Plane of a planar mode: vertical (V, motion along Y), horizontal (H, along Z) or inclined;
    /// `None` for whirling modes and members of a repeated pair.
    pub plane: Option<Plane>,
    /// Direction of motion of a planar mode [deg], from +Y towards +Z, in [0, 180).
    pub polarisation_deg: Option<f64>,
    /// Complex mode shape on all DOFs (constrained ones are zero), normalised so that the largest
    /// translation is 1.
    #[serde(skip)]
    pub shape: Vec<c64>,
}

/// Result of a modal analysis at one speed.
#[derive(Debug, Clone)]
pub struct ModalResult {
    /// Spin speed [rad/s].
    pub speed_rad_s: f64,
    /// Modes sorted by frequency (rigid-body and overdamped roots excluded).
    pub modes: Vec<Mode>,
    /// Number of rigid-body (zero-frequency) modes that were found and left out.
    pub rigid_body_modes: usize,
    /// Things the user should know (unsupported model, overdamped roots, ...).
    pub warnings: Vec<String>,
    /// Warm start for a nearby problem (the next speed of a sweep); empty after a dense solve.
    pub next_start: KrylovStart,
}

/// Natural modes of `rotor` at `speed_rad_s`: the `count` lowest by frequency.
pub fn analyse(
    rotor: &Rotor,
    speed_rad_s: f64,
    count: usize,
    solver: Solver,
) -> Result<ModalResult> {
    let sys = rotor.system(speed_rad_s)?;
    analyse_system(rotor, &sys, count, solver)
}

/// As [`analyse`] with matrices already assembled (lets callers modify them, e.g. cracks).
pub fn analyse_system(
    rotor: &Rotor,
    sys: &SystemMatrices,
    count: usize,
    solver: Solver,
) -> Result<ModalResult> {
    analyse_system_from(rotor, sys, count, solver, &KrylovStart::default())
}

/// As [`analyse_system`], starting the Krylov solver from `start` (see [`ModalResult::next_start`]).
pub fn analyse_system_from(
    rotor: &Rotor,
    sys: &SystemMatrices,
    count: usize,
    solver: Solver,
    start: &KrylovStart,
) -> Result<ModalResult> {
    if count == 0 {
        return Err(Error::invalid("modes", 0, "ask for at least one mode"));
    }
    let n = sys.mass.nrows();
    let count = count.min(n);
    let no_gyroscopic = sys.speed_rad_s == 0.0 || sys.gyroscopic.norm_max() == 0.0;
    let undamped = no_gyroscopic && sys.damping.norm_max() == 0.0 && is_symmetric(&sys.stiffness);
    let mut warnings = rotor.warnings.clone();
    if rotor.is_unsupported() {
        warnings.push(
            "the shaft has no bearing and no supported end: rigid-body modes are left out"
                .to_string(),
        );
    }
    let rigid_limit = 1e-5 * frequency_scale(sys);
    // Shift-invert at σ = 0 needs a nonsingular K; rigid-body motion makes it singular, and then
    // a small negative shift σ = -1 s⁻² is used and the zero roots are filtered out.
    let singular_error = |e: &Error| {
        matches!(
            e,
            Error::Numerical {
                routine: "banded LU",
                ..
            }
        )
    };

    let mut raw: Vec<(c64, Vec<c64>)> = Vec::new();
    let mut rigid = 0;
    let mut overdamped = 0;
    let mut singular = false;
    let mut next_start = KrylovStart::default();
    if undamped {
        let pairs = match solver {
            Solver::Krylov => {
                match lanczos_shift_invert(&sys.stiffness, &sys.mass, sys.band, count, 0.0) {
                    Err(e) if singular_error(&e) => {
                        singular = true;
                        lanczos_shift_invert(&sys.stiffness, &sys.mass, sys.band, count + 6, -1.0)
                    }
                    other => other,
                }
                .or_else(|_| dense::symmetric_generalized(&sys.stiffness, &sys.mass))?
            }
            Solver::Dense => {
                singular =
                    BandedLu::factor_combination(&[(1.0, &sys.stiffness)], sys.band).is_err();
                dense::symmetric_generalized(&sys.stiffness, &sys.mass)?
            }
        };
        let SymmetricPairs { values, vectors } = pairs;
        for (lam, v) in values.into_iter().zip(vectors) {
            let w = lam.max(0.0).sqrt();
            if singular && w < rigid_limit {
                rigid += 1;
                continue;
            }
            raw.push((
                c64::new(0.0, w),
                v.into_iter().map(|x| c64::new(x, 0.0)).collect(),
            ));
        }
    } else {
        let d = total_damping(sys);
        let mut want = 2 * count;
        loop {
            let pairs: ComplexPairs = match solver {
                Solver::Krylov => match arnoldi_state_space(
                    &sys.mass,
                    &d,
                    &sys.stiffness,
                    sys.band,
                    want,
                    0.0,
                    start,
                ) {
                    Err(e) if singular_error(&e) => {
                        singular = true;
                        arnoldi_state_space(
                            &sys.mass,
                            &d,
                            &sys.stiffness,
                            sys.band,
                            want + 8,
                            -1.0,
                            &KrylovStart::default(),
                        )
                    }
                    other => other,
                }
                .or_else(|_| dense::state_space(&sys.mass, &d, &sys.stiffness))?,
                Solver::Dense => {
                    singular =
                        BandedLu::factor_combination(&[(1.0, &sys.stiffness)], sys.band).is_err();
                    dense::state_space(&sys.mass, &d, &sys.stiffness)?
                }
            };
            raw.clear();
            rigid = 0;
            overdamped = 0;
            if pairs.krylov_steps > 0 && !singular {
                // warm start for the next speed: the converged vectors plus a little of the
                // generic start vector, so that modes entering the wanted set are not missed
                let mut z = pairs.warm_start_vector();
                let norm = z.iter().map(|x| x * x).sum::<f64>().sqrt();
                for (i, zi) in z.iter_mut().enumerate() {
                    *zi += 0.1 * norm * (1.0 + ((i * 7919) % 101) as f64 / 101.0)
                        / (2.0 * n as f64).sqrt();
                }
                next_start = KrylovStart {
                    vector: Some(z),
                    first_check: Some(pairs.krylov_steps),
                };
            }
            for (lam, v) in pairs.values.into_iter().zip(pairs.vectors) {
                if singular && lam.norm() < rigid_limit {
                    rigid += 1;
                } else if lam.im.abs() <= 1e-9 * lam.norm() {
                    overdamped += 1;
                } else if lam.im > 0.0 {
                    raw.push((lam, v));
                }
            }
            if raw.len() >= count || solver == Solver::Dense || want >= 2 * n {
                break;
            }
            want = (2 * want).min(2 * n);
        }
        rigid /= 2; // each rigid-body mode is a double root of the state matrix
    }
    if overdamped > 0 {
        warnings.push(format!("{overdamped} real (overdamped) roots left out"));
    }
    raw.sort_by(|a, b| a.0.im.total_cmp(&b.0.im));
    raw.truncate(count);
    if raw.len() < count {
        warnings.push(format!(
            "only {} oscillating modes exist; {count} were asked for",
            raw.len()
        ));
    }
    let mut modes: Vec<Mode> = raw
        .into_iter()
        .map(|(lam, v)| make_mode(rotor, lam, &v))
        .collect();
    mark_degenerate_pairs(&mut modes);
    Ok(ModalResult {
        speed_rad_s: sys.speed_rad_s,
        modes,
        rigid_body_modes: rigid,
        warnings,
        next_start,
    })
}

/// $D = C + \Omega G$.
pub fn total_damping(sys: &SystemMatrices) -> Mat<f64> {
    let n = sys.mass.nrows();
    Mat::<f64>::from_fn(n, n, |i, j| {
        sys.damping[(i, j)] + sys.speed_rad_s * sys.gyroscopic[(i, j)]
    })
}

fn is_symmetric(a: &Mat<f64>) -> bool {
    let tol = 1e-12 * a.norm_max();
    (0..a.nrows()).all(|i| (0..i).all(|j| (a[(i, j)] - a[(j, i)]).abs() <= tol))
}

/// A frequency scale of the model [rad/s]: $\sqrt{\max K_{ii}/\max M_{ii}}$ over translations.
fn frequency_scale(sys: &SystemMatrices) -> f64 {
    let n = sys.mass.nrows();
    let kmax = (0..n)
        .map(|i| sys.stiffness[(i, i)].abs())
        .fold(0.0, f64::max);
    let mmax = (0..n).map(|i| sys.mass[(i, i)].abs()).fold(0.0, f64::max);
    (kmax / mmax).sqrt()
}

pub(crate) fn make_mode(rotor: &Rotor, lam: c64, reduced: &[c64]) -> Mode {
    let mut shape = rotor.expand(reduced);
    // normalise: largest translation becomes 1 (real)
    let mut best = c64::new(0.0, 0.0);
    for node in shape.chunks_exact(4) {
        for &t in &node[..2] {
            if t.norm() > best.norm() {
                best = t;
            }
        }
    }
    if best.norm() == 0.0 {
        best = shape
            .iter()
            .copied()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or(c64::new(1.0, 0.0));
    }
    if best.norm() > 0.0 {
        let inv = c64::new(1.0, 0.0) / best;
        shape.iter_mut().for_each(|x| *x *= inv);
    }
    let index = whirl::whirl_index(&shape);
    let omega = lam.im;
    let (plane, polarisation_deg) = if whirl::classify(index) == Whirl::None {
        // principal direction of the (real) translations: ½ atan2(2 Σvw, Σv² − Σw²)
        let (mut svv, mut sww, mut svw) = (0.0, 0.0, 0.0);
        for node in shape.chunks_exact(4) {
            let (v, w) = (node[0].re, node[1].re);
            svv += v * v;
            sww += w * w;
            svw += v * w;
        }
        let mut deg = 0.5 * (2.0 * svw).atan2(svv - sww).to_degrees();
        if deg < 0.0 {
            deg += 180.0;
        }
        let plane = if deg.min(180.0 - deg) <= PLANE_TOLERANCE_DEG {
            Plane::V
        } else if (deg - 90.0).abs() <= PLANE_TOLERANCE_DEG {
            Plane::H
        } else {
            Plane::Inclined
        };
        (Some(plane), Some(deg))
    } else {
        (None, None)
    };
    Mode {
        eigenvalue_re: lam.re,
        frequency_rad_s: omega,
        frequency_hz: omega / (2.0 * std::f64::consts::PI),
        log_dec: -2.0 * std::f64::consts::PI * lam.re / omega,
        damping_ratio: -lam.re / lam.norm(),
        whirl: whirl::classify(index),
        whirl_index: index,
        plane,
        polarisation_deg,
        shape,
    }
}

/// Members of a (numerically) repeated pair have no defined whirl: any combination of the two
/// eigenvectors is an eigenvector, so the direction the solver happened to return is meaningless.
/// `modes` may be in any order.
pub(crate) fn mark_degenerate_pairs(modes: &mut [Mode]) {
    let mut repeated = vec![false; modes.len()];
    for i in 0..modes.len() {
        for j in i + 1..modes.len() {
            let (a, b) = (modes[i].frequency_rad_s, modes[j].frequency_rad_s);
            let (da, db) = (modes[i].eigenvalue_re, modes[j].eigenvalue_re);
            if (a - b).abs() <= 1e-7 * a.abs() && (da - db).abs() <= 1e-7 * a.abs().max(1e-300) {
                repeated[i] = true;
                repeated[j] = true;
            }
        }
    }
    for (m, r) in modes.iter_mut().zip(repeated) {
        if r {
            m.whirl = Whirl::None;
            m.plane = None;
            m.polarisation_deg = None;
        }
    }
}

/// $T(\lambda) = \lambda^2 M + \lambda (C + \Omega G) + K$ of `sys` in band storage.
pub fn quadratic_band(sys: &SystemMatrices) -> Result<QuadraticBand> {
    QuadraticBand::new(
        Banded::from_dense(&sys.mass, sys.band),
        Banded::from_combination(
            &[(1.0, &sys.damping), (sys.speed_rad_s, &sys.gyroscopic)],
            sys.band,
        ),
        Banded::from_dense(&sys.stiffness, sys.band),
    )
}

/// The paper's frequency parameter (§4.3): $\varpi^4 = \rho_{ref} A L^4 \omega^2 / (E_{ref} I)$ with
/// $A=\pi R^2$, $I=\pi R^4/4$ and the reference material of [`crate::section::ShaftMaterial::reference`].
pub fn frequency_parameter(rotor: &Rotor, frequency_rad_s: f64) -> Result<f64> {
    let reference = rotor.definition.material.reference()?;
    let r = rotor.section.radius_m;
    let pi = std::f64::consts::PI;
    let area = pi * r * r;
    let inertia = pi * r.powi(4) / 4.0;
    let l = rotor.definition.length_m;
    let w4 = reference.density_kg_m3 * area * l.powi(4) * frequency_rad_s.powi(2)
        / (reference.youngs_modulus_pa * inertia);
    Ok(w4.powf(0.25))
}
