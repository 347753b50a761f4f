//! Contour lines of a gridded field: levels at round numbers, and marching squares.

/// About `count` levels at round steps (1, 2 or 5 × 10ⁿ) strictly inside (lo, hi).
pub fn levels(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if count == 0 || hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return Vec::new();
    }
    let raw = (hi - lo) / (count + 1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).floor() as i64 + 1;
    (first..)
        .map(|k| k as f64 * step)
        .take_while(|v| *v < hi)
        .filter(|v| *v > lo)
        .collect()
}

/// The segments where the field `values[j][i]` (at `xs[i]`, `ys[j]`, bilinear between the
/// nodes) crosses `level`; a saddle cell is resolved by the value at its centre.
pub fn segments(xs: &[f64], ys: &[f64], values: &[Vec<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..xs.len().saturating_sub(1) {
            // corners counter-clockwise from lower left
            let c = [
                (xs[i], ys[j], values[j][i]),
                (xs[i + 1], ys[j], values[j][i + 1]),
                (xs[i + 1], ys[j + 1], values[j + 1][i + 1]),
                (xs[i], ys[j + 1], values[j + 1][i]),
            ];
            if c.iter().any(|p| !p.2.is_finite()) {
                continue;
            }
            // the crossing on each edge (k, k+1), if the level separates its ends
            let cross = |k: usize| -> Option<(f64, f64)> {
                let (a, b) = (c[k], c[(k + 1) % 4]);
                ((a.2 < level) != (b.2 < level)).then(|| {
                    let t = (level - a.2) / (b.2 - a.2);
                    (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
                })
            };
            let hits: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|k| cross(k).map(|p| (k, p))).collect();
            match hits.len() {
                // a level through a corner crosses both its edges there: no segment
                2 if hits[0].1 == hits[1].1 => {}
                2 => out.push([hits[0].1, hits[1].1]),
                4 => {
                    // a saddle: pair the crossings around the corners on the centre's side
                    let centre = c.iter().map(|p| p.2).sum::<f64>() / 4.0;
                    let corner_above = c[0].2 >= level;
                    if (centre >= level) == corner_above {
                        out.push([hits[0].1, hits[1].1]);
                        out.push([hits[2].1, hits[3].1]);
                    } else {
                        out.push([hits[3].1, hits[0].1]);
                        out.push([hits[1].1, hits[2].1]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_round_and_inside() {
        assert_eq!(levels(0.0, 1.0, 4), vec![0.2, 0.4, 0.6000000000000001, 0.8]);
        let l = levels(0.9712, 0.99994, 5);
        assert!(l.iter().all(|v| *v > 0.9712 && *v < 0.99994), "{l:?}");
        assert!((4..=8).contains(&l.len()), "{l:?}");
        assert!(levels(1.0, 1.0, 5).is_empty());
        assert!(levels(0.0, 1.0, 0).is_empty());
    }

    #[test]
    fn a_plane_field_gives_straight_contours_at_the_right_place() {
        // f = x + 2y on a 5 × 4 grid: the level 1.5 is the line x = 1.5 − 2y
        let xs: Vec<f64> = (0..5).map(|i| i as f64 * 0.5).collect();
        let ys: Vec<f64> = (0..4).map(|j| j as f64 * 0.25).collect();
        let values: Vec<Vec<f64>> = ys
            .iter()
            .map(|y| xs.iter().map(|x| x + 2.0 * y).collect())
            .collect();
        // 1.5 passes through grid nodes, 1.3 between them: x = level − 2y from y = 0 to level/2
        for level in [1.5, 1.3] {
            let segs = segments(&xs, &ys, &values, level);
            let mut length = 0.0;
            for s in &segs {
                for (x, y) in s {
                    assert!(
                        (x + 2.0 * y - level).abs() < 1e-12,
                        "({x}, {y}) off the line"
                    );
                }
                length += (s[1].0 - s[0].0).hypot(s[1].1 - s[0].1);
            }
            let whole = level.hypot(level / 2.0);
            assert!(
                (length - whole).abs() < 1e-12,
                "{level}: {length} vs {whole}: {segs:?}"
            );
        }
    }
}
