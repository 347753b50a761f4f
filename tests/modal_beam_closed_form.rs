//! Natural frequencies of non-rotating homogeneous beams against independent references.
//!
//! * Euler–Bernoulli closed form $\omega_n = (\beta_nL)^2\sqrt{EI/(\rho AL^4)}$ with the classical
//!   $\beta_nL$ (Blevins, *Formulas for natural frequency and mode shape*, Table 8-1), on a very
//!   slender beam where shear and rotary inertia vanish.
//! * Timoshenko: the exact SS frequency equation (docs/physics.md §6), and for clamped–clamped and
//!   clamped–free beams the exact solution of the Timoshenko ODEs by a transfer matrix
//!   (matrix exponential of the first-order system) written here independently of the FE code.
//!
//! Beam: steel E = 210 GPa, ν = 0.3, ρ = 7800 kg/m³, D = 0.1 m, L = 1.25 m, Cowper κ.

use crate::common::*;
use nalgebra::{Matrix4, Vector4};
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::model::definition::EndCondition::{self, *};

const D: f64 = 0.1;
const L: f64 = 1.25;

/// Distinct bending frequencies (each appears once per plane) [rad/s].
fn fe_frequencies(
    elements: usize,
    ends: [EndCondition; 2],
    count: usize,
    length: f64,
    diameter: f64,
) -> Vec<f64> {
    let rotor = build(beam(length, diameter, elements, ends));
    let res = analyse(&rotor, 0.0, 2 * count, Solver::Krylov).unwrap();
    let f: Vec<f64> = res.modes.iter().map(|m| m.frequency_rad_s).collect();
    // the two planes give identical pairs
    for p in f.chunks(2) {
        assert!(rel(p[0], p[1]) < 1e-9, "planes differ: {p:?}");
    }
    f.iter().step_by(2).copied().collect()
}

/// Section data of the steel beam.
struct Beam {
    ei: f64,
    rho_a: f64,
    rho_i: f64,
    kappa_ga: f64,
}

fn steel_beam(diameter: f64) -> Beam {
    let s = steel();
    let pi = std::f64::consts::PI;
    let r = diameter / 2.0;
    let (a, i) = (pi * r * r, pi * r.powi(4) / 4.0);
    let kappa = 6.0 * 1.3 / (7.0 + 6.0 * 0.3);
    Beam {
        ei: s.youngs_modulus_pa * i,
        rho_a: s.density_kg_m3 * a,
        rho_i: s.density_kg_m3 * i,
        kappa_ga: kappa * s.shear_modulus_pa() * a,
    }
}

/// Exact SS Timoshenko frequency (lower root of the quadratic in ω²), docs/physics.md §6.
fn timoshenko_ss(n: usize) -> f64 {
    let b = steel_beam(D);
    let k = n as f64 * std::f64::consts::PI / L;
    let e_over_kg = b.ei / b.rho_i / (b.kappa_ga / b.rho_a); // E/(κG)
    let a2 = b.rho_i * b.rho_a / b.kappa_ga; // ρ²I/(κG) with A: ρI·ρA/(κGA)
    let a1 = b.rho_a + b.rho_i * k * k * (1.0 + e_over_kg);
    let a0 = b.ei * k.powi(4);
    let disc = (a1 * a1 - 4.0 * a2 * a0).sqrt();
    ((a1 - disc) / (2.0 * a2)).sqrt()
}

