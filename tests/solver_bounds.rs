//! Every iterative solver ends on adversarial input (issue 33): a NaN injected, scales of
//! 1e±150, a singular matrix. Each must return a typed error that says what failed, or a
//! finite answer, and never loop: Lanczos and Arnoldi (shift-invert Krylov), the refinement of
//! a pair, the Campbell continuation, the bounded Levenberg–Marquardt, the damage map's sparse
//! fit and its λ search, and the harmonic balance's Newton iteration. (The Hessenberg QR and
//! the tridiagonal QL have their own adversarial unit tests in `src/linalg`.)

use argmin::core::{Error as ArgminError, Executor, Jacobian, Operator};
use faer::c64;
use rotorcrack::analysis::campbell::{self, CampbellOptions};
use rotorcrack::analysis::harmonic_balance::{self, HarmonicBalanceOptions};
use rotorcrack::analysis::identify::damage_map::nonnegative_l1_least_squares;
use rotorcrack::analysis::identify::lm::BoundedLevenbergMarquardt;
use rotorcrack::analysis::modal::refine::refine_pair;
use rotorcrack::error::Error;
use rotorcrack::linalg::banded::{Band, Banded};
use rotorcrack::linalg::krylov::{KrylovStart, arnoldi_state_space, lanczos_shift_invert};
use rotorcrack::model::file::ModelFile;

/// A tridiagonal stiffness (a chain of springs `k` fixed at one end) and a diagonal mass `m`.
fn chain(n: usize, k: f64, m: f64) -> (Banded, Banded) {
    let band = Band { lower: 1, upper: 1 };
    let (mut kk, mut mm) = (Banded::zeros(n, band), Banded::zeros(n, band));
    for i in 0..n {
        kk.add(i, i, if i + 1 < n { 2.0 * k } else { k }).unwrap();
        if i + 1 < n {
            kk.add(i, i + 1, -k).unwrap();
            kk.add(i + 1, i, -k).unwrap();
        }
        mm.add(i, i, m).unwrap();
    }
    (kk, mm)
}

/// The lowest eigenvalue of the chain: 4 (k/m) sin²(π/(2(2n+1))).
fn lowest(n: usize, k: f64, m: f64) -> f64 {
    let s = (std::f64::consts::PI / (2.0 * (2 * n + 1) as f64)).sin();
    4.0 * k / m * s * s
}

#[test]
fn lanczos_is_exact_at_extreme_scales_and_refuses_nan_and_singular() {
    let n = 60;
    // scales beyond any model's: stiffness and mass each at 1e±150, and k/m at 1e±60. (At
    // k/m = 1e200 the M-norm of the basis vectors underflows, w·Mw ~ 1e-400, and the basis
    // breaks down: eigenvalues of 1e200 s⁻², far beyond what the physical ranges admit.)
    for (k, m) in [
        (1.0, 1.0),
        (1e30, 1e-30),
        (1e-30, 1e30),
        (1e150, 1e150),
        (1e-150, 1e-150),
    ] {
        let (kk, mm) = chain(n, k, m);
        let pairs = lanczos_shift_invert(&kk, &mm, 3, 0.0, None)
            .unwrap_or_else(|e| panic!("k {k:e}, m {m:e}: {e}"));
        let want = lowest(n, k, m);
        assert!(
            (pairs.values[0] / want - 1.0).abs() < 1e-10,
            "k {k:e}, m {m:e}: {} vs {want}",
            pairs.values[0]
        );
    }
    let (mut kk, mm) = chain(n, 1.0, 1.0);
    kk.add(30, 30, f64::NAN).unwrap();
    assert!(lanczos_shift_invert(&kk, &mm, 3, 0.0, None).is_err());
    // a free chain (no fixed end) is singular: the LU says so
    let (free, mm) = chain(n, 1.0, 1.0);
    let mut free = free;
    free.add(0, 0, -1.0).unwrap();
    match lanczos_shift_invert(&free, &mm, 3, 0.0, None) {
        Err(Error::Numerical { routine, .. }) => assert_eq!(routine, "banded LU"),
        other => panic!("a singular K solved: {other:?}"),
    }
}

