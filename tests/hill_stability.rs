//! Stability of the periodic solution by Hill's method
//! (`rotorcrack::analysis::harmonic_balance::hill`) against references that share no solver
//! with it:
//! * without a crack the Floquet exponents are the rotor's eigenvalues (mod iΩ): a dense
//!   state-space eigen-solve of the full model;
//! * with a crack, the monodromy matrix over one revolution of the same reduced model (a
//!   check of the truncation in harmonics and of the selection of the exponents);
//! * the time core: at a speed Hill flags unstable, a Newmark run at constant speed grows at
//!   Hill's rate; at speeds flagged stable it does not grow.

use faer::c64;
use rotorcrack::analysis::damping::structural_matrix;
use rotorcrack::analysis::harmonic_balance::hill::{HillModel, HillOptions};
use rotorcrack::analysis::harmonic_balance::{self, HarmonicBalanceOptions, Problem};
use rotorcrack::analysis::modal::dense::state_space;
use rotorcrack::analysis::transient::{self, InitialState, SimulationOptions, TransientOptions};
use rotorcrack::crack::breathing::BreathingLaw;
use rotorcrack::linalg::banded::Banded;

use crate::common::paper_rotor;

/// The open crack whose 2X stiffness variation makes the paper rotor unstable between the
/// weak and the stiff direction's first bending frequency (about 498–509 rad/s at ζ = 0.005).
const OPEN_CRACK: (f64, f64, f64) = (0.35, 0.8, 0.0);
const DAMPING_RATIO: f64 = 0.005;

/// Without cracks the perturbation equation has constant coefficients: its Floquet exponents
/// are the eigenvalues λ of the damped gyroscopic rotor with Im λ wrapped into (−Ω/2, Ω/2].
/// The Ritz basis holds the 12 lowest undamped modes at rest; the 4 lowest damped gyroscopic
/// modes of the full model (dense eigen-solve, 104 DOFs) are each found among the exponents
/// within 1e-5 of |λ|, and the largest real part is theirs.
#[test]
fn uncracked_exponents_are_the_rotors_eigenvalues() {
    let rotor = paper_rotor(&[], BreathingLaw::Partial);
    let speed = 700.0;
    let problem = Problem::new(&rotor, &HarmonicBalanceOptions::new(vec![], 0.01)).unwrap();
    let hill = HillModel::new(&problem, &HillOptions::default()).unwrap();
    let s = hill.stability(&problem, speed).unwrap();
    let t = rotor.quadratic_band(speed).unwrap();
    let c = structural_matrix(&rotor, 0.01).unwrap().unwrap();
    let d = Banded::combination(&[(1.0, &t.damping), (1.0, &c)]).unwrap();
    let pairs = state_space(
        &t.mass.to_dense().unwrap(),
        &d.to_dense().unwrap(),
        &t.stiffness.to_dense().unwrap(),
    )
    .unwrap();
    // the lightly damped modes (Rayleigh damping overdamps the highest ones)
    let mut lambdas: Vec<c64> = pairs
        .values
        .into_iter()
        .filter(|l| l.im > 0.0 && l.re.abs() < 0.2 * l.im)
        .collect();
    lambdas.sort_by(|a, b| a.im.total_cmp(&b.im));
    for l in lambdas.iter().take(4) {
        let wrapped = {
            let mut im = l.im.rem_euclid(speed);
            if im > 0.5 * speed {
                im -= speed;
            }
            c64::new(l.re, im)
        };
        let nearest = s
            .exponents
            .iter()
            .map(|m| (m - wrapped).norm())
            .fold(f64::INFINITY, f64::min);
        println!(
            "λ = {:+.6} {:+.4}i, nearest exponent off by {:.2e}",
            l.re, l.im, nearest
        );
        assert!(nearest < 1e-5 * l.norm(), "λ {l}: {nearest:e}");
    }
    let least_damped = lambdas
        .iter()
        .take(4)
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(s.stable);
    assert!(
        (s.max_real_1_s - least_damped).abs() < 1e-5 * least_damped.abs(),
        "{} vs {least_damped}",
        s.max_real_1_s
    );
}

/// Hill's exponents equal the monodromy matrix's (exact exponentials of the sampled reduced
/// model over one revolution), inside and outside the unstable ranges of an open crack
/// (2X stiffness variation) and of a deep breathing crack (its 1X variation resonates near
/// twice the first critical speed), and they converge in the modes and harmonics kept.
#[test]
fn hill_equals_the_monodromy_and_converges() {
    let cases = [
        (OPEN_CRACK, BreathingLaw::Open, 503.0, false),
        (OPEN_CRACK, BreathingLaw::Open, 480.0, true),
        ((0.35, 0.8, 0.0), BreathingLaw::Partial, 1025.0, false),
        ((0.35, 0.8, 0.0), BreathingLaw::Partial, 900.0, true),
    ];
    for (crack, law, speed, stable) in cases {
        let rotor = paper_rotor(&[crack], law);
        let mut o = HarmonicBalanceOptions::new(vec![], DAMPING_RATIO);
        o.harmonics = 8;
        let problem = Problem::new(&rotor, &o).unwrap();
        let hill = HillModel::new(&problem, &HillOptions::default()).unwrap();
        let h = hill.stability(&problem, speed).unwrap();
        let m = hill.monodromy_exponents(&problem, speed).unwrap();
        let finer = HillModel::new(
            &problem,
            &HillOptions {
                modes: 20,
                harmonics: 6,
            },
        )
        .unwrap()
        .stability(&problem, speed)
        .unwrap();
        println!(
            "{law:?} at {speed} rad/s: Hill {:+.5} 1/s, monodromy {:+.5} 1/s, \
             Hill with 20 modes and H = 6 {:+.5} 1/s",
            h.max_real_1_s, m.max_real_1_s, finer.max_real_1_s
        );
        assert_eq!(h.stable, stable, "{law:?} at {speed}");
        assert_eq!(m.stable, stable, "{law:?} at {speed}");
        let scale = h.max_real_1_s.abs();
        assert!(
            (h.max_real_1_s - m.max_real_1_s).abs() < 0.02 * scale,
            "monodromy {} vs Hill {}",
            m.max_real_1_s,
            h.max_real_1_s
        );
        assert!(
            (h.max_real_1_s - finer.max_real_1_s).abs() < 0.01 * scale,
            "20 modes, H 6: {} vs {}",
            finer.max_real_1_s,
            h.max_real_1_s
        );
    }
}

