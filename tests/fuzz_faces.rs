//! A mutation fuzz of the command line with a time bound (issue 33): the shipped model files
//! and measurement files with one to three changes each (numbers to extremes, keys removed,
//! types changed, array entries dropped or repeated; `common::mutate`), run through modal,
//! campbell, unbalance, simulate and identify as separate processes. Every case must end
//! within the bound, either with exit 0 and finite results (a frequency above 1 MHz only
//! with a warning) or with exit 1 and a one-line `error:` message. No panic, no signal, no
//! hang.
//!
//! The test command runs a few dozen cases; `ROTORCRACK_FUZZ_CASES=N` runs N and prints the
//! classes of outcome (docs/validation.md quotes such a run):
//! `ROTORCRACK_FUZZ_CASES=3000 cargo nextest run --release --test suite fuzz_faces --no-capture`.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, TestRunner};
use toml::Value;

use crate::common::mutate::{self, Mutation};

/// What a case may take before it counts as a hang (the bound); a normal case takes
/// 5 ms to 3 s.
const BOUND: Duration = Duration::from_secs(10);
/// An identification is hundreds of eigen-solves: 9 s on two threads for the 16 frequencies
/// of the offset-disk rotor at 1.5 rpm, where the whirl pairs are nearly double and the
/// Arnoldi iteration needs 3–4× the work it needs at 3000 rpm (18 s on the one thread a case
/// gets here).
const IDENTIFY_BOUND: Duration = Duration::from_secs(40);

struct Source {
    name: &'static str,
    model: &'static str,
    measured: &'static str,
}

const SOURCES: [Source; 3] = [
    Source {
        name: "paper",
        model: rotorcrack::model::load::DEFAULT_MODEL_TOML,
        measured: include_str!("../examples/measurements/offset_disk_two_cracks.json"),
    },
    Source {
        name: "offset_disk",
        model: include_str!("../examples/models/paper_rotor_offset_disk.toml"),
        measured: include_str!("../examples/measurements/offset_disk_two_cracks.json"),
    },
    Source {
        name: "compressor",
        model: include_str!("../examples/models/stepped_compressor.toml"),
        measured: include_str!("../examples/measurements/stepped_compressor_crack.json"),
    },
];

const FACES: [&str; 5] = ["modal", "campbell", "unbalance", "simulate", "identify"];

fn args(face: &str, model: &Path, measured: &Path) -> Vec<String> {
    let m = model.display().to_string();
    let words: Vec<&str> = match face {
        "modal" => vec!["modal", &m, "--modes", "4", "--json"],
        "campbell" => vec![
            "campbell",
            &m,
            "--speeds-rpm",
            "0:6000:4",
            "--modes",
            "4",
            "--json",
        ],
        "unbalance" => vec!["unbalance", &m, "--speeds-rpm", "500:6000:16", "--json"],
        "simulate" => vec![
            "simulate",
            &m,
            "--duration",
            "0.02",
            "--speed-rpm",
            "3000",
            "--quiet",
            "--json",
        ],
        _ => {
            return vec![
                "identify".into(),
                m,
                "--measured".into(),
                measured.display().to_string(),
                "--quiet".into(),
                "--json".into(),
            ];
        }
    };
    words.into_iter().map(String::from).collect()
}

/// How a case ended. The first three are allowed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    Finite,
    FiniteWithWarning,
    Error,
    Timeout,
    Panic,
    Signal,
    NonFinite,
    AbsurdWithoutWarning,
    BadMessage,
    OtherExit,
}

fn allowed(o: Outcome) -> bool {
    matches!(
        o,
        Outcome::Finite | Outcome::FiniteWithWarning | Outcome::Error
    )
}

