//! Identification beyond one open crack: the eigenvalue-sensitivity Jacobian against finite
//! differences, two cracks, the number of cracks chosen by the data, a temperature rise fitted
//! with a crack, a partly open crack's orientation on a rotor whose planes differ, a finer mesh
//! than the fitting model, and the whole chain from vibration signals.

use crate::common::gauss;
use rotorcrack::analysis::identify::{
    self, CrackCount, Forward, IdentifyOptions, Measurements, Parameterisation,
};
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::{Coefficient, ModelFile};
use rotorcrack::model::rotor::Rotor;

/// The paper rotor with its disk moved off midspan (no mirror symmetry).
fn asymmetric() -> ModelFile {
    let mut f = ModelFile::default_model();
    f.disks[0].position = Some(0.4);
    f
}

/// (position, depth, orientation [deg]).
type Seed = (f64, f64, f64);

fn cracked(file: &ModelFile, cracks: &[Seed]) -> Rotor {
    let mut def = file.definition().unwrap();
    for &(x, d, t) in cracks {
        def.cracks.push(CrackDefinition {
            position_m: x * def.length_m,
            depth_ratio: d,
            orientation_rad: t.to_radians(),
        });
    }
    Rotor::new(def).unwrap()
}

fn lowest_hz(rotor: &Rotor, n: usize) -> Vec<f64> {
    analyse(rotor, 0.0, n, Solver::Krylov)
        .unwrap()
        .modes
        .iter()
        .map(|m| m.frequency_hz)
        .collect()
}

fn minimal(cracked_hz: Vec<f64>) -> Measurements {
    Measurements {
        relative_std: 1e-3,
        cracked_hz,
        ..Default::default()
    }
}

/// dω/dp from φᵀ(∂K/∂p − ω²∂M/∂p)φ (assembled-matrix differences, one eigen-solve) equals the
/// central difference of two eigen-solves, for positions, depths, orientations of two partly
/// open cracks and a temperature rise on the graded shaft.
#[test]
fn sensitivity_jacobian_equals_finite_differences() {
    let file = asymmetric();
    let truth = cracked(&file, &[(0.3, 0.5, 180.0), (0.7, 0.4, 120.0)]);
    let m = minimal(lowest_hz(&truth, 8));
    let param = Parameterisation {
        cracks: 2,
        orientation: true,
        temperature: true,
        max_depth: 0.95,
    };
    let rotor = file.build().unwrap();
    let (forward, _) = Forward::new(&rotor, &m, param).unwrap();
    for p in [
        vec![0.31, 0.45, 2.5, 0.66, 0.35, 2.0, 40.0],
        vec![0.55, 0.6, 1.2, 0.8, 0.2, 3.6, 150.0],
    ] {
        let s = forward.sensitivity_jacobian(&p).unwrap().expect("applies");
        let d = forward.difference_jacobian(&p).unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..p.len() {
            let scale = d.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
            let mut col: f64 = 0.0;
            for (rs, rd) in s.iter().zip(&d) {
                col = col.max((rs[k] - rd[k]).abs() / scale);
            }
            eprintln!("  parameter {k}: {col:.2e} (column scale {scale:.3e} Hz)");
            worst = worst.max(col);
        }
        eprintln!("p = {p:?}: largest difference {worst:.2e} of the column scale");
        // measured 1.6e-6 and 6.5e-6 (positions; the difference quotient itself errs by ~1e-6
        // there), 1e-7 for the other columns
        assert!(worst < 2e-5, "{worst}");
    }
}

