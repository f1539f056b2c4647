//! One module per command.

pub mod bench;
pub mod sim;
pub mod trim;
