//! The shipped model and measurement files, mutated as the fuzz of the faces does
//! (`tests/common/mutate.rs`: numbers to extremes, keys removed, types changed, array entries
//! dropped or repeated), driven by the fuzzer's bytes; then modal, Campbell, unbalance, a short
//! simulation and an identification in process. Each must return a result or an error: a
//! panic or an abort is a crash, a hang is caught by libFuzzer's `-timeout`.
#![no_main]

#[allow(dead_code)]
#[path = "../../tests/common/mutate.rs"]
mod mutate;

use libfuzzer_sys::fuzz_target;
use rotorcrack::analysis::campbell::{self, CampbellOptions};
use rotorcrack::analysis::identify::{self, IdentifyOptions, Measurements};
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::analysis::transient::simulation::{self, TransientOptions};
use rotorcrack::analysis::transient::{InitialState, SimulationOptions};
use rotorcrack::analysis::unbalance::{self, UnbalanceOptions};
use rotorcrack::model::file::ModelFile;

const SOURCES: [(&str, &str); 3] = [
    (
        rotorcrack::model::load::DEFAULT_MODEL_TOML,
        include_str!("../../examples/measurements/offset_disk_two_cracks.json"),
    ),
    (
        include_str!("../../examples/models/paper_rotor_offset_disk.toml"),
        include_str!("../../examples/measurements/offset_disk_two_cracks.json"),
    ),
    (
        include_str!("../../examples/models/stepped_compressor.toml"),
        include_str!("../../examples/measurements/stepped_compressor_crack.json"),
    ),
];

fn word(bytes: &[u8]) -> usize {
    bytes
        .iter()
        .fold(0usize, |a, &b| a.wrapping_mul(257).wrapping_add(b as usize))
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 3 {
        return;
    }
    let (model_text, measured_text) = SOURCES[data[0] as usize % SOURCES.len()];
    let face = data[1] % 5;
    let on_measurement = face == 4 && data[2] % 2 == 1;
    let mut model: toml::Value = toml::from_str(model_text).expect("shipped model");
    let mut measured = mutate::from_json(measured_text);
    // each 9 bytes make one mutation (at most three)
    for chunk in data[3..].chunks(9).take(3) {
        if chunk.len() < 9 {
            break;
        }
        let m = mutate::Mutation::from_numbers(
            chunk[0],
            word(&chunk[1..5]),
            word(&chunk[5..9]),
            chunk[8] % 2 == 1,
        );
        mutate::apply(if on_measurement { &mut measured } else { &mut model }, m);
    }
    let Ok(file) = ModelFile::from_toml(&mutate::to_text(&model, false)) else {
        return;
    };
    let Ok(rotor) = file.build() else { return };
    match face {
        0 => {
            let _ = analyse(&rotor, 0.0, 4, Solver::Krylov);
        }
        1 => {
            let options = CampbellOptions {
                speeds_rad_s: vec![0.0, 200.0, 400.0, 600.0],
                modes: 4,
                ..Default::default()
            };
            let _ = campbell::run(&rotor, &options);
        }
        2 => {
            let speeds = (0..16).map(|i| 50.0 + 40.0 * i as f64).collect();
            let options = UnbalanceOptions::at_reference_node(&rotor, speeds, 1e-4, 0.0);
            let _ = unbalance::run(&rotor, &options);
        }
        3 => {
            let options = TransientOptions {
                simulation: SimulationOptions {
                    gravity: true,
                    initial: InitialState::Static,
                    initial_speed_rad_s: 314.0,
                    ..Default::default()
                },
                final_speed_rad_s: 314.0,
                duration_s: 0.02,
                step_s: 1e-4,
                sample_every: 10,
                impulse: None,
            };
            let _ = simulation::run(&rotor, &options);
        }
        _ => {
            let Ok(m) = Measurements::from_json(&mutate::to_text(&measured, true)) else {
                return;
            };
            let _ = identify::run(&rotor, &m, &IdentifyOptions::default());
        }
    }
});