/// Two cracks of different depths from the eight lowest frequencies of both planes: both
/// recovered; noise-free to 1e-4.
#[test]
fn two_cracks_are_recovered() {
    let file = asymmetric();
    let seeded = [(0.25, 0.6, 180.0), (0.7, 0.4, 180.0)];
    let m = minimal(lowest_hz(&cracked(&file, &seeded), 8));
    let options = IdentifyOptions {
        cracks: CrackCount::Two,
        ..IdentifyOptions::default()
    };
    let id = identify::run(&file.build().unwrap(), &m, &options).unwrap();
    eprintln!(
        "two cracks: {:?}, rms {:.2e}, {} solves, {} alternatives",
        id.cracks
            .iter()
            .map(|c| (c.position, c.depth_ratio))
            .collect::<Vec<_>>(),
        id.residual_rms,
        id.forward_solves,
        id.alternatives.len()
    );
    for a in &id.alternatives {
        eprintln!(
            "  alternative {:?} rms {:.3}",
            a.cracks
                .iter()
                .map(|c| (c.position, c.depth_ratio))
                .collect::<Vec<_>>(),
            a.residual_rms
        );
    }
    assert_eq!(id.cracks.len(), 2);
    for (c, s) in id.cracks.iter().zip(&seeded) {
        assert!((c.position - s.0).abs() < 1e-4, "{c:?} vs {s:?}");
        assert!((c.depth_ratio - s.1).abs() < 1e-4, "{c:?} vs {s:?}");
    }
}

/// `CrackCount::Auto`: a healthy rotor (with noise) is reported healthy, one crack as one, two
/// as two (information criterion over 0, 1, 2 cracks).
#[test]
fn number_of_cracks_is_chosen_by_the_data() {
    let file = asymmetric();
    let options = IdentifyOptions {
        cracks: CrackCount::Auto,
        ..IdentifyOptions::default()
    };
    let mut seed = 0x9e3779b97f4a7c15u64;
    for (seeded, expect) in [
        (vec![], 0),
        (vec![(0.3, 0.55, 180.0)], 1),
        (vec![(0.25, 0.6, 180.0), (0.7, 0.5, 180.0)], 2),
    ] {
        let clean = lowest_hz(&cracked(&file, &seeded), 8);
        let mut noisy: Vec<f64> = clean
            .iter()
            .map(|f| f * (1.0 + 2e-4 * gauss(&mut seed)))
            .collect();
        noisy.sort_by(f64::total_cmp);
        let mut m = minimal(noisy);
        m.relative_std = 2e-4;
        let id = identify::run(&file.build().unwrap(), &m, &options).unwrap();
        eprintln!(
            "{} seeded: chose {} ({:?})",
            seeded.len(),
            id.cracks.len(),
            id.model_selection
                .iter()
                .map(|c| (c.cracks, c.bic))
                .collect::<Vec<_>>()
        );
        assert_eq!(id.cracks.len(), expect, "{:?}", id.model_selection);
    }
}

/// An unknown uniform temperature rise (200 K on the graded shaft) fitted together with one
/// crack; without fitting it, the crack estimate is biased.
#[test]
fn temperature_rise_is_fitted_with_the_crack() {
    let file = asymmetric();
    let mut hot = file.clone();
    hot.material.temperature_rise_k = Some(200.0);
    let m = minimal(lowest_hz(&cracked(&hot, &[(0.3, 0.5, 180.0)]), 8));
    let options = IdentifyOptions {
        fit_temperature: true,
        ..IdentifyOptions::default()
    };
    let id = identify::run(&file.build().unwrap(), &m, &options).unwrap();
    let c = &id.cracks[0];
    eprintln!(
        "with temperature: x {:.5} d {:.5} ΔT {:?} ± {:?}, rms {:.2e}",
        c.position,
        c.depth_ratio,
        id.temperature_rise_k,
        id.temperature_rise_k_std,
        id.residual_rms
    );
    assert!((c.position - 0.3).abs() < 1e-4 && (c.depth_ratio - 0.5).abs() < 1e-4);
    assert!((id.temperature_rise_k.unwrap() - 200.0).abs() < 1e-2);
    let blind = identify::run(&file.build().unwrap(), &m, &IdentifyOptions::default()).unwrap();
    eprintln!(
        "without: x {:.4} d {:.4}, rms {:.1}",
        blind.cracks[0].position, blind.cracks[0].depth_ratio, blind.residual_rms
    );
    // the crack alone cannot explain the data: the misfit is several times the noise, and the
    // crack it reports is off (measured: rms 4.6, x 0.322, α/R 0.656)
    assert!(
        blind.residual_rms > 3.0,
        "the misfit shows: {}",
        blind.residual_rms
    );
    assert!((blind.cracks[0].depth_ratio - 0.5).abs() > 0.05);
}

