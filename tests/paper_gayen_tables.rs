//! The seed paper's validation tables that do not involve cracks.
//!
//! * Table 1 (homogeneous beam, fundamental frequency in Hz). The paper does not give the beam;
//!   docs/physics.md §6 shows that its no-disk rows are steel (210 GPa, 7800 kg/m³) with D/L² = 0.01 m⁻¹,
//!   which we take as L = 1 m, D = 10 mm (L/D = 100, so shear and rotary inertia are negligible).
//!   Its "classical" fixed–fixed value 45.846 Hz uses β₁L = 3π/2 instead of 4.7300, so the 0.75 %
//!   "error" of the paper belongs to its reference; we compare with the paper's FE column, to the
//!   printed 4–5 digits.
//! * Table 3 (graded shaft, frequency parameter ϖ): the healthy-shaft values of docs/physics.md §6
//!   (independent prototype, 25 elements, SS, L/D = 12.5, no disk), tolerance 0.5 %, and the trend
//!   of the paper: ϖ falls as ΔT rises, more for lower k.

use crate::common::*;
use crate::data::number;
use rotorcrack::analysis::modal::{Solver, analyse, frequency_parameter};
use rotorcrack::material::Constituent;
use rotorcrack::model::definition::EndCondition::{self, *};
use rotorcrack::section::{CeramicAt, GradationLaw, GradedMaterial, ShaftMaterial};

fn fundamental_hz(def: rotorcrack::model::definition::RotorDefinition) -> f64 {
    let rotor = build(def);
    analyse(&rotor, 0.0, 1, Solver::Krylov).unwrap().modes[0].frequency_hz
}

#[test]
fn table1_without_disk_matches_paper_fe_column() {
    let cases: [([EndCondition; 2], f64); 3] = [
        ([Clamped, Free], 7.259),
        ([Clamped, Clamped], 46.189),
        ([SimplySupported, SimplySupported], 20.375),
    ];
    for (ends, paper_fe) in cases {
        // The paper's FE column is exactly Euler–Bernoulli (its ratios are the EB ratios). Our
        // Timoshenko shaft at L/D = 100 is 4.6e-4 lower for CC (46.168 Hz) from shear alone, so
        // the comparison switches shear deformation off (κ → ∞); rotary inertia stays (< 1e-5).
        let mut d = beam(1.0, 0.01, 40, ends);
        d.shear = rotorcrack::section::ShearCoefficient::Value(1e9);
        let f = fundamental_hz(d);
        // printed to 4-5 digits: half a unit of the last digit
        assert!(
            rel(f, paper_fe) < 1e-4,
            "{ends:?}: {f} Hz vs paper {paper_fe}"
        );
    }
    // the ratios of the paper's FE column are the Euler–Bernoulli ratios (β₁L)² / π²
    let eb = |ends| {
        let mut d = beam(1.0, 0.01, 40, ends);
        d.shear = rotorcrack::section::ShearCoefficient::Value(1e9);
        fundamental_hz(d)
    };
    let (ss, cf, cc) = (
        eb([SimplySupported, SimplySupported]),
        eb([Clamped, Free]),
        eb([Clamped, Clamped]),
    );
    assert!((cf / ss - 0.35624).abs() < 1e-4, "CF/SS = {}", cf / ss);
    assert!((cc / ss - 2.26685).abs() < 1e-4, "CC/SS = {}", cc / ss);
}

/// Disk rows of Table 1: the beam is unknown. docs/physics.md §6 fits D ≈ 25.3 mm, L ≈ 1.59 m to the
/// SS row with the 1.406 kg disk at midspan; the CC row is then a prediction (paper 36.811 Hz).
/// The CF row (5.430 Hz) fits neither a midspan disk (≈ 6.9 Hz) nor a tip disk (≈ 5.24 Hz) and
/// is not tested.
#[test]
fn table1_with_disk_cc_to_ss_ratio() {
    let with_disk = |ends| {
        let mut d = beam(1.59, 0.0253, 40, ends);
        d.disks = vec![(0.795, disk(1.406, 0.0, 0.0))];
        fundamental_hz(d)
    };
    let ss = with_disk([SimplySupported, SimplySupported]);
    let cc = with_disk([Clamped, Clamped]);
    assert!(rel(ss, 16.908) < 5e-3, "SS with disk {ss} Hz");
    assert!(
        rel(cc / ss, 36.811 / 16.908) < 5e-3,
        "CC/SS with disk {} vs paper {}",
        cc / ss,
        36.811 / 16.908
    );
}

