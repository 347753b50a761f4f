//! The Krylov Campbell sweep continues each tracked mode from speed to speed by eigenpair
//! refinement (one band LU per mode) instead of solving every speed in full. Its result must be
//! the one of the dense reference, which solves the whole balanced state-space problem at every
//! speed and tracks modes by MAC: same modes, same order, same frequencies, log decrements,
//! whirl directions and critical speeds.

use crate::common::*;
use rotorcrack::analysis::campbell::{self, Campbell, CampbellOptions};
use rotorcrack::analysis::modal::Solver;
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::model::definition::{CrackDefinition, EndCondition::*};
use rotorcrack::model::rotor::Rotor;

fn sweep(rotor: &Rotor, top_rad_s: f64, n: usize, modes: usize, solver: Solver) -> Campbell {
    let speeds: Vec<f64> = (0..n)
        .map(|i| top_rad_s * i as f64 / (n - 1) as f64)
        .collect();
    let opts = CampbellOptions {
        speeds_rad_s: speeds,
        modes,
        orders: vec![1.0, 2.0],
        solver,
    };
    campbell::run(rotor, &opts).expect("sweep runs")
}

/// Compare the continued sweep with the dense one; returns the number of full solves the
/// continued sweep needed.
fn assert_same(rotor: &Rotor, top_rad_s: f64, n: usize, modes: usize) -> usize {
    let fast = sweep(rotor, top_rad_s, n, modes, Solver::Krylov);
    assert!(
        !fast
            .warnings
            .iter()
            .any(|w| w.contains("Krylov solver failed")),
        "{:?}",
        fast.warnings
    );
    let reference = sweep(rotor, top_rad_s, n, modes, Solver::Dense);
    assert_eq!(reference.full_solves, n);
    assert_eq!(fast.modes.len(), reference.modes.len());
    for (i, (a, b)) in fast.modes.iter().zip(&reference.modes).enumerate() {
        for k in 0..n {
            let (fa, fb) = (a.frequency_rad_s[k], b.frequency_rad_s[k]);
            assert!(rel(fa, fb) < 1e-8, "mode {i} speed {k}: {fa} vs dense {fb}");
            let (da, db) = (a.log_dec[k], b.log_dec[k]);
            assert!(
                (da - db).abs() < 1e-7 * (1.0 + db.abs()),
                "mode {i} speed {k}: log dec {da} vs dense {db}"
            );
            if k > 0 {
                assert_eq!(a.whirl[k], b.whirl[k], "mode {i} speed {k}");
            }
        }
    }
    assert_eq!(fast.crossings.len(), reference.crossings.len());
    for (a, b) in fast.crossings.iter().zip(&reference.crossings) {
        assert_eq!((a.mode, a.order), (b.mode, b.order));
        assert!(
            rel(a.speed_rad_s, b.speed_rad_s) < 1e-8,
            "crossing {} vs dense {}",
            a.speed_rad_s,
            b.speed_rad_s
        );
    }
    match (
        fast.stability_threshold_rad_s,
        reference.stability_threshold_rad_s,
    ) {
        (Some(a), Some(b)) => {
            eprintln!("stability threshold {a} rad/s (dense {b})");
            assert!(rel(a, b) < 1e-8, "threshold {a} vs dense {b}");
        }
        (None, None) => {}
        (a, b) => panic!("threshold {a:?} vs dense {b:?}"),
    }
    eprintln!("{} of {n} speeds solved in full", fast.full_solves);
    fast.full_solves
}

#[test]
fn damped_anisotropic_cross_coupled_rotor_matches_dense_sweep() {
    let mut def = beam(1.2, 0.06, 24, [Free, Free]);
    def.disks = vec![
        (0.35, disk(12.0, 0.09, 0.05)),
        (0.85, disk(6.0, 0.03, 0.018)),
    ];
    let aniso = Bearing::constant(BearingCoefficients {
        stiffness_n_m: nalgebra::Matrix2::new(4e7, 2e6, -1e6, 2.5e7),
        damping_ns_m: nalgebra::Matrix2::new(900.0, 50.0, 50.0, 600.0),
    });
    def.bearings = vec![(0.0, aniso.clone()), (1.2, aniso)];
    let rotor = build(def);
    let full = assert_same(&rotor, 3000.0, 41, 6);
    assert!(
        full <= 5,
        "continuation used only at {} of 41 speeds",
        41 - full
    );
}