/// A partly open crack (θ = 120°, the physics-based breathing law) on a rotor whose bearings are
/// stiffer vertically than horizontally: its orientation is identifiable and recovered, up to
/// the mirror θ ↔ 360° − θ (reflection z → −z leaves a rotor with diagonal bearings unchanged),
/// which must then be listed as an alternative.
#[test]
fn orientation_of_a_partly_open_crack_on_an_anisotropic_rotor() {
    let mut file = asymmetric();
    for b in &mut file.bearings {
        let Coefficient::Value(k) = b.kvv_n_m else {
            panic!("constant bearings")
        };
        b.kww_n_m = Coefficient::Value(0.5 * k);
    }
    let m = minimal(lowest_hz(&cracked(&file, &[(0.3, 0.6, 120.0)]), 8));
    let options = IdentifyOptions {
        fit_orientation: true,
        ..IdentifyOptions::default()
    };
    let id = identify::run(&file.build().unwrap(), &m, &options).unwrap();
    let c = &id.cracks[0];
    eprintln!(
        "orientation: x {:.5} d {:.5} θ {:?} ± {:?}; alternatives {:?}",
        c.position,
        c.depth_ratio,
        c.orientation_deg,
        c.orientation_deg_std,
        id.alternatives
            .iter()
            .map(|a| (
                a.cracks[0].position,
                a.cracks[0].orientation_deg,
                a.residual_rms
            ))
            .collect::<Vec<_>>()
    );
    assert!(c.identifiable.orientation);
    let theta = c.orientation_deg.unwrap();
    assert!((c.position - 0.3).abs() < 1e-4 && (c.depth_ratio - 0.6).abs() < 1e-4);
    let mirror = if (theta - 120.0).abs() < 1e-2 {
        240.0
    } else {
        120.0
    };
    assert!(
        (theta - 120.0).abs() < 1e-2 || (theta - 240.0).abs() < 1e-2,
        "θ = {theta}"
    );
    assert!(
        id.alternatives.iter().any(|a| a.cracks[0]
            .orientation_deg
            .is_some_and(|t| (t - mirror).abs() < 1e-2)),
        "mirror {mirror}° not listed"
    );
}

