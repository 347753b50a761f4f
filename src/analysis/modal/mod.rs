//! Modal analysis at one spin speed: natural whirl frequencies, log decrements, whirl directions
//! and mode shapes of $M\ddot q + (C + \Omega G)\dot q + Kq = 0$ (docs/physics.md §5, paper Eq. 10).
//!
//! Eigenvalues are $\lambda = \xi \pm i\omega$; we keep $\omega > 0$, report the damped natural
//! frequency $\omega$, the log decrement $\delta = -2\pi\xi/\omega$ and the damping ratio
//! $\zeta = -\xi/|\lambda|$. Non-rotating undamped symmetric models go through the symmetric
//! generalised problem $K\phi = \omega^2 M\phi$; everything else through the state-space form.

pub mod dense;
pub mod refine;
pub mod whirl;

use faer::c64;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::linalg::banded::{Banded, BandedLu};
use crate::linalg::krylov::{
    ComplexPairs, KrylovStart, SymmetricPairs, arnoldi_state_space, lanczos_shift_invert,
};
use crate::model::rotor::{Rotor, SystemMatrices};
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

/// A planar mode within this angle \[deg\] of Y or Z is labelled V or H.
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
    /// Damped natural frequency \[Hz\].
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
    /// Direction of motion of a planar mode \[deg\], from +Y towards +Z, in [0, 180).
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

/// Options of a modal analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalOptions {
    /// Spin speed [rad/s] (finite, ≥ 0).
    pub speed_rad_s: f64,
    /// Number of modes, lowest by frequency (≥ 1).
    pub modes: usize,
    /// Eigen-solver.
    pub solver: Solver,
}

impl Default for ModalOptions {
    /// At rest, eight modes, the Krylov solver.
    fn default() -> Self {
        Self {
            speed_rad_s: 0.0,
            modes: 8,
            solver: Solver::Krylov,
        }
    }
}

/// Natural modes of `rotor` as `options` ask (the analyses' common entry point; [`analyse`]
/// is the same with positional arguments).
pub fn run(rotor: &Rotor, options: &ModalOptions) -> Result<ModalResult> {
    let speed = options.speed_rad_s;
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(Error::invalid(
            "speed_rad_s",
            speed,
            "speed must be finite and >= 0",
        ));
    }
    analyse(rotor, speed, options.modes, options.solver)
}

