//! The fixed parameters of an instance, with the variable table's start values.

use serde::{Deserialize, Serialize};

use crate::variables::{self, Start, vr};

/// One crack given by parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrackParameters {
    /// α/R (0: no crack).
    pub depth_ratio: f64,
    /// Fraction of the shaft length.
    pub position: f64,
    /// θ₀ \[deg\].
    pub orientation_deg: f64,
}

/// The fixed parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Model file ("" = embedded default).
    pub model_file: String,
    /// Cracks 1 and 2.
    pub cracks: [CrackParameters; 2],
    /// Gradient index override (None: the model file's).
    pub gradient_index: Option<f64>,
    /// Temperature rise override \[K\] (None: the model file's).
    pub temperature_rise_k: Option<f64>,
    /// Unbalance [kg m].
    pub unbalance_kg_m: f64,
    /// Gravity on.
    pub gravity: bool,
    /// Rayleigh damping ratio.
    pub damping_ratio: f64,
    /// Longest internal step \[s\].
    pub max_internal_step_s: f64,
    /// Start from rest instead of the static equilibrium.
    pub start_at_rest: bool,
    /// Bearings 1 and 2 carried by an external model (their own coefficients removed).
    #[serde(default)]
    pub external_bearings: [bool; 2],
    /// Spin driven by the drive torque input (speed a state) instead of prescribed.
    #[serde(default)]
    pub torque_driven: bool,
    /// Polar inertia the drive adds [kg m²].
    #[serde(default)]
    pub added_inertia_kg_m2: f64,
    /// Probes 1–4 as fractions of the length (−1: the default place).
    #[serde(default = "default_probes")]
    pub probe_positions: [f64; 4],
    /// Fixed-interface modes of the Craig–Bampton model (0: the full model).
    #[serde(default)]
    pub reduced_modes: usize,
}

fn default_probes() -> [f64; 4] {
    [variables::PROBE_DEFAULT; 4]
}

pub(crate) fn start_real(v: u32) -> f64 {
    match variables::by_vr(v).and_then(|v| v.start) {
        Some(Start::Real(x)) => x,
        _ => f64::NAN,
    }
}

fn start_bool(v: u32) -> bool {
    matches!(
        variables::by_vr(v).and_then(|v| v.start),
        Some(Start::Boolean(true))
    )
}

impl Default for Parameters {
    /// The start values of the variable table.
    fn default() -> Self {
        let crack = |d, p, o| CrackParameters {
            depth_ratio: start_real(d),
            position: start_real(p),
            orientation_deg: start_real(o),
        };
        Self {
            model_file: String::new(),
            cracks: [
                crack(
                    vr::CRACK1_DEPTH,
                    vr::CRACK1_POSITION,
                    vr::CRACK1_ORIENTATION,
                ),
                crack(
                    vr::CRACK2_DEPTH,
                    vr::CRACK2_POSITION,
                    vr::CRACK2_ORIENTATION,
                ),
            ],
            gradient_index: None,
            temperature_rise_k: None,
            unbalance_kg_m: start_real(vr::UNBALANCE),
            gravity: start_bool(vr::GRAVITY),
            damping_ratio: start_real(vr::DAMPING_RATIO),
            max_internal_step_s: start_real(vr::MAX_STEP),
            start_at_rest: start_bool(vr::START_AT_REST),
            external_bearings: [
                start_bool(vr::BEARING1_EXTERNAL),
                start_bool(vr::BEARING2_EXTERNAL),
            ],
            torque_driven: start_bool(vr::TORQUE_DRIVEN),
            added_inertia_kg_m2: start_real(vr::ADDED_INERTIA),
            probe_positions: vr::PROBE_POSITION.map(start_real),
            reduced_modes: start_real(vr::REDUCED_MODES) as usize,
        }
    }
}
