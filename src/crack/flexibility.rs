//! Local flexibility of a transverse crack in a (graded) circular shaft: paper Eqs. 5–6 with the
//! strip method of Dimarogonas & Papadopoulos (docs/physics.md §4).
//!
//! Castigliano's theorem applied to the strain energy released by the crack,
//! $C_{ij} = \partial^2 U_c / \partial P_i \partial P_j$ with
//! $U_c = \iint [ (\sum K_I)^2 / E' + (\sum K_{II})^2 / E' + (1+\nu)(\sum K_{III})^2 / E ]\,dA$,
//! where $E(r,T)$ and $\nu(r,T)$ are evaluated at the radius of each point of the crack face.
//!
//! Crack frame: $\eta$ points from the shaft centre to the crack mouth, $\xi = e_X \times \eta$ runs
//! along the crack front. Loads, in this order: shear $F_\eta$ (mode II), shear $F_\xi$ (mode III),
//! edge moment $M_\eta$, opening moment $M_\xi$ (mode I). Lengths are normalised by $R$: strip
//! coordinate $\bar x \in [-\bar b, \bar b]$, $\bar b = \sqrt{\bar\alpha(2-\bar\alpha)}$, depth below the
//! surface $\bar y \in [0, \bar a(\bar x)]$, $\bar a = \sqrt{1-\bar x^2} - (1-\bar\alpha)$, strip height
//! $\bar h = 2\sqrt{1-\bar x^2}$, relative depth $s = \bar y / \bar h$.
//!
//! **Partial opening** (the paper gives no model): only the part of the crack face where the
//! static bending stress is tensile is open. The static load acts along $-Y$ (gravity, vertical
//! V-plane), so a point at fixed-frame height $Y$ is open when $Y < 0$: the closure line is the
//! neutral axis $Y = 0$ of the uncracked section. The integrals run over the open part only; for
//! an orientation θ (angle of the crack mouth from $+Y$ towards $+Z$) θ = 180° is fully open and
//! θ = 0 fully closed. The open region is bounded by straight lines in the strip coordinates, so
//! its limits are computed exactly and the quadrature never straddles the closure line.

use multiversion::multiversion;
use nalgebra::Matrix4;
use serde::{Deserialize, Serialize};

use super::boundary_correction::strip_factors;
use crate::error::{Error, Result};
use crate::quadrature::gauss_legendre_cached;
use crate::section::ShaftMaterial;

/// Plane condition of the energy release rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PlaneCondition {
    /// $E' = E$ (paper Eq. 5). Default.
    #[default]
    Stress,
    /// $E' = E/(1-\nu^2)$ (Papadopoulos & Dimarogonas, ROSS).
    Strain,
}

/// Options of the crack flexibility model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlexibilityOptions {
    /// Plane stress (default) or plane strain.
    #[serde(default)]
    pub plane: PlaneCondition,
    /// Shear-stress factor $k_s$ in the mode II/III intensity factors (default 1, docs/physics.md §4).
    #[serde(default = "one")]
    pub shear_factor: f64,
    /// Multiplier on every crack compliance (default 1: standard LEFM). Table 3 of the paper is
    /// reproduced only with ≈ π² (docs/physics.md §6).
    #[serde(default = "one")]
    pub compliance_scale: f64,
    /// Gauss–Legendre points per direction and per sub-interval (convergence is tested).
    #[serde(default = "default_points")]
    pub quadrature_points: usize,
}

fn one() -> f64 {
    1.0
}
fn default_points() -> usize {
    16
}

impl Default for FlexibilityOptions {
    fn default() -> Self {
        Self {
            plane: PlaneCondition::Stress,
            shear_factor: 1.0,
            compliance_scale: 1.0,
            quadrature_points: 40,
        }
    }
}

