//! The fast undamped path (shift-invert Lanczos, per bending plane when the planes decouple, one
//! plane mirrored when the rotor is isotropic) must return exactly the lowest modes of the dense
//! reference, for any number of modes asked, with repeated pairs, rigid-body modes, anisotropic
//! bearings and cracks that do and do not couple the planes.

use crate::common::*;
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::model::definition::{CrackDefinition, EndCondition::*, RotorDefinition};
use rotorcrack::model::rotor::Rotor;

fn check(name: &str, rotor: &Rotor, tolerance: f64) {
    for count in [1usize, 2, 3, 5, 8, 11] {
        let fast = analyse(rotor, 0.0, count, Solver::Krylov).unwrap();
        let dense = analyse(rotor, 0.0, count, Solver::Dense).unwrap();
        // the plane of one member of a repeated pair is arbitrary (and the other member may lie
        // beyond the cut): compare planes of simple modes only
        let more = analyse(rotor, 0.0, count + 1, Solver::Dense).unwrap();
        let repeated = |w: f64| {
            more.modes
                .iter()
                .filter(|m| rel(m.frequency_rad_s, w) < 1e-7)
                .count()
                > 1
        };
        assert_eq!(fast.modes.len(), dense.modes.len(), "{name}, {count} modes");
        assert_eq!(fast.rigid_body_modes, dense.rigid_body_modes, "{name}");
        for (i, (a, b)) in fast.modes.iter().zip(&dense.modes).enumerate() {
            assert!(
                rel(a.frequency_rad_s, b.frequency_rad_s) < tolerance,
                "{name}, {count} modes, mode {i}: {} vs dense {}",
                a.frequency_rad_s,
                b.frequency_rad_s
            );
            if !repeated(b.frequency_rad_s) {
                assert_eq!(a.plane, b.plane, "{name}, mode {i}");
            }
        }
    }
}

fn with_bearings(mut def: RotorDefinition, kvv: f64, kww: f64, kvw: f64) -> RotorDefinition {
    let b = Bearing::constant(BearingCoefficients {
        stiffness_n_m: nalgebra::Matrix2::new(kvv, kvw, kvw, kww),
        damping_ns_m: nalgebra::Matrix2::zeros(),
    });
    let l = def.length_m;
    def.bearings = vec![(0.0, b.clone()), (l, b)];
    def
}

#[test]
fn lanczos_paths_equal_dense() {
    let base = || {
        let mut d = beam(1.0, 0.04, 20, [Free, Free]);
        d.disks = vec![(0.3, disk(5.0, 0.02, 0.011))];
        d
    };
    check(
        "isotropic",
        &build(with_bearings(base(), 2e7, 2e7, 0.0)),
        1e-10,
    );
    check(
        "anisotropic",
        &build(with_bearings(base(), 2e7, 5e6, 0.0)),
        1e-10,
    );
    check(
        "coupled bearings",
        &build(with_bearings(base(), 2e7, 5e6, 3e6)),
        1e-10,
    );
    // free-free (Lanczos shifted to σ = −1 s⁻² past the rigid-body modes): 1.2e-10 in mode 6
    // before the eigenvalues became Rayleigh quotients of the Ritz vectors, 5e-15 now
    check("free-free", &build(base()), 1e-10);
    check(
        "simply supported",
        &build(beam(1.0, 0.04, 20, [SimplySupported, SimplySupported])),
        1e-10,
    );
    for (label, angle) in [
        ("crack at 180°", std::f64::consts::PI),
        ("crack at 60°", 1.05),
    ] {
        let mut d = with_bearings(base(), 2e7, 2e7, 0.0);
        d.cracks = vec![CrackDefinition {
            position_m: 0.55,
            depth_ratio: 0.5,
            orientation_rad: angle,
        }];
        check(label, &build(d), 1e-10);
    }
}
