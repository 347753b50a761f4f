//! Held-speed steps of a reduced model in its complex modal coordinates: the same Newmark step
//! as [`Simulator::step`] (same numbers up to rounding), at O(r) cost per step instead of the
//! dense step's 3r² (r the reduced coordinates).
//!
//! At a held speed Ω the reduced model is linear and time-invariant except for the breathing
//! cracks: $M\ddot q + D\dot q + Kq = f(t) + Ug$, with $g = -\Delta X(\varphi)U^Tq$ (rank 4 per
//! cracked element, [`super::breathing_update`]). In first-order form $x = (q, \dot q)$,
//! $\dot x = Ax + B(f + Ug)$ with $A = \begin{bmatrix}0 & I\\ -M^{-1}K & -M^{-1}D\end{bmatrix}$,
//! $B = \begin{bmatrix}0\\ M^{-1}\end{bmatrix}$. Newmark's average-acceleration step with an
//! acceleration consistent with the equation of motion is the trapezoidal rule on this
//! system, and the trapezoidal rule commutes with the change of coordinates $x = Vz$ that
//! diagonalises $A = V\Lambda V^{-1}$: each complex mode advances on its own,
//! $(1 - \tfrac h2\lambda)z_{k+1} - \tfrac h2 b_{k+1} = (1 + \tfrac h2\lambda)z_k + \tfrac h2 b_k$,
//! $b = V^{-1}B(f + Ug)$. With $w_k = (1 - \tfrac h2\lambda)z_k - \tfrac h2 b_k$ this is explicit
//! in the known $b_k$: $w_{k+1} = \mu w_k + \tfrac{h}{\alpha}b_k$, $\alpha = 1 - \tfrac h2\lambda$,
//! $\mu = (1 + \tfrac h2\lambda)/\alpha$, and $z_{k+1} = (w_{k+1} + \tfrac h2 b_{k+1})/\alpha$.
//! The crack force at $t_{k+1}$ depends on $q_{k+1}$, so it is solved for, as in the dense
//! step's Woodbury update: $U^Tq_{k+1} = y^* + Pg_{k+1}$ (y* from $w_{k+1}$ and the new loads,
//! P a 4m × 4m matrix made once), $(I + \Delta X P)g = -\Delta X y^*$.
//!
//! Loads enter through a few columns of $V^{-1}B$: gravity (constant), the DOFs of the
//! unbalances, probe force and external loads (all kept physically by the reduction), and the
//! 4m crack directions. A real system's complex modes come in conjugate pairs, of which one
//! is advanced and counted twice. A step costs one complex multiply–add per advanced mode
//! (one per pair plus the real modes: 42 for 35 coordinates on the paper rotor) per load
//! column and per crack direction. Building the propagator costs one dense 2r × 2r eigen-solve, so it
//! pays for runs of many steps at one speed: [`Simulator::run_held`] uses it, the per-step
//! API keeps the dense step.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side, c64};
use nalgebra::Matrix4;

use super::{LoadInputs, Outputs, SHORTEST_IMPLICIT_STEP_S, Simulator, SpeedSegment, finite};
use crate::analysis::modal::dense::state_matrix;
use crate::error::{Error, Result};
use crate::linalg::balance::balance_in_place;

/// Largest relative error of $x \approx \sum_i c_i\,\mathrm{Re}(V_i (V^{-1}x)_i)$ on a test
/// vector of ones' size in every displacement and velocity for the modal basis to be used
/// (else the dense step is taken): guards against a nearly defective eigenvector matrix.
/// Measured 8.8e-7 on the paper rotor's 8-mode model at 259 rad/s, where velocities of the
/// stiff constraint modes (|λ| up to 1.2e6 1/s) are 10⁶ times their displacements and the
/// test vector's recovery cancels coordinates of 10⁶; the response itself then agrees with
/// the dense step to 1e-10 (a test).
pub const RECONSTRUCTION_TOLERANCE: f64 = 1e-5;

/// A complex vector as separate real and imaginary parts (the loops over them vectorise).
#[derive(Debug, Clone, Default, PartialEq)]
struct Split {
    re: Vec<f64>,
    im: Vec<f64>,
}

