//! The integration tests of rotorcrack, as one crate (one binary to link against faer, instead
//! of one per file). Each module holds the tests of one claim, named after it; `common` builds
//! the small rotors several of them share, and `data` reads the reference values of
//! `tests/data/` (the paper's tables, closed forms), which the docs quote from the same files.
//!
//! Run one group with a filter: `cargo test --release --test suite campbell_`.

mod common;
mod data;
mod fuzz_faces;

mod campbell_analytic;
mod campbell_continuation;
mod cli;
mod crack_position_smoothness;
mod crack_properties;
mod documented_flags;
mod harmonic_balance;
mod harmonic_balance_sensitivity;
mod hill_stability;
mod identify_cracks;
mod identify_damage_map;
mod identify_lm_errors;
mod identify_one_crack;
mod identify_orders;
mod modal_beam_closed_form;
mod modal_rotating_analytic;
mod modal_solvers_agree;
mod model_file;
mod order_tracking;
mod paper_gayen_cracks;
mod paper_gayen_tables;
mod physical_ranges;
mod probes_anywhere;
mod random_rotors;
mod report_in_browser;
mod ross_import;
mod shaft_segments;
mod solver_bounds;
mod spectrum_free_decay;
mod sweep_crack_map;
mod tap_test_identify;
mod transient_input_timing;
mod transient_newmark;
mod transient_ramp_reuse;
mod transient_reduced;
mod transient_spinup_conservation;
mod transient_torque_drive;
mod unbalance_rigid_rotor;