/// Exact Timoshenko frequencies by the transfer-matrix method on the nondimensional system
/// y = [w/L, ψ, M L/EI, V L²/EI], x̂ = x/L:
/// w' = ψ + s V, ψ' = M, M' = -V - r ψ, V' = -p w,
/// with s = EI/(κGA L²), r = ρI ω² L²/EI, p = ρA ω² L⁴/EI.
fn timoshenko_exact(ends: [EndCondition; 2], count: usize) -> Vec<f64> {
    let b = steel_beam(D);
    let det = |omega: f64| -> f64 {
        let s = b.ei / (b.kappa_ga * L * L);
        let r = b.rho_i * omega * omega * L * L / b.ei;
        let p = b.rho_a * omega * omega * L.powi(4) / b.ei;
        #[rustfmt::skip]
        let a = Matrix4::new(
            0.0, 1.0, 0.0, s,
            0.0, 0.0, 1.0, 0.0,
            0.0, -r, 0.0, -1.0,
            -p, 0.0, 0.0, 0.0,
        );
        let t = a.exp();
        // free components at x = 0 and constrained components at x = L
        let (free0, zero_l): ([usize; 2], [usize; 2]) = match ends {
            [Clamped, Clamped] => ([2, 3], [0, 1]),
            [Clamped, Free] => ([2, 3], [2, 3]),
            [SimplySupported, SimplySupported] => ([1, 3], [0, 2]),
            [SimplySupported, Free] => ([1, 3], [2, 3]),
            _ => unreachable!(),
        };
        let col = |j: usize| t * Vector4::from_fn(|i, _| if i == j { 1.0 } else { 0.0 });
        let (c0, c1) = (col(free0[0]), col(free0[1]));
        c0[zero_l[0]] * c1[zero_l[1]] - c0[zero_l[1]] * c1[zero_l[0]]
    };
    let mut roots = Vec::new();
    let mut w = 1.0;
    let mut fw = det(w);
    while roots.len() < count {
        let w2 = w * 1.002;
        let f2 = det(w2);
        if fw.signum() != f2.signum() {
            let (mut lo, mut hi, mut flo) = (w, w2, fw);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                let fm = det(mid);
                if fm.signum() == flo.signum() {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        w = w2;
        fw = f2;
    }
    roots
}

#[test]
fn euler_bernoulli_limit_matches_closed_form() {
    // L/D = 2000: shear and rotary inertia change ω by < 1e-6.
    let (d, l): (f64, f64) = (0.001, 2.0);
    let b = steel_beam(d);
    let scale = (b.ei / (b.rho_a * l.powi(4))).sqrt();
    let cases: [([EndCondition; 2], [f64; 4]); 3] = [
        (
            [SimplySupported, SimplySupported],
            [
                std::f64::consts::PI,
                2.0 * std::f64::consts::PI,
                3.0 * std::f64::consts::PI,
                4.0 * std::f64::consts::PI,
            ],
        ),
        (
            [Clamped, Clamped],
            [4.730_040_7, 7.853_204_6, 10.995_607_8, 14.137_165_5],
        ),
        (
            [Clamped, Free],
            [1.875_104_1, 4.694_091_1, 7.854_757_4, 10.995_540_7],
        ),
    ];
    for (ends, beta_l) in cases {
        let fe = fe_frequencies(40, ends, 4, l, d);
        for (n, bl) in beta_l.iter().enumerate() {
            let exact = bl * bl * scale;
            assert!(
                rel(fe[n], exact) < 2e-5,
                "{ends:?} mode {}: FE {} vs EB {exact}",
                n + 1,
                fe[n]
            );
        }
    }
}

#[test]
fn simply_supported_matches_exact_timoshenko() {
    let fe = fe_frequencies(50, [SimplySupported, SimplySupported], 4, L, D);
    for (n, f) in fe.iter().enumerate() {
        let exact = timoshenko_ss(n + 1);
        assert!(rel(*f, exact) < 1e-3, "mode {}: FE {f} vs {exact}", n + 1);
    }
    // docs/physics.md §6 quotes 813.103 / 3181.249 / 6917.37 rad/s for 50 elements, which are the exact
    // values themselves. This element gets 813.1048 / 3181.346 / 6917.85 (2.2e-6, 3.0e-5, 7.0e-5
    // high): its shear strain is constant per element, so the shear-energy part of the frequency
    // error falls only as h^2 (see `convergence_orders`). The bound is 0.1 %.
    // the transfer-matrix reference agrees with the closed form (checks the reference itself)
    let tm = timoshenko_exact([SimplySupported, SimplySupported], 4);
    for (n, t) in tm.iter().enumerate() {
        assert!(
            rel(*t, timoshenko_ss(n + 1)) < 1e-9,
            "transfer matrix {t} vs closed form"
        );
    }
}

/// A fine mesh (3200 elements, 12 800 DOFs: band storage and banded Lanczos throughout) converges
/// to the exact SS Timoshenko frequencies at the element's h² rate: the 50-element errors
/// (1.9e-6 … 3.8e-4 for modes 1–4) divided by (3200/50)² = 4096. Measured at 3200 elements:
/// 4.3e-11, 6.9e-9, 3.3e-8, 9.3e-8. Mode 1 sits below its h² prediction (4.6e-10) at the
/// rounding floor of a fine mesh: the shear stiffness grows as h⁻², so cond(K) ≈ 10⁷ and the
/// lowest eigenvalue carries a relative error of order 10⁻⁹ in double precision (the sequence
/// 7.2e-9, 1.1e-9, 4.3e-11, 4.0e-9 at 800 … 6400 elements shows the floor).
#[test]
fn fine_mesh_converges_to_exact_timoshenko() {
    let coarse = fe_frequencies(50, [SimplySupported, SimplySupported], 4, L, D);
    let fine = fe_frequencies(3200, [SimplySupported, SimplySupported], 4, L, D);
    let rounding_floor = 2e-9;
    for n in 0..4 {
        let exact = timoshenko_ss(n + 1);
        let (ec, ef) = (rel(coarse[n], exact), rel(fine[n], exact));
        let predicted = ec / 4096.0;
        println!(
            "mode {}: 50 el {ec:.3e}, 3200 el {ef:.3e}, h² prediction {predicted:.3e}",
            n + 1
        );
        assert!(
            (ef - predicted).abs() <= 0.02 * predicted + rounding_floor,
            "mode {}: FE {} vs exact {exact}: error {ef:e}, h² predicts {predicted:e}",
            n + 1,
            fine[n]
        );
    }
}

#[test]
fn clamped_beams_match_exact_timoshenko() {
    for ends in [[Clamped, Clamped], [Clamped, Free]] {
        let fe = fe_frequencies(50, ends, 4, L, D);
        let exact = timoshenko_exact(ends, 4);
        for n in 0..4 {
            assert!(
                rel(fe[n], exact[n]) < 1e-3,
                "{ends:?} mode {}: FE {} vs {}",
                n + 1,
                fe[n],
                exact[n]
            );
        }
    }
}

/// A pinned–free beam turns about its pin: K is singular, but only by one rigid-body rotation
/// per plane, which rounding can leave with a tiny pivot that the banded LU does not flag.
/// Shift-invert at σ = 0 then amplified that direction and blurred the elastic modes (found by
/// the fuzz: a rotor whose second bearing was removed gave 126.157 Hz by Krylov, 126.083 Hz by
/// the dense solver, and log decrements of ±2e-4 when spinning, undamped). The rigid rotation
/// must be reported as such, both solvers must give the exact Timoshenko frequencies, and an
/// undamped spinning rotor must keep zero decrements.
#[test]
fn pinned_free_beam_has_one_rigid_rotation_per_plane_and_exact_elastic_modes() {
    let ends = [SimplySupported, Free];
    let exact = timoshenko_exact(ends, 3);
    let rotor = build(beam(L, D, 50, ends));
    for solver in [Solver::Krylov, Solver::Dense] {
        let res = analyse(&rotor, 0.0, 6, solver).unwrap();
        assert_eq!(res.rigid_body_modes, 2, "{solver:?}");
        for (n, exact) in exact.iter().enumerate() {
            let fe = res.modes[2 * n].frequency_rad_s;
            assert!(
                rel(fe, *exact) < 1e-3,
                "{solver:?} mode {}: FE {fe} vs {exact}",
                n + 1
            );
        }
    }
    // spinning, K singular: the Krylov solve at σ = −1 s⁻² converges the rigid roots first and
    // leaves the elastic ones with |δ| up to 1.8e-6 here (3e-6 on mode 5 at 300 rad/s; the
    // dense solver gives 1e-11); the blurred solve at σ = 0 gave 2e-4
    for (solver, bound) in [(Solver::Krylov, 1e-5), (Solver::Dense, 1e-9)] {
        let spinning = analyse(&rotor, 300.0, 6, solver).unwrap();
        assert_eq!(spinning.rigid_body_modes, 2, "{solver:?}");
        for m in &spinning.modes {
            assert!(
                m.log_dec.abs() < bound,
                "{solver:?}: undamped, yet δ = {}",
                m.log_dec
            );
        }
    }
}

/// Convergence with mesh refinement. The element's stiffness is exact for statics, but its shear
/// strain is constant per element, so for a shear-deformable beam the frequency error falls as
/// h^2 (with a small constant: 5e-7 for mode 1 at 96 elements); in the Euler–Bernoulli limit the
/// cubic Hermite part dominates and the order is 4.
#[test]
fn convergence_orders() {
    for ends in [[SimplySupported, SimplySupported], [Clamped, Free]] {
        let exact = timoshenko_exact(ends, 3);
        let e1: Vec<f64> = fe_frequencies(12, ends, 3, L, D)
            .iter()
            .zip(&exact)
            .map(|(f, x)| rel(*f, *x))
            .collect();
        let e2: Vec<f64> = fe_frequencies(24, ends, 3, L, D)
            .iter()
            .zip(&exact)
            .map(|(f, x)| rel(*f, *x))
            .collect();
        for n in 0..3 {
            let order = (e1[n] / e2[n]).log2();
            assert!(
                order > 1.9 && order < 2.3,
                "{ends:?} mode {}: observed order {order} ({} -> {})",
                n + 1,
                e1[n],
                e2[n]
            );
        }
    }
    // Euler–Bernoulli limit (L/D = 2000), SS closed form
    let (d, l): (f64, f64) = (0.001, 2.0);
    let b = steel_beam(d);
    let scale = (b.ei / (b.rho_a * l.powi(4))).sqrt();
    let pi = std::f64::consts::PI;
    let err = |ne: usize| -> Vec<f64> {
        fe_frequencies(ne, [SimplySupported, SimplySupported], 3, l, d)
            .iter()
            .enumerate()
            .map(|(n, f)| rel(*f, ((n + 1) as f64 * pi).powi(2) * scale))
            .collect()
    };
    let (e1, e2) = (err(4), err(8));
    for n in 0..3 {
        let order = (e1[n] / e2[n]).log2();
        assert!(
            order > 3.7 && order < 4.3,
            "EB mode {}: observed order {order}",
            n + 1
        );
    }
}

/// Timoshenko / Euler–Bernoulli ratios of docs/physics.md §6 (independent prototype) for L/D = 12.5.
#[test]
fn timoshenko_to_euler_bernoulli_ratios() {
    let b = steel_beam(D);
    let scale = (b.ei / (b.rho_a * L.powi(4))).sqrt();
    let pi = std::f64::consts::PI;
    let cases: [([EndCondition; 2], [f64; 3], [f64; 3]); 3] = [
        (
            [SimplySupported, SimplySupported],
            [pi, 2.0 * pi, 3.0 * pi],
            [0.99235, 0.97066, 0.93815],
        ),
        (
            [Clamped, Clamped],
            [4.730_040_7, 7.853_204_6, 10.995_607_8],
            [0.97002, 0.93461, 0.89329],
        ),
        (
            [Clamped, Free],
            [1.875_104_1, 4.694_091_1, 7.854_757_4],
            [0.99637, 0.97550, 0.94495],
        ),
    ];
    for (ends, bl, ratios) in cases {
        let fe = fe_frequencies(50, ends, 3, L, D);
        for n in 0..3 {
            let ratio = fe[n] / (bl[n] * bl[n] * scale);
            assert!(
                (ratio - ratios[n]).abs() < 1e-4,
                "{ends:?} mode {}: ratio {ratio} vs {}",
                n + 1,
                ratios[n]
            );
        }
    }
}
