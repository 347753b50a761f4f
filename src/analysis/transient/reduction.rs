//! Craig–Bampton reduction of the time model: the free DOFs split into **kept** ones (the DOFs
//! where something nonlinear, speed-dependent, applied or observed happens: every DOF of the
//! cracked elements' nodes, of the probe node and of any further node asked for; v and w of the
//! bearings and seals and of the unbalances) and **interior** ones, which are expressed by
//!
//! $$q = T p,\qquad T = \begin{bmatrix} \Psi & \Phi & \Phi_s \\ I & 0 & 0\end{bmatrix}
//! \begin{matrix}\leftarrow \text{interior}\\ \leftarrow \text{kept}\end{matrix},\qquad
//! p = (q_b, \eta, \eta_s),$$
//!
//! * $\Psi = -K_{ii}^{-1}K_{ib}$: the constraint modes (the interior's static response to a unit
//!   motion of each kept DOF);
//! * $\Phi$: the N lowest fixed-interface modes, $K_{ii}\phi = \omega^2M_{ii}\phi$, kept DOFs held;
//! * $\Phi_s$: static vectors, made $M_{ii}$-orthogonal to Φ and to each other: the interior's
//!   static response to gravity with the kept DOFs held, $K_{ii}^{-1}F_{g,i}$ (a load-dependent
//!   Ritz vector: with it the reduced model's static sag, about which a crack breathes, is the
//!   full model's exactly), and the dominant directions of the interior's static response to
//!   the inertia of the kept DOFs' accelerations, $K_{ii}^{-1}(M_{ib} + M_{ii}\Psi)$ (what the
//!   truncated modes carry to first order in $(\omega/\omega_{N+1})^2$; with them 8 modes hold the
//!   1X/2X/3X response to 0.05 % where 8 modes alone are 4 % off, and 16 alone 0.3 %).
//!
//! (R. R. Craig and M. C. C. Bampton, *Coupling of substructures for dynamic analyses*, AIAA J.
//! 6 (1968) 1313–1319; the static vector as in Dickens, Nakagawa and Wittbrodt, *A critique of
//! mode acceleration and modal truncation augmentation methods*, Comput. Struct. 62 (1997).)
//!
//! Every matrix of the equation of motion is projected, $T^TAT$: M, the bearings' K and C at
//! each speed, G, the Ω̇ stiffness and the structural damping. Because the kept DOFs stay
//! physical ($q_b = p_b$), whatever acts on them alone is represented exactly: the cracked
//! elements' breathing stiffness $U\Delta X(\varphi)U^T$ (U touches only the cracked elements'
//! DOFs), bearing forces, unbalance and the external loads at kept nodes, and every output
//! read there. The interior is only as good as the modes kept: N modes represent the motion well
//! for excitation up to about half the N-th fixed-interface frequency (a test checks 1X/2X/3X
//! amplitudes to 0.5 % there). $K_{ii}$ holds the shaft only (bearings sit on kept nodes), so
//! T does not depend on the speed.

use faer::{Mat, Side};

use crate::analysis::modal::dense::symmetric_generalized;
use crate::element::DOF_PER_NODE;
use crate::error::{Error, Result};
use crate::linalg::banded::{Band, Banded, BandedCholesky};
use crate::linalg::krylov::lanczos_shift_invert;
use crate::model::rotor::Rotor;

/// Largest free-DOF count reduced. The constraint modes, static vectors and fixed-interface
/// modes are band computations (Cholesky, products, shift-invert Lanczos per decoupled group of
/// DOFs), but an interior whose bending planes couple is solved densely (4 000 DOFs: 128 MB per
/// matrix and seconds), and T is kept as a dense n × r matrix.
pub const MAX_DOFS: usize = 4000;

