//! Linear-algebra building blocks that faer does not provide directly: balancing of a
//! non-symmetric matrix, banded factorisations, and Krylov eigen-solvers built on them.

pub mod balance;
pub mod banded;
pub mod complex_band;
pub mod cpu;
pub mod hessenberg;
pub mod krylov;
pub mod small_dense;
pub mod tridiagonal;
