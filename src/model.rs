//! The model file (TOML or JSON): a serde description of the rotor, validated and converted to
//! a [`RotorDefinition`]. This is the only place where user units are converted: positions are
//! fractions of the shaft length from the left end, speeds in the file are rpm; everything
//! else is SI.

use std::path::Path;

use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};

use crate::crack::breathing::BreathingLaw;
use crate::crack::flexibility::{FlexibilityOptions, PlaneCondition};
use crate::element::bearing::{Bearing, BearingCoefficients};
use crate::element::disk::Disk;
use crate::error::{Error, Result};
use crate::geometry::{Segment, Tube};
use crate::material::{Constituent, IsotropicProperties, REFERENCE_TEMPERATURE_K, TemperatureLaw};
use crate::rotor::{CrackDefinition, CrackModel, EndCondition, Rotor, RotorDefinition};
use crate::section::{CeramicAt, GradationLaw, GradedMaterial, ShaftMaterial, ShearCoefficient};

/// The embedded default model: the paper's §4.4 rotor with k = 5 (§4.5) and ΔT = 0.
pub const DEFAULT_MODEL_TOML: &str = include_str!("../examples/models/paper_rotor.toml");

/// How outputs name the embedded default model.
pub const DEFAULT_MODEL_LABEL: &str = "embedded default (paper §4.4 rotor, k = 5, ΔT = 0 K)";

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
    /// Depth α/R ∈ [0, 1).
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

/// Kind of shaft material.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MaterialKind {
    /// One isotropic material.
    Homogeneous,
    /// Metal/ceramic graded through the radius.
    Graded,
}

/// A constituent: a built-in name (`"SUS304"`, `"ZrO2"`) or a full table of coefficients.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ConstituentSpec {
    /// Built-in constituent.
    Named(String),
    /// User-defined constituent (`name`, `youngs_modulus_pa`, `poisson_ratio`, `density_kg_m3`,
    /// each a table `{ c0 = .., c_minus1 = .., c1 = .., c2 = .., c3 = .. }`).
    Custom(Box<Constituent>),
}

/// `[material]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// `"homogeneous"` or `"graded"`.
    pub kind: MaterialKind,
    /// Homogeneous: Young's modulus \[Pa\].
    pub youngs_modulus_pa: Option<f64>,
    /// Homogeneous: Poisson's ratio [-] (or `shear_modulus_pa`).
    pub poisson_ratio: Option<f64>,
    /// Homogeneous: shear modulus \[Pa\] instead of `poisson_ratio` (ν = E/(2G) − 1, as ROSS
    /// stores materials; any positive G is accepted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus_pa: Option<f64>,
    /// Homogeneous: density [kg/m³].
    pub density_kg_m3: Option<f64>,
    /// Graded: metal constituent.
    pub metal: Option<ConstituentSpec>,
    /// Graded: ceramic constituent.
    pub ceramic: Option<ConstituentSpec>,
    /// Graded: override of the metal density [kg/m³].
    pub metal_density_kg_m3: Option<f64>,
    /// Graded: override of the ceramic density [kg/m³] (the paper: 5700; other work: 3000).
    pub ceramic_density_kg_m3: Option<f64>,
    /// Graded: `"power"` (default), `"exponential"`, `"sigmoid"`.
    pub law: Option<GradationLaw>,
    /// Graded: gradient index k ≥ 0 (power and sigmoid laws).
    pub gradient_index: Option<f64>,
    /// Graded: `"core"` (default) or `"surface"`.
    pub ceramic_at: Option<CeramicAt>,
    /// Graded: uniform temperature rise above 300 K \[K\].
    pub temperature_rise_k: Option<f64>,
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

/// A bearing coefficient: one number, or one number per entry of `speeds_rpm`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Coefficient {
    /// Speed-independent value.
    Value(f64),
    /// Values at the speeds of `speeds_rpm`.
    Table(Vec<f64>),
}

