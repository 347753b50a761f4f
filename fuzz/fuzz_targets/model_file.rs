//! Any byte string as a model file (TOML, and JSON when it parses as such): reading, validating
//! and building the rotor, then a modal analysis of what builds, must end in a result or an
//! error, never a panic or an abort.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotorcrack::model::file::ModelFile;
use rotorcrack::analysis::modal::{Solver, analyse};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for file in [ModelFile::from_toml(text), ModelFile::from_json(text)] {
        let Ok(file) = file else { continue };
        // meshes between 20 000 and 10⁸ elements are accepted and allocate up to gigabytes,
        // beyond the fuzzer's memory limit (tests/model_file.rs builds 200 000); larger ones
        // are refused before allocation, which is exercised here
        if file
            .shaft
            .elements
            .is_some_and(|e| (20_000..100_000_000).contains(&e))
        {
            continue;
        }
        let Ok(rotor) = file.build() else { continue };
        // keep each execution short: large meshes are exercised by the tests and the bench
        if rotor.dof_count() <= 2_000 {
            let _ = analyse(&rotor, 0.0, 4, Solver::Krylov);
            let _ = analyse(&rotor, 300.0, 2, Solver::Krylov);
        }
    }
});
