//! Alternating frequency–time (AFT) evaluation of the breathing cracks' forces (Cameron &
//! Griffin, J. Appl. Mech. 56 (1989) 149–154).
//!
//! The cracks act on the condensed coordinates $z = U^Tq$ (4 per cracked element, see
//! [`Breathing`]) through the force $g = \Delta X(\varphi)\,z$, where $\Delta X(\varphi)$ is the
//! kernel change of every cracked element with the shaft turned by φ: the same function of the
//! shaft angle, from the same breathing law and compliance tables, as in the time core. With
//! $z(\varphi) = \sum_{k=-H}^{H} Z_k e^{ik\varphi}$ sampled at $N$ equal shaft angles
//! $\varphi_j = 2\pi j/N$, the force's harmonics are
//! $$G_k = \frac1N\sum_{j} \Delta X(\varphi_j)\,z(\varphi_j)\,e^{-ik\varphi_j},\qquad |k| \le H.$$
//! Its exact Jacobian is $\partial G_k/\partial Z_l = \tilde D_{k-l}$ with
//! $\tilde D_p = \frac1N\sum_j \Delta X(\varphi_j)e^{-ip\varphi_j}$, the sampled Fourier coefficients of
//! the kernel change (they include its aliasing at N, so Newton's Jacobian is the derivative of
//! exactly this residual). A non-smooth opening (the switching law) has coefficients that fall
//! off slowly: N is kept well above 4H ([`default_samples`]).

use faer::c64;
use nalgebra::Matrix4;

use crate::analysis::transient::breathing_update::Breathing;
use crate::error::{Error, Result};

/// Samples per revolution when the caller leaves it open: 16 per harmonic kept, at least 64.
pub fn default_samples(harmonics: usize) -> usize {
    (16 * (harmonics + 1)).max(64)
}

/// The kernel changes of a rotor's cracked elements at N shaft angles, and their sampled
/// Fourier coefficients up to order 2H.
#[derive(Debug, Clone)]
pub struct CrackForces {
    samples: usize,
    harmonics: usize,
    elements: usize,
    /// ΔX of element e at sample j: `kernels[j * elements + e]`
    kernels: Vec<Matrix4<f64>>,
    /// $\tilde D_p$ of element e, p = −2H..=2H: `coefficients[(p + 2H) * elements + e]`
    coefficients: Vec<Matrix4<c64>>,
    /// $e^{2\pi i j/N}$, j = 0..N
    roots: Vec<c64>,
}

impl CrackForces {
    /// Sample the kernel changes of `breathing` at `samples` shaft angles per revolution, for
    /// `harmonics` harmonics (samples ≥ 4H + 1, so that every coefficient up to order 2H is
    /// its own).
    pub fn new(breathing: &Breathing, harmonics: usize, samples: usize) -> Result<Self> {
        if samples < 4 * harmonics + 1 {
            return Err(Error::invalid(
                "samples_per_revolution",
                samples,
                format!(
                    "must be at least 4H + 1 = {} for H = {harmonics}",
                    4 * harmonics + 1
                ),
            ));
        }
        let elements = breathing.element_count();
        let two_pi = 2.0 * std::f64::consts::PI;
        let roots: Vec<c64> = (0..samples)
            .map(|j| {
                let a = two_pi * j as f64 / samples as f64;
                c64::new(a.cos(), a.sin())
            })
            .collect();
        let mut kernels = vec![Matrix4::zeros(); samples * elements];
        for j in 0..samples {
            let angle = two_pi * j as f64 / samples as f64;
            breathing.kernel_changes(angle, &mut kernels[j * elements..(j + 1) * elements])?;
        }
        let orders = 4 * harmonics + 1;
        let mut coefficients = vec![Matrix4::zeros(); orders * elements];
        let scale = 1.0 / samples as f64;
        for (pi, p) in (-2 * harmonics as isize..=2 * harmonics as isize).enumerate() {
            for e in 0..elements {
                let mut d = Matrix4::<c64>::zeros();
                for j in 0..samples {
                    // e^{−ipφ_j}
                    let w = roots[index(-p * j as isize, samples)] * scale;
                    d += kernels[j * elements + e].map(|x| w * x);
                }
                coefficients[pi * elements + e] = d;
            }
        }
        Ok(Self {
            samples,
            harmonics,
            elements,
            kernels,
            coefficients,
            roots,
        })
    }

    /// Number of condensed coordinates (4 per cracked element).
    pub fn size(&self) -> usize {
        4 * self.elements
    }

