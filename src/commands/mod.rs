//! One module per command.

pub mod bench;
pub mod freq;
pub mod linearize;
pub mod response;
pub mod sim;
pub mod trim;