impl FlexibilityOptions {
    /// Check the options.
    pub fn validate(&self) -> Result<()> {
        if !(self.shear_factor.is_finite() && self.shear_factor > 0.0) {
            return Err(Error::invalid(
                "crack_model.shear_factor",
                self.shear_factor,
                "must be positive",
            ));
        }
        if !(self.compliance_scale.is_finite() && self.compliance_scale >= 0.0) {
            return Err(Error::invalid(
                "crack_model.compliance_scale",
                self.compliance_scale,
                "must be finite and >= 0",
            ));
        }
        if !(4..=400).contains(&self.quadrature_points) {
            return Err(Error::invalid(
                "crack_model.quadrature_points",
                self.quadrature_points,
                "must be in 4..=400",
            ));
        }
        Ok(())
    }
}

/// Which part of the crack face is open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Opening {
    /// The whole face (the paper's θ = 180° reference state, at any orientation).
    Full,
    /// The part in tension under the static load along −Y, for the crack mouth at angle
    /// `orientation_rad` from +Y towards +Z.
    Partial {
        /// Orientation θ \[rad\].
        orientation_rad: f64,
    },
}

/// Crack compliance in the crack frame [m/N for shear, 1/(N m) for moments].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CrackCompliance {
    /// $C_{11}$: shear $F_\eta$ (mode II) [m/N].
    pub c11: f64,
    /// $C_{22}$: shear $F_\xi$ (mode III) [m/N].
    pub c22: f64,
    /// $C_{33}$: edge moment $M_\eta$ [1/(N m)].
    pub c33: f64,
    /// $C_{34}$: coupling of the two moments (zero for a symmetric open region) [1/(N m)].
    pub c34: f64,
    /// $C_{44}$: opening moment $M_\xi$ (mode I, the dominant term) [1/(N m)].
    pub c44: f64,
}

impl CrackCompliance {
    /// The five entries (c11, c22, c33, c34, c44), for tables and interpolation.
    pub fn to_array(&self) -> [f64; 5] {
        [self.c11, self.c22, self.c33, self.c34, self.c44]
    }

    /// Inverse of [`CrackCompliance::to_array`].
    pub fn from_array(v: [f64; 5]) -> Self {
        Self {
            c11: v[0],
            c22: v[1],
            c33: v[2],
            c34: v[3],
            c44: v[4],
        }
    }

    /// 4×4 matrix on $(F_\eta, F_\xi, M_\eta, M_\xi)$.
    pub fn matrix(&self) -> Matrix4<f64> {
        let mut c = Matrix4::zeros();
        c[(0, 0)] = self.c11;
        c[(1, 1)] = self.c22;
        c[(2, 2)] = self.c33;
        c[(2, 3)] = self.c34;
        c[(3, 2)] = self.c34;
        c[(3, 3)] = self.c44;
        c
    }

    /// The paper's §4.2 nondimensional values, read as docs/physics.md §4 explains (the printed
    /// $C/(\pi E_{SS}R)$ is dimensionally wrong): $\bar C = \pi E_{ref} R\,C$ for shear and
    /// $\pi E_{ref} R^3 C$ for moments, $E_{ref}$ = SUS304 at 300 K (or the homogeneous material).
    pub fn nondimensional(&self, reference_modulus_pa: f64, radius_m: f64) -> CrackCompliance {
        let pi = std::f64::consts::PI;
        let s = pi * reference_modulus_pa * radius_m;
        let m = s * radius_m * radius_m;
        CrackCompliance {
            c11: self.c11 * s,
            c22: self.c22 * s,
            c33: self.c33 * m,
            c34: self.c34 * m,
            c44: self.c44 * m,
        }
    }
}

/// Compliance of a crack of relative depth `depth_ratio` = α/R ∈ [0, 1] in a solid shaft of
/// radius `radius_m` made of `material`.
pub fn crack_compliance(
    material: &ShaftMaterial,
    radius_m: f64,
    depth_ratio: f64,
    opening: Opening,
    options: &FlexibilityOptions,
) -> Result<CrackCompliance> {
    crack_compliance_tube(material, radius_m, 0.0, depth_ratio, opening, options)
}

