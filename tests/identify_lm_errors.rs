//! The bounded Levenberg–Marquardt's error paths: bad set-ups are refused with a message (never
//! a panic), a model that fails at the start is reported, a model that cannot be evaluated
//! at any trial point leaves the start where it is, and the identification passes the
//! measurement-side errors on by name.

use argmin::core::{Error as ArgminError, Executor, Jacobian, Operator, State, TerminationReason};
use rotorcrack::analysis::identify::lm::BoundedLevenbergMarquardt;
use rotorcrack::analysis::identify::{self, IdentifyOptions, Measurements};
use rotorcrack::model::file::ModelFile;

/// r(p) = p − 1 on every component; `fail_beyond`: evaluations with p₀ above it fail (a model
/// outside its validity); `fail_jacobian`: the Jacobian always fails.
struct Line {
    fail_beyond: f64,
    fail_jacobian: bool,
}

impl Operator for Line {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, p: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        if p[0] > self.fail_beyond {
            return Err(ArgminError::msg("outside the model"));
        }
        Ok(p.iter().map(|v| v - 1.0).collect())
    }
}

impl Jacobian for Line {
    type Param = Vec<f64>;
    type Jacobian = Vec<Vec<f64>>;
    fn jacobian(&self, p: &Vec<f64>) -> Result<Vec<Vec<f64>>, ArgminError> {
        if self.fail_jacobian {
            return Err(ArgminError::msg("no Jacobian here"));
        }
        Ok((0..p.len())
            .map(|i| (0..p.len()).map(|k| f64::from(u8::from(i == k))).collect())
            .collect())
    }
}

fn line() -> Line {
    Line {
        fail_beyond: f64::INFINITY,
        fail_jacobian: false,
    }
}

fn run(
    problem: Line,
    lower: Vec<f64>,
    upper: Vec<f64>,
    start: Vec<f64>,
) -> Result<Vec<f64>, String> {
    let solver = BoundedLevenbergMarquardt::new(lower, upper);
    Executor::new(problem, solver)
        .configure(|s| s.param(start).max_iters(50))
        .run()
        .map(|r| r.state().get_best_param().cloned().unwrap_or_default())
        .map_err(|e| e.to_string())
}

#[test]
fn reversed_or_nan_bounds_are_refused_not_a_panic() {
    let e = run(line(), vec![1.0], vec![0.0], vec![0.5]).unwrap_err();
    assert!(e.contains("lower bound"), "{e}");
    let e = run(line(), vec![f64::NAN], vec![1.0], vec![0.5]).unwrap_err();
    assert!(e.contains("lower bound"), "{e}");
}

#[test]
fn bounds_of_another_length_are_refused() {
    let e = run(line(), vec![0.0], vec![1.0, 2.0], vec![0.5, 0.5]).unwrap_err();
    assert!(e.contains("differ in length"), "{e}");
}

#[test]
fn non_finite_start_is_refused() {
    let e = run(line(), vec![0.0], vec![2.0], vec![f64::NAN]).unwrap_err();
    assert!(e.contains("finite"), "{e}");
}

#[test]
fn a_model_failing_at_the_start_is_reported() {
    let problem = Line {
        fail_beyond: -1.0,
        fail_jacobian: false,
    };
    let e = run(problem, vec![0.0], vec![2.0], vec![0.5]).unwrap_err();
    assert!(e.contains("outside the model"), "{e}");
}

#[test]
fn a_failing_jacobian_is_reported() {
    let problem = Line {
        fail_beyond: f64::INFINITY,
        fail_jacobian: true,
    };
    let e = run(problem, vec![0.0], vec![2.0], vec![0.5]).unwrap_err();
    assert!(e.contains("no Jacobian"), "{e}");
}

#[test]
fn trial_points_the_model_cannot_evaluate_leave_the_start_in_place() {
    // the minimum p = 1 lies beyond 0.6, where the model fails: every trial step fails or
    // is shortened until it does not; the answer stays inside the evaluable region
    let problem = Line {
        fail_beyond: 0.6,
        fail_jacobian: false,
    };
    let solver = BoundedLevenbergMarquardt::new(vec![0.0], vec![2.0]);
    let res = Executor::new(problem, solver)
        .configure(|s| s.param(vec![0.5]).max_iters(50))
        .run()
        .unwrap();
    let p = res.state().get_best_param().unwrap()[0];
    assert!((0.5..=0.6).contains(&p), "{p}");
    assert_eq!(
        res.state().get_termination_reason(),
        Some(&TerminationReason::SolverConverged)
    );
}

#[test]
fn a_start_outside_the_box_is_projected_onto_it() {
    let p = run(line(), vec![0.0, 0.0], vec![0.5, 2.0], vec![9.0, -3.0]).unwrap();
    // the first unknown's optimum (1) is outside: it ends on its bound; the second is free
    assert_eq!(p[0], 0.5, "{p:?}");
    assert!((p[1] - 1.0).abs() < 1e-9, "{p:?}");
}

#[test]
fn identification_names_bad_measurements_and_options() {
    let rotor = ModelFile::default_model().build().unwrap();
    let empty = Measurements {
        relative_std: 1e-3,
        ..Default::default()
    };
    let e = identify::run(&rotor, &empty, &IdentifyOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("cracked_hz") || e.contains("peaks"), "{e}");
    let measured = Measurements {
        relative_std: 1e-3,
        cracked_hz: vec![80.0, 81.0, 170.0, 171.0],
        ..Default::default()
    };
    let options = IdentifyOptions {
        max_depth_ratio: 0.99,
        ..IdentifyOptions::default()
    };
    let e = identify::run(&rotor, &measured, &options)
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_depth_ratio"), "{e}");
}