/// Measurements from a 60-element mesh, identified with the 25-element model: the mesh's own
/// frequency error is small against 0.1 % noise, so the truth stays inside the reported 3σ as
/// often as with a matching model (measured 39 of 40), and noise-free data are recovered within
/// the bounds of 1 % of L and 0.03 in depth (measured: 6.7e-3 L and 3.5e-3 at worst
/// over five cracks; the bias is the mesh error).
#[test]
fn finer_mesh_measurements_fit_the_coarser_model() {
    let file = asymmetric();
    let mut fine = file.clone();
    fine.shaft.elements = Some(60);
    let (mut covered, trials) = (0, 40);
    let mut seed = 0x1234_5678_9abc_def1u64;
    let mut worst_clean: (f64, f64) = (0.0, 0.0);
    for t in 0..trials {
        let x = 0.1 + 0.8 * (t as f64 + 0.5) / trials as f64;
        let d = 0.3 + 0.5 * ((t * 7) % 10) as f64 / 10.0;
        let clean = lowest_hz(&cracked(&fine, &[(x, d, 180.0)]), 8);
        if t % 8 == 0 {
            let id = identify::run(
                &file.build().unwrap(),
                &minimal(clean.clone()),
                &IdentifyOptions::default(),
            )
            .unwrap();
            // the estimate, or the listed alternative nearest the truth (this rotor is nearly
            // symmetric: its mirror solution fits within the noise)
            let nearest = std::iter::once(&id.cracks[0])
                .chain(id.alternatives.iter().map(|a| &a.cracks[0]))
                .map(|c| ((c.position - x).abs(), (c.depth_ratio - d).abs()))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap();
            worst_clean.0 = worst_clean.0.max(nearest.0);
            worst_clean.1 = worst_clean.1.max(nearest.1);
        }
        let mut noisy: Vec<f64> = clean
            .iter()
            .map(|f| f * (1.0 + 1e-3 * gauss(&mut seed)))
            .collect();
        noisy.sort_by(f64::total_cmp);
        let id = identify::run(
            &file.build().unwrap(),
            &minimal(noisy),
            &IdentifyOptions::default(),
        )
        .unwrap();
        let within = |c: &rotorcrack::analysis::identify::CrackEstimate| {
            (c.position - x).abs() <= 3.0 * c.position_std
                && (c.depth_ratio - d).abs() <= 3.0 * c.depth_ratio_std
        };
        if within(&id.cracks[0]) || id.alternatives.iter().any(|a| within(&a.cracks[0])) {
            covered += 1;
        }
    }
    eprintln!(
        "60-element data, 25-element model: noise-free error ≤ {:.2e} L, {:.2e} in depth; \
         truth within 3σ in {covered}/{trials} at 0.1 % noise",
        worst_clean.0, worst_clean.1
    );
    assert!(
        worst_clean.0 < 0.01 && worst_clean.1 < 0.03,
        "{worst_clean:?}"
    );
    assert!(covered >= 38, "{covered} of {trials}");
}

/// The whole chain from vibration signals: the time-domain core rings a cracked rotor down
/// after a kick at the disk, the spectrum peaks of the disk's v and w signals (V and H plane,
/// interpolated, with their uncertainty) go in as sensor peaks (the path `spectrum --json` takes), and the crack comes
/// out. Newmark's known period error ((2/h)·atan(ωh/2), up to 3e-3 at the fourth mode) is taken
/// out of the peak frequencies first: it belongs to the synthetic signal, not to the method.
#[test]
fn crack_is_identified_from_simulated_signals() {
    use rotorcrack::analysis::transient::ring_down::RingDown;
    use rotorcrack::signal::PeakOptions;
    let file = asymmetric();
    let (x, d) = (0.3, 0.6);
    let mut def = file.definition().unwrap();
    def.cracks.push(CrackDefinition {
        position_m: x * def.length_m,
        depth_ratio: d,
        orientation_rad: std::f64::consts::PI,
    });
    def.crack_model.breathing = rotorcrack::crack::breathing::BreathingLaw::Open;
    let rotor = Rotor::new(def).unwrap();
    let test = RingDown::default();
    let signals = test.run(&rotor).unwrap();
    let options = PeakOptions {
        min_relative: 1e-3,
        min_frequency_hz: 10.0,
        max_peaks: 4,
    };
    let m = Measurements::from_sensor_peaks(&test.sensor_peaks(&signals, &options).unwrap());
    let id = identify::run(&file.build().unwrap(), &m, &IdentifyOptions::default()).unwrap();
    let c = &id.cracks[0];
    eprintln!(
        "{} peaks {:?}\n → x {:.4} ± {:.4}, α/R {:.4} ± {:.4}, rms {:.2}",
        m.peaks.len(),
        m.peaks
            .iter()
            .map(|p| (p.cracked_hz, p.plane))
            .collect::<Vec<_>>(),
        c.position,
        c.position_std,
        c.depth_ratio,
        c.depth_ratio_std,
        id.residual_rms
    );
    let within = |c: &rotorcrack::analysis::identify::CrackEstimate| {
        (c.position - x).abs() <= 3.0 * c.position_std.max(1e-3)
            && (c.depth_ratio - d).abs() <= 3.0 * c.depth_ratio_std.max(1e-3)
    };
    assert!(
        within(c) || id.alternatives.iter().any(|a| within(&a.cracks[0])),
        "{c:?}"
    );
    assert!((c.position - x).abs() < 0.02 && (c.depth_ratio - d).abs() < 0.03);
}