/// Compliance of a crack of relative depth `depth_ratio` = α/R (R the outer radius) in a tube of
/// outer radius `radius_m` and bore ratio `bore_ratio` = r_i/R ∈ [0, 1) (0: solid, exactly
/// [`crack_compliance`]).
///
/// The strip integration runs over the material only (docs/physics.md §4): a strip that the
/// bore cuts is the wall above it, of height $\bar h = \sqrt{1-\bar x^2} - \sqrt{m^2-\bar x^2}$,
/// whose bending stress $\sigma = M t/I$ varies linearly from the surface to the bore; it is
/// split into the strip's membrane part (mean over the wall, Tada's tension factor $F_1$) and
/// its bending part (half the difference, $F_2$). A solid strip has no membrane part, so at
/// m = 0 the formula is the solid one term by term. The section constants are the tube's:
/// $I = \pi R^4 (1 - m^4)/4$ for the moments and $A = \pi R^2 (1 - m^2)$ for the shear forces.
/// A crack whose front reaches the bore (α/R ≥ 1 − m, a through-wall crack) is refused: the
/// strip model of a part-through crack no longer applies. A graded material follows its law
/// through the wall (0 at the bore, 1 at the surface), as in [`crate::section`].
#[multiversion(targets("x86_64+avx2+fma"))]
pub fn crack_compliance_tube(
    material: &ShaftMaterial,
    radius_m: f64,
    bore_ratio: f64,
    depth_ratio: f64,
    opening: Opening,
    options: &FlexibilityOptions,
) -> Result<CrackCompliance> {
    options.validate()?;
    if !(depth_ratio.is_finite() && (0.0..=1.0).contains(&depth_ratio)) {
        return Err(Error::invalid(
            "depth_ratio",
            depth_ratio,
            "α/R must lie in [0, 1] (the strip model breaks down past the centre)",
        ));
    }
    if !(radius_m.is_finite() && radius_m > 0.0) {
        return Err(Error::invalid("radius", radius_m, "must be positive"));
    }
    let m = bore_ratio;
    if !(m.is_finite() && (0.0..1.0).contains(&m)) {
        return Err(Error::invalid(
            "bore ratio",
            m,
            "r_i/r_o must lie in [0, 1)",
        ));
    }
    if m > 0.0 && depth_ratio >= 1.0 - m {
        return Err(Error::invalid(
            "depth_ratio",
            depth_ratio,
            format!(
                "the crack reaches the bore (depth ratio ≥ 1 − r_i/r_o = {:.6}): a through-wall \
                 crack is outside the part-through strip model",
                1.0 - m
            ),
        ));
    }
    if depth_ratio == 0.0 {
        return Ok(CrackCompliance::default());
    }
    let alpha = depth_ratio;
    let b = (alpha * (2.0 - alpha)).sqrt();
    let (cos_t, sin_t) = match opening {
        Opening::Full => (-1.0, 0.0),
        Opening::Partial { orientation_rad } => (orientation_rad.cos(), orientation_rad.sin()),
    };
    // open range of the depth coordinate ȳ in the strip at x̄ (empty → None)
    let limits = |x: f64| -> Option<(f64, f64)> {
        let top = (1.0 - x * x).max(0.0).sqrt();
        let a = top - (1.0 - alpha);
        if a <= 0.0 {
            return None;
        }
        // point at depth ȳ is at distance t = top − ȳ from the centre along η;
        // fixed-frame Y = −x̄ sinθ + t cosθ; open where Y < 0
        let (mut lo, mut hi) = (0.0, a);
        if matches!(opening, Opening::Full) {
            return Some((lo, hi));
        }
        if cos_t.abs() < 1e-15 {
            // Y = −x̄ sinθ: the whole strip is open or closed
            if -x * sin_t < 0.0 {
                Some((lo, hi))
            } else {
                None
            }
        } else {
            let t_star = x * sin_t / cos_t; // Y = 0 at t = t*
            let y_star = top - t_star;
            if cos_t > 0.0 {
                // open where t < t*  ⇔  ȳ > y*
                lo = lo.max(y_star);
            } else {
                // open where t > t*  ⇔  ȳ < y*
                hi = hi.min(y_star);
            }
            if hi > lo { Some((lo, hi)) } else { None }
        }
    };
    // breakpoints of the outer integrand: where the closure line meets the surface or the front
    let mut cuts = vec![-b, b];
    if let Opening::Partial { .. } = opening {
        for x in [cos_t, -cos_t] {
            cuts.push(x);
        }
        if sin_t.abs() > 1e-15 {
            cuts.push((1.0 - alpha) * cos_t / sin_t);
        }
    }
    // E(r) varies with r = √(x̄² + t²), which has branch points at x̄ = ±i t off the real axis;
    // near the centre (t ≥ 1 − ᾱ small for deep cracks) they slow the outer rule down, so the
    // interval is also split at x̄ = 0 and ±2(1 − ᾱ) (graded material, cracks past R/2).
    if !matches!(material, ShaftMaterial::Homogeneous(_)) && alpha > 0.5 {
        let w = 2.0 * (1.0 - alpha);
        cuts.extend([0.0, w, -w]);
    }
    cuts.retain(|x| x.is_finite() && *x >= -b && *x <= b);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, c| (*a - *c).abs() < 1e-14);

    // Outer variable φ with x̄ = sin φ: then √(1 − x̄²) = cos φ is analytic and the rule
    // converges fast even when the crack front nears the surface (b̄ → 1).
    let rule = gauss_legendre_cached(options.quadrature_points);
    let (gx, gw) = (&rule.0, &rule.1);
    let profile = material.profile();
    let ks2 = options.shear_factor * options.shear_factor;
    let mut acc = [0.0f64; 5];
    for seg in cuts.windows(2) {
        let (p0, p1) = (
            seg[0].clamp(-1.0, 1.0).asin(),
            seg[1].clamp(-1.0, 1.0).asin(),
        );
        let (pm, ph) = (0.5 * (p0 + p1), 0.5 * (p1 - p0));
        for (&xi, &wi) in gx.iter().zip(gw) {
            let phi = pm + ph * xi;
            let (x, top) = phi.sin_cos();
            let Some((y0, y1)) = limits(x) else { continue };
            // the strip's material: surface to bore (t_in > 0) or surface to surface (solid)
            let t_in = if x.abs() < m {
                (m * m - x * x).sqrt()
            } else {
                -top
            };
            let h = top - t_in;
            // bending stress M t / I over the strip: membrane (mean) and bending (half range)
            let (c_membrane, c_bending) = if t_in > 0.0 {
                (0.5 * (top + t_in), 0.5 * (top - t_in))
            } else {
                (0.0, top)
            };
            // Inner variable u ∈ [0, 1] with ȳ = y0 + Δ u³: a graded E(r) such as (1 − r/R)^k
            // has a singular derivative at the surface (ȳ = 0), which the cubic map smooths out.
            let dy = y1 - y0;
            let wx = wi * ph * top; // dx̄ = cos φ dφ
            for (&yj, &wj) in gx.iter().zip(gw) {
                let u = 0.5 * (1.0 + yj);
                let y = y0 + dy * u * u * u;
                let wj = 0.5 * wj * 3.0 * dy * u * u;
                let s = y / h;
                let t = top - y;
                let r = (x * x + t * t).sqrt().min(1.0);
                let p = profile.at(if m > 0.0 { (r - m) / (1.0 - m) } else { r });
                let e = p.youngs_modulus_pa;
                let inv_e_prime = match options.plane {
                    PlaneCondition::Stress => 1.0 / e,
                    PlaneCondition::Strain => (1.0 - p.poisson_ratio * p.poisson_ratio) / e,
                };
                let w = wx * wj * y;
                let (g1, g2, gii, giii) = strip_factors(s);
                let wm = w * inv_e_prime;
                acc[0] += wm * ks2 * gii * gii;
                acc[1] += w * ks2 * (1.0 + p.poisson_ratio) * giii * giii / e;
                acc[2] += wm * x * x * g1 * g1;
                // K_I from M_ξ carries the sign of −t (compression on the crack side for M_ξ > 0)
                if c_membrane == 0.0 {
                    // a solid strip (written as before the bore was added: the same rounding)
                    acc[3] -= wm * x * top * g1 * g2;
                    acc[4] += wm * top * top * g2 * g2;
                } else {
                    let f_xi = c_membrane * g1 + c_bending * g2;
                    acc[3] -= wm * x * f_xi * g1;
                    acc[4] += wm * f_xi * f_xi;
                }
            }
        }
    }
    let pi = std::f64::consts::PI;
    let r = radius_m;
    // the tube's A and I relative to the solid's (1 at m = 0)
    let (area_ratio, inertia_ratio) = (1.0 - m * m, 1.0 - m.powi(4));
    let shear = 2.0 / (pi * r) * options.compliance_scale / (area_ratio * area_ratio);
    let moment =
        32.0 / (pi * r.powi(3)) * options.compliance_scale / (inertia_ratio * inertia_ratio);
    Ok(CrackCompliance {
        c11: shear * acc[0],
        c22: shear * acc[1],
        c33: moment * acc[2],
        c34: moment * acc[3],
        c44: moment * acc[4],
    })
}

