//! Between Python and the library: errors become exceptions that carry the library's message,
//! arguments are checked with their Python names, results become numpy arrays and plain
//! Python objects.

use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use rotorcrack::Error;

/// The Python exception of a library error: bad input (a parameter out of range, a model or
/// measurement file that does not parse, a model the analysis cannot take) is a `ValueError`,
/// a file that cannot be read an `OSError`, a numerical failure a `RuntimeError`.
pub fn py_error(e: Error) -> PyErr {
    let message = e.to_string();
    match e {
        Error::Io { .. } => PyOSError::new_err(message),
        Error::Numerical { .. } | Error::Plot { .. } => PyRuntimeError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// `Result` of the library into `PyResult`.
pub trait OrRaise<T> {
    /// Raise the library's error as [`py_error`] says.
    fn or_raise(self) -> PyResult<T>;
}

impl<T> OrRaise<T> for rotorcrack::Result<T> {
    fn or_raise(self) -> PyResult<T> {
        self.map_err(py_error)
    }
}

/// A `ValueError` naming the argument: "invalid value for `name`: value (reason)", the library's
/// own wording.
pub fn bad_argument(name: &str, value: impl ToString, reason: &str) -> PyErr {
    py_error(Error::invalid(name, value, reason))
}

/// `value` must be finite.
pub fn finite(name: &str, value: f64) -> PyResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(bad_argument(name, value, "must be finite"))
    }
}

/// A speed in rpm: finite and ≥ 0.
pub fn speed_rpm(name: &str, value: f64) -> PyResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(bad_argument(
            name,
            value,
            "speed must be finite and >= 0 rpm",
        ))
    }
}

/// A list of numbers: non-empty and every entry finite.
pub fn finite_list(name: &str, values: Vec<f64>) -> PyResult<Vec<f64>> {
    if values.is_empty() {
        return Err(bad_argument(
            name,
            "an empty list",
            "give at least one value",
        ));
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(bad_argument(&format!("{name}[{i}]"), v, "must be finite"));
    }
    Ok(values)
}

/// A 1-D array of `values`.
pub fn array1<'py>(py: Python<'py>, values: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, values)
}

/// A 2-D array of `rows` (all of one length).
pub fn array2<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray2::from_vec2(py, rows).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// A 3-D array of shape `shape` from `values` in row-major order.
pub fn array3<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: [usize; 3],
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let a = numpy::ndarray::Array3::from_shape_vec(shape, values)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(numpy::IntoPyArray::into_pyarray(a, py))
}

/// A JSON value as plain Python objects (dict, list, float, int, str, bool, None), through
/// Python's own `json` module so that every number reads back as the library wrote it.
pub fn json_to_python<'py>(
    py: Python<'py>,
    value: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A dict of named columns ([`rotorcrack::analysis::columns::Column`]) as 1-D arrays, in order.
pub fn columns_dict<'py>(
    py: Python<'py>,
    columns: Vec<rotorcrack::analysis::columns::Column>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for c in columns {
        out.set_item(c.name, array1(py, c.values))?;
    }
    Ok(out)
}

/// A list of strings.
pub fn string_list<'py>(py: Python<'py>, items: &[String]) -> PyResult<Bound<'py, PyList>> {
    PyList::new(py, items)
}

/// A count argument: a whole number ≥ 1 (a negative Python int is a ValueError, not an
/// OverflowError).
pub fn count(name: &str, value: i64) -> PyResult<usize> {
    if value >= 1 {
        Ok(value as usize)
    } else {
        Err(bad_argument(name, value, "must be at least 1"))
    }
}
