//! Time-domain core (`rotorcrack::analysis::transient`) against references it does not share code with:
//! * the frequency-domain steady unbalance response (`rotorcrack::analysis::unbalance`, one complex band
//!   solve per speed) for an uncracked damped rotor, including at the first critical speed;
//! * energy conservation of Newmark's average acceleration (exact for C = 0, constant Ω, K);
//! * a brute-force integrator that re-assembles the dense K(φ) through
//!   `Rotor::system_at_rotation` (direct crack-face quadrature) and solves densely every step:
//!   checks the rank-4 Woodbury breathing update and the orientation table;
//! * breathing-crack signatures under gravity (Gasch 1993; Sinou & Lees 2005): 2X and 3X
//!   components that grow with depth and peak where 2Ω or 3Ω meets the first natural frequency.

use std::f64::consts::{PI, TAU};

use faer::Mat;
use faer::c64;
use faer::linalg::solvers::Solve;
use rotorcrack::analysis::damping::RayleighDamping;
use rotorcrack::analysis::transient::{
    InitialState, SimulationOptions, Simulator, SpeedSegment, Unbalance,
};
use rotorcrack::analysis::unbalance::steady_state;
use rotorcrack::crack::breathing::BreathingLaw;
use rotorcrack::model::rotor::Rotor;

use crate::common::paper_rotor;

/// Least-squares fit of `a cos(Ωt) + b sin(Ωt) + c` to samples.
fn fit_harmonic(t: &[f64], y: &[f64], omega: f64) -> (f64, f64) {
    let mut ata = [[0.0; 3]; 3];
    let mut atb = [0.0; 3];
    for (&ti, &yi) in t.iter().zip(y) {
        let row = [(omega * ti).cos(), (omega * ti).sin(), 1.0];
        for i in 0..3 {
            atb[i] += row[i] * yi;
            for j in 0..3 {
                ata[i][j] += row[i] * row[j];
            }
        }
    }
    let a = Mat::<f64>::from_fn(3, 3, |i, j| ata[i][j]);
    let b = Mat::<f64>::from_fn(3, 1, |i, _| atb[i]);
    let x = a.partial_piv_lu().solve(&b);
    (x[(0, 0)], x[(1, 0)])
}

/// Uncracked paper rotor with 2 % Rayleigh damping and a disk unbalance: after the transient
/// has decayed (≥ 12 time constants of the first mode) the simulated disk motion equals the
/// frequency-domain phasor within 1 % in amplitude and 1° in phase, at speeds below, near, at
/// and above the first critical speed (516.98 rad/s at rest). Measured with h = 1e-4 s:
/// amplitude 1.1e-5 / 2.2e-3 / 3.9e-5 / 2.0e-3, phase 0.000° / 0.037° / 0.638° / 0.003° at
/// 200 / 480 / 517 / 800 rad/s. The phase error at the critical speed is the integrator's own:
/// average acceleration lengthens periods by (ωh)²/12 ≈ 2.2e-4, and at resonance the phase
/// moves by about that over ζ (0.011 rad); it falls as h².
#[test]
fn steady_unbalance_response_matches_frequency_domain() {
    let rotor = paper_rotor(&[], BreathingLaw::Partial);
    let disk = rotor.disk_nodes[0];
    let unbalance = vec![Unbalance {
        node: disk,
        amount_kg_m: 1e-4,
        phase_rad: 0.3,
    }];
    let zeta = 0.02;
    let damping = RayleighDamping::fit(&rotor, zeta).unwrap();
    let cs = damping.matrix(&rotor).unwrap();
    let h = 1e-4;
    for speed in [200.0, 480.0, 517.0, 800.0] {
        let exact = steady_state(&rotor, &unbalance, Some(&cs), speed).unwrap();
        let rv = rotor.reduced(disk, 0).unwrap();
        let rw = rotor.reduced(disk, 1).unwrap();
        let opts = SimulationOptions {
            gravity: false,
            unbalance: unbalance.clone(),
            damping_ratio: zeta,
            initial: InitialState::Rest,
            initial_speed_rad_s: speed,
            ..Default::default()
        };
        let mut sim = Simulator::new(&rotor, opts).unwrap();
        let settle = 12.0 / (zeta * damping.frequencies_rad_s[0]);
        let periods = (0.05 * speed / TAU).ceil().max(3.0);
        let window = periods * TAU / speed;
        let total = ((settle + window) / h).ceil() as usize;
        let (mut ts, mut vs, mut ws) = (vec![], vec![], vec![]);
        for k in 0..total {
            sim.step(h, SpeedSegment::constant(speed), [0.0, 0.0])
                .unwrap();
            if (k + 1) as f64 * h >= settle {
                let o = sim.outputs();
                ts.push(o.time_s);
                vs.push(o.probe_displacement_m[0]);
                ws.push(o.probe_displacement_m[1]);
            }
        }
        for (y, q) in [(&vs, exact.displacement[rv]), (&ws, exact.displacement[rw])] {
            let (a, b) = fit_harmonic(&ts, y, speed);
            // y = Re(q e^{iΩt}) = Re q cos − Im q sin
            let sim_phasor = c64::new(a, -b);
            let amp_err = (sim_phasor.norm() - q.norm()).abs() / q.norm();
            let phase_err = (sim_phasor * q.conj()).arg().to_degrees().abs();
            eprintln!(
                "Ω = {speed}: |q| {:.4e}, amplitude error {amp_err:.2e}, phase error {phase_err:.3}°",
                q.norm()
            );
            assert!(
                amp_err < 0.01 && phase_err < 1.0,
                "Ω = {speed}: amplitude {} vs {} ({amp_err:e}), phase error {phase_err}°",
                sim_phasor.norm(),
                q.norm()
            );
        }
    }
}

