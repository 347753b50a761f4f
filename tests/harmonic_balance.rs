//! Harmonic balance of the breathing crack (`rotorcrack::analysis::harmonic_balance`) against
//! references it shares no solver with:
//! * without cracks, the frequency-domain unbalance response (one complex band solve at Ω);
//! * with a breathing crack and gravity, the time core's steady state: a long Newmark run at a
//!   constant speed, its last whole revolutions fitted by least squares with the harmonics of
//!   the shaft angle (1/3 and 1/2 of the first critical speed, where 3X and 2X resonate, and a
//!   speed above it);
//! * convergence in the number of harmonics H, printed as a table.

use faer::Mat;
use faer::c64;
use faer::linalg::solvers::Solve;
use rotorcrack::analysis::harmonic_balance::{self, HarmonicBalanceOptions, Problem};
use rotorcrack::analysis::stations;
use rotorcrack::analysis::transient::{
    self, InitialState, SimulationOptions, TransientOptions, Unbalance,
};
use rotorcrack::analysis::unbalance::{UnbalanceOptions, run as unbalance_run};
use rotorcrack::crack::breathing::BreathingLaw;
use rotorcrack::model::rotor::Rotor;

use crate::common::paper_rotor;

/// First bending frequency of the embedded rotor at rest [rad/s] (`rotorcrack modal`: 516.98).
const FIRST_BENDING_RAD_S: f64 = 516.98;

fn disk_unbalance(rotor: &Rotor, amount_kg_m: f64, phase_deg: f64) -> Vec<Unbalance> {
    vec![Unbalance {
        node: stations::reference_node(rotor),
        amount_kg_m,
        phase_rad: phase_deg.to_radians(),
    }]
}

/// Without a crack the 1X vectors are the unbalance response, at every station and direction,
/// below, at and above the first critical speed (relative 1e-10; gravity only adds 0X).
#[test]
fn uncracked_1x_is_the_unbalance_response() {
    let rotor = paper_rotor(&[], BreathingLaw::Partial);
    let speeds: Vec<f64> = [0.3, 0.5, 1.0, 1.7, 3.1]
        .iter()
        .map(|r| r * FIRST_BENDING_RAD_S)
        .collect();
    let unbalance = disk_unbalance(&rotor, 2e-4, 40.0);
    let mut hb = HarmonicBalanceOptions::new(speeds.clone(), 0.02);
    hb.unbalance = unbalance.clone();
    let orders = harmonic_balance::run(&rotor, &hb).unwrap();
    let mut ub = UnbalanceOptions::at_reference_node(&rotor, speeds, 2e-4, 0.02);
    ub.unbalance = unbalance;
    let reference = unbalance_run(&rotor, &ub).unwrap();
    let mut worst: f64 = 0.0;
    for (s, row) in reference.response.iter().enumerate() {
        for (st, r) in row.iter().enumerate() {
            for (d, p) in [r.v, r.w].iter().enumerate() {
                let x = orders.orders[s][st][d][1];
                let expect = c64::new(
                    p.amplitude * p.phase_deg.to_radians().cos(),
                    p.amplitude * p.phase_deg.to_radians().sin(),
                );
                worst = worst.max((x - expect).norm() / p.amplitude);
                // no crack: nothing above 1X
                for k in 2..=orders.harmonics {
                    assert!(orders.orders[s][st][d][k].norm() < 1e-14 * p.amplitude);
                }
            }
        }
    }
    assert!(worst < 1e-10, "worst relative difference {worst:e}");
    assert!(orders.newton_iterations.iter().all(|&i| i == 0));
}

/// Least-squares fit of $c_0 + \sum_{k=1}^{K} (a_k\cos k\varphi + b_k\sin k\varphi)$ to `y`
/// against the shaft angle, returned as order vectors $X_k = a_k - i b_k$ (so that the kX part
/// is $\mathrm{Re}(X_k e^{ik\varphi})$).
fn fit_orders(angle: &[f64], y: &[f64], orders: usize) -> Vec<c64> {
    let p = 2 * orders + 1;
    let mut ata = vec![0.0; p * p];
    let mut atb = vec![0.0; p];
    let mut row = vec![0.0; p];
    for (&a, &yi) in angle.iter().zip(y) {
        row[0] = 1.0;
        for k in 1..=orders {
            row[2 * k - 1] = (k as f64 * a).cos();
            row[2 * k] = (k as f64 * a).sin();
        }
        for i in 0..p {
            atb[i] += row[i] * yi;
            for j in 0..p {
                ata[i * p + j] += row[i] * row[j];
            }
        }
    }
    let a = Mat::<f64>::from_fn(p, p, |i, j| ata[i * p + j]);
    let b = Mat::<f64>::from_fn(p, 1, |i, _| atb[i]);
    let x = a.partial_piv_lu().solve(&b);
    (0..=orders)
        .map(|k| {
            if k == 0 {
                c64::new(x[(0, 0)], 0.0)
            } else {
                c64::new(x[(2 * k - 1, 0)], -x[(2 * k, 0)])
            }
        })
        .collect()
}

/// With a breathing crack (partial opening, α/R 0.5 at 0.35 L, mouth 30° from the closed
/// position), gravity, an unbalance at 60° and 2 % damping, the 1X, 2X and 3X vectors of the
/// disk equal the time core's steady state within 0.5 % in amplitude and 1° in phase, at 1/3 and
/// 1/2 of the first critical speed and at 1.25 times it.
///
/// The time core: Newmark at h = 2e-5 s (its period error, (ωh)²/12, is 1.3e-4 at 3X of the
/// highest speed; at h = 5e-5 s that 3X is 0.56 % off, the time step's error, not the balance's), 1.6 s from the static equilibrium (the slowest
/// transient, the first mode at ζ = 0.02, has decayed by e^{-16}), and the last 12
/// revolutions fitted.
#[test]
fn breathing_crack_orders_equal_the_time_cores_steady_state() {
    let rotor = paper_rotor(&[(0.35, 0.5, 30.0)], BreathingLaw::Partial);
    compare_with_time_core(&rotor);
}

