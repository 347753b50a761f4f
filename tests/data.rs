//! Reference values kept once, as JSON under `tests/data/`, read by the tests and quoted by the
//! docs from the same files.

use std::path::PathBuf;

/// The parsed file `tests/data/{name}`.
pub fn load(name: &str) -> serde_json::Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("reference data {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("reference data {}: {e}", path.display()))
}

/// A JSON number.
pub fn number(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}
