//! The damage map (issue 17): a stiffness loss per element and plane from the measured
//! frequency shifts, L1-sparse with bounds (clarabel), λ by the discrepancy principle.

use crate::common::gauss;
use rotorcrack::analysis::identify::damage_map::{
    DamageMapOptions, chi2_95, nonnegative_l1_least_squares,
};
use rotorcrack::analysis::identify::{self, Measurements, damage_map};
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;

/// The paper rotor with its disk moved off midspan (no mirror symmetry).
fn asymmetric() -> ModelFile {
    let mut f = ModelFile::default_model();
    f.disks[0].position = Some(0.4);
    f
}

fn cracked(file: &ModelFile, cracks: &[(f64, f64)]) -> Rotor {
    let mut def = file.definition().unwrap();
    for &(x, d) in cracks {
        def.cracks.push(CrackDefinition {
            position_m: x * def.length_m,
            depth_ratio: d,
            orientation_rad: std::f64::consts::PI,
        });
    }
    Rotor::new(def).unwrap()
}

fn measured(
    file: &ModelFile,
    cracks: &[(f64, f64)],
    n: usize,
    noise: f64,
    seed: &mut u64,
) -> Measurements {
    let mut hz: Vec<f64> = analyse(&cracked(file, cracks), 0.0, n, Solver::Krylov)
        .unwrap()
        .modes
        .iter()
        .map(|m| m.frequency_hz * (1.0 + noise * gauss(seed)))
        .collect();
    hz.sort_by(f64::total_cmp);
    Measurements {
        relative_std: 1e-3,
        cracked_hz: hz,
        ..Default::default()
    }
}

/// Seeded pairs of the two-crack tests: (x₁, α₁), (x₂, α₂) on the asymmetric rotor.
const PAIRS: [[(f64, f64); 2]; 10] = [
    [(0.25, 0.6), (0.7, 0.4)],
    [(0.15, 0.5), (0.55, 0.5)],
    [(0.3, 0.4), (0.8, 0.6)],
    [(0.2, 0.55), (0.45, 0.45)],
    [(0.35, 0.5), (0.65, 0.5)],
    [(0.1, 0.6), (0.9, 0.4)],
    [(0.4, 0.6), (0.75, 0.35)],
    [(0.2, 0.35), (0.6, 0.6)],
    [(0.5, 0.5), (0.85, 0.5)],
    [(0.28, 0.45), (0.62, 0.55)],
];

/// `--cracks auto` started from the map's places (and the coarse grid): on ten seeded pairs,
/// noise-free 16 frequencies recover both cracks within 2 % of L and 0.05 in depth; at 0.1 %
/// noise the search finds a fit at least as good as the truth (the χ² of the seeded cracks) in
/// nine of ten, and how many of those also land within 2 % L / 0.05 is reported, not asserted:
/// beyond the search the noise decides.
#[test]
fn two_cracks_from_map_starts() {
    two_cracks(&[(16, 0.0), (16, 1e-3)]);
}

/// The same from 8 frequencies at 0.1 % noise, reported only (the data cannot carry two cracks
/// to 2 % of L; measured: the search at least as good as the truth in 9/10, within 2 % L and 0.05
/// in 1/10). Run with `cargo test --release --test suite -- --ignored two_cracks_from_8`.
#[test]
#[ignore = "a report, ~30 s"]
fn two_cracks_from_8_frequencies_report() {
    two_cracks(&[(8, 1e-3)]);
}