impl Split {
    fn zeros(n: usize) -> Self {
        Self {
            re: vec![0.0; n],
            im: vec![0.0; n],
        }
    }

    fn collect(values: impl Iterator<Item = c64>) -> Self {
        let (re, im) = values.map(|v| (v.re, v.im)).unzip();
        Self { re, im }
    }

    fn get(&self, i: usize) -> c64 {
        c64::new(self.re[i], self.im[i])
    }

    /// self += s x (s real)
    fn add_scaled(&mut self, s: f64, x: &Split) {
        for (a, b) in self.re.iter_mut().zip(&x.re) {
            *a += s * b;
        }
        for (a, b) in self.im.iter_mut().zip(&x.im) {
            *a += s * b;
        }
    }

    /// $\mathrm{Re}\sum_i a_i x_i$, in eight independent partial sums (a single running sum
    /// would wait on each addition's latency)
    fn real_dot(&self, x: &Split) -> f64 {
        fn dot(a: &[f64], b: &[f64]) -> f64 {
            let mut lanes = [0.0; 8];
            let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
            let tail: f64 = ca
                .remainder()
                .iter()
                .zip(cb.remainder())
                .map(|(x, y)| x * y)
                .sum();
            for (u, v) in ca.zip(cb) {
                for k in 0..8 {
                    lanes[k] += u[k] * v[k];
                }
            }
            lanes.iter().sum::<f64>() + tail
        }
        dot(&self.re, &x.re) - dot(&self.im, &x.im)
    }
}

/// The modal step of one reduced model at one (Ω, h).
#[derive(Debug, Clone)]
pub struct ModalPropagator {
    key: [f64; 2],
    /// per advanced mode: μ, h/α, 1/α, λ
    mu: Split,
    gain: Split,
    inv_alpha: Split,
    lambda: Split,
    /// $V^{-1}B$ times gravity, each load DOF's unit force and each crack direction $U_c$
    gravity: Split,
    forces: Vec<Split>,
    cracks: Vec<Split>,
    /// the same times h/α (what each enters w's update with): gravity, then the load DOFs'
    /// columns, then the crack directions'
    columns_in: Vec<Split>,
    /// the reduced DOFs the load columns act on
    force_dofs: Vec<usize>,
    /// $R_c$: $U_c^Tq = \mathrm{Re}\,R_c(w + \tfrac h2 b)$
    crack_rows: Vec<Split>,
    /// $\tfrac h2\mathrm{Re}\,R_c$ of the gravity column, of each load column (`[load][c]`),
    /// and of the crack columns (P, row-major 4m × 4m)
    feed_gravity: Vec<f64>,
    feed_forces: Vec<Vec<f64>>,
    coupling: Vec<f64>,
    /// P when m = 1
    coupling4: Matrix4<f64>,
    /// row j of $V$ times each advanced mode's weight (2 for a conjugate pair's
    /// representative, 1 for a real mode), j over (q, q̇)
    rows: Vec<Split>,
    /// the advanced modes' rows of $V^{-1}$ (over (q, q̇))
    inverse: Vec<Split>,
}