/// Newmark average acceleration conserves ½q̇ᵀMq̇ + ½qᵀKq exactly without damping, also with
/// the skew gyroscopic term: 10⁵ free steps of the spinning paper rotor.
#[test]
fn undamped_free_vibration_keeps_its_energy() {
    let rotor = paper_rotor(&[], BreathingLaw::Partial);
    let opts = SimulationOptions {
        gravity: false,
        unbalance: vec![],
        damping_ratio: 0.0,
        initial: InitialState::Rest,
        initial_speed_rad_s: 300.0,
        ..Default::default()
    };
    let mut sim = Simulator::new(&rotor, opts).unwrap();
    let h = 1e-4;
    let seg = SpeedSegment::constant(300.0);
    // a kick: 1 kN on the disk for 20 steps, then free vibration
    for _ in 0..20 {
        sim.step(h, seg, [1000.0, -400.0]).unwrap();
    }
    sim.step(h, seg, [0.0, 0.0]).unwrap();
    let e0 = sim.energy().unwrap();
    assert!(e0 > 0.0);
    let mut worst: f64 = 0.0;
    for k in 0..100_000 {
        sim.step(h, seg, [0.0, 0.0]).unwrap();
        if k % 10_000 == 0 {
            worst = worst.max((sim.energy().unwrap() - e0).abs() / e0);
        }
    }
    worst = worst.max((sim.energy().unwrap() - e0).abs() / e0);
    eprintln!("energy {e0:.6e} J, relative drift over 10⁵ steps {worst:.2e}");
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
}