fn two_cracks(cases: &[(usize, f64)]) {
    let file = asymmetric();
    let rotor = file.build().unwrap();
    let options = identify::IdentifyOptions {
        cracks: identify::CrackCount::Auto,
        ..Default::default()
    };
    let param = identify::Parameterisation {
        cracks: 2,
        orientation: false,
        temperature: false,
        max_depth: 0.95,
    };
    for &(n, noise) in cases {
        let (mut recovered, mut searched) = (0, 0);
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let t = std::time::Instant::now();
        for pair in &PAIRS {
            let m = measured(&file, pair, n, noise, &mut seed);
            let id = identify::run(&rotor, &m, &options).unwrap();
            let (forward, _) = identify::Forward::new(&rotor, &m, param).unwrap();
            let truth: f64 = forward
                .residuals(&[pair[0].0, pair[0].1, pair[1].0, pair[1].1])
                .unwrap()
                .iter()
                .map(|r| r * r)
                .sum();
            let found = id.residual_rms.powi(2) * n as f64;
            let ok = id.cracks.len() == 2
                && id.cracks.iter().zip(pair).all(|(c, s)| {
                    (c.position - s.0).abs() < 0.02 && (c.depth_ratio - s.1).abs() < 0.05
                });
            recovered += usize::from(ok);
            searched += usize::from(found <= truth * (1.0 + 1e-6) + 1e-9);
            eprintln!(
                "n {n} noise {noise}: {pair:?} → {:?}, χ² {found:.2} (truth {truth:.2}), map {:?}",
                id.cracks
                    .iter()
                    .map(|c| (c.position, c.depth_ratio))
                    .collect::<Vec<_>>(),
                id.map_starts,
            );
        }
        eprintln!(
            "n {n} noise {noise}: recovered {recovered}/10, search at least as good as the truth \
             {searched}/10, {:.2} s per identification",
            t.elapsed().as_secs_f64() / 10.0
        );
        if noise == 0.0 {
            assert!(recovered >= 9, "noise-free: {recovered}/10");
        } else if n == 16 {
            assert!(
                searched >= 9,
                "the search missed the best fit: {searched}/10"
            );
        }
    }
}

/// The map of one seeded crack (α/R = 0.4, 16 frequencies) puts its largest loss on the cracked
/// element or a neighbour, noise-free and at 0.1 % noise; the exception measured is x = 0.45
/// noise-free, whose mirror 0.54 on this nearly symmetric rotor fits the linearised data about
/// as well (χ² 27.6 against a target of 26.3). At 0.1 % noise two of the six largest entries
/// (x = 0.45, 0.75) stay below twice their bootstrap spread and are not flagged.
#[test]
fn map_points_at_a_single_crack() {
    let file = asymmetric();
    let rotor = file.build().unwrap();
    let positions = [0.15, 0.3, 0.45, 0.6, 0.75, 0.85];
    for noise in [0.0, 1e-3] {
        let mut seed = 0x853c_49e6_748f_ea9bu64;
        let mut hits = 0;
        for x in positions {
            let m = measured(&file, &[(x, 0.4)], 16, noise, &mut seed);
            let map = damage_map(&rotor, &m, &DamageMapOptions::default()).unwrap();
            let top = map
                .elements
                .iter()
                .max_by(|a, b| (a.loss_v + a.loss_h).total_cmp(&(b.loss_v + b.loss_h)))
                .unwrap();
            let near = (top.middle - x).abs() <= 1.5 * top.length;
            hits += usize::from(near);
            eprintln!(
                "noise {noise} crack at {x}: largest loss {:.3}/{:.3} (V/H) at {:.2}, places {:?}, χ² {:.1} / {:.1}",
                top.loss_v,
                top.loss_h,
                top.middle,
                map.places
                    .iter()
                    .map(|p| (p.position, p.equivalent_depth_ratio))
                    .collect::<Vec<_>>(),
                map.chi2,
                map.chi2_target
            );
        }
        eprintln!(
            "noise {noise}: {hits}/{} on the crack or a neighbour",
            positions.len()
        );
        assert!(hits >= 5, "noise {noise}: {hits}/6");
    }
}

/// Healthy measurements with 0.1 % noise: the discrepancy principle leaves χ² at its 95 % point,
/// so most noisy healthy data are explained by no loss at all, and nothing is flagged.
#[test]
fn healthy_measurements_give_an_empty_map() {
    let file = asymmetric();
    let rotor = file.build().unwrap();
    let mut seed = 0xda3e_39cb_94b9_5bdbu64;
    let draws = 20;
    let mut empty = 0;
    for _ in 0..draws {
        let m = measured(&file, &[], 16, 1e-3, &mut seed);
        let map = damage_map(&rotor, &m, &DamageMapOptions::default()).unwrap();
        empty += usize::from(map.places.is_empty());
    }
    eprintln!("healthy: {empty}/{draws} maps without a flagged place");
    assert!(empty >= 18, "{empty}/{draws}");
    // noise-free: exactly zero
    let m = measured(&file, &[], 16, 0.0, &mut seed);
    let map = damage_map(&rotor, &m, &DamageMapOptions::default()).unwrap();
    assert!(
        map.elements
            .iter()
            .all(|e| e.loss_v == 0.0 && e.loss_h == 0.0)
    );
}

