//! Data behind the seed paper's figures and tables (Gayen, Tiwari & Chakraborty), computed with
//! this crate's models; `examples/paper.rs` writes them as CSV, PNG and a Markdown report.
//!
//! All configurations follow the paper where it is explicit and docs/physics.md where it is not:
//! SS/ZrO2 power law with the ceramic at the core (Eq. 3 as printed), uniform T = 300 K + ΔT,
//! D = 0.1 m, 25 elements, standard LEFM crack flexibility (plane stress, k_s = 1).

use crate::analysis::campbell::{self, Campbell, CampbellOptions};
use crate::analysis::modal::{Mode, Plane, Solver, analyse, frequency_parameter};
use crate::crack::flexibility::{CrackCompliance, FlexibilityOptions, Opening, crack_compliance};
use crate::error::Result;
use crate::material::{Constituent, REFERENCE_TEMPERATURE_K};
use crate::model::definition::{CrackDefinition, CrackModel, EndCondition, RotorDefinition};
use crate::model::file::ModelFile;
use crate::model::rotor::Rotor;
use crate::section::{CeramicAt, GradationLaw, GradedMaterial, ShaftMaterial, ShearCoefficient};

/// Shaft radius of the paper's rotor \[m\].
pub const RADIUS_M: f64 = 0.05;

/// The paper's graded SS/ZrO2 material (power law, ceramic core) at ΔT = `rise_k`.
pub fn graded_material(gradient_index: f64, rise_k: f64) -> ShaftMaterial {
    ShaftMaterial::Graded(Box::new(GradedMaterial {
        metal: Constituent::sus304(),
        ceramic: Constituent::zro2(),
        law: GradationLaw::Power,
        gradient_index,
        ceramic_at: CeramicAt::Core,
        temperature_k: REFERENCE_TEMPERATURE_K + rise_k,
    }))
}

/// Nondimensional LFCs (paper §4.2, read as docs/physics.md §4) for a crack of depth ratio `depth`
/// at orientation `theta_deg` (180 = fully open) with the partial-opening model.
pub fn lfc(
    gradient_index: f64,
    rise_k: f64,
    depth: f64,
    theta_deg: f64,
    options: &FlexibilityOptions,
) -> Result<CrackCompliance> {
    let m = graded_material(gradient_index, rise_k);
    let c = crack_compliance(
        &m,
        RADIUS_M,
        depth,
        Opening::Partial {
            orientation_rad: theta_deg.to_radians(),
        },
        options,
    )?;
    let e_ref = Constituent::sus304()
        .at(REFERENCE_TEMPERATURE_K)?
        .youngs_modulus_pa;
    Ok(c.nondimensional(e_ref, RADIUS_M))
}

fn crack(x_m: f64, depth: f64, theta_deg: f64) -> CrackDefinition {
    CrackDefinition {
        position_m: x_m,
        depth_ratio: depth,
        orientation_rad: theta_deg.to_radians(),
    }
}

fn ss_shaft(length_m: f64, elements: usize, material: ShaftMaterial) -> RotorDefinition {
    RotorDefinition {
        damping: None,
        length_m,
        diameter_m: 2.0 * RADIUS_M,
        elements,
        material,
        shear: ShearCoefficient::Cowper,
        disks: vec![],
        bearings: vec![],
        ends: [EndCondition::SimplySupported, EndCondition::SimplySupported],
        cracks: vec![],
        crack_model: CrackModel::default(),
        segments: Vec::new(),
    }
}

/// One column of Table 3: ϖ of the weak-plane modes 1–3.
#[derive(Debug, Clone)]
pub struct Table3Column {
    /// Gradient index.
    pub gradient_index: f64,
    /// Temperature rise \[K\].
    pub rise_k: f64,
    /// The paper's values.
    pub paper: [f64; 3],
    /// This model, standard LEFM flexibility.
    pub standard: [f64; 3],
    /// This model with every crack compliance × 9.87 (≈ π², docs/physics.md §6).
    pub scaled: [f64; 3],
    /// This model without the crack.
    pub healthy: [f64; 3],
}

