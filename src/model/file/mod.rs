//! The model file (TOML or JSON): a serde description of the rotor, one struct per table, read
//! by [`super::load`] and turned into a [`RotorDefinition`](super::definition::RotorDefinition)
//! by `ModelFile::definition`. This is the only place where user units are converted:
//! positions are fractions of the shaft length from the left end, speeds in the file are rpm;
//! everything else is SI.
//!
//! Rooms: this file holds the tables of the shaft, disks, ends and cracks; `material` and
//! `bearing` hold those tables with their conversion; `to_definition` validates the whole file
//! and converts it; `checks` holds the range checks they share.

mod bearing;
mod checks;
mod material;
mod to_definition;

pub use bearing::{BearingSpec, Coefficient};
pub use material::{ConstituentSpec, MaterialKind, MaterialSpec};

use serde::{Deserialize, Serialize};

use crate::crack::breathing::BreathingLaw;
use crate::crack::flexibility::PlaneCondition;
use crate::error::{Error, Result};
use crate::model::definition::EndCondition;

/// Top level of a model file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Shaft geometry and mesh.
    pub shaft: ShaftSpec,
    /// Shaft material (the default of every segment that names none).
    pub material: MaterialSpec,
    /// Named materials for segments and layers: `[materials.NAME]`, the keys of `[material]`.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub materials: std::collections::BTreeMap<String, MaterialSpec>,
    /// Rigid disks.
    #[serde(default, rename = "disk")]
    pub disks: Vec<DiskSpec>,
    /// Linear bearings.
    #[serde(default, rename = "bearing")]
    pub bearings: Vec<BearingSpec>,
    /// End conditions (default: both free).
    #[serde(default)]
    pub ends: EndsSpec,
    /// Transverse cracks.
    #[serde(default, rename = "crack", skip_serializing_if = "Vec::is_empty")]
    pub cracks: Vec<CrackSpec>,
    /// Crack flexibility and breathing options.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crack_model: Option<CrackModelSpec>,
    /// `[damping]`: structural Rayleigh damping, `ratio = ζ` (fitted at the first two bending
    /// frequencies at rest) or `alpha_per_s` and `beta_s` (C_s = α M + β K).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<DampingSpec>,
}

/// `[damping]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// Damping ratio ζ in [0, 1] at the first two bending frequencies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratio: Option<f64>,
    /// Mass-proportional coefficient α \[1/s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha_per_s: Option<f64>,
    /// Stiffness-proportional coefficient β \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta_s: Option<f64>,
}

/// `[[crack]]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrackSpec {
    /// Position as a fraction of the shaft length, in (0, 1) (or `position_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Position from the left end \[m\] (instead of `position`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_m: Option<f64>,
    /// Depth α/R ∈ [0, 0.95] (`crate::crack::MAX_DEPTH_RATIO`).
    pub depth_ratio: f64,
    /// The paper's θ \[deg\]: 180 = fully open (default), 0 = closed by the static load.
    #[serde(default = "default_orientation")]
    pub orientation_deg: f64,
}

fn default_orientation() -> f64 {
    180.0
}

/// `[crack_model]`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrackModelSpec {
    /// `"stress"` (default, paper Eq. 5) or `"strain"`.
    #[serde(default)]
    pub plane: Option<PlaneCondition>,
    /// Shear-stress factor k_s (default 1).
    #[serde(default)]
    pub shear_factor: Option<f64>,
    /// Multiplier on every crack compliance (default 1).
    #[serde(default)]
    pub compliance_scale: Option<f64>,
    /// Gauss–Legendre points per direction (default 16).
    #[serde(default)]
    pub quadrature_points: Option<usize>,
    /// `"partial"` (default), `"mayes"`, `"switching"` or `"open"`.
    #[serde(default)]
    pub breathing: Option<BreathingLaw>,
}

/// `[shaft]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftSpec {
    /// Length \[m\] (the uniform shorthand).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Outer diameter \[m\] (the uniform shorthand).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Number of elements (the uniform shorthand; the mesh adds a node at every disk and bearing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elements: Option<i64>,
    /// `"cowper"` (default), `"hutchinson"` or a number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_coefficient: Option<ShearSpec>,
    /// The shaft as segments from left to right (`[[shaft.segment]]`), instead of the
    /// shorthand.
    #[serde(default, rename = "segment", skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<SegmentSpec>,
}

