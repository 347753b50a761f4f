//! No build step. This script exists only so that the `[build-dependencies]` feature pins in
//! Cargo.toml apply: they make the test build and the FMU/Python build compile the
//! procedural macros' `syn` alike, so the crates built on those macros (faer through equator,
//! serde) are compiled once for both (docs/dependencies.md).
fn main() {
    println!("cargo::rerun-if-changed=build.rs");
}