/// [`crack_compliance`] with an exact-match memo: identification loops and Campbell/parameter
/// sweeps rebuild rotors with the same cracks over and over (only a position or a speed
/// changes), and a repeated evaluation then costs a hash look-up instead of a quadrature.
/// The memo keeps at most 4096 entries and is cleared when full.
pub fn crack_compliance_cached(
    material: &ShaftMaterial,
    radius_m: f64,
    depth_ratio: f64,
    opening: Opening,
    options: &FlexibilityOptions,
) -> Result<CrackCompliance> {
    crack_compliance_tube_cached(material, radius_m, 0.0, depth_ratio, opening, options)
}

/// [`crack_compliance_tube`] with the memo of [`crack_compliance_cached`].
pub fn crack_compliance_tube_cached(
    material: &ShaftMaterial,
    radius_m: f64,
    bore_ratio: f64,
    depth_ratio: f64,
    opening: Opening,
    options: &FlexibilityOptions,
) -> Result<CrackCompliance> {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    type Key = [u64; 17];
    static MEMO: OnceLock<Mutex<HashMap<Key, CrackCompliance>>> = OnceLock::new();
    let m = material.profile().key_bits();
    let (tag, theta) = match opening {
        Opening::Full => (0u64, 0.0f64),
        Opening::Partial { orientation_rad } => (1, orientation_rad),
    };
    let plane = match options.plane {
        PlaneCondition::Stress => 0u64,
        PlaneCondition::Strain => 1,
    };
    let key: Key = [
        m[0],
        m[1],
        m[2],
        m[3],
        m[4],
        m[5],
        m[6],
        m[7],
        radius_m.to_bits(),
        depth_ratio.to_bits(),
        tag,
        theta.to_bits(),
        plane,
        options.shear_factor.to_bits(),
        options.compliance_scale.to_bits(),
        options.quadrature_points as u64,
        bore_ratio.to_bits(),
    ];
    let memo = MEMO.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(c) = memo.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
        return Ok(*c);
    }
    let c = crack_compliance_tube(
        material,
        radius_m,
        bore_ratio,
        depth_ratio,
        opening,
        options,
    )?;
    let mut map = memo.lock().unwrap_or_else(|e| e.into_inner());
    if map.len() >= 4096 {
        map.clear();
    }
    map.insert(key, c);
    Ok(c)
}

