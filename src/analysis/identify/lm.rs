//! Bounded Levenberg–Marquardt as an argmin [`Solver`]: argmin 0.11 has no Levenberg–Marquardt
//! and no bounds in its local solvers, so the iteration is ours while argmin's executor supplies
//! the loop, the iteration limit, the termination bookkeeping and observers.
//!
//! Each iteration minimises $\|r + J d\|^2 + \lambda\, d^T \mathrm{diag}(J^TJ)\, d$ (Marquardt's
//! scaling) over the free parameters: a parameter at a bound whose step points outwards is held
//! there (active set) and the rest re-solved; the step is then projected onto the box. A step is
//! kept if it lowers $\chi^2 = \|r\|^2$ (then λ /= 3), else λ ×= 4 and the step is re-solved, up
//! to twelve times. The iteration ends when the gain in χ² or the step falls below tolerance, or
//! when no step lowers χ² (a minimum within rounding).

use argmin::core::{
    Error as ArgminError, IterState, Jacobian, KV, Operator, Problem, Solver, TerminationReason,
    TerminationStatus,
};
use nalgebra::{DMatrix, DVector};

/// argmin state of the solver: parameters, residuals, Jacobian rows, χ².
pub type LmState = IterState<Vec<f64>, (), Vec<Vec<f64>>, (), Vec<f64>, f64>;

/// The solver: box bounds and tolerances.
#[derive(Debug, Clone)]
pub struct BoundedLevenbergMarquardt {
    /// Lower bound of every parameter.
    pub lower: Vec<f64>,
    /// Upper bound of every parameter.
    pub upper: Vec<f64>,
    /// Stop when χ² falls by less than this fraction of (1 + χ²) in an accepted step.
    pub gain_tolerance: f64,
    /// Stop when no parameter moves more than this fraction of its box.
    pub step_tolerance: f64,
    lambda: f64,
    converged: bool,
}

impl BoundedLevenbergMarquardt {
    /// A solver for the box [`lower`, `upper`].
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Self {
        Self {
            lower,
            upper,
            gain_tolerance: 1e-14,
            step_tolerance: 1e-12,
            lambda: 1e-3,
            converged: false,
        }
    }

    fn project(&self, p: &[f64]) -> Vec<f64> {
        p.iter()
            .zip(self.lower.iter().zip(&self.upper))
            .map(|(v, (lo, hi))| v.clamp(*lo, *hi))
            .collect()
    }

    /// The damped Gauss–Newton step with parameters at a bound held when the step leaves the box.
    fn step(
        &self,
        jtj: &DMatrix<f64>,
        jtr: &DVector<f64>,
        p: &[f64],
        lambda: f64,
    ) -> Option<Vec<f64>> {
        let m = p.len();
        let mut free: Vec<usize> = (0..m).collect();
        for _ in 0..=m {
            let k = free.len();
            if k == 0 {
                return Some(vec![0.0; m]);
            }
            let a = DMatrix::from_fn(k, k, |i, j| {
                let v = jtj[(free[i], free[j])];
                if i == j {
                    v + lambda * v.max(1e-300)
                } else {
                    v
                }
            });
            let b = DVector::from_fn(k, |i, _| -jtr[free[i]]);
            let d_free = a.cholesky()?.solve(&b);
            let mut d = vec![0.0; m];
            for (i, &f) in free.iter().enumerate() {
                d[f] = d_free[i];
            }
            let blocked: Vec<usize> = free
                .iter()
                .copied()
                .filter(|&f| {
                    (p[f] <= self.lower[f] && d[f] < 0.0) || (p[f] >= self.upper[f] && d[f] > 0.0)
                })
                .collect();
            if blocked.is_empty() {
                return Some(d);
            }
            free.retain(|f| !blocked.contains(f));
        }
        None
    }
}

