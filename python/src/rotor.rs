//! `rotorcrack.Rotor`: a validated model and its analyses at one machine.

use std::path::PathBuf;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use rotorcrack::analysis::campbell::{self, CampbellOptions};
use rotorcrack::analysis::modal::{self, ModalOptions, Solver, frequency_parameter};
use rotorcrack::analysis::stations;
use rotorcrack::analysis::transient::{
    self, InitialState, SimulationOptions, TransientOptions, sensors,
};
use rotorcrack::analysis::unbalance::{self, Unbalance, UnbalanceOptions};
use rotorcrack::model::file::{CrackSpec, ModelFile};
use rotorcrack::model::load::DEFAULT_MODEL_LABEL;
use rotorcrack::units::RAD_S_PER_RPM;

use crate::convert::*;

/// A rotor-bearing model, validated and assembled. Build one with `Rotor.default()` (the
/// embedded paper rotor), `Rotor.from_file(path)` (a TOML/JSON model file or a ROSS saved
/// rotor), `Rotor.from_toml(text)` or `Rotor.from_json(text)`. A Rotor is immutable:
/// `with_crack` returns a new one. It pickles through its model text, so it can travel to
/// other processes and machines.
#[pyclass(frozen, module = "rotorcrack", name = "Rotor")]
pub struct Rotor {
    model: ModelFile,
    built: rotorcrack::model::rotor::Rotor,
    label: String,
}

impl Rotor {
    fn new(model: ModelFile, label: String) -> PyResult<Self> {
        let built = model.build().or_raise()?;
        Ok(Self {
            model,
            built,
            label,
        })
    }

    /// The assembled rotor.
    pub fn built(&self) -> &rotorcrack::model::rotor::Rotor {
        &self.built
    }

    /// The model file it was built from.
    pub fn model(&self) -> &ModelFile {
        &self.model
    }

    /// Where the model came from (a path, "embedded default …", "TOML text").
    pub fn label(&self) -> &str {
        &self.label
    }

    fn model_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.model)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }
}

/// Rebuild a pickled Rotor from its model JSON and label (what `Rotor.__reduce__` ships).
#[pyfunction]
pub fn rotor_from_model_json(text: &str, label: String) -> PyResult<Rotor> {
    Rotor::new(ModelFile::from_json(text).or_raise()?, label)
}

fn solver(name: &str) -> PyResult<Solver> {
    match name {
        "krylov" => Ok(Solver::Krylov),
        "dense" => Ok(Solver::Dense),
        other => Err(bad_argument(
            "solver",
            other,
            "expected \"krylov\" or \"dense\"",
        )),
    }
}

#[pymethods]
impl Rotor {
    /// The embedded default: the paper's §4.4 rotor (SS/ZrO2 shaft, k = 5, ΔT = 0 K).
    #[staticmethod]
    fn default() -> PyResult<Self> {
        Self::new(ModelFile::default_model(), DEFAULT_MODEL_LABEL.into())
    }

