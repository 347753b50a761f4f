//! The model an instance builds from its parameters at the end of initialisation: the rotor
//! (model file, overrides, the FMU's cracks, external bearings), its simulator and probes.

use std::path::{Path, PathBuf};

use rotorcrack::analysis::stations::{self, Probe};
use rotorcrack::analysis::transient::{InitialState, SimulationOptions, Simulator};
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;

use crate::instance::parameters::Parameters;
use crate::status::{LogLine, Status};

/// Why a model could not be built: the library refused the rotor or the simulation, or the FMU
/// refused a parameter. Turned into the master's message in one place
/// (`Instance::ensure_model`), by its `Display`.
#[derive(Debug)]
pub enum BuildError {
    /// The library's error, as it explains itself.
    Library(rotorcrack::Error),
    /// A parameter the FMU cannot use, with the reason.
    Parameter(String),
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BuildError::Library(e) => write!(f, "{e}"),
            BuildError::Parameter(why) => f.write_str(why),
        }
    }
}

impl From<rotorcrack::Error> for BuildError {
    fn from(e: rotorcrack::Error) -> Self {
        BuildError::Library(e)
    }
}

impl From<String> for BuildError {
    fn from(why: String) -> Self {
        BuildError::Parameter(why)
    }
}

/// The model built at initialisation.
#[derive(Debug, Clone)]
pub(crate) struct Model {
    pub(crate) sim: Simulator,
    /// index in the rotor's crack list of the FMU's crack 1 and 2 (None: depth 0)
    pub(crate) crack_index: [Option<usize>; 2],
    /// the parameters it was built from
    pub(crate) built_from: Parameters,
    /// the effective gradient index and temperature rise (model file or override)
    pub(crate) material: (Option<f64>, Option<f64>),
    /// probes 1–4
    pub(crate) probes: [Probe; 4],
}

impl Model {
    /// Build the model of `p`; a relative `model_file` is taken in `resources`, the simulation
    /// starts at `speed_rad_s`, and the rotor's remarks go to `log`.
    pub fn build(
        p: &Parameters,
        resources: Option<&Path>,
        speed_rad_s: f64,
        log: &mut Vec<LogLine>,
    ) -> Result<Self, BuildError> {
        let mut file = if p.model_file.is_empty() {
            ModelFile::default_model()
        } else {
            let path = PathBuf::from(&p.model_file);
            // a relative name is a file of the FMU's resources/ and must stay inside it (an
            // absolute path is the user's explicit choice)
            if !path.is_absolute()
                && path.components().any(|c| {
                    !matches!(
                        c,
                        std::path::Component::Normal(_) | std::path::Component::CurDir
                    )
                })
            {
                return Err(BuildError::Parameter(format!(
                    "model_file {:?}: a relative name must name a file inside the FMU's \
                     resources/ folder (no \"..\"); give an absolute path for a file elsewhere",
                    p.model_file
                )));
            }
            let path = match (resources, path.is_absolute()) {
                (Some(dir), false) => dir.join(path),
                _ => path,
            };
            ModelFile::from_path(&path)
                .map_err(|e| BuildError::Parameter(format!("model_file: {e}")))?
        };
        if let Some(k) = p.gradient_index {
            file.material.gradient_index = Some(k);
        }
        if let Some(t) = p.temperature_rise_k {
            file.material.temperature_rise_k = Some(t);
        }
        let material = (
            file.material.gradient_index,
            file.material.temperature_rise_k,
        );
        let mut def = file.definition()?;
        let mut crack_index = [None, None];
        for (i, c) in p.cracks.iter().enumerate() {
            if c.depth_ratio > 0.0 {
                crack_index[i] = Some(def.cracks.len());
                def.cracks.push(CrackDefinition {
                    position_m: c.position * def.length_m,
                    depth_ratio: c.depth_ratio,
                    orientation_rad: c.orientation_deg.to_radians(),
                });
            }
        }
        let bearings_in_model = def.bearings.len();
        for (i, external) in p.external_bearings.iter().enumerate() {
            if *external && i >= bearings_in_model {
                return Err(BuildError::Parameter(format!(
                    "bearing{}.external: the model has {bearings_in_model} bearing(s)",
                    i + 1
                )));
            }
        }
        let any_external = p.external_bearings.iter().any(|e| *e);
        // the static start is the equilibrium on the model's own bearings
        let supported = any_external.then(|| def.clone());
        for (i, external) in p.external_bearings.iter().enumerate() {
            if *external {
                def.bearings[i].1 = Bearing::constant(BearingCoefficients::default());
            }
        }
        let rotor = Rotor::new(def)?;
        let node = stations::reference_node(&rotor);
        let probes = probes(&rotor, &p.probe_positions)?;
        let options = SimulationOptions {
            gravity: p.gravity,
            unbalance: vec![Unbalance {
                node,
                amount_kg_m: p.unbalance_kg_m,
                phase_rad: 0.0,
            }],
            damping_ratio: p.damping_ratio,
            initial: if p.start_at_rest {
                InitialState::Rest
            } else {
                InitialState::Static
            },
            initial_speed_rad_s: speed_rad_s,
            reduced_modes: p.reduced_modes,
            // a reduced model keeps the nodes the probes read physical, so that their readings
            // stay exact: a probe on a node needs that node only, one inside an element both
            kept_nodes: probes.iter().flat_map(|probe| probe.nodes()).collect(),
        };
        let sim = match supported {
            None => Simulator::new(&rotor, options)?,
            Some(own) => {
                let own = Rotor::new(own)?;
                let start = Simulator::new(&own, options.clone())?.state().clone();
                let mut sim = Simulator::new(
                    &rotor,
                    SimulationOptions {
                        initial: InitialState::Rest,
                        ..options
                    },
                )?;
                sim.set_state(start)?;
                sim.recompute_acceleration()?;
                sim
            }
        };
        for w in &rotor.warnings {
            log.push((Status::Warning, "logStatusWarning", w.clone()));
        }
        if rotor.bearing_nodes.len() < 2 {
            log.push((
                Status::Warning,
                "logStatusWarning",
                format!(
                    "the model has {} bearing(s): the outputs of the missing ones stay 0",
                    rotor.bearing_nodes.len()
                ),
            ));
        }
        Ok(Self {
            sim,
            crack_index,
            built_from: p.clone(),
            material,
            probes,
        })
    }
}

/// The probes of `positions` (fractions of the length; −1: the default place).
fn probes(rotor: &Rotor, positions: &[f64; 4]) -> Result<[Probe; 4], String> {
    let x = |n: usize| rotor.nodes_m[n];
    let midspan = 0.5 * rotor.definition.length_m;
    let mut out = Vec::with_capacity(4);
    for (k, &p) in positions.iter().enumerate() {
        let at_m = if p == crate::variables::PROBE_DEFAULT {
            if k == 0 {
                x(stations::reference_node(rotor))
            } else {
                rotor.bearing_nodes.get(k - 1).map_or(midspan, |&n| x(n))
            }
        } else {
            p * rotor.definition.length_m
        };
        out.push(Probe::at(rotor, at_m).map_err(|e| format!("probe{}.position: {e}", k + 1))?);
    }
    out.try_into().map_err(|_| "four probes".to_string())
}
