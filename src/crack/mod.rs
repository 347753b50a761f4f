//! Transverse cracks: local flexibility from fracture mechanics ([`flexibility`]), the stiffness
//! of a cracked shaft element ([`element`]) and breathing laws ([`breathing`]).

/// Deepest crack a rotor takes, as α/R (model files, `--crack`, the FMU, `identify`'s search):
/// beyond it the ligament left is thinner than 5 % of the radius, where the compliance of the
/// paper's fracture-mechanics integral grows without bound and no test data back it.
pub const MAX_DEPTH_RATIO: f64 = 0.95;

pub mod boundary_correction;
pub mod breathing;
pub mod compliance_table;
pub mod depth_orientation;
pub mod element;
pub mod flexibility;
pub mod orientation;

/// Materials shared by the crack modules' unit tests.
#[cfg(test)]
pub(crate) mod test_support {
    use crate::material::Constituent;
    use crate::section::{CeramicAt, GradationLaw, GradedMaterial, ShaftMaterial};

    /// The paper's SUS304/ZrO2 shaft: power law k = 0.5, ceramic core, 300 K.
    pub fn graded() -> ShaftMaterial {
        ShaftMaterial::Graded(Box::new(GradedMaterial {
            metal: Constituent::sus304(),
            ceramic: Constituent::zro2(),
            law: GradationLaw::Power,
            gradient_index: 0.5,
            ceramic_at: CeramicAt::Core,
            temperature_k: 300.0,
        }))
    }
}
