//! Helpers shared by the integration tests: homogeneous beams and rotors built in code.
#![allow(dead_code)]

use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::element::disk::Disk;
use rotorcrack::material::IsotropicProperties;
use rotorcrack::rotor::{EndCondition, Rotor, RotorDefinition};
use rotorcrack::section::{ShaftMaterial, ShearCoefficient};

/// Steel of PHYSICS.md §6: E = 210 GPa, ν = 0.3, ρ = 7800 kg/m³.
pub fn steel() -> IsotropicProperties {
    IsotropicProperties {
        youngs_modulus_pa: 210e9,
        poisson_ratio: 0.3,
        density_kg_m3: 7800.0,
    }
}

/// A plain homogeneous beam with the given ends.
pub fn beam(
    length_m: f64,
    diameter_m: f64,
    elements: usize,
    ends: [EndCondition; 2],
) -> RotorDefinition {
    RotorDefinition {
        length_m,
        diameter_m,
        elements,
        material: ShaftMaterial::Homogeneous(steel()),
        shear: ShearCoefficient::Cowper,
        disks: vec![],
        bearings: vec![],
        ends,
        cracks: vec![],
        crack_model: Default::default(),
    }
}

/// Isotropic bearing with stiffness k, damping c and cross-coupling q (kvw = q, kwv = -q).
pub fn bearing(k: f64, c: f64, q: f64) -> Bearing {
    Bearing::constant(BearingCoefficients {
        stiffness_n_m: nalgebra::Matrix2::new(k, q, -q, k),
        damping_ns_m: nalgebra::Matrix2::new(c, 0.0, 0.0, c),
    })
}

pub fn disk(m: f64, ip: f64, id: f64) -> Disk {
    Disk {
        mass_kg: m,
        polar_inertia_kg_m2: ip,
        diametral_inertia_kg_m2: id,
    }
}

pub fn build(def: RotorDefinition) -> Rotor {
    Rotor::new(def).expect("valid test rotor")
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
