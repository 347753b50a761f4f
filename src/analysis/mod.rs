//! The analyses of a built [`Rotor`](crate::model::rotor::Rotor), one module each, all of the same
//! shape: an options struct validated by the library and
//! `run(&Rotor, &Options) -> Result<Output>`.
//!
//! | module | what it computes | entry point |
//! |---|---|---|
//! | [`modal`] | damped whirl frequencies, log decrements, whirl directions, shapes at one speed | [`modal::run`] |
//! | [`campbell`] | modes tracked over a speed grid, critical speeds, stability threshold | [`campbell::run`] |
//! | [`unbalance`] | steady (harmonic) unbalance response over a speed grid | [`unbalance::run`] |
//! | [`harmonic_balance`] | periodic steady state with breathing cracks: 1X, 2X, 3X order vectors over a speed grid | [`harmonic_balance::run`] |
//! | [`transient`] | time response: breathing cracks, gravity, unbalance, speed ramps; ring-down | [`transient::run`] |
//! | [`sweep`] | crack maps: frequency ratios over crack position × depth × orientation × temperature | [`sweep::run`] |
//! | [`identify`] | cracks (and a temperature rise) fitted to measured frequencies; a crack and the unbalance fitted to order tracks | [`identify::run`], [`identify::orders::run`] |
//!
//! Shared here: [`Progress`] (the one progress callback of the long analyses), [`stations`]
//! (which node stands for "the disk" when an analysis needs a default), [`grid`] (evenly spaced
//! grids and the default speed grids), [`columns`] (results as
//! named columns: the CSV files and the Python package's arrays), [`damping`]
//! (structural Rayleigh damping fitted with [`modal`], or the model file's, used by the forced
//! analyses) and [`order_tracks`] (the order-tracks file of `orders`, `track` and
//! `identify --orders`).
//!
//! Layering: `modal` and `damping` use only the model below them; `campbell`, `unbalance`,
//! `transient` use `modal`/`damping`; `harmonic_balance` uses `unbalance`'s loads and the
//! time core's breathing update (one crack model for both); `sweep` and `identify` use `modal` (and `identify` the
//! sweep's temperature helper). No module here is used by the model.

pub mod campbell;
pub mod columns;
pub mod damping;
pub mod grid;
pub mod harmonic_balance;
pub mod identify;
pub mod modal;
pub mod order_tracks;
pub mod stations;
pub mod sweep;
pub mod transient;
pub mod unbalance;

/// Progress of a long analysis, called from any thread: `(done, planned)` units of work (grid
/// points of a sweep, local fits of an identification). Pass [`no_progress`] to ignore it.
pub type Progress<'p> = &'p (dyn Fn(usize, usize) + Sync);

/// A [`Progress`] that does nothing.
pub fn no_progress(_done: usize, _planned: usize) {}
