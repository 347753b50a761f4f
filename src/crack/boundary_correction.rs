//! Boundary-correction functions of the edge-cracked strip (Tada, Paris & Irwin, *The Stress
//! Analysis of Cracks Handbook*), as used by Papadopoulos & Dimarogonas for circular shafts
//! (docs/physics.md §4). `s` is the relative crack depth of the strip, $s = \bar y/\bar h < 1$.

/// $F_1(s)$: bending of the strip about the axis normal to its plane (edge moment $M_\eta$).
pub fn f1(s: f64) -> f64 {
    let lam = std::f64::consts::FRAC_PI_2 * s;
    if lam == 0.0 {
        return 0.752 + 0.37;
    }
    (lam.tan() / lam).sqrt() * (0.752 + 2.02 * s + 0.37 * (1.0 - lam.sin()).powi(3)) / lam.cos()
}

/// $F_2(s)$: bending of the strip in its plane (opening moment $M_\xi$).
pub fn f2(s: f64) -> f64 {
    let lam = std::f64::consts::FRAC_PI_2 * s;
    if lam == 0.0 {
        return 0.923 + 0.199;
    }
    (lam.tan() / lam).sqrt() * (0.923 + 0.199 * (1.0 - lam.sin()).powi(4)) / lam.cos()
}

/// $F_{II}(s)$: in-plane shear (mode II, shear force $F_\eta$).
pub fn f_ii(s: f64) -> f64 {
    (1.122 - 0.561 * s + 0.085 * s * s + 0.180 * s.powi(3)) / (1.0 - s).sqrt()
}

/// $F_{III}(s)$: anti-plane shear (mode III, shear force $F_\xi$).
pub fn f_iii(s: f64) -> f64 {
    let lam = std::f64::consts::FRAC_PI_2 * s;
    if lam == 0.0 {
        return 1.0;
    }
    (lam.tan() / lam).sqrt()
}

/// All four factors at once, sharing the trigonometry: $(F_1, F_2, F_{II}, F_{III})$.
pub fn strip_factors(s: f64) -> (f64, f64, f64, f64) {
    let lam = std::f64::consts::FRAC_PI_2 * s;
    if lam == 0.0 {
        return (0.752 + 0.37, 0.923 + 0.199, 1.122, 1.0);
    }
    let (sin, cos) = lam.sin_cos();
    let g = (sin / (cos * lam)).sqrt(); // sqrt(tan λ / λ)
    let one_minus = 1.0 - sin;
    let f1 = g * (0.752 + 2.02 * s + 0.37 * one_minus.powi(3)) / cos;
    let f2 = g * (0.923 + 0.199 * one_minus.powi(4)) / cos;
    let fii = (1.122 - 0.561 * s + 0.085 * s * s + 0.180 * s.powi(3)) / (1.0 - s).sqrt();
    (f1, f2, fii, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shallow-crack limits: the edge-crack factor 1.122 for tension/bending-type loading.
    #[test]
    fn combined_evaluation_matches_separate() {
        for s in [0.0, 1e-6, 0.1, 0.3, 0.49] {
            let (a, b, c, d) = strip_factors(s);
            for (x, y) in [(a, f1(s)), (b, f2(s)), (c, f_ii(s)), (d, f_iii(s))] {
                assert!((x - y).abs() <= 1e-14 * y.abs(), "s={s}: {x} vs {y}");
            }
        }
    }

    #[test]
    fn shallow_limits_are_continuous() {
        for f in [f1, f2, f_ii, f_iii] {
            assert!((f(1e-9) - f(0.0)).abs() < 1e-6);
        }
        assert!((f2(0.0) - 1.122).abs() < 1e-12);
        assert!((f_ii(0.0) - 1.122).abs() < 1e-12);
    }
}
