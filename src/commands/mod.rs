//! One module per command.

pub mod bench;
pub mod bench_fleet;
pub mod compare;
pub mod freq;
pub mod linearize;
pub mod reference_flight;
pub mod response;
pub mod rotor;
pub mod rotor_check;
pub mod rotor_drive;
pub mod rotor_instant;
pub mod rotor_map;
pub mod rotor_probe;
pub mod rotor_settled;
pub mod sim;
pub mod trim;