impl Default for Coefficient {
    fn default() -> Self {
        Coefficient::Value(0.0)
    }
}

/// `[[bearing]]`; omitted coefficients are 0.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingSpec {
    /// Position as a fraction of the shaft length (or `position_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Position from the left end \[m\] (instead of `position`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_m: Option<f64>,
    /// Speeds \[rpm\] of a coefficient table (strictly increasing); coefficients given as arrays
    /// are interpolated as ROSS does (linear, quadratic, then a cubic spline through the
    /// points) and extrapolated outside the table, with a warning.
    #[serde(default)]
    pub speeds_rpm: Option<Vec<f64>>,
    /// $k_{vv}$ [N/m].
    #[serde(default)]
    pub kvv_n_m: Coefficient,
    /// $k_{vw}$ [N/m].
    #[serde(default)]
    pub kvw_n_m: Coefficient,
    /// $k_{wv}$ [N/m].
    #[serde(default)]
    pub kwv_n_m: Coefficient,
    /// $k_{ww}$ [N/m].
    #[serde(default)]
    pub kww_n_m: Coefficient,
    /// $c_{vv}$ [N s/m].
    #[serde(default)]
    pub cvv_ns_m: Coefficient,
    /// $c_{vw}$ [N s/m].
    #[serde(default)]
    pub cvw_ns_m: Coefficient,
    /// $c_{wv}$ [N s/m].
    #[serde(default)]
    pub cwv_ns_m: Coefficient,
    /// $c_{ww}$ [N s/m].
    #[serde(default)]
    pub cww_ns_m: Coefficient,
    /// Added mass $m_{vv}$ \[kg\] (one value, or one per table speed).
    #[serde(default)]
    pub mvv_kg: Coefficient,
    /// Added mass $m_{vw}$ \[kg\].
    #[serde(default)]
    pub mvw_kg: Coefficient,
    /// Added mass $m_{wv}$ \[kg\].
    #[serde(default)]
    pub mwv_kg: Coefficient,
    /// Added mass $m_{ww}$ \[kg\].
    #[serde(default)]
    pub mww_kg: Coefficient,
    /// `"bearing"` (default) or `"seal"`: the same element (coefficients to a rigid casing);
    /// the kind is kept for output and export.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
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

impl ModelFile {
    /// Parse TOML text.
    pub fn from_toml(text: &str) -> Result<Self> {
        toml::from_str(text).or_else(|e| Self::from_ross_or(text, false, e.to_string()))
    }

    /// Parse JSON text.
    pub fn from_json(text: &str) -> Result<Self> {
        serde_json::from_str(text).or_else(|e| Self::from_ross_or(text, true, e.to_string()))
    }

    /// A ROSS saved rotor ([`crate::ross`], recognised by its content), else the parse error.
    fn from_ross_or(text: &str, json: bool, error: String) -> Result<Self> {
        match crate::ross::parse(text, json) {
            Ok(v) if crate::ross::is_ross(&v) => crate::ross::from_value(&v),
            _ => Err(Error::ModelFile(error)),
        }
    }

    /// Read a `.toml` or `.json` file (decided by the extension; anything else is read as TOML).
    pub fn from_path(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let parsed = match path.extension().and_then(|e| e.to_str()) {
            Some(ext) if ext.eq_ignore_ascii_case("json") => Self::from_json(&text),
            _ => Self::from_toml(&text),
        };
        parsed.map_err(|e| match e {
            Error::ModelFile(m) => Error::ModelFile(format!("{}: {m}", path.display())),
            other => other,
        })
    }

    /// The embedded default model.
    pub fn default_model() -> Self {
        Self::from_toml(DEFAULT_MODEL_TOML).expect("the embedded default model is valid")
    }

