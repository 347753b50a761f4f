//! What a rotor is built from, before meshing: the shaft (uniform shorthand or segments), disks
//! and bearings at their axial positions, end conditions and cracks, in SI units with positions
//! in metres. The model file converts to it ([`super::file`]); [`super::rotor::Rotor::new`]
//! meshes and assembles it.

use serde::{Deserialize, Serialize};

use crate::crack::breathing::BreathingLaw;
use crate::crack::flexibility::FlexibilityOptions;
use crate::element::bearing::Bearing;
use crate::element::disk::Disk;
use crate::error::{Error, Result};
use crate::material::REFERENCE_TEMPERATURE_K;
use crate::model::geometry::{Segment, Tube};
use crate::section::{ShaftMaterial, ShearCoefficient};

/// Support condition at a shaft end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum EndCondition {
    /// $v = w = 0$, rotations free.
    SimplySupported,
    /// All four DOFs zero.
    Clamped,
    /// Nothing removed (supports, if any, come from bearings).
    #[default]
    Free,
}

/// Everything needed to build a rotor, in SI units with positions in metres.
#[derive(Debug, Clone)]
pub struct RotorDefinition {
    /// Structural damping of the model file's `[damping]` section (None: only the bearings'),
    /// used by every forced and time analysis unless a damping ratio is given to it.
    pub damping: Option<ModelDamping>,
    /// Shaft length \[m\].
    pub length_m: f64,
    /// Shaft outer diameter \[m\].
    pub diameter_m: f64,
    /// Requested number of shaft elements (the mesh may add nodes at stations, see [`super::mesh`]).
    pub elements: usize,
    /// Shaft material.
    pub material: ShaftMaterial,
    /// Shear coefficient rule.
    pub shear: ShearCoefficient,
    /// Disks with their axial position \[m\].
    pub disks: Vec<(f64, Disk)>,
    /// Bearings with their axial position \[m\].
    pub bearings: Vec<(f64, Bearing)>,
    /// Left and right end conditions.
    pub ends: [EndCondition; 2],
    /// Transverse cracks.
    pub cracks: Vec<CrackDefinition>,
    /// Crack flexibility and breathing model (shared by all cracks).
    pub crack_model: CrackModel,
    /// The shaft as segments from left to right ([`crate::model::geometry`]). Empty: one solid
    /// cylinder of `diameter_m` and `material` meshed with `elements` (the uniform shorthand).
    /// Given: they are the shaft, `length_m` must be their total length, `diameter_m` their
    /// largest outer diameter (used for the crack-interaction distance), and `material` and
    /// `elements` are not used.
    pub segments: Vec<Segment>,
}

/// Structural (Rayleigh) damping $C_s = \alpha M + \beta K$ as a model file states it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelDamping {
    /// `ratio = ζ`: fitted at the first two bending frequencies at rest (as `--damping-ratio`).
    Ratio {
        /// Damping ratio ζ in [0, 1].
        ratio: f64,
    },
    /// `alpha_per_s = α`, `beta_s = β`: the coefficients themselves.
    Coefficients {
        /// Mass-proportional coefficient α \[1/s\] (≥ 0).
        alpha_per_s: f64,
        /// Stiffness-proportional coefficient β \[s\] (≥ 0).
        beta_s: f64,
    },
}

impl RotorDefinition {
    /// The shaft's segments: the given ones, or the one solid cylinder of the uniform shorthand.
    pub fn shaft_segments(&self) -> Vec<Segment> {
        if self.segments.is_empty() {
            vec![Segment {
                length_m: self.length_m,
                elements: self.elements,
                body: Tube::solid(self.diameter_m, self.material.clone()),
                layers: Vec::new(),
            }]
        } else {
            self.segments.clone()
        }
    }

    /// True for the uniform solid shorthand (no segments given).
    pub fn is_uniform(&self) -> bool {
        self.segments.is_empty()
    }

    /// Uniform temperature rise of the shaft over the 300 K reference \[K\] (0 for a homogeneous
    /// material, which does not depend on temperature).
    pub fn temperature_rise_k(&self) -> f64 {
        match &self.material {
            ShaftMaterial::Homogeneous(_) => 0.0,
            ShaftMaterial::Graded(g) => g.temperature_k - REFERENCE_TEMPERATURE_K,
        }
    }

    /// The same rotor with its graded shaft at `rise_k` above the 300 K reference (a crack map
    /// over temperature, a fitted temperature rise). A homogeneous shaft accepts only 0.
    pub fn at_temperature_rise(&self, rise_k: f64) -> Result<Self> {
        let mut def = self.clone();
        match &mut def.material {
            ShaftMaterial::Homogeneous(_) if rise_k == 0.0 => {}
            ShaftMaterial::Homogeneous(_) => {
                return Err(Error::invalid(
                    "material.temperature_rise_k",
                    rise_k,
                    "a homogeneous material does not depend on temperature; use a graded one",
                ));
            }
            ShaftMaterial::Graded(g) => {
                g.temperature_k = REFERENCE_TEMPERATURE_K + rise_k;
                g.validate()?;
            }
        }
        // every graded tube of a segmented shaft is at the same uniform temperature
        for tube in def
            .segments
            .iter_mut()
            .flat_map(|s| std::iter::once(&mut s.body).chain(s.layers.iter_mut()))
        {
            if let ShaftMaterial::Graded(g) = &mut tube.material {
                g.temperature_k = REFERENCE_TEMPERATURE_K + rise_k;
                g.validate()?;
            }
        }
        Ok(def)
    }
}

/// One transverse crack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackDefinition {
    /// Axial position \[m\], strictly inside the shaft.
    pub position_m: f64,
    /// Depth ratio α/R ∈ [0, 0.95] (`crate::crack::MAX_DEPTH_RATIO`).
    pub depth_ratio: f64,
    /// The paper's θ \[rad\]: crack-mouth angle from the position where the static (−Y) bending
    /// load closes it, towards +Z; π is fully open.
    pub orientation_rad: f64,
}

/// Crack model options.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrackModel {
    /// Flexibility integration options.
    pub flexibility: FlexibilityOptions,
    /// How the orientation sets the opening.
    pub breathing: BreathingLaw,
}
