//! The module-level studies: crack maps (`sweep`) and crack identification (`identify`).

use std::time::Instant;

use numpy::PyArray3;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use rotorcrack::analysis::identify::orders::{self, OrderFitOptions};
use rotorcrack::analysis::identify::{CrackCount, IdentifyOptions, Measurements};
use rotorcrack::analysis::modal::{self, ModalOptions, Solver};
use rotorcrack::analysis::sweep::SweepGrid;

use crate::convert::*;
use crate::rotor::Rotor;

/// Frequency ratios (cracked over uncracked, the rotor's own cracks in both) of the lowest
/// `modes` modes at rest, for one added crack at every `positions` (fractions of L) ×
/// `depth_ratios` point, at `orientation_deg` (180: fully open) and `temperature_rise_k`
/// (default: the model's): an array [position, depth, mode]. The points run in parallel (rayon)
/// with the interpreter released; the numbers are those of `rotorcrack sweep`.
#[pyfunction]
#[pyo3(signature = (rotor, positions, depth_ratios, modes=4, orientation_deg=180.0, temperature_rise_k=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    rotor: &Rotor,
    positions: Vec<f64>,
    depth_ratios: Vec<f64>,
    modes: i64,
    orientation_deg: f64,
    temperature_rise_k: Option<f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let rise = match temperature_rise_k {
        Some(t) => finite("temperature_rise_k", t)?,
        None => rotor.model().material.temperature_rise_k.unwrap_or(0.0),
    };
    let grid = SweepGrid {
        positions: finite_list("positions", positions)?,
        depth_ratios: finite_list("depth_ratios", depth_ratios)?,
        orientations_deg: vec![finite("orientation_deg", orientation_deg)?],
        temperature_rises_k: vec![rise],
        modes: count("modes", modes)?,
    };
    let built = rotor.built();
    let map = py
        .detach(|| rotorcrack::analysis::sweep::run(built, &grid))
        .or_raise()?;
    // the points come with the position varying fastest: [depth][position][mode] in memory
    let (np, nd, nm) = (grid.positions.len(), grid.depth_ratios.len(), grid.modes);
    let mut ratios = vec![0.0; np * nd * nm];
    for (k, point) in map.points.iter().enumerate() {
        let (p, d) = (k % np, k / np);
        for (m, r) in point.ratios.iter().enumerate() {
            ratios[(p * nd + d) * nm + m] = *r;
        }
    }
    array3(py, ratios, [np, nd, nm])
}

/// A measurement from Python: a dict in any form of the measurement file (the minimal
/// relative_std/cracked_hz form, peaks[], or a spectrum's JSON), or a path to such a file.
fn measurements(measured: &Bound<'_, PyAny>) -> PyResult<Measurements> {
    let py = measured.py();
    if measured.is_instance_of::<pyo3::types::PyDict>() {
        let text: String = py
            .import("json")?
            .call_method1("dumps", (measured,))
            .map_err(|e| {
                bad_argument(
                    "measured",
                    "a dict",
                    &format!("it must be JSON-serialisable ({e})"),
                )
            })?
            .extract()?;
        return Measurements::from_json(&text).or_raise();
    }
    if let Ok(path) = measured.extract::<std::path::PathBuf>() {
        return Measurements::from_path(&path).or_raise();
    }
    Err(PyTypeError::new_err(format!(
        "measured must be a dict (a measurement file's content) or a path, not {}",
        measured.get_type().name()?
    )))
}

fn crack_count(cracks: &Bound<'_, PyAny>) -> PyResult<CrackCount> {
    if let Ok(n) = cracks.extract::<i64>() {
        return match n {
            1 => Ok(CrackCount::One),
            2 => Ok(CrackCount::Two),
            _ => Err(bad_argument("cracks", n, "expected 1, 2 or \"auto\"")),
        };
    }
    match cracks.extract::<String>() {
        Ok(s) if s == "auto" => Ok(CrackCount::Auto),
        Ok(s) => Err(bad_argument("cracks", s, "expected 1, 2 or \"auto\"")),
        Err(_) => Err(PyTypeError::new_err("cracks must be 1, 2 or \"auto\"")),
    }
}

/// Fit cracks to `measured` (a measurement dict or file path): `cracks` = 1, 2 or "auto" (0, 1
/// or 2 by the Bayesian information criterion), optionally a uniform temperature rise and each
/// crack's orientation; `map=True` maps the stiffness loss of every element instead (an
/// L1-sparse fit). The result is the document `rotorcrack identify --json` prints, as a dict
/// (cracks with their standard deviations and identifiability, alternatives, fitted and
/// measured frequencies, residual_rms, warnings, model, wall_s).
#[pyfunction]
#[pyo3(signature = (rotor, measured, cracks=None, fit_temperature=false, fit_orientation=false, map=false))]
pub fn identify<'py>(
    py: Python<'py>,
    rotor: &Rotor,
    measured: &Bound<'py, PyAny>,
    cracks: Option<&Bound<'py, PyAny>>,
    fit_temperature: bool,
    fit_orientation: bool,
    map: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let measured = measurements(measured)?;
    let options = IdentifyOptions {
        cracks: match cracks {
            Some(c) => crack_count(c)?,
            None => CrackCount::One,
        },
        fit_temperature,
        fit_orientation,
        ..IdentifyOptions::default()
    };
    let built = rotor.built();
    let start = Instant::now();
    let mut doc = py
        .detach(|| {
            if map {
                let m = rotorcrack::analysis::identify::damage_map(
                    built,
                    &measured,
                    &rotorcrack::analysis::identify::DamageMapOptions::default(),
                )?;
                Ok(serde_json::to_value(&m))
            } else {
                let id = rotorcrack::analysis::identify::run(built, &measured, &options)?;
                Ok(serde_json::to_value(&id))
            }
        })
        .or_raise()?
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    doc["model"] = rotor.label().into();
    doc["wall_s"] = start.elapsed().as_secs_f64().into();
    json_to_python(py, &doc)
}