    /// Validate and convert to a rotor definition (SI, positions in metres).
    pub fn definition(&self) -> Result<RotorDefinition> {
        let s = &self.shaft;
        let segments = self.segments()?;
        let (length, diameter, elements) = if segments.is_empty() {
            let need = |name: &str, v: Option<f64>| {
                v.ok_or_else(|| {
                    Error::invalid(
                        format!("shaft.{name}"),
                        "missing",
                        "give length_m, diameter_m and elements, or [[shaft.segment]] tables",
                    )
                })
            };
            let (l, d) = (
                need("length_m", s.length_m)?,
                need("diameter_m", s.diameter_m)?,
            );
            positive("shaft.length_m", l)?;
            positive("shaft.diameter_m", d)?;
            let n = s.elements.ok_or_else(|| {
                Error::invalid(
                    "shaft.elements",
                    "missing",
                    "give length_m, diameter_m and elements, or [[shaft.segment]] tables",
                )
            })?;
            if n < 1 {
                return Err(Error::invalid(
                    "shaft.elements",
                    n,
                    "at least 1 element is needed",
                ));
            }
            (l, d, n as usize)
        } else {
            if s.length_m.is_some() || s.diameter_m.is_some() || s.elements.is_some() {
                return Err(Error::invalid(
                    "shaft",
                    "length_m/diameter_m/elements and [[shaft.segment]]",
                    "give either the uniform shorthand or segments, not both",
                ));
            }
            let total: f64 = segments.iter().map(|g| g.length_m).sum();
            let widest = segments
                .iter()
                .flat_map(|g| g.body.outer_diameter_m)
                .fold(0.0, f64::max);
            let count = segments.iter().map(|g| g.elements).sum();
            (total, widest, count)
        };
        let shear = match &s.shear_coefficient {
            None => ShearCoefficient::Cowper,
            Some(ShearSpec::Value(v)) => {
                positive("shaft.shear_coefficient", *v)?;
                ShearCoefficient::Value(*v)
            }
            Some(ShearSpec::Named(n)) => match n.to_ascii_lowercase().as_str() {
                "cowper" => ShearCoefficient::Cowper,
                "hutchinson" => ShearCoefficient::Hutchinson,
                _ => {
                    return Err(Error::invalid(
                        "shaft.shear_coefficient",
                        n,
                        "expected \"cowper\", \"hutchinson\" or a number",
                    ));
                }
            },
        };
        let material = self.material.build()?;
        let disks = self
            .disks
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let x = station(&format!("disk[{i}]"), d.position, d.position_m, length)?;
                for (name, v) in [
                    ("mass_kg", d.mass_kg),
                    ("polar_inertia_kg_m2", d.polar_inertia_kg_m2),
                    ("diametral_inertia_kg_m2", d.diametral_inertia_kg_m2),
                ] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(Error::invalid(
                            format!("disk[{i}].{name}"),
                            v,
                            "must be finite and >= 0",
                        ));
                    }
                }
                Ok((
                    x,
                    Disk {
                        mass_kg: d.mass_kg,
                        polar_inertia_kg_m2: d.polar_inertia_kg_m2,
                        diametral_inertia_kg_m2: d.diametral_inertia_kg_m2,
                    },
                ))
            })
            .collect::<Result<Vec<_>>>()?;
        let bearings = self
            .bearings
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let x = station(&format!("bearing[{i}]"), b.position, b.position_m, length)?;
                Ok((x, b.build(i)?))
            })
            .collect::<Result<Vec<_>>>()?;
        // crack ranges are checked by the rotor, the one place for file and API users
        let cracks = self
            .cracks
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let position_m = match (c.position, c.position_m) {
                    (Some(f), None) => f * length,
                    (None, Some(x)) => x,
                    _ => {
                        return Err(Error::invalid(
                            format!("crack[{i}].position"),
                            "missing or twice",
                            "give position (a fraction of the length) or position_m, once",
                        ));
                    }
                };
                Ok(CrackDefinition {
                    position_m,
                    depth_ratio: c.depth_ratio,
                    orientation_rad: c.orientation_deg.to_radians(),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let crack_model = self
            .crack_model
            .as_ref()
            .map(|m| m.build())
            .transpose()?
            .unwrap_or_default();
        Ok(RotorDefinition {
            length_m: length,
            diameter_m: diameter,
            elements,
            material,
            shear,
            disks,
            bearings,
            ends: [self.ends.left, self.ends.right],
            cracks,
            crack_model,
            segments,
        })
    }

    /// A named material (`[materials.NAME]`), or `[material]` for `None`.
    fn material_named(&self, name: Option<&str>, field: &str) -> Result<ShaftMaterial> {
        match name {
            None => self.material.build(),
            Some(n) => match self.materials.get(n) {
                Some(m) => m.build().map_err(|e| match e {
                    Error::InvalidParameter {
                        field: f,
                        value,
                        reason,
                    } => Error::InvalidParameter {
                        field: f.replacen("material.", &format!("materials.{n}."), 1),
                        value,
                        reason,
                    },
                    other => other,
                }),
                None => Err(Error::invalid(
                    format!("{field}.material"),
                    n,
                    format!(
                        "no [materials.{n}] table (known: {})",
                        if self.materials.is_empty() {
                            "none".to_string()
                        } else {
                            self.materials
                                .keys()
                                .cloned()
                                .collect::<Vec<_>>()
                                .join(", ")
                        }
                    ),
                )),
            },
        }
    }

    /// The `[[shaft.segment]]` tables as geometry (empty for the uniform shorthand).
    fn segments(&self) -> Result<Vec<Segment>> {
        self.shaft
            .segments
            .iter()
            .enumerate()
            .map(|(i, g)| {
                let field = format!("shaft.segment[{i}]");
                let elements = g.elements.unwrap_or(1);
                if elements < 1 {
                    return Err(Error::invalid(
                        format!("{field}.elements"),
                        elements,
                        "at least 1 element is needed",
                    ));
                }
                let (outer, inner) = g.diameters.resolve(&field)?;
                let body = Tube {
                    outer_diameter_m: outer,
                    inner_diameter_m: inner,
                    material: self.material_named(g.material.as_deref(), &field)?,
                };
                let layers = g
                    .layers
                    .iter()
                    .enumerate()
                    .map(|(k, l)| {
                        let lf = format!("{field}.layer[{k}]");
                        let (outer, inner) = l.diameters.resolve(&lf)?;
                        Ok(Tube {
                            outer_diameter_m: outer,
                            inner_diameter_m: inner,
                            material: self.material_named(Some(&l.material), &lf)?,
                        })
                    })
                    .collect::<Result<Vec<_>>>()?;
                let segment = Segment {
                    length_m: g.length_m,
                    elements: elements as usize,
                    body,
                    layers,
                };
                segment.validate(i)?;
                Ok(segment)
            })
            .collect()
    }

    /// Validate, mesh and assemble.
    pub fn build(&self) -> Result<Rotor> {
        Rotor::new(self.definition()?)
    }
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(field, v, "must be positive and finite"))
    }
}

