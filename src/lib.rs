//! # rotorcrack
//!
//! Finite-element model of a rotor-bearing system whose shaft is functionally graded through
//! the radius and may carry transverse breathing cracks.
//!
//! Equation of motion (docs/physics.md §3, paper Eq. 9–10 with $G = -G_{paper}$):
//! $$M\ddot q + (C + \Omega G)\dot q + K q = 0,$$
//! with four DOFs per node in the order $(v, w, \beta, \Gamma)$: translations along Y and Z,
//! rotations about Y and Z. SI units throughout; spin $\Omega$ in rad/s about $+X$.
//!
//! Modules, by the physics they hold:
//! * [`material`]: temperature-dependent constituents (paper Eq. 1).
//! * [`section`]: graded circular sections and effective EI, ρA, κGA (Eqs. 2–3).
//! * [`element`]: Timoshenko shaft element, rigid disk, bearing.
//! * [`mesh`], [`rotor`]: node placement and assembly.
//! * [`modal`]: whirl frequencies, log decrements, whirl directions.
//! * [`campbell`]: speed sweeps, mode tracking, critical speeds, stability threshold.
//! * [`model`]: the TOML/JSON model file.
//! * [`memory`]: checks of user-driven allocations against the available memory.
//!
//! # References
//! * \[Gayen] D. Gayen, R. Tiwari, D. Chakraborty, *Thermo-mechanical analysis of a rotor-bearing
//!   system having a functionally graded shaft with transverse breathing cracks*.
//! * \[Nelson] H. D. Nelson, *A finite rotating shaft element using Timoshenko beam theory*,
//!   J. Mech. Des. 102 (1980) 793–803.
//! * \[NelsonMcVaugh] H. D. Nelson, J. M. McVaugh, *The dynamics of rotor-bearing systems using
//!   finite elements*, J. Eng. Ind. 98 (1976) 593–600.
//! * \[Cowper] G. R. Cowper, *The shear coefficient in Timoshenko's beam theory*, J. Appl. Mech. 33 (1966).
// Units are written in brackets, "[m]", "[rad/s]": text, not intra-doc links.
#![allow(rustdoc::broken_intra_doc_links)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod campbell;
pub mod crack;
pub mod damping;
pub mod element;
pub mod error;
pub mod identify;
pub mod linalg;
pub mod material;
pub mod memory;
pub mod mesh;
pub mod modal;
pub mod model;
pub mod paper;
pub mod plot;
pub mod quadrature;
pub mod rotor;
pub mod section;
pub mod signal;
pub mod sweep;
pub mod transient;
pub mod unbalance;

pub use error::{Error, Result};