impl ModalPropagator {
    /// Diagonalise `sim`'s reduced model at the speed `speed_rad_s` for steps of `h_s`.
    fn new(sim: &Simulator, speed_rad_s: f64, h_s: f64) -> Result<Self> {
        let fail = |why: String| Error::numerical("modal time step", why);
        let r = sim.dof_count();
        let (k, c) = sim.stiffness_damping(speed_rad_s)?;
        let k = k.to_dense()?;
        let mut d = c.to_dense()?;
        if let Some(s) = &sim.structural {
            d += s.to_dense()?;
        }
        if speed_rad_s != 0.0 {
            d += sim.gyroscopic.to_dense()? * faer::Scale(speed_rad_s);
        }
        let m = sim.mass.to_dense()?;
        let llt = m
            .llt(Side::Lower)
            .map_err(|_| fail("the mass matrix is not positive definite".into()))?;
        let minv = llt.solve(Mat::<f64>::identity(r, r));
        let mut a = state_matrix(&m, &d, &k)?;
        let scale = balance_in_place(&mut a);
        let eig = a.eigen().map_err(|e| fail(format!("{e:?}")))?;
        let values = eig.S().column_vector();
        let u = eig.U();
        let eigenvector = |j: usize| -> Vec<c64> {
            (0..2 * r)
                .map(|i| u[(i, j)] * c64::new(scale[i], 0.0))
                .collect()
        };
        // one mode of each conjugate pair (weight 2) and the real modes (weight 1). Each pair's
        // second vector is made the exact conjugate of its first, so that a real state has
        // conjugate coordinates on the two (the solver's own vectors of a pair agree only to
        // about 1e-7). The real modes' vectors are the solver's: a double real eigenvalue
        // (the v and w planes alike) may come with complex vectors, but the real modes span a
        // conjugation-invariant subspace, so their share of a real state is real
        let lam: Vec<c64> = (0..2 * r).map(|i| values[i]).collect();
        let upper: Vec<usize> = (0..2 * r).filter(|&i| lam[i].im > 0.0).collect();
        let real: Vec<usize> = (0..2 * r).filter(|&i| lam[i].im == 0.0).collect();
        if 2 * upper.len() + real.len() != 2 * r {
            return Err(fail(
                "the spectrum of the real state matrix is not conjugate-symmetric".into(),
            ));
        }
        let mut columns: Vec<Vec<c64>> = upper.iter().map(|&j| eigenvector(j)).collect();
        columns.extend(real.iter().map(|&j| eigenvector(j)));
        let kept: Vec<(usize, f64)> = upper
            .iter()
            .map(|&i| (i, 2.0))
            .chain(real.iter().map(|&i| (i, 1.0)))
            .collect();
        let count = kept.len();
        // V = [V_pairs, V_real, conj(V_pairs)]
        let v = Mat::<c64>::from_fn(2 * r, 2 * r, |i, j| {
            if j < count {
                columns[j][i]
            } else {
                columns[j - count][i].conj()
            }
        });
        let vinv = v.partial_piv_lu().solve(Mat::<c64>::identity(2 * r, 2 * r));
        let inverse: Vec<Split> = (0..count)
            .map(|m| Split::collect((0..2 * r).map(|j| vinv[(m, j)])))
            .collect();
        let rows: Vec<Split> = (0..2 * r)
            .map(|j| {
                Split::collect(
                    kept.iter()
                        .enumerate()
                        .map(|(m, &(_, w))| v[(j, m)] * c64::new(w, 0.0)),
                )
            })
            .collect();
        // the basis must give back a real state: x = Σ c_i Re(V_i (V⁻¹x)_i)
        let x: Vec<f64> = (0..2 * r).map(|j| (j as f64 + 1.0).cos()).collect();
        let z = coordinates(&inverse, &x);
        let worst = rows
            .iter()
            .zip(&x)
            .map(|(row, xj)| (row.real_dot(&z) - xj).abs())
            .fold(0.0, f64::max);
        let size = x.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if worst.is_nan() || worst > RECONSTRUCTION_TOLERANCE * size {
            return Err(fail(format!(
                "the modal basis reproduces a state only to {:.1e} (more than {RECONSTRUCTION_TOLERANCE:.0e})",
                worst / size
            )));
        }
        // modal load per unit force on each reduced DOF: (V⁻¹)[:, r..] M⁻¹
        let load = |f: &[f64]| -> Split {
            let mf: Vec<f64> = (0..r)
                .map(|i| (0..r).map(|j| minv[(i, j)] * f[j]).sum())
                .collect();
            Split::collect((0..count).map(|m| {
                (0..r).fold(c64::new(0.0, 0.0), |s, j| {
                    s + vinv[(m, r + j)] * c64::new(mf[j], 0.0)
                })
            }))
        };
        let mut force_dofs: Vec<usize> = sim
            .options
            .unbalance
            .iter()
            .flat_map(|u| [sim.index(u.node, 0), sim.index(u.node, 1)])
            .chain(sim.probe_dofs)
            .chain(sim.external_dofs.iter().flatten().copied())
            .flatten()
            .collect();
        force_dofs.sort_unstable();
        force_dofs.dedup();
        let unit = |d: usize| {
            let mut e = vec![0.0; r];
            e[d] = 1.0;
            e
        };
        let gravity = load(&sim.gravity_force);
        let forces: Vec<Split> = force_dofs.iter().map(|&d| load(&unit(d))).collect();
        let cracks: Vec<Split> = sim.basis.iter().map(|uc| load(uc)).collect();
        let h = h_s;
        let (mut mu, mut gain, mut inv_alpha) = (Vec::new(), Vec::new(), Vec::new());
        for &(i, _) in &kept {
            let half = lam[i] * c64::new(0.5 * h, 0.0);
            let alpha = c64::new(1.0, 0.0) - half;
            let ia = c64::new(1.0, 0.0) / alpha;
            mu.push((c64::new(1.0, 0.0) + half) * ia);
            gain.push(ia * c64::new(h, 0.0));
            inv_alpha.push(ia);
        }
        let inv_alpha = Split::collect(inv_alpha.into_iter());
        let crack_rows: Vec<Split> = sim
            .basis
            .iter()
            .map(|uc| {
                Split::collect((0..kept.len()).map(|m| {
                    let s = (0..r).fold(c64::new(0.0, 0.0), |s, j| {
                        s + rows[j].get(m) * c64::new(uc[j], 0.0)
                    });
                    s * inv_alpha.get(m)
                }))
            })
            .collect();
        let feed = |col: &Split| -> Vec<f64> {
            crack_rows
                .iter()
                .map(|row| 0.5 * h * row.real_dot(col))
                .collect()
        };
        let m4 = cracks.len();
        let mut coupling = vec![0.0; m4 * m4];
        for (j, col) in cracks.iter().enumerate() {
            for (i, v) in feed(col).into_iter().enumerate() {
                coupling[i * m4 + j] = v;
            }
        }
        let gain = Split::collect(gain.into_iter());
        let times_gain =
            |col: &Split| Split::collect((0..kept.len()).map(|m| col.get(m) * gain.get(m)));
        Ok(Self {
            key: [speed_rad_s, h_s],
            mu: Split::collect(mu.into_iter()),
            columns_in: std::iter::once(&gravity)
                .chain(&forces)
                .chain(&cracks)
                .map(times_gain)
                .collect(),
            gain,
            inv_alpha,
            lambda: Split::collect(kept.iter().map(|&(i, _)| lam[i])),
            feed_gravity: feed(&gravity),
            feed_forces: forces.iter().map(feed).collect(),
            coupling4: if m4 == 4 {
                Matrix4::from_row_slice(&coupling)
            } else {
                Matrix4::zeros()
            },
            coupling,
            gravity,
            forces,
            cracks,
            force_dofs,
            crack_rows,
            rows,
            inverse,
        })
    }

