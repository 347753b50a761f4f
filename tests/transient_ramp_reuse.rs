//! A speed ramp solved with the factorisation of a nearby speed and corrected (the Neumann
//! series of `step_solver::Effective`) follows the ramp solved exactly, with the matrix
//! factorised at every step's speed: the same Newmark equations, so the two histories may differ
//! only by the series' remainder (1e-12 of the step's solution) carried through the run:
//! measured 5e-11 of the peak over 6000 steps, asserted below 1e-9.

use rotorcrack::analysis::stations::reference_node;
use rotorcrack::analysis::transient::{InitialState, SimulationOptions, Simulator, SpeedSegment};
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;

fn cracked(cracks: &[(f64, f64, f64)]) -> Rotor {
    let mut def = ModelFile::default_model().build().unwrap().definition;
    for &(position, depth_ratio, orientation_rad) in cracks {
        def.cracks.push(CrackDefinition {
            position_m: position * def.length_m,
            depth_ratio,
            orientation_rad,
        });
    }
    Rotor::new(def).unwrap()
}

/// Every DOF's displacement at every step of a run through `segments` (speed, acceleration,
/// steps), and the factorisations it took.
fn history(rotor: &Rotor, segments: &[(f64, f64, usize)], exact: bool) -> (Vec<Vec<f64>>, usize) {
    let h = 1e-4;
    let options = SimulationOptions {
        gravity: true,
        unbalance: vec![Unbalance {
            node: reference_node(rotor),
            amount_kg_m: 1e-4,
            phase_rad: 0.3,
        }],
        damping_ratio: 0.02,
        initial: InitialState::Static,
        initial_speed_rad_s: segments[0].0,
        ..Default::default()
    };
    let mut sim = Simulator::new(rotor, options).unwrap();
    sim.factorise_every_speed(exact);
    let mut out = Vec::new();
    for &(start, accel, steps) in segments {
        for k in 0..steps {
            let segment = SpeedSegment {
                start_rad_s: start + accel * h * k as f64,
                acceleration_rad_s2: accel,
            };
            sim.step(h, segment, [0.0, 0.0]).unwrap();
            out.push(sim.state().displacement.clone());
        }
    }
    (out, sim.factorisation_count())
}

/// Largest difference over the run, relative to the largest displacement of the exact run.
fn compare(rotor: &Rotor, segments: &[(f64, f64, usize)]) -> (f64, usize, usize) {
    let (reused, reused_lu) = history(rotor, segments, false);
    let (exact, exact_lu) = history(rotor, segments, true);
    let peak = exact.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = reused
        .iter()
        .flatten()
        .zip(exact.iter().flatten())
        .fold(0.0f64, |m, (a, b)| {
            let d = (a - b).abs();
            if d.is_nan() { f64::INFINITY } else { m.max(d) }
        });
    (diff / peak, reused_lu, exact_lu)
}

#[test]
fn a_run_up_through_the_first_critical_speed_follows_the_exact_ramp() {
    // 1000 → 7000 rpm in 0.6 s (1047 rad/s², 0.1 rad/s a step: a steep run-up, so the
    // corrections have to refactorise often), a breathing crack at 0.35 L
    let rotor = cracked(&[(0.35, 0.5, 0.0)]);
    let start = 1000.0 * std::f64::consts::PI / 30.0;
    let (rel, reused, exact) = compare(&rotor, &[(start, 1047.2, 6000)]);
    eprintln!(
        "steep run-up: largest difference {rel:.2e} of the peak; {reused} LUs against {exact}"
    );
    assert!(rel < 1e-9, "{rel:e}");
    assert!(reused * 3 < exact, "{reused} LUs reused, {exact} exact");
}

#[test]
fn a_slow_ramp_with_two_cracks_and_changing_acceleration_follows_the_exact_ramp() {
    // two cracks (an 8-column breathing update), the acceleration changed twice (the K_st term
    // of the series) and a coast at constant speed between
    let rotor = cracked(&[(0.3, 0.4, 0.0), (0.7, 0.3, 1.0)]);
    let s0 = 2000.0 * std::f64::consts::PI / 30.0;
    let segments = [
        (s0, 30.0, 3000),
        (s0 + 30.0 * 0.3, 0.0, 1000),
        (s0 + 30.0 * 0.3, -60.0, 3000),
    ];
    let (rel, reused, exact) = compare(&rotor, &segments);
    eprintln!("slow ramp: largest difference {rel:.2e} of the peak; {reused} LUs against {exact}");
    assert!(rel < 1e-9, "{rel:e}");
    assert!(reused * 20 < exact, "{reused} LUs reused, {exact} exact");
}