/// Natural modes of `rotor` at `speed_rad_s`: the `count` lowest by frequency.
pub fn analyse(
    rotor: &Rotor,
    speed_rad_s: f64,
    count: usize,
    solver: Solver,
) -> Result<ModalResult> {
    let sys = rotor.system(speed_rad_s)?;
    let mut res = analyse_system(rotor, &sys, count, solver)?;
    res.warnings.extend(rotor.speed_warnings(&[speed_rad_s]));
    Ok(res)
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
    let n = sys.mass.size();
    let count = count.min(n);
    let no_gyroscopic = sys.speed_rad_s == 0.0 || sys.gyroscopic.max_abs() == 0.0;
    let undamped = no_gyroscopic
        && sys.damping.max_abs() == 0.0
        && sys
            .stiffness
            .is_symmetric_within(1e-12 * sys.stiffness.max_abs());
    let mut warnings = rotor.warnings.clone();
    if rotor.is_unsupported() {
        warnings.push(
            "the shaft has no bearing and no supported end: rigid-body modes are left out"
                .to_string(),
        );
    }
    let rigid_limit = 1e-5 * frequency_scale(sys);
    // ω²/scale² below 1e-14: zero to rounding
    let zero_limit = ZERO_FREQUENCY * frequency_scale(sys);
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
    let mut rigid: usize;
    let mut overdamped = 0;
    let mut singular = false;
    let mut next_start = KrylovStart::default();
    if undamped {
        // the lowest pairs; when some are rigid-body or divergent roots that the LU did not
        // flag (and so made no room for), ask once more for as many again
        let mut want = count;
        let mut divergent;
        loop {
            let mut dense_used = solver == Solver::Dense;
            let pairs = match solver {
                Solver::Krylov => match undamped_krylov(rotor, sys, want) {
                    Ok((p, s)) => {
                        singular = s;
                        p
                    }
                    Err(e) => {
                        warnings.push(format!(
                            "the Krylov solver failed ({e}); the dense solver was used instead"
                        ));
                        dense_used = true;
                        let (k, m) = (sys.stiffness.to_dense()?, sys.mass.to_dense()?);
                        dense::symmetric_generalized(&k, &m)?
                    }
                },
                Solver::Dense => {
                    singular = BandedLu::factor_combination(&[(1.0, &sys.stiffness)]).is_err();
                    let (k, m) = (sys.stiffness.to_dense()?, sys.mass.to_dense()?);
                    dense::symmetric_generalized(&k, &m)?
                }
            };
            let SymmetricPairs { values, vectors } = pairs;
            // zero to rounding: below 1e-14 of the scale squared after shift-invert, and below
            // n·ε of the largest eigenvalue from a dense solve (its error is absolute)
            let mut zero = zero_limit * zero_limit;
            if dense_used {
                let largest = values.iter().fold(0.0f64, |a, l| a.max(l.abs()));
                zero = zero.max(n as f64 * f64::EPSILON * largest);
            }
            raw.clear();
            rigid = 0;
            divergent = 0;
            for (lam, v) in values.into_iter().zip(vectors) {
                // a rigid-body mode: below the limit when K is singular, and a numerical
                // zero whether or not the LU noticed (rounding can leave a tiny pivot)
                if (singular && lam.abs().sqrt() < rigid_limit) || lam.abs() < zero {
                    rigid += 1;
                    continue;
                }
                if lam < 0.0 {
                    // K not positive definite (a negative stiffness): a static divergence, a
                    // real root pair ±√(−λ), not a vibration mode
                    divergent += 1;
                    continue;
                }
                raw.push((
                    c64::new(0.0, lam.sqrt()),
                    v.into_iter().map(|x| c64::new(x, 0.0)).collect(),
                ));
            }
            if raw.len() >= count || dense_used || want >= n || rigid + divergent == 0 {
                break;
            }
            want = (count + rigid + divergent + 2).min(n);
        }
        if divergent > 0 {
            warnings.push(format!(
                "the stiffness matrix is not positive definite: {divergent} static divergence \
                 root(s) (real, one growing) left out; check for negative stiffness"
            ));
        }
    } else {
        let d = total_damping(sys)?;
        let mut want = 2 * count;
        let mut fallback: Option<String> = None;
        loop {
            let pairs: ComplexPairs = match solver {
                Solver::Krylov => {
                    let first = if singular {
                        // K is singular in fact (a numerical zero root at σ = 0 below)
                        Err(Error::numerical("banded LU", "a zero root at σ = 0"))
                    } else {
                        arnoldi_state_space(&sys.mass, &d, &sys.stiffness, want, 0.0, start)
                    };
                    match first {
                        Err(e) if singular_error(&e) => {
                            singular = true;
                            arnoldi_state_space(
                                &sys.mass,
                                &d,
                                &sys.stiffness,
                                want + 8,
                                -1.0,
                                &KrylovStart::default(),
                            )
                        }
                        other => other,
                    }
                    .or_else(|e| {
                        fallback = Some(e.to_string());
                        dense_state_space(sys, &d)
                    })?
                }
                Solver::Dense => {
                    singular = BandedLu::factor_combination(&[(1.0, &sys.stiffness)]).is_err();
                    dense_state_space(sys, &d)?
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
            // zero to rounding (a dense solve's error is absolute: about √(nε) of the largest
            // root for the double zero root of a rigid-body mode)
            let mut zero = zero_limit;
            if solver == Solver::Dense || fallback.is_some() {
                let largest = pairs.values.iter().fold(0.0f64, |a, l| a.max(l.norm()));
                zero = zero.max((2.0 * n as f64 * f64::EPSILON).sqrt() * largest);
            }
            if !singular && pairs.values.iter().any(|l| l.norm() < zero) {
                // a rigid-body root the LU did not flag: shift-invert at σ = 0 amplified it
                // and blurred the rest, so solve again at the negative shift
                singular = true;
                if solver == Solver::Krylov {
                    next_start = KrylovStart::default();
                    continue;
                }
            }
            for (lam, v) in pairs.values.into_iter().zip(pairs.vectors) {
                if lam.norm()
                    < if singular {
                        rigid_limit.max(zero)
                    } else {
                        zero
                    }
                {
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
        if let Some(e) = fallback {
            warnings.push(format!(
                "the Krylov solver failed ({e}); the dense solver was used instead"
            ));
        }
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

/// Shift-invert Lanczos at σ = 0, or at σ = −1 s⁻² when $K$ is singular (rigid-body motion;
/// then six more pairs are asked for, to make room for the zero roots). Returns the pairs and
/// whether $K$ was singular.
fn lanczos_with_retry(
    k: &Banded,
    m: &Banded,
    count: usize,
    first_check: Option<usize>,
) -> Result<(SymmetricPairs, bool)> {
    let shifted = || lanczos_shift_invert(k, m, count + 6, -1.0, first_check.map(|f| f + 6));
    match lanczos_shift_invert(k, m, count, 0.0, first_check) {
        Err(Error::Numerical {
            routine: "banded LU",
            ..
        }) => shifted().map(|p| (p, true)),
        // a numerical zero root that the LU did not flag: σ = 0 amplified it and blurred the
        // others, so K is treated as singular
        Ok(p)
            if {
                let zero = ZERO_FREQUENCY * frequency_scale_of(k, m);
                p.values.iter().any(|l| l.abs() < zero * zero)
            } =>
        {
            shifted().map(|p| (p, true))
        }
        other => other.map(|p| (p, false)),
    }
}

/// Free DOFs of the two bending planes, (v, Γ) and (w, β), if $K$ and $M$ do not couple them
/// (no cross-coupled bearing, no crack at an intermediate angle).
fn bending_planes(rotor: &Rotor, sys: &SystemMatrices) -> Option<[Vec<usize>; 2]> {
    let plane_of = |r: usize| match rotor.free_dofs[r] % crate::element::DOF_PER_NODE {
        0 | 3 => 0,
        _ => 1,
    };
    let n = sys.mass.size();
    for m in [&sys.stiffness, sys.mass.as_ref()] {
        for i in 0..n {
            let (lo, row) = m.row(i);
            if row
                .iter()
                .enumerate()
                .any(|(t, v)| *v != 0.0 && plane_of(i) != plane_of(lo + t))
            {
                return None;
            }
        }
    }
    let mut planes = [Vec::new(), Vec::new()];
    for r in 0..n {
        planes[plane_of(r)].push(r);
    }
    Some(planes)
}

/// If plane (w, β) equals plane (v, Γ) up to the sign of the rotations (an isotropic rotor:
/// $K_{ab}^{(w,\beta)} = s_a s_b K_{ab}^{(v,\Gamma)}$ with $s = +1$ for translations and $-1$ for
/// rotations, the same for $M$), the signs $s$.
fn mirrored_planes(
    rotor: &Rotor,
    sys: &SystemMatrices,
    planes: &[Vec<usize>; 2],
) -> Option<Vec<f64>> {
    let [p0, p1] = planes;
    if p0.len() != p1.len() {
        return None;
    }
    let dpn = crate::element::DOF_PER_NODE;
    let mut signs = Vec::with_capacity(p0.len());
    for (&a, &b) in p0.iter().zip(p1) {
        let (ga, gb) = (rotor.free_dofs[a], rotor.free_dofs[b]);
        // v ↔ w (translations), Γ ↔ β (rotations), at the same node
        match (ga % dpn, gb % dpn) {
            _ if ga / dpn != gb / dpn => return None,
            (0, 1) => signs.push(1.0),
            (3, 2) => signs.push(-1.0),
            _ => return None,
        }
    }
    let w = sys.band.lower.max(sys.band.upper);
    for a in sys_pairs(p0.len(), w) {
        let (i, j) = a;
        let s = signs[i] * signs[j];
        for m in [&sys.stiffness, sys.mass.as_ref()] {
            let (x, y) = (m.get(p0[i], p0[j]), m.get(p1[i], p1[j]));
            if (y - s * x).abs() > 1e-13 * x.abs().max(y.abs()) {
                return None;
            }
        }
    }
    Some(signs)
}

/// Index pairs (i, j) of an n×n matrix with |i − j| ≤ w (a plane's band lies inside the band of
/// the full matrix).
fn sys_pairs(n: usize, w: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n).flat_map(move |i| (i.saturating_sub(w)..(i + w + 1).min(n)).map(move |j| (i, j)))
}

/// Lowest `count` undamped pairs by Lanczos. When the bending planes decouple, each plane is
/// solved on its own: half the size, and repeated eigenvalues of an isotropic rotor (one per
/// plane) become simple ones, which a single-vector Krylov method finds reliably.
fn undamped_krylov(
    rotor: &Rotor,
    sys: &SystemMatrices,
    count: usize,
) -> Result<(SymmetricPairs, bool)> {
    let Some(planes) = bending_planes(rotor, sys) else {
        // coupled planes (a crack at an intermediate angle, cross-coupled bearings): whatever
        // couples the planes also splits the pairs, so the spectrum is simple and convergence
        // may be tested early
        return lanczos_with_retry(&sys.stiffness, &sys.mass, count, Some(count + 6));
    };
    let n = sys.mass.size();
    let solve_plane = |idx: &[usize], want: usize| -> Result<(SymmetricPairs, bool)> {
        let (kp, mp) = (sys.stiffness.submatrix(idx), sys.mass.submatrix(idx));
        let want = want.min(idx.len());
        lanczos_with_retry(&kp, &mp, want, Some(want + 6))
    };
    if let Some(signs) = mirrored_planes(rotor, sys, &planes) {
        // isotropic: plane (w, β) is plane (v, Γ) with the rotations' signs flipped, so every
        // eigenvalue is double; solve one plane and mirror its vectors
        let (p, singular) = solve_plane(&planes[0], count.div_ceil(2))?;
        let mut values = Vec::with_capacity(2 * p.values.len());
        let mut vectors = Vec::with_capacity(2 * p.values.len());
        for (value, v) in p.values.into_iter().zip(p.vectors) {
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            for (i, x) in v.iter().enumerate() {
                a[planes[0][i]] = *x;
                b[planes[1][i]] = signs[i] * x;
            }
            values.extend([value, value]);
            vectors.extend([a, b]);
        }
        return Ok((SymmetricPairs { values, vectors }, singular));
    }
    // first ask each plane for a little over half; a plane all of whose values fall inside the
    // lowest `count` may hold more below the cut, and is solved again for `count`
    let mut results = Vec::with_capacity(2);
    for idx in &planes {
        let want = (count / 2 + 2).min(idx.len());
        results.push((solve_plane(idx, want)?, want));
    }
    let merged_cut = |results: &[((SymmetricPairs, bool), usize)]| {
        let mut all: Vec<f64> = results
            .iter()
            .flat_map(|((p, _), _)| p.values.iter().copied())
            .collect();
        all.sort_by(f64::total_cmp);
        let rigid_room = if results.iter().any(|((_, s), _)| *s) {
            6
        } else {
            0
        };
        all.get(count + rigid_room - 1)
            .copied()
            .unwrap_or(f64::INFINITY)
    };
    let cut = merged_cut(&results);
    for (pi, idx) in planes.iter().enumerate() {
        let ((p, _), want) = &results[pi];
        let complete = *want >= idx.len();
        if !complete && p.values.iter().all(|v| *v <= cut) {
            let again = solve_plane(idx, count)?;
            results[pi] = (again, count);
        }
    }
    let singular = results.iter().any(|((_, s), _)| *s);
    let mut pairs: Vec<(f64, Vec<f64>)> = Vec::new();
    for (((p, _), _), idx) in results.into_iter().zip(&planes) {
        for (value, v) in p.values.into_iter().zip(p.vectors) {
            let mut full = vec![0.0; n];
            for (a, &r) in idx.iter().enumerate() {
                full[r] = v[a];
            }
            pairs.push((value, full));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    pairs.truncate(count + if singular { 6 } else { 0 });
    let (values, vectors) = pairs.into_iter().unzip();
    Ok((SymmetricPairs { values, vectors }, singular))
}

/// $D = C + \Omega G$, in the band of the system.
pub fn total_damping(sys: &SystemMatrices) -> Result<Banded> {
    Banded::combination(&[(1.0, &sys.damping), (sys.speed_rad_s, &sys.gyroscopic)])
}

/// The dense state-space reference solve (after the size check of the dense copies).
fn dense_state_space(sys: &SystemMatrices, d: &Banded) -> Result<ComplexPairs> {
    dense::state_space(
        &sys.mass.to_dense()?,
        &d.to_dense()?,
        &sys.stiffness.to_dense()?,
    )
}

/// A root below this fraction of [`frequency_scale`] is zero to rounding (ω² below 1e-14 of
/// the scale's square): a rigid-body mode even where the LU did not find K singular.
const ZERO_FREQUENCY: f64 = 1e-7;

/// A frequency scale of the model [rad/s]: $\sqrt{\max K_{ii}/\max M_{ii}}$ over translations.
fn frequency_scale(sys: &SystemMatrices) -> f64 {
    frequency_scale_of(&sys.stiffness, &sys.mass)
}

/// [`frequency_scale`] of a stiffness and a mass matrix.
fn frequency_scale_of(k: &Banded, m: &Banded) -> f64 {
    let n = m.size();
    let kmax = (0..n).map(|i| k.diagonal(i).abs()).fold(0.0, f64::max);
    let mmax = (0..n).map(|i| m.diagonal(i).abs()).fold(0.0, f64::max);
    (kmax / mmax).sqrt()
}

pub(crate) fn make_mode(rotor: &Rotor, lam: c64, reduced: &[c64]) -> Mode {
    let mut shape = rotor.expand(reduced);
    // normalise: largest translation becomes 1 (real)
    let mut best = c64::new(0.0, 0.0);
    for node in shape.chunks_exact(4) {
        for &t in &node[..2] {
            if t.norm_sqr() > best.norm_sqr() {
                best = t;
            }
        }
    }
    if best.norm_sqr() == 0.0 {
        best = shape
            .iter()
            .copied()
            .max_by(|a, b| a.norm_sqr().total_cmp(&b.norm_sqr()))
            .unwrap_or(c64::new(1.0, 0.0));
    }
    if best.norm_sqr() > 0.0 {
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
        // + 0.0 turns the −0 of an undamped mode into 0
        log_dec: -2.0 * std::f64::consts::PI * lam.re / omega + 0.0,
        damping_ratio: -lam.re / lam.norm() + 0.0,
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