/// Peak-to-peak of the probe's v per whole revolution of a constant-speed Newmark run (the
/// weight's constant sag drops out).
fn revolution_swings(law: BreathingLaw, speed: f64, duration_s: f64) -> Vec<f64> {
    let rotor = paper_rotor(&[OPEN_CRACK], law);
    let options = TransientOptions {
        simulation: SimulationOptions {
            gravity: true,
            unbalance: Vec::new(),
            damping_ratio: DAMPING_RATIO,
            initial: InitialState::Static,
            initial_speed_rad_s: speed,
            reduced_modes: 0,
            kept_nodes: Vec::new(),
        },
        final_speed_rad_s: speed,
        duration_s,
        step_s: 5e-5,
        sample_every: 1,
        impulse: None,
    };
    let run = transient::run(&rotor, &options).unwrap();
    let mut swings = Vec::new();
    let mut revolution = 0usize;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for o in &run.samples {
        let r = (o.angle_rad / std::f64::consts::TAU) as usize;
        if r != revolution {
            swings.push(hi - lo);
            (lo, hi) = (f64::INFINITY, f64::NEG_INFINITY);
            revolution = r;
        }
        let v = o.probe_displacement_m[0];
        (lo, hi) = (lo.min(v), hi.max(v));
    }
    swings
}

/// Hill flags the open crack unstable at 503 rad/s, and the time core (full model, Newmark,
/// gravity, starting from the static deflection) grows there at Hill's rate within 1 % (measured: 0.05 %); at 480
/// and 530 rad/s Hill says stable and the time core's motion does not grow.
#[test]
fn an_unstable_speed_grows_in_the_time_core_at_hills_rate() {
    let rotor = paper_rotor(&[OPEN_CRACK], BreathingLaw::Open);
    let speeds = vec![480.0, 503.0, 530.0];
    let mut o = HarmonicBalanceOptions::new(speeds.clone(), DAMPING_RATIO);
    o.stability = Some(HillOptions::default());
    let result = harmonic_balance::run(&rotor, &o).unwrap();
    let flags: Vec<bool> = result.stability.iter().map(|s| s.stable).collect();
    assert_eq!(flags, [true, false, true]);
    let rate = result.stability[1].max_real_1_s;
    for (speed, stable) in speeds.into_iter().zip(flags) {
        let period = std::f64::consts::TAU / speed;
        let swings = revolution_swings(BreathingLaw::Open, speed, 2.5);
        let n = swings.len();
        if stable {
            let early = swings[n / 2 - 5..n / 2].iter().cloned().fold(0.0, f64::max);
            let late = swings[n - 5..].iter().cloned().fold(0.0, f64::max);
            println!(
                "{speed} rad/s (stable): swing {early:.3e} m at 1.25 s, {late:.3e} m at 2.5 s"
            );
            assert!(late < 1.05 * early, "{speed}: {early:e} → {late:e}");
        } else {
            // the growth rate over the last half second (the growing motion dominates there)
            let from = n - (0.5 / period) as usize;
            let (a, b) = (swings[from].ln(), swings[n - 1].ln());
            let measured = (b - a) / ((n - 1 - from) as f64 * period);
            println!(
                "{speed} rad/s (unstable): swings grow at {measured:.4} 1/s, Hill {rate:.4} 1/s"
            );
            assert!(
                (measured - rate).abs() < 0.01 * rate,
                "{measured} vs {rate}"
            );
        }
    }
}

/// Hill's method takes spin speeds > 0 and at most the balance's harmonics.
#[test]
fn hill_refuses_what_it_cannot_judge() {
    let rotor = paper_rotor(&[OPEN_CRACK], BreathingLaw::Open);
    let mut o = HarmonicBalanceOptions::new(vec![0.0, 300.0], DAMPING_RATIO);
    o.stability = Some(HillOptions::default());
    assert!(harmonic_balance::run(&rotor, &o).is_err());
    o.speeds_rad_s = vec![300.0];
    o.harmonics = 3;
    let e = harmonic_balance::run(&rotor, &o).unwrap_err().to_string();
    assert!(e.contains("hill harmonics"), "{e}");
    o.harmonics = 8;
    o.stability = Some(HillOptions {
        modes: 200,
        harmonics: 8,
    });
    let e = harmonic_balance::run(&rotor, &o).unwrap_err().to_string();
    assert!(e.contains("hill matrix"), "{e}");
}
