//! Mesh generation: node positions along the shaft with a node exactly at every required station
//! (disks, bearings, later cracks) and elements as even as the stations allow.

use crate::error::{Error, Result};

/// Node positions \[m\] for a shaft of `length_m` divided into `elements` elements, with nodes at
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

/// Where a crack sits in the mesh: the element that contains it and its distance from that
/// element's right node \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackSite {
    /// Element index.
    pub element: usize,
    /// Distance from the element's right node \[m\].
    pub distance_from_node2_m: f64,
}

/// Node positions with an element dedicated to each crack.
///
/// Each crack gets an element $[x_c - \ell_l, x_c + \ell_r]$ with $\ell_l, \ell_r \le h/2$
/// ($h = L/N$), shortened so it never reaches past a station (disk, bearing, shaft end) or the
/// midpoint to a neighbouring crack; nodes of the base mesh inside it are dropped, and base nodes
/// closer than $10^{-3}h$ to its ends merge with them. The crack element therefore moves with the
/// crack and the mesh changes continuously with the crack position: no frequency jump where a
/// crack crosses a base element boundary (a sub-element shrinking to zero length becomes a rigid
/// link, the same model as the merged node). A crack exactly at a station sits at the left end of
/// its element, i.e. just to the right of the disk or bearing.
pub fn node_positions_with_cracks(
    length_m: f64,
    elements: usize,
    stations_m: &[f64],
    cracks_m: &[f64],
) -> Result<(Vec<f64>, Vec<CrackSite>)> {
    let base = node_positions(length_m, elements, stations_m)?;
    if cracks_m.is_empty() {
        return Ok((base, Vec::new()));
    }
    let h = length_m / elements as f64;
    let mut hard: Vec<f64> = vec![0.0, length_m];
    hard.extend_from_slice(stations_m);
    hard.sort_by(f64::total_cmp);
    dedicate_crack_elements(base, &hard, length_m, cracks_m, |_| h)
}

/// Give each crack of `cracks_m` its own element in the `base` mesh (see
/// [`node_positions_with_cracks`]); `hard` are the nodes that must stay (shaft ends, piece
/// boundaries, stations) and `nominal(x)` the nominal element length where a crack at `x` lies.
fn dedicate_crack_elements(
    base: Vec<f64>,
    hard: &[f64],
    length_m: f64,
    cracks_m: &[f64],
    nominal: impl Fn(f64) -> f64,
) -> Result<(Vec<f64>, Vec<CrackSite>)> {
    let mut order: Vec<usize> = (0..cracks_m.len()).collect();
    order.sort_by(|&a, &b| cracks_m[a].total_cmp(&cracks_m[b]));
    // interval [lo, hi] of every crack (in input order) and its merge distance
    let mut intervals = vec![(0.0, 0.0); cracks_m.len()];
    let mut merges = vec![0.0; cracks_m.len()];
    for (k, &i) in order.iter().enumerate() {
        let x = cracks_m[i];
        let h = nominal(x);
        merges[i] = 1e-3 * h;
        let left_hard = hard
            .iter()
            .copied()
            .filter(|&s| s <= x + 1e-12 * length_m)
            .fold(0.0, f64::max);
        let right_hard = hard
            .iter()
            .copied()
            .filter(|&s| s > x + 1e-12 * length_m)
            .fold(length_m, f64::min);
        let mut half_l = (0.5 * h).min(x - left_hard);
        let mut half_r = (0.5 * h).min(right_hard - x);
        if k > 0 {
            half_l = half_l.min(0.5 * (x - cracks_m[order[k - 1]]));
        }
        if k + 1 < order.len() {
            half_r = half_r.min(0.5 * (cracks_m[order[k + 1]] - x));
        }
        intervals[i] = (x - half_l.max(0.0), x + half_r.max(0.0));
    }
    let inside = |p: f64| {
        intervals
            .iter()
            .zip(&merges)
            .any(|(&(lo, hi), &merge)| p > lo - merge && p < hi + merge)
    };
    let is_hard = |p: f64| hard.iter().any(|&s| (s - p).abs() <= 1e-12 * length_m);
    let mut nodes: Vec<f64> = base
        .into_iter()
        .filter(|&p| is_hard(p) || !inside(p))
        .collect();
    for &(lo, hi) in &intervals {
        nodes.push(lo);
        nodes.push(hi);
    }
    nodes.sort_by(f64::total_cmp);
    nodes.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * length_m);
    let sites = cracks_m
        .iter()
        .zip(&intervals)
        .map(|(&x, &(lo, hi))| {
            let element = nodes
                .partition_point(|&p| p < lo - 1e-12 * length_m)
                .min(nodes.len() - 2);
            CrackSite {
                element,
                distance_from_node2_m: (hi - x).max(0.0),
            }
        })
        .collect();
    Ok((nodes, sites))
}

/// Node positions of a shaft made of `pieces` (length \[m\], requested elements) from left to
/// right, with a node at every piece boundary and station and an element dedicated to each
/// crack (as [`node_positions_with_cracks`], whose nominal element length `h` is here that of
/// the piece holding the crack). One piece gives exactly [`node_positions_with_cracks`].
pub fn segmented_nodes(
    pieces: &[(f64, usize)],
    stations_m: &[f64],
    cracks_m: &[f64],
) -> Result<(Vec<f64>, Vec<CrackSite>)> {
    if let [(length_m, elements)] = pieces {
        return node_positions_with_cracks(*length_m, *elements, stations_m, cracks_m);
    }
    if pieces.is_empty() {
        return Err(Error::invalid(
            "shaft.segment",
            "none",
            "give at least one segment",
        ));
    }
    let mut starts = vec![0.0];
    for (len, _) in pieces {
        starts.push(starts[starts.len() - 1] + len);
    }
    let length_m = starts[pieces.len()];
    let merge = 1e-9 * length_m;
    for &x in stations_m.iter().chain(cracks_m) {
        if !(x.is_finite() && (-merge..=length_m + merge).contains(&x)) {
            return Err(Error::invalid(
                "station",
                x,
                format!("must lie on the shaft, 0..{length_m} m"),
            ));
        }
    }
    // the base mesh: each piece meshed with the stations inside it
    let mut base = vec![0.0];
    for (i, &(len, elements)) in pieces.iter().enumerate() {
        let (a, b) = (starts[i], starts[i + 1]);
        let inside: Vec<f64> = stations_m
            .iter()
            .filter(|&&x| x > a + merge && x < b - merge)
            .map(|&x| x - a)
            .collect();
        let local = node_positions(len, elements, &inside)?;
        base.extend(local[1..].iter().map(|x| a + x));
    }
    *base.last_mut().expect("nodes") = length_m;
    if cracks_m.is_empty() {
        return Ok((base, Vec::new()));
    }
    let mut hard: Vec<f64> = starts.clone();
    hard.extend_from_slice(stations_m);
    hard.sort_by(f64::total_cmp);
    let nominal = |x: f64| {
        let i = starts[1..pieces.len()]
            .partition_point(|&s| s <= x)
            .min(pieces.len() - 1);
        pieces[i].0 / pieces[i].1 as f64
    };
    dedicate_crack_elements(base, &hard, length_m, cracks_m, nominal)
}
