//! The model tier: what a rotor is, from the file a user writes to the assembled matrices.
//!
//! Rooms, in the order a model flows through them:
//! * [`file`](mod@file): rotorcrack's model file (TOML or JSON), one serde struct per table, validated and
//!   converted to a [`definition::RotorDefinition`];
//! * [`ross`]: ROSS saved rotors, read into the same file structs and written from them;
//! * [`load`]: the one loader that picks the format of a file or text, and the embedded default
//!   model (`paper_rotor.toml` beside this file, the paper's §4.4 rotor);
//! * [`definition`]: the rotor before meshing, in SI units with positions in metres;
//! * [`geometry`]: the shaft as segments (stepped, hollow, conical, layered) and the sections of
//!   each element; [`mesh`]: node placement;
//! * [`placed_crack`]: cracks put into their elements, with their compliance;
//! * [`rotor`]: the assembled rotor and its band matrices on the free DOFs.
//!
//! The formats point at the file structs and nothing points back: `load` sits above both.

pub mod definition;
pub mod file;
pub mod geometry;
pub mod load;
pub mod mesh;
pub mod placed_crack;
pub mod ross;
pub mod rotor;
