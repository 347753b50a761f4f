//! The Jacobian of the order fit's projected residuals by harmonic-balance sensitivities.
//!
//! Each parameter's derivative of every load case's periodic solution comes from the implicit
//! function theorem on the balance ([`crate::analysis::harmonic_balance::sensitivity`]): one
//! set of factorisations per speed serves the solution and all its derivatives, where central
//! differences of whole solves cost two balances per parameter. The variable projection is
//! differentiated exactly (Golub & Pereyra 1973): with the weighted data $b$, the weight's part
//! $x_g$, the unbalance basis $A$, $u = A^+(b - x_g)$ and $r = P^\perp(b - x_g)$,
//! $$\partial r = -P^\perp(\partial x_g + \partial A\,u) - (A^+)^T\partial A^T r .$$
//! A parameter whose perturbed rotor has another mesh size (a crack element crossing a mesh
//! node), or a crack position read by a probe between nodes, falls back to central differences
//! of the whole residuals; standstill frequencies' residuals are differenced (an eigen-solve
//! each).

use faer::c64;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use super::readings::{Reading, readings};
use super::{Forward, cracks_of, load_cases};
use crate::analysis::harmonic_balance::Problem;
use crate::analysis::harmonic_balance::sensitivity::ParameterChange;
use crate::error::Result;

/// Steps of the sensitivities' residual differences: a crack position's residual at a fixed
/// solution is strongly curved (its element's nodes move), so it takes a short step.
const POSITION_STEP: f64 = 1e-6;
const OTHER_STEP: f64 = 1e-4;
/// Step of the standstill frequencies' differences.
const FREQUENCY_STEP: f64 = 1e-4;

