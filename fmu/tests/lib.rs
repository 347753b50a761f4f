//! The FMU's Rust tests, as one crate (one binary to link): the C entry points called directly
//! (the FMU's crate is also an rlib). The Python tests beside them drive the packaged FMUs
//! through fmpy.

mod calling_sequence;
mod documented_variables;
mod fmi3_calling_sequence;
mod model_file_fuzz;
