//! The model file: the embedded default, TOML/JSON equivalence, and clear errors for bad input.

use rotorcrack::model::file::ModelFile;
use rotorcrack::model::load::DEFAULT_MODEL_TOML;

fn err_of(text: &str) -> String {
    match ModelFile::from_toml(text).and_then(|m| m.build()) {
        Ok(_) => panic!("model was accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn with(replace: &str, by: &str) -> String {
    assert!(DEFAULT_MODEL_TOML.contains(replace), "{replace}");
    DEFAULT_MODEL_TOML.replacen(replace, by, 1)
}

#[test]
fn default_model_builds_with_nodes_at_disk_and_bearings() {
    let rotor = ModelFile::default_model().build().unwrap();
    assert_eq!(rotor.node_count(), 26);
    assert!((rotor.nodes_m[rotor.disk_nodes[0]] - 0.625).abs() < 1e-12);
    assert_eq!(rotor.bearing_nodes, vec![0, 25]);
}

#[test]
fn json_and_toml_describe_the_same_rotor() {
    let m = ModelFile::default_model();
    let json = serde_json::to_string(&m).unwrap();
    let back = ModelFile::from_json(&json).unwrap();
    let a = rotorcrack::analysis::modal::analyse(
        &m.build().unwrap(),
        0.0,
        4,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap();
    let b = rotorcrack::analysis::modal::analyse(
        &back.build().unwrap(),
        0.0,
        4,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap();
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert_eq!(x.frequency_rad_s, y.frequency_rad_s);
    }
}

#[test]
fn unknown_keys_are_named() {
    let e = err_of(&with("elements = 25", "elements = 25\nelement_count = 3"));
    assert!(e.contains("element_count"), "{e}");
    let e = err_of(&with("mass_kg = 1.406", "mass_kg = 1.406\nmass = 2.0"));
    assert!(e.contains("mass"), "{e}");
}

#[test]
fn impossible_values_name_field_and_value() {
    let cases = [
        ("length_m = 1.25", "length_m = -1.0", "shaft.length_m", "-1"),
        (
            "diameter_m = 0.1",
            "diameter_m = 0.0",
            "shaft.diameter_m",
            "0",
        ),
        ("elements = 25", "elements = 0", "shaft.elements", "0"),
        (
            "gradient_index = 5.0",
            "gradient_index = -2.0",
            "material.gradient_index",
            "-2",
        ),
        (
            "position = 0.5",
            "position = 1.5",
            "disk[0].position",
            "1.5",
        ),
        (
            "position = 1.0",
            "position = -0.25",
            "bearing[1].position",
            "-0.25",
        ),
        (
            "temperature_rise_k = 0.0",
            "temperature_rise_k = -300.0",
            "material.temperature_rise_k",
            "-300",
        ),
        ("mass_kg = 1.406", "mass_kg = -1.0", "disk[0].mass_kg", "-1"),
    ];
    for (from, to, field, value) in cases {
        let e = err_of(&with(from, to));
        assert!(e.contains(field) && e.contains(value), "{to}: {e}");
    }
}

#[test]
fn bearing_tables_are_checked() {
    let bad_len = with(
        "position = 1.0\nkvv_n_m = 1.7513e7",
        "position = 1.0\nspeeds_rpm = [0.0, 1000.0]\nkvv_n_m = [1.0e7]",
    );
    assert!(err_of(&bad_len).contains("bearing[1].kvv_n_m"));
    let no_speeds = with(
        "position = 1.0\nkvv_n_m = 1.7513e7",
        "position = 1.0\nkvv_n_m = [1.0e7, 2.0e7]",
    );
    assert!(err_of(&no_speeds).contains("speeds_rpm"));
    let decreasing = with(
        "position = 1.0\nkvv_n_m = 1.7513e7",
        "position = 1.0\nspeeds_rpm = [100.0, 0.0]\nkvv_n_m = [1.0e7, 2.0e7]",
    );
    assert!(err_of(&decreasing).contains("strictly increasing"));
    // outside the table the coefficients are extrapolated (as ROSS does) and the analysis
    // says so in a warning
    let ok = with(
        "position = 1.0\nkvv_n_m = 1.7513e7",
        "position = 1.0\nspeeds_rpm = [0.0, 1000.0]\nkvv_n_m = [1.0e7, 2.0e7]",
    );
    let rotor = ModelFile::from_toml(&ok).unwrap().build().unwrap();
    let r = rotorcrack::analysis::modal::analyse(
        &rotor,
        2000.0 * std::f64::consts::PI / 30.0,
        2,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("bearing[1]") && w.contains("extrapolated")),
        "{:?}",
        r.warnings
    );
    let inside = rotorcrack::analysis::modal::analyse(
        &rotor,
        500.0 * std::f64::consts::PI / 30.0,
        2,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap();
    assert!(inside.warnings.iter().all(|w| !w.contains("extrapolated")));
}

#[test]
fn material_kinds_reject_foreign_keys() {
    let hom = with("kind = \"graded\"", "kind = \"homogeneous\"");
    assert!(err_of(&hom).contains("does not apply"));
    let text = "[shaft]\nlength_m = 1.0\ndiameter_m = 0.05\nelements = 10\n[material]\nkind = \"homogeneous\"\nyoungs_modulus_pa = 2.1e11\npoisson_ratio = 0.3\n[ends]\nleft = \"simply-supported\"\nright = \"simply-supported\"\n";
    assert!(err_of(text).contains("material.density_kg_m3"));
    let exp = with("law = \"power\"", "law = \"exponential\"");
    assert!(err_of(&exp).contains("exponential law has no index"));
}

#[test]
fn unsupported_rotor_reports_rigid_body_modes() {
    let text = "[shaft]\nlength_m = 1.0\ndiameter_m = 0.05\nelements = 10\n[material]\nkind = \"homogeneous\"\nyoungs_modulus_pa = 2.1e11\npoisson_ratio = 0.3\ndensity_kg_m3 = 7800.0\n";
    let rotor = ModelFile::from_toml(text).unwrap().build().unwrap();
    let res = rotorcrack::analysis::modal::analyse(
        &rotor,
        0.0,
        4,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap();
    assert_eq!(res.rigid_body_modes, 4);
    assert!(
        res.warnings.iter().any(|w| w.contains("no bearing")),
        "{:?}",
        res.warnings
    );
    // first flexible free-free mode: β₁L = 4.73004 (Euler–Bernoulli; L/D = 20 lowers it by ~0.5 %)
    let eb = 4.730_04f64.powi(2) * (2.1e11 * 0.05f64.powi(2) / 16.0 / 7800.0).sqrt();
    assert!(
        (res.modes[0].frequency_rad_s / eb - 1.0).abs() < 0.01,
        "{} vs {eb}",
        res.modes[0].frequency_rad_s
    );
    // Spinning, the free rigid rotor keeps zero roots for translation and precession, and its tilt
    // becomes a forward nutation at ω = Ω I_p / I_t (Euler's equations of a free symmetric body).
    let speed = 500.0;
    let res = rotorcrack::analysis::modal::analyse(
        &rotor,
        speed,
        4,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap();
    let (l, d, rho) = (1.0f64, 0.05f64, 7800.0);
    let (area, inertia) = (
        std::f64::consts::PI * d * d / 4.0,
        std::f64::consts::PI * d.powi(4) / 64.0,
    );
    let ip = 2.0 * rho * inertia * l;
    let it = rho * area * l.powi(3) / 12.0 + rho * inertia * l;
    let nutation = speed * ip / it;
    assert_eq!(res.rigid_body_modes, 3);
    assert_eq!(
        res.modes[0].whirl,
        rotorcrack::analysis::modal::Whirl::Forward
    );
    assert!(
        (res.modes[0].frequency_rad_s / nutation - 1.0).abs() < 1e-6,
        "{} vs {nutation}",
        res.modes[0].frequency_rad_s
    );
}

#[test]
fn crack_entries_are_validated() {
    let crack = |body: &str| format!("{DEFAULT_MODEL_TOML}\n[[crack]]\n{body}\n");
    let cases = [
        (
            "position = 0.3\ndepth_ratio = 1.0",
            "crack[0].depth_ratio",
            "1",
        ),
        (
            "position = 0.3\ndepth_ratio = -0.1",
            "crack[0].depth_ratio",
            "-0.1",
        ),
        (
            "position = 0.0\ndepth_ratio = 0.5",
            "crack[0].position",
            "0",
        ),
        (
            "position = 1.2\ndepth_ratio = 0.5",
            "crack[0].position",
            "1.2",
        ),
        ("position = 0.3\ndepth_ratio = 0.5\nwidth = 2", "width", ""),
    ];
    for (body, field, value) in cases {
        let e = err_of(&crack(body));
        assert!(e.contains(field) && e.contains(value), "{body}: {e}");
    }
    let two = format!(
        "{DEFAULT_MODEL_TOML}\n[[crack]]\nposition = 0.3\ndepth_ratio = 0.5\n[[crack]]\nposition = 0.3\ndepth_ratio = 0.2\n"
    );
    assert!(err_of(&two).contains("coincides with crack[0]"));
    let bad_model = format!("{DEFAULT_MODEL_TOML}\n[crack_model]\nbreathing = \"sometimes\"\n");
    assert!(err_of(&bad_model).contains("sometimes"));
    let bad_scale = format!("{DEFAULT_MODEL_TOML}\n[crack_model]\ncompliance_scale = -1.0\n");
    assert!(err_of(&bad_scale).contains("crack_model.compliance_scale"));
    // close cracks are accepted with a warning (non-interacting assumption)
    let close = format!(
        "{DEFAULT_MODEL_TOML}\n[[crack]]\nposition = 0.30\ndepth_ratio = 0.5\n[[crack]]\nposition = 0.35\ndepth_ratio = 0.2\n"
    );
    let rotor = ModelFile::from_toml(&close).unwrap().build().unwrap();
    assert!(
        rotor
            .warnings
            .iter()
            .any(|w| w.contains("less than one diameter")),
        "{:?}",
        rotor.warnings
    );
}

/// A mesh beyond the element bound (`physical_ranges::MAX_ELEMENTS`, 32 000) is refused before
/// anything is allocated, with the bound, instead of a panic inside the linear algebra or an
/// allocation abort (it was: `AllocError` at 200 000 elements, "memory allocation of
/// 6400000064 bytes failed" at 10⁸; later 200 000 built, and a Campbell diagram of 4 speeds on
/// 250 000 took 28 s). 32 000 elements build, and their lowest modes are the shaft's.
#[test]
fn huge_meshes_are_refused_with_the_bound() {
    for elements in ["32001", "200000", "100000000", "18446744073709551"] {
        let e = err_of(&with("elements = 25", &format!("elements = {elements}")));
        assert!(
            e.contains("shaft.elements") && e.contains("at most 32000 elements"),
            "{elements}: {e}"
        );
    }
    let fine = ModelFile::from_toml(&with("elements = 25", "elements = 32000"))
        .unwrap()
        .build()
        .unwrap();
    let coarse = ModelFile::default_model().build().unwrap();
    let w = |r: &rotorcrack::model::rotor::Rotor| {
        rotorcrack::analysis::modal::analyse(r, 0.0, 2, rotorcrack::analysis::modal::Solver::Krylov)
            .unwrap()
            .modes[0]
            .frequency_rad_s
    };
    // the 25-element mesh is converged to well under 0.1 % in the first mode
    let (wf, wc) = (w(&fine), w(&coarse));
    assert!((wf / wc - 1.0).abs() < 1e-3, "{wf} vs {wc}");
}

/// `[damping]`: `ratio = ζ` gives the same response as `damping_ratio = ζ` given to the
/// analysis; `alpha_per_s`/`beta_s` equal to the coefficients that ratio fits give it too; an
/// analysis's own ratio overrides the section; bad sections are refused with the field named.
#[test]
fn damping_section_is_the_models_damping() {
    use rotorcrack::analysis::damping::RayleighDamping;
    use rotorcrack::analysis::unbalance::{UnbalanceOptions, run};
    let speeds = vec![300.0, 516.0, 900.0];
    let plain = ModelFile::from_toml(DEFAULT_MODEL_TOML)
        .unwrap()
        .build()
        .unwrap();
    let response = |rotor: &rotorcrack::model::rotor::Rotor, ratio: f64| {
        let o = UnbalanceOptions::at_reference_node(rotor, speeds.clone(), 1e-4, ratio);
        let r = run(rotor, &o).unwrap();
        r.response
            .iter()
            .map(|row| row[0].v.amplitude)
            .collect::<Vec<f64>>()
    };
    let given = response(&plain, 0.02);
    let with_ratio =
        ModelFile::from_toml(&format!("{DEFAULT_MODEL_TOML}\n[damping]\nratio = 0.02\n"))
            .unwrap()
            .build()
            .unwrap();
    assert_eq!(response(&with_ratio, 0.0), given);
    let fit = RayleighDamping::fit(&plain, 0.02).unwrap();
    let with_coefficients = ModelFile::from_toml(&format!(
        "{DEFAULT_MODEL_TOML}\n[damping]\nalpha_per_s = {:e}\nbeta_s = {:e}\n",
        fit.mass_coefficient_1_s, fit.stiffness_coefficient_s
    ))
    .unwrap()
    .build()
    .unwrap();
    for (a, b) in response(&with_coefficients, 0.0).iter().zip(&given) {
        assert!((a / b - 1.0).abs() < 1e-12, "{a} {b}");
    }
    // the analysis's ratio wins over the section
    assert_eq!(response(&with_ratio, 0.05), response(&plain, 0.05));
    // and without either the response is the undamped one, not the damped
    assert_ne!(response(&plain, 0.0), given);
    for (section, field) in [
        ("ratio = -0.1", "damping.ratio"),
        ("ratio = 1.5", "damping.ratio"),
        ("alpha_per_s = 1.0", "damping"),
        ("ratio = 0.02\nbeta_s = 1e-5", "damping"),
        ("alpha_per_s = 1.0\nbeta_s = -1e-5", "damping.beta_s"),
    ] {
        let e = err_of(&format!("{DEFAULT_MODEL_TOML}\n[damping]\n{section}\n"));
        assert!(e.contains(field), "{section}: {e}");
    }
    assert!(err_of(&format!("{DEFAULT_MODEL_TOML}\n[damping]\nzeta = 0.02\n")).contains("zeta"));
}
