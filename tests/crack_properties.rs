//! Property tests (proptest) of the crack model over depth, orientation, gradient index and
//! temperature: the compliance matrix is symmetric positive semi-definite, vanishes with the
//! depth, and a crack never stiffens the shaft.

use crate::common::*;
use proptest::prelude::*;
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::crack::element::{CrackInElement, cracked_stiffness};
use rotorcrack::crack::flexibility::{FlexibilityOptions, Opening, crack_compliance, fixed_frame};
use rotorcrack::element::shaft::ShaftElement;
use rotorcrack::material::Constituent;
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::definition::EndCondition::*;
use rotorcrack::section::{
    CeramicAt, GradationLaw, GradedMaterial, SectionProperties, ShaftMaterial, ShearCoefficient,
};

fn graded(k: f64, rise: f64, surface: bool) -> ShaftMaterial {
    ShaftMaterial::Graded(Box::new(GradedMaterial {
        metal: Constituent::sus304(),
        ceramic: Constituent::zro2(),
        law: GradationLaw::Power,
        gradient_index: k,
        ceramic_at: if surface {
            CeramicAt::Surface
        } else {
            CeramicAt::Core
        },
        temperature_k: 300.0 + rise,
    }))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn compliance_is_symmetric_psd(depth in 0.01f64..0.99, theta in 0.0f64..std::f64::consts::TAU, k in 0.0f64..10.0, rise in 0.0f64..600.0, surface in any::<bool>()) {
        let m = graded(k, rise, surface);
        let c = crack_compliance(&m, 0.05, depth, Opening::Partial { orientation_rad: theta }, &FlexibilityOptions::default()).unwrap();
        prop_assert!(c.c11 >= 0.0 && c.c22 >= 0.0 && c.c33 >= 0.0 && c.c44 >= 0.0);
        prop_assert!(c.c33 * c.c44 - c.c34 * c.c34 >= -1e-12 * c.c33.max(c.c44).powi(2));
        let f = fixed_frame(&c, theta);
        prop_assert!((f - f.transpose()).norm() <= 1e-12 * f.norm().max(1e-300));
        let eig = f.symmetric_eigen();
        prop_assert!(eig.eigenvalues.iter().all(|v| *v >= -1e-12 * f.norm()));
        // partial opening never exceeds the fully open crack
        let full = crack_compliance(&m, 0.05, depth, Opening::Full, &FlexibilityOptions::default()).unwrap();
        prop_assert!(c.c44 <= full.c44 * (1.0 + 1e-9) && c.c11 <= full.c11 * (1.0 + 1e-9));
    }

    #[test]
    fn compliance_vanishes_with_depth(k in 0.0f64..10.0, rise in 0.0f64..600.0) {
        let m = graded(k, rise, false);
        let o = FlexibilityOptions::default();
        let c = |a: f64| crack_compliance(&m, 0.05, a, Opening::Full, &o).unwrap();
        let (tiny, small, big) = (c(1e-4), c(1e-2), c(0.5));
        prop_assert!(tiny.c44 < 1e-5 * big.c44 && tiny.c11 < 1e-5 * big.c11);
        prop_assert!(tiny.c44 < small.c44 && small.c44 < big.c44);
        prop_assert_eq!(c(0.0).c44, 0.0);
    }

    #[test]
    fn cracked_element_never_stiffer(depth in 0.05f64..0.95, theta in 0.0f64..std::f64::consts::TAU, frac in 0.0f64..1.0, k in 0.0f64..10.0) {
        let m = graded(k, 0.0, false);
        let section = SectionProperties::new(&m, 0.05, ShearCoefficient::Cowper).unwrap();
        let el = ShaftElement { length_m: 0.05, section };
        let c = crack_compliance(&m, 0.05, depth, Opening::Partial { orientation_rad: theta }, &FlexibilityOptions::default()).unwrap();
        let kc = cracked_stiffness(&el, &[CrackInElement { compliance: fixed_frame(&c, theta), distance_from_node2_m: frac * 0.05 }]).unwrap();
        let diff = el.stiffness() - kc;
        let eig = diff.symmetric_eigen();
        prop_assert!(eig.eigenvalues.iter().all(|v| *v >= -1e-9 * el.stiffness().norm()), "{:?}", eig.eigenvalues);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Rayleigh: a softer stiffness with the same mass lowers every frequency.
    #[test]
    fn cracked_rotor_frequencies_never_rise(x in 0.05f64..0.95, depth in 0.05f64..0.9, theta in 0.0f64..std::f64::consts::TAU) {
        let healthy = build(beam(1.25, 0.1, 20, [SimplySupported, SimplySupported]));
        let mut d = beam(1.25, 0.1, 20, [SimplySupported, SimplySupported]);
        d.cracks = vec![CrackDefinition { position_m: x * 1.25, depth_ratio: depth, orientation_rad: theta }];
        let cracked = build(d);
        let a = analyse(&healthy, 0.0, 6, Solver::Krylov).unwrap();
        let b = analyse(&cracked, 0.0, 6, Solver::Krylov).unwrap();
        // the mesh differs (the crack has its own element), so allow the discretisation change
        for (h, c) in a.modes.iter().zip(&b.modes) {
            prop_assert!(c.frequency_rad_s <= h.frequency_rad_s * (1.0 + 2e-6), "{} > {}", c.frequency_rad_s, h.frequency_rad_s);
        }
    }
}