/// Median wall time [s] of one `modal` call in Rust alone (the same options as
/// `Rotor.modal`), over `repeats` calls: the reference for the Python call overhead that
/// the package's benchmark reports.
#[pyfunction]
#[pyo3(signature = (rotor, speed_rpm=0.0, modes=8, repeats=200))]
pub fn time_modal_in_rust(
    py: Python<'_>,
    rotor: &Rotor,
    speed_rpm: f64,
    modes: i64,
    repeats: i64,
) -> PyResult<f64> {
    let options = ModalOptions {
        speed_rad_s: crate::convert::speed_rpm("speed_rpm", speed_rpm)?
            * rotorcrack::units::RAD_S_PER_RPM,
        modes: count("modes", modes)?,
        solver: Solver::Krylov,
    };
    let repeats = count("repeats", repeats)?;
    let built = rotor.built();
    py.detach(|| {
        let mut times = Vec::with_capacity(repeats);
        for _ in 0..repeats {
            let start = Instant::now();
            let res = modal::run(built, &options)?;
            for m in &res.modes {
                modal::frequency_parameter(built, m.frequency_rad_s)?;
            }
            times.push(start.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        Ok(times[times.len() / 2])
    })
    .or_raise()
}

/// Identify a crack from order tracks (`rotorcrack identify MODEL --orders TRACKS`): `rotor` is
/// the healthy model, `tracks` a dict of the tracks file's columns (as `track` returns) or a
/// tracks file's path. `cracks` = 1, 2 or "auto" (none, one or two, by the Bayesian information
/// criterion; a second crack only when one leaves a misfit beyond the noise that it explains);
/// orders 1 … `max_order`; `orders_std_m` a lower bound of every vector's σ \[m\]
/// (needed when the tracks carry σ = 0); `damping_ratio` of the model (0: its [damping]);
/// `fit_bearings`, `fit_damping` add a stiffness scale per bearing and the damping ratio as
/// unknowns; at most `max_speeds` speeds are used (0: all); `change_weight` weighs each
/// vector's change across its window (`change_m`) into its σ, the steady-state model's error
/// on a run-up. `measured` (a measurement dict or file path, as `identify` takes) adds standstill
/// frequencies to the same fit; `standstill_angle_deg` is the shaft angle the machine stood at for
/// them (from the keyphasor mark; None: the crack taken fully open there). The result is the
/// document `identify --orders --json` prints, as a dict.
#[pyfunction]
#[pyo3(signature = (rotor, tracks, cracks=None, max_order=3, orders_std_m=0.0, damping_ratio=0.0, fit_bearings=false, fit_damping=false, max_speeds=64, change_weight=orders::DEFAULT_CHANGE_WEIGHT, measured=None, standstill_angle_deg=None))]
#[allow(clippy::too_many_arguments)]
pub fn identify_orders<'py>(
    py: Python<'py>,
    rotor: &Rotor,
    tracks: &Bound<'py, PyAny>,
    cracks: Option<&Bound<'py, PyAny>>,
    max_order: i64,
    orders_std_m: f64,
    damping_ratio: f64,
    fit_bearings: bool,
    fit_damping: bool,
    max_speeds: i64,
    change_weight: f64,
    measured: Option<&Bound<'py, PyAny>>,
    standstill_angle_deg: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let tracks = crate::running::tracks_of(tracks)?;
    let frequencies = match measured {
        Some(m) => Some(orders::StandstillFrequencies {
            measurements: measurements(m)?,
            shaft_angle_rad: match standstill_angle_deg {
                Some(deg) => Some(finite("standstill_angle_deg", deg)?.to_radians()),
                None => None,
            },
        }),
        None if standstill_angle_deg.is_some() => {
            return Err(bad_argument(
                "standstill_angle_deg",
                standstill_angle_deg.unwrap_or_default(),
                "needs measured (the standstill frequencies it belongs to)",
            ));
        }
        None => None,
    };
    let cracks = match cracks {
        Some(c) => crack_count(c)?,
        None => CrackCount::One,
    };
    let options = OrderFitOptions {
        max_order: u32::try_from(count("max_order", max_order)?).unwrap_or(u32::MAX),
        std_floor_m: finite("orders_std_m", orders_std_m)?,
        damping_ratio: finite("damping_ratio", damping_ratio)?,
        cracks,
        change_weight: finite("change_weight", change_weight)?,
        fit_bearings,
        fit_damping,
        max_speeds: usize::try_from(max_speeds)
            .map_err(|_| bad_argument("max_speeds", max_speeds, "must be ≥ 0 (0: all)"))?,
        frequencies,
        ..OrderFitOptions::default()
    };
    let def = rotor.built().definition.clone();
    let start = std::time::Instant::now();
    let id = py
        .detach(|| orders::run(&def, &tracks, &options))
        .or_raise()?;
    let mut doc = serde_json::to_value(&id)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    doc["model"] = rotor.label().into();
    doc["wall_s"] = start.elapsed().as_secs_f64().into();
    json_to_python(py, &doc)
}