/// Residual-inertia directions whose weight (an eigenvalue of their Gram matrix) is at least
/// this share of the largest join the basis. Measured on the paper rotor with a crack (8
/// modes): with all 20 the largest 1X/2X/3X error up to half the 8th frequency is 3e-4, with
/// the 10 above 1 % 8e-4, with 4 of them 1.7 %, with none 4 %.
pub const RESIDUAL_SHARE: f64 = 1e-2;

/// A Craig–Bampton basis $T$ of one rotor.
#[derive(Debug, Clone)]
pub struct Reduction {
    /// full free-DOF count n
    n: usize,
    /// T, n × r
    t: Mat<f64>,
    /// reduced index of each free DOF kept physically (None: interior)
    kept: Vec<Option<usize>>,
    boundary: usize,
    static_vectors: usize,
    /// fixed-interface natural frequencies of the kept modes [Hz]
    frequencies_hz: Vec<f64>,
}

impl Reduction {
    /// The basis of `rotor` with the DOFs `kept` ((node, local DOF 0–3) pairs; constrained ones
    /// are skipped) kept physically, the `modes` lowest fixed-interface modes, one static vector
    /// per load in `loads` (free-DOF vectors, e.g. gravity; a load the modes already hold adds
    /// nothing) and the dominant residual-inertia directions ([`RESIDUAL_SHARE`]).
    pub fn craig_bampton(
        rotor: &Rotor,
        kept: &[(usize, usize)],
        modes: usize,
        loads: &[&[f64]],
    ) -> Result<Self> {
        let n = rotor.dof_count();
        if n > MAX_DOFS {
            return Err(Error::invalid(
                "reduced_modes",
                modes,
                format!(
                    "the reduction is computed densely, for at most {MAX_DOFS} free DOFs (this rotor has {n}); use the full model"
                ),
            ));
        }
        let mut dofs: Vec<usize> = kept
            .iter()
            .filter(|(_, local)| *local < DOF_PER_NODE)
            .filter_map(|&(node, local)| rotor.reduced(node, local))
            .collect();
        dofs.sort_unstable();
        dofs.dedup();
        let mut kept = vec![None; n];
        for (k, &d) in dofs.iter().enumerate() {
            kept[d] = Some(k);
        }
        let boundary = dofs;
        let interior: Vec<usize> = (0..n).filter(|d| kept[*d].is_none()).collect();
        let (nb, ni) = (boundary.len(), interior.len());
        if modes > ni {
            return Err(Error::invalid(
                "reduced_modes",
                modes,
                format!(
                    "the interior (the DOFs not kept physically) has only {ni} DOFs, so at most \
                     {ni} fixed-interface modes"
                ),
            ));
        }
        // K_ii and M_ii keep the band (removing kept DOFs only narrows it): every operation
        // below is a band product or a band Cholesky solve, and the modes come from Lanczos
        let (k, _) = rotor.stiffness_damping_band(0.0)?;
        let m = rotor.mass_band();
        let k_ii = k.submatrix(&interior);
        let m_ii = m.submatrix(&interior);
        // the interior rows of column `b` of a full matrix (K_ib, M_ib)
        let column =
            |a: &Banded, b: usize| -> Vec<f64> { interior.iter().map(|&i| a.get(i, b)).collect() };
        let m_times = |x: &[f64]| -> Vec<f64> {
            let mut y = vec![0.0; ni];
            m_ii.mul_add(1.0, x, &mut y);
            y
        };
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut columns: Vec<Vec<f64>> = Vec::new(); // interior parts of Φ, Φ_s
        let mut frequencies_hz = Vec::new();
        let mut psi: Vec<Vec<f64>> = vec![vec![0.0; ni]; nb];
        if ni > 0 {
            let chol = BandedCholesky::factor_combination(&[(1.0, &k_ii)]).map_err(|_| {
                Error::unsolvable(
                    "the reduced model needs the kept nodes to hold the shaft in place (with \
                     them fixed, the rest of the shaft is a mechanism): keep more nodes or use \
                     the full model",
                )
            })?;
            let solve = |mut x: Vec<f64>| {
                chol.solve_in_place(&mut x);
                x
            };
            for (c, &b) in boundary.iter().enumerate() {
                psi[c] = solve(column(&k, b).into_iter().map(|v| -v).collect());
            }
            if modes > 0 {
                for (value, vector) in fixed_interface_modes(&k_ii, &m_ii, modes)? {
                    frequencies_hz.push(value.max(0.0).sqrt() / (2.0 * std::f64::consts::PI));
                    columns.push(vector);
                }
            }
            // candidates: gravity's static vector, then the residual-inertia directions
            let mut candidates: Vec<Vec<f64>> = loads
                .iter()
                .map(|load| solve(interior.iter().map(|&i| load[i]).collect()))
                .collect();
            if nb > 0 {
                // the interior's static response to the inertia of unit accelerations of the
                // kept DOFs, K_ii⁻¹(M_ib + M_ii Ψ), out of the modes' span: what the truncated
                // modes would have carried to first order in (ω/ω_truncated)²
                let mut x: Vec<Vec<f64>> = boundary
                    .iter()
                    .zip(&psi)
                    .map(|(&b, psi_c)| {
                        let mut rhs = column(m, b);
                        m_ii.mul_add(1.0, psi_c, &mut rhs);
                        solve(rhs)
                    })
                    .collect();
                for col in &mut x {
                    for _ in 0..2 {
                        let mx = m_times(col);
                        let coef: Vec<f64> = columns.iter().map(|phi| dot(phi, &mx)).collect();
                        for (phi, c) in columns.iter().zip(coef) {
                            col.iter_mut().zip(phi).for_each(|(v, p)| *v -= c * p);
                        }
                    }
                    // equal weight for every kept DOF
                    let norm = dot(col, &m_times(col)).sqrt();
                    if norm > 0.0 {
                        col.iter_mut().for_each(|v| *v /= norm);
                    }
                }
                // the dominant directions: eigenvectors of the Gram matrix XᵀM_iiX
                let mx: Vec<Vec<f64>> = x.iter().map(|c| m_times(c)).collect();
                let gram = Mat::<f64>::from_fn(nb, nb, |a, b| {
                    0.5 * (dot(&x[a], &mx[b]) + dot(&x[b], &mx[a]))
                });
                let eig = gram
                    .self_adjoint_eigen(Side::Lower)
                    .map_err(|e| Error::numerical("Craig–Bampton reduction", format!("{e:?}")))?;
                let values = eig.S().column_vector();
                let u = eig.U();
                let largest = (0..nb).map(|k| values[k]).fold(0.0, f64::max);
                for k in (0..nb).rev() {
                    if largest > 0.0 && values[k] >= RESIDUAL_SHARE * largest {
                        let mut d = vec![0.0; ni];
                        for (c, col) in x.iter().enumerate() {
                            let w = u[(c, k)];
                            d.iter_mut().zip(col).for_each(|(v, x)| *v += w * x);
                        }
                        candidates.push(d);
                    }
                }
            }
            for mut x in candidates {
                let before = dot(&x, &m_times(&x)).sqrt();
                if before == 0.0 || !before.is_finite() {
                    continue;
                }
                // Gram–Schmidt in the M_ii inner product against every column so far (each
                // column is M-normalised), twice for orthogonality to round-off
                for _ in 0..2 {
                    let mx = m_times(&x);
                    for col in &columns {
                        let c = dot(col, &mx);
                        for (xi, ci) in x.iter_mut().zip(col) {
                            *xi -= c * ci;
                        }
                    }
                }
                let after = dot(&x, &m_times(&x)).sqrt();
                if after > 1e-8 * before {
                    x.iter_mut().for_each(|v| *v /= after);
                    columns.push(x);
                }
            }
        }
        let static_vectors = columns.len() - frequencies_hz.len();
        let r = nb + columns.len();
        let mut t = Mat::<f64>::zeros(n, r);
        for (c, &d) in boundary.iter().enumerate() {
            t[(d, c)] = 1.0;
            for (row, &di) in interior.iter().enumerate() {
                t[(di, c)] = psi[c][row];
            }
        }
        for (j, col) in columns.iter().enumerate() {
            for (row, &di) in interior.iter().enumerate() {
                t[(di, nb + j)] = col[row];
            }
        }
        Ok(Self {
            n,
            t,
            kept,
            boundary: nb,
            static_vectors,
            frequencies_hz,
        })
    }

