//! Derivatives of the periodic solution with respect to model parameters (a crack's position,
//! depth and orientation, a bearing's stiffness, the damping), by the implicit function theorem
//! on the balance.
//!
//! The balance at one speed is the residual, per harmonic k = 0..=H,
//! $$\mathcal R_k(Q;p) = \Lambda_k(p)Q_k + U(p)\,G_k\big(U(p)^TQ;p\big) - F_k(p) = 0$$
//! ([`super`]). At a solution $Q(p)$, $\partial_Q\mathcal R\;\mathrm dQ = -\partial_p\mathcal R$:
//! the derivative is the balance's own linear solve, with the load $-\partial_p\mathcal R$ taken
//! at the fixed solution, on the factorisations the solution already used.
//! $\partial_p\mathcal R$ is a central difference of the residual's *evaluation* (band products,
//! one AFT pass) with the problems assembled at $p \pm h/2$: no balance is solved there. It
//! needs the perturbed rotors to keep the DOFs (a crack moving with its element keeps them; one
//! whose element crosses a mesh node does not, and the caller then differences whole solves).
//! One derivative costs about a tenth of a forward solve: $(H+1)$ band products and solves per
//! load case, no factorisation.

use faer::c64;

use super::{LoadCase, PeriodicSolution, Problem};
use crate::error::{Error, Result};

/// One parameter's change: the problems assembled at p + step/2 and p − step/2.
pub struct ParameterChange<'a, 'r> {
    /// The problem at p + step/2.
    pub plus: &'a Problem<'r>,
    /// The problem at p − step/2.
    pub minus: &'a Problem<'r>,
    /// The parameter's difference between `plus` and `minus`.
    pub step: f64,
}

