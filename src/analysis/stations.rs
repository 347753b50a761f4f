//! Named places on a rotor where analyses put loads and read responses by default.
//!
//! One rule, used by the unbalance response, the time response and the FMU alike: "the disk"
//! is the first disk of the model and, on a shaft without disks, the mesh node nearest
//! midspan.

use crate::model::mesh;
use crate::model::rotor::Rotor;

/// Node of "the disk": the first disk, else the node nearest midspan.
pub fn reference_node(rotor: &Rotor) -> usize {
    match rotor.disk_nodes.first() {
        Some(&n) => n,
        None => mesh::nearest_node(&rotor.nodes_m, 0.5 * rotor.definition.length_m),
    }
}

/// A named station.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Station {
    /// `disk1`, `disk2`, … (or `midspan` without disks), `bearing1`, `bearing2`, …
    pub name: String,
    /// Mesh node (0-based, as in the model's node list).
    pub node: usize,
    /// Index of the bearing in the rotor's bearing list, for bearing stations.
    pub bearing: Option<usize>,
}

/// The disks (or the midspan node) then the bearings, in model order.
pub fn named(rotor: &Rotor) -> Vec<Station> {
    let mut out: Vec<Station> = if rotor.disk_nodes.is_empty() {
        vec![Station {
            name: "midspan".into(),
            node: reference_node(rotor),
            bearing: None,
        }]
    } else {
        rotor
            .disk_nodes
            .iter()
            .enumerate()
            .map(|(i, &n)| Station {
                name: format!("disk{}", i + 1),
                node: n,
                bearing: None,
            })
            .collect()
    };
    for (i, &n) in rotor.bearing_nodes.iter().enumerate() {
        out.push(Station {
            name: format!("bearing{}", i + 1),
            node: n,
            bearing: Some(i),
        });
    }
    out
}

/// A sensor anywhere along the shaft: the translation (v, w) at `position_m`, interpolated in
/// its element with the Timoshenko element's translation shape functions
/// ([`crate::element::shaft::translation_shape`]). Exact at the nodes, and between them for
/// loads applied at the nodes; inside a cracked element the crack's local flexibility is not
/// in the shape functions (its node values stay exact). A layered element uses the shear
/// parameter of the sum of its sections, 12 ΣEI / (ΣκGA ℓ²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// Axial position \[m\].
    pub position_m: f64,
    /// Element that holds it.
    pub element: usize,
    /// Weights of the element's V-plane DOFs `[v₁, Γ₁, v₂, Γ₂]`.
    shape: [f64; 4],
    /// Reduced indices: V plane `[v₁, Γ₁, v₂, Γ₂]`, W plane `[w₁, β₁, w₂, β₂]`.
    dofs: [[Option<usize>; 4]; 2],
}

impl Probe {
    /// A probe at `position_m` on `rotor`'s shaft, in [0, L].
    pub fn at(rotor: &Rotor, position_m: f64) -> crate::Result<Self> {
        let length = rotor.definition.length_m;
        if !(position_m.is_finite() && (0.0..=length).contains(&position_m)) {
            return Err(crate::Error::invalid(
                "probe position",
                position_m,
                format!("must be on the shaft, in [0, {length}] m"),
            ));
        }
        let x = &rotor.nodes_m;
        let e = x[1..x.len() - 1]
            .partition_point(|&n| n <= position_m)
            .min(rotor.element_count() - 1);
        let l = x[e + 1] - x[e];
        let sections = &rotor.element_sections[e];
        let all = std::iter::once(&sections.body).chain(sections.layers.iter());
        let (ei, kga) = all.fold((0.0, 0.0), |(ei, kga), s| {
            (ei + s.ei_n_m2, kga + s.kappa_ga_n())
        });
        let phi = 12.0 * ei / (kga * l * l);
        let xi = ((position_m - x[e]) / l).clamp(0.0, 1.0);
        let r = |node: usize, local: usize| rotor.reduced(node, local);
        Ok(Self {
            position_m,
            element: e,
            shape: crate::element::shaft::translation_shape(l, phi, xi),
            dofs: [
                [r(e, 0), r(e, 3), r(e + 1, 0), r(e + 1, 3)],
                [r(e, 1), r(e, 2), r(e + 1, 1), r(e + 1, 2)],
            ],
        })
    }

    /// The mesh nodes the reading depends on: both nodes of its element, or only the one it
    /// sits on (the other node's shape weights are then zero).
    pub fn nodes(&self) -> Vec<usize> {
        [self.element, self.element + 1]
            .into_iter()
            .zip(self.shape.chunks_exact(2))
            .filter(|(_, weights)| weights.iter().any(|w| *w != 0.0))
            .map(|(node, _)| node)
            .collect()
    }

    /// The translation (v, w) \[m\] (or its rate, given velocities) from a vector on the free
    /// DOFs.
    pub fn displacement_m(&self, free: &[f64]) -> [f64; 2] {
        // the W plane's slope is −β
        let signs = [[1.0, 1.0, 1.0, 1.0], [1.0, -1.0, 1.0, -1.0]];
        std::array::from_fn(|plane| {
            self.dofs[plane]
                .iter()
                .zip(self.shape)
                .zip(signs[plane])
                .map(|((d, s), sign)| d.and_then(|i| free.get(i)).map_or(0.0, |q| sign * s * q))
                .sum()
        })
    }
}
