//! The torque-driven spin (`Simulator::step_torque`) checked by its energy balance and against
//! closed forms:
//!
//! * **Energy.** The drive's work ∫TΩ dt equals the change of the energy E (spin, lateral
//!   kinetic and strain energy, gravity, and the cross terms the gyroscopic and unbalance
//!   couplings put into the kinetic energy) plus what the damping dissipated, ∫q̇ᵀCq̇ dt. Both
//!   integrals by the trapezoidal rule, as the step integrates the equations, so the balance
//!   holds to the integrator's order: its error falls about four-fold when the step halves.
//!   A rotor on damped bearings with gravity, an unbalance and a breathing crack, spun up from
//!   100 rad/s by a torque ramp 5 → 13 N m over 0.2 s (203 J of work). Measured imbalance:
//!   7.4e-6, 1.86e-6, 4.9e-7, 1.8e-7, 6.4e-8 J at h = 1.6e-4 … 1e-5 s, ratios 3.98, 3.79, then
//!   2.7 and 2.9: below 4e-5 s a part of order h, ~3e-10 of the work, shows; it goes with the
//!   unbalance (without it the ratios are 4.00 at every step, 2.5e-8 J at 1e-5 s; the crack and
//!   gravity change nothing), whose Ω' term the step holds constant over each step. The test
//!   takes the steps where the h² part dominates, 8e-5 and 4e-5 s.
//! * **Rigid spin-up.** Without lateral coupling (no unbalance, no crack, no gravity, at rest
//!   laterally) a constant torque gives Ω = Ω₀ + T t / J exactly (the trapezoidal rule is exact
//!   for it), with J the shaft's ρI_p L plus the disks' I_p plus the added inertia.

use rotorcrack::analysis::transient::{InitialState, SimulationOptions, Simulator, Unbalance};
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::model::definition::{CrackDefinition, EndCondition};
use rotorcrack::model::rotor::Rotor;

fn rotor(crack: bool) -> Rotor {
    let mut def = crate::common::beam(0.8, 0.04, 16, [EndCondition::Free; 2]);
    def.disks = vec![(0.45, crate::common::disk(6.0, 0.05, 0.03))];
    let b = Bearing::constant(BearingCoefficients {
        stiffness_n_m: nalgebra::Matrix2::new(2e7, 0.0, 0.0, 2e7),
        damping_ns_m: nalgebra::Matrix2::new(400.0, 0.0, 0.0, 400.0),
    });
    def.bearings = vec![(0.05, b.clone()), (0.75, b)];
    if crack {
        def.cracks = vec![CrackDefinition {
            position_m: 0.3,
            depth_ratio: 0.4,
            orientation_rad: 0.0,
        }];
    }
    crate::common::build(def)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// (drive work − energy change − dissipation, drive work) over a 0.2 s spin-up at step `h`.
fn balance(h: f64) -> (f64, f64) {
    let rotor = rotor(true);
    let disk = rotor.disk_nodes[0];
    let options = SimulationOptions {
        gravity: true,
        unbalance: vec![Unbalance {
            node: disk,
            amount_kg_m: 2e-3,
            phase_rad: 0.3,
        }],
        damping_ratio: 0.0,
        initial: InitialState::Static,
        initial_speed_rad_s: 100.0,
        ..Default::default()
    };
    let mut sim = Simulator::new(&rotor, options).unwrap();
    let inertia = sim.polar_inertia_kg_m2() + 0.02;
    let (_, c) = rotor.stiffness_damping_band(0.0).unwrap();
    let dissipation_rate = |sim: &Simulator| {
        let v = &sim.state().velocity;
        let mut cv = vec![0.0; v.len()];
        c.mul_add(1.0, v, &mut cv);
        dot(v, &cv)
    };
    let torque = |t: f64| 5.0 + 40.0 * t;
    let steps = (0.2 / h).round() as usize;
    let e0 = sim.drive_energy(inertia).unwrap();
    let (mut work, mut lost) = (0.0, 0.0);
    for k in 0..steps {
        let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
        let (w0, d0) = (sim.state().speed_rad_s, dissipation_rate(&sim));
        sim.step_torque(h, inertia, [torque(t0), torque(t1)], [0.0; 2], [0.0; 2])
            .unwrap();
        let (w1, d1) = (sim.state().speed_rad_s, dissipation_rate(&sim));
        work += 0.5 * h * (torque(t0) * w0 + torque(t1) * w1);
        lost += 0.5 * h * (d0 + d1);
    }
    let e1 = sim.drive_energy(inertia).unwrap();
    (work - (e1 - e0) - lost, work)
}

#[test]
fn the_drive_work_goes_into_energy_and_dissipation() {
    let (coarse, work) = balance(8e-5);
    let (fine, _) = balance(4e-5);
    println!(
        "energy balance: {coarse:.3e} J and {fine:.3e} J of {work:.3e} J of drive work (ratio {:.2})",
        coarse / fine
    );
    assert!(coarse.abs() < 2e-8 * work, "{coarse} of {work}");
    assert!((3.0..5.0).contains(&(coarse / fine)), "{coarse} {fine}");
}

#[test]
fn a_constant_torque_spins_a_still_rotor_up_linearly() {
    let rotor = rotor(false);
    let options = SimulationOptions {
        gravity: false,
        unbalance: vec![],
        damping_ratio: 0.0,
        initial: InitialState::Rest,
        initial_speed_rad_s: 50.0,
        ..Default::default()
    };
    let mut sim = Simulator::new(&rotor, options).unwrap();
    // ρ I_p L of the shaft (steel 7800 kg/m³, d = 0.04 m, L = 0.8 m) plus the disk's 0.05
    let shaft = 7800.0 * std::f64::consts::PI * 0.02f64.powi(4) / 2.0 * 0.8;
    assert!(
        (sim.polar_inertia_kg_m2() - (shaft + 0.05)).abs() < 1e-12,
        "{} vs {}",
        sim.polar_inertia_kg_m2(),
        shaft + 0.05
    );
    let inertia = sim.polar_inertia_kg_m2() + 0.1;
    let (torque, h) = (12.0, 1e-4);
    for _ in 0..1000 {
        sim.step_torque(h, inertia, [torque; 2], [0.0; 2], [0.0; 2])
            .unwrap();
    }
    let expected = 50.0 + torque * 0.1 / inertia;
    let got = sim.state().speed_rad_s;
    assert!(
        (got - expected).abs() < 1e-9 * expected,
        "{got} vs {expected}"
    );
    // and the angle is the integral of the speed
    let angle = 50.0 * 0.1 + 0.5 * torque / inertia * 0.01;
    assert!((sim.state().angle_rad - angle).abs() < 1e-9 * angle);
    assert!(
        sim.step_torque(h, 0.0, [torque; 2], [0.0; 2], [0.0; 2])
            .is_err()
    );
    assert!(
        sim.step_torque(h, inertia, [f64::NAN, 0.0], [0.0; 2], [0.0; 2])
            .is_err()
    );
}
