//! Property test: random valid rotors (meshes, disks, bearings with damping and cross-coupling,
//! end conditions, cracks of any depth, orientation and breathing law, graded or homogeneous
//! shafts) never make modal analysis or a Campbell sweep panic: each returns a result or a clear
//! error. Frequencies that are returned are finite and ascending, and a supported rotor's modes
//! are found.

use crate::common::*;
use nalgebra::Matrix2;
use proptest::prelude::*;
use rotorcrack::analysis::campbell::{self, CampbellOptions};
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::crack::breathing::BreathingLaw;
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::model::definition::{CrackDefinition, EndCondition, RotorDefinition};
use rotorcrack::model::rotor::Rotor;

fn end() -> impl Strategy<Value = EndCondition> {
    prop_oneof![
        Just(EndCondition::Free),
        Just(EndCondition::SimplySupported),
        Just(EndCondition::Clamped)
    ]
}

fn law() -> impl Strategy<Value = BreathingLaw> {
    prop_oneof![
        Just(BreathingLaw::Partial),
        Just(BreathingLaw::Mayes),
        Just(BreathingLaw::Switching),
        Just(BreathingLaw::Open)
    ]
}

prop_compose! {
    fn bearing()(k in 1e5f64..1e9, aniso in 0.2f64..5.0, q in -0.5f64..0.5,
                 c in 0.0f64..5e3, position in 0.0f64..=1.0) -> (f64, Bearing) {
        (position, Bearing::constant(BearingCoefficients {
            stiffness_n_m: Matrix2::new(k, q * k, -q * k, aniso * k),
            damping_ns_m: Matrix2::new(c, 0.0, 0.0, c * aniso),
        }))
    }
}

prop_compose! {
    fn crack()(position in 0.02f64..0.98, depth in 0.0f64..0.95,
               orientation in -7.0f64..7.0) -> CrackDefinition {
        CrackDefinition { position_m: position, depth_ratio: depth, orientation_rad: orientation }
    }
}

prop_compose! {
    fn rotor_definition()(
        length in 0.2f64..3.0,
        slenderness in 5.0f64..60.0,
        elements in 1usize..40,
        ends in (end(), end()),
        disks in proptest::collection::vec((0.0f64..=1.0, 0.1f64..50.0, 0.0f64..1.0), 0..3),
        bearings in proptest::collection::vec(bearing(), 0..3),
        cracks in proptest::collection::vec(crack(), 0..3),
        law in law(),
        graded in any::<bool>(),
        gradient_index in 0.0f64..10.0,
        rise_k in 0.0f64..600.0,
    ) -> RotorDefinition {
        let mut d = beam(length, length / slenderness, elements, [ends.0, ends.1]);
        if graded {
            d.material = rotorcrack::paper::graded_material(gradient_index, rise_k);
        }
        d.disks = disks.into_iter().map(|(x, m, i)| (x * length, disk(m, i, 0.5 * i))).collect();
        d.bearings = bearings.into_iter().map(|(x, b)| (x * length, b)).collect();
        d.cracks = cracks
            .into_iter()
            .map(|mut c| { c.position_m *= length; c })
            .collect();
        d.crack_model.breathing = law;
        d
    }
}

fn supported(d: &RotorDefinition) -> bool {
    !d.bearings.is_empty() || d.ends.iter().any(|e| *e != EndCondition::Free)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn modal_and_campbell_never_panic(d in rotor_definition(), speed in 0.0f64..3000.0,
                                       modes in 1usize..10) {
        let was_supported = supported(&d);
        // building may refuse the definition (e.g. coinciding cracks): a clear error
        let rotor = match Rotor::new(d) {
            Ok(r) => r,
            Err(e) => {
                prop_assert!(!e.to_string().is_empty());
                return Ok(());
            }
        };
        for solver in [Solver::Krylov, Solver::Dense] {
            match analyse(&rotor, speed, modes, solver) {
                Ok(res) => {
                    let w: Vec<f64> = res.modes.iter().map(|m| m.frequency_rad_s).collect();
                    prop_assert!(w.iter().all(|x| x.is_finite() && *x > 0.0), "{w:?}");
                    prop_assert!(w.windows(2).all(|p| p[0] <= p[1]), "{w:?}");
                    if was_supported {
                        prop_assert!(!w.is_empty());
                    }
                }
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
        }
        let speeds: Vec<f64> = (0..6).map(|i| speed * i as f64 / 5.0 + i as f64).collect();
        let options = CampbellOptions { speeds_rad_s: speeds, modes: modes.min(4), orders: vec![1.0, 2.0], solver: Solver::Krylov };
        if let Ok(c) = campbell::run(&rotor, &options) {
            for m in &c.modes {
                prop_assert!(m.frequency_rad_s.iter().all(|x| x.is_finite()));
            }
        }
    }
}

/// Found by the property above: one element clamped at both ends leaves no free DOF, which
/// the band product met as a zero-length chunk (a panic); the rotor is now refused by name.
#[test]
fn a_mesh_with_nothing_free_is_refused() {
    let d = beam(0.2, 0.04, 1, [EndCondition::Clamped; 2]);
    let e = Rotor::new(d).unwrap_err().to_string();
    assert!(
        e.contains("shaft.elements") && e.contains("nothing can move"),
        "{e}"
    );
}
