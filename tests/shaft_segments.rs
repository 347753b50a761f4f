//! Real shafts: segments (stepped, hollow, conical, layered, several materials) against closed
//! forms, converged meshes and the uniform shorthand.
//!
//! * A hollow simply supported Timoshenko shaft against the exact SS frequency equation with the
//!   tube's A, I and Cowper's hollow-circle shear coefficient (Cowper 1966, written here
//!   independently of `section.rs`).
//! * The same shaft written as segments and as the shorthand: the same numbers, with cracks.
//! * A tapered cantilever converges at the O(h²) rate of the staircase to its fine-mesh limit.
//! * A layer on a segment adds its element matrices: a layer of the shaft's own material over
//!   the outer half of the radius equals the solid shaft.
//! * Cracks on tubes: a vanishing bore gives the solid compliance, a crack reaching the bore
//!   is refused by name.

use crate::common::*;
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::crack::flexibility::{
    FlexibilityOptions, Opening, crack_compliance, crack_compliance_tube,
};
use rotorcrack::model::definition::{CrackDefinition, EndCondition::*, RotorDefinition};
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::geometry::{Segment, Tube};
use rotorcrack::section::ShaftMaterial;

fn steel_tube(outer: [f64; 2], inner: [f64; 2]) -> Tube {
    Tube {
        outer_diameter_m: outer,
        inner_diameter_m: inner,
        material: ShaftMaterial::Homogeneous(steel()),
    }
}

fn segmented(mut def: RotorDefinition, segments: Vec<Segment>) -> RotorDefinition {
    def.length_m = segments.iter().map(|s| s.length_m).sum();
    def.diameter_m = segments
        .iter()
        .flat_map(|s| s.body.outer_diameter_m)
        .fold(0.0, f64::max);
    def.segments = segments;
    def
}

/// Distinct bending frequencies [rad/s] (one per pair of planes).
fn bending(def: RotorDefinition, count: usize) -> Vec<f64> {
    let r = analyse(&build(def), 0.0, 2 * count, Solver::Krylov).unwrap();
    r.modes
        .iter()
        .step_by(2)
        .map(|m| m.frequency_rad_s)
        .collect()
}

#[test]
fn hollow_simply_supported_shaft_matches_exact_timoshenko() {
    let (l, d_o, d_i) = (1.0, 0.1, 0.07);
    let def = segmented(
        beam(l, d_o, 50, [SimplySupported; 2]),
        vec![Segment {
            length_m: l,
            elements: 50,
            body: steel_tube([d_o; 2], [d_i; 2]),
            layers: vec![],
        }],
    );
    let fe = bending(def, 3);
    // the exact frequency equation with the tube's constants
    let s = steel();
    let pi = std::f64::consts::PI;
    let (ro, ri) = (d_o / 2.0, d_i / 2.0);
    let (a, i) = (
        pi * (ro * ro - ri * ri),
        pi * (ro.powi(4) - ri.powi(4)) / 4.0,
    );
    let (nu, m) = (s.poisson_ratio, ri / ro);
    let q = (1.0 + m * m).powi(2);
    let kappa = 6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * m * m);
    let (rho, e, g) = (s.density_kg_m3, s.youngs_modulus_pa, s.shear_modulus_pa());
    for (n, f) in fe.iter().enumerate() {
        let k = (n + 1) as f64 * pi / l;
        let (ei, rho_a, rho_i, kga) = (e * i, rho * a, rho * i, kappa * g * a);
        let a2 = rho_i * rho_a / kga;
        let a1 = rho_a + rho_i * k * k * (1.0 + ei / rho_i / (kga / rho_a));
        let a0 = ei * k.powi(4);
        let exact = ((a1 - (a1 * a1 - 4.0 * a2 * a0).sqrt()) / (2.0 * a2)).sqrt();
        let err = rel(*f, exact);
        println!(
            "hollow SS mode {}: FE {f:.6} rad/s, exact {exact:.6}, error {err:.2e}",
            n + 1
        );
        assert!(err < 1e-3, "mode {}: {f} vs {exact}", n + 1);
    }
}