/// `[[shaft.segment]]`: a solid, hollow or conical piece of the shaft.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    /// Length \[m\].
    pub length_m: f64,
    /// Outer diameter \[m\] (a cone: `outer_diameter_left_m` and `outer_diameter_right_m`).
    #[serde(flatten)]
    pub diameters: DiameterSpec,
    /// Elements of the segment (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elements: Option<i64>,
    /// Name of a `[materials.NAME]` table (default: `[material]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Concentric layers on the segment (`[[shaft.segment.layer]]`): sleeves, hubs.
    #[serde(default, rename = "layer", skip_serializing_if = "Vec::is_empty")]
    pub layers: Vec<LayerSpec>,
}

/// The diameters of a segment or layer: constant, or left and right for a cone.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct DiameterSpec {
    /// Outer diameter \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_diameter_m: Option<f64>,
    /// Outer diameter at the left end \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_diameter_left_m: Option<f64>,
    /// Outer diameter at the right end \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_diameter_right_m: Option<f64>,
    /// Bore diameter \[m\] (default 0: solid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter_m: Option<f64>,
    /// Bore diameter at the left end \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter_left_m: Option<f64>,
    /// Bore diameter at the right end \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter_right_m: Option<f64>,
}

/// `[[shaft.segment.layer]]`: a concentric tube of another material on a segment.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerSpec {
    /// Diameters of the layer.
    #[serde(flatten)]
    pub diameters: DiameterSpec,
    /// Name of a `[materials.NAME]` table.
    pub material: String,
}

impl DiameterSpec {
    /// (outer left, outer right), (inner left, inner right) \[m\]; `field` names the owner.
    fn resolve(&self, field: &str) -> Result<([f64; 2], [f64; 2])> {
        let pair = |name: &str,
                    both: Option<f64>,
                    left: Option<f64>,
                    right: Option<f64>,
                    default: Option<f64>|
         -> Result<[f64; 2]> {
            match (both, left, right) {
                (Some(d), None, None) => Ok([d, d]),
                (None, Some(l), Some(r)) => Ok([l, r]),
                (None, None, None) => default.map(|d| [d, d]).ok_or_else(|| {
                    Error::invalid(
                        format!("{field}.{name}_diameter_m"),
                        "missing",
                        format!(
                            "give {name}_diameter_m, or {name}_diameter_left_m and \
                             {name}_diameter_right_m for a cone"
                        ),
                    )
                }),
                _ => Err(Error::invalid(
                    format!("{field}.{name}_diameter_m"),
                    "ambiguous",
                    format!(
                        "give either {name}_diameter_m or both {name}_diameter_left_m and \
                         {name}_diameter_right_m"
                    ),
                )),
            }
        };
        let outer = pair(
            "outer",
            self.outer_diameter_m,
            self.outer_diameter_left_m,
            self.outer_diameter_right_m,
            None,
        )?;
        let inner = pair(
            "inner",
            self.inner_diameter_m,
            self.inner_diameter_left_m,
            self.inner_diameter_right_m,
            Some(0.0),
        )?;
        Ok((outer, inner))
    }
}

/// Shear coefficient in the file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ShearSpec {
    /// A fixed value.
    Value(f64),
    /// `"cowper"` or `"hutchinson"`.
    Named(String),
}

/// `[[disk]]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiskSpec {
    /// Position as a fraction of the shaft length (or `position_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Position from the left end \[m\] (instead of `position`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_m: Option<f64>,
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// Polar moment of inertia [kg m²].
    #[serde(default)]
    pub polar_inertia_kg_m2: f64,
    /// Diametral moment of inertia [kg m²].
    #[serde(default)]
    pub diametral_inertia_kg_m2: f64,
}

/// `[ends]`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndsSpec {
    /// Left end (x = 0).
    #[serde(default)]
    pub left: EndCondition,
    /// Right end (x = L).
    #[serde(default)]
    pub right: EndCondition,
}
