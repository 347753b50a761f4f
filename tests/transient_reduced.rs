//! The Craig–Bampton reduced time model (issue 15 item 4) against the full finite-element
//! model: the steady 1X/2X/3X disk amplitudes with a breathing crack, gravity and unbalance
//! within 0.5 % for speeds up to half the N-th natural frequency; the static sag the crack
//! breathes about exact; the kept DOFs' outputs physical; bad requests refused.

use std::f64::consts::PI;

use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::analysis::stations;
use rotorcrack::analysis::transient::{InitialState, SimulationOptions, Simulator, SpeedSegment};
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::rotor::Rotor;

fn cracked_paper_rotor() -> Rotor {
    let mut def = rotorcrack::paper::paper_rotor(5.0, 0.0).unwrap();
    def.cracks.push(CrackDefinition {
        position_m: 0.35 * def.length_m,
        depth_ratio: 0.5,
        orientation_rad: 0.0,
    });
    Rotor::new(def).unwrap()
}

fn options(rotor: &Rotor, speed_rad_s: f64, modes: usize) -> SimulationOptions {
    SimulationOptions {
        gravity: true,
        unbalance: vec![Unbalance {
            node: stations::reference_node(rotor),
            amount_kg_m: 1e-4,
            phase_rad: 0.0,
        }],
        damping_ratio: 0.02,
        initial: InitialState::Static,
        initial_speed_rad_s: speed_rad_s,
        reduced_modes: modes,
        ..Default::default()
    }
}

/// Amplitudes of the 1X, 2X and 3X components of the disk's v displacement in steady state:
/// 2 s to settle (the slowest mode decays by e^-13 with 2 % damping), then a discrete Fourier
/// sum over 40 whole revolutions sampled 200 times each.
fn harmonics(rotor: &Rotor, speed: f64, modes: usize) -> [f64; 3] {
    let mut sim = Simulator::new(rotor, options(rotor, speed, modes)).unwrap();
    let segment = SpeedSegment::constant(speed);
    for _ in 0..20_000 {
        sim.step(1e-4, segment, [0.0, 0.0]).unwrap();
    }
    let h = 2.0 * PI / speed / 200.0;
    let samples: Vec<f64> = (0..8000)
        .map(|_| {
            sim.step(h, segment, [0.0, 0.0]).unwrap();
            sim.outputs().probe_displacement_m[0]
        })
        .collect();
    [1.0, 2.0, 3.0].map(|order| {
        let (mut c, mut s) = (0.0, 0.0);
        for (k, v) in samples.iter().enumerate() {
            let phase = order * speed * h * k as f64;
            c += v * phase.cos();
            s += v * phase.sin();
        }
        2.0 * c.hypot(s) / samples.len() as f64
    })
}

#[test]
fn harmonics_match_the_full_model_up_to_half_the_nth_frequency() {
    let rotor = cracked_paper_rotor();
    let modes = 8;
    // the N-th natural frequency of the full model at standstill (modes counted one by one,
    // so the 8th is the fourth bending pair, 789 Hz)
    let full_modes = analyse(&rotor, 0.0, modes, Solver::Dense).unwrap();
    let w_n = full_modes.modes[modes - 1].frequency_rad_s;
    assert!(
        (w_n / (2.0 * PI) - 789.2).abs() < 1.0,
        "{}",
        w_n / (2.0 * PI)
    );
    let (mut worst, mut strongest_2x): (f64, f64) = (0.0, 0.0);
    for share in [0.1, 0.3, 0.5] {
        let speed = share * w_n;
        let full = harmonics(&rotor, speed, 0);
        let reduced = harmonics(&rotor, speed, modes);
        for k in 0..3 {
            let error = (reduced[k] - full[k]).abs() / full[k];
            worst = worst.max(error);
            assert!(
                error < 5e-3,
                "{}X at {speed:.0} rad/s: reduced {:e} m, full {:e} m ({:.3} %)",
                k + 1,
                reduced[k],
                full[k],
                100.0 * error
            );
        }
        // the 2X and 3X components are the crack's (a linear rotor has none): well above the
        // Fourier sum's leakage at every speed
        assert!(
            full[1] > 1e-4 * full[0] && full[2] > 1e-4 * full[0],
            "{full:?}"
        );
        strongest_2x = strongest_2x.max(full[1] / full[0]);
    }
    assert!(strongest_2x > 0.05, "{strongest_2x}");
    // measured 3.4e-4 (2X at half the 8th frequency): far inside the bound, and not zero
    assert!(worst > 1e-7, "{worst}");
}

