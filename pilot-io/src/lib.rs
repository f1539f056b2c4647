//! # pilot-io
//!
//! The pilot station: it answers every SimState frame with a PilotInput
//! stamped with that frame. Where the stick comes from is a
//! [`source::StickSource`]: a scripted maneuver, a replayed input log, a
//! held stick (also the fault-injection tool), or a joystick through gilrs
//! (cargo feature `joystick`). The mapping from joystick axes to inches is
//! pure and tested without a device ([`joystick::mapping`]).

pub mod joystick;
pub mod source;
pub mod station;

pub use source::{SourceError, StickSource};
pub use station::{check, run, StationArgs, StationSummary};
