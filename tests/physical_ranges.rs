//! Bad numbers in a model are refused when the rotor is built, with the field, the value (in
//! exponent form, not hundreds of digits) and the bound (`rotorcrack::physical_ranges`): the
//! cases a mutation fuzz of the shipped models reported as hangs (E = 1e308 or 1e-300 on one
//! of the stepped compressor's materials), as absurd output (E = 1e30, a length of 1e-30 m),
//! and the other quantities the ranges cover.

use rotorcrack::model::file::ModelFile;
use rotorcrack::model::load::DEFAULT_MODEL_TOML;

const COMPRESSOR: &str = include_str!("../examples/models/stepped_compressor.toml");

fn refused(text: &str) -> String {
    let file = ModelFile::from_toml(text).expect("parses");
    match file.build() {
        Ok(_) => panic!("built a rotor from a bad model"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_modulus_out_of_range_is_refused_by_name() {
    for (value, shown) in [
        ("1e308", "1e308"),
        ("1e30", "1e30"),
        ("1e20", "1e20"),
        ("1e-300", "1e-300"),
    ] {
        let text = COMPRESSOR.replacen(
            "youngs_modulus_pa = 1.1e11",
            &format!("youngs_modulus_pa = {value}"),
            1,
        );
        assert_ne!(text, COMPRESSOR);
        let e = refused(&text);
        assert!(
            e.contains("youngs_modulus_pa") && e.contains(shown) && e.contains("[1e3, 1e17] Pa"),
            "{e}"
        );
        assert!(e.len() < 300, "{e}");
    }
}

#[test]
fn lengths_densities_disks_and_bearings_out_of_range_are_refused_by_name() {
    for (from, to, field) in [
        ("length_m = 1.25", "length_m = 1e-30", "shaft.length_m"),
        ("diameter_m = 0.1", "diameter_m = 2e3", "shaft.diameter_m"),
        ("mass_kg = 1.406", "mass_kg = 1e12", "disk[0].mass_kg"),
        (
            "polar_inertia_kg_m2 = 0.002",
            "polar_inertia_kg_m2 = -1.0",
            "disk[0].polar_inertia_kg_m2",
        ),
        (
            "kvv_n_m = 1.7513e7",
            "kvv_n_m = 1e20",
            "bearing[0] stiffness",
        ),
    ] {
        let text = DEFAULT_MODEL_TOML.replacen(from, to, 1);
        assert_ne!(text, DEFAULT_MODEL_TOML, "{from}");
        let e = refused(&text);
        assert!(e.contains(field), "{to}: {e}");
    }
    let dense = COMPRESSOR.replacen("density_kg_m3 = 8800.0", "density_kg_m3 = 1e9", 1);
    let e = refused(&dense);
    assert!(
        e.contains("density_kg_m3") && e.contains("1e9") && e.contains("[1e-6, 1e6]"),
        "{e}"
    );
}

/// An idealisation inside the hard bounds but outside real materials (a hub 10⁴ times stiffer
/// than steel, as a rigid-rotor check takes it) builds with a warning that names the field, and
/// its modes are computed (finite frequencies).
#[test]
fn idealised_values_build_with_a_warning_and_solve() {
    let text = COMPRESSOR.replacen("youngs_modulus_pa = 2.0e9", "youngs_modulus_pa = 2e15", 1);
    let rotor = ModelFile::from_toml(&text).unwrap().build().unwrap();
    assert!(
        rotor
            .warnings
            .iter()
            .any(|w| w.contains("youngs_modulus_pa = 2e15") && w.contains("real materials")),
        "{:?}",
        rotor.warnings
    );
    let modes = rotorcrack::analysis::modal::analyse(
        &rotor,
        0.0,
        4,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap();
    assert!(modes.modes.iter().all(|m| m.frequency_hz.is_finite()));
}

#[test]
fn numbers_print_as_people_read_them() {
    use rotorcrack::units::{readable, readable_fixed};
    assert_eq!(readable(1e308), "1e308");
    assert_eq!(readable(0.25), "0.25");
    assert_eq!(readable(1e-30), "1e-30");
    assert_eq!(readable_fixed(6.750632952e150, 4), "6.7506e150");
    assert_eq!(readable_fixed(123.456789, 4), "123.4568");
}