/// The paper's Table 3 values: (k, [[ϖ1, ϖ2, ϖ3] for ΔT = 0, 300, 600]).
pub const TABLE3_PAPER: [(f64, [[f64; 3]; 3]); 2] = [
    (
        0.5,
        [
            [2.6237, 6.3202, 8.4184],
            [2.5105, 6.0231, 8.0313],
            [2.4153, 5.7956, 7.7270],
        ],
    ),
    (
        3.0,
        [
            [2.5945, 6.2273, 8.3027],
            [2.5287, 6.0352, 8.0590],
            [2.4018, 5.7300, 7.6515],
        ],
    ),
];

/// Compliance scale that reproduces Table 3 (docs/physics.md §6).
pub const TABLE3_SCALE: f64 = 9.87;

fn v_plane_varpi(rotor: &Rotor, modes: &[Mode]) -> Result<[f64; 3]> {
    let v: Vec<f64> = modes
        .iter()
        .filter(|m| m.plane == Some(Plane::V))
        .map(|m| m.frequency_rad_s)
        .collect();
    let mut out = [f64::NAN; 3];
    for (o, w) in out.iter_mut().zip(v) {
        *o = frequency_parameter(rotor, w)?;
    }
    Ok(out)
}

/// Table 3: SS, non-spinning, L/D = 12.5, crack α/R = 0.6 at midspan, θ = 180°.
pub fn table3() -> Result<Vec<Table3Column>> {
    let mut out = Vec::new();
    for (k, rows) in TABLE3_PAPER {
        for (rise, paper) in [0.0, 300.0, 600.0].into_iter().zip(rows) {
            let mut values = Vec::new();
            for scale in [1.0, TABLE3_SCALE] {
                let mut d = ss_shaft(1.25, 25, graded_material(k, rise));
                d.cracks = vec![crack(0.625, 0.6, 180.0)];
                d.crack_model.flexibility.compliance_scale = scale;
                let rotor = Rotor::new(d)?;
                let res = analyse(&rotor, 0.0, 6, Solver::Krylov)?;
                values.push(v_plane_varpi(&rotor, &res.modes)?);
            }
            let healthy = Rotor::new(ss_shaft(1.25, 25, graded_material(k, rise)))?;
            let res = analyse(&healthy, 0.0, 6, Solver::Krylov)?;
            let h = [0, 2, 4].map(|i| {
                frequency_parameter(&healthy, res.modes[i].frequency_rad_s).unwrap_or(f64::NAN)
            });
            out.push(Table3Column {
                gradient_index: k,
                rise_k: rise,
                paper,
                standard: values[0],
                scaled: values[1],
                healthy: h,
            });
        }
    }
    Ok(out)
}

/// One cell of Table 2.
#[derive(Debug, Clone)]
pub struct Table2Cell {
    /// Depth ratio of crack 2.
    pub depth2: f64,
    /// Position of crack 2 / L.
    pub position2: f64,
    /// The paper's "Present" value of ω/ω₀.
    pub paper: f64,
    /// The paper's "Sekhar" value.
    pub sekhar: f64,
    /// This model (homogeneous steel SS shaft, L/D = 8).
    pub ours: f64,
}

