//! FMU states: everything a rollback restores, serialised for `fmi2SerializeFMUstate`.

use serde::{Deserialize, Serialize};

use rotorcrack::analysis::transient::State;

use crate::calling_sequence::Mode;
use crate::instance::Instance;
use crate::instance::inputs::Inputs;
use crate::instance::parameters::Parameters;
use crate::status::CallResult;

/// Everything a rollback restores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// The parameters the state belongs to (a state of another model is refused).
    pub parameters: Parameters,
    /// Mode at the time of the snapshot.
    pub mode: Mode,
    /// Communication time \[s\].
    pub time_s: f64,
    /// The Real inputs with their rates.
    pub inputs: Inputs,
    /// Integrator state.
    pub state: State,
}

impl Instance {
    /// `fmi2GetFMUstate` (in any state but Fatal; before initialisation the model is built
    /// from the parameters set so far).
    pub fn snapshot(&mut self) -> CallResult<Snapshot> {
        self.ensure_model()?;
        let m = self.model.as_ref().expect("built above");
        Ok(Snapshot {
            parameters: self.params.clone(),
            mode: self.mode,
            time_s: self.time_s,
            inputs: self.inputs,
            state: m.sim.state().clone(),
        })
    }

    /// `fmi2SetFMUstate` (in any state but Fatal): an FMU state is the whole state of the
    /// instance, its parameters included, so restoring one adopts them (rebuilding the model
    /// when they differ from the current ones).
    pub fn restore(&mut self, s: &Snapshot) -> CallResult {
        self.params = s.parameters.clone();
        self.ensure_model()?;
        let m = self.model.as_mut().expect("built above");
        if let Err(e) = m.sim.set_state(s.state.clone()) {
            return Err(self.fail(format!("restoring the FMU state: {e}")));
        }
        self.mode = s.mode;
        self.time_s = s.time_s;
        self.inputs = s.inputs;
        Ok(())
    }
}

impl Snapshot {
    /// Serialised form (JSON; floats round-trip exactly).
    pub fn to_bytes(&self) -> Vec<u8> {
        serde_json::to_vec(self).expect("plain data serialises")
    }

    /// Parse a serialised state.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        serde_json::from_slice(bytes).map_err(|e| format!("not a serialised RotorCrack state: {e}"))
    }
}
