//! Transverse cracks: local flexibility from fracture mechanics ([`flexibility`]), the stiffness
//! of a cracked shaft element ([`element`]) and breathing laws ([`breathing`]).

pub mod breathing;
pub mod depth_orientation;
pub mod element;
pub mod flexibility;
pub mod orientation;
pub mod sif;
pub mod table;