    /// Samples per revolution.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// $G_k$, k = −H..=H (block k + H of the result, each of [`CrackForces::size`]) from the
    /// harmonics $Z_k$ in the same layout, through the time domain: synthesise z at every
    /// sample, apply ΔX there, analyse. z is a real signal, so its harmonics are conjugate
    /// symmetric ($Z_{-k} = \bar Z_k$, as every Newton iterate's are to rounding): z is
    /// synthesised from $Z_0, \dots, Z_H$ as $\mathrm{Re}\,Z_0 + 2\,\mathrm{Re}\sum_{k\ge1}Z_k e^{ik\varphi}$,
    /// the force is real, and $G_{-k} = \bar G_k$.
    pub fn force_harmonics(&self, z: &[c64]) -> Vec<c64> {
        let (h, m, n) = (self.harmonics, self.size(), self.samples);
        let hi = h as isize;
        let at = |k: usize| (k + h) * m;
        let mut g = vec![c64::new(0.0, 0.0); z.len()];
        let mut zj = vec![0.0; m];
        let mut gj = vec![0.0; m];
        let scale = 1.0 / n as f64;
        for j in 0..n {
            for (a, v) in zj.iter_mut().enumerate() {
                *v = z[at(0) + a].re;
            }
            for k in 1..=h {
                let w = self.roots[index(k as isize * j as isize, n)];
                let block = &z[at(k)..at(k) + m];
                for (a, b) in zj.iter_mut().zip(block) {
                    *a += 2.0 * (w.re * b.re - w.im * b.im);
                }
            }
            for e in 0..self.elements {
                let x = &self.kernels[j * self.elements + e];
                for r in 0..4 {
                    let mut s = 0.0;
                    for c in 0..4 {
                        s += x[(r, c)] * zj[4 * e + c];
                    }
                    gj[4 * e + r] = s;
                }
            }
            for k in 0..=h {
                let w = self.roots[index(-(k as isize) * j as isize, n)] * scale;
                let base = at(k);
                for (a, v) in gj.iter().enumerate() {
                    g[base + a] += w * *v;
                }
            }
        }
        for k in 1..=hi {
            for a in 0..m {
                g[((hi - k) as usize) * m + a] = g[at(k as usize) + a].conj();
            }
        }
        g
    }

    /// $\tilde D_p$ of cracked element `element` ($\partial G_k / \partial Z_l$ for k − l = p,
    /// |p| ≤ 2H).
    pub fn coefficient(&self, p: isize, element: usize) -> &Matrix4<c64> {
        let h2 = 2 * self.harmonics as isize;
        debug_assert!(p.abs() <= h2 && element < self.elements);
        &self.coefficients[((p + h2) as usize) * self.elements + element]
    }

    /// ΔX of cracked element `element` at sample `sample` (shaft angle 2π·sample/N).
    pub fn kernel(&self, sample: usize, element: usize) -> &Matrix4<f64> {
        &self.kernels[sample * self.elements + element]
    }

    /// Number of cracked elements.
    pub fn elements(&self) -> usize {
        self.elements
    }
}

/// `i` modulo `n` as an index.
fn index(i: isize, n: usize) -> usize {
    i.rem_euclid(n as isize) as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::definition::CrackDefinition;
    use crate::model::file::ModelFile;
    use crate::model::rotor::Rotor;
    use nalgebra::Vector4;

    /// The time-domain route (synthesis, ΔX at each angle, analysis) and the convolution with
    /// the coefficients it differentiates to are one linear map on the harmonics of real
    /// signals: $G_k = \sum_l \tilde D_{k-l} Z_l$.
    #[test]
    fn time_domain_forces_are_the_jacobians_convolution() {
        let mut def = ModelFile::default_model().build().unwrap().definition;
        def.cracks.push(CrackDefinition {
            position_m: 0.4 * def.length_m,
            depth_ratio: 0.5,
            orientation_rad: 0.7,
        });
        let rotor = Rotor::new(def).unwrap();
        let breathing = Breathing::new(&rotor).unwrap();
        let h = 3usize;
        let aft = CrackForces::new(&breathing, h, 40).unwrap();
        let m = aft.size();
        // the harmonics of a real signal: Z_{−k} = conj(Z_k), Z_0 real
        let hi = h as isize;
        let mut z = vec![c64::new(0.0, 0.0); (2 * h + 1) * m];
        for k in 0..=hi {
            for a in 0..m {
                let i = (k as usize * m + a) as f64;
                let v =
                    c64::new((0.3 * i).sin(), if k == 0 { 0.0 } else { (0.7 * i).cos() }) * 1e-5;
                z[((k + hi) as usize) * m + a] = v;
                z[((hi - k) as usize) * m + a] = v.conj();
            }
        }
        let g = aft.force_harmonics(&z);
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for k in -hi..=hi {
            let mut expect = Vector4::<c64>::zeros();
            for l in -hi..=hi {
                let zl = Vector4::from_fn(|r, _| z[((l + hi) as usize) * m + r]);
                expect += aft.coefficient(k - l, 0) * zl;
            }
            for r in 0..4 {
                let got = g[((k + hi) as usize) * m + r];
                worst = worst.max((got - expect[r]).norm());
                scale = scale.max(expect[r].norm());
            }
        }
        assert!(scale > 0.0);
        assert!(worst < 1e-12 * scale, "{worst:e} vs {scale:e}");
        assert!(CrackForces::new(&breathing, 3, 12).is_err());
    }
}