#[test]
fn the_reduced_model_is_much_smaller_and_its_sag_is_exact() {
    let rotor = cracked_paper_rotor();
    let full = Simulator::new(&rotor, options(&rotor, 0.0, 0)).unwrap();
    let reduced = Simulator::new(&rotor, options(&rotor, 0.0, 8)).unwrap();
    let basis = reduced.reduction().unwrap();
    assert_eq!(basis.full_size(), rotor.dof_count());
    assert!(
        reduced.dof_count() < rotor.dof_count() / 2,
        "{}",
        reduced.dof_count()
    );
    assert_eq!(basis.frequencies_hz().len(), 8);
    // gravity's static vector makes the static sag the full model's, at every free DOF
    let q_full = full.state().displacement.clone();
    let q_red = reduced.free_displacement();
    let scale = q_full.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(scale > 1e-6, "{scale}");
    for (a, b) in q_full.iter().zip(q_red.iter()) {
        assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
    }
    // kept DOFs are physical: the outputs read there are the full model's
    let (o_full, o_red) = (full.outputs(), reduced.outputs());
    for k in 0..2 {
        assert!(
            (o_full.probe_displacement_m[k] - o_red.probe_displacement_m[k]).abs() <= 1e-9 * scale
        );
        for b in 0..2 {
            let (f, r) = (o_full.bearing_force_n[b][k], o_red.bearing_force_n[b][k]);
            assert!(
                (f - r).abs() <= 1e-7 * f.abs().max(1.0),
                "bearing {b}: {f} vs {r}"
            );
        }
    }
}

#[test]
fn a_reduced_model_keeps_energy_like_the_full_one() {
    // undamped, constant speed, no crack: Newmark conserves ½q̇ᵀMq̇ + ½qᵀKq in the reduced
    // coordinates as in the full ones (the projection keeps M and K symmetric, G skew)
    let def = rotorcrack::paper::paper_rotor(5.0, 0.0).unwrap();
    let rotor = Rotor::new(def).unwrap();
    let mut opts = options(&rotor, 300.0, 6);
    opts.gravity = false;
    opts.damping_ratio = 0.0;
    opts.unbalance.clear();
    let mut sim = Simulator::new(&rotor, opts).unwrap();
    sim.apply_impulse(stations::reference_node(&rotor), [1e-3, 0.0])
        .unwrap();
    let e0 = sim.energy().unwrap();
    assert!(e0 > 0.0);
    for _ in 0..20_000 {
        sim.step(5e-5, SpeedSegment::constant(300.0), [0.0, 0.0])
            .unwrap();
    }
    let e1 = sim.energy().unwrap();
    assert!(((e1 - e0) / e0).abs() < 1e-9, "{e0} -> {e1}");
}

#[test]
fn impossible_reductions_are_refused_with_the_reason() {
    let rotor = cracked_paper_rotor();
    let too_many = Simulator::new(&rotor, options(&rotor, 0.0, 10_000)).unwrap_err();
    let text = too_many.to_string();
    assert!(
        text.contains("reduced_modes") && text.contains("interior"),
        "{text}"
    );
    let mut opts = options(&rotor, 0.0, 4);
    opts.kept_nodes = vec![rotor.node_count()];
    let text = Simulator::new(&rotor, opts).unwrap_err().to_string();
    assert!(text.contains("kept_nodes"), "{text}");
    // a state of the full model does not fit the reduced one
    let full = Simulator::new(&rotor, options(&rotor, 0.0, 0)).unwrap();
    let mut reduced = Simulator::new(&rotor, options(&rotor, 0.0, 4)).unwrap();
    let text = reduced
        .set_state(full.state().clone())
        .unwrap_err()
        .to_string();
    assert!(text.contains("reduced model"), "{text}");
}

#[test]
fn a_tap_between_kept_nodes_rings_the_reduced_model_like_the_full_one() {
    // the blow lands at 0.2 L, an interior node of the reduced model: it loads the modes through
    // T's rows there (a kept-DOF-only load would drop it); exact propagation of both models, a
    // 2 ms half-sine whose content (up to about 750 Hz) lies below the 8th frequency (789 Hz);
    // measured 1.8e-6 of the swing
    use rotorcrack::analysis::transient::{Impulse, TransientOptions, run};
    let rotor = cracked_paper_rotor();
    let record = |modes: usize| {
        let impulse = Impulse::tap(&rotor, Some(0.2), 0.1, 2e-3, 45.0, 0.1).unwrap();
        assert!(!rotor.bearing_nodes.contains(&impulse.node));
        let mut simulation = options(&rotor, 0.0, modes);
        simulation.unbalance.clear();
        let run = run(
            &rotor,
            &TransientOptions {
                simulation,
                final_speed_rad_s: 0.0,
                duration_s: 0.1,
                step_s: 1e-4,
                sample_every: 1,
                impulse: Some(impulse),
            },
        )
        .unwrap();
        run.samples
            .iter()
            .map(|o| o.probe_displacement_m[0])
            .collect::<Vec<f64>>()
    };
    let (full, reduced) = (record(0), record(8));
    let sag = full[0];
    let swing = full.iter().fold(0.0f64, |m, v| m.max((v - sag).abs()));
    assert!(swing > 1e-7, "{swing}");
    let worst = full
        .iter()
        .zip(&reduced)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(worst < 5e-3 * swing, "{worst:e} of a swing of {swing:e}");
}

