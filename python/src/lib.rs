//! `rotorcrack._native`: the Python face of the rotorcrack library (pyo3), kept thin: each
//! function checks its Python arguments, calls one library analysis with the interpreter
//! released, and hands the result back as numpy arrays, lists and dicts. The package
//! `rotorcrack` (python/rotorcrack/) re-exports it and adds the Dask helpers.
//!
//! * `rotor`: the `Rotor` class (model file in, cracks added, pickled through its model text)
//!   and its analyses: `modal`, `campbell`, `unbalance`, `orders`, `simulate`.
//! * `studies`: the module-level functions over many models: `sweep` and `identify`.
//! * `running`: a running machine's order tracks: `Rotor.orders` (harmonic balance) and `track`.
//! * `convert`: errors to Python exceptions, argument checks, arrays and JSON out.

mod convert;
mod rotor;
mod running;
mod studies;

use pyo3::prelude::*;

/// The compiled core of the `rotorcrack` Python package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<rotor::Rotor>()?;
    m.add_function(wrap_pyfunction!(rotor::rotor_from_model_json, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(studies::identify, m)?)?;
    m.add_function(wrap_pyfunction!(running::track, m)?)?;
    m.add_function(wrap_pyfunction!(studies::identify_orders, m)?)?;
    m.add_function(wrap_pyfunction!(studies::time_modal_in_rust, m)?)?;
    m.add("MAX_DEPTH_RATIO", rotorcrack::crack::MAX_DEPTH_RATIO)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