#[test]
fn segments_and_the_uniform_shorthand_give_the_same_numbers_with_cracks() {
    let file = ModelFile::from_toml(
        r#"
        [shaft]
        length_m = 1.25
        diameter_m = 0.1
        elements = 25
        [material]
        kind = "homogeneous"
        youngs_modulus_pa = 2.1e11
        poisson_ratio = 0.3
        density_kg_m3 = 7800.0
        [[disk]]
        position = 0.4
        mass_kg = 5.0
        polar_inertia_kg_m2 = 0.02
        diametral_inertia_kg_m2 = 0.01
        [[bearing]]
        position = 0.0
        kvv_n_m = 1e7
        kww_n_m = 2e7
        cvv_ns_m = 500.0
        cww_ns_m = 500.0
        [[bearing]]
        position = 1.0
        kvv_n_m = 1e7
        kww_n_m = 2e7
        [[crack]]
        position = 0.3
        depth_ratio = 0.5
        orientation_deg = 120.0
        "#,
    )
    .unwrap();
    let mut seg = file.clone();
    seg.shaft = ModelFile::from_toml(
        r#"
        [shaft]
        [[shaft.segment]]
        length_m = 0.5
        outer_diameter_m = 0.1
        elements = 10
        [[shaft.segment]]
        length_m = 0.75
        outer_diameter_m = 0.1
        elements = 15
        [material]
        kind = "homogeneous"
        youngs_modulus_pa = 2.1e11
        poisson_ratio = 0.3
        density_kg_m3 = 7800.0
        "#,
    )
    .unwrap()
    .shaft;
    let (a, b) = (file.build().unwrap(), seg.build().unwrap());
    assert_eq!(a.nodes_m.len(), b.nodes_m.len());
    for (x, y) in a.nodes_m.iter().zip(&b.nodes_m) {
        assert!((x - y).abs() < 1e-15, "{x} vs {y}");
    }
    for speed in [0.0, 500.0] {
        let (ma, mb) = (
            analyse(&a, speed, 8, Solver::Krylov).unwrap(),
            analyse(&b, speed, 8, Solver::Krylov).unwrap(),
        );
        for (x, y) in ma.modes.iter().zip(&mb.modes) {
            assert!(
                rel(x.frequency_rad_s, y.frequency_rad_s) < 1e-12,
                "{speed} rad/s: {} vs {}",
                x.frequency_rad_s,
                y.frequency_rad_s
            );
            assert!((x.log_dec - y.log_dec).abs() < 1e-10 * (1.0 + x.log_dec.abs()));
        }
    }
}

#[test]
fn tapered_cantilever_converges_at_second_order() {
    // a steel cone 1 m long from 0.1 m to 0.05 m, clamped at the thick end
    let cone = |n: usize| {
        segmented(
            beam(1.0, 0.1, n, [Clamped, Free]),
            vec![Segment {
                length_m: 1.0,
                elements: n,
                body: steel_tube([0.1, 0.05], [0.0; 2]),
                layers: vec![],
            }],
        )
    };
    let reference = bending(cone(1600), 3);
    let errors: Vec<Vec<f64>> = [25usize, 50, 100]
        .iter()
        .map(|&n| {
            bending(cone(n), 3)
                .iter()
                .zip(&reference)
                .map(|(f, r)| rel(*f, *r))
                .collect()
        })
        .collect();
    println!(
        "tapered cantilever, reference (1600 el.) {reference:?} rad/s; errors at 25/50/100 el.: {errors:?}"
    );
    for mode in 0..3 {
        for k in 0..2 {
            let ratio = errors[k][mode] / errors[k + 1][mode];
            assert!(
                (3.0..5.5).contains(&ratio),
                "mode {}: error ratio {ratio} per halving (O(h²) gives 4)",
                mode + 1
            );
        }
        assert!(errors[1][mode] < 5e-3, "50 elements: {:?}", errors[1]);
    }
    // thick at the root and light at the tip, the cone's fundamental lies above that of the
    // cylinder of its root diameter (measured: 1.32 ×)
    let thick = bending(beam(1.0, 0.1, 50, [Clamped, Free]), 1)[0];
    println!(
        "cone {} rad/s vs root-diameter cylinder {thick} rad/s",
        reference[0]
    );
    assert!(thick < reference[0] && reference[0] < 1.5 * thick);
}

