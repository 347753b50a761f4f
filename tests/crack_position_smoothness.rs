//! A crack moving along the shaft changes the frequencies smoothly, also where it crosses a
//! node of the base mesh (identification differentiates frequencies with respect to position).
//! With the crack inside a fixed element (flexibility method, d continuous) the first frequency
//! jumped by 2.3e-5 relative at element boundaries (the element mass ignores the kink); with an
//! element that moves with the crack (mesh::node_positions_with_cracks) it does not.

use crate::common::*;
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::definition::EndCondition::*;

fn omega1(x_m: f64) -> f64 {
    let mut d = beam(1.25, 0.1, 25, [SimplySupported, SimplySupported]);
    d.cracks = vec![CrackDefinition {
        position_m: x_m,
        depth_ratio: 0.6,
        orientation_rad: std::f64::consts::PI,
    }];
    let rotor = build(d);
    analyse(&rotor, 0.0, 1, Solver::Krylov).unwrap().modes[0].frequency_rad_s
}

#[test]
fn no_jump_across_base_nodes_and_smooth_slope() {
    // base mesh nodes at multiples of 0.05 m; crack elements have half-length 0.025 m, so both
    // x = 0.25 (crack at a base node) and x = 0.275 / 0.225 (crack element ends at base nodes) matter
    for node in [0.25, 0.275, 0.225, 0.3] {
        let (a, b) = (omega1(node - 1e-7), omega1(node + 1e-7));
        let jump = (b - a).abs() / a;
        // the physical change over 2e-7 m is about 2e-7 × |dω/dx|/ω ≈ 1e-7; a discretisation
        // jump would be 1e-5
        assert!(jump < 1e-7, "x = {node}: ω jumps by {jump:e}");
    }
    // second differences on a fine grid stay small: the slope is continuous
    let xs: Vec<f64> = (0..41).map(|i| 0.2 + 0.1 * i as f64 / 40.0).collect();
    let w: Vec<f64> = xs.iter().map(|&x| omega1(x)).collect();
    let h = xs[1] - xs[0];
    let slopes: Vec<f64> = w.windows(2).map(|p| (p[1] - p[0]) / h).collect();
    let typical = slopes.iter().map(|s| s.abs()).fold(0.0, f64::max);
    for s in slopes.windows(2) {
        assert!(
            (s[1] - s[0]).abs() < 0.05 * typical,
            "slope changes abruptly: {} → {}",
            s[0],
            s[1]
        );
    }
}

/// Turning the shaft by φ moves every crack to θ₀ + φ: the same stiffness as a rotor built with
/// the turned orientation, for the breathing laws that depend on the angle.
#[test]
fn rotation_equals_a_rotor_built_at_the_turned_orientation() {
    for law in [
        rotorcrack::crack::breathing::BreathingLaw::Partial,
        rotorcrack::crack::breathing::BreathingLaw::Mayes,
    ] {
        let make = |theta: f64| {
            let mut d = beam(1.25, 0.1, 25, [SimplySupported, SimplySupported]);
            d.cracks = vec![CrackDefinition {
                position_m: 0.4,
                depth_ratio: 0.6,
                orientation_rad: theta,
            }];
            d.crack_model.breathing = law;
            build(d)
        };
        let (theta0, phi) = (0.3, 2.1);
        let turned = make(theta0).system_at_rotation(0.0, phi).unwrap();
        let direct = make(theta0 + phi).system(0.0).unwrap();
        let (kt, kd) = (
            turned.stiffness.to_dense().unwrap(),
            direct.stiffness.to_dense().unwrap(),
        );
        let diff = (0..kt.nrows())
            .flat_map(|i| (0..kt.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| (kt[(i, j)] - kd[(i, j)]).abs())
            .fold(0.0, f64::max);
        assert!(diff <= 1e-9 * kd.norm_max(), "{law:?}: {diff}");
        // a closed crack (θ = 0) opening as the shaft turns half a revolution softens the shaft
        let closed = make(0.0);
        let w_closed = rotorcrack::analysis::modal::analyse_system(
            &closed,
            &closed.system(0.0).unwrap(),
            1,
            Solver::Krylov,
        )
        .unwrap()
        .modes[0]
            .frequency_rad_s;
        let w_open = rotorcrack::analysis::modal::analyse_system(
            &closed,
            &closed
                .system_at_rotation(0.0, std::f64::consts::PI)
                .unwrap(),
            1,
            Solver::Krylov,
        )
        .unwrap()
        .modes[0]
            .frequency_rad_s;
        assert!(w_open < w_closed * 0.99, "{law:?}: {w_open} vs {w_closed}");
    }
}
