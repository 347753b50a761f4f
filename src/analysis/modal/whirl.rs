//! Whirl direction of a complex mode shape (docs/physics.md §5).
//!
//! With $q = \mathrm{Re}(\phi e^{i\omega t})$, $\omega>0$, the orbit of node $j$ turns from $+Y$ towards
//! $+Z$ (the sense of the spin, forward) when $\mathrm{Im}(V_j\overline{W_j}) > 0$. The whirl index
//! $2\sum_j\mathrm{Im}(V_j\overline{W_j}) / \sum_j(|V_j|^2+|W_j|^2)$ is $+1$ for a circular forward
//! orbit, $-1$ for a circular backward orbit and $0$ for a planar mode.

use faer::c64;
use serde::{Deserialize, Serialize};

use crate::element::DOF_PER_NODE;

/// Whirl direction of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Whirl {
    /// Orbits turn with the spin.
    Forward,
    /// Orbits turn against the spin.
    Backward,
    /// Planar (or degenerate pair): no defined direction.
    None,
}

/// A mode whose whirl index is smaller than this in magnitude is reported as planar.
pub const PLANAR_THRESHOLD: f64 = 1e-4;

/// Whirl index in [-1, 1] of a full-DOF mode shape.
pub fn whirl_index(shape: &[c64]) -> f64 {
    let mut h = 0.0;
    let mut amp = 0.0;
    for node in shape.chunks_exact(DOF_PER_NODE) {
        let (v, w) = (node[0], node[1]);
        h += (v * w.conj()).im;
        amp += v.norm_sqr() + w.norm_sqr();
    }
    if amp == 0.0 { 0.0 } else { 2.0 * h / amp }
}

/// Classify a whirl index.
pub fn classify(index: f64) -> Whirl {
    if index > PLANAR_THRESHOLD {
        Whirl::Forward
    } else if index < -PLANAR_THRESHOLD {
        Whirl::Backward
    } else {
        Whirl::None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circular_orbits_are_classified() {
        // v = cos ωt, w = sin ωt → V = 1, W = -i: forward
        let fw = [
            c64::new(1.0, 0.0),
            c64::new(0.0, -1.0),
            c64::new(0.0, 0.0),
            c64::new(0.0, 0.0),
        ];
        assert!((whirl_index(&fw) - 1.0).abs() < 1e-15);
        let bw = [
            c64::new(1.0, 0.0),
            c64::new(0.0, 1.0),
            c64::new(0.0, 0.0),
            c64::new(0.0, 0.0),
        ];
        assert_eq!(classify(whirl_index(&bw)), Whirl::Backward);
        let planar = [
            c64::new(1.0, 0.0),
            c64::new(0.5, 0.0),
            c64::new(0.0, 0.0),
            c64::new(0.0, 0.0),
        ];
        assert_eq!(classify(whirl_index(&planar)), Whirl::None);
    }
}