#[test]
fn undamped_paper_rotor_matches_dense_sweep() {
    // degenerate pairs at rest (isotropic): the first steps must be solved in full
    let rotor = rotorcrack::model::file::ModelFile::default_model()
        .build()
        .unwrap();
    let full = assert_same(&rotor, 3141.6, 30, 8);
    assert!(
        full <= 5,
        "continuation used only at {} of 30 speeds",
        30 - full
    );
}

#[test]
fn paper_rotor_bench_grid_needs_no_dense_fallback() {
    // 0–30 000 rpm in 50 speeds (the bench's grid): at 64.1 rad/s the Arnoldi projection has two
    // nearly repeated complex pairs; the Hessenberg QR once stalled on it and the whole solve
    // fell back to the dense solver (correct, but 30× slower). The QR itself is tested on that
    // matrix in linalg::hessenberg; here: the sweep must not report a fallback.
    let rotor = rotorcrack::model::file::ModelFile::default_model()
        .build()
        .unwrap();
    let full = assert_same(&rotor, 30000.0 * std::f64::consts::PI / 30.0, 50, 8);
    // only the first speed: the repeated pairs at rest are split by their 2×2 first-order problem
    assert_eq!(full, 1);
}

#[test]
fn damped_isotropic_rotor_splits_its_repeated_pairs() {
    // at rest every damped pair is double (two planes); the gyroscopic term splits them
    let mut def = beam(1.0, 0.05, 20, [Free, Free]);
    def.disks = vec![(0.4, disk(10.0, 0.08, 0.045))];
    def.bearings = vec![
        (0.0, bearing(3e7, 1500.0, 0.0)),
        (1.0, bearing(3e7, 1500.0, 0.0)),
    ];
    let rotor = build(def);
    let full = assert_same(&rotor, 2500.0, 30, 6);
    assert_eq!(full, 1);
}

#[test]
fn cracked_rotor_matches_dense_sweep() {
    let file = rotorcrack::model::file::ModelFile::default_model();
    let mut def = file.definition().unwrap();
    def.cracks = vec![CrackDefinition {
        position_m: 0.4 * def.length_m,
        depth_ratio: 0.6,
        orientation_rad: 2.2,
    }];
    let rotor = Rotor::new(def).unwrap();
    assert_same(&rotor, 2500.0, 26, 6);
}

/// Tracked modes are continued, and crossings refined, on all cores; the result must be the
/// one-thread run's bit for bit (every number of the serialised diagram, shortest round-trip
/// decimal form, so equal text means equal bits), on a damped anisotropic cracked rotor with
/// crossings of two orders.
#[test]
fn parallel_sweep_equals_serial_bit_for_bit() {
    let mut def = beam(1.2, 0.06, 24, [Free, Free]);
    def.disks = vec![(0.35, disk(12.0, 0.09, 0.05))];
    let aniso = Bearing::constant(BearingCoefficients {
        stiffness_n_m: nalgebra::Matrix2::new(4e7, 2e6, -1e6, 2.5e7),
        damping_ns_m: nalgebra::Matrix2::new(900.0, 50.0, 50.0, 600.0),
    });
    def.bearings = vec![(0.0, aniso.clone()), (1.2, aniso)];
    def.cracks = vec![CrackDefinition {
        position_m: 0.5,
        depth_ratio: 0.4,
        orientation_rad: 1.0,
    }];
    let rotor = build(def);
    let run = || serde_json::to_string(&sweep(&rotor, 3000.0, 41, 6, Solver::Krylov)).unwrap();
    let serial = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    let parallel = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(run);
    assert!(serial.contains("crossings") && serial.len() > 1000);
    assert_eq!(serial, parallel);
}
