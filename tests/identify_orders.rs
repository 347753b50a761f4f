//! Crack identification from order tracks (`rotorcrack::analysis::identify::orders`): seeded
//! cracks recovered from noisy run-up tracks with an unknown unbalance, and healthy rotors
//! reported healthy.

use std::time::Instant;

use rotorcrack::analysis::harmonic_balance::{self, HarmonicBalanceOptions};
use rotorcrack::analysis::identify::CrackCount;
use rotorcrack::analysis::identify::orders::{OrderFitOptions, run};
use rotorcrack::analysis::order_tracks::OrderTracks;
use rotorcrack::analysis::stations;
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::model::definition::{CrackDefinition, RotorDefinition};
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;
use rotorcrack::units::rad_s_of_rpm;

/// A reproducible Gaussian stream (Box–Muller on a 64-bit linear congruential generator).
struct Gauss(u64);

impl Gauss {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn next(&mut self) -> f64 {
        (-2.0 * self.uniform().ln()).sqrt() * (std::f64::consts::TAU * self.uniform()).cos()
    }
}

/// Tracks of `def` with `cracks` (x/L, α/R, θ deg each), 1e-4 kg m at `unbalance_deg` on the disk,
/// 2 % damping, 1000 → 3500 rpm at 50 speeds, orders 1..3 at every station, with white noise of
/// σ = `sigma_m` on each vector part (and that σ stated).
fn noisy_tracks(
    def: &RotorDefinition,
    cracks: &[(f64, f64, f64)],
    unbalance_deg: f64,
    sigma_m: f64,
    seed: u64,
) -> OrderTracks {
    let mut def = def.clone();
    for &(x, d, theta) in cracks {
        def.cracks.push(CrackDefinition {
            position_m: x * def.length_m,
            depth_ratio: d,
            orientation_rad: theta.to_radians(),
        });
    }
    let rotor = Rotor::new(def).unwrap();
    let speeds_rpm: Vec<f64> = (0..50).map(|i| 1000.0 + 2500.0 * i as f64 / 49.0).collect();
    let mut o =
        HarmonicBalanceOptions::new(speeds_rpm.iter().map(|r| rad_s_of_rpm(*r)).collect(), 0.02);
    o.harmonics = 5;
    o.unbalance = vec![Unbalance {
        node: stations::reference_node(&rotor),
        amount_kg_m: 1e-4,
        phase_rad: unbalance_deg.to_radians(),
    }];
    let mut tracks = harmonic_balance::run(&rotor, &o)
        .unwrap()
        .tracks(&rotor, &speeds_rpm);
    tracks.points.retain(|p| p.order <= 3);
    let mut g = Gauss(seed);
    for p in &mut tracks.points {
        let x = p.vector() + faer::c64::new(sigma_m * g.next(), sigma_m * g.next());
        p.amplitude_m = x.norm();
        p.phase_deg = x.arg().to_degrees();
        p.std_m = sigma_m;
    }
    tracks
}

fn options() -> OrderFitOptions {
    OrderFitOptions {
        damping_ratio: 0.02,
        cracks: CrackCount::Auto,
        ..OrderFitOptions::default()
    }
}

/// A small crack (α/R 0.2) at three positions and orientations, unknown unbalance, 1 nm of noise
/// on each vector part (60 dB below the 1X peak): located within 2 % of L and sized within 0.03,
/// the truth inside 3σ.
#[test]
fn small_cracks_are_recovered_from_run_up_tracks() {
    let def = ModelFile::default_model().definition().unwrap();
    for (i, &(x, d, theta, ub)) in [
        (0.3, 0.2, 40.0, 70.0),
        (0.62, 0.2, 200.0, -30.0),
        (0.8, 0.25, 110.0, 150.0),
    ]
    .iter()
    .enumerate()
    {
        let tracks = noisy_tracks(&def, &[(x, d, theta)], ub, 1e-9, 11 + i as u64);
        let start = Instant::now();
        let id = run(&def, &tracks, &options()).unwrap();
        let secs = start.elapsed().as_secs_f64();
        assert_eq!(id.cracks.len(), 1, "{x}: {id:?}");
        let c = &id.cracks[0];
        println!(
            "x {x} α/R {d} θ {theta}: fitted x {:.4} ± {:.1e}, α/R {:.4} ± {:.1e}, θ {:?} ± {:?}, \
             χ²/n {:.2}, {} solves, {secs:.2} s",
            c.position,
            c.position_std,
            c.depth_ratio,
            c.depth_ratio_std,
            c.orientation_deg,
            c.orientation_deg_std,
            id.residual_rms.powi(2),
            id.forward_solves
        );
        assert!((c.position - x).abs() < 0.02, "position {c:?}");
        assert!((c.depth_ratio - d).abs() < 0.03, "depth {c:?}");
        assert!(
            (c.position - x).abs() < 3.0 * c.position_std + 1e-6,
            "{c:?}"
        );
        assert!(
            (c.depth_ratio - d).abs() < 3.0 * c.depth_ratio_std + 1e-6,
            "{c:?}"
        );
        let u = &id.unbalance[0];
        assert!((u.amount_kg_m / 1e-4 - 1.0).abs() < 0.05, "{u:?}");
    }
}

