//! Inputs act when they are set (issue 19): a step of the disk force at a communication point
//! starts the next step from the acceleration consistent with the new force, so the response
//! converges to second order in the communication step; a speed set right after the start
//! equals the same speed given as the initial value; a force ramp (an input with its first
//! derivative) is followed to second order as well.

use rotorcrack::analysis::transient::{InitialState, SimulationOptions, Simulator, SpeedSegment};
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;

fn rotor() -> Rotor {
    ModelFile::default_model().build().unwrap()
}

fn quiet(speed_rad_s: f64) -> SimulationOptions {
    SimulationOptions {
        gravity: false,
        unbalance: vec![],
        damping_ratio: 0.02,
        initial: InitialState::Rest,
        initial_speed_rad_s: speed_rad_s,
        ..Default::default()
    }
}

/// Disk displacement v at `t_end` after a force (or force ramp) switched on at t = 0, driven
/// the way a co-simulation master drives it: communication steps of `h`, one internal step each.
fn response(rotor: &Rotor, h: f64, t_end: f64, rate: f64) -> f64 {
    let mut sim = Simulator::new(rotor, quiet(300.0)).unwrap();
    let steps = (t_end / h).round() as usize;
    let seg = SpeedSegment::constant(300.0);
    for k in 0..steps {
        let t = k as f64 * h;
        // the master sets the input value at each communication point (and its derivative)
        let f = 1000.0 + rate * t;
        sim.advance_ramp(h, h, seg, [f, 0.0], [rate, 0.0]).unwrap();
    }
    sim.outputs().probe_displacement_m[0]
}

