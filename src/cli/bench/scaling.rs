//! `rotorcrack bench --scaling`: wall time and peak memory of the modal solvers against the
//! mesh size, on a plain steel shaft (1 m, 50 mm, E = 210 GPa, ν = 0.3, ρ = 7800 kg/m³).
//!
//! * undamped: simply supported at both ends, at rest (banded Lanczos per bending plane);
//! * damped: on two isotropic bearings at the ends (k = 10⁷ N/m, c = 10³ N s/m) at 3000 rpm
//!   (banded shift-invert Arnoldi on the state space).
//!
//! Peak memory is the process's resident high-water mark (Linux `VmHWM`), reset before each
//! job through `/proc/self/clear_refs`; it includes the executable's own few MB.

use std::time::Instant;

use nalgebra::Matrix2;
use rotorcrack::Result;
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::material::IsotropicProperties;
use rotorcrack::model::definition::{EndCondition, RotorDefinition};
use rotorcrack::model::rotor::Rotor;
use rotorcrack::section::{ShaftMaterial, ShearCoefficient};

use crate::cli::common::RAD_S_PER_RPM;

/// Mesh sizes of the table (3200 carries the target).
pub const ELEMENTS: [usize; 7] = [25, 100, 400, 1600, 3200, 6400, 25_600];

/// The plain shaft of the scaling table.
pub fn plain_shaft(elements: usize, on_bearings: bool) -> RotorDefinition {
    let (ends, bearings) = if on_bearings {
        let b = Bearing::constant(BearingCoefficients {
            stiffness_n_m: Matrix2::new(1e7, 0.0, 0.0, 1e7),
            damping_ns_m: Matrix2::new(1e3, 0.0, 0.0, 1e3),
        });
        (
            [EndCondition::Free, EndCondition::Free],
            vec![(0.0, b.clone()), (1.0, b)],
        )
    } else {
        (
            [EndCondition::SimplySupported, EndCondition::SimplySupported],
            vec![],
        )
    };
    RotorDefinition {
        damping: None,
        length_m: 1.0,
        diameter_m: 0.05,
        elements,
        material: ShaftMaterial::Homogeneous(IsotropicProperties {
            youngs_modulus_pa: 210e9,
            poisson_ratio: 0.3,
            density_kg_m3: 7800.0,
        }),
        shear: ShearCoefficient::Cowper,
        disks: vec![],
        bearings,
        ends,
        cracks: vec![],
        crack_model: Default::default(),
        segments: Vec::new(),
    }
}

/// Resident high-water mark of this process [bytes], if the system reports it.
fn peak_resident_bytes() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Reset the high-water mark to the current resident size (Linux ≥ 4.0).
fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// One job: build the rotor and solve for 8 modes; (median wall [s], peak RSS [bytes]).
fn measure(elements: usize, damped: bool, repeat: usize) -> Result<(f64, Option<f64>)> {
    let speed = if damped { 3000.0 * RAD_S_PER_RPM } else { 0.0 };
    let definition = plain_shaft(elements, damped);
    let mut times = Vec::with_capacity(repeat);
    let mut peak = None;
    for k in 0..repeat.max(1) {
        let tracked = k == 0 && reset_peak();
        let start = Instant::now();
        let rotor = Rotor::new(definition.clone())?;
        let result = analyse(&rotor, speed, 8, Solver::Krylov)?;
        times.push(start.elapsed().as_secs_f64());
        if result.modes.len() < 8 {
            return Err(rotorcrack::Error::unsolvable(format!(
                "only {} modes found on {elements} elements",
                result.modes.len()
            )));
        }
        if tracked {
            peak = peak_resident_bytes();
        }
        drop(result);
        drop(rotor);
    }
    times.sort_by(f64::total_cmp);
    Ok((times[times.len() / 2], peak))
}

/// Print the scaling table (`repeat` runs per job; fewer on the largest meshes).
pub fn run(repeat: usize) -> Result<()> {
    println!(
        "scaling: plain steel shaft 1 m × 50 mm; rotor build + lowest 8 modes; wall = median, \
         memory = peak resident (whole process)"
    );
    println!(
        "{:>8} {:>8} | {:>11} {:>9} {:>7} | {:>11} {:>9} {:>7}",
        "elements", "DOFs", "undamped", "peak MB", "×time", "damped", "peak MB", "×time"
    );
    let mut previous: Option<(usize, f64, f64)> = None;
    for &elements in &ELEMENTS {
        let reps = if elements >= 6400 {
            repeat.clamp(1, 3)
        } else {
            repeat.max(1)
        };
        let (tu, mu) = measure(elements, false, reps)?;
        let (td, md) = measure(elements, true, reps)?;
        let dofs = Rotor::new(plain_shaft(elements, false))?.dof_count();
        let ratio = |now: f64, before: Option<f64>, e0: Option<usize>| match (before, e0) {
            // per doubling of the mesh: (t/t0)^(1/log2(e/e0))
            (Some(b), Some(e0)) if b > 0.0 => {
                format!(
                    "{:.2}",
                    (now / b).powf(1.0 / (elements as f64 / e0 as f64).log2())
                )
            }
            _ => "-".to_string(),
        };
        let mb = |m: Option<f64>| m.map_or("n/a".to_string(), |b| format!("{:.1}", b / 1e6));
        println!(
            "{elements:>8} {dofs:>8} | {:>9.2}ms {:>9} {:>7} | {:>9.2}ms {:>9} {:>7}",
            tu * 1e3,
            mb(mu),
            ratio(tu, previous.map(|p| p.1), previous.map(|p| p.0)),
            td * 1e3,
            mb(md),
            ratio(td, previous.map(|p| p.2), previous.map(|p| p.0)),
        );
        previous = Some((elements, tu, td));
    }
    println!(
        "×time: cost per doubling of the mesh against the row above (1 = constant, 2 = linear)"
    );
    Ok(())
}
