//! A running machine: order tracks predicted by harmonic balance (`Rotor.orders`) and measured
//! from signals (`track`), both as the dict of the tracks file's columns.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use rotorcrack::analysis::harmonic_balance::{self, HarmonicBalanceOptions};
use rotorcrack::analysis::order_tracks::OrderTracks;
use rotorcrack::analysis::stations;
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::order_tracking::{Channel, Envelope, TrackingOptions, channel_of_column};
use rotorcrack::units::RAD_S_PER_RPM;

use crate::convert::*;

/// The tracks as a dict of the tracks file's columns (speed_rpm, sensor, direction, order,
/// amplitude_m, phase_deg, std_m), plus sensors (name → position_m or None), source and
/// phase_convention.
fn tracks_dict<'py>(py: Python<'py>, t: &OrderTracks) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let col = |f: &dyn Fn(&rotorcrack::analysis::order_tracks::TrackPoint) -> f64| {
        array1(py, t.points.iter().map(f).collect())
    };
    out.set_item("speed_rpm", col(&|p| p.speed_rpm))?;
    out.set_item(
        "sensor",
        t.points
            .iter()
            .map(|p| p.sensor.clone())
            .collect::<Vec<_>>(),
    )?;
    out.set_item(
        "direction",
        t.points
            .iter()
            .map(|p| p.direction.name())
            .collect::<Vec<_>>(),
    )?;
    out.set_item(
        "order",
        t.points.iter().map(|p| p.order).collect::<Vec<_>>(),
    )?;
    out.set_item("amplitude_m", col(&|p| p.amplitude_m))?;
    out.set_item("phase_deg", col(&|p| p.phase_deg))?;
    out.set_item("std_m", col(&|p| p.std_m))?;
    out.set_item("change_m", col(&|p| p.change_m))?;
    let sensors = PyDict::new(py);
    for s in &t.sensors {
        sensors.set_item(&s.name, s.position_m)?;
    }
    out.set_item("sensors", sensors)?;
    out.set_item("source", &t.source)?;
    out.set_item("phase_convention", &t.phase_convention)?;
    Ok(out)
}

/// Order tracks of the periodic steady state over `speeds_rpm` by harmonic balance of the
/// rotor's breathing cracks (`rotorcrack orders`): `unbalance_kg_m` at the first disk at
/// `unbalance_phase_deg` from the keyphasor mark, `harmonics` kept, Rayleigh damping
/// `damping_ratio` (0: the model file's [damping]), gravity on or off. A dict of the tracks
/// file's columns (1X … HX at every disk and bearing, v and w; kX = amplitude_m ·
/// cos(k·φ + phase_deg)), plus sensors, warnings and newton_iterations; with `stability`,
/// also stability: per speed, speed_rpm, max_floquet_real_1_s and stable (Hill's method).
#[allow(clippy::too_many_arguments)]
pub fn orders<'py>(
    rotor: &rotorcrack::model::rotor::Rotor,
    py: Python<'py>,
    speeds_rpm: Vec<f64>,
    unbalance_kg_m: f64,
    unbalance_phase_deg: f64,
    harmonics: i64,
    damping_ratio: f64,
    gravity: bool,
    stability: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let speeds_rpm = finite_list("speeds_rpm", speeds_rpm)?;
    let mut options = HarmonicBalanceOptions::new(
        speeds_rpm.iter().map(|s| s * RAD_S_PER_RPM).collect(),
        finite("damping_ratio", damping_ratio)?,
    );
    options.harmonics = count("harmonics", harmonics)?;
    options.gravity = gravity;
    if stability {
        let defaults = rotorcrack::analysis::harmonic_balance::hill::HillOptions::default();
        options.stability = Some(rotorcrack::analysis::harmonic_balance::hill::HillOptions {
            harmonics: defaults.harmonics.min(options.harmonics),
            ..defaults
        });
    }
    let amount = finite("unbalance_kg_m", unbalance_kg_m)?;
    if amount != 0.0 {
        options.unbalance = vec![Unbalance {
            node: stations::reference_node(rotor),
            amount_kg_m: amount,
            phase_rad: finite("unbalance_phase_deg", unbalance_phase_deg)?.to_radians(),
        }];
    }
    let res = py
        .detach(|| harmonic_balance::run(rotor, &options))
        .or_raise()?;
    let tracks = res.tracks(rotor, &speeds_rpm);
    let out = tracks_dict(py, &tracks)?;
    if stability {
        let list = pyo3::types::PyList::empty(py);
        for f in &tracks.stability {
            let d = PyDict::new(py);
            d.set_item("speed_rpm", f.speed_rpm)?;
            d.set_item("max_floquet_real_1_s", f.max_floquet_real_1_s)?;
            d.set_item("stable", f.stable)?;
            list.append(d)?;
        }
        out.set_item("stability", list)?;
    }
    out.set_item("warnings", string_list(py, &res.warnings)?)?;
    out.set_item("newton_iterations", res.newton_iterations.clone())?;
    Ok(out)
}