/// Reference integrator: Newmark average acceleration on dense matrices, re-assembling
/// K(φ) with `Rotor::system_at_rotation` (direct quadrature, no table, no low-rank update) and
/// solving the dense effective system every step.
fn brute_force(rotor: &Rotor, speed: f64, steps: usize, h: f64, gravity: bool) -> Vec<[f64; 2]> {
    let n = rotor.dof_count();
    let sys0 = rotor.system(speed).unwrap();
    let m = sys0.mass.to_dense().unwrap();
    let d = &sys0.damping.to_dense().unwrap() + &(sys0.gyroscopic.to_dense().unwrap() * speed);
    let mut f = vec![0.0; n];
    if gravity {
        for (r, &g) in rotor.free_dofs.iter().enumerate() {
            if g % 4 == 0 {
                for i in 0..n {
                    f[i] -= 9.80665 * m[(i, r)];
                }
            }
        }
    }
    let col = |v: &[f64]| Mat::<f64>::from_fn(n, 1, |i, _| v[i]);
    // static start at φ = 0
    let k0 = rotor
        .system_at_rotation(speed, 0.0)
        .unwrap()
        .stiffness
        .to_dense()
        .unwrap();
    let u0 = k0.partial_piv_lu().solve(&col(&f));
    let mut u: Vec<f64> = (0..n).map(|i| u0[(i, 0)]).collect();
    let mut v = vec![0.0; n];
    let ku = &k0 * &col(&u);
    let a0 = m.partial_piv_lu().solve(&(&col(&f) - &ku));
    let mut a: Vec<f64> = (0..n).map(|i| a0[(i, 0)]).collect();
    let node = rotor.disk_nodes[0];
    let (rv, rw) = (
        rotor.reduced(node, 0).unwrap(),
        rotor.reduced(node, 1).unwrap(),
    );
    let mut out = Vec::new();
    for k in 1..=steps {
        let phi = speed * h * k as f64;
        let kk = rotor
            .system_at_rotation(speed, phi)
            .unwrap()
            .stiffness
            .to_dense()
            .unwrap();
        let s = &kk + &(&d * (2.0 / h)) + &(&m * (4.0 / (h * h)));
        let x1: Vec<f64> = (0..n)
            .map(|i| 4.0 / (h * h) * u[i] + 4.0 / h * v[i] + a[i])
            .collect();
        let x2: Vec<f64> = (0..n).map(|i| 2.0 / h * u[i] + v[i]).collect();
        let rhs = &col(&f) + &(&m * &col(&x1)) + &(&d * &col(&x2));
        let un = s.partial_piv_lu().solve(&rhs);
        for i in 0..n {
            let a_new = 4.0 / (h * h) * (un[(i, 0)] - u[i]) - 4.0 / h * v[i] - a[i];
            v[i] += 0.5 * h * (a[i] + a_new);
            a[i] = a_new;
            u[i] = un[(i, 0)];
        }
        out.push([u[rv], u[rw]]);
    }
    out
}

/// The low-rank breathing update with tabulated compliances equals the brute-force
/// re-assembly, for two partly open breathing cracks (the table's error is < 1e-7 of the open
/// compliance, itself a small part of the element's flexibility: measured 1.9e-12 of the
/// response), for Mayes' law (2.6e-12), and for a crack that stays fully open (θ₀ = 180° on a
/// shaft at rest: the linear open-crack model, 1.7e-12; dense vs band LU rounding).
#[test]
fn breathing_update_equals_brute_force_reassembly() {
    let h = 2e-4;
    let cases = [
        (
            vec![(0.3, 0.6, 20.0), (0.62, 0.4, 250.0)],
            BreathingLaw::Partial,
            400.0,
            1e-8,
        ),
        (vec![(0.3, 0.5, 60.0)], BreathingLaw::Mayes, 300.0, 1e-9),
        (vec![(0.4, 0.6, 180.0)], BreathingLaw::Partial, 0.0, 1e-10),
    ];
    for (cracks, law, speed, tol) in cases {
        let rotor = paper_rotor(&cracks, law);
        let steps = 150;
        let reference = brute_force(&rotor, speed, steps, h, true);
        let opts = SimulationOptions {
            gravity: true,
            unbalance: vec![],
            damping_ratio: 0.0,
            initial: InitialState::Static,
            initial_speed_rad_s: speed,
            ..Default::default()
        };
        let mut sim = Simulator::new(&rotor, opts).unwrap();
        let scale = reference
            .iter()
            .map(|r| r[0].abs().max(r[1].abs()))
            .fold(0.0, f64::max);
        let mut worst: f64 = 0.0;
        for r in &reference {
            sim.step(h, SpeedSegment::constant(speed), [0.0, 0.0])
                .unwrap();
            let o = sim.outputs().probe_displacement_m;
            worst = worst.max((o[0] - r[0]).abs().max((o[1] - r[1]).abs()) / scale);
        }
        eprintln!(
            "{law:?} at {speed} rad/s: worst relative difference {worst:.2e} (scale {scale:.3e} m)"
        );
        assert!(worst < tol, "{law:?} at {speed} rad/s: worst {worst:e}");
    }
}