/// The clarabel QP against an independent solver: projected gradient on the same objective
/// ½‖Ax − b‖² + λ Σ ‖a_k‖ x_k over 0 ≤ x ≤ u (step 1/L, L = ‖A‖₂², run to a fixed point).
#[test]
fn qp_equals_projected_gradient() {
    let mut seed = 0x1234_5678_9abc_def1u64;
    let (rows, cols) = (12, 30);
    let a: Vec<Vec<f64>> = (0..rows)
        .map(|_| (0..cols).map(|_| gauss(&mut seed)).collect())
        .collect();
    let truth: Vec<f64> = (0..cols)
        .map(|k| if k % 7 == 3 { 0.8 } else { 0.0 })
        .collect();
    let b: Vec<f64> = a
        .iter()
        .map(|r| r.iter().zip(&truth).map(|(p, q)| p * q).sum::<f64>() + 0.05 * gauss(&mut seed))
        .collect();
    let (lambda, upper) = (0.3, 1.0);
    let x = nonnegative_l1_least_squares(&a, &b, lambda, upper).unwrap();
    let norms: Vec<f64> = (0..cols)
        .map(|k| a.iter().map(|r| r[k] * r[k]).sum::<f64>().sqrt())
        .collect();
    // L = largest eigenvalue of AᵀA by power iteration
    let ata = |v: &[f64]| -> Vec<f64> {
        let av: Vec<f64> = a
            .iter()
            .map(|r| r.iter().zip(v).map(|(p, q)| p * q).sum())
            .collect();
        (0..cols)
            .map(|k| a.iter().zip(&av).map(|(r, s)| r[k] * s).sum())
            .collect()
    };
    let mut v = vec![1.0; cols];
    let mut l = 0.0;
    for _ in 0..500 {
        let w = ata(&v);
        l = w.iter().map(|x| x * x).sum::<f64>().sqrt()
            / v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let n = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        v = w.iter().map(|x| x / n).collect();
    }
    let mut pg = vec![0.0; cols];
    for _ in 0..200_000 {
        let r: Vec<f64> = a
            .iter()
            .zip(&b)
            .map(|(row, bi)| row.iter().zip(&pg).map(|(p, q)| p * q).sum::<f64>() - bi)
            .collect();
        let grad: Vec<f64> = (0..cols)
            .map(|k| a.iter().zip(&r).map(|(row, ri)| row[k] * ri).sum::<f64>() + lambda * norms[k])
            .collect();
        pg = pg
            .iter()
            .zip(&grad)
            .map(|(x, g)| (x - g / l).clamp(0.0, upper))
            .collect();
    }
    let worst = x
        .iter()
        .zip(&pg)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "clarabel vs projected gradient: {worst:.2e}; support {:?}",
        (0..cols).filter(|&k| x[k] > 1e-6).collect::<Vec<_>>()
    );
    assert!(worst < 1e-6, "{worst}");
    // bad input is refused, not a panic
    assert!(nonnegative_l1_least_squares(&a, &b, f64::NAN, 1.0).is_err());
    assert!(nonnegative_l1_least_squares(&a, &b[..3], 0.1, 1.0).is_err());
    assert!(nonnegative_l1_least_squares(&a, &b, 0.1, 0.0).is_err());
}

/// The 95 % point of χ² against the tabulated values for 1…8 degrees of freedom and, by
/// Wilson–Hilferty, 12, 16 and 30 (21.026, 26.296, 43.773).
#[test]
fn chi2_quantile_matches_the_table() {
    let table = [3.841, 5.991, 7.815, 9.488, 11.070, 12.592, 14.067, 15.507];
    for (k, q) in table.iter().enumerate() {
        assert!(
            ((chi2_95(k + 1) - q) / q).abs() < 2e-3,
            "{} vs {q}",
            chi2_95(k + 1)
        );
    }
    for (n, q) in [(12, 21.026), (16, 26.296), (30, 43.773)] {
        assert!(
            (chi2_95(n) - q).abs() / q < 2e-3,
            "{n}: {} vs {q}",
            chi2_95(n)
        );
    }
}
