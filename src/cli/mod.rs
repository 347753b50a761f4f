//! The commands of the `rotorcrack` binary, one file each; `common` holds what they share.

pub mod bench;
pub mod campbell;
pub mod common;
pub mod cosim;
pub mod identify;
pub mod lfc;
pub mod material;
pub mod modal;
pub mod simulate;
pub mod spectrum;
pub mod sweep;
pub mod unbalance;