    /// Number of modes advanced (one per conjugate pair).
    pub fn mode_count(&self) -> usize {
        self.mu.re.len()
    }

    /// `out` = μ∘w + Σ value·column over `inputs` (indices into `columns_in`), and into `acc`
    /// $\mathrm{Re}\,R_c\,$`out` (one entry per crack direction c).
    fn advance(&self, w: &Split, inputs: &[(f64, usize)], out: &mut Split, acc: &mut [f64]) {
        let n = self.mode_count();
        {
            let (wre, wim) = (&w.re[..n], &w.im[..n]);
            let (mre, mim) = (&self.mu.re[..n], &self.mu.im[..n]);
            let (ore, oim) = (&mut out.re[..n], &mut out.im[..n]);
            for i in 0..n {
                ore[i] = mre[i] * wre[i] - mim[i] * wim[i];
                oim[i] = mre[i] * wim[i] + mim[i] * wre[i];
            }
        }
        for &(v, j) in inputs {
            out.add_scaled(v, &self.columns_in[j]);
        }
        self.project_rows(out, acc);
    }

    /// $\mathrm{Re}\,R_c\,$`out` into `acc`, one entry per crack direction.
    fn project_rows(&self, out: &Split, acc: &mut [f64]) {
        for (row, a) in self.crack_rows.iter().zip(acc.iter_mut()) {
            *a = row.real_dot(out);
        }
    }

