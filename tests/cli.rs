//! The command-line interface: exit codes, JSON schema, plots and CSV.

use std::process::Command;

fn rotorcrack(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rotorcrack"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = rotorcrack(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

#[test]
fn modal_json_schema() {
    let v = json(&["modal", "--speed-rpm", "3000", "--modes", "4", "--json"]);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    for m in modes {
        assert!(m["frequency_hz"].as_f64().unwrap() > 0.0);
        assert!(["forward", "backward", "none"].contains(&m["whirl"].as_str().unwrap()));
        assert!(m["log_dec"].is_number());
    }
    assert_eq!(modes[0]["whirl"], "backward");
    assert_eq!(modes[1]["whirl"], "forward");
}

#[test]
fn modal_json_shapes() {
    let v = json(&[
        "modal",
        "--speed-rpm",
        "3000",
        "--modes",
        "2",
        "--json",
        "--shapes",
    ]);
    let shape = v["modes"][0]["shape"].as_array().unwrap();
    assert_eq!(shape.len(), v["nodes"].as_u64().unwrap() as usize);
    // normalised: the largest translation has modulus 1
    let largest = shape
        .iter()
        .flat_map(|n| {
            ["v", "w"].map(|k| n[k][0].as_f64().unwrap().hypot(n[k][1].as_f64().unwrap()))
        })
        .fold(0.0, f64::max);
    assert!((largest - 1.0).abs() < 1e-12, "{largest}");
    assert!(json(&["modal", "--modes", "1", "--json"])["modes"][0]["shape"].is_null());
}

#[test]
fn campbell_json_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("rotorcrack-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, png, svg) = (dir.join("c.csv"), dir.join("c.png"), dir.join("c.svg"));
    let v = json(&[
        "campbell",
        "--speeds-rpm",
        "0:12000:25",
        "--modes",
        "4",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(v["speeds_rpm"].as_array().unwrap().len(), 25);
    assert_eq!(v["modes"][0]["frequency_hz"].as_array().unwrap().len(), 25);
    assert!(v["stability_threshold_rpm"].is_null());
    let crit: Vec<f64> = v["critical_speeds_rpm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    // forward critical speeds of the first two bending pairs of the default rotor lie in the range
    assert_eq!(crit.len(), 2, "{crit:?}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 26);
    assert!(text.starts_with("speed_rpm,mode1_hz"));
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.len() > 10_000 && bytes.starts_with(&[0x89, b'P', b'N', b'G']));
    let out = rotorcrack(&[
        "campbell",
        "--speeds-rpm",
        "0:12000:13",
        "--modes",
        "2",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn errors_exit_non_zero_with_a_message() {
    for args in [
        vec!["modal", "/no/such/file.toml"],
        vec!["campbell", "--speeds-rpm", "100:0:5"],
        vec!["campbell", "--speeds-rpm", "nonsense"],
        vec!["modal", "--speed-rpm", "-5"],
        vec!["modal", "--modes", "0"],
        vec!["campbell", "--plot", "out.gif", "--speeds-rpm", "0:100:2"],
    ] {
        let out = rotorcrack(&args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.starts_with("error"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn material_json_has_profiles() {
    let v = json(&[
        "material",
        "--json",
        "--gradient-indices",
        "0.5,5",
        "--temperature-rises-k",
        "0,600",
    ]);
    assert_eq!(v["profiles"].as_array().unwrap().len(), 4);
    let e = v["profiles"][0]["youngs_modulus_pa"].as_array().unwrap();
    // convention A: ceramic at the axis (168 GPa at 300 K), metal at the surface (207.8 GPa)
    assert!((e[0].as_f64().unwrap() / 1e9 - 168.06).abs() < 0.01);
    assert!((e[e.len() - 1].as_f64().unwrap() / 1e9 - 207.79).abs() < 0.01);
}

#[test]
fn simulate_json_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("rotorcrack-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("s.csv");
    let png = dir.join("s.png");
    let v = json(&[
        "simulate",
        "--duration",
        "0.2",
        "--speed-rpm",
        "2470",
        "--crack",
        "0.35:0.5:0",
        "--damping-ratio",
        "0.02",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(v["steps"], 2000);
    assert_eq!(v["cracks"], 1);
    let h = &v["harmonics_v_m"];
    assert!(h["1x"].as_f64().unwrap() > 0.0 && h["2x"].as_f64().unwrap() > 0.0);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("time_s,speed_rad_s,angle_rad,disk1_v_m"));
    assert!(header.ends_with("crack1_opening"));
    assert_eq!(text.lines().count(), 2002);
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unbalance_json_has_phasors_at_disk_and_bearings() {
    let v = json(&[
        "unbalance",
        "--speeds-rpm",
        "1000:6000:6",
        "--damping-ratio",
        "0.02",
        "--json",
    ]);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 6);
    let names: Vec<&str> = points[0]["stations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["disk1", "bearing1", "bearing2"]);
    // the disk amplitude rises towards the first critical speed (4940 rpm)
    let amp = |i: usize| {
        points[i]["stations"][0]["v"]["amplitude_m"]
            .as_f64()
            .unwrap()
    };
    assert!(amp(3) > amp(0) && amp(4) > amp(3));
    assert!(
        points[0]["stations"][1]["force_v"]["amplitude_n"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

#[test]
fn time_response_commands_refuse_bad_input() {
    for args in [
        vec!["simulate", "--duration", "0"],
        vec!["simulate", "--duration", "0.01", "--step", "-1e-4"],
        vec!["simulate", "--duration", "0.01", "--ramp-rpm", "100"],
        vec!["simulate", "--duration", "0.01", "--crack", "0.5:0.5"],
        vec!["simulate", "--duration", "0.01", "--crack", "1.5:0.5:0"],
        vec!["simulate", "--duration", "0.01", "--crack", "0.5:1.2:0"],
        vec!["simulate", "--duration", "0.01", "--damping-ratio", "2"],
        vec!["unbalance", "--speeds-rpm", "0:100:1"],
        vec!["cosim", "/no/such.fmu", "--stop-time", "1"],
    ] {
        let out = rotorcrack(&args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.starts_with("error"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn spectrum_finds_the_tones_of_a_csv_and_refuses_bad_files() {
    let dir = std::env::temp_dir().join(format!("rotorcrack-spec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("signals.csv");
    let mut text = String::from("time_s,a,b\n");
    for i in 0..4000 {
        let t = i as f64 * 5e-4;
        let w = 2.0 * std::f64::consts::PI;
        text.push_str(&format!(
            "{t},{},{}\n",
            (w * 41.3 * t).cos() + 0.3 * (w * 97.7 * t).sin(),
            0.5 * (w * 41.3 * t + 1.0).cos()
        ));
    }
    std::fs::write(&csv, text).unwrap();
    let v = json(&["spectrum", csv.to_str().unwrap(), "--json"]);
    let a = v["sensors"][0]["peaks"].as_array().unwrap();
    assert_eq!(a.len(), 2);
    let f = |p: &serde_json::Value| p["frequency_hz"].as_f64().unwrap();
    assert!(
        (f(&a[0]) - 41.3).abs() < 1e-3 && (f(&a[1]) - 97.7).abs() < 1e-3,
        "{a:?}"
    );
    assert!(a[0]["std_hz"].as_f64().unwrap() > 0.0);
    let b = v["sensors"][1]["peaks"].as_array().unwrap();
    assert!((b[0]["amplitude"].as_f64().unwrap() - 0.5).abs() < 1e-3);
    for (name, content, needle) in [
        ("short.csv", "t,a\n0,1\n1,2\n", "at least 16"),
        ("word.csv", "t,a\n0,1\n0.1,x\n", "not a number"),
        ("ragged.csv", "t,a\n0,1\n0.1\n", "values"),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, content).unwrap();
        let out = rotorcrack(&["spectrum", p.to_str().unwrap()]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with("error") && err.contains(needle),
            "{name}: {err}"
        );
    }
    let mut uneven = String::from("t,a\n");
    for i in 0..40 {
        let t = i as f64 * 1e-3 + if i == 20 { 3e-4 } else { 0.0 };
        uneven.push_str(&format!("{t},{}\n", (t * 100.0).sin()));
    }
    let p = dir.join("uneven.csv");
    std::fs::write(&p, uneven).unwrap();
    let out = rotorcrack(&["spectrum", p.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("not uniform"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sweep_json_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("rotorcrack-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, png) = (dir.join("m.csv"), dir.join("m.png"));
    let v = json(&[
        "sweep",
        "--crack-position",
        "0.2:0.8:4",
        "--depth-ratio",
        "0.2:0.6:3",
        "--modes",
        "3",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(v["grid_points"], 12);
    assert_eq!(v["points"].as_array().unwrap().len(), 12);
    assert_eq!(v["points"][0]["ratios"].as_array().unwrap().len(), 3);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 13);
    assert!(text.starts_with("position,depth_ratio,orientation_deg,temperature_rise_k,ratio_1"));
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    for args in [
        vec!["sweep", "--crack-position", "0.2:1.2:3"],
        vec!["sweep", "--depth-ratio", "0.5:0.2:3"],
        vec!["sweep", "--modes", "0"],
    ] {
        let out = rotorcrack(&args);
        assert!(!out.status.success(), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).starts_with("error"));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn identify_json_has_estimates_alternatives_and_fit() {
    let dir = std::env::temp_dir().join(format!("rotorcrack-id-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let m = dir.join("m.json");
    std::fs::write(
        &m,
        r#"{"speed_rpm": 0, "relative_std": 0.001, "cracked_hz": [80.10, 81.90, 174.9, 175.5]}"#,
    )
    .unwrap();
    let png = dir.join("cost.png");
    let v = json(&[
        "identify",
        "--measured",
        m.to_str().unwrap(),
        "--json",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let c = &v["cracks"][0];
    for key in ["position", "position_std", "depth_ratio", "depth_ratio_std"] {
        assert!(c[key].as_f64().unwrap().is_finite(), "{key}: {c}");
    }
    assert_eq!(c["identifiable"]["orientation"], false);
    assert!(c["orientation_deg"].is_null());
    // the symmetric default rotor: the mirror position is an alternative
    let alt = &v["alternatives"][0]["cracks"][0]["position"];
    assert!((alt.as_f64().unwrap() + c["position"].as_f64().unwrap() - 1.0).abs() < 1e-3);
    assert_eq!(v["measured_hz"].as_array().unwrap().len(), 4);
    assert_eq!(v["fitted_hz"].as_array().unwrap().len(), 4);
    assert!(v["forward_solves"].as_u64().unwrap() > 100);
    // the healthy default rotor's own frequencies with --cracks auto: reported healthy
    let healthy = json(&["modal", "--modes", "6", "--json"]);
    let hz: Vec<f64> = healthy["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    std::fs::write(
        &m,
        serde_json::json!({"relative_std": 0.001, "cracked_hz": hz}).to_string(),
    )
    .unwrap();
    let v = json(&[
        "identify",
        "--measured",
        m.to_str().unwrap(),
        "--cracks",
        "auto",
        "--json",
    ]);
    assert_eq!(v["cracks"].as_array().unwrap().len(), 0, "{v}");
    assert_eq!(v["model_selection"].as_array().unwrap().len(), 3);
    let steel = dir.join("steel.toml");
    std::fs::write(
        &steel,
        "[shaft]\nlength_m = 1.0\ndiameter_m = 0.05\nelements = 10\n[material]\n\
         kind = \"homogeneous\"\nyoungs_modulus_pa = 210e9\npoisson_ratio = 0.3\n\
         density_kg_m3 = 7800.0\n[ends]\nleft = \"simply-supported\"\nright = \"simply-supported\"\n",
    )
    .unwrap();
    for (args, needle) in [
        (vec!["--cracks", "3"], "--cracks"),
        (
            vec!["--fit-temperature", steel.to_str().unwrap()],
            "--fit-temperature",
        ),
    ] {
        let mut all = vec!["identify", "--measured", m.to_str().unwrap()];
        all.extend(args);
        let out = rotorcrack(&all);
        assert!(!out.status.success());
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(needle),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    std::fs::write(&m, r#"{"relative_std": 0.001, "cracked_hz": [80.1]}"#).unwrap();
    let out = rotorcrack(&["identify", "--measured", m.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cracked_hz"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `identify --map` on the shipped two-crack measurement (16 frequencies of the offset-disk
/// rotor, open cracks at 0.25 L and 0.7 L): the JSON lists every element, flags places within
/// a few elements of both cracks, and the plot is written; `--cracks auto` then recovers both
/// cracks, saying that the damage map started its fits.
#[test]
fn identify_map_on_the_shipped_files() {
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/models/paper_rotor_offset_disk.toml"
    );
    let measured = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/measurements/offset_disk_two_cracks.json"
    );
    let dir = std::env::temp_dir().join(format!("rc_map_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("map.png");
    let v = json(&[
        "identify",
        model,
        "--measured",
        measured,
        "--map",
        "--json",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(v["elements"].as_array().unwrap().len(), 25);
    let places: Vec<f64> = v["places"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["position"].as_f64().unwrap())
        .collect();
    for crack in [0.25, 0.7] {
        assert!(
            places.iter().any(|p| (p - crack).abs() < 0.06),
            "no place near {crack}: {places:?}"
        );
    }
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let out = rotorcrack(&[
        "identify",
        model,
        "--measured",
        measured,
        "--cracks",
        "auto",
        "--quiet",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("started from the damage map's places"),
        "{text}"
    );
    assert!(text.contains("crack 2: position 0.7000"), "{text}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn identify_batch_reports_every_file_and_a_failing_one() {
    use rotorcrack::model::file::{CrackSpec, ModelFile};
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("identify-batch");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let seeded = [(0.3, 0.45), (0.4, 0.3)];
    for (i, (x, d)) in seeded.iter().enumerate() {
        let mut model = ModelFile::default_model();
        model.cracks.push(CrackSpec {
            position: Some(*x),
            position_m: None,
            depth_ratio: *d,
            orientation_deg: 180.0,
        });
        let modes = rotorcrack::analysis::modal::run(
            &model.build().unwrap(),
            &rotorcrack::analysis::modal::ModalOptions {
                speed_rad_s: 0.0,
                modes: 6,
                solver: rotorcrack::analysis::modal::Solver::Krylov,
            },
        )
        .unwrap();
        let hz: Vec<f64> = modes.modes.iter().map(|m| m.frequency_hz).collect();
        let doc = serde_json::json!({"relative_std": 1e-3, "cracked_hz": hz});
        std::fs::write(dir.join(format!("{i}_seeded.json")), doc.to_string()).unwrap();
    }
    std::fs::write(dir.join("1a_broken.json"), "{\"relative_std\": ").unwrap();
    std::fs::write(dir.join("readme.txt"), "not a measurement").unwrap();
    let out = rotorcrack(&[
        "identify",
        "--batch",
        dir.to_str().unwrap(),
        "--json",
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(1), "one file fails");
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 3 measurement files failed"));
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON document per line"))
        .collect();
    assert_eq!(lines.len(), 3, "the .txt file is not a measurement");
    // sorted by name ('_' sorts before 'a')
    let names: Vec<&str> = lines.iter().map(|l| l["file"].as_str().unwrap()).collect();
    for (name, want) in names
        .iter()
        .zip(["0_seeded.json", "1_seeded.json", "1a_broken.json"])
    {
        assert!(name.ends_with(want), "{names:?}");
    }
    let broken = &lines[2];
    assert!(
        broken["error"]
            .as_str()
            .unwrap()
            .contains("measurement file")
    );
    for (x, d) in seeded {
        let hit = lines.iter().any(|l| {
            l["cracks"].as_array().is_some_and(|c| {
                let p = c[0]["position"].as_f64().unwrap();
                let depth = c[0]["depth_ratio"].as_f64().unwrap();
                // the mirror image x ↔ 1 − x fits as well on this symmetric rotor
                (p - x).abs().min((p - (1.0 - x)).abs()) < 1e-4 && (depth - d).abs() < 1e-4
            })
        });
        assert!(hit, "crack at {x}, depth {d} recovered");
    }
}

#[test]
fn modal_plot_shapes_draws_every_mode_with_the_rotor() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let svg = dir.join("shapes.svg");
    let out = rotorcrack(&[
        "modal",
        "examples/models/stepped_compressor.toml",
        "--speed-rpm",
        "6000",
        "--modes",
        "3",
        "--plot-shapes",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    for title in [
        "mode 1:",
        "mode 2:",
        "mode 3:",
        "forward whirl",
        "backward whirl",
    ] {
        assert!(text.contains(title), "{title}");
    }
    // whirling modes show both instants; the rotor's disks and bearings are in the legend
    assert!(text.contains("t = T/4"));
    for label in ["disk", "bearing"] {
        assert!(text.lines().any(|l| l.trim() == label), "{label}");
    }
    let png = dir.join("shapes.png");
    let out = rotorcrack(&[
        "modal",
        "--modes",
        "2",
        "--plot-shapes",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
}

#[test]
fn crack_maps_draw_contour_lines_on_request() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let lines = |contours: &str| {
        let svg = dir.join(format!("map-contours-{contours}.svg"));
        let out = rotorcrack(&[
            "sweep",
            "--crack-position",
            "0.05:0.95:7",
            "--depth-ratio",
            "0.1:0.8:5",
            "--modes",
            "1",
            "--quiet",
            "--contours",
            contours,
            "--plot",
            svg.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(&svg)
            .unwrap()
            .matches("<polyline")
            .count()
    };
    let (none, some) = (lines("0"), lines("5"));
    // segments on the map and the levels' ticks on the colour bar
    assert!(some >= none + 10, "{none} → {some}");
}

/// `simulate` at a constant speed → `track` of its CSV equals `orders` at that speed (the time
/// core's steady state and harmonic balance, through both commands and both file formats), and
/// bad input to both commands is refused with the flag named.
#[test]
fn track_of_a_simulated_run_equals_orders() {
    let dir = std::env::temp_dir().join(format!("rotorcrack-track-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let signals = dir.join("run.csv");
    let tracks = dir.join("tracks.csv");
    let model = dir.join("orders.json");
    let common = [
        "--crack",
        "0.35:0.5:20",
        "--damping-ratio",
        "0.05",
        "--unbalance-kg-m",
        "1e-4",
    ];
    let mut sim = vec![
        "simulate",
        "--speed-rpm",
        "2000",
        "--duration",
        "1.5",
        "--step",
        "5e-5",
    ];
    sim.extend(common);
    sim.extend([
        "--sample-every",
        "10",
        "--quiet",
        "--csv",
        signals.to_str().unwrap(),
    ]);
    let out = rotorcrack(&sim);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = rotorcrack(&[
        "track",
        signals.to_str().unwrap(),
        "-o",
        tracks.to_str().unwrap(),
        "--orders",
        "4",
        "--cascade",
        dir.join("cascade.png").to_str().unwrap(),
        "--plot",
        dir.join("bode.svg").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(dir.join("cascade.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    assert!(
        std::fs::read_to_string(dir.join("bode.svg"))
            .unwrap()
            .contains("<svg")
    );
    let mut orders = vec![
        "orders",
        "--speeds-rpm",
        "2000:2100:2",
        "-o",
        model.to_str().unwrap(),
    ];
    orders.extend(common);
    let out = rotorcrack(&orders);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let measured =
        rotorcrack::analysis::order_tracks::OrderTracks::read(&tracks).expect("tracks CSV");
    let predicted =
        rotorcrack::analysis::order_tracks::OrderTracks::read(&model).expect("tracks JSON");
    // the last window of the record (the points are in window order) against the model, every
    // sensor, direction and order ≤ 3
    let per_window = measured.sensors.len() * 2 * 4;
    let last = &measured.points[measured.points.len() - per_window..];
    let mut compared = 0;
    for p in last.iter().filter(|p| p.order <= 3) {
        let m = predicted
            .points
            .iter()
            .find(|q| {
                q.speed_rpm == 2000.0
                    && q.sensor == p.sensor
                    && q.direction == p.direction
                    && q.order == p.order
            })
            .expect("the same sensors");
        let e = (p.vector() - m.vector()).norm() / m.amplitude_m;
        assert!(
            e < 2e-3,
            "{} {:?} {}X: {e:e}",
            p.sensor,
            p.direction,
            p.order
        );
        assert!((p.speed_rpm - 2000.0).abs() < 1e-6);
        compared += 1;
    }
    assert_eq!(compared, 3 * 2 * 3);
    // positions come from the model in orders' file
    assert_eq!(predicted.sensor("disk1").unwrap().position_m, Some(0.625));
    for (args, flag) in [
        (vec!["orders", "--harmonics", "0"], "--harmonics"),
        (vec!["orders", "--damping-ratio=-1"], "--damping-ratio"),
        (vec!["orders", "--crack", "0.3:0.5"], "--crack"),
        (
            vec!["track", signals.to_str().unwrap(), "--orders", "0"],
            "--orders",
        ),
        (
            vec!["track", signals.to_str().unwrap(), "--revolutions", "0"],
            "--revolutions",
        ),
    ] {
        let out = rotorcrack(&args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag), "{args:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `orders --stability` judges every speed by Hill's method: the deep breathing crack's
/// parametric instability near the first critical speed shows as an unstable range, in the JSON
/// (one flag per speed) and in the text; a bad Hill option names its flag.
#[test]
fn orders_flags_the_unstable_speeds() {
    let args = [
        "orders",
        "--crack",
        "0.35:0.8:0",
        "--damping-ratio",
        "0.005",
        "--speeds-rpm",
        "4700:5000:31",
        "--stability",
    ];
    let mut json = args.to_vec();
    json.push("--json");
    let out = rotorcrack(&json);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let flags = doc["stability"].as_array().unwrap();
    assert_eq!(flags.len(), 31);
    let unstable: Vec<f64> = flags
        .iter()
        .filter(|f| !f["stable"].as_bool().unwrap())
        .map(|f| f["speed_rpm"].as_f64().unwrap())
        .collect();
    assert!(!unstable.is_empty(), "no unstable speed");
    assert!(unstable.len() < 10, "{unstable:?}");
    // the unstable speeds lie next to the first critical speed (516.98 rad/s = 4936.7 rpm)
    assert!(
        unstable.iter().all(|s| (s - 4936.7).abs() < 150.0),
        "{unstable:?}"
    );
    for f in flags {
        let rate = f["max_floquet_real_1_s"].as_f64().unwrap();
        assert_eq!(f["stable"].as_bool().unwrap(), rate <= 1e-6, "{f}");
    }
    let text = rotorcrack(&args);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("UNSTABLE (Hill's method) from"), "{text}");
    for (extra, flag) in [
        ("--stability-modes=1", "--stability-modes"),
        ("--stability-harmonics=0", "--stability-harmonics"),
    ] {
        let mut bad = args.to_vec();
        bad.push(extra);
        let out = rotorcrack(&bad);
        assert!(!out.status.success(), "{extra}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag), "{extra}: {err}");
    }
}

/// A tap test at rest and a run-up's orders of the same crack, fitted together:
/// `identify --orders T --measured F --standstill-angle-deg 0` counts the standstill frequencies
/// in its fit and finds the crack; the angle without --measured is refused by name.
#[test]
fn identify_fits_orders_and_a_tap_test_together() {
    let dir = std::env::temp_dir().join(format!("rotorcrack-joint-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (tap, peaks, tracks) = (
        dir.join("tap.csv"),
        dir.join("peaks.json"),
        dir.join("tracks.json"),
    );
    let ok = |args: &[&str]| {
        let out = rotorcrack(args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    };
    ok(&[
        "simulate",
        "--tap",
        "--crack",
        "0.4:0.3:60",
        "--quiet",
        "--csv",
        tap.to_str().unwrap(),
    ]);
    let spectrum = ok(&["spectrum", tap.to_str().unwrap(), "--json"]);
    std::fs::write(&peaks, &spectrum.stdout).unwrap();
    ok(&[
        "orders",
        "--crack",
        "0.4:0.3:60",
        "--damping-ratio",
        "0.02",
        "--speeds-rpm",
        "1000:3500:41",
        "-o",
        tracks.to_str().unwrap(),
    ]);
    let out = ok(&[
        "identify",
        "--orders",
        tracks.to_str().unwrap(),
        "--orders-std-m",
        "1e-9",
        "--damping-ratio",
        "0.02",
        "--measured",
        peaks.to_str().unwrap(),
        "--standstill-angle-deg",
        "0",
        "--json",
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let frequencies = doc["frequencies"].as_u64().unwrap();
    assert!(frequencies >= 2, "{doc}");
    let crack = &doc["cracks"][0];
    let x = crack["position"].as_f64().unwrap();
    let d = crack["depth_ratio"].as_f64().unwrap();
    println!("joint fit: x {x}, α/R {d}, {frequencies} frequencies");
    assert!((x - 0.4).abs() < 0.02, "{doc}");
    assert!((d - 0.3).abs() < 0.03, "{doc}");
    let out = rotorcrack(&[
        "identify",
        "--orders",
        tracks.to_str().unwrap(),
        "--standstill-angle-deg",
        "0",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--measured"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `--csv -` writes the CSV alone on standard output (a pipe into another tool reads nothing
/// else), and warnings go to standard error, also beside a table.
#[test]
fn csv_on_stdout_stands_alone_and_warnings_go_to_stderr() {
    for (args, columns) in [
        (
            vec![
                "campbell",
                "--speeds-rpm",
                "0:3000:3",
                "--modes",
                "2",
                "--csv",
                "-",
            ],
            "speed_rpm,mode1_hz",
        ),
        (
            vec!["unbalance", "--speeds-rpm", "500:3000:3", "--csv", "-"],
            "speed_rpm,disk1_v_amplitude_m",
        ),
        (
            vec!["orders", "--speeds-rpm", "500:3000:3", "--csv", "-"],
            "speed_rpm,sensor,direction,order",
        ),
    ] {
        let out = rotorcrack(&args);
        assert!(out.status.success(), "{args:?}");
        let text = String::from_utf8_lossy(&out.stdout);
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with(columns), "{args:?}: {}", lines[0]);
        let width = lines[0].split(',').count();
        for l in &lines {
            assert_eq!(l.split(',').count(), width, "{args:?}: not CSV: {l}");
        }
    }
    // a material outside real ones: the table on stdout, the warning on stderr only
    let dir = std::env::temp_dir().join(format!("rc-cli-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("soft.toml");
    std::fs::write(
        &model,
        "[shaft]\nlength_m = 1.25\ndiameter_m = 0.1\nelements = 10\n[material]\n\
         kind = \"homogeneous\"\nyoungs_modulus_pa = 3e3\npoisson_ratio = 0.3\n\
         density_kg_m3 = 7800\n[[bearing]]\nposition = 0.0\nkvv_n_m = 1e3\nkww_n_m = 1e3\n\
         [[bearing]]\nposition = 1.0\nkvv_n_m = 1e3\nkww_n_m = 1e3\n",
    )
    .unwrap();
    let out = rotorcrack(&["modal", model.to_str().unwrap(), "--modes", "2"]);
    assert!(out.status.success());
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(
        stdout.contains("freq [Hz]") && !stdout.contains("warning"),
        "{stdout}"
    );
    assert!(
        stderr.contains("warning: material.youngs_modulus_pa"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A grid flag takes one value (`--orientation-deg 90`), and `--shapes` without `--json` is a
/// usage error (exit 2) instead of being ignored.
#[test]
fn one_value_grids_and_shapes_need_json() {
    let v = json(&[
        "sweep",
        "--crack-position",
        "0.3",
        "--depth-ratio",
        "0.2:0.4:2",
        "--orientation-deg",
        "90",
        "--modes",
        "2",
        "--json",
    ]);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 2, "{v}");
    let out = rotorcrack(&["modal", "--shapes"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--json"));
}

#[test]
fn campbell_ends_where_the_bearing_tables_end_unless_told() {
    // the compressor's journal bearings are tabulated to 12 000 rpm: beyond, they would be
    // extrapolated, so the default diagram stops there (as `report` does)
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/models/stepped_compressor.toml"
    );
    let v = json(&["campbell", model, "--modes", "4", "--json"]);
    let speeds: Vec<f64> = v["speeds_rpm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_f64().unwrap())
        .collect();
    assert_eq!(speeds.len(), 61);
    assert_eq!(speeds[0], 0.0);
    assert!((speeds[60] - 12000.0).abs() < 1e-9, "{}", speeds[60]);
    // a model without tables keeps 0 to 30 000 rpm; a grid given is taken as it is
    let v = json(&["campbell", "--modes", "4", "--json"]);
    assert_eq!(v["speeds_rpm"].as_array().unwrap().last().unwrap(), 30000.0);
    let v = json(&[
        "campbell",
        model,
        "--modes",
        "4",
        "--speeds-rpm",
        "0:15000:11",
        "--json",
    ]);
    assert_eq!(v["speeds_rpm"].as_array().unwrap().last().unwrap(), 15000.0);
}