/// Run [`BoundedLevenbergMarquardt`] in `lo`..`hi` on `problem` from `start` for at most
/// `max_iters` iterations: the best parameters and their χ². Our own errors raised inside the
/// problem come back as they are; argmin's become numerical errors.
pub(crate) fn fit_bounded<O>(
    problem: O,
    (lo, hi): (Vec<f64>, Vec<f64>),
    start: Vec<f64>,
    max_iters: u64,
) -> crate::error::Result<(Vec<f64>, f64)>
where
    O: Operator<Param = Vec<f64>, Output = Vec<f64>>
        + Jacobian<Param = Vec<f64>, Jacobian = Vec<Vec<f64>>>,
{
    use crate::error::Error;
    use argmin::core::{Executor, State};
    let result = Executor::new(problem, BoundedLevenbergMarquardt::new(lo, hi))
        .configure(|st| st.param(start).max_iters(max_iters))
        .run()
        .map_err(|e| match e.downcast::<Error>() {
            Ok(ours) => ours,
            Err(other) => Error::numerical("Levenberg-Marquardt", other.to_string()),
        })?;
    let state = result.state();
    let p = state
        .get_best_param()
        .cloned()
        .ok_or_else(|| Error::numerical("Levenberg-Marquardt", "no solution"))?;
    Ok((p, state.get_best_cost()))
}