    /// `out` = μ∘w + (h/α)∘b, and `acc` as in [`ModalPropagator::advance`] (the first step of a
    /// run, whose b is known as such).
    fn advance_from(&self, w: &Split, b: &Split, out: &mut Split, acc: &mut [f64]) {
        for i in 0..self.mode_count() {
            let v = self.mu.get(i) * w.get(i) + self.gain.get(i) * b.get(i);
            (out.re[i], out.im[i]) = (v.re, v.im);
        }
        self.project_rows(out, acc);
    }

    /// The modal load b of `run`'s instant.
    fn load_of(&self, run: &Running) -> Split {
        if let Some(b) = &run.b0 {
            return b.clone();
        }
        let mut b = self.gravity.clone();
        for (v, col) in run.values.iter().zip(&self.forces) {
            b.add_scaled(*v, col);
        }
        for (v, col) in run.g.iter().zip(&self.cracks) {
            b.add_scaled(*v, col);
        }
        b
    }

    /// $z = (w + \tfrac h2 b)/\alpha$
    fn modal_state(&self, w: &Split, b: &Split) -> Split {
        let half = 0.5 * self.key[1];
        Split::collect(
            (0..self.mode_count())
                .map(|i| (w.get(i) + b.get(i) * c64::new(half, 0.0)) * self.inv_alpha.get(i)),
        )
    }
}

/// The advanced modes' coordinates $V^{-1}x$ of a real vector x over (q, q̇), from the rows
/// `inverse` of $V^{-1}$.
fn coordinates(inverse: &[Split], x: &[f64]) -> Split {
    Split::collect(inverse.iter().map(|row| {
        let re: f64 = row.re.iter().zip(x).map(|(a, b)| a * b).sum();
        let im: f64 = row.im.iter().zip(x).map(|(a, b)| a * b).sum();
        c64::new(re, im)
    }))
}

/// The running modal state: w, and the modal load b of the current instant as the values of
/// the load columns and the crack forces g (or, before the first step, b itself, from the
/// state's acceleration).
struct Running {
    w: Split,
    b0: Option<Split>,
    values: Vec<f64>,
    g: Vec<f64>,
}

/// A modal step's work space: y*, I + ΔX P, the new w's share of y* (one entry per crack
/// direction) and the load columns that enter w's update as (value, index in `columns_in`).
struct Work {
    y: Vec<f64>,
    a: Vec<f64>,
    acc: Vec<f64>,
    inputs: Vec<(f64, usize)>,
}

impl Simulator {
    /// Modes the last [`Simulator::run_held`] advanced (one per conjugate pair), None when it
    /// took dense steps (a full model, or no modal basis at that speed).
    pub fn modal_mode_count(&self) -> Option<usize> {
        self.modal
            .as_ref()
            .and_then(|(_, p)| p.as_ref())
            .map(|p| p.mode_count())
    }

