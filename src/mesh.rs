//! Mesh generation: node positions along the shaft with a node exactly at every required station
//! (disks, bearings, later cracks) and elements as even as the stations allow.

use crate::error::{Error, Result};

/// Node positions [m] for a shaft of `length_m` divided into `elements` elements, with nodes at
/// every position in `stations_m` (each in [0, length]).
///
/// The stations split the shaft into segments; each segment gets at least one element and the
/// remaining elements go one at a time to the segment whose elements are currently the longest,
/// which minimises the longest element. If there are more segments than `elements`, the mesh has
/// one element per segment (more than requested) and the returned count says so.
pub fn node_positions(length_m: f64, elements: usize, stations_m: &[f64]) -> Result<Vec<f64>> {
    if !(length_m.is_finite() && length_m > 0.0) {
        return Err(Error::invalid(
            "shaft.length_m",
            length_m,
            "must be positive and finite",
        ));
    }
    if elements == 0 {
        return Err(Error::invalid(
            "shaft.elements",
            elements,
            "at least 1 element is needed",
        ));
    }
    // Stations closer than this are the same node.
    let merge = 1e-9 * length_m;
    let mut cuts: Vec<f64> = vec![0.0, length_m];
    for &x in stations_m {
        if !(x.is_finite() && (-merge..=length_m + merge).contains(&x)) {
            return Err(Error::invalid(
                "station",
                x,
                format!("must lie on the shaft, 0..{length_m} m"),
            ));
        }
        cuts.push(x.clamp(0.0, length_m));
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() <= merge);
    let seg: Vec<f64> = cuts.windows(2).map(|w| w[1] - w[0]).collect();
    let mut count = vec![1usize; seg.len()];
    for _ in seg.len()..elements {
        let (j, _) = seg
            .iter()
            .zip(&count)
            .enumerate()
            .max_by(|a, b| (a.1.0 / *a.1.1 as f64).total_cmp(&(b.1.0 / *b.1.1 as f64)))
            .expect("at least one segment");
        count[j] += 1;
    }
    let mut nodes = Vec::with_capacity(count.iter().sum::<usize>() + 1);
    for (j, (&len, &n)) in seg.iter().zip(&count).enumerate() {
        for i in 0..n {
            nodes.push(cuts[j] + len * i as f64 / n as f64);
        }
    }
    nodes.push(length_m);
    Ok(nodes)
}

/// Index of the node closest to `x_m`.
pub fn nearest_node(nodes_m: &[f64], x_m: f64) -> usize {
    nodes_m
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - x_m).abs().total_cmp(&(b.1 - x_m).abs()))
        .map(|(i, _)| i)
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_without_stations() {
        let n = node_positions(1.0, 4, &[]).unwrap();
        assert_eq!(n, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    }

    #[test]
    fn stations_become_nodes_and_elements_stay_even() {
        let n = node_positions(1.25, 25, &[0.625, 0.425]).unwrap();
        assert_eq!(n.len(), 26);
        for s in [0.625, 0.425] {
            assert!(n.iter().any(|x| (x - s).abs() < 1e-15), "no node at {s}");
        }
        let lens: Vec<f64> = n.windows(2).map(|w| w[1] - w[0]).collect();
        let (lo, hi) = lens
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), &l| (a.min(l), b.max(l)));
        assert!(hi / lo < 1.25, "element length ratio {}", hi / lo);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(node_positions(1.0, 0, &[]).is_err());
        assert!(node_positions(-1.0, 3, &[]).is_err());
        assert!(node_positions(1.0, 3, &[1.5]).is_err());
    }
}