    /// Reduced size r (kept DOFs, modes and static vectors).
    pub fn size(&self) -> usize {
        self.t.ncols()
    }

    /// Full free-DOF count n.
    pub fn full_size(&self) -> usize {
        self.n
    }

    /// Number of DOFs kept physically.
    pub fn kept_count(&self) -> usize {
        self.boundary
    }

    /// Number of static (load-dependent) vectors in the basis.
    pub fn static_vector_count(&self) -> usize {
        self.static_vectors
    }

    /// Natural frequencies of the kept fixed-interface modes \[Hz\], ascending.
    pub fn frequencies_hz(&self) -> &[f64] {
        &self.frequencies_hz
    }

    /// Reduced index of the free DOF `dof` when it is kept physically.
    pub fn kept(&self, dof: usize) -> Option<usize> {
        self.kept.get(dof).copied().flatten()
    }

    /// $T^TAT$ (dense, stored as a full band).
    pub fn project(&self, a: &Banded) -> Result<Banded> {
        let (n, r) = (self.n, self.size());
        let mut at = Mat::<f64>::zeros(n, r);
        let mut y = vec![0.0; n];
        let mut x = vec![0.0; n];
        for j in 0..r {
            for (i, xi) in x.iter_mut().enumerate() {
                *xi = self.t[(i, j)];
            }
            y.iter_mut().for_each(|v| *v = 0.0);
            a.mul_add(1.0, &x, &mut y);
            for (i, yi) in y.iter().enumerate() {
                at[(i, j)] = *yi;
            }
        }
        let reduced = self.t.transpose() * &at;
        let band = r.saturating_sub(1);
        Ok(Banded::from_dense(
            &reduced,
            Band {
                lower: band,
                upper: band,
            },
        ))
    }