#[test]
fn held_speed_modal_steps_are_the_dense_steps() {
    // run_held takes a reduced model's steps in its complex modal coordinates: the same Newmark
    // map, so the samples and the final state must equal those of the step-by-step dense
    // solve to rounding (the eigenvector matrix's conditioning), across a change of speed and
    // of the probe force between two runs. Measured on the paper rotor: samples 1.0e-10 of
    // the swing apart, the final displacements 4.8e-11, velocities 1.5e-9, accelerations
    // 3.1e-9 of their largest entries
    check_modal_against_dense(&cracked_paper_rotor(), 258.7, 300.0);
    // a compressor on speed-dependent bearings and a seal (each speed its own K and C), with
    // a crack
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/models/stepped_compressor.toml");
    let mut def = rotorcrack::model::file::ModelFile::from_path(&path)
        .unwrap()
        .build()
        .unwrap()
        .definition;
    def.cracks.push(CrackDefinition {
        position_m: 0.4 * def.length_m,
        depth_ratio: 0.4,
        orientation_rad: 0.3,
    });
    check_modal_against_dense(&Rotor::new(def).unwrap(), 400.0, 555.0);
}

fn check_modal_against_dense(rotor: &Rotor, w1: f64, w2: f64) {
    let make = || Simulator::new(rotor, options(rotor, w1, 8)).unwrap();
    let (mut dense, mut modal) = (make(), make());
    // bad input is refused before anything moves
    let before = modal.state().clone();
    for (h, speed) in [(0.0, w1), (f64::NAN, w1), (1e-4, f64::INFINITY)] {
        assert!(
            modal
                .run_held(h, 10, speed, [0.0, 0.0], 1, |_| Ok(()))
                .is_err()
        );
    }
    assert_eq!(modal.state(), &before);
    let legs = [(w1, [0.0, 0.0], 3000), (w2, [40.0, -25.0], 2000)];
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (speed, force, steps) in legs {
        for k in 0..steps {
            dense
                .step(1e-4, SpeedSegment::constant(speed), force)
                .unwrap();
            if (k + 1) % 10 == 0 {
                a.push(dense.outputs());
            }
        }
        modal
            .run_held(1e-4, steps, speed, force, 10, |o| {
                b.push(o);
                Ok(())
            })
            .unwrap();
        assert!(
            modal.modal_mode_count().is_some_and(|m| m >= 8),
            "the modal path was not taken"
        );
    }
    assert_eq!(a.len(), b.len());
    let swing = a
        .iter()
        .map(|o| o.probe_displacement_m[0].abs())
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.time_s, y.time_s);
        assert_eq!(x.angle_rad, y.angle_rad);
        for k in 0..2 {
            worst = worst.max((x.probe_displacement_m[k] - y.probe_displacement_m[k]).abs());
            let f = (x.bearing_force_n[0][k], y.bearing_force_n[0][k]);
            assert!((f.0 - f.1).abs() <= 1e-7 * f.0.abs().max(1.0), "{f:?}");
        }
    }
    assert!(worst <= 1e-9 * swing, "{worst:e} of a swing {swing:e}");
    let (s, t) = (dense.state(), modal.state());
    let scale = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (p, q) in [
        (&s.displacement, &t.displacement),
        (&s.velocity, &t.velocity),
        (&s.acceleration, &t.acceleration),
    ] {
        let e = p
            .iter()
            .zip(q)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(e <= 1e-8 * scale(p), "{e:e} of {:e}", scale(p));
    }
    // the dense steps carry on from the modal run's state as from their own
    let mut from_modal = modal.clone();
    from_modal
        .step(1e-4, SpeedSegment::constant(w2), [40.0, -25.0])
        .unwrap();
    dense
        .step(1e-4, SpeedSegment::constant(w2), [40.0, -25.0])
        .unwrap();
    let e = (from_modal.outputs().probe_displacement_m[0]
        - dense.outputs().probe_displacement_m[0])
        .abs();
    assert!(e <= 1e-9 * swing, "{e:e}");
}