/// A NaN or infinity, which serde_json writes as `null`, or a frequency above 1 MHz, anywhere
/// in the document. An absent optional value is `null` too, so a `null` counts only among the
/// numbers of an array named with a unit (`…_hz`, `…_m`, …) or as a mode's frequency or
/// decrement.
fn scan(v: &serde_json::Value, key: &str, in_array: bool, nulls: &mut bool, absurd: &mut bool) {
    const UNITS: [&str; 9] = [
        "_hz", "_rad_s", "_rpm", "_m", "_deg", "_s", "_n", "_rad", "_kg",
    ];
    let has_unit = UNITS.iter().any(|u| key.ends_with(u));
    match v {
        serde_json::Value::Null
            if (in_array && has_unit)
                || matches!(key, "frequency_hz" | "frequency_rad_s" | "log_dec") =>
        {
            *nulls = true
        }
        serde_json::Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if !x.is_finite() {
                *nulls = true;
            }
            if key.ends_with("_hz") && x.abs() > 1e6 {
                *absurd = true;
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| scan(x, key, true, nulls, absurd)),
        serde_json::Value::Object(o) => {
            o.iter().for_each(|(k, x)| scan(x, k, false, nulls, absurd))
        }
        _ => {}
    }
}

fn run(args: &[String]) -> (Outcome, String) {
    let bound = if args[0] == "identify" {
        IDENTIFY_BOUND
    } else {
        BOUND
    };
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotorcrack"))
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    // read both pipes on threads so that a large output cannot block the child
    let mut out_pipe = child.stdout.take().expect("piped");
    let mut err_pipe = child.stderr.take().expect("piped");
    let out_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out_pipe.read_to_string(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err_pipe.read_to_string(&mut s);
        s
    });
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break Some(status);
        }
        if start.elapsed() > bound {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let stdout = out_reader.join().unwrap_or_default();
    let stderr = err_reader.join().unwrap_or_default();
    let Some(status) = status else {
        return (Outcome::Timeout, format!("> {} s", bound.as_secs()));
    };
    if stderr.contains("panicked") || status.code() == Some(101) {
        return (Outcome::Panic, stderr);
    }
    match status.code() {
        None => (Outcome::Signal, format!("{status}: {stderr}")),
        Some(0) => {
            let Ok(doc) = serde_json::from_str::<serde_json::Value>(&stdout) else {
                return (
                    Outcome::NonFinite,
                    format!("unreadable output: {stdout:.200}"),
                );
            };
            let (mut nulls, mut absurd) = (false, false);
            scan(&doc, "", false, &mut nulls, &mut absurd);
            let warned = stderr.contains("warning:")
                || doc
                    .get("warnings")
                    .and_then(|w| w.as_array())
                    .is_some_and(|w| !w.is_empty());
            if nulls {
                (Outcome::NonFinite, stdout.chars().take(300).collect())
            } else if absurd && !warned {
                (
                    Outcome::AbsurdWithoutWarning,
                    stdout.chars().take(300).collect(),
                )
            } else if warned {
                (Outcome::FiniteWithWarning, stderr)
            } else {
                (Outcome::Finite, String::new())
            }
        }
        Some(1) => {
            let message = stderr.trim();
            // one message that says what is wrong: starts with `error:`, no debug dump
            if message.starts_with("error:") || message.contains("\nerror:") {
                if message.len() < 2000 {
                    (Outcome::Error, message.lines().last().unwrap_or("").into())
                } else {
                    (Outcome::BadMessage, format!("{} bytes", message.len()))
                }
            } else {
                (Outcome::BadMessage, message.into())
            }
        }
        Some(_) => (Outcome::OtherExit, format!("{status}: {stderr}")),
    }
}

fn mutation() -> impl Strategy<Value = Mutation> {
    (any::<u8>(), any::<usize>(), any::<usize>(), any::<bool>())
        .prop_map(|(kind, a, b, flag)| Mutation::from_numbers(kind, a, b, flag))
}

#[derive(Clone, Debug)]
struct Case {
    source: usize,
    face: usize,
    /// mutate the measurement file instead of the model (identify only)
    measured: bool,
    mutations: Vec<Mutation>,
}

fn case() -> impl Strategy<Value = Case> {
    (
        0..SOURCES.len(),
        0..FACES.len(),
        any::<bool>(),
        proptest::collection::vec(mutation(), 1..=3),
    )
        .prop_map(|(source, face, measured, mutations)| Case {
            source,
            face,
            measured: measured && FACES[face] == "identify",
            mutations,
        })
}

