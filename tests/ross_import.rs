//! ROSS saved rotors read as rotorcrack models, against ROSS 2.3's own lateral modes.
//!
//! `tests/data/ross/` holds rotors saved by ROSS 2.3 (`Rotor.save`) and their modes computed by
//! ROSS (`run_modal(speed, sparse=False)`, the modes ROSS labels "Lateral"), written by
//! `tests/data/ross/make_reference.py` (ROSS is not needed to run the tests):
//! * `uniform`: a solid shaft on constant orthotropic damped bearings;
//! * `stepped_hollow`: journals, seats, a hollow body, two materials, a soft heavy hub layered
//!   on one element, a cone (as eight ROSS tapered elements: a single one is 0.18 % off its own
//!   converged value), three disks, speed-dependent cross-coupled bearings (4-point tables:
//!   the cubic spline) and a seal (3-point tables: the parabola), at 0 (the journal tables start
//!   there; the seal's is extrapolated), 500 and 1000 rad/s.

use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::model::file::ModelFile;

fn data(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ross")
        .join(name)
}

/// Check the lowest modes of `name` against ROSS's at each reference speed; returns the worst
/// relative differences (frequency, log dec).
fn compare(name: &str) -> (f64, f64) {
    let reference = crate::data::load(&format!("ross/{name}_modes.json"));
    let file = ModelFile::from_path(&data(&format!("{name}.toml"))).unwrap();
    let rotor = file.build().unwrap();
    let (mut worst_f, mut worst_d) = (0.0f64, 0.0f64);
    for speed in reference["speeds_rad_s"].as_array().unwrap() {
        let s = speed.as_f64().unwrap();
        let key = format!("{s:.1}");
        let want_f: Vec<f64> = reference["frequency_rad_s"][&key]
            .as_array()
            .unwrap()
            .iter()
            .map(crate::data::number)
            .collect();
        let want_d: Vec<f64> = reference["log_dec"][&key]
            .as_array()
            .unwrap()
            .iter()
            .map(crate::data::number)
            .collect();
        let got = analyse(&rotor, s, want_f.len(), Solver::Krylov).unwrap();
        assert_eq!(got.modes.len(), want_f.len());
        for (k, m) in got.modes.iter().enumerate() {
            let ef = (m.frequency_rad_s - want_f[k]).abs() / want_f[k];
            let ed = (m.log_dec - want_d[k]).abs() / want_d[k].abs().max(1e-3);
            worst_f = worst_f.max(ef);
            worst_d = worst_d.max(ed);
            assert!(
                ef < 1e-3,
                "{name} at {s} rad/s, mode {}: {} vs ROSS {}",
                k + 1,
                m.frequency_rad_s,
                want_f[k]
            );
            assert!(
                ed < 0.03,
                "{name} at {s} rad/s, mode {}: log dec {} vs ROSS {}",
                k + 1,
                m.log_dec,
                want_d[k]
            );
        }
    }
    println!(
        "{name}: worst relative difference to ROSS: frequency {worst_f:.2e}, log dec {worst_d:.2e}"
    );
    (worst_f, worst_d)
}

#[test]
fn a_uniform_ross_rotor_has_ross_modes() {
    compare("uniform");
}

#[test]
fn a_stepped_hollow_layered_ross_rotor_with_tables_has_ross_modes() {
    compare("stepped_hollow");
}

#[test]
fn export_then_import_gives_the_same_rotor() {
    let file = ModelFile::from_path(&data("stepped_hollow.toml")).unwrap();
    let text = rotorcrack::model::ross::to_toml(&file).unwrap();
    let again = ModelFile::from_toml(&text).unwrap();
    let (a, b) = (file.build().unwrap(), again.build().unwrap());
    for speed in [0.0, 700.0] {
        let (ma, mb) = (
            analyse(&a, speed, 8, Solver::Krylov).unwrap(),
            analyse(&b, speed, 8, Solver::Krylov).unwrap(),
        );
        for (x, y) in ma.modes.iter().zip(&mb.modes) {
            // the exported staircase of a cone is re-imported as cones of its steps: a small
            // change of the discretisation, nothing else
            assert!(
                (x.frequency_rad_s - y.frequency_rad_s).abs() < 1e-4 * x.frequency_rad_s,
                "{speed}: {} vs {}",
                x.frequency_rad_s,
                y.frequency_rad_s
            );
        }
    }
}

#[test]
fn elements_rotorcrack_cannot_represent_are_refused_by_name() {
    let base = std::fs::read_to_string(data("uniform.toml")).unwrap();
    for (extra, needle) in [
        (
            "\n[\"PointMass_Mass 0\"]\nn = 3\nm = 2.0\ntag = \"Mass 0\"\n",
            "PointMass",
        ),
        (
            "\n[\"MagneticBearingElement_AMB\"]\nn = 3\nkxx = 1.0\ncxx = 0.0\n",
            "MagneticBearingElement",
        ),
    ] {
        let e = ModelFile::from_toml(&format!("{base}{extra}"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{needle}: {e}");
    }
    let damped = base.replacen("alpha = 0.0", "alpha = 3.0", 1);
    let e = ModelFile::from_toml(&damped).unwrap_err().to_string();
    assert!(e.contains("alpha") && e.contains("Rayleigh"), "{e}");
    let linked = base.replacen(
        "scale_factor = 1\ntag = \"Bearing 0\"",
        "scale_factor = 1\nn_link = 11\ntag = \"Bearing 0\"",
        1,
    );
    assert_ne!(linked, base, "the bearing table to edit was not found");
    let e = ModelFile::from_toml(&linked).unwrap_err().to_string();
    assert!(e.contains("n_link"), "{e}");
    // a model file that is neither rotorcrack's nor ROSS's keeps rotorcrack's parse error
    let e = ModelFile::from_toml("[shaft]\nlength = 1.0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field"), "{e}");
}

#[test]
fn materials_keep_their_shear_modulus_as_given() {
    // ROSS stores E and G: mass-only layers carry E = G (ν = −0.5) or E > 3G (ν > 0.5); such a
    // file is valid and is read with G as given, not refused
    let base = std::fs::read_to_string(data("uniform.toml")).unwrap();
    let odd = base
        .replacen("G_s = 79400000000.0", "G_s = 205000000000.0", 1)
        .replacen("G_s = 79400000000.0", "G_s = 51250000000.0", 1);
    assert_ne!(odd, base);
    let file = ModelFile::from_toml(&odd).unwrap();
    let gs: Vec<f64> = file
        .materials
        .values()
        .filter_map(|m| m.shear_modulus_pa)
        .collect();
    assert!(gs.contains(&205e9) && gs.contains(&51.25e9), "{gs:?}");
    let rotor = file.build().unwrap();
    let modes = analyse(&rotor, 0.0, 4, Solver::Krylov).unwrap();
    assert!(modes.modes.iter().all(|m| m.frequency_rad_s.is_finite()));
    // a model file's own poisson_ratio stays checked against (−1, 0.5)
    let e = ModelFile::from_toml(
        "[shaft]\nlength_m = 1.0\ndiameter_m = 0.05\nelements = 4\n[material]\n\
         kind = \"homogeneous\"\nyoungs_modulus_pa = 2e11\npoisson_ratio = 0.7\ndensity_kg_m3 = 7800.0\n",
    )
    .unwrap()
    .build()
    .unwrap_err()
    .to_string();
    assert!(e.contains("poisson_ratio"), "{e}");
}