/// Amplitude of the k-th harmonic of the shaft rotation in `y`, sampled at angles `phi`
/// (a whole number of revolutions): |2/N Σ y e^{-ikφ}|.
fn harmonic(phi: &[f64], y: &[f64], k: f64) -> f64 {
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let mut z = c64::new(0.0, 0.0);
    for (&p, &v) in phi.iter().zip(y) {
        z += c64::new((k * p).cos(), -(k * p).sin()) * (v - mean);
    }
    2.0 * z.norm() / y.len() as f64
}

/// Steady 1X/2X/3X amplitudes of the disk's vertical motion of a rotor with one breathing
/// crack under gravity, spinning at `speed` (2 % damping, no unbalance).
fn crack_harmonics(rotor: &Rotor, speed: f64) -> [f64; 3] {
    let opts = SimulationOptions {
        gravity: true,
        unbalance: vec![],
        damping_ratio: 0.02,
        initial: InitialState::Static,
        initial_speed_rad_s: speed,
        ..Default::default()
    };
    let mut sim = Simulator::new(rotor, opts).unwrap();
    let h = 1e-4;
    let settle = 0.8;
    let revs = (0.25 * speed / TAU).ceil();
    let steps_window = (revs * TAU / speed / h).round() as usize;
    let settle_steps = (settle / h) as usize;
    let (mut phi, mut v) = (vec![], vec![]);
    for k in 0..settle_steps + steps_window {
        sim.step(h, SpeedSegment::constant(speed), [0.0, 0.0])
            .unwrap();
        if k >= settle_steps {
            let o = sim.outputs();
            phi.push(o.angle_rad);
            v.push(o.probe_displacement_m[0]);
        }
    }
    [1.0, 2.0, 3.0].map(|k| harmonic(&phi, &v, k))
}

#[test]
fn breathing_crack_shows_super_harmonics_and_subcritical_resonances() {
    let shallow = paper_rotor(&[(0.45, 0.3, 0.0)], BreathingLaw::Partial);
    let deep = paper_rotor(&[(0.45, 0.6, 0.0)], BreathingLaw::Partial);
    let w1 = rotorcrack::analysis::modal::analyse(
        &deep,
        0.0,
        2,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap()
    .modes[0]
        .frequency_rad_s;
    // 2X and 3X grow with depth (off resonance)
    let off = 0.4 * w1;
    let (s, d) = (crack_harmonics(&shallow, off), crack_harmonics(&deep, off));
    assert!(
        d[1] > 2.0 * s[1] && d[2] > 2.0 * s[2],
        "shallow {s:?} deep {d:?}"
    );
    // 2X peaks where 2Ω meets ω1, 3X where 3Ω does (subcritical resonances)
    let at = |f: f64| crack_harmonics(&deep, f * w1);
    eprintln!("ω1 = {w1:.2} rad/s; at 0.4ω1: shallow {s:?}, deep {d:?}");
    let (below2, peak2, above2) = (at(0.42), at(0.5), at(0.58));
    eprintln!(
        "2X at 0.42/0.5/0.58 ω1: {:.3e} {:.3e} {:.3e}",
        below2[1], peak2[1], above2[1]
    );
    assert!(
        peak2[1] > 3.0 * below2[1] && peak2[1] > 3.0 * above2[1],
        "2X: {} {} {}",
        below2[1],
        peak2[1],
        above2[1]
    );
    let (below3, peak3, above3) = (at(0.29), at(1.0 / 3.0), at(0.38));
    eprintln!(
        "3X at 0.29/0.333/0.38 ω1: {:.3e} {:.3e} {:.3e}",
        below3[2], peak3[2], above3[2]
    );
    assert!(
        peak3[2] > 3.0 * below3[2] && peak3[2] > 3.0 * above3[2],
        "3X: {} {} {}",
        below3[2],
        peak3[2],
        above3[2]
    );
    let _ = PI;
}
