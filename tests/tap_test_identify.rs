//! The tap test as a user runs it: `simulate --tap` → `spectrum` → `identify`, on seeded cracks;
//! the spectrum of a run at speed, whose peaks are orders of the running speed, which
//! `identify` refuses; and the impulse itself checked by the momentum it must deliver.

use std::path::{Path, PathBuf};
use std::process::Command;

use rotorcrack::analysis::transient::{InitialState, SimulationOptions, Simulator};
use rotorcrack::element::bearing::Bearing;
use rotorcrack::model::definition::EndCondition;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rotorcrack"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorcrack-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Tap, spectrum, identify; returns the identification's JSON and the spectrum's.
fn tap_to_crack(dir: &Path, crack: &str, tap: &[&str]) -> (serde_json::Value, serde_json::Value) {
    let csv = dir.join("tap.csv");
    let spectrum = dir.join("tap_spectrum.json");
    let mut args = vec!["simulate", "--tap", "--crack", crack, "--quiet"];
    args.extend_from_slice(tap);
    args.extend_from_slice(&["--csv", s(&csv)]);
    ok(&args);
    let text = ok(&["spectrum", s(&csv), "--json"]);
    std::fs::write(&spectrum, &text).unwrap();
    let id = ok(&["identify", "--measured", s(&spectrum), "--json"]);
    (
        serde_json::from_str(&id).unwrap(),
        serde_json::from_str(&text).unwrap(),
    )
}

/// Frequencies [Hz] of every peak of every sensor of a `spectrum --json` document.
fn peak_frequencies(spectrum: &serde_json::Value) -> Vec<f64> {
    spectrum["sensors"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|sensor| sensor["peaks"].as_array().unwrap().iter())
        .map(|p| p["frequency_hz"].as_f64().unwrap())
        .collect()
}

/// Position [fraction of L] and depth of the best fit's first crack.
fn crack_of(id: &serde_json::Value) -> (f64, f64) {
    let c = &id["cracks"][0];
    (
        c["position"].as_f64().unwrap(),
        c["depth_ratio"].as_f64().unwrap(),
    )
}