struct Tally {
    counts: BTreeMap<(Outcome, &'static str), usize>,
    failures: Vec<String>,
    examples: BTreeMap<String, usize>,
    slowest: (Duration, String),
    total: Duration,
}

fn one(c: &Case, dir: &Path, tally: &Mutex<Tally>) -> Result<(), TestCaseError> {
    let source = &SOURCES[c.source];
    let mut model: Value = toml::from_str(source.model).expect("shipped model");
    let mut measured = mutate::from_json(source.measured);
    let target = if c.measured {
        &mut measured
    } else {
        &mut model
    };
    let changes: Vec<String> = c
        .mutations
        .iter()
        .filter_map(|&m| mutate::apply(target, m))
        .collect();
    let tag = format!("{:?}-{:x}", std::thread::current().id(), rand_tag());
    let model_path = dir.join(format!("{tag}.toml"));
    let measured_path = dir.join(format!("{tag}.json"));
    std::fs::write(&model_path, mutate::to_text(&model, false)).expect("write");
    std::fs::write(&measured_path, mutate::to_text(&measured, true)).expect("write");
    let face = FACES[c.face];
    let start = Instant::now();
    let (outcome, detail) = run(&args(face, &model_path, &measured_path));
    let took = start.elapsed();
    let _ = std::fs::remove_file(&model_path);
    let _ = std::fs::remove_file(&measured_path);
    let what = format!(
        "{face} on {} ({}): {}",
        source.name,
        if c.measured { "measurement" } else { "model" },
        changes.join(", ")
    );
    let mut t = tally.lock().expect("tally");
    *t.counts.entry((outcome, face)).or_default() += 1;
    t.total += took;
    if took > t.slowest.0 {
        t.slowest = (took, what.clone());
    }
    if outcome == Outcome::Error {
        // the first words of each kind of message, to see what the errors say
        let key: String = detail.chars().take(70).collect();
        *t.examples.entry(key).or_default() += 1;
    }
    if !allowed(outcome) {
        let line = format!("{outcome:?} in {took:.2?}: {what}\n    {detail:.400}");
        t.failures.push(line.clone());
        return Err(TestCaseError::fail(line));
    }
    Ok(())
}

fn rand_tag() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

#[test]
fn mutated_models_and_measurements_end_within_the_bound_with_a_result_or_a_message() {
    let cases: u32 = std::env::var("ROTORCRACK_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(48);
    let long_run = cases > 48;
    let dir = std::env::temp_dir().join(format!("rotorcrack-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let tally = Mutex::new(Tally {
        counts: BTreeMap::new(),
        failures: Vec::new(),
        examples: BTreeMap::new(),
        slowest: (Duration::ZERO, String::new()),
        total: Duration::ZERO,
    });
    let config = Config {
        cases,
        // a long run goes on after a failure to count them all; the short one shrinks it
        max_shrink_iters: if long_run { 0 } else { 64 },
        failure_persistence: None,
        // reproducible by default; ROTORCRACK_FUZZ_SEED=n explores other cases
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("ROTORCRACK_FUZZ_SEED")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(33),
        ),
        ..Config::default()
    };
    let started = Instant::now();
    let result = if long_run {
        // every case, counted; a failure does not stop the run
        let mut runner = TestRunner::new(config);
        let strategy = case();
        for _ in 0..cases {
            let value = strategy.new_tree(&mut runner).expect("a case").current();
            let _ = one(&value, &dir, &tally);
        }
        Ok(())
    } else {
        TestRunner::new(config).run(&case(), |c| one(&c, &dir, &tally))
    };
    let _ = std::fs::remove_dir_all(&dir);
    let t = tally.into_inner().expect("tally");
    if long_run {
        println!(
            "{cases} cases in {:.1} s (sum of case times {:.1} s); slowest {:.2?}: {}",
            started.elapsed().as_secs_f64(),
            t.total.as_secs_f64(),
            t.slowest.0,
            t.slowest.1
        );
        for ((outcome, face), n) in &t.counts {
            println!("{outcome:?} {face}: {n}");
        }
        let mut messages: Vec<_> = t.examples.iter().collect();
        messages.sort_by(|a, b| b.1.cmp(a.1));
        for (m, n) in messages.iter().take(40) {
            println!("{n:>6}  {m}");
        }
        for f in &t.failures {
            println!("FAIL {f}");
        }
    }
    assert!(t.failures.is_empty(), "{}", t.failures.join("\n"));
    result.expect("every case ends within the bound with a result or a message");
}