/// The same with Mayes' cosine law and two cracks of different orientations (α/R 0.4 at 0.3 L,
/// α/R 0.3 at 0.62 L, mouths at 0° and 135°).
#[test]
fn two_mayes_cracks_orders_equal_the_time_cores_steady_state() {
    let rotor = paper_rotor(&[(0.3, 0.4, 0.0), (0.62, 0.3, 135.0)], BreathingLaw::Mayes);
    compare_with_time_core(&rotor);
}

fn compare_with_time_core(rotor: &Rotor) {
    let unbalance = disk_unbalance(rotor, 5e-5, 60.0);
    let speeds = [
        FIRST_BENDING_RAD_S / 3.0,
        FIRST_BENDING_RAD_S / 2.0,
        1.25 * FIRST_BENDING_RAD_S,
    ];
    let mut hb = HarmonicBalanceOptions::new(speeds.to_vec(), 0.02);
    hb.unbalance = unbalance.clone();
    hb.harmonics = 8;
    let orders = harmonic_balance::run(rotor, &hb).unwrap();
    assert!(orders.newton_iterations.iter().all(|&i| i == 1));
    for (s, &speed) in speeds.iter().enumerate() {
        let options = TransientOptions {
            simulation: SimulationOptions {
                gravity: true,
                unbalance: unbalance.clone(),
                damping_ratio: 0.02,
                initial: InitialState::Static,
                initial_speed_rad_s: speed,
                reduced_modes: 0,
                kept_nodes: Vec::new(),
            },
            final_speed_rad_s: speed,
            duration_s: 1.6,
            step_s: 2e-5,
            sample_every: 1,
            impulse: None,
        };
        let run = transient::run(rotor, &options).unwrap();
        let last = run.samples.last().unwrap().angle_rad;
        let from = last - 12.0 * std::f64::consts::TAU;
        let window: Vec<_> = run.samples.iter().filter(|o| o.angle_rad >= from).collect();
        let angle: Vec<f64> = window.iter().map(|o| o.angle_rad).collect();
        for d in 0..2 {
            let y: Vec<f64> = window.iter().map(|o| o.probe_displacement_m[d]).collect();
            let fitted = fit_orders(&angle, &y, 8);
            for (k, &t) in fitted.iter().enumerate().take(4).skip(1) {
                let x = orders.orders[s][0][d][k];
                let amplitude = (x.norm() - t.norm()) / t.norm();
                let phase = (x / t).arg().to_degrees();
                println!(
                    "Ω = {speed:7.2} rad/s, {}, {k}X: HB {:.5e} m, time core {:.5e} m, \
                     amplitude {:+.3} %, phase {:+.3}°",
                    ["v", "w"][d],
                    x.norm(),
                    t.norm(),
                    100.0 * amplitude,
                    phase
                );
                assert!(
                    amplitude.abs() < 5e-3,
                    "Ω {speed}, {k}X, dir {d}: {amplitude:e}"
                );
                assert!(phase.abs() < 1.0, "Ω {speed}, {k}X, dir {d}: {phase}°");
            }
        }
    }
}

/// The orders converge in H: the disk's 1X, 2X and 3X at 1/2 of the first critical speed with
/// H = 1..=10, each against H = 16, printed as a table; from H = 5 on every difference is below
/// 1e-3 of the vector, and H = 10 is closer than H = 5 in every order.
#[test]
fn orders_converge_in_the_number_of_harmonics() {
    let rotor = paper_rotor(&[(0.35, 0.5, 30.0)], BreathingLaw::Partial);
    let unbalance = disk_unbalance(&rotor, 5e-5, 60.0);
    let solve = |h: usize| {
        let mut o = HarmonicBalanceOptions::new(vec![FIRST_BENDING_RAD_S / 2.0], 0.02);
        o.unbalance = unbalance.clone();
        o.harmonics = h;
        let p = Problem::new(&rotor, &o).unwrap();
        let sol = p.solve(FIRST_BENDING_RAD_S / 2.0).unwrap();
        let dof = rotor.reduced(stations::reference_node(&rotor), 0).unwrap();
        [1, 2, 3].map(|k| {
            if k <= h {
                sol.order(dof, k)
            } else {
                c64::new(0.0, 0.0)
            }
        })
    };
    let reference = solve(16);
    println!(
        "  H | 1X rel. diff | 2X rel. diff | 3X rel. diff   (disk v, Ω = ω₁/2, against H = 16)"
    );
    let mut at_five = [f64::INFINITY; 3];
    for h in 1..=10 {
        let x = solve(h);
        let diff: [f64; 3] =
            std::array::from_fn(|i| (x[i] - reference[i]).norm() / reference[i].norm());
        println!(
            "{h:3} | {:12.3e} | {:12.3e} | {:12.3e}",
            diff[0], diff[1], diff[2]
        );
        if h >= 5 {
            for (i, d) in diff.iter().enumerate() {
                assert!(*d < 1e-3, "H = {h}, {}X: {d:e}", i + 1);
            }
        }
        if h == 5 {
            at_five = diff;
        }
        if h == 10 {
            for (i, (d, d5)) in diff.iter().zip(&at_five).enumerate() {
                assert!(d < d5, "{}X: H = 10 no closer than H = 5", i + 1);
            }
        }
    }
}