fn graded_shaft(
    k: f64,
    rise: f64,
    at: CeramicAt,
) -> rotorcrack::model::definition::RotorDefinition {
    let mut d = beam(1.25, 0.1, 25, [SimplySupported, SimplySupported]);
    d.material = ShaftMaterial::Graded(Box::new(GradedMaterial {
        metal: Constituent::sus304(),
        ceramic: Constituent::zro2(),
        law: GradationLaw::Power,
        gradient_index: k,
        ceramic_at: at,
        temperature_k: 300.0 + rise,
    }));
    d
}

/// ϖ of the first three distinct bending modes.
fn varpi(def: rotorcrack::model::definition::RotorDefinition) -> [f64; 3] {
    let rotor = build(def);
    let res = analyse(&rotor, 0.0, 6, Solver::Krylov).unwrap();
    let w: Vec<f64> = res
        .modes
        .iter()
        .step_by(2)
        .map(|m| frequency_parameter(&rotor, m.frequency_rad_s).unwrap())
        .collect();
    [w[0], w[1], w[2]]
}

#[test]
fn table3_healthy_graded_shaft_matches_prototype() {
    let table = crate::data::load("table3_healthy_varpi.json");
    let tolerance = number(&table["tolerance_relative"]);
    let rises: Vec<f64> = table["temperature_rises_k"]
        .as_array()
        .unwrap()
        .iter()
        .map(number)
        .collect();
    let cases = table["cases"].as_array().unwrap().iter().map(|c| {
        let at = match c["ceramic_at"].as_str() {
            Some("core") => CeramicAt::Core,
            Some("surface") => CeramicAt::Surface,
            other => panic!("ceramic_at {other:?}"),
        };
        let rows: Vec<Vec<f64>> = c["varpi"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_array().unwrap().iter().map(number).collect())
            .collect();
        (number(&c["gradient_index"]), at, rows)
    });
    assert_eq!(cases.len(), 3);
    for (k, at, rows) in cases {
        assert_eq!(rows.len(), rises.len());
        for (&rise, want) in rises.iter().zip(rows) {
            let got = varpi(graded_shaft(k, rise, at));
            for n in 0..3 {
                assert!(
                    rel(got[n], want[n]) < tolerance,
                    "k={k} {at:?} ΔT={rise} mode {}: {} vs {}",
                    n + 1,
                    got[n],
                    want[n]
                );
            }
        }
    }
}

#[test]
fn frequencies_fall_as_temperature_rises_more_for_low_k() {
    let drop = |k: f64| {
        let cold = varpi(graded_shaft(k, 0.0, CeramicAt::Core));
        let hot = varpi(graded_shaft(k, 300.0, CeramicAt::Core));
        let hotter = varpi(graded_shaft(k, 600.0, CeramicAt::Core));
        for n in 0..3 {
            assert!(
                hot[n] < cold[n] && hotter[n] < hot[n],
                "k={k}: {cold:?} {hot:?} {hotter:?}"
            );
        }
        1.0 - hot[0] / cold[0]
    };
    // paper §4.3: the reduction with ΔT is larger for the lower gradient index
    assert!(drop(0.5) > drop(3.0));
}

#[test]
fn graded_limits_equal_homogeneous_rotor() {
    for (k, c) in [(0.0, Constituent::zro2()), (1e9, Constituent::sus304())] {
        let fg = build(graded_shaft(k, 300.0, CeramicAt::Core));
        let mut h = graded_shaft(k, 300.0, CeramicAt::Core);
        h.material = ShaftMaterial::Homogeneous(c.at(600.0).unwrap());
        let hom = build(h);
        let a = analyse(&fg, 0.0, 6, Solver::Krylov).unwrap();
        let b = analyse(&hom, 0.0, 6, Solver::Krylov).unwrap();
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert!(
                rel(x.frequency_rad_s, y.frequency_rad_s) < 1e-10,
                "k={k}: {} vs {}",
                x.frequency_rad_s,
                y.frequency_rad_s
            );
        }
    }
}