#[test]
fn arnoldi_ends_on_nan_damping_and_on_huge_damping() {
    let n = 40;
    let (kk, mm) = chain(n, 1.0, 1.0);
    let mut d = Banded::zeros(n, Band { lower: 1, upper: 1 });
    d.add(5, 5, f64::NAN).unwrap();
    let start = KrylovStart::default();
    let nan = arnoldi_state_space(&mm, &d, &kk, 4, 0.0, &start);
    assert!(nan.is_err(), "NaN damping gave {nan:?}");
    // overdamped by 1e150: real roots, found or refused, but finite and quick
    let mut heavy = Banded::zeros(n, Band { lower: 1, upper: 1 });
    for i in 0..n {
        heavy.add(i, i, 1e150).unwrap();
    }
    match arnoldi_state_space(&mm, &heavy, &kk, 4, 0.0, &start) {
        Ok(p) => assert!(
            p.values
                .iter()
                .all(|v| v.re.is_finite() && v.im.is_finite())
        ),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

fn paper_rotor() -> rotorcrack::model::rotor::Rotor {
    ModelFile::default_model().build().unwrap()
}

#[test]
fn refinement_stops_at_its_cap_on_a_nan_start_and_a_nan_shift() {
    let rotor = paper_rotor();
    let t = rotor.quadratic_band(300.0).unwrap();
    let n = rotor.free_dofs.len();
    let mut start = vec![c64::new(1.0, 0.0); n];
    start[3] = c64::new(f64::NAN, 0.0);
    for (shift, start) in [
        (c64::new(0.0, 517.0), start),
        (c64::new(f64::NAN, 517.0), vec![c64::new(1.0, 0.0); n]),
    ] {
        match refine_pair(&t, shift, &start) {
            Ok(p) => assert!(
                p.value.re.is_finite() && p.value.im.is_finite(),
                "a NaN refined into {:?}",
                p.value
            ),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
}

#[test]
fn continuation_ends_on_a_rotor_with_stiffness_scales_1e13_apart() {
    // the softest shaft the ranges admit (E = 3 kPa, a warning) on the stiffest bearings
    // (1e13 N/m): the Campbell continuation must end with a diagram or a message
    let text = "[shaft]\nlength_m = 1.25\ndiameter_m = 0.1\nelements = 20\n\
                [material]\nkind = \"homogeneous\"\nyoungs_modulus_pa = 3e3\n\
                poisson_ratio = 0.3\ndensity_kg_m3 = 7800\n\
                [[bearing]]\nposition = 0.0\nkvv_n_m = 1e13\nkww_n_m = 1e13\n\
                [[bearing]]\nposition = 1.0\nkvv_n_m = 1e13\nkww_n_m = 1e13\n";
    let rotor = ModelFile::from_toml(text).unwrap().build().unwrap();
    assert!(
        rotor
            .warnings
            .iter()
            .any(|w| w.contains("youngs_modulus_pa"))
    );
    let options = CampbellOptions {
        speeds_rad_s: (0..8).map(|i| 120.0 * i as f64).collect(),
        modes: 6,
        ..Default::default()
    };
    match campbell::run(&rotor, &options) {
        Ok(c) => {
            for m in &c.modes {
                assert!(m.frequency_rad_s.iter().all(|f| f.is_finite() && *f > 0.0));
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// r(p) = p − 1, except a NaN in every component once p₀ exceeds `nan_beyond`.
struct NanBeyond {
    nan_beyond: f64,
}

impl Operator for NanBeyond {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, p: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        Ok(p.iter()
            .map(|v| {
                if p[0] > self.nan_beyond {
                    f64::NAN
                } else {
                    v - 1.0
                }
            })
            .collect())
    }
}

impl Jacobian for NanBeyond {
    type Param = Vec<f64>;
    type Jacobian = Vec<Vec<f64>>;
    fn jacobian(&self, p: &Vec<f64>) -> Result<Vec<Vec<f64>>, ArgminError> {
        Ok((0..p.len())
            .map(|i| (0..p.len()).map(|k| f64::from(u8::from(i == k))).collect())
            .collect())
    }
}

#[test]
fn levenberg_marquardt_ends_when_the_residual_turns_nan() {
    // the optimum p = 1 lies beyond the NaN wall at 0.5: the solver must stop, at its cap or
    // with an error, and never return a NaN as its best point
    for (start, nan_beyond) in [(vec![0.0, 0.0], 0.5), (vec![0.9, 0.9], 0.5)] {
        let solver = BoundedLevenbergMarquardt::new(vec![-5.0; 2], vec![5.0; 2]);
        let result = Executor::new(NanBeyond { nan_beyond }, solver)
            .configure(|s| s.param(start.clone()).max_iters(200))
            .run();
        if let Ok(r) = result {
            let best = r.state.best_param.clone().unwrap_or_default();
            assert!(best.iter().all(|x| x.is_finite()), "best {best:?}");
            assert!(r.state.iter <= 200);
        }
    }
}

#[test]
fn the_sparse_fit_refuses_nan_and_ends_on_extreme_scales() {
    let a = vec![vec![1.0, 0.5], vec![0.2, 1.0], vec![0.3, 0.3]];
    let b = vec![1.0, 0.5, 0.4];
    let x = nonnegative_l1_least_squares(&a, &b, 1e-3, 10.0).unwrap();
    assert!(x.iter().all(|v| v.is_finite() && *v >= -1e-9));
    let mut bad = a.clone();
    bad[1][0] = f64::NAN;
    assert!(nonnegative_l1_least_squares(&bad, &b, 1e-3, 10.0).is_err());
    assert!(nonnegative_l1_least_squares(&a, &b, f64::NAN, 10.0).is_err());
    let huge: Vec<Vec<f64>> = a
        .iter()
        .map(|r| r.iter().map(|v| v * 1e150).collect())
        .collect();
    match nonnegative_l1_least_squares(&huge, &b, 1e-3, 10.0) {
        Ok(x) => assert!(x.iter().all(|v| v.is_finite())),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

#[test]
fn harmonic_balance_refuses_nan_and_out_of_range_speeds_by_name() {
    let rotor = paper_rotor();
    for speeds in [vec![f64::NAN], vec![1e19], vec![300.0, f64::INFINITY]] {
        let options = HarmonicBalanceOptions::new(speeds.clone(), 0.02);
        match harmonic_balance::run(&rotor, &options) {
            Ok(r) => panic!("{speeds:?} solved: {:?}", r.speeds_rad_s),
            Err(e) => {
                let text = e.to_string();
                assert!(text.contains("speed"), "{speeds:?}: {text}");
            }
        }
    }
    // a damping ratio of NaN is refused, a huge one still converges or says why
    let options = HarmonicBalanceOptions::new(vec![300.0], f64::NAN);
    assert!(harmonic_balance::run(&rotor, &options).is_err());
    let options = HarmonicBalanceOptions::new(vec![300.0], 1e6);
    if let Err(e) = harmonic_balance::run(&rotor, &options) {
        assert!(!e.to_string().is_empty());
    }
}