    /// `steps` internal steps of `h_s` at the held speed `speed_rad_s` with the probe force
    /// `probe_force_n` held, calling `sample` with the outputs after every `sample_every`-th
    /// step (0: never). The steps are those of [`Simulator::step`]: the same Newmark map, so
    /// the same response up to rounding; a reduced model takes them in its complex modal
    /// coordinates ([`self`](crate::analysis::transient::modal_step)), which costs one
    /// eigen-solve per (speed, step) and then O(r) per step. A failed step leaves the state
    /// of the step before it.
    pub fn run_held(
        &mut self,
        h_s: f64,
        steps: usize,
        speed_rad_s: f64,
        probe_force_n: [f64; 2],
        sample_every: usize,
        mut sample: impl FnMut(Outputs) -> Result<()>,
    ) -> Result<()> {
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(Error::invalid(
                "time step",
                h_s,
                "must be positive and finite",
            ));
        }
        finite("speed_rad_s", speed_rad_s)?;
        finite("force_v_n", probe_force_n[0])?;
        finite("force_w_n", probe_force_n[1])?;
        let segment = SpeedSegment::constant(speed_rad_s);
        let modal = self.reduction.is_some() && h_s >= SHORTEST_IMPLICIT_STEP_S && steps > 0;
        let key = [speed_rad_s, h_s];
        if modal && self.modal.as_ref().is_none_or(|(k, _)| *k != key) {
            // a basis that cannot be had is remembered as such: the dense steps are taken at
            // this (speed, step) without trying the eigen-solve again
            let built = ModalPropagator::new(self, speed_rad_s, h_s).ok();
            self.modal = Some((key, built.map(std::sync::Arc::new)));
        }
        let propagator = match (&self.modal, modal) {
            (Some((k, Some(p))), true) if *k == key => p.clone(),
            _ => {
                for k in 0..steps {
                    self.step(h_s, segment, probe_force_n)?;
                    if sample_every > 0 && (k + 1) % sample_every == 0 {
                        sample(self.outputs())?;
                    }
                }
                return Ok(());
            }
        };
        self.adopt_inputs(segment, probe_force_n)?;
        let p = &*propagator;
        let r = self.dof_count();
        let st = &self.state;
        // z₀ = V⁻¹x, b₀ = V⁻¹ẋ − Λz₀ (from the state's acceleration, whatever it is, as the
        // dense step uses it), w₀ = αz₀ − (h/2)b₀
        let pair = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().chain(b).copied().collect() };
        let z0 = coordinates(&p.inverse, &pair(&st.displacement, &st.velocity));
        let dz = coordinates(&p.inverse, &pair(&st.velocity, &st.acceleration));
        let half = 0.5 * h_s;
        let modes = p.mode_count();
        let b0 = Split::collect((0..modes).map(|i| dz.get(i) - p.lambda.get(i) * z0.get(i)));
        let w0 = Split::collect(
            (0..modes).map(|i| z0.get(i) / p.inv_alpha.get(i) - b0.get(i) * c64::new(half, 0.0)),
        );
        let m4 = p.cracks.len();
        let mut run = Running {
            w: w0,
            b0: Some(b0),
            values: vec![0.0; p.force_dofs.len()],
            g: vec![0.0; m4],
        };
        let output_dofs: Vec<usize> = self
            .probe_dofs
            .iter()
            .copied()
            .chain([
                self.index(self.probe_node, 2),
                self.index(self.probe_node, 3),
            ])
            .chain(self.bearing_dofs.iter().flatten().copied())
            .flatten()
            .collect();
        let mut rhs = std::mem::take(&mut self.rhs);
        let mut work = Work {
            y: vec![0.0; m4],
            a: vec![0.0; m4 * m4],
            acc: vec![0.0; m4],
            inputs: Vec::with_capacity(2 + p.force_dofs.len() + m4),
        };
        // the next instant is formed in `next` and swapped in when the step succeeds
        let mut next = Running {
            w: Split::zeros(modes),
            b0: None,
            values: vec![0.0; p.force_dofs.len()],
            g: vec![0.0; m4],
        };
        let mut outcome = Ok(());
        let mut done = 0;
        for _ in 0..steps {
            let angle1 = self.state.angle_rad + speed_rad_s * h_s;
            let t1 = self.state.time_s + h_s;
            if let Err(e) = self.modal_step(
                p,
                &run,
                &mut next,
                angle1,
                t1,
                probe_force_n,
                &mut rhs,
                &mut work,
            ) {
                outcome = Err(e);
                break;
            }
            std::mem::swap(&mut run, &mut next);
            self.state.time_s = t1;
            self.state.angle_rad = angle1;
            done += 1;
            if sample_every > 0 && done % sample_every == 0 {
                self.materialise(p, &run, &output_dofs);
                self.state.speed_rad_s = speed_rad_s;
                if let Err(e) = sample(self.outputs()) {
                    outcome = Err(e);
                    break;
                }
            }
        }
        self.rhs = rhs;
        if done > 0 {
            // (a run whose first step failed leaves the state as it was, not its rounding
            // through the modal basis)
            let all: Vec<usize> = (0..r).collect();
            self.materialise(p, &run, &all);
            self.state.speed_rad_s = speed_rad_s;
            self.state.inputs = Some(LoadInputs {
                speed_rad_s,
                acceleration_rad_s2: 0.0,
                probe_force_n,
                external: self.external_at(self.state.time_s),
            });
        }
        outcome
    }

    /// One modal step from `run` to `t1`, `angle1`, into `next`: w advanced with the current
    /// b, then the crack force solved for and b of the new instant formed.
    #[allow(clippy::too_many_arguments)]
    fn modal_step(
        &mut self,
        p: &ModalPropagator,
        run: &Running,
        next: &mut Running,
        angle1: f64,
        t1: f64,
        probe_force_n: [f64; 2],
        rhs: &mut [f64],
        work: &mut Work,
    ) -> Result<()> {
        let Work { y, a, acc, inputs } = work;
        next.b0 = None;
        let speed = p.key[0];
        self.load(angle1, speed, 0.0, probe_force_n, rhs);
        if !self.external.is_empty() {
            self.add_external(&self.external_at(t1), rhs);
        }
        for (v, &d) in next.values.iter_mut().zip(&p.force_dofs) {
            *v = rhs[d] - self.gravity_force[d];
        }
        // w ← μw + (h/α)b with b as its load columns, and y* from the new w, in one pass
        match &run.b0 {
            Some(b) => p.advance_from(&run.w, b, &mut next.w, acc),
            None => {
                // the columns with a nonzero value: gravity, the load DOFs, the crack forces
                inputs.clear();
                inputs.push((1.0, 0));
                for (j, &v) in run.values.iter().enumerate() {
                    if v != 0.0 {
                        inputs.push((v, 1 + j));
                    }
                }
                for (j, &v) in run.g.iter().enumerate() {
                    if v != 0.0 {
                        inputs.push((v, 1 + run.values.len() + j));
                    }
                }
                p.advance(&run.w, inputs, &mut next.w, acc);
            }
        }
        let (values, g) = (&next.values, &mut next.g);
        for (c, yc) in y.iter_mut().enumerate() {
            let mut s = acc[c] + p.feed_gravity[c];
            for (v, feed) in values.iter().zip(&p.feed_forces) {
                s += v * feed[c];
            }
            *yc = s;
        }
        let m4 = y.len();
        g.iter_mut().for_each(|v| *v = 0.0);
        if m4 > 0 {
            self.breathing.kernel_changes(angle1, &mut self.kernels)?;
            if m4 == 4 {
                // one cracked element: the same solve in fixed-size algebra
                let kx = self.kernels[0];
                if kx != Matrix4::zeros() {
                    let a = Matrix4::identity() + kx * p.coupling4;
                    let rhs = -(kx * nalgebra::Vector4::from_column_slice(y));
                    let x = a
                        .lu()
                        .solve(&rhs)
                        .filter(|x| x.iter().all(|v| v.is_finite()))
                        .ok_or_else(|| {
                            Error::numerical(
                                "breathing update",
                                "the low-rank correction is singular",
                            )
                        })?;
                    g.copy_from_slice(x.as_slice());
                }
            } else if self.kernels.iter().any(|k| *k != Matrix4::zeros()) {
                // (I + ΔX P) g = −ΔX y*
                for i in 0..m4 {
                    let (e, li) = (i / 4, i % 4);
                    let kx = &self.kernels[e];
                    g[i] = -(0..4).map(|j| kx[(li, j)] * y[4 * e + j]).sum::<f64>();
                    for j in 0..m4 {
                        let s: f64 = (0..4)
                            .map(|t| kx[(li, t)] * p.coupling[(4 * e + t) * m4 + j])
                            .sum();
                        a[i * m4 + j] = s + if i == j { 1.0 } else { 0.0 };
                    }
                }
                super::solve_small(a, g, m4)?;
            }
        }
        if !(y.iter().all(|v| v.is_finite()) && g.iter().all(|v| v.is_finite())) {
            return Err(Error::numerical(
                "time step",
                "the response is no longer finite",
            ));
        }
        Ok(())
    }

    /// Write the displacement, velocity and acceleration of the reduced DOFs `dofs` from the
    /// modal state into the state.
    fn materialise(&mut self, p: &ModalPropagator, run: &Running, dofs: &[usize]) {
        let r = self.dof_count();
        let b = p.load_of(run);
        let z = p.modal_state(&run.w, &b);
        let zd = Split::collect((0..p.mode_count()).map(|i| p.lambda.get(i) * z.get(i) + b.get(i)));
        let st = &mut self.state;
        for &d in dofs {
            st.displacement[d] = p.rows[d].real_dot(&z);
            st.velocity[d] = p.rows[r + d].real_dot(&z);
            st.acceleration[d] = p.rows[r + d].real_dot(&zd);
        }
    }
}