fn observed_orders(rotor: &Rotor, rate: f64) -> Vec<f64> {
    let t_end = 0.02;
    let reference = response(rotor, 2.5e-6, t_end, rate);
    let hs = [4e-4, 2e-4, 1e-4, 5e-5];
    let errors: Vec<f64> = hs
        .iter()
        .map(|&h| (response(rotor, h, t_end, rate) - reference).abs())
        .collect();
    eprintln!("rate {rate} N/s: errors {errors:?} (reference {reference:.6e} m)");
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn a_force_step_converges_to_second_order() {
    let rotor = rotor();
    let orders = observed_orders(&rotor, 0.0);
    eprintln!("step input: observed orders {orders:.2?}");
    assert!(orders.iter().all(|p| *p > 1.8), "{orders:?}");
}

#[test]
fn a_force_ramp_converges_to_second_order() {
    let rotor = rotor();
    let orders = observed_orders(&rotor, 2e5);
    eprintln!("ramp input: observed orders {orders:.2?}");
    assert!(orders.iter().all(|p| *p > 1.8), "{orders:?}");
}

/// The force acts from the instant it is set: the impulse delivered over the step it is set in
/// is F·h — the rotor's linear momentum along Y, 1ᵀM v over the v DOFs, equals F·h after that
/// step (the bearings' reaction is second order in h there) and stays so when the force is
/// removed at the next step; averaging the old and new forces would give F·h/2 and then F·h.
#[test]
fn a_force_acts_from_the_step_it_is_set_in() {
    let rotor = rotor();
    let ones: Vec<f64> = rotor
        .free_dofs
        .iter()
        .map(|&g| if g % 4 == 0 { 1.0 } else { 0.0 })
        .collect();
    let momentum = |sim: &Simulator| {
        let mut mv = vec![0.0; ones.len()];
        rotor.mass_band().mul_into(&sim.state().velocity, &mut mv);
        ones.iter().zip(&mv).map(|(a, b)| a * b).sum::<f64>()
    };
    let (h, force) = (1e-5, 1000.0);
    let mut sim = Simulator::new(&rotor, quiet(0.0)).unwrap();
    sim.advance(h, h, SpeedSegment::constant(0.0), [force, 0.0])
        .unwrap();
    let p1 = momentum(&sim);
    sim.advance(h, h, SpeedSegment::constant(0.0), [0.0, 0.0])
        .unwrap();
    let p2 = momentum(&sim);
    eprintln!(
        "momentum after the step with F: {p1:.6e}, after the next without: {p2:.6e}, F·h = {:.6e}",
        force * h
    );
    assert!((p1 / (force * h) - 1.0).abs() < 1e-2, "{p1}");
    assert!((p2 / (force * h) - 1.0).abs() < 1e-2, "{p2}");
}

/// A speed given as the initial value and the same speed set at the first step (a master that
/// sets it right after initialisation) give the same trajectory, bit for bit.
#[test]
fn a_speed_set_after_the_start_equals_the_initial_value() {
    let rotor = rotor();
    let run = |initial: f64| {
        let mut options = quiet(initial);
        options.gravity = true;
        options.initial = InitialState::Static;
        options.unbalance = vec![rotorcrack::analysis::transient::Unbalance {
            node: 12,
            amount_kg_m: 1e-4,
            phase_rad: 0.0,
        }];
        let mut sim = Simulator::new(&rotor, options).unwrap();
        for _ in 0..200 {
            sim.advance(1e-4, 1e-4, SpeedSegment::constant(400.0), [0.0, 0.0])
                .unwrap();
        }
        sim.state().clone()
    };
    let (a, b) = (run(400.0), run(0.0));
    assert_eq!(a.displacement, b.displacement);
    assert_eq!(a.velocity, b.velocity);
}

/// A bearing carried by an external linear spring–damper (the test is the master): the model's
/// own bearing 1 is removed, and each step the master applies F = −(K q + C q') at its node as
/// the external force, ramped over the step from the start value to the value at the step's
/// end, iterated with rollback until the end value no longer changes. That is the model's own
/// bearing in Newmark's scheme (which sees forces only at step ends), so both runs agree to the
/// iteration's tolerance: measured 1e-12 of the amplitude over 0.03 s of a falling, spinning,
/// unbalanced shaft.
#[test]
fn an_external_bearing_reproduces_the_models_own() {
    use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
    let (k, c) = (1.7513e7, 800.0);
    let mut own = ModelFile::default_model().definition().unwrap();
    let mut coefficients = BearingCoefficients::default();
    coefficients.stiffness_n_m[(0, 0)] = k;
    coefficients.stiffness_n_m[(1, 1)] = k;
    coefficients.damping_ns_m[(0, 0)] = c;
    coefficients.damping_ns_m[(1, 1)] = c;
    own.bearings[0].1 = Bearing::constant(coefficients);
    let mut external = own.clone();
    external.bearings[0].1 = Bearing::constant(BearingCoefficients::default());
    let options = SimulationOptions {
        gravity: true,
        unbalance: vec![rotorcrack::analysis::transient::Unbalance {
            node: 12,
            amount_kg_m: 1e-4,
            phase_rad: 0.0,
        }],
        damping_ratio: 0.0,
        initial: InitialState::Rest,
        initial_speed_rad_s: 300.0,
        ..Default::default()
    };
    let own = Rotor::new(own).unwrap();
    let external = Rotor::new(external).unwrap();
    let mut a = Simulator::new(&own, options.clone()).unwrap();
    let mut b = Simulator::new(&external, options).unwrap();
    let seg = SpeedSegment::constant(300.0);
    let h = 1e-4;
    let reaction = |sim: &Simulator| {
        let o = sim.outputs();
        let (q, qd) = (o.bearing_displacement_m[0], o.bearing_velocity_m_s[0]);
        [-(k * q[0] + c * qd[0]), -(k * q[1] + c * qd[1])]
    };
    let (mut worst, mut scale, mut iterations) = (0.0f64, 0.0f64, 0usize);
    for _ in 0..300 {
        a.advance(h, h, seg, [0.0, 0.0]).unwrap();
        let start = b.state().clone();
        let f0 = reaction(&b);
        let mut f1 = f0;
        for it in 0..60 {
            b.set_state(start.clone()).unwrap();
            let rate = [(f1[0] - f0[0]) / h, (f1[1] - f0[1]) / h];
            b.set_bearing_forces(&[f0, [0.0, 0.0]], &[rate, [0.0, 0.0]])
                .unwrap();
            b.advance(h, h, seg, [0.0, 0.0]).unwrap();
            let next = reaction(&b);
            let change = (next[0] - f1[0]).abs().max((next[1] - f1[1]).abs());
            f1 = next;
            iterations += 1;
            if change <= 1e-13 * f1[0].abs().max(f1[1].abs()).max(1e-9) {
                break;
            }
            assert!(it < 59, "the coupling iteration did not converge");
        }
        let (pa, pb) = (a.outputs(), b.outputs());
        for (x, y) in pa
            .probe_displacement_m
            .iter()
            .chain(&pa.bearing_displacement_m[0])
            .zip(
                pb.probe_displacement_m
                    .iter()
                    .chain(&pb.bearing_displacement_m[0]),
            )
        {
            worst = worst.max((x - y).abs());
            scale = scale.max(x.abs());
        }
    }
    eprintln!(
        "external bearing vs own: worst difference {:.3e} of the amplitude {scale:.3e} m, {:.1} iterations per step",
        worst / scale,
        iterations as f64 / 300.0
    );
    assert!(worst <= 1e-9 * scale, "{worst} vs {scale}");
}

/// A moment on the disk (about Z, so it bends the V plane through Γ), held, with heavy damping:
/// the disk settles at the static solution K q = f of that moment (one band solve), in tilt Γ
/// and deflection v; the tilt output reads it (measured: Γ = 1.768382e-5 rad both ways).
#[test]
fn a_disk_moment_settles_at_the_static_solution() {
    use rotorcrack::linalg::banded::BandedLu;
    let rotor = rotor();
    let mut options = quiet(0.0);
    options.damping_ratio = 0.3;
    let mut sim = Simulator::new(&rotor, options).unwrap();
    let moment = 100.0;
    sim.set_probe_moment([0.0, moment], [0.0, 0.0]).unwrap();
    sim.advance(0.3, 1e-4, SpeedSegment::constant(0.0), [0.0, 0.0])
        .unwrap();
    let node = sim.probe_node();
    let (k, _) = rotor.stiffness_damping_band(0.0).unwrap();
    let mut q = vec![0.0; rotor.dof_count()];
    q[rotor.reduced(node, 3).unwrap()] = moment;
    BandedLu::factor(&k).unwrap().solve_in_place(&mut q);
    let (gamma, v) = (
        q[rotor.reduced(node, 3).unwrap()],
        q[rotor.reduced(node, 0).unwrap()],
    );
    let o = sim.outputs();
    eprintln!(
        "tilt Γ {:.6e} (static {gamma:.6e}), v {:.6e} (static {v:.6e}), β {:.1e}",
        o.probe_tilt_rad[1], o.probe_displacement_m[0], o.probe_tilt_rad[0]
    );
    assert!((o.probe_tilt_rad[1] - gamma).abs() <= 1e-6 * gamma.abs());
    // the deflection against the largest static translation (at a midspan disk v itself is ~0)
    let largest = (0..rotor.node_count())
        .filter_map(|i| rotor.reduced(i, 0))
        .map(|r| q[r].abs())
        .fold(0.0, f64::max);
    assert!((o.probe_displacement_m[0] - v).abs() <= 1e-6 * largest);
    assert_eq!(o.probe_tilt_rad[0], 0.0);
    // a moment that is not finite is refused, the simulator unchanged
    assert!(sim.set_probe_moment([f64::NAN, 0.0], [0.0, 0.0]).is_err());
}