    /// A model file (.toml or .json by the extension) or a ROSS saved rotor.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let model = ModelFile::from_path(&path).or_raise()?;
        Self::new(model, path.display().to_string())
    }

    /// A model file's text in TOML (or a ROSS saved rotor in TOML).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Self::new(ModelFile::from_toml(text).or_raise()?, "TOML text".into())
    }

    /// A model file's text in JSON (or a ROSS saved rotor in JSON).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        Self::new(ModelFile::from_json(text).or_raise()?, "JSON text".into())
    }

    /// The model as JSON text (reads back with `Rotor.from_json` to the same rotor).
    fn to_json(&self) -> PyResult<String> {
        self.model_json()
    }

    /// Pickle support: the model text travels, the assembly is redone where it lands.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py
            .import("rotorcrack._native")?
            .getattr("rotor_from_model_json")?;
        let args = PyTuple::new(
            py,
            [
                self.model_json()?.into_pyobject(py)?.into_any(),
                self.label.clone().into_pyobject(py)?.into_any(),
            ],
        )?;
        PyTuple::new(py, [rebuild, args.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Rotor({}: L = {} m, {} nodes, {} free DOFs, {} disk(s), {} bearing(s), {} crack(s))",
            self.label,
            self.built.definition.length_m,
            self.built.node_count(),
            self.built.dof_count(),
            self.built.disk_nodes.len(),
            self.built.bearing_nodes.len(),
            self.built.cracks.len()
        )
    }

    /// Where the model came from.
    #[getter(label)]
    fn label_py(&self) -> String {
        self.label.clone()
    }

    /// Shaft length [m].
    #[getter]
    fn length_m(&self) -> f64 {
        self.built.definition.length_m
    }

    /// Mesh node positions from the left end [m].
    #[getter]
    fn nodes_m<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, self.built.nodes_m.clone())
    }

    /// Free degrees of freedom of the assembled model.
    #[getter]
    fn dof_count(&self) -> usize {
        self.built.dof_count()
    }

    /// The named stations: (name, mesh node) for the disks (or midspan) and the bearings, the
    /// names the outputs use.
    #[getter]
    fn stations(&self) -> Vec<(String, usize)> {
        stations::named(&self.built)
            .into_iter()
            .map(|s| (s.name, s.node))
            .collect()
    }

    /// The model's cracks: dicts of position (fraction of L), depth_ratio, orientation_deg.
    #[getter]
    fn cracks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let length = self.built.definition.length_m;
        let out = PyList::empty(py);
        for c in &self.built.definition.cracks {
            let d = PyDict::new(py);
            d.set_item("position", c.position_m / length)?;
            d.set_item("depth_ratio", c.depth_ratio)?;
            d.set_item("orientation_deg", c.orientation_rad.to_degrees())?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// A new Rotor with one more crack: at `position` (a fraction of the length, in (0, 1)) or
    /// `position_m` [m], of depth α/R `depth_ratio` in [0, 0.95], at `orientation_deg` (the
    /// paper's θ: 180 fully open, 0 closed by the static load).
    #[pyo3(signature = (position=None, depth_ratio=None, orientation_deg=180.0, *, position_m=None))]
    fn with_crack(
        &self,
        position: Option<f64>,
        depth_ratio: Option<f64>,
        orientation_deg: f64,
        position_m: Option<f64>,
    ) -> PyResult<Self> {
        let depth_ratio =
            depth_ratio.ok_or_else(|| PyTypeError::new_err("with_crack() needs depth_ratio"))?;
        if position.is_some() == position_m.is_some() {
            return Err(PyTypeError::new_err(
                "with_crack() needs exactly one of position (fraction of L) and position_m",
            ));
        }
        // the values are checked by the library as the model is built: the same checks and
        // messages as a crack in a model file (`crack[i].depth_ratio`, …)
        let mut model = self.model.clone();
        model.cracks.push(CrackSpec {
            position,
            position_m,
            depth_ratio,
            orientation_deg,
        });
        Self::new(model, self.label.clone())
    }

    /// Modes at one spin speed: a dict of arrays over the modes, lowest first: frequency_hz,
    /// frequency_rad_s, log_dec, damping_ratio, whirl_index, frequency_parameter; lists whirl
    /// ("forward", "backward", "none"), plane ("V", "H", "inclined" or None) and
    /// polarisation_deg (None for whirling modes); rigid_body_modes, warnings.
    #[pyo3(signature = (speed_rpm=0.0, modes=8, solver="krylov"))]
    fn modal<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: f64,
        modes: i64,
        solver: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let options = ModalOptions {
            speed_rad_s: crate::convert::speed_rpm("speed_rpm", speed_rpm)? * RAD_S_PER_RPM,
            modes: count("modes", modes)?,
            solver: self::solver(solver)?,
        };
        let rotor = &self.built;
        let (res, params) = py
            .detach(|| {
                let res = modal::run(rotor, &options)?;
                let params = res
                    .modes
                    .iter()
                    .map(|m| frequency_parameter(rotor, m.frequency_rad_s))
                    .collect::<rotorcrack::Result<Vec<f64>>>()?;
                Ok((res, params))
            })
            .or_raise()?;
        let m = &res.modes;
        let column = |f: &dyn Fn(&modal::Mode) -> f64| array1(py, m.iter().map(f).collect());
        let out = PyDict::new(py);
        out.set_item("speed_rpm", speed_rpm)?;
        out.set_item("frequency_hz", column(&|m| m.frequency_hz))?;
        out.set_item("frequency_rad_s", column(&|m| m.frequency_rad_s))?;
        out.set_item("log_dec", column(&|m| m.log_dec))?;
        out.set_item("damping_ratio", column(&|m| m.damping_ratio))?;
        out.set_item("whirl_index", column(&|m| m.whirl_index))?;
        out.set_item("frequency_parameter", array1(py, params))?;
        let names = |v: serde_json::Value| v.as_str().map(str::to_string);
        let whirl: Vec<Option<String>> = m
            .iter()
            .map(|m| names(serde_json::json!(m.whirl)))
            .collect();
        let plane: Vec<Option<String>> = m
            .iter()
            .map(|m| names(serde_json::json!(m.plane)))
            .collect();
        out.set_item("whirl", whirl)?;
        out.set_item("plane", plane)?;
        out.set_item(
            "polarisation_deg",
            m.iter().map(|m| m.polarisation_deg).collect::<Vec<_>>(),
        )?;
        out.set_item("rigid_body_modes", res.rigid_body_modes)?;
        out.set_item("warnings", string_list(py, &res.warnings)?)?;
        Ok(out)
    }

    /// Modes tracked over `speeds_rpm` (strictly increasing, ≥ 0): a dict with speeds_rpm and
    /// the 2-D arrays [speed, mode] frequency_hz, log_dec, whirl_index, tracking_mac; whirl as
    /// a list over speeds of lists over modes; critical_speeds_rpm (1X crossings of modes that
    /// are not backward); crossings (dicts of speed_rpm, mode from 1, order, whirl) with every
    /// order of `orders`; stability_threshold_rpm (None: stable throughout); warnings.
    #[pyo3(signature = (speeds_rpm, modes=8, orders=vec![1.0], solver="krylov"))]
    fn campbell<'py>(
        &self,
        py: Python<'py>,
        speeds_rpm: Vec<f64>,
        modes: i64,
        orders: Vec<f64>,
        solver: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let speeds_rpm = finite_list("speeds_rpm", speeds_rpm)?;
        let options = CampbellOptions {
            speeds_rad_s: speeds_rpm.iter().map(|s| s * RAD_S_PER_RPM).collect(),
            modes: count("modes", modes)?,
            orders: finite_list("orders", orders)?,
            solver: self::solver(solver)?,
        };
        let rotor = &self.built;
        let res = py.detach(|| campbell::run(rotor, &options)).or_raise()?;
        let to_rpm = |w: f64| w / RAD_S_PER_RPM;
        let speeds = res.speeds_rad_s.len();
        let table = |f: &dyn Fn(&campbell::TrackedMode, usize) -> f64| -> Vec<Vec<f64>> {
            (0..speeds)
                .map(|s| res.modes.iter().map(|m| f(m, s)).collect())
                .collect()
        };
        let out = PyDict::new(py);
        out.set_item("speeds_rpm", array1(py, speeds_rpm))?;
        out.set_item(
            "frequency_hz",
            array2(
                py,
                &table(&|m, s| m.frequency_rad_s[s] / std::f64::consts::TAU),
            )?,
        )?;
        out.set_item("log_dec", array2(py, &table(&|m, s| m.log_dec[s]))?)?;
        out.set_item("whirl_index", array2(py, &table(&|m, s| m.whirl_index[s]))?)?;
        out.set_item(
            "tracking_mac",
            array2(py, &table(&|m, s| m.tracking_mac[s]))?,
        )?;
        let whirl: Vec<Vec<String>> = (0..speeds)
            .map(|s| {
                res.modes
                    .iter()
                    .map(|m| format!("{:?}", m.whirl[s]).to_lowercase())
                    .collect()
            })
            .collect();
        out.set_item("whirl", whirl)?;
        out.set_item(
            "critical_speeds_rpm",
            array1(
                py,
                res.critical_speeds_rad_s()
                    .into_iter()
                    .map(to_rpm)
                    .collect(),
            ),
        )?;
        let crossings = PyList::empty(py);
        for c in &res.crossings {
            let d = PyDict::new(py);
            d.set_item("speed_rpm", to_rpm(c.speed_rad_s))?;
            d.set_item("mode", c.mode + 1)?;
            d.set_item("order", c.order)?;
            d.set_item("whirl", format!("{:?}", c.whirl).to_lowercase())?;
            crossings.append(d)?;
        }
        out.set_item("crossings", crossings)?;
        out.set_item(
            "stability_threshold_rpm",
            res.stability_threshold_rad_s.map(to_rpm),
        )?;
        out.set_item("unstable_at_start", res.unstable_at_start)?;
        out.set_item("warnings", string_list(py, &res.warnings)?)?;
        Ok(out)
    }

    /// Order tracks of the periodic steady state over `speeds_rpm` by harmonic balance of the
    /// rotor's breathing cracks (`rotorcrack orders`): `unbalance_kg_m` at the first disk at
    /// `unbalance_phase_deg` from the keyphasor mark, `harmonics` kept, Rayleigh damping
    /// `damping_ratio` (0: the model file's [damping]), gravity on or off. A dict of the tracks
    /// file's columns (speed_rpm, sensor, direction, order, amplitude_m, phase_deg, std_m: 1X …
    /// HX at every disk and bearing, v and w; kX = amplitude_m · cos(k·φ + phase_deg)), plus
    /// sensors (name → position_m), warnings and newton_iterations. With `stability=True` the
    /// stability of the periodic solution is judged at every speed by Hill's method: a list
    /// `stability` of {speed_rpm, max_floquet_real_1_s, stable}.
    #[pyo3(signature = (speeds_rpm, unbalance_kg_m=1e-4, unbalance_phase_deg=0.0, harmonics=5, damping_ratio=0.0, gravity=true, stability=false))]
    #[allow(clippy::too_many_arguments)]
    fn orders<'py>(
        &self,
        py: Python<'py>,
        speeds_rpm: Vec<f64>,
        unbalance_kg_m: f64,
        unbalance_phase_deg: f64,
        harmonics: i64,
        damping_ratio: f64,
        gravity: bool,
        stability: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        crate::running::orders(
            &self.built,
            py,
            speeds_rpm,
            unbalance_kg_m,
            unbalance_phase_deg,
            harmonics,
            damping_ratio,
            gravity,
            stability,
        )
    }

    /// Steady unbalance response over `speeds_rpm` (default 500 to 15 000 rpm, 146 speeds):
    /// `unbalance_kg_m` (m·e) at the first disk, or at disk `unbalance_disk` (from 1), with
    /// Rayleigh damping `damping_ratio` and extra stations at the mesh nodes `at_nodes`. A dict
    /// of arrays over the speeds: speed_rpm and, per station s, s_v_amplitude_m,
    /// s_v_phase_deg, s_w_amplitude_m, s_w_phase_deg (bearings also s_force_v_amplitude_n,
    /// s_force_w_amplitude_n), the columns of `rotorcrack unbalance --csv`; plus stations and
    /// warnings.
    #[pyo3(signature = (speeds_rpm=None, unbalance_kg_m=1e-4, unbalance_disk=None, damping_ratio=0.0, at_nodes=vec![]))]
    fn unbalance<'py>(
        &self,
        py: Python<'py>,
        speeds_rpm: Option<Vec<f64>>,
        unbalance_kg_m: f64,
        unbalance_disk: Option<i64>,
        damping_ratio: f64,
        at_nodes: Vec<i64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let speeds_rpm = match speeds_rpm {
            Some(s) => finite_list("speeds_rpm", s)?,
            None => rotorcrack::analysis::grid::UNBALANCE_SPEEDS_RPM.points(),
        };
        let rotor = &self.built;
        let mut options = UnbalanceOptions::at_reference_node(
            rotor,
            speeds_rpm.iter().map(|s| s * RAD_S_PER_RPM).collect(),
            finite("unbalance_kg_m", unbalance_kg_m)?,
            finite("damping_ratio", damping_ratio)?,
        );
        if let Some(k) = unbalance_disk {
            let node = usize::try_from(k)
                .ok()
                .and_then(|k| k.checked_sub(1))
                .and_then(|i| rotor.disk_nodes.get(i));
            options.unbalance[0].node = *node.ok_or_else(|| {
                bad_argument(
                    "unbalance_disk",
                    k,
                    &format!(
                        "the model has {} disk(s), numbered from 1",
                        rotor.disk_nodes.len()
                    ),
                )
            })?;
        }
        options.extra_nodes = at_nodes
            .iter()
            .map(|&n| {
                usize::try_from(n).map_err(|_| bad_argument("at_nodes", n, "nodes count from 0"))
            })
            .collect::<PyResult<_>>()?;
        let res = py.detach(|| unbalance::run(rotor, &options)).or_raise()?;
        let out = columns_dict(py, res.columns(&speeds_rpm))?;
        let names: Vec<String> = res.stations.iter().map(|s| s.name.clone()).collect();
        out.set_item("stations", names)?;
        out.set_item("warnings", string_list(py, &res.warnings)?)?;
        Ok(out)
    }

    /// Time response (Newmark average acceleration, breathing cracks, gravity along −Y) at
    /// `speed_rpm` or over a linear `ramp_rpm=(start, stop)`; with `tap=True`, a tap test (a
    /// half-sine hammer blow of `tap_impulse_n_s` over `tap_duration_s` at `tap_position`, a
    /// fraction of L, default the first disk; `tap_direction_deg` from +Y towards +Z), at rest
    /// unless a speed is given. Defaults as `rotorcrack simulate`: 1 s at 3000 rpm, step 1e-4 s,
    /// every step kept, 1e-4 kg m unbalance at the first disk; a tap: 4 s at rest, step 2e-5 s,
    /// every 10th kept, no unbalance. A dict of arrays over the samples with the columns of
    /// `rotorcrack simulate --csv` (time_s, speed_rad_s, angle_rad, disk1_v_m, …; `t_s` is
    /// time_s), plus method ("newmark" or "matrix-exponential") and step_s. `reduced_modes=N`
    /// integrates the Craig–Bampton model with N fixed-interface modes (as `simulate
    /// --reduced-modes N`; 0: the full model).
    #[pyo3(signature = (
        duration_s=None, speed_rpm=None, *, ramp_rpm=None, step_s=None, unbalance_kg_m=None,
        damping_ratio=0.0, gravity=true, sample_every=None, tap=false, tap_position=None,
        tap_impulse_n_s=0.1, tap_duration_s=1e-3, tap_direction_deg=45.0, reduced_modes=0
    ))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        duration_s: Option<f64>,
        speed_rpm: Option<f64>,
        ramp_rpm: Option<(f64, f64)>,
        step_s: Option<f64>,
        unbalance_kg_m: Option<f64>,
        damping_ratio: f64,
        gravity: bool,
        sample_every: Option<i64>,
        tap: bool,
        tap_position: Option<f64>,
        tap_impulse_n_s: f64,
        tap_duration_s: f64,
        tap_direction_deg: f64,
        reduced_modes: i64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let reduced_modes = if reduced_modes == 0 {
            0
        } else {
            count("reduced_modes", reduced_modes)?
        };
        let defaults = transient::simulation::RunDefaults::of(tap);
        let duration_s = duration_s.unwrap_or(defaults.duration_s);
        let step_s = step_s.unwrap_or(defaults.step_s);
        let sample_every = match sample_every {
            Some(n) => count("sample_every", n)?,
            None => defaults.sample_every,
        };
        let unbalance_kg_m = unbalance_kg_m.unwrap_or(defaults.unbalance_kg_m);
        let (start_rpm, stop_rpm) = match (ramp_rpm, speed_rpm) {
            (Some(_), Some(_)) => {
                return Err(PyTypeError::new_err(
                    "simulate() takes speed_rpm or ramp_rpm, not both",
                ));
            }
            (Some((a, b)), None) => (
                crate::convert::speed_rpm("ramp_rpm[0]", a)?,
                crate::convert::speed_rpm("ramp_rpm[1]", b)?,
            ),
            (None, s) => {
                let rpm = s.unwrap_or(defaults.speed_rpm);
                let rpm = crate::convert::speed_rpm("speed_rpm", rpm)?;
                (rpm, rpm)
            }
        };
        let rotor = &self.built;
        let impulse = if tap {
            Some(
                transient::Impulse::tap(
                    rotor,
                    tap_position,
                    tap_impulse_n_s,
                    tap_duration_s,
                    tap_direction_deg,
                    duration_s,
                )
                .or_raise()?,
            )
        } else {
            None
        };
        let options = TransientOptions {
            simulation: SimulationOptions {
                gravity,
                unbalance: vec![Unbalance {
                    node: stations::reference_node(rotor),
                    amount_kg_m: unbalance_kg_m,
                    phase_rad: 0.0,
                }],
                damping_ratio: finite("damping_ratio", damping_ratio)?,
                initial: InitialState::Static,
                initial_speed_rad_s: start_rpm * RAD_S_PER_RPM,
                reduced_modes,
                ..Default::default()
            },
            final_speed_rad_s: stop_rpm * RAD_S_PER_RPM,
            duration_s,
            step_s,
            sample_every,
            impulse,
        };
        let run = py.detach(|| transient::run(rotor, &options)).or_raise()?;
        let out = columns_dict(py, sensors::columns(rotor, &run.samples))?;
        if let Some(time) = out.get_item("time_s")? {
            out.set_item("t_s", time)?;
        }
        out.set_item(
            "method",
            match run.method {
                transient::Propagation::Newmark => "newmark",
                transient::Propagation::MatrixExponential => "matrix-exponential",
            },
        )?;
        out.set_item("step_s", run.step_s)?;
        Ok(out)
    }
}