/// A station's axial position \[m\] from `position` (a fraction of `length_m`) or `position_m`.
fn station(
    field: &str,
    fraction_of_length: Option<f64>,
    metres: Option<f64>,
    length_m: f64,
) -> Result<f64> {
    match (fraction_of_length, metres) {
        (Some(f), None) => {
            fraction(&format!("{field}.position"), f)?;
            Ok(f * length_m)
        }
        (None, Some(x)) if x.is_finite() && (0.0..=length_m).contains(&x) => Ok(x),
        (None, Some(x)) => Err(Error::invalid(
            format!("{field}.position_m"),
            x,
            format!("must lie on the shaft, in [0, {length_m}] m"),
        )),
        _ => Err(Error::invalid(
            format!("{field}.position"),
            "missing or twice",
            "give position (a fraction of the length) or position_m, once",
        )),
    }
}

fn fraction(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            v,
            "positions are fractions of the shaft length, in [0, 1]",
        ))
    }
}

impl MaterialSpec {
    /// Validate and convert to a shaft material.
    pub fn build(&self) -> Result<ShaftMaterial> {
        match self.kind {
            MaterialKind::Homogeneous => {
                for (name, set) in [
                    ("metal", self.metal.is_some()),
                    ("ceramic", self.ceramic.is_some()),
                    ("metal_density_kg_m3", self.metal_density_kg_m3.is_some()),
                    (
                        "ceramic_density_kg_m3",
                        self.ceramic_density_kg_m3.is_some(),
                    ),
                    ("law", self.law.is_some()),
                    ("gradient_index", self.gradient_index.is_some()),
                    ("ceramic_at", self.ceramic_at.is_some()),
                    ("temperature_rise_k", self.temperature_rise_k.is_some()),
                ] {
                    if set {
                        return Err(Error::invalid(
                            format!("material.{name}"),
                            "given",
                            "does not apply to kind = \"homogeneous\"",
                        ));
                    }
                }
                let need = |name: &str, v: Option<f64>| {
                    v.ok_or_else(|| {
                        Error::invalid(
                            format!("material.{name}"),
                            "missing",
                            "required for kind = \"homogeneous\"",
                        )
                    })
                };
                let e = need("youngs_modulus_pa", self.youngs_modulus_pa)?;
                let density_kg_m3 = need("density_kg_m3", self.density_kg_m3)?;
                let p = match (self.poisson_ratio, self.shear_modulus_pa) {
                    (Some(nu), None) => {
                        let p = IsotropicProperties {
                            youngs_modulus_pa: e,
                            poisson_ratio: nu,
                            density_kg_m3,
                        };
                        p.validate("material")?;
                        p
                    }
                    (None, Some(g)) => {
                        if !(g.is_finite() && g > 0.0) {
                            return Err(Error::invalid(
                                "material.shear_modulus_pa",
                                g,
                                "must be positive and finite",
                            ));
                        }
                        let p = IsotropicProperties {
                            youngs_modulus_pa: e,
                            poisson_ratio: e / (2.0 * g) - 1.0,
                            density_kg_m3,
                        };
                        p.validate_elastic("material")?;
                        p
                    }
                    (None, None) => {
                        return Err(Error::invalid(
                            "material.poisson_ratio",
                            "missing",
                            "required for kind = \"homogeneous\" (or shear_modulus_pa)",
                        ));
                    }
                    (Some(_), Some(_)) => {
                        return Err(Error::invalid(
                            "material.shear_modulus_pa",
                            "given with poisson_ratio",
                            "give poisson_ratio or shear_modulus_pa, not both",
                        ));
                    }
                };
                Ok(ShaftMaterial::Homogeneous(p))
            }
            MaterialKind::Graded => {
                for (name, set) in [
                    ("shear_modulus_pa", self.shear_modulus_pa.is_some()),
                    ("youngs_modulus_pa", self.youngs_modulus_pa.is_some()),
                    ("poisson_ratio", self.poisson_ratio.is_some()),
                    ("density_kg_m3", self.density_kg_m3.is_some()),
                ] {
                    if set {
                        return Err(Error::invalid(
                            format!("material.{name}"),
                            "given",
                            "does not apply to kind = \"graded\" (use metal/ceramic)",
                        ));
                    }
                }
                let mut metal = constituent("material.metal", self.metal.as_ref(), "SUS304")?;
                let mut ceramic = constituent("material.ceramic", self.ceramic.as_ref(), "ZrO2")?;
                if let Some(rho) = self.metal_density_kg_m3 {
                    positive("material.metal_density_kg_m3", rho)?;
                    metal.density_kg_m3 = TemperatureLaw::constant(rho);
                }
                if let Some(rho) = self.ceramic_density_kg_m3 {
                    positive("material.ceramic_density_kg_m3", rho)?;
                    ceramic.density_kg_m3 = TemperatureLaw::constant(rho);
                }
                let law = self.law.unwrap_or(GradationLaw::Power);
                let gradient_index = match (law, self.gradient_index) {
                    (GradationLaw::Exponential, Some(k)) => {
                        return Err(Error::invalid(
                            "material.gradient_index",
                            k,
                            "the exponential law has no index; remove it",
                        ));
                    }
                    (GradationLaw::Exponential, None) => 0.0,
                    (_, Some(k)) => k,
                    (_, None) => {
                        return Err(Error::invalid(
                            "material.gradient_index",
                            "missing",
                            "required for the power and sigmoid laws",
                        ));
                    }
                };
                if !(gradient_index.is_finite() && gradient_index >= 0.0) {
                    return Err(Error::invalid(
                        "material.gradient_index",
                        gradient_index,
                        "must be finite and >= 0",
                    ));
                }
                let rise = self.temperature_rise_k.unwrap_or(0.0);
                let temperature_k = REFERENCE_TEMPERATURE_K + rise;
                if !(rise.is_finite() && temperature_k > 0.0) {
                    return Err(Error::invalid(
                        "material.temperature_rise_k",
                        rise,
                        "300 K + rise must be a positive absolute temperature",
                    ));
                }
                let g = GradedMaterial {
                    metal,
                    ceramic,
                    law,
                    gradient_index,
                    ceramic_at: self.ceramic_at.unwrap_or(CeramicAt::Core),
                    temperature_k,
                };
                g.validate()?;
                Ok(ShaftMaterial::Graded(Box::new(g)))
            }
        }
    }
}