/// Healthy rotors at three unbalance phases: no crack reported.
#[test]
fn healthy_rotors_are_reported_healthy() {
    let def = ModelFile::default_model().definition().unwrap();
    for (i, ub) in [0.0, 120.0, 250.0].iter().enumerate() {
        let tracks = noisy_tracks(&def, &[], *ub, 1e-9, 100 + i as u64);
        let id = run(&def, &tracks, &options()).unwrap();
        println!("healthy, unbalance at {ub}°: {:?}", id.model_selection);
        assert!(id.cracks.is_empty(), "{id:?}");
    }
}

/// Tracks of a run-up the identification model did not make: simulated by the time core
/// (1200 → 3000 rpm in 12 s, 2 kHz) on a mesh twice as fine (50 elements) with both bearings 5 %
/// stiffer than the model says, `unbalance_deg` for the disk's 1e-4 kg m, white noise 60 dB
/// below the largest swing on every channel (seeded), tracked by `order_tracking` with its
/// default linear envelope.
fn time_domain_run_up(
    model: &RotorDefinition,
    crack: Option<(f64, f64, f64)>,
    unbalance_deg: f64,
    seed: u64,
) -> OrderTracks {
    use rotorcrack::analysis::order_tracks::Direction;
    use rotorcrack::analysis::transient::{
        self, InitialState, SimulationOptions, TransientOptions,
    };
    use rotorcrack::order_tracking::{Channel, TrackingOptions, track};
    let mut truth = model.clone();
    truth.elements = 50;
    for (_, b) in truth.bearings.iter_mut() {
        for c in b.coefficients.iter_mut() {
            c.stiffness_n_m *= 1.05;
        }
    }
    if let Some((x, depth, theta_deg)) = crack {
        truth.cracks.push(CrackDefinition {
            position_m: x * truth.length_m,
            depth_ratio: depth,
            orientation_rad: theta_deg.to_radians(),
        });
    }
    let rotor = Rotor::new(truth).unwrap();
    assert!(rotor.element_count() >= 50);
    let options = TransientOptions {
        simulation: SimulationOptions {
            gravity: true,
            unbalance: vec![Unbalance {
                node: stations::reference_node(&rotor),
                amount_kg_m: 1e-4,
                phase_rad: unbalance_deg.to_radians(),
            }],
            damping_ratio: 0.02,
            initial: InitialState::Static,
            initial_speed_rad_s: rad_s_of_rpm(1200.0),
            reduced_modes: 0,
            kept_nodes: Vec::new(),
        },
        final_speed_rad_s: rad_s_of_rpm(3000.0),
        duration_s: 12.0,
        step_s: 1e-4,
        sample_every: 5,
        impulse: None,
    };
    let record = transient::run(&rotor, &options).unwrap();
    let time: Vec<f64> = record.samples.iter().map(|o| o.time_s).collect();
    let angle: Vec<f64> = record.samples.iter().map(|o| o.angle_rad).collect();
    let mut channels = Vec::new();
    for d in [Direction::V, Direction::W] {
        channels.push(Channel {
            sensor: "disk1".into(),
            direction: d,
            samples_m: record
                .samples
                .iter()
                .map(|o| o.probe_displacement_m[d.index()])
                .collect(),
        });
        for b in 0..2 {
            channels.push(Channel {
                sensor: format!("bearing{}", b + 1),
                direction: d,
                samples_m: record
                    .samples
                    .iter()
                    .map(|o| o.bearing_displacement_m[b][d.index()])
                    .collect(),
            });
        }
    }
    let swing = channels
        .iter()
        .map(|c| {
            let mean = c.samples_m.iter().sum::<f64>() / c.samples_m.len() as f64;
            c.samples_m
                .iter()
                .map(|v| (v - mean).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    let mut gauss = Gauss(seed);
    for c in channels.iter_mut() {
        for v in c.samples_m.iter_mut() {
            *v += 1e-3 * swing * gauss.next();
        }
    }
    track(
        &time,
        &angle,
        &channels,
        &TrackingOptions::default(),
        Vec::new(),
        "run-up",
    )
    .unwrap()
}

/// The whole chain on data the identification model did not make ([`time_domain_run_up`]),
/// fitted with one stiffness scale per bearing on the 25-element model: α/R 0.2 at 0.4 L, mouth
/// at 60°. Measured: x 0.4002, α/R 0.2000, θ 59.94°, bearing scales 1.0507 and 1.0506, χ²/n
/// 0.15. Without the bearing scales such data put the crack 3.5 % of L off; without the run-up's
/// lag in σ (`change_weight` 0, Python on a seed of its own) 3.1 % off with χ²/n 840
/// (docs/orders.md lists how far each model error moves the estimate).
#[test]
fn time_domain_run_up_on_another_mesh_with_stiffer_bearings() {
    let model = ModelFile::default_model().definition().unwrap();
    let tracks = time_domain_run_up(&model, Some((0.4, 0.2, 60.0)), 0.0, 11);
    let fit = OrderFitOptions {
        fit_bearings: true,
        ..options_auto()
    };
    let start = Instant::now();
    let id = run(&model, &tracks, &fit).unwrap();
    let c = &id.cracks[0];
    println!(
        "finer mesh, bearings +5 %, 60 dB noise: x {:.4}, α/R {:.4}, θ {:?}, bearings {:?}, \
         χ²/n {:.2}, {:.1} s",
        c.position,
        c.depth_ratio,
        c.orientation_deg,
        id.bearing_scales,
        id.residual_rms.powi(2),
        start.elapsed().as_secs_f64()
    );
    assert!((c.position - 0.4).abs() < 0.02, "{c:?}");
    assert!((c.depth_ratio - 0.2).abs() < 0.03, "{c:?}");
    let theta = c.orientation_deg.expect("orientation identified");
    assert!((theta - 60.0).abs() < 5.0, "{theta}");
    for (s, _) in &id.bearing_scales {
        assert!((s - 1.05).abs() < 0.02, "{:?}", id.bearing_scales);
    }
}

/// A healthy rotor on the same kind of data (finer mesh, bearings +5 %, 60 dB noise) is reported
/// healthy by BIC. With the constant-envelope tracking of before, a run-up's changing 1X leaked
/// into 2X and 3X and a small crack near a bearing "explained" it (3 of 3 healthy runs reported
/// a crack). The run-up PoD study (docs/python.md) repeats this on 20 healthy machines: none
/// reported cracked.
#[test]
fn a_healthy_time_domain_run_up_is_reported_healthy() {
    let model = ModelFile::default_model().definition().unwrap();
    let phase = 135.0;
    let tracks = time_domain_run_up(&model, None, phase, 22);
    let fit = OrderFitOptions {
        fit_bearings: true,
        ..options_auto()
    };
    let id = run(&model, &tracks, &fit).unwrap();
    println!(
        "healthy, unbalance at {phase}°: {} crack(s), χ² {:?}",
        id.cracks.len(),
        id.model_selection
            .iter()
            .map(|m| (m.cracks, m.chi2, m.bic))
            .collect::<Vec<_>>()
    );
    assert!(id.cracks.is_empty(), "{:?}", id.cracks);
}

/// Two cracks (α/R 0.3 at 0.25 L and 0.72 L, mouths at 30° and 200°) in noisy tracks of the
/// model's own kind: `Auto` finds that one crack leaves a misfit far beyond the noise, fits a
/// second, and BIC keeps both, each within 2 % of L and 0.03 in depth.
#[test]
fn two_cracks_are_recovered_from_run_up_tracks() {
    let def = ModelFile::default_model().definition().unwrap();
    let truth = [(0.25, 0.3, 30.0), (0.72, 0.3, 200.0)];
    let tracks = noisy_tracks(&def, &truth, 45.0, 1e-9, 7);
    let start = Instant::now();
    // 24 of the 50 speeds keep the test short (the fit's cost grows with the speeds)
    let fit = OrderFitOptions {
        max_speeds: 24,
        ..options()
    };
    let id = run(&def, &tracks, &fit).unwrap();
    println!(
        "two cracks: {:?}, selection {:?}, {:.1} s",
        id.cracks
            .iter()
            .map(|c| (c.position, c.depth_ratio, c.orientation_deg))
            .collect::<Vec<_>>(),
        id.model_selection
            .iter()
            .map(|m| (m.cracks, m.chi2, m.bic))
            .collect::<Vec<_>>(),
        start.elapsed().as_secs_f64()
    );
    assert_eq!(id.cracks.len(), 2, "{id:?}");
    for (c, (x, d, _)) in id.cracks.iter().zip(truth) {
        assert!((c.position - x).abs() < 0.02, "{c:?}");
        assert!((c.depth_ratio - d).abs() < 0.03, "{c:?}");
    }
}

/// One crack in tracks made on a mesh twice as fine with both bearings 5 % stiffer (the model's
/// error; 1 nm of noise): one crack leaves a misfit far beyond the noise, so `Auto` tries a
/// second; it explains too little of that misfit to be kept, and one crack is reported, near its
/// place (measured on 24 speeds: 8 % of the misfit, and x/L 0.613). (A finer mesh alone leaves χ²/n ≈ 1: no second crack is tried.)
#[test]
fn model_error_is_not_taken_for_a_second_crack() {
    let def = ModelFile::default_model().definition().unwrap();
    let mut fine = def.clone();
    fine.elements = 50;
    for (_, b) in fine.bearings.iter_mut() {
        for c in b.coefficients.iter_mut() {
            c.stiffness_n_m *= 1.05;
        }
    }
    let tracks = noisy_tracks(&fine, &[(0.6, 0.3, 120.0)], -60.0, 1e-9, 5);
    let start = Instant::now();
    let fit = OrderFitOptions {
        max_speeds: 24,
        ..options()
    };
    let id = run(&def, &tracks, &fit).unwrap();
    println!(
        "one crack, finer mesh, bearings +5 %: {:?}, selection {:?}, warnings {:?}, {:.1} s",
        id.cracks
            .iter()
            .map(|c| (c.position, c.depth_ratio))
            .collect::<Vec<_>>(),
        id.model_selection
            .iter()
            .map(|m| (m.cracks, m.chi2, m.bic))
            .collect::<Vec<_>>(),
        id.warnings,
        start.elapsed().as_secs_f64()
    );
    assert_eq!(id.cracks.len(), 1, "{:?}", id.cracks);
    // measured 0.613: the stiffer bearings move it (`fit_bearings` takes that out, see
    // time_domain_run_up_on_another_mesh_with_stiffer_bearings)
    assert!(
        (id.cracks[0].position - 0.6).abs() < 0.05,
        "{:?}",
        id.cracks
    );
    assert!(
        id.warnings.iter().any(|w| w.contains("second crack")),
        "{:?}",
        id.warnings
    );
}

fn options_auto() -> OrderFitOptions {
    options()
}

/// Orders and a tap test in one fit: a run-up's tracks (10 nm of noise, so the orders alone
/// leave a visible σ) and six standstill frequencies (1e-4 relative noise) of the same crack,
/// the machine standing at the keyphasor mark for the tap test. Both fits find the crack; the
/// joint fit's Cramér–Rao σ is smaller in position and in depth than that of the orders alone,
/// and every frequency is counted in the residuals.
#[test]
fn orders_and_standstill_frequencies_in_one_fit() {
    use rotorcrack::analysis::identify::Measurements;
    use rotorcrack::analysis::identify::orders::StandstillFrequencies;
    let def = ModelFile::default_model().definition().unwrap();
    let truth = (0.35, 0.3, 100.0);
    let tracks = noisy_tracks(&def, &[truth], 20.0, 1e-8, 3);
    let mut g = Gauss(9);
    let measurements = Measurements {
        speed_rpm: 0.0,
        relative_std: 1e-4,
        healthy_hz: Some(crate::common::standstill_hz(&def, None, 6)),
        cracked_hz: crate::common::standstill_hz(
            &def,
            Some((truth.0, truth.1, truth.2.to_radians())),
            6,
        )
        .into_iter()
        .map(|f| f * (1.0 + 1e-4 * g.next()))
        .collect(),
        ..Default::default()
    };
    let alone = run(&def, &tracks, &options()).unwrap();
    let joint_options = OrderFitOptions {
        frequencies: Some(StandstillFrequencies {
            measurements,
            shaft_angle_rad: Some(0.0),
        }),
        ..options()
    };
    let joint = run(&def, &tracks, &joint_options).unwrap();
    let (a, j) = (&alone.cracks[0], &joint.cracks[0]);
    println!(
        "orders alone: x {:.4} ± {:.1e}, α/R {:.4} ± {:.1e}; with 6 frequencies: x {:.4} ± {:.1e}, \
         α/R {:.4} ± {:.1e}, χ²/n {:.2}",
        a.position,
        a.position_std,
        a.depth_ratio,
        a.depth_ratio_std,
        j.position,
        j.position_std,
        j.depth_ratio,
        j.depth_ratio_std,
        joint.residual_rms.powi(2)
    );
    assert_eq!(joint.frequencies, 6);
    assert_eq!(joint.residuals, alone.residuals + 6);
    for c in [a, j] {
        assert!((c.position - truth.0).abs() < 0.02, "{c:?}");
        assert!((c.depth_ratio - truth.1).abs() < 0.03, "{c:?}");
    }
    assert!(j.position_std < a.position_std, "{j:?} {a:?}");
    assert!(j.depth_ratio_std < a.depth_ratio_std, "{j:?} {a:?}");
}