#[test]
fn a_layer_adds_its_matrices() {
    // a solid steel shaft of 0.1 m versus a 0.05 m core carrying a steel layer from 0.05 to
    // 0.1 m: ρA, ρI and EI of the two parts sum to the solid's, so the rigid-body mass agrees to
    // round-off; each part keeps its own shear parameter (two Timoshenko elements in parallel,
    // as ROSS adds layered elements), so the frequencies agree only where shear is negligible:
    // a slender shaft (L/D = 50)
    let with_layer = |l: f64| {
        segmented(
            beam(l, 0.05, 40, [SimplySupported; 2]),
            vec![Segment {
                length_m: l,
                elements: 40,
                body: steel_tube([0.05; 2], [0.0; 2]),
                layers: vec![steel_tube([0.1; 2], [0.05; 2])],
            }],
        )
    };
    let (solid, layered) = (
        build(beam(5.0, 0.1, 40, [SimplySupported; 2])),
        build(with_layer(5.0)),
    );
    let translation_mass = |r: &rotorcrack::model::rotor::Rotor| {
        let u: Vec<f64> = r
            .free_dofs
            .iter()
            .map(|&g| if g % 4 == 0 { 1.0 } else { 0.0 })
            .collect();
        let mut mu = vec![0.0; u.len()];
        r.mass_band().mul_add(1.0, &u, &mut mu);
        u.iter().zip(&mu).map(|(a, b)| a * b).sum::<f64>()
    };
    // on free ends (all DOFs kept) the rigid translation's mass is ρAL for any shear parameter
    let free_solid = beam(5.0, 0.1, 40, [Free; 2]);
    let mut free_layered = with_layer(5.0);
    free_layered.ends = [Free; 2];
    let (ms, ml) = (
        translation_mass(&build(free_solid)),
        translation_mass(&build(free_layered)),
    );
    assert!(rel(ms, ml) < 1e-12, "{ms} vs {ml}");
    let f = |r: &rotorcrack::model::rotor::Rotor| {
        let m = analyse(r, 0.0, 4, Solver::Krylov).unwrap();
        [m.modes[0].frequency_rad_s, m.modes[2].frequency_rad_s]
    };
    let (fs, fl) = (f(&solid), f(&layered));
    for (a, b) in fs.iter().zip(&fl) {
        assert!(rel(*a, *b) < 1e-3, "{a} vs {b}");
    }
    // at L/D = 10 the two shear models differ visibly (measured 0.28 % and 1.0 % in the first
    // two modes): the core's and the tube's shear coefficients are below the solid's, so the
    // layered shaft is the softer one in shear
    let stubby = bending(with_layer(1.0), 2);
    let solid_stubby = bending(beam(1.0, 0.1, 40, [SimplySupported; 2]), 2);
    println!("L/D = 10, solid vs core + layer: {solid_stubby:?} vs {stubby:?} rad/s");
    assert!(stubby[0] < solid_stubby[0] && stubby[1] < solid_stubby[1]);
    // and without the layer the core alone is much softer
    let bare = bending(beam(1.0, 0.05, 40, [SimplySupported; 2]), 1)[0];
    assert!(bare < 0.6 * stubby[0]);
}

#[test]
fn a_vanishing_bore_gives_the_solid_crack_compliance() {
    let m = ShaftMaterial::Homogeneous(steel());
    let o = FlexibilityOptions::default();
    for opening in [
        Opening::Full,
        Opening::Partial {
            orientation_rad: 1.2,
        },
    ] {
        let solid = crack_compliance(&m, 0.05, 0.4, opening, &o).unwrap();
        let exact0 = crack_compliance_tube(&m, 0.05, 0.0, 0.4, opening, &o).unwrap();
        assert_eq!(solid, exact0);
        let tiny = crack_compliance_tube(&m, 0.05, 1e-6, 0.4, opening, &o).unwrap();
        for (a, b) in solid.to_array().iter().zip(tiny.to_array()) {
            assert!(
                (a - b).abs() <= 1e-6 * solid.c44.abs().max(a.abs()),
                "{a} vs {b}"
            );
        }
        // a bore makes the section softer against the crack: more compliance
        let bored = crack_compliance_tube(&m, 0.05, 0.4, 0.4, opening, &o).unwrap();
        assert!(bored.c44 > solid.c44, "{} vs {}", bored.c44, solid.c44);
    }
}

#[test]
fn a_crack_reaching_the_bore_is_refused_by_name() {
    let def = segmented(
        beam(1.0, 0.1, 20, [SimplySupported; 2]),
        vec![Segment {
            length_m: 1.0,
            elements: 20,
            body: steel_tube([0.1; 2], [0.06; 2]),
            layers: vec![],
        }],
    );
    let mut deep = def.clone();
    deep.cracks.push(CrackDefinition {
        position_m: 0.5,
        depth_ratio: 0.45,
        orientation_rad: std::f64::consts::PI,
    });
    let e = rotorcrack::model::rotor::Rotor::new(deep)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("crack[0].depth_ratio") && e.contains("bore"),
        "{e}"
    );
    let mut shallow = def;
    shallow.cracks.push(CrackDefinition {
        position_m: 0.5,
        depth_ratio: 0.3,
        orientation_rad: std::f64::consts::PI,
    });
    let r = build(shallow);
    let f = analyse(&r, 0.0, 2, Solver::Krylov).unwrap();
    assert!(f.modes.iter().all(|m| m.frequency_rad_s.is_finite()));
}