impl Forward<'_> {
    /// The Jacobian (rows: residuals, columns: parameters) of the projected residuals at `p`
    /// (`cracks` cracks first, then the model unknowns), kept inside `lo`..`hi` (module docs).
    pub(super) fn jacobian_of(
        &self,
        p: &[f64],
        cracks: usize,
        lo: &[f64],
        hi: &[f64],
    ) -> Result<Vec<Vec<f64>>> {
        let is_position = |k: usize| k < 3 * cracks && k.is_multiple_of(3);
        let shifted = |k: usize, step: f64| -> (Vec<f64>, Vec<f64>, f64) {
            let mut plus = p.to_vec();
            let mut minus = p.to_vec();
            plus[k] = (p[k] + 0.5 * step).min(hi[k]);
            minus[k] = (p[k] - 0.5 * step).max(lo[k]);
            let h = plus[k] - minus[k];
            (plus, minus, h)
        };
        let model = |q: &[f64]| self.rotor(&cracks_of(q, cracks), &q[3 * cracks..]);
        let (rotor, damping) = model(p)?;
        let readings = readings(&rotor, &self.data.sensors)?;
        let probes = readings.iter().any(|r| matches!(r, Reading::Probe(_)));
        let perturbed: Vec<(Vec<f64>, Vec<f64>, f64)> = (0..p.len())
            .map(|k| {
                shifted(
                    k,
                    if is_position(k) {
                        POSITION_STEP
                    } else {
                        OTHER_STEP
                    },
                )
            })
            .collect();
        let models = perturbed
            .par_iter()
            .map(|(plus, minus, _)| Ok((model(plus)?, model(minus)?)))
            .collect::<Result<Vec<_>>>()?;
        let sensitive: Vec<usize> = (0..p.len())
            .filter(|&k| {
                let same = |r: &crate::model::rotor::Rotor| {
                    r.dof_count() == rotor.dof_count() && r.node_count() == rotor.node_count()
                };
                same(&models[k].0.0)
                    && same(&models[k].1.0)
                    && perturbed[k].2 > 0.0
                    && !(probes && is_position(k))
            })
            .collect();
        let problem = Problem::new(&rotor, &self.balance_options(damping))?;
        let problems = sensitive
            .iter()
            .map(|&k| {
                let ((plus, dp), (minus, dm)) = &models[k];
                Ok((
                    Problem::new(plus, &self.balance_options(*dp))?,
                    Problem::new(minus, &self.balance_options(*dm))?,
                ))
            })
            .collect::<Result<Vec<_>>>()?;
        let changes: Vec<ParameterChange> = problems
            .iter()
            .zip(&sensitive)
            .map(|((plus, minus), &k)| ParameterChange {
                plus,
                minus,
                step: perturbed[k].2,
            })
            .collect();
        let (cases, _) = load_cases(&rotor);
        let by_speed = self
            .data
            .speeds_rad_s
            .par_iter()
            .map(|&s| problem.solve_cases_with_derivatives(s, &cases, &changes))
            .collect::<Result<Vec<_>>>()?;
        self.solves
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let base = self.columns(&rotor, &readings, cases.len(), |s, c| &by_speed[s].0[c]);
        // the variable projection at p, as `projected` forms it
        let n = self.data.points.len();
        let m = cases.len() - 1;
        let weighted = |col: &[c64], i: usize| col[i] / self.data.points[i].5;
        let real = |f: &dyn Fn(usize) -> c64| -> DVector<f64> {
            DVector::from_fn(2 * n, |r, _| {
                let v = f(r / 2);
                if r % 2 == 0 { v.re } else { v.im }
            })
        };
        let b = real(&|i| (self.data.points[i].4 - base[0][i]) / self.data.points[i].5);
        let basis_of = |cols: &[Vec<c64>]| -> DMatrix<f64> {
            let mut a = DMatrix::<f64>::zeros(2 * n, m);
            for (j, col) in cols.iter().enumerate() {
                for i in 0..n {
                    let v = weighted(col, i);
                    a[(2 * i, j)] = v.re;
                    a[(2 * i + 1, j)] = v.im;
                }
            }
            a
        };
        let a = basis_of(&base[1..]);
        let svd = a.clone().svd(true, true);
        let (uu, vt) = (
            svd.u.clone().unwrap_or_else(|| DMatrix::zeros(2 * n, 0)),
            svd.v_t.clone().unwrap_or_else(|| DMatrix::zeros(0, m)),
        );
        let kept: Vec<usize> = (0..svd.singular_values.len())
            .filter(|&i| svd.singular_values[i] > 1e-12)
            .collect();
        let u = if m > 0 {
            svd.solve(&b, 1e-12)
                .map_err(|e| crate::error::Error::numerical("variable projection", e))?
        } else {
            DVector::zeros(0)
        };
        let r = &b - &a * &u;
        let perp = |v: &DVector<f64>| -> DVector<f64> {
            let mut out = v.clone();
            for &i in &kept {
                let col = uu.column(i);
                out -= col * col.dot(v);
            }
            out
        };
        // (A⁺)ᵀ w = U S⁻¹ Vᵀ w
        let pinv_t = |w: &DVector<f64>| -> DVector<f64> {
            let mut out = DVector::zeros(2 * n);
            for &i in &kept {
                let c = vt.row(i).transpose().dot(w) / svd.singular_values[i];
                out += uu.column(i) * c;
            }
            out
        };
        let mut columns: Vec<Option<Vec<f64>>> = vec![None; p.len()];
        for (j, &k) in sensitive.iter().enumerate() {
            let d = self.columns(&rotor, &readings, cases.len(), |s, c| &by_speed[s].1[j][c]);
            let dg = real(&|i| weighted(&d[0], i));
            let da = basis_of(&d[1..]);
            let dr = -perp(&(dg + &da * &u)) - pinv_t(&(da.transpose() * &r));
            columns[k] = Some(dr.iter().copied().collect());
        }
        // standstill frequencies: differences of their residuals, appended
        if let Some(standstill) = self.standstill {
            let parts = sensitive
                .par_iter()
                .map(|&k| {
                    let (plus, minus, h) = shifted(k, FREQUENCY_STEP);
                    let rp = standstill.residuals(&cracks_of(&plus, cracks))?;
                    let rm = standstill.residuals(&cracks_of(&minus, cracks))?;
                    Ok(rp
                        .iter()
                        .zip(&rm)
                        .map(|(a, b)| (a - b) / h)
                        .collect::<Vec<f64>>())
                })
                .collect::<Result<Vec<_>>>()?;
            for (&k, part) in sensitive.iter().zip(parts) {
                if let Some(c) = columns[k].as_mut() {
                    c.extend(part);
                }
            }
        }
        let rest: Vec<usize> = (0..p.len()).filter(|k| columns[*k].is_none()).collect();
        if !rest.is_empty() {
            for (k, c) in rest
                .iter()
                .zip(self.difference_columns(p, cracks, (lo, hi), &rest)?)
            {
                columns[*k] = Some(c);
            }
        }
        let columns: Vec<Vec<f64>> = columns.into_iter().flatten().collect();
        let rows = columns.first().map_or(0, Vec::len);
        Ok((0..rows)
            .map(|i| columns.iter().map(|c| c[i]).collect())
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Data, ONE_SPAN, OrderFitOptions, bounds_of};
    use super::*;
    use crate::analysis::harmonic_balance::{self, HarmonicBalanceOptions};
    use crate::analysis::stations;
    use crate::analysis::unbalance::Unbalance;
    use crate::model::definition::CrackDefinition;
    use crate::model::file::ModelFile;
    use crate::model::rotor::Rotor;
    use crate::units::rad_s_of_rpm;

    /// Every column of the sensitivity Jacobian (crack position, depth, orientation, both
    /// bearing scales, the damping ratio) equals central differences of the whole projected
    /// residuals, at a point off the solution (so the projection's own term counts), within
    /// 1e-4 of the column's largest entry (measured: 1.3e-5, 1.8e-6, 6.5e-7, 4.0e-7, 4.6e-7, 2.3e-5).
    #[test]
    fn sensitivity_jacobian_equals_differences() {
        let base = ModelFile::default_model().definition().unwrap();
        let mut truth = base.clone();
        truth.cracks.push(CrackDefinition {
            position_m: 0.35 * truth.length_m,
            depth_ratio: 0.3,
            orientation_rad: 0.7,
        });
        let rotor = Rotor::new(truth).unwrap();
        let rpm: Vec<f64> = (0..12).map(|i| 1000.0 + 250.0 * i as f64).collect();
        let mut o =
            HarmonicBalanceOptions::new(rpm.iter().map(|r| rad_s_of_rpm(*r)).collect(), 0.02);
        o.unbalance = vec![Unbalance {
            node: stations::reference_node(&rotor),
            amount_kg_m: 1e-4,
            phase_rad: 0.3,
        }];
        let mut tracks = harmonic_balance::run(&rotor, &o)
            .unwrap()
            .tracks(&rotor, &rpm);
        tracks.points.retain(|p| p.order <= 3);
        let options = OrderFitOptions {
            damping_ratio: 0.02,
            std_floor_m: 1e-9,
            fit_bearings: true,
            fit_damping: true,
            ..OrderFitOptions::default()
        };
        let forward = Forward {
            base: &base,
            data: Data::new(&tracks, 3, 1e-9, options.change_weight).unwrap(),
            options: &options,
            solves: Default::default(),
            standstill: None,
        };
        let p = [0.36, 0.28, 0.9, 1.02, 0.99, 0.021];
        let (lo, hi) = bounds_of(&base, &options, &ONE_SPAN);
        let ift = forward.jacobian_of(&p, 1, &lo, &hi).unwrap();
        let all: Vec<usize> = (0..p.len()).collect();
        let fd = forward.difference_columns(&p, 1, (&lo, &hi), &all).unwrap();
        for (k, column) in fd.iter().enumerate() {
            let scale = column.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            let error = column
                .iter()
                .zip(&ift)
                .fold(0.0_f64, |a, (v, row)| a.max((v - row[k]).abs()));
            println!(
                "parameter {k}: largest {scale:.3e}, IFT − FD {:.1e}",
                error / scale
            );
            assert!(
                error <= 1e-4 * scale,
                "parameter {k}: {error:e} of {scale:e}"
            );
        }
    }
}
