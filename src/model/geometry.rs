//! Shaft geometry: the shaft as segments from left to right, each a tube (solid when its bore
//! is zero, conical when its diameters differ at the two ends) of one material, meshed with its
//! own number of elements, optionally carrying concentric layers of other materials (a shrunk
//! sleeve, a hub modelled as a soft heavy tube) whose element matrices add to the shaft's.
//!
//! Conical segments are meshed as a staircase: each element takes the section at its middle.
//! For a linear taper the error of that midpoint rule is O(h²) in the element length, the
//! order of the Timoshenko element itself (checked against a converged fine mesh in the tests).
//! A crack cuts the segment's body, never its layers.

use crate::error::{Error, Result};
use crate::section::{SectionProperties, ShaftMaterial, ShearCoefficient};

/// A tube over one segment: outer and inner diameters at the segment's left and right ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Tube {
    /// Outer diameter at the left and right ends \[m\].
    pub outer_diameter_m: [f64; 2],
    /// Bore diameter at the left and right ends \[m\] (0: solid).
    pub inner_diameter_m: [f64; 2],
    /// Material.
    pub material: ShaftMaterial,
}

impl Tube {
    /// A solid cylinder.
    pub fn solid(diameter_m: f64, material: ShaftMaterial) -> Self {
        Self {
            outer_diameter_m: [diameter_m; 2],
            inner_diameter_m: [0.0; 2],
            material,
        }
    }

    /// Outer and inner diameter \[m\] at the fraction `t` ∈ [0, 1] of the segment (linear taper).
    pub fn diameters_at(&self, t: f64) -> (f64, f64) {
        let lerp = |d: [f64; 2]| {
            if d[0] == d[1] {
                d[0]
            } else {
                d[0] + t * (d[1] - d[0])
            }
        };
        (lerp(self.outer_diameter_m), lerp(self.inner_diameter_m))
    }

    /// Whether the diameters change along the segment.
    pub fn is_conical(&self) -> bool {
        self.outer_diameter_m[0] != self.outer_diameter_m[1]
            || self.inner_diameter_m[0] != self.inner_diameter_m[1]
    }

    /// Section properties at the fraction `t` of the segment.
    pub fn section_at(&self, t: f64, shear: ShearCoefficient) -> Result<SectionProperties> {
        let (outer, inner) = self.diameters_at(t);
        SectionProperties::tube(&self.material, 0.5 * outer, 0.5 * inner, shear)
    }

    /// Check the diameters and the material; `field` names the tube in errors.
    pub fn validate(&self, field: &str) -> Result<()> {
        for (end, i) in [("left", 0), ("right", 1)] {
            let (o, b) = (self.outer_diameter_m[i], self.inner_diameter_m[i]);
            crate::physical_ranges::within(
                format!("{field}.outer_diameter ({end})"),
                o,
                crate::physical_ranges::LENGTH_M,
                "m",
            )?;
            if !(b.is_finite() && b >= 0.0 && b < o) {
                return Err(Error::invalid(
                    format!("{field}.inner_diameter ({end})"),
                    b,
                    format!("must lie in [0, {o}) m: at least 0 and below the outer diameter"),
                ));
            }
        }
        self.material.validate()
    }
}

/// One piece of the shaft between two axial stations.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Length \[m\].
    pub length_m: f64,
    /// Elements requested for it (the mesh adds nodes at disks, bearings and cracks).
    pub elements: usize,
    /// The load-carrying shaft: what cracks cut.
    pub body: Tube,
    /// Concentric layers on the same nodes (their matrices add; they are never cracked).
    pub layers: Vec<Tube>,
}

impl Segment {
    /// Check the segment; `index` names it in errors.
    pub fn validate(&self, index: usize) -> Result<()> {
        let field = format!("shaft.segment[{index}]");
        crate::physical_ranges::within(
            format!("{field}.length_m"),
            self.length_m,
            crate::physical_ranges::LENGTH_M,
            "m",
        )?;
        if self.elements == 0 {
            return Err(Error::invalid(
                format!("{field}.elements"),
                0,
                "at least 1 element is needed",
            ));
        }
        self.body.validate(&field)?;
        for (k, layer) in self.layers.iter().enumerate() {
            layer.validate(&format!("{field}.layer[{k}]"))?;
        }
        Ok(())
    }
}

/// Axial position of each segment's left end \[m\], and the shaft's length last.
pub fn segment_starts(segments: &[Segment]) -> Vec<f64> {
    let mut x = 0.0;
    let mut out = Vec::with_capacity(segments.len() + 1);
    for s in segments {
        out.push(x);
        x += s.length_m;
    }
    out.push(x);
    out
}

/// Index of the segment that holds `x_m`, and the fraction of it at `x_m`; a point exactly on
/// a boundary belongs to the segment on its right (the last segment keeps the shaft's end).
pub fn locate(starts: &[f64], x_m: f64) -> (usize, f64) {
    let count = starts.len() - 1;
    let i = starts[1..count]
        .partition_point(|&s| s <= x_m)
        .min(count - 1);
    let (a, b) = (starts[i], starts[i + 1]);
    (i, ((x_m - a) / (b - a)).clamp(0.0, 1.0))
}

/// The sections of one shaft element: its segment's body at the element's middle and the
/// layers on it.
#[derive(Debug, Clone)]
pub struct ElementSections {
    /// Index of the segment.
    pub segment: usize,
    /// The body's section (the one cracks cut).
    pub body: SectionProperties,
    /// The layers' sections.
    pub layers: Vec<SectionProperties>,
}
