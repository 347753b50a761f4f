//! Cracks placed in the mesh: their checks, the element and segment that hold each, its open
//! compliance, and the stiffness of a cracked element under the breathing law.

use crate::crack::breathing::{BreathingLaw, CrackState, element_kernel};
use crate::crack::element::equilibrium_matrix;
use crate::crack::flexibility::{CrackCompliance, Opening, crack_compliance_tube_cached};
use crate::element::shaft::ElementMatrix;
use crate::element::shaft::ShaftElement;
use crate::error::{Error, Result};
use crate::model::definition::{CrackDefinition, RotorDefinition};
use crate::model::geometry::ElementSections;
use crate::model::geometry::{self, Segment};
use crate::model::mesh;

/// A crack placed in the mesh.
#[derive(Debug, Clone, Copy)]
pub struct PlacedCrack {
    /// The crack as defined.
    pub definition: CrackDefinition,
    /// Element that contains it.
    pub element: usize,
    /// Distance from the element's right node \[m\].
    pub distance_from_node2_m: f64,
    /// Fully open compliance in the crack frame.
    pub open_compliance: CrackCompliance,
    /// Segment of the shaft that holds it (its body's material is the cracked one).
    pub segment: usize,
    /// Outer radius of the cracked section at the crack \[m\].
    pub radius_m: f64,
    /// Bore ratio r_i/r_o of the cracked section at the crack (0: solid).
    pub bore_ratio: f64,
}

/// Check crack parameters before meshing; returns remarks for cracks closer than one diameter.
pub(crate) fn validate_cracks(
    d: &RotorDefinition,
    shaft: &[Segment],
    starts: &[f64],
) -> Result<Vec<String>> {
    d.crack_model.flexibility.validate()?;
    let mut warnings = Vec::new();
    for (i, c) in d.cracks.iter().enumerate() {
        let x = c.position_m;
        if !(x.is_finite() && x > 0.0 && x < d.length_m) {
            return Err(Error::invalid(
                format!("crack[{i}].position"),
                x / d.length_m,
                "must lie strictly inside the shaft, in (0, 1)",
            ));
        }
        if !(c.depth_ratio.is_finite()
            && (0.0..=crate::crack::MAX_DEPTH_RATIO).contains(&c.depth_ratio))
        {
            return Err(Error::invalid(
                format!("crack[{i}].depth_ratio"),
                c.depth_ratio,
                format!(
                    "α/R must lie in [0, {}]: a deeper crack leaves a ligament under 5 % of the \
                     radius, where the crack's compliance model has no support (the same limit \
                     as identify and the FMU)",
                    crate::crack::MAX_DEPTH_RATIO
                ),
            ));
        }
        if !c.orientation_rad.is_finite() {
            return Err(Error::invalid(
                format!("crack[{i}].orientation_deg"),
                c.orientation_rad.to_degrees(),
                "must be finite",
            ));
        }
        for (j, o) in d.cracks.iter().enumerate().take(i) {
            let gap = (o.position_m - x).abs();
            if gap <= 1e-9 * d.length_m {
                return Err(Error::invalid(
                    format!("crack[{i}].position"),
                    x / d.length_m,
                    format!(
                        "coincides with crack[{j}]; two cracks at one section cannot be separated"
                    ),
                ));
            }
            let local = |x: f64| {
                let (k, t) = geometry::locate(starts, x);
                shaft[k].body.diameters_at(t).0
            };
            if gap < local(x).max(local(o.position_m)) {
                warnings.push(format!(
                    "crack[{j}] and crack[{i}] are {gap:.3} m apart, less than one diameter: the model treats them as non-interacting"
                ));
            }
        }
    }
    Ok(warnings)
}

/// A source of crack compliances: (depth ratio, opening) → crack-frame compliance.
pub type ComplianceSource<'a> = &'a (dyn Fn(f64, Opening) -> Result<CrackCompliance> + Sync);

/// The compliance of crack `c` at `depth_ratio` from `source`, else by memoised quadrature on
/// its own section.
fn compliance_of(
    d: &RotorDefinition,
    shaft: &[Segment],
    c: &PlacedCrack,
    depth_ratio: f64,
    opening: Opening,
    source: Option<ComplianceSource>,
) -> Result<CrackCompliance> {
    match source {
        Some(f) => f(depth_ratio, opening),
        None => crack_compliance_tube_cached(
            &shaft[c.segment].body.material,
            c.radius_m,
            c.bore_ratio,
            depth_ratio,
            opening,
            &d.crack_model.flexibility,
        ),
    }
}

/// Put every crack into the element that contains it and compute its open compliance.
///
/// A crack cuts the body of the segment its element lies in, at the local diameters (a crack
/// exactly at a step belongs to the element right of it, like a crack at any station, and so
/// to the segment on the right; place it a little to the left to crack the other side).
pub(crate) fn place_cracks(
    d: &RotorDefinition,
    shaft: &[Segment],
    starts: &[f64],
    sites: &[mesh::CrackSite],
    sections: &[ElementSections],
    source: Option<ComplianceSource>,
) -> Result<Vec<PlacedCrack>> {
    let mut placed = Vec::with_capacity(d.cracks.len());
    for (i, c) in d.cracks.iter().enumerate() {
        let site = sites[i];
        let segment = sections[site.element].segment;
        let t = ((c.position_m - starts[segment]) / shaft[segment].length_m).clamp(0.0, 1.0);
        let (outer, inner) = shaft[segment].body.diameters_at(t);
        let mut crack = PlacedCrack {
            definition: *c,
            element: site.element,
            distance_from_node2_m: site.distance_from_node2_m,
            open_compliance: CrackCompliance::default(),
            segment,
            radius_m: 0.5 * outer,
            bore_ratio: inner / outer,
        };
        crack.open_compliance =
            compliance_of(d, shaft, &crack, c.depth_ratio, Opening::Full, source).map_err(|e| {
                match e {
                    Error::InvalidParameter { value, reason, .. } => Error::InvalidParameter {
                        field: format!("crack[{i}].depth_ratio"),
                        value,
                        reason,
                    },
                    other => other,
                }
            })?;
        placed.push(crack);
    }
    Ok(placed)
}

/// Stiffness of an element with cracks at their orientation, under the chosen breathing law.
pub(crate) fn cracked_element_stiffness(
    el: &ShaftElement,
    cracks: &[&PlacedCrack],
    d: &RotorDefinition,
    shaft: &[Segment],
    source: Option<ComplianceSource>,
) -> Result<ElementMatrix> {
    let law = d.crack_model.breathing;
    let states = cracks
        .iter()
        .map(|c| {
            let theta = c.definition.orientation_rad;
            let partial = if law == BreathingLaw::Partial {
                compliance_of(
                    d,
                    shaft,
                    c,
                    c.definition.depth_ratio,
                    Opening::Partial {
                        orientation_rad: theta,
                    },
                    source,
                )?
            } else {
                c.open_compliance
            };
            Ok(CrackState {
                orientation_rad: theta,
                distance_from_node2_m: c.distance_from_node2_m,
                open: c.open_compliance,
                partial,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let t = equilibrium_matrix(el.length_m);
    let k = t * element_kernel(el, law, states)? * t.transpose();
    // exact symmetry (the product is symmetric up to rounding)
    Ok(0.5 * (k + k.transpose()))
}
