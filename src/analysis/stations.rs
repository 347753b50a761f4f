//! Named places on a rotor where analyses put loads and read responses by default.
//!
//! One rule, used by the unbalance response, the time response and the FMU alike: "the disk"
//! is the first disk of the model and, on a shaft without disks, the mesh node nearest
//! midspan.

use crate::mesh;
use crate::rotor::Rotor;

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
