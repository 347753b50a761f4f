//! A mutation fuzz of model files through the FMU (issue 33): the shipped model files with one
//! to three changes each (`tests/common/mutate.rs` of the main crate) given as `model_file`,
//! then initialisation and 20 steps of 1 ms. Every call must return within the bound: a model
//! that cannot be built is refused with fmi2Error and a logged message at initialisation;
//! one that builds steps with finite outputs (or refuses a step with a message). Never a hang,
//! never a panic across the C boundary.
//!
//! `ROTORCRACK_FUZZ_CASES=N` runs N cases (default 300) and prints the classes of outcome.

#[allow(dead_code)]
#[path = "../../tests/common/mutate.rs"]
mod mutate;

use std::collections::BTreeMap;
use std::ffi::CString;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use rotorcrack_fmu::ffi::*;
use rotorcrack_fmu::variables::vr;

use crate::calling_sequence::{ERROR, LOG, OK, callbacks, instantiate};

/// What a case may take (a normal one takes 1–50 ms).
const BOUND: Duration = Duration::from_secs(10);

const SOURCES: [(&str, &str); 3] = [
    ("paper", include_str!("../../src/model/paper_rotor.toml")),
    (
        "offset_disk",
        include_str!("../../examples/models/paper_rotor_offset_disk.toml"),
    ),
    (
        "compressor",
        include_str!("../../examples/models/stepped_compressor.toml"),
    ),
];

/// Runs one model file through the FMU; the outcome's class, or a failure.
fn run(path: &std::path::Path) -> Result<&'static str, String> {
    let callbacks = callbacks();
    let name = CString::new(path.to_str().expect("utf-8 temp path")).expect("no NUL");
    let c = instantiate(&callbacks);
    let logged = || LOG.with(|l| l.borrow().join(" | "));
    // SAFETY: a live instance, valid arrays and strings; freed once at the end
    unsafe {
        let speed = 300.0;
        if fmi2SetString(c, [vr::MODEL_FILE].as_ptr(), 1, [name.as_ptr()].as_ptr()) != OK
            || fmi2SetReal(c, [vr::SPEED].as_ptr(), 1, &speed) != OK
            || fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) != OK
            || fmi2EnterInitializationMode(c) != OK
        {
            fmi2FreeInstance(c);
            return Err(format!("refused before initialisation: {}", logged()));
        }
        let outcome = match fmi2ExitInitializationMode(c) {
            OK => {
                let mut outcome = Ok("stepped");
                for k in 0..20 {
                    match fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1) {
                        OK => {}
                        ERROR if !logged().is_empty() => {
                            outcome = Ok("step refused");
                            break;
                        }
                        s => {
                            outcome = Err(format!("doStep {k}: status {s}: {}", logged()));
                            break;
                        }
                    }
                }
                if outcome == Ok("stepped") {
                    let mut v = [f64::NAN; 3];
                    let refs = [vr::DISK_V, vr::BEARING1_FV, vr::ANGLE];
                    if fmi2GetReal(c, refs.as_ptr(), 3, v.as_mut_ptr()) != OK
                        || !v.iter().all(|x| x.is_finite())
                    {
                        outcome = Err(format!("outputs {v:?}: {}", logged()));
                    }
                }
                outcome
            }
            ERROR if !logged().is_empty() => Ok("refused at initialisation"),
            s => Err(format!(
                "exitInitializationMode: status {s}, log {}",
                logged()
            )),
        };
        fmi2FreeInstance(c);
        outcome
    }
}

#[test]
fn mutated_model_files_are_refused_or_stepped_within_the_bound() {
    let cases: u32 = std::env::var("ROTORCRACK_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let seed = std::env::var("ROTORCRACK_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(33);
    let mut runner = TestRunner::new(Config {
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    });
    let strategy = (
        0..SOURCES.len(),
        proptest::collection::vec(
            (any::<u8>(), any::<usize>(), any::<usize>(), any::<bool>()),
            1..=3,
        ),
    );
    let dir = std::env::temp_dir().join(format!("rotorcrack-fmu-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut tally: BTreeMap<&str, usize> = BTreeMap::new();
    let mut failures = Vec::new();
    let started = Instant::now();
    for case in 0..cases {
        let (source, numbers) = strategy.new_tree(&mut runner).expect("a case").current();
        let (name, text) = SOURCES[source];
        let mut doc: toml::Value = toml::from_str(text).expect("shipped model");
        let changes: Vec<String> = numbers
            .iter()
            .filter_map(|&(k, a, b, f)| {
                mutate::apply(&mut doc, mutate::Mutation::from_numbers(k, a, b, f))
            })
            .collect();
        let path = dir.join(format!("case{case}.toml"));
        std::fs::write(&path, mutate::to_text(&doc, false)).expect("write");
        let (send, receive) = mpsc::channel();
        let worker_path = path.clone();
        // a thread per case, so that a hang is seen as one (the thread is then left behind)
        std::thread::spawn(move || {
            let outcome = std::panic::catch_unwind(|| run(&worker_path))
                .unwrap_or_else(|_| Err("panicked".into()));
            let _ = send.send(outcome);
        });
        let what = format!("{name}: {}", changes.join(", "));
        match receive.recv_timeout(BOUND) {
            Ok(Ok(class)) => *tally.entry(class).or_default() += 1,
            Ok(Err(e)) => failures.push(format!("{what}\n    {e:.400}")),
            Err(_) => failures.push(format!("{what}\n    no answer within {BOUND:?}")),
        }
        let _ = std::fs::remove_file(&path);
    }
    let _ = std::fs::remove_dir_all(&dir);
    if cases > 300 {
        println!(
            "{cases} cases in {:.1} s: {tally:?}",
            started.elapsed().as_secs_f64()
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
