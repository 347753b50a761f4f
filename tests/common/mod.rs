//! Helpers shared by the integration tests: homogeneous beams and rotors built in code.

use rotorcrack::crack::breathing::BreathingLaw;
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::element::disk::Disk;
use rotorcrack::material::IsotropicProperties;
use rotorcrack::model::definition::{CrackDefinition, EndCondition, RotorDefinition};
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;
use rotorcrack::section::{ShaftMaterial, ShearCoefficient};

/// Steel of docs/physics.md §6: E = 210 GPa, ν = 0.3, ρ = 7800 kg/m³.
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
        damping: None,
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
        segments: Vec::new(),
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

/// Bisection for a sign change of `f` in [lo, hi].
pub fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let mut flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let fm = f(mid);
        if fm.signum() == flo.signum() {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// All sign changes of `f` on [from, to], scanned in `steps` intervals and bisected.
pub fn roots(f: impl Fn(f64) -> f64 + Copy, from: f64, to: f64, steps: usize) -> Vec<f64> {
    let h = (to - from) / steps as f64;
    (0..steps)
        .filter_map(|i| {
            let (a, b) = (from + i as f64 * h, from + (i + 1) as f64 * h);
            (f(a).signum() != f(b).signum()).then(|| bisect(f, a, b))
        })
        .collect()
}

/// A rigid disk at L/3 of a massless, shear-rigid SS shaft (L = 1 m, D = 40 mm, E = 200 GPa)
/// with its analytic stiffness at the disk from the SS-beam influence coefficients
/// a²b²/(3EIL), ab(b−a)/(3EIL), (a²−ab+b²)/(3EIL).
pub struct OffsetDisk {
    pub k11: f64,
    pub k12: f64,
    pub k22: f64,
    pub m: f64,
    pub id: f64,
    pub ip: f64,
    pub rotor: Rotor,
}

pub fn offset_disk() -> OffsetDisk {
    let (l, d) = (1.0_f64, 0.04_f64);
    let e = 2.0e11;
    let ei = e * std::f64::consts::PI * d.powi(4) / 64.0;
    let (a, b) = (l / 3.0, 2.0 * l / 3.0);
    let (m, id, ip) = (10.0, 0.05, 0.09);
    let (f11, f12, f22) = (
        a * a * b * b / (3.0 * ei * l),
        a * b * (b - a) / (3.0 * ei * l),
        (a * a - a * b + b * b) / (3.0 * ei * l),
    );
    let det = f11 * f22 - f12 * f12;
    let mut def = beam(
        l,
        d,
        30,
        [EndCondition::SimplySupported, EndCondition::SimplySupported],
    );
    def.material = ShaftMaterial::Homogeneous(IsotropicProperties {
        youngs_modulus_pa: e,
        poisson_ratio: 0.3,
        density_kg_m3: 1e-4,
    });
    def.shear = ShearCoefficient::Value(1e9); // no shear deformation: Euler–Bernoulli statics
    def.disks = vec![(a, disk(m, ip, id))];
    OffsetDisk {
        k11: f22 / det,
        k12: -f12 / det,
        k22: f11 / det,
        m,
        id,
        ip,
        rotor: build(def),
    }
}

/// A (nearly) rigid rotor: steel-density shaft 10⁴ times stiffer than steel, L = 0.5 m,
/// D = 0.05 m, 20 elements, free ends, an 8 kg disk at midspan, bearings at fractions of the
/// length; returns the rotor and its total mass [kg].
pub fn rigid_rotor(bearings: Vec<(f64, Bearing)>) -> (rotorcrack::model::rotor::Rotor, f64) {
    let (l, dia) = (0.5_f64, 0.05_f64);
    let rho = 7800.0;
    let mut def = beam(l, dia, 20, [EndCondition::Free, EndCondition::Free]);
    def.material = ShaftMaterial::Homogeneous(IsotropicProperties {
        youngs_modulus_pa: 2.1e15,
        poisson_ratio: 0.3,
        density_kg_m3: rho,
    });
    def.disks = vec![(0.5 * l, disk(8.0, 0.02, 0.012))];
    def.bearings = bearings.into_iter().map(|(x, b)| (x * l, b)).collect();
    let m_tot = 8.0 + rho * std::f64::consts::PI * dia * dia / 4.0 * l;
    (build(def), m_tot)
}

/// Deterministic Gaussian noise (xorshift + Box–Muller).
pub fn gauss(seed: &mut u64) -> f64 {
    let mut uniform = || {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        ((*seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let (u, v) = (uniform(), uniform());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// The embedded paper rotor with `cracks` (x/L, α/R, θ \[deg\]) breathing by `law`.
pub fn paper_rotor(cracks: &[(f64, f64, f64)], law: BreathingLaw) -> Rotor {
    let mut def = ModelFile::default_model().definition().unwrap();
    def.cracks = cracks
        .iter()
        .map(|&(x, depth, theta_deg)| CrackDefinition {
            position_m: x * def.length_m,
            depth_ratio: depth,
            orientation_rad: theta_deg.to_radians(),
        })
        .collect();
    def.crack_model.breathing = law;
    Rotor::new(def).unwrap()
}

/// The `n` lowest standstill frequencies \[Hz\] of `def` with one crack (x/L, α/R, θ \[rad\]) or
/// none.
pub fn standstill_hz(def: &RotorDefinition, crack: Option<(f64, f64, f64)>, n: usize) -> Vec<f64> {
    let mut def = def.clone();
    if let Some((x, d, theta)) = crack {
        def.cracks.push(CrackDefinition {
            position_m: x * def.length_m,
            depth_ratio: d,
            orientation_rad: theta,
        });
    }
    rotorcrack::analysis::modal::analyse(
        &Rotor::new(def).unwrap(),
        0.0,
        n,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap()
    .modes
    .iter()
    .map(|m| m.frequency_hz)
    .collect()
}
pub mod mutate;