/// Order tracking of signals (`rotorcrack track`): `time_s` and the shaft angle `angle_rad`
/// (unwrapped, 0 at the keyphasor mark) per sample, and `channels`, a dict of displacement
/// signals named `<sensor>_v_m` / `<sensor>_w_m` (the columns of `Rotor.simulate`; other keys,
/// whatever their values, are ignored). Windows of `revolutions` whole revolutions, orders 1 … `max_order`,
/// each vector linear across its window (`envelope="linear"`, reported at the window's centre)
/// or constant (`"constant"`: the plain DFT over whole revolutions). A dict of
/// the tracks file's columns, with a noise estimate std_m per vector.
#[pyfunction]
#[pyo3(signature = (time_s, angle_rad, channels, revolutions=4, max_order=5, envelope="linear"))]
pub fn track<'py>(
    py: Python<'py>,
    time_s: Vec<f64>,
    angle_rad: Vec<f64>,
    channels: Bound<'py, PyDict>,
    revolutions: i64,
    max_order: i64,
    envelope: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let time_s = finite_list("time_s", time_s)?;
    let mut chans: Vec<Channel> = Vec::new();
    for (key, value) in channels.iter() {
        let Ok(name) = key.extract::<String>() else {
            continue;
        };
        if let Some((sensor, direction)) = channel_of_column(&name) {
            let samples_m: Vec<f64> = value.extract().map_err(|_| {
                bad_argument(
                    &name,
                    "not numbers",
                    "a displacement channel is an array of floats",
                )
            })?;
            chans.push(Channel {
                sensor,
                direction,
                samples_m,
            });
        }
    }
    let options = TrackingOptions {
        revolutions: count("revolutions", revolutions)?,
        max_order: u32::try_from(max_order)
            .map_err(|_| bad_argument("max_order", max_order, "a whole number in 1..=64"))?,
        envelope: match envelope {
            "linear" => Envelope::Linear,
            "constant" => Envelope::Constant,
            other => {
                return Err(bad_argument(
                    "envelope",
                    other,
                    "expected \"linear\" or \"constant\"",
                ));
            }
        },
    };
    let tracks = py
        .detach(|| {
            rotorcrack::order_tracking::track(
                &time_s,
                &angle_rad,
                &chans,
                &options,
                Vec::new(),
                "order tracking (Python)",
            )
        })
        .or_raise()?;
    tracks_dict(py, &tracks)
}

/// Order tracks from Python: a dict of the tracks file's columns (as `track` and
/// `Rotor.orders` return; std_m and sensors optional) or a path to a tracks file (.json, .csv).
pub fn tracks_of(tracks: &Bound<'_, PyAny>) -> PyResult<OrderTracks> {
    use rotorcrack::analysis::order_tracks::{Direction, Sensor, TrackPoint};
    if let Ok(d) = tracks.cast::<PyDict>() {
        let column = |key: &str| -> PyResult<Bound<'_, PyAny>> {
            d.get_item(key)?.ok_or_else(|| {
                bad_argument("tracks", "a dict", &format!("the column {key} is missing"))
            })
        };
        let floats = |key: &str| -> PyResult<Vec<f64>> {
            column(key)?
                .extract::<Vec<f64>>()
                .map_err(|_| bad_argument("tracks", key, "must be a sequence of numbers"))
        };
        let speed_rpm = floats("speed_rpm")?;
        let n = speed_rpm.len();
        let sensor: Vec<String> = column("sensor")?
            .extract()
            .map_err(|_| bad_argument("tracks", "sensor", "must be a sequence of names"))?;
        let direction: Vec<String> = column("direction")?
            .extract()
            .map_err(|_| bad_argument("tracks", "direction", "must be a sequence of v or w"))?;
        let order: Vec<i64> = column("order")?
            .extract()
            .map_err(|_| bad_argument("tracks", "order", "must be a sequence of whole numbers"))?;
        let amplitude_m = floats("amplitude_m")?;
        let phase_deg = floats("phase_deg")?;
        let std_m = match d.get_item("std_m")? {
            Some(_) => floats("std_m")?,
            None => vec![0.0; n],
        };
        let change_m = match d.get_item("change_m")? {
            Some(_) => floats("change_m")?,
            None => vec![0.0; n],
        };
        let lengths = [
            sensor.len(),
            direction.len(),
            order.len(),
            amplitude_m.len(),
            phase_deg.len(),
            std_m.len(),
            change_m.len(),
        ];
        if lengths.iter().any(|&l| l != n) {
            return Err(bad_argument(
                "tracks",
                format!("{lengths:?}"),
                &format!("every column must have {n} entries, as speed_rpm has"),
            ));
        }
        let mut points = Vec::with_capacity(n);
        for i in 0..n {
            let dir = match direction[i].as_str() {
                "v" | "V" => Direction::V,
                "w" | "W" => Direction::W,
                other => {
                    return Err(bad_argument(
                        "tracks",
                        format!("direction[{i}] = {other}"),
                        "must be v or w",
                    ));
                }
            };
            let k = u32::try_from(order[i]).map_err(|_| {
                bad_argument(
                    "tracks",
                    format!("order[{i}] = {}", order[i]),
                    "must be ≥ 1",
                )
            })?;
            points.push(TrackPoint {
                speed_rpm: speed_rpm[i],
                sensor: sensor[i].clone(),
                direction: dir,
                order: k,
                amplitude_m: amplitude_m[i],
                phase_deg: phase_deg[i],
                std_m: std_m[i],
                change_m: change_m[i],
            });
        }
        let mut sensors = Vec::new();
        if let Some(s) = d.get_item("sensors")? {
            let s = s.cast::<PyDict>().map_err(|_| {
                bad_argument("tracks", "sensors", "must be a dict name → position_m")
            })?;
            for (name, position) in s.iter() {
                sensors.push(Sensor {
                    name: name.extract()?,
                    position_m: position.extract()?,
                });
            }
        }
        return OrderTracks::new("Python tracks", sensors, points)
            .validated("tracks")
            .or_raise();
    }
    if let Ok(path) = tracks.extract::<std::path::PathBuf>() {
        return OrderTracks::read(&path).or_raise();
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "tracks must be a dict of the tracks file's columns or a path, not {}",
        tracks.get_type().name()?
    )))
}