/// Table 2: crack 1 α/R = 0.2 at 0.35 L, crack 2 varied; SS homogeneous steel shaft, L/D = 8.
pub fn table2() -> Result<Vec<Table2Cell>> {
    let cols = [0.15, 0.25, 0.45, 0.85];
    let rows: [(f64, [f64; 4], [f64; 4]); 3] = [
        (
            0.4,
            [0.979, 0.968, 0.956, 0.989],
            [0.978, 0.966, 0.952, 0.984],
        ),
        (
            0.6,
            [0.957, 0.928, 0.899, 0.982],
            [0.960, 0.936, 0.900, 0.975],
        ),
        (
            0.8,
            [0.915, 0.859, 0.810, 0.969],
            [0.926, 0.865, 0.817, 0.958],
        ),
    ];
    let steel = ShaftMaterial::Homogeneous(crate::material::IsotropicProperties {
        youngs_modulus_pa: 210e9,
        poisson_ratio: 0.3,
        density_kg_m3: 7800.0,
    });
    let l = 8.0 * 2.0 * RADIUS_M;
    let fundamental = |cracks: Vec<CrackDefinition>| -> Result<f64> {
        let mut d = ss_shaft(l, 32, steel.clone());
        d.cracks = cracks;
        Ok(analyse(&Rotor::new(d)?, 0.0, 1, Solver::Krylov)?.modes[0].frequency_rad_s)
    };
    let w0 = fundamental(vec![])?;
    let mut out = Vec::new();
    for (depth, paper, sekhar) in rows {
        for ((&x, p), s) in cols.iter().zip(paper).zip(sekhar) {
            let w = fundamental(vec![
                crack(0.35 * l, 0.2, 180.0),
                crack(x * l, depth, 180.0),
            ])?;
            out.push(Table2Cell {
                depth2: depth,
                position2: x,
                paper: p,
                sekhar: s,
                ours: w / w0,
            });
        }
    }
    Ok(out)
}

/// The paper's §4.4 rotor (embedded default) with gradient index `k` and rise `rise_k`.
pub fn paper_rotor(gradient_index: f64, rise_k: f64) -> Result<RotorDefinition> {
    let mut file = ModelFile::default_model();
    file.material.gradient_index = Some(gradient_index);
    file.material.temperature_rise_k = Some(rise_k);
    file.definition()
}

/// Fig. 4: Campbell diagrams of the uncracked rotor for several gradient indices.
pub fn fig4(gradient_indices: &[f64], speeds_rad_s: &[f64]) -> Result<Vec<(f64, Campbell)>> {
    gradient_indices
        .iter()
        .map(|&k| {
            let rotor = Rotor::new(paper_rotor(k, 0.0)?)?;
            Ok((
                k,
                campbell::run(
                    &rotor,
                    &CampbellOptions {
                        speeds_rad_s: speeds_rad_s.to_vec(),
                        modes: 4,
                        ..Default::default()
                    },
                )?,
            ))
        })
        .collect()
}

/// One point of Fig. 5.
#[derive(Debug, Clone, Copy)]
pub struct Fig5Point {
    /// Temperature rise \[K\].
    pub rise_k: f64,
    /// Orientation of crack 2 \[deg\].
    pub theta2_deg: f64,
    /// % reduction of the mode polarised nearest to V (ω_1V) against the healthy rotor.
    pub reduction_v_pct: f64,
    /// % reduction of the other mode of the first pair (ω_1H).
    pub reduction_h_pct: f64,
}

/// Fig. 5: two cracks α/R = 0.8 at 0.34 L and 0.5 L, θ₁ = 180°, k = 5, paper rotor.
pub fn fig5(theta2_deg: &[f64], rises_k: &[f64]) -> Result<Vec<Fig5Point>> {
    let mut out = Vec::new();
    for &rise in rises_k {
        let def = paper_rotor(5.0, rise)?;
        let w0 =
            analyse(&Rotor::new(def.clone())?, 0.0, 1, Solver::Krylov)?.modes[0].frequency_rad_s;
        for &t in theta2_deg {
            let mut d = def.clone();
            d.cracks = vec![
                crack(0.34 * d.length_m, 0.8, 180.0),
                crack(0.5 * d.length_m, 0.8, t),
            ];
            let res = analyse(&Rotor::new(d)?, 0.0, 2, Solver::Krylov)?;
            let off_y = |m: &Mode| m.polarisation_deg.map(|p| p.min(180.0 - p)).unwrap_or(90.0);
            let (v, h) = if off_y(&res.modes[0]) <= off_y(&res.modes[1]) {
                (&res.modes[0], &res.modes[1])
            } else {
                (&res.modes[1], &res.modes[0])
            };
            out.push(Fig5Point {
                rise_k: rise,
                theta2_deg: t,
                reduction_v_pct: 100.0 * (1.0 - v.frequency_rad_s / w0),
                reduction_h_pct: 100.0 * (1.0 - h.frequency_rad_s / w0),
            });
        }
    }
    Ok(out)
}