fn chi2(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

impl<O> Solver<O, LmState> for BoundedLevenbergMarquardt
where
    O: Operator<Param = Vec<f64>, Output = Vec<f64>>
        + Jacobian<Param = Vec<f64>, Jacobian = Vec<Vec<f64>>>,
{
    fn name(&self) -> &str {
        "bounded Levenberg-Marquardt"
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: LmState,
    ) -> Result<(LmState, Option<KV>), ArgminError> {
        let start = state
            .take_param()
            .ok_or_else(|| argmin::core::Error::msg("no start parameters"))?;
        if start.len() != self.lower.len() || start.len() != self.upper.len() {
            return Err(argmin::core::Error::msg(
                "bounds and parameters differ in length",
            ));
        }
        // (`clamp` would panic on a reversed or NaN box: refuse it first)
        if self
            .lower
            .iter()
            .zip(&self.upper)
            .any(|(lo, hi)| lo.partial_cmp(hi).is_none_or(|o| o.is_gt()))
        {
            return Err(argmin::core::Error::msg(
                "every lower bound must be a number no larger than its upper bound",
            ));
        }
        if start.iter().any(|v| !v.is_finite()) {
            return Err(argmin::core::Error::msg(
                "the start parameters must be finite",
            ));
        }
        let p = self.project(&start);
        let r = problem.apply(&p)?;
        if r.iter().any(|v| !v.is_finite()) {
            return Err(argmin::core::Error::msg(
                "the residuals at the start are not finite",
            ));
        }
        let cost = chi2(&r);
        Ok((state.param(p).residuals(r).cost(cost), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        mut state: LmState,
    ) -> Result<(LmState, Option<KV>), ArgminError> {
        let p = state
            .take_param()
            .ok_or_else(|| argmin::core::Error::msg("no parameters"))?;
        let r = state
            .take_residuals()
            .ok_or_else(|| argmin::core::Error::msg("no residuals"))?;
        let cost = state.get_cost();
        let j = problem.jacobian(&p)?;
        let m = p.len();
        let jm = DMatrix::from_fn(r.len(), m, |i, k| j[i][k]);
        let jtj = jm.transpose() * &jm;
        let jtr = jm.transpose() * DVector::from_column_slice(&r);
        for _ in 0..12 {
            let Some(d) = self.step(&jtj, &jtr, &p, self.lambda) else {
                self.lambda *= 10.0;
                continue;
            };
            let trial = self.project(&p.iter().zip(&d).map(|(a, b)| a + b).collect::<Vec<_>>());
            // a trial the model cannot evaluate (outside its validity) counts as a failed step
            let Ok(rt) = problem.apply(&trial) else {
                self.lambda *= 4.0;
                continue;
            };
            let ct = chi2(&rt);
            if ct < cost {
                let moved = trial
                    .iter()
                    .zip(&p)
                    .zip(self.lower.iter().zip(&self.upper))
                    .map(|((a, b), (lo, hi))| (a - b).abs() / (hi - lo).max(1e-300))
                    .fold(0.0, f64::max);
                self.converged =
                    cost - ct <= self.gain_tolerance * (1.0 + ct) || moved < self.step_tolerance;
                self.lambda = (self.lambda / 3.0).max(1e-12);
                return Ok((state.param(trial).residuals(rt).cost(ct).jacobian(j), None));
            }
            self.lambda *= 4.0;
        }
        // no step lowers χ²: a minimum within rounding
        self.converged = true;
        Ok((state.param(p).residuals(r).cost(cost).jacobian(j), None))
    }

    fn terminate(&mut self, _state: &LmState) -> TerminationStatus {
        if self.converged {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use argmin::core::{Executor, State};

    /// y = a e^{-b t} cos(c t) sampled at 60 points, fitted from a far start; and the same with
    /// an upper bound on b below its true value, where the fit must end on the bound.
    struct Decay {
        t: Vec<f64>,
        y: Vec<f64>,
    }

    impl Operator for Decay {
        type Param = Vec<f64>;
        type Output = Vec<f64>;
        fn apply(&self, p: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
            Ok(self
                .t
                .iter()
                .zip(&self.y)
                .map(|(t, y)| p[0] * (-p[1] * t).exp() * (p[2] * t).cos() - y)
                .collect())
        }
    }

    impl Jacobian for Decay {
        type Param = Vec<f64>;
        type Jacobian = Vec<Vec<f64>>;
        fn jacobian(&self, p: &Vec<f64>) -> Result<Vec<Vec<f64>>, ArgminError> {
            Ok(self
                .t
                .iter()
                .map(|t| {
                    let (e, c, s) = ((-p[1] * t).exp(), (p[2] * t).cos(), (p[2] * t).sin());
                    vec![e * c, -t * p[0] * e * c, -t * p[0] * e * s]
                })
                .collect())
        }
    }

    fn problem() -> Decay {
        let t: Vec<f64> = (0..60).map(|i| i as f64 * 0.1).collect();
        let y = t
            .iter()
            .map(|t| 2.0 * (-0.4 * t).exp() * (1.3 * t).cos())
            .collect();
        Decay { t, y }
    }

    #[test]
    fn fits_from_a_far_start_and_keeps_bounds() {
        let solver = BoundedLevenbergMarquardt::new(vec![0.0, 0.0, 0.5], vec![10.0, 5.0, 3.0]);
        let res = Executor::new(problem(), solver)
            .configure(|s| s.param(vec![0.5, 1.5, 1.0]).max_iters(200))
            .run()
            .unwrap();
        let p = res.state().get_best_param().unwrap();
        for (v, t) in p.iter().zip([2.0, 0.4, 1.3]) {
            assert!((v - t).abs() < 1e-9, "{p:?}");
        }
        assert_eq!(
            res.state().get_termination_reason(),
            Some(&TerminationReason::SolverConverged)
        );
        // b ≤ 0.3 < 0.4: the constrained optimum sits on the bound, nothing outside the box
        let solver = BoundedLevenbergMarquardt::new(vec![0.0, 0.0, 0.5], vec![10.0, 0.3, 3.0]);
        let res = Executor::new(problem(), solver)
            .configure(|s| s.param(vec![0.5, 0.1, 1.0]).max_iters(200))
            .run()
            .unwrap();
        let p = res.state().get_best_param().unwrap();
        assert_eq!(p[1], 0.3, "{p:?}");
        assert!(p[0] > 0.0 && p[0] <= 10.0 && p[2] >= 0.5 && p[2] <= 3.0);
    }
}