#[test]
fn model_file_segments_materials_and_errors() {
    let text = r#"
        [shaft]
        [[shaft.segment]]
        length_m = 0.12
        outer_diameter_m = 0.09
        inner_diameter_m = 0.03
        elements = 3
        material = "body"
        [[shaft.segment]]
        length_m = 0.3
        outer_diameter_left_m = 0.09
        outer_diameter_right_m = 0.12
        elements = 6
        [[shaft.segment.layer]]
        outer_diameter_m = 0.2
        inner_diameter_m = 0.12
        material = "hub"
        [material]
        kind = "homogeneous"
        youngs_modulus_pa = 2.1e11
        poisson_ratio = 0.3
        density_kg_m3 = 7800.0
        [materials.body]
        kind = "homogeneous"
        youngs_modulus_pa = 2.05e11
        poisson_ratio = 0.29
        density_kg_m3 = 7810.0
        [materials.hub]
        kind = "homogeneous"
        youngs_modulus_pa = 1e6
        poisson_ratio = 0.3
        density_kg_m3 = 7800.0
        [[disk]]
        position_m = 0.3
        mass_kg = 2.0
        [[bearing]]
        position = 0.0
        kvv_n_m = 1e8
        kww_n_m = 1e8
        [[bearing]]
        position_m = 0.42
        kvv_n_m = 1e8
        kww_n_m = 1e8
    "#;
    let file = ModelFile::from_toml(text).unwrap();
    let def = file.definition().unwrap();
    assert!((def.length_m - 0.42).abs() < 1e-15);
    assert_eq!(def.segments.len(), 2);
    let rotor = build(def);
    assert!(rotor.nodes_m.iter().any(|x| (x - 0.12).abs() < 1e-15));
    assert!(rotor.nodes_m.iter().any(|x| (x - 0.3).abs() < 1e-15));
    let modes = analyse(&rotor, 0.0, 4, Solver::Krylov).unwrap();
    assert!(modes.modes[0].frequency_hz > 0.0);
    for (edit, needle) in [
        (
            ("material = \"body\"", "material = \"nope\""),
            "no [materials.nope]",
        ),
        (("outer_diameter_m = 0.09\n", ""), "outer_diameter_m"),
        (
            ("inner_diameter_m = 0.03", "inner_diameter_m = 0.2"),
            "inner_diameter",
        ),
        (("[shaft]\n", "[shaft]\nlength_m = 1.0\n"), "not both"),
    ] {
        let bad = text.replacen(edit.0, edit.1, 1);
        let e = ModelFile::from_toml(&bad)
            .and_then(|f| f.build())
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{needle}: {e}");
    }
}

fn stepped_compressor() -> ModelFile {
    ModelFile::from_path(
        &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("examples/models/stepped_compressor.toml"),
    )
    .unwrap()
}

#[test]
fn a_crack_is_identified_on_the_stepped_hollow_rotor() {
    use rotorcrack::analysis::identify::{self, IdentifyOptions, Measurements};
    let file = stepped_compressor();
    let healthy = file.build().unwrap();
    // a crack in the hollow body (bore ratio 0.38: the deepest crack that stays in the wall
    // is α/R < 0.62)
    let mut def = file.definition().unwrap();
    def.cracks.push(CrackDefinition {
        position_m: 0.3 * def.length_m,
        depth_ratio: 0.4,
        orientation_rad: std::f64::consts::PI,
    });
    let cracked = analyse(&build(def), 0.0, 8, Solver::Krylov).unwrap();
    let base = analyse(&healthy, 0.0, 8, Solver::Krylov).unwrap();
    let measured = Measurements {
        relative_std: 1e-3,
        healthy_hz: Some(base.modes.iter().map(|m| m.frequency_hz).collect()),
        cracked_hz: cracked.modes.iter().map(|m| m.frequency_hz).collect(),
        ..Default::default()
    };
    let id = identify::run(&healthy, &measured, &IdentifyOptions::default()).unwrap();
    let c = &id.cracks[0];
    println!(
        "stepped rotor: position {:.5} ± {:.5}, depth {:.5} ± {:.5}",
        c.position, c.position_std, c.depth_ratio, c.depth_ratio_std
    );
    assert!((c.position - 0.3).abs() < 1e-3, "{c:?}");
    assert!((c.depth_ratio - 0.4).abs() < 1e-3, "{c:?}");
}