impl Problem<'_> {
    /// $\Lambda_k x$ at `speed_rad_s`.
    fn apply_harmonic(&self, speed_rad_s: f64, k: usize, x: &[c64]) -> Result<Vec<c64>> {
        let s = c64::new(0.0, k as f64 * speed_rad_s);
        let local;
        let t = match &self.fixed {
            Some(t) => t,
            None => {
                local = super::quadratic(self.rotor, self.structural.as_ref(), speed_rad_s)?;
                &local
            }
        };
        let p = t.products(x);
        let mut y: Vec<c64> = (0..x.len())
            .map(|i| p.kx[i] + s * p.dx[i] + s * s * p.mx[i])
            .collect();
        if self.fixed.is_some() && k > 0 {
            // the speed's gyroscopic part, i k Ω² G x (a speed-dependent T holds Ω G already)
            let g = self.rotor.gyroscopic_band();
            let xr: Vec<f64> = x.iter().map(|v| v.re).collect();
            let xi: Vec<f64> = x.iter().map(|v| v.im).collect();
            let (mut gr, mut gi) = (vec![0.0; x.len()], vec![0.0; x.len()]);
            g.mul_add(1.0, &xr, &mut gr);
            g.mul_add(1.0, &xi, &mut gi);
            let c = c64::new(0.0, k as f64 * speed_rad_s * speed_rad_s);
            for ((yi, r), i) in y.iter_mut().zip(&gr).zip(&gi) {
                *yi += c * c64::new(*r, *i);
            }
        }
        Ok(y)
    }

    /// The balance's residual $\mathcal R_k(Q)$, k = 0..=H, of `q` (harmonics on the free DOFs)
    /// under `case`, with this problem's operators (module docs).
    pub fn residual(
        &self,
        speed_rad_s: f64,
        q: &[Vec<c64>],
        case: &LoadCase,
    ) -> Result<Vec<Vec<c64>>> {
        let (h, m) = (self.harmonics, self.forces.size());
        if q.len() != h + 1 || q.iter().any(|v| v.len() != self.rotor.dof_count()) {
            return Err(Error::invalid(
                "harmonics",
                q.len(),
                format!(
                    "need H + 1 = {} vectors of {} DOFs",
                    h + 1,
                    self.rotor.dof_count()
                ),
            ));
        }
        let loads = self.harmonic_loads(speed_rad_s, case)?;
        let hi = h as isize;
        let block = |k: isize| ((k + hi) as usize) * m;
        let g = if m > 0 {
            let mut z = vec![c64::new(0.0, 0.0); (2 * h + 1) * m];
            for (k, qk) in q.iter().enumerate() {
                let zk = self.project(qk);
                for a in 0..m {
                    z[block(k as isize) + a] = zk[a];
                    z[block(-(k as isize)) + a] = zk[a].conj();
                }
            }
            self.forces.force_harmonics(&z)
        } else {
            Vec::new()
        };
        (0..=h)
            .map(|k| {
                let mut r = self.apply_harmonic(speed_rad_s, k, &q[k])?;
                for (b, u) in self.basis.iter().enumerate() {
                    let gb = g[block(k as isize) + b];
                    for (ri, ui) in r.iter_mut().zip(u) {
                        *ri += gb * *ui;
                    }
                }
                if let Some(f) = &loads[k] {
                    for (ri, fi) in r.iter_mut().zip(f) {
                        *ri -= fi;
                    }
                }
                Ok(r)
            })
            .collect()
    }

    /// The periodic solutions at `speed_rad_s` under `cases`, and their derivatives with respect
    /// to each of `changes` (module docs): `(solutions, derivatives)` with `derivatives[j][c]`
    /// the derivative of case c's solution with respect to change j, as a
    /// [`PeriodicSolution`] of the same layout.
    pub fn solve_cases_with_derivatives(
        &self,
        speed_rad_s: f64,
        cases: &[LoadCase],
        changes: &[ParameterChange<'_, '_>],
    ) -> Result<(Vec<PeriodicSolution>, Vec<Vec<PeriodicSolution>>)> {
        for (j, c) in changes.iter().enumerate() {
            let keeps = |p: &Problem| {
                p.rotor.dof_count() == self.rotor.dof_count()
                    && p.harmonics == self.harmonics
                    && p.basis.len() == self.basis.len()
            };
            if !(keeps(c.plus) && keeps(c.minus)) {
                return Err(Error::invalid(
                    format!("changes[{j}]"),
                    "another mesh",
                    "the perturbed problems must keep the DOFs and the harmonics (difference \
                     whole solves instead)",
                ));
            }
            if !(c.step.is_finite() && c.step != 0.0) {
                return Err(Error::invalid(
                    format!("changes[{j}].step"),
                    c.step,
                    "must be finite and non-zero",
                ));
            }
        }
        let operator = self.operator(speed_rad_s)?;
        let loads = cases
            .iter()
            .map(|c| self.harmonic_loads(speed_rad_s, c))
            .collect::<Result<Vec<_>>>()?;
        let solutions = self.solve_loads(&operator, &loads)?;
        let mut rhs = Vec::with_capacity(changes.len() * cases.len());
        for change in changes {
            for (case, solution) in cases.iter().zip(&solutions) {
                let plus = change
                    .plus
                    .residual(speed_rad_s, &solution.harmonics, case)?;
                let minus = change
                    .minus
                    .residual(speed_rad_s, &solution.harmonics, case)?;
                // the derivative's load: −∂R/∂p at the fixed solution
                rhs.push(
                    plus.iter()
                        .zip(&minus)
                        .map(|(a, b)| {
                            Some(
                                a.iter()
                                    .zip(b)
                                    .map(|(x, y)| (y - x) / change.step)
                                    .collect(),
                            )
                        })
                        .collect(),
                );
            }
        }
        let mut derivatives = self.solve_loads(&operator, &rhs)?.into_iter();
        let by_change = (0..changes.len())
            .map(|_| derivatives.by_ref().take(cases.len()).collect())
            .collect();
        Ok((solutions, by_change))
    }
}
