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
//! # Map of the crate
//! From the bottom up; a module uses only the ones above it in this list.
//!
//! **Numerics**
//! * [`linalg`]: band storage and assembly, banded LU, Krylov (Lanczos/Arnoldi) eigen-solvers,
//!   Hessenberg QR, balancing, complex band factorisation.
//! * [`quadrature`]: Gauss–Legendre and adaptive Gauss–Kronrod rules.
//! * [`memory`]: checks of user-driven allocations against the available memory.
//! * [`error`]: the one error type ([`Error`], [`Result`]); [`units`]: the rpm ↔ rad/s factor.
//!
//! **The model**
//! * [`material`]: temperature-dependent constituents (paper Eq. 1).
//! * [`section`]: graded circular sections, solid or tubes, and their effective EI, ρA, κGA (Eqs. 2–3).
//! * [`element`]: the Timoshenko shaft element, rigid disk, bearing.
//! * [`crack`]: crack-face flexibility (fracture mechanics), breathing law, cracked element,
//!   the fast compliance tables.
//! * [`model`]: the model tier in one folder: the model file and ROSS files, the one loader,
//!   the embedded default, the shaft's geometry and mesh, and the assembled
//!   [`model::rotor::Rotor`] with its band matrices on the free DOFs.
//!
//! **Analyses** ([`analysis`], each `run(&Rotor, &Options) -> Result<Output>`)
//! * [`analysis::modal`], [`analysis::campbell`], [`analysis::unbalance`],
//!   [`analysis::harmonic_balance`], [`analysis::transient`], [`analysis::sweep`],
//!   [`analysis::identify`], with [`analysis::order_tracks`],
//!   [`analysis::damping`] and [`analysis::stations`] shared by them.
//!
//! **Around the analyses**
//! * [`signal`]: spectra and resonance peaks of sampled signals; [`order_tracking`]: 1X … KX
//!   vectors of sampled signals against speed (computed order tracking).
//! * [`paper`]: the data behind the seed paper's figures and tables.
//! * `plot` (feature `plot`): static PNG/SVG pictures; `report` (feature `report`): interactive
//!   HTML pages with plotly.js embedded.
//!
//! Features: `plot` (plotters, an embedded font) and `cli` (the `rotorcrack` binary: clap,
//! indicatif, the FMI master; implies `plot`) are on by default; the FMU builds the library with
//! neither.
//!
//! # References
//! * \[Gayen] D. Gayen, R. Tiwari, D. Chakraborty, *Thermo-mechanical analysis of a rotor-bearing
//!   system having a functionally graded shaft with transverse breathing cracks*.
//! * \[Nelson] H. D. Nelson, *A finite rotating shaft element using Timoshenko beam theory*,
//!   J. Mech. Des. 102 (1980) 793–803.
//! * \[NelsonMcVaugh] H. D. Nelson, J. M. McVaugh, *The dynamics of rotor-bearing systems using
//!   finite elements*, J. Eng. Ind. 98 (1976) 593–600.
//! * \[Cowper] G. R. Cowper, *The shear coefficient in Timoshenko's beam theory*, J. Appl. Mech. 33 (1966).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

// numerics
pub mod error;
pub mod linalg;
pub mod memory;
pub mod physical_ranges;
pub mod quadrature;
pub mod units;

// the model
pub mod crack;
pub mod element;
pub mod material;
pub mod model;
pub mod section;

// analyses
pub mod analysis;

// around the analyses
pub mod order_tracking;
pub mod paper;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "report")]
pub mod report;
pub mod signal;

pub use error::{Error, Result};