    /// $T^Tf$ of a free-DOF vector.
    pub fn project_vector(&self, f: &[f64]) -> Vec<f64> {
        (0..self.size())
            .map(|j| (0..self.n).map(|i| self.t[(i, j)] * f[i]).sum())
            .collect()
    }

    /// $Tp$: the free-DOF vector of reduced coordinates `p`.
    pub fn expand(&self, p: &[f64]) -> Vec<f64> {
        let mut q = vec![0.0; self.n];
        for (j, pj) in p.iter().enumerate() {
            if *pj != 0.0 {
                for (i, qi) in q.iter_mut().enumerate() {
                    *qi += self.t[(i, j)] * pj;
                }
            }
        }
        q
    }
}

/// The `modes` lowest pairs (ω², M_ii-orthonormal vector) of $K_{ii}\phi = \omega^2M_{ii}\phi$,
/// ascending. The interior splits into the groups of DOFs that no entry of K_ii or M_ii couples
/// (an isotropic shaft's two bending planes): each group's pairs come from shift-invert Lanczos
/// on its band, so a frequency repeated across the planes is found in both, which a single
/// Krylov space finds only through rounding. An interior that is one group is solved densely.
fn fixed_interface_modes(
    k_ii: &Banded,
    m_ii: &Banded,
    modes: usize,
) -> Result<Vec<(f64, Vec<f64>)>> {
    let n = k_ii.size();
    // connected groups of the coupling graph (union–find over the band entries)
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for a in [k_ii, m_ii] {
        for i in 0..n {
            let (lo, row) = a.row(i);
            for (j, v) in (lo..).zip(row) {
                if *v != 0.0 && j != i {
                    let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of = vec![usize::MAX; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        if group_of[r] == usize::MAX {
            group_of[r] = groups.len();
            groups.push(Vec::new());
        }
        groups[group_of[r]].push(i);
    }
    let mut pairs: Vec<(f64, Vec<f64>)> = Vec::new();
    if groups.len() == 1 {
        let dense = symmetric_generalized(&k_ii.to_dense()?, &m_ii.to_dense()?)?;
        pairs.extend(dense.values.into_iter().zip(dense.vectors).take(modes));
    } else {
        for g in &groups {
            let want = modes.min(g.len());
            if want == 0 {
                continue;
            }
            let (kg, mg) = (k_ii.submatrix(g), m_ii.submatrix(g));
            let found = if g.len() <= 2 * want + 10 {
                symmetric_generalized(&kg.to_dense()?, &mg.to_dense()?)?
            } else {
                lanczos_shift_invert(&kg, &mg, want, 0.0, None)?
            };
            for (value, vector) in found.values.into_iter().zip(found.vectors).take(want) {
                let mut full = vec![0.0; n];
                for (&i, v) in g.iter().zip(vector) {
                    full[i] = v;
                }
                pairs.push((value, full));
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        pairs.truncate(modes);
    }
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::file::ModelFile;

    #[test]
    fn band_fixed_interface_modes_are_the_dense_ones() {
        // the paper rotor meshed with 60 elements, every 7th node held: an isotropic interior
        // of two decoupled bending planes, whose frequencies all come in repeated pairs
        let mut file = ModelFile::default_model();
        file.shaft.elements = Some(60);
        let rotor = file.build().unwrap();
        let n = rotor.dof_count();
        let held: Vec<usize> = (0..rotor.node_count())
            .step_by(7)
            .flat_map(|node| (0..DOF_PER_NODE).map(move |l| (node, l)))
            .filter_map(|(node, l)| rotor.reduced(node, l))
            .collect();
        let interior: Vec<usize> = (0..n).filter(|d| !held.contains(d)).collect();
        let (k, _) = rotor.stiffness_damping_band(0.0).unwrap();
        let (k_ii, m_ii) = (
            k.submatrix(&interior),
            rotor.mass_band().submatrix(&interior),
        );
        let band = fixed_interface_modes(&k_ii, &m_ii, 12).unwrap();
        let dense =
            symmetric_generalized(&k_ii.to_dense().unwrap(), &m_ii.to_dense().unwrap()).unwrap();
        assert_eq!(band.len(), 12);
        for (i, (value, vector)) in band.iter().enumerate() {
            let reference = dense.values[i];
            assert!(
                (value - reference).abs() <= 1e-9 * reference,
                "mode {i}: {value} against {reference}"
            );
            // an eigenvector of the pencil: ‖Kφ − λMφ‖ small against ‖Kφ‖
            let (mut kx, mut mx) = (vec![0.0; vector.len()], vec![0.0; vector.len()]);
            k_ii.mul_add(1.0, vector, &mut kx);
            m_ii.mul_add(1.0, vector, &mut mx);
            let residual: f64 = kx
                .iter()
                .zip(&mx)
                .map(|(a, b)| (a - value * b).powi(2))
                .sum();
            let scale: f64 = kx.iter().map(|a| a * a).sum();
            assert!(residual.sqrt() <= 1e-8 * scale.sqrt(), "mode {i}");
        }
        // the repeated pairs are found whole: values 2j and 2j+1 agree
        for j in 0..6 {
            let (a, b) = (band[2 * j].0, band[2 * j + 1].0);
            assert!((a - b).abs() <= 1e-9 * a, "pair {j}: {a} and {b}");
        }
    }
}