/// Two cracks on the symmetric paper rotor: the mirror solution (x → 1 − x for both) fits the
/// standstill frequencies exactly as well and must be listed.
#[test]
fn two_cracks_on_a_symmetric_rotor_list_the_mirror() {
    let file = ModelFile::default_model();
    let seeded = [(0.25, 0.6, 180.0), (0.7, 0.4, 180.0)];
    let m = minimal(lowest_hz(&cracked(&file, &seeded), 8));
    let options = IdentifyOptions {
        cracks: CrackCount::Two,
        ..IdentifyOptions::default()
    };
    let id = identify::run(&file.build().unwrap(), &m, &options).unwrap();
    let solutions: Vec<Vec<(f64, f64)>> = std::iter::once(&id.cracks)
        .chain(id.alternatives.iter().map(|a| &a.cracks))
        .map(|cs| cs.iter().map(|c| (c.position, c.depth_ratio)).collect())
        .collect();
    eprintln!("symmetric rotor, two cracks: {solutions:?}");
    let has = |want: [(f64, f64); 2]| {
        solutions.iter().any(|s| {
            s.len() == 2
                && s.iter()
                    .zip(&want)
                    .all(|(a, b)| (a.0 - b.0).abs() < 1e-3 && (a.1 - b.1).abs() < 1e-3)
        })
    };
    assert!(has([(0.25, 0.6), (0.7, 0.4)]), "truth missing");
    assert!(has([(0.3, 0.4), (0.75, 0.6)]), "mirror missing");
}

/// The full measurement form with spinning data: four standstill peaks and four peaks at
/// 3000 rpm labelled by whirl direction (matched to the model's forward/backward modes there;
/// the Jacobian falls back to differences of the eigen-solves for the complex modes).
#[test]
fn spinning_peaks_with_whirl_labels_are_fitted() {
    use rotorcrack::analysis::identify::measurement::{MeasuredPeak, WhirlLabel};
    use rotorcrack::analysis::modal::Whirl;
    let file = asymmetric();
    let rotor = cracked(&file, &[(0.35, 0.55, 180.0)]);
    let mut peaks: Vec<MeasuredPeak> = lowest_hz(&rotor, 4)
        .into_iter()
        .map(|f| MeasuredPeak {
            cracked_hz: f,
            healthy_hz: None,
            std_hz: None,
            plane: None,
            whirl: None,
            speed_rpm: 0.0,
            mode: None,
        })
        .collect();
    let spinning = analyse(
        &rotor,
        3000.0 * std::f64::consts::PI / 30.0,
        4,
        Solver::Krylov,
    )
    .unwrap();
    for m in &spinning.modes {
        let whirl = match m.whirl {
            Whirl::Forward => WhirlLabel::Forward,
            Whirl::Backward => WhirlLabel::Backward,
            Whirl::None => panic!("a spinning rotor's modes whirl"),
        };
        peaks.push(MeasuredPeak {
            cracked_hz: m.frequency_hz,
            healthy_hz: None,
            std_hz: Some(1e-3 * m.frequency_hz),
            plane: None,
            whirl: Some(whirl),
            speed_rpm: 3000.0,
            mode: None,
        });
    }
    let m = Measurements {
        relative_std: 1e-3,
        peaks,
        ..Default::default()
    };
    let id = identify::run(&file.build().unwrap(), &m, &IdentifyOptions::default()).unwrap();
    let c = &id.cracks[0];
    eprintln!(
        "spinning + standstill: x {:.6} d {:.6}, rms {:.1e}, {} solves",
        c.position, c.depth_ratio, id.residual_rms, id.forward_solves
    );
    assert!((c.position - 0.35).abs() < 1e-4 && (c.depth_ratio - 0.55).abs() < 1e-4);
    assert_eq!(id.fitted_hz.len(), 8);
}