/// Rotation $T_\theta$ from fixed-frame section loads $(F_Y, F_Z, M_Y, M_Z)$ to crack-frame loads
/// $(F_\eta, F_\xi, M_\eta, M_\xi)$ for the crack mouth at angle θ from +Y towards +Z.
pub fn crack_frame_rotation(orientation_rad: f64) -> Matrix4<f64> {
    let (c, s) = (orientation_rad.cos(), orientation_rad.sin());
    #[rustfmt::skip]
    let t = Matrix4::new(
        c, s, 0.0, 0.0,
        -s, c, 0.0, 0.0,
        0.0, 0.0, c, s,
        0.0, 0.0, -s, c,
    );
    t
}

/// Compliance in the fixed frame on $(F_Y, F_Z, M_Y, M_Z) = (F_v, F_w, M_\beta, M_\Gamma)$:
/// $T_\theta^T C_c T_\theta$.
pub fn fixed_frame(compliance: &CrackCompliance, orientation_rad: f64) -> Matrix4<f64> {
    let t = crack_frame_rotation(orientation_rad);
    t.transpose() * compliance.matrix() * t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::IsotropicProperties;

    fn steel() -> ShaftMaterial {
        ShaftMaterial::Homogeneous(IsotropicProperties {
            youngs_modulus_pa: 2.0e11,
            poisson_ratio: 0.3,
            density_kg_m3: 7800.0,
        })
    }

    /// Dimensionless integrals of docs/physics.md §4 (verified against ROSS's PAPADOPOULOS.csv for the
    /// open, mode-II and mode-III columns): Ĉ = C E' R³ (moments), C E' R (shear, without k_s and 1+ν).
    #[test]
    fn homogeneous_open_crack_matches_papadopoulos_table() {
        let table = [
            (0.2, 0.14461, 0.0094991, 0.010597, 0.0084305),
            (0.4, 0.72488, 0.10904, 0.058970, 0.047101),
            (0.6, 1.8922, 0.49402, 0.16088, 0.12921),
            (0.8, 3.9735, 1.6551, 0.33047, 0.26691),
            (1.0, 7.7904, 5.2664, 0.58836, 0.47693),
        ];
        let (e, r, nu) = (2.0e11, 0.05, 0.3);
        for (a, open, edge, m2, m3) in table {
            let c = crack_compliance(
                &steel(),
                r,
                a,
                Opening::Full,
                &FlexibilityOptions::default(),
            )
            .unwrap();
            let rel = |x: f64, y: f64| (x - y).abs() / y;
            assert!(
                rel(c.c44 * e * r.powi(3), open) < 2e-4,
                "α/R={a}: open {}",
                c.c44 * e * r.powi(3)
            );
            assert!(
                rel(c.c33 * e * r.powi(3), edge) < 2e-4,
                "α/R={a}: edge {}",
                c.c33 * e * r.powi(3)
            );
            assert!(
                rel(c.c11 * e * r, m2) < 2e-4,
                "α/R={a}: mode II {}",
                c.c11 * e * r
            );
            assert!(
                rel(c.c22 * e * r / (1.0 + nu), m3) < 2e-4,
                "α/R={a}: mode III {}",
                c.c22 * e * r / (1.0 + nu)
            );
            assert!(
                c.c34.abs() < 1e-12 * c.c44,
                "open crack couples the moments: {}",
                c.c34
            );
        }
    }

    /// The default 16-point rule against 96 points: homogeneous and graded (k = 0.5, whose
    /// (1 − r/R)^k has a singular derivative at the surface), both orientations of the gradation,
    /// shallow to almost through-centre cracks, open and partly open.
    #[test]
    fn quadrature_is_converged() {
        use crate::material::Constituent;
        use crate::section::{CeramicAt, GradationLaw, GradedMaterial};
        let fg = |at| {
            ShaftMaterial::Graded(Box::new(GradedMaterial {
                metal: Constituent::sus304(),
                ceramic: Constituent::zro2(),
                law: GradationLaw::Power,
                gradient_index: 0.5,
                ceramic_at: at,
                temperature_k: 600.0,
            }))
        };
        for material in [steel(), fg(CeramicAt::Core), fg(CeramicAt::Surface)] {
            for depth in [0.1, 0.5, 0.8, 0.99] {
                for opening in [
                    Opening::Full,
                    Opening::Partial {
                        orientation_rad: 2.0,
                    },
                    Opening::Partial {
                        orientation_rad: 0.7,
                    },
                ] {
                    let lo = crack_compliance(
                        &material,
                        0.05,
                        depth,
                        opening,
                        &FlexibilityOptions::default(),
                    )
                    .unwrap();
                    let hi = crack_compliance(
                        &material,
                        0.05,
                        depth,
                        opening,
                        &FlexibilityOptions {
                            quadrature_points: 96,
                            ..Default::default()
                        },
                    )
                    .unwrap();
                    for (a, b) in [
                        (lo.c11, hi.c11),
                        (lo.c22, hi.c22),
                        (lo.c33, hi.c33),
                        (lo.c44, hi.c44),
                    ] {
                        assert!(
                            (a - b).abs() <= 1e-7 * b.abs(),
                            "α/R={depth} {opening:?}: {a} vs {b}"
                        );
                    }
                    assert!(
                        (lo.c34 - hi.c34).abs() <= 1e-7 * hi.c44,
                        "{opening:?}: {} vs {}",
                        lo.c34,
                        hi.c34
                    );
                }
            }
        }
    }

    #[test]
    fn memo_returns_the_direct_values_for_each_distinct_input() {
        let o = FlexibilityOptions::default();
        for (depth, opening) in [
            (0.4, Opening::Full),
            (
                0.4,
                Opening::Partial {
                    orientation_rad: 1.0,
                },
            ),
            (0.41, Opening::Full),
        ] {
            let direct = crack_compliance(&steel(), 0.05, depth, opening, &o).unwrap();
            for _ in 0..2 {
                let cached = crack_compliance_cached(&steel(), 0.05, depth, opening, &o).unwrap();
                assert_eq!(cached, direct, "{depth} {opening:?}");
            }
        }
        let scaled = FlexibilityOptions {
            compliance_scale: 2.0,
            ..o
        };
        let a = crack_compliance_cached(&steel(), 0.05, 0.4, Opening::Full, &o).unwrap();
        let b = crack_compliance_cached(&steel(), 0.05, 0.4, Opening::Full, &scaled).unwrap();
        assert!((b.c44 / a.c44 - 2.0).abs() < 1e-12);
    }

    #[test]
    fn partial_opening_limits() {
        let o = FlexibilityOptions::default();
        let full = crack_compliance(&steel(), 0.05, 0.6, Opening::Full, &o).unwrap();
        let at180 = crack_compliance(
            &steel(),
            0.05,
            0.6,
            Opening::Partial {
                orientation_rad: std::f64::consts::PI,
            },
            &o,
        )
        .unwrap();
        let at0 = crack_compliance(
            &steel(),
            0.05,
            0.6,
            Opening::Partial {
                orientation_rad: 0.0,
            },
            &o,
        )
        .unwrap();
        assert!((at180.c44 - full.c44).abs() < 1e-12 * full.c44);
        assert_eq!(at0.c44, 0.0);
        // opening grows monotonically from closed (0) to open (180°)
        let mut last = 0.0;
        for deg in (0..=180).step_by(15) {
            let c = crack_compliance(
                &steel(),
                0.05,
                0.6,
                Opening::Partial {
                    orientation_rad: (deg as f64).to_radians(),
                },
                &o,
            )
            .unwrap();
            assert!(c.c44 >= last - 1e-20, "{deg}°: {} < {last}", c.c44);
            last = c.c44;
        }
    }
}