#[test]
fn a_crack_map_of_the_stepped_rotor_and_a_depth_past_the_bore() {
    use rotorcrack::analysis::sweep::{self, SweepGrid};
    let rotor = stepped_compressor().build().unwrap();
    let grid = |depths: Vec<f64>| SweepGrid {
        positions: vec![0.1, 0.3, 0.5, 0.7, 0.9],
        depth_ratios: depths,
        orientations_deg: vec![180.0],
        temperature_rises_k: vec![0.0],
        modes: 4,
    };
    let map = sweep::run(&rotor, &grid(vec![0.05, 0.3])).unwrap();
    assert_eq!(map.points.len(), 10);
    for p in &map.points {
        assert!(p.ratios.iter().all(|r| r.is_finite()));
        if p.depth_ratio == 0.05 {
            assert!(p.ratios.iter().all(|r| (r - 1.0).abs() < 5e-3), "{p:?}");
        }
    }
    // α/R = 0.7 reaches the bore of the hollow body (at 0.3 and 0.5 L): refused by name
    let e = sweep::run(&rotor, &grid(vec![0.7]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("bore"), "{e}");
}

#[test]
fn a_shallow_crack_in_a_tube_scales_with_the_surface_stress() {
    // Independent limit: for a crack much shallower than the wall, every strip sees the
    // surface stress σ = M R / I and the edge-crack factor F(0) = 1.122 whatever its height, so
    // the opening compliance of a tube is the solid's times (I_solid / I_tube)² = 1/(1 − m⁴)²;
    // the shear compliances likewise scale with (A_solid / A_tube)² = 1/(1 − m²)².
    let mat = ShaftMaterial::Homogeneous(steel());
    let o = FlexibilityOptions::default();
    let depth = 0.002;
    let solid = crack_compliance(&mat, 0.05, depth, Opening::Full, &o).unwrap();
    for m in [0.5, 0.8, 0.95] {
        let tube = crack_compliance_tube(&mat, 0.05, m, depth, Opening::Full, &o).unwrap();
        let moment = tube.c44 / solid.c44;
        let shear = tube.c11 / solid.c11;
        let (want_m, want_s) = (1.0 / (1.0 - m.powi(4)).powi(2), 1.0 / (1.0 - m * m).powi(2));
        println!(
            "bore ratio {m}: c44 ratio {moment:.4} (limit {want_m:.4}), c11 ratio {shear:.4} (limit {want_s:.4})"
        );
        assert!(rel(moment, want_m) < 0.02, "m = {m}: {moment} vs {want_m}");
        assert!(rel(shear, want_s) < 0.02, "m = {m}: {shear} vs {want_s}");
    }
}

#[test]
fn tabulated_added_mass_acts_at_its_speed() {
    let with_mass = |m: &str| {
        format!(
            "[shaft]\nlength_m = 1.0\ndiameter_m = 0.05\nelements = 10\n[material]\n\
             kind = \"homogeneous\"\nyoungs_modulus_pa = 2.1e11\npoisson_ratio = 0.3\n\
             density_kg_m3 = 7800.0\n\
             [[bearing]]\nposition = 0.0\nkvv_n_m = 1e7\nkww_n_m = 1e7\ncvv_ns_m = 300.0\ncww_ns_m = 300.0\n\
             [[bearing]]\nposition = 1.0\nspeeds_rpm = [0.0, 1000.0, 2000.0]\n\
             kvv_n_m = [1e7, 1e7, 1e7]\nkww_n_m = 1e7\ncvv_ns_m = 300.0\ncww_ns_m = 300.0\n{m}"
        )
    };
    let table = ModelFile::from_toml(&with_mass("mvv_kg = [0.0, 4.0, 9.0]\nmww_kg = 2.0\n"))
        .unwrap()
        .build()
        .unwrap();
    assert!(table.has_speed_dependent_mass());
    let speed = 1000.0 * std::f64::consts::PI / 30.0;
    let constant = ModelFile::from_toml(&with_mass("mvv_kg = 4.0\nmww_kg = 2.0\n"))
        .unwrap()
        .build()
        .unwrap();
    let (a, b) = (
        analyse(&table, speed, 4, Solver::Krylov).unwrap(),
        analyse(&constant, speed, 4, Solver::Krylov).unwrap(),
    );
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert!(rel(x.frequency_rad_s, y.frequency_rad_s) < 1e-12);
    }
    // at another speed the mass differs, and so do the frequencies
    let other = analyse(&table, 2.0 * speed, 4, Solver::Krylov).unwrap();
    let other_constant = analyse(&constant, 2.0 * speed, 4, Solver::Krylov).unwrap();
    assert!(other.modes[0].frequency_rad_s < other_constant.modes[0].frequency_rad_s);
    // the time response takes a speed-independent mass only, and says so
    let e = rotorcrack::analysis::transient::Simulator::new(&table, Default::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("added mass"), "{e}");
}