fn constituent(field: &str, spec: Option<&ConstituentSpec>, default: &str) -> Result<Constituent> {
    match spec {
        None => Ok(Constituent::builtin(default).expect("built-in default exists")),
        Some(ConstituentSpec::Named(n)) => Constituent::builtin(n).ok_or_else(|| {
            Error::invalid(
                field,
                n,
                "unknown constituent; built-ins are \"SUS304\" and \"ZrO2\", or give a table",
            )
        }),
        Some(ConstituentSpec::Custom(c)) => Ok((**c).clone()),
    }
}

impl BearingSpec {
    fn build(&self, i: usize) -> Result<Bearing> {
        let names = [
            "kvv_n_m", "kvw_n_m", "kwv_n_m", "kww_n_m", "cvv_ns_m", "cvw_ns_m", "cwv_ns_m",
            "cww_ns_m",
        ];
        let coefs = [
            &self.kvv_n_m,
            &self.kvw_n_m,
            &self.kwv_n_m,
            &self.kww_n_m,
            &self.cvv_ns_m,
            &self.cvw_ns_m,
            &self.cwv_ns_m,
            &self.cww_ns_m,
        ];
        let rows = match &self.speeds_rpm {
            None => 1,
            Some(s) => {
                if s.is_empty() {
                    return Err(Error::invalid(
                        format!("bearing[{i}].speeds_rpm"),
                        "[]",
                        "give at least one speed",
                    ));
                }
                for w in s.windows(2) {
                    if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                        return Err(Error::invalid(
                            format!("bearing[{i}].speeds_rpm"),
                            format!("{s:?}"),
                            "must be strictly increasing",
                        ));
                    }
                }
                if s.iter().any(|v| !v.is_finite() || *v < 0.0) {
                    return Err(Error::invalid(
                        format!("bearing[{i}].speeds_rpm"),
                        format!("{s:?}"),
                        "speeds must be finite and >= 0",
                    ));
                }
                s.len()
            }
        };
        let mut table = vec![[0.0f64; 8]; rows];
        for (c, (name, coef)) in names.iter().zip(coefs).enumerate() {
            match coef {
                Coefficient::Value(v) => {
                    if !v.is_finite() {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            v,
                            "must be finite",
                        ));
                    }
                    table.iter_mut().for_each(|row| row[c] = *v);
                }
                Coefficient::Table(vals) => {
                    if self.speeds_rpm.is_none() {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            format!("{vals:?}"),
                            "an array needs `speeds_rpm` of the same length",
                        ));
                    }
                    if vals.len() != rows {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            format!("{} values", vals.len()),
                            format!("needs {rows} values, one per entry of speeds_rpm"),
                        ));
                    }
                    if let Some(bad) = vals.iter().find(|v| !v.is_finite()) {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            bad,
                            "must be finite",
                        ));
                    }
                    table.iter_mut().zip(vals).for_each(|(row, v)| row[c] = *v);
                }
            }
        }
        let coefficients: Vec<BearingCoefficients> = table
            .iter()
            .map(|r| BearingCoefficients {
                stiffness_n_m: Matrix2::new(r[0], r[1], r[2], r[3]),
                damping_ns_m: Matrix2::new(r[4], r[5], r[6], r[7]),
            })
            .collect();
        let speeds_rad_s = self
            .speeds_rpm
            .as_ref()
            .map(|s| s.iter().map(|v| v * std::f64::consts::PI / 30.0).collect())
            .unwrap_or_default();
        // added mass: constant, or one value per table speed
        let mut mass = [0.0; 4];
        let mut mass_table: Vec<[f64; 4]> = Vec::new();
        for (k, (name, coef)) in [
            ("mvv_kg", &self.mvv_kg),
            ("mvw_kg", &self.mvw_kg),
            ("mwv_kg", &self.mwv_kg),
            ("mww_kg", &self.mww_kg),
        ]
        .into_iter()
        .enumerate()
        {
            let values: Vec<f64> = match coef {
                Coefficient::Value(v) => vec![*v],
                Coefficient::Table(vals) => {
                    if self.speeds_rpm.is_none() || vals.len() != rows {
                        return Err(Error::invalid(
                            format!("bearing[{i}].{name}"),
                            format!("{} values", vals.len()),
                            format!("an array needs speeds_rpm and {rows} values, one per speed"),
                        ));
                    }
                    vals.clone()
                }
            };
            if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    format!("bearing[{i}].{name}"),
                    bad,
                    "must be finite",
                ));
            }
            if values.windows(2).all(|w| w[0] == w[1]) {
                mass[k] = values[0];
            } else {
                if mass_table.is_empty() {
                    mass_table = vec![[0.0; 4]; rows];
                }
                for (row, v) in mass_table.iter_mut().zip(&values) {
                    row[k] = *v;
                }
            }
        }
        // a table holds every entry: the constant ones repeat
        for row in mass_table.iter_mut() {
            for k in 0..4 {
                if mass[k] != 0.0 {
                    row[k] = mass[k];
                }
            }
        }
        if let Some(kind) = &self.kind
            && kind != "bearing"
            && kind != "seal"
        {
            return Err(Error::invalid(
                format!("bearing[{i}].kind"),
                kind,
                "expected \"bearing\" or \"seal\"",
            ));
        }
        Ok(Bearing {
            speeds_rad_s,
            coefficients,
            mass_kg: Matrix2::new(mass[0], mass[1], mass[2], mass[3]),
            mass_table_kg: mass_table
                .iter()
                .map(|m| Matrix2::new(m[0], m[1], m[2], m[3]))
                .collect(),
        })
    }
}

impl CrackModelSpec {
    fn build(&self) -> Result<CrackModel> {
        let d = FlexibilityOptions::default();
        let flexibility = FlexibilityOptions {
            plane: self.plane.unwrap_or(d.plane),
            shear_factor: self.shear_factor.unwrap_or(d.shear_factor),
            compliance_scale: self.compliance_scale.unwrap_or(d.compliance_scale),
            quadrature_points: self.quadrature_points.unwrap_or(d.quadrature_points),
        };
        flexibility.validate()?;
        Ok(CrackModel {
            flexibility,
            breathing: self.breathing.unwrap_or_default(),
        })
    }
}