/// The README's walk: struck at the disk (midspan, a node of the second bending mode, which
/// the record therefore lacks: the peaks are paired with the model's modes by frequency, not
/// by count), a crack 0.5 R deep at 0.35 L, fully open (θ = 180°). The embedded rotor is
/// symmetric, so 0.35 L and 0.65 L fit equally. The tap at rest is propagated exactly, so the
/// peaks are the model's frequencies: measured 0.3500 L, α/R 0.5000 (with Newmark at the
/// tap's old 2e-5 s step, whose period error is 1.6e-4 at 350 Hz, it was 0.347 L, α/R 0.507).
#[test]
fn a_tap_at_the_disk_finds_the_crack() {
    let dir = scratch("tap-disk");
    let (id, spectrum) = tap_to_crack(&dir, "0.35:0.5:180", &[]);
    // the second bending mode (175.6 Hz healthy) is missing from every sensor
    for f in peak_frequencies(&spectrum) {
        assert!(!(160.0..190.0).contains(&f), "{f}");
    }
    let orders = spectrum["sensors"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|x| {
            x["peaks"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|p| p.get("order").is_some())
        });
    assert_eq!(orders.count(), 0, "a tap at rest has no orders");
    let (x, depth) = crack_of(&id);
    let x = x.min(1.0 - x);
    assert!((x - 0.35).abs() < 2e-3, "position {x}");
    assert!((depth - 0.5).abs() < 2e-3, "depth {depth}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Struck off the disk (0.2 L), so that the antisymmetric modes ring too (nine peaks up to
/// 1.4 kHz); another crack. Measured: 0.2200 L, α/R 0.3500.
#[test]
fn a_tap_off_the_disk_rings_more_modes_and_finds_another_crack() {
    let dir = scratch("tap-off");
    let (id, spectrum) = tap_to_crack(
        &dir,
        "0.22:0.35:180",
        &["--tap-position", "0.2", "--tap-impulse-n-s", "0.2"],
    );
    let seen_second = peak_frequencies(&spectrum)
        .iter()
        .any(|f| (160.0..190.0).contains(f));
    assert!(seen_second, "{spectrum}");
    let (x, depth) = crack_of(&id);
    let x = x.min(1.0 - x);
    assert!((x - 0.22).abs() < 2e-3, "position {x}");
    assert!((depth - 0.35).abs() < 2e-3, "depth {depth}");
    std::fs::remove_dir_all(&dir).ok();
}

/// At constant speed the response is forced: 1X from the unbalance, 2X and 3X from the
/// breathing crack. The spectrum labels them as orders; `identify` refuses a spectrum with
/// nothing else (it used to fit them as resonances and report a 0.95 R crack).
#[test]
fn a_run_at_speed_shows_orders_and_identify_refuses_them() {
    let dir = scratch("orders");
    let csv = dir.join("run.csv");
    ok(&[
        "simulate",
        "--crack",
        "0.35:0.5:0",
        "--speed-rpm",
        "3000",
        "--damping-ratio",
        "0.05",
        "--duration",
        "2",
        "--quiet",
        "--csv",
        s(&csv),
    ]);
    let v: serde_json::Value = serde_json::from_str(&ok(&[
        "spectrum",
        s(&csv),
        "--json",
        "--min-relative",
        "1e-3",
        "--columns",
        "disk1_v_m",
    ]))
    .unwrap();
    assert!((v["speed_rpm"].as_f64().unwrap() - 3000.0).abs() < 1e-9);
    let peaks = v["sensors"][0]["peaks"].as_array().unwrap();
    for n in 1..=3u64 {
        let p = peaks
            .iter()
            .find(|p| p["order"].as_u64() == Some(n))
            .unwrap_or_else(|| panic!("no order {n} in {peaks:?}"));
        let f = p["frequency_hz"].as_f64().unwrap();
        assert!((f - 50.0 * n as f64).abs() < 0.05, "{n}X at {f}");
    }
    // only the orders: identify refuses with the reason
    let mut orders_only = v.clone();
    orders_only["sensors"][0]["peaks"] = serde_json::Value::Array(
        peaks
            .iter()
            .filter(|p| p.get("order").is_some())
            .cloned()
            .collect(),
    );
    let path = dir.join("orders.json");
    std::fs::write(&path, orders_only.to_string()).unwrap();
    let out = run(&["identify", "--measured", s(&path)]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot read measurement file") && err.contains("orders of the running speed"),
        "{err}"
    );
    // the sensor selection leaves the speed, angle and crack opening out
    let all: serde_json::Value =
        serde_json::from_str(&ok(&["spectrum", s(&csv), "--json"])).unwrap();
    let names: Vec<&str> = all["sensors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"disk1_v_m") && names.contains(&"bearing2_force_w_n"));
    for skipped in ["speed_rad_s", "angle_rad", "crack1_opening"] {
        assert!(!names.contains(&skipped), "{names:?}");
    }
    let bad = run(&["spectrum", s(&csv), "--columns", "nonesuch"]);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("the file's columns are"));
    std::fs::remove_dir_all(&dir).ok();
}

/// An ideal impulse J on a free rotor (no bearings, no gravity) gives it momentum J along
/// each axis, to round-off: Σ M q̇ over the translations equals J (momentum balance).
#[test]
fn an_impulse_delivers_its_momentum() {
    let mut def = crate::common::beam(1.0, 0.05, 12, [EndCondition::Free; 2]);
    def.disks = vec![(0.4, crate::common::disk(5.0, 0.06, 0.04))];
    def.bearings = Vec::<(f64, Bearing)>::new();
    let rotor = crate::common::build(def);
    let mut sim = Simulator::new(
        &rotor,
        SimulationOptions {
            gravity: false,
            initial: InitialState::Rest,
            ..SimulationOptions::default()
        },
    )
    .unwrap();
    let j = [0.7, -0.3];
    sim.apply_impulse(3, j).unwrap();
    let n = rotor.dof_count();
    let mut mv = vec![0.0; n];
    rotor
        .mass_band()
        .mul_add(1.0, &sim.state().velocity, &mut mv);
    let mut p = [0.0; 2];
    for (r, &g) in rotor.free_dofs.iter().enumerate() {
        if g % 4 < 2 {
            p[g % 4] += mv[r];
        }
    }
    assert!(
        (p[0] - j[0]).abs() < 1e-12 && (p[1] - j[1]).abs() < 1e-12,
        "{p:?}"
    );
    assert!(sim.state().displacement.iter().all(|&u| u == 0.0));
    assert!(sim.apply_impulse(99, j).is_err());
    assert!(sim.apply_impulse(3, [f64::NAN, 0.0]).is_err());
}

/// The exact propagation of a tap (matrix exponential) against Newmark's average acceleration
/// stepped here with the same half-sine pulse (ideal impulses at the step ends, each step's
/// momentum split between its two ends): a cracked rotor at rest under gravity with Rayleigh
/// damping. Newmark converges to it at second order: the largest difference of the disk's v
/// over 50 ms falls four-fold as the step halves. Measured: 1.09e-9 m and 2.73e-10 m at
/// h = 2e-5 s and 1e-5 s (ratio 4.00) of a 5.6e-6 m swing. (All of a step's momentum at its
/// start is first order: 1.7e-8 and 8.4e-9 m.)
#[test]
fn the_exact_tap_is_what_newmark_converges_to() {
    use rotorcrack::analysis::transient::{self, Impulse, Propagation, TransientOptions};
    let file = rotorcrack::model::file::ModelFile::default_model();
    let mut def = file.definition().unwrap();
    def.cracks
        .push(rotorcrack::model::definition::CrackDefinition {
            position_m: 0.35 * def.length_m,
            depth_ratio: 0.5,
            orientation_rad: std::f64::consts::PI,
        });
    let rotor = rotorcrack::model::rotor::Rotor::new(def).unwrap();
    let simulation = SimulationOptions {
        gravity: true,
        damping_ratio: 0.01,
        initial: InitialState::Static,
        ..SimulationOptions::default()
    };
    let (node, j, tau) = (5, [0.1, 0.05], 1e-3);
    let (duration, interval) = (0.05, 1e-4);
    let exact = transient::run(
        &rotor,
        &TransientOptions {
            simulation: simulation.clone(),
            final_speed_rad_s: 0.0,
            duration_s: duration,
            step_s: interval,
            sample_every: 1,
            impulse: Some(Impulse {
                node,
                impulse_n_s: j,
                duration_s: tau,
            }),
        },
    )
    .unwrap();
    assert_eq!(exact.method, Propagation::MatrixExponential);
    let v_exact: Vec<f64> = exact
        .samples
        .iter()
        .map(|o| o.probe_displacement_m[0])
        .collect();
    let newmark = |h: f64| -> f64 {
        let mut sim = Simulator::new(&rotor, simulation.clone()).unwrap();
        let per = (interval / h).round() as usize;
        let cos = |t: f64| (std::f64::consts::PI * t.clamp(0.0, tau) / tau).cos();
        let mut worst: f64 = 0.0;
        for k in 0..(duration / h).round() as usize {
            // half of each step's momentum at either end of the step
            let part = |k: f64| 0.5 * (cos(k * h) - cos((k + 1.0) * h));
            let share = 0.5 * (part(k as f64) + if k > 0 { part(k as f64 - 1.0) } else { 0.0 });
            if share != 0.0 {
                sim.apply_impulse(node, j.map(|x| x * share)).unwrap();
            }
            sim.step(
                h,
                rotorcrack::analysis::transient::SpeedSegment::constant(0.0),
                [0.0; 2],
            )
            .unwrap();
            if (k + 1) % per == 0 {
                let v = sim.outputs().probe_displacement_m[0];
                worst = worst.max((v - v_exact[(k + 1) / per]).abs());
            }
        }
        worst
    };
    let (coarse, fine) = (newmark(2e-5), newmark(1e-5));
    let swing = v_exact.iter().fold(f64::MIN, |a, &b| a.max(b))
        - v_exact.iter().fold(f64::MAX, |a, &b| a.min(b));
    println!(
        "exact vs Newmark: {coarse:.2e} m, {fine:.2e} m (ratio {:.2}) of a {swing:.2e} m swing",
        coarse / fine
    );
    assert!(coarse < 1e-3 * swing, "{coarse} of {swing}");
    assert!((3.0..5.0).contains(&(coarse / fine)), "{coarse} {fine}");
}
