//! The whole model file validated and converted to a rotor definition (SI, positions in
//! metres), then to an assembled [`Rotor`].

use super::checks::{positive, station};
use super::{CrackModelSpec, ModelFile, ShearSpec};
use crate::crack::flexibility::FlexibilityOptions;
use crate::element::disk::Disk;
use crate::error::{Error, Result};
use crate::model::definition::{CrackDefinition, CrackModel, RotorDefinition};
use crate::model::geometry::{Segment, Tube};
use crate::model::rotor::Rotor;
use crate::section::{ShaftMaterial, ShearCoefficient};

impl ModelFile {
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
        let damping = self.damping.map(|d| d.build()).transpose()?;
        Ok(RotorDefinition {
            damping,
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

impl super::DampingSpec {
    /// The section as the model's damping: exactly one of `ratio` or (`alpha_per_s`, `beta_s`),
    /// finite and non-negative, the ratio at most 1.
    pub fn build(&self) -> Result<crate::model::definition::ModelDamping> {
        use crate::model::definition::ModelDamping;
        let check = |field: &str, v: f64| -> Result<f64> {
            if v.is_finite() && v >= 0.0 {
                Ok(v)
            } else {
                Err(Error::invalid(
                    format!("damping.{field}"),
                    v,
                    "must be finite and >= 0",
                ))
            }
        };
        match (self.ratio, self.alpha_per_s, self.beta_s) {
            (Some(z), None, None) => {
                let z = check("ratio", z)?;
                if z > 1.0 {
                    return Err(Error::invalid("damping.ratio", z, "must lie in [0, 1]"));
                }
                Ok(ModelDamping::Ratio { ratio: z })
            }
            (None, Some(a), Some(b)) => Ok(ModelDamping::Coefficients {
                alpha_per_s: check("alpha_per_s", a)?,
                beta_s: check("beta_s", b)?,
            }),
            _ => Err(Error::invalid(
                "damping",
                format!("{self:?}"),
                "give either `ratio` alone or both `alpha_per_s` and `beta_s`",
            )),
        }
    }
}
