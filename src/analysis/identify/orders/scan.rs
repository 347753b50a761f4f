//! Where a crack may be, before its depth and orientation are known: the equivalent-load scan of
//! the healthy rotor.

use faer::c64;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use super::data::Data;
use super::readings::{read_at, readings};
use crate::analysis::harmonic_balance::{HarmonicBalanceOptions, Problem};
use crate::analysis::order_tracks::Direction;
use crate::error::Result;
use crate::model::definition::RotorDefinition;
use crate::model::rotor::Rotor;

/// Equivalent loads (Bachschmid, Pennacchi & Vania, JSV 2002): a crack in element e acts on the
/// healthy rotor, at 2X and above, as a self-equilibrated load $\mathcal T G_k$ on the element's
/// DOFs, nearly constant over speed while the weight drives the breathing. For every element
/// and order k ≥ 2, $G_k \in \mathbb C^4$ is fitted by linear least squares to the data; the
/// misfit against the element (χ² summed over the orders) locates the crack without knowing its
/// depth or orientation. Returns (element centre as a fraction of the length, χ²), by element.
pub(super) fn equivalent_load_scan(
    base: &RotorDefinition,
    data: &Data,
    max_order: u32,
    damping_ratio: f64,
) -> Result<Vec<(f64, f64)>> {
    let orders: Vec<usize> = (2..=max_order as usize).collect();
    if orders.is_empty() {
        return Ok(Vec::new());
    }
    let rotor = Rotor::new(base.clone())?;
    let readings = readings(&rotor, &data.sensors)?;
    let hb = HarmonicBalanceOptions::new(Vec::new(), damping_ratio);
    let problem = Problem::new(&rotor, &hb)?;
    let elements = rotor.element_count();
    let channels = 2 * readings.len();
    // response[s][order][e][channel][j]: the order vector at a sensor channel of the unit load
    // T e_j on element e
    let response: Vec<Vec<Vec<Vec<[c64; 4]>>>> = data
        .speeds_rad_s
        .par_iter()
        .map(|&speed| -> Result<Vec<Vec<Vec<[c64; 4]>>>> {
            let mut by_order = Vec::with_capacity(orders.len());
            for &k in &orders {
                let lu = problem.factor_harmonic(speed, k)?;
                let mut by_element = Vec::with_capacity(elements);
                for e in 0..elements {
                    let t = crate::crack::element::equilibrium_matrix(
                        rotor.nodes_m[e + 1] - rotor.nodes_m[e],
                    );
                    let mut at = vec![[c64::new(0.0, 0.0); 4]; channels];
                    for j in 0..4 {
                        let mut f = vec![c64::new(0.0, 0.0); rotor.dof_count()];
                        for a in 0..8 {
                            if let Some(r) = rotor.reduced(e + a / 4, a % 4) {
                                f[r] += c64::new(t[(a, j)], 0.0);
                            }
                        }
                        lu.solve_in_place(&mut f);
                        for (c, reading) in readings.iter().enumerate() {
                            for d in [Direction::V, Direction::W] {
                                at[2 * c + d.index()][j] =
                                    read_at(&rotor, reading, d, |dof| f[dof] * 2.0);
                            }
                        }
                    }
                    by_element.push(at);
                }
                by_order.push(by_element);
            }
            Ok(by_order)
        })
        .collect::<Result<_>>()?;
    let out = (0..elements)
        .into_par_iter()
        .map(|e| {
            let mut total = 0.0;
            for (ki, &k) in orders.iter().enumerate() {
                let rows: Vec<_> = data.points.iter().filter(|p| p.3 == k).collect();
                if rows.is_empty() {
                    continue;
                }
                let a = DMatrix::<c64>::from_fn(rows.len(), 4, |i, j| {
                    let p = rows[i];
                    response[p.0][ki][e][2 * p.1 + p.2.index()][j] / p.5
                });
                let b = DVector::<c64>::from_fn(rows.len(), |i, _| rows[i].4 / rows[i].5);
                let g = a
                    .clone()
                    .svd(true, true)
                    .solve(&b, 1e-12)
                    .unwrap_or_else(|_| DVector::zeros(4));
                total += (&b - &a * g).iter().map(|v| v.norm_sqr()).sum::<f64>();
            }
            let centre =
                0.5 * (rotor.nodes_m[e] + rotor.nodes_m[e + 1]) / rotor.definition.length_m;
            (centre, total)
        })
        .collect();
    Ok(out)
}
