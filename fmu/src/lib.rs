//! # rotorcrack-fmu
//!
//! The `rotorcrack` time-domain model ([`rotorcrack::analysis::transient`]) as an FMI 2.0 and an FMI 3.0
//! Co-Simulation FMU, from one library. Layers, from the master down:
//!
//! 1. [`ffi`]: the C entry points, two thin ABI layers ([`ffi::fmi2`]: `fmi2Instantiate`,
//!    `fmi2DoStep`, …; [`ffi::fmi3`]: `fmi3InstantiateCoSimulation`, `fmi3DoStep`, …) over what
//!    they share: pointer checks, the registry of live handles, `catch_unwind`, status codes,
//!    the master's logger. The only module of the project with `unsafe`.
//!    Every entry point passes through one wrapper that checks the call against [`calling_sequence`],
//!    the calling-sequence table, before it runs, and maps outcomes to statuses.
//! 2. [`instance`]: one instance in safe Rust: the FMI state machine (Instantiated →
//!    Initialization Mode → stepComplete ⇄ stepFailed → Terminated; Error, Fatal), parameters and inputs by value
//!    reference, the model built at the end of initialisation, `doStep`, FMU states.
//! 3. [`variables`]: the table of variables, the single source of value references, and the
//!    `modelDescription.xml` written from it (by `cargo xtask fmu`).
//!
//! A call flows `fmi2SetReal(c, vr, n, v)` → registry lookup → `Instance::set_real(vr, v)` →
//! the table's bounds → the parameter; at `fmi2ExitInitializationMode` the parameters become a
//! [`rotorcrack::model::rotor::Rotor`] and a [`rotorcrack::analysis::transient::Simulator`]; `fmi2DoStep(t, h)`
//! → `Simulator::advance(h, max_internal_step_s, …)`.

#![deny(unsafe_code)]

pub mod calling_sequence;
// the C ABI layers: the only place with `unsafe` (raw pointers from the master, exported symbols)
#[allow(unsafe_code)]
pub mod ffi;
pub mod instance;
pub mod model_description;
pub mod status;
pub mod variables;
