//! # rotorlab-wire
//!
//! What the three rotorlab processes (model, pilot station, visual bridge)
//! say to each other through iceoryx2 shared memory: `#[repr(C)]` payloads
//! that are copied into shared memory as they are ([`types`]), the service
//! names with their version and a per-run prefix ([`names`]), the one place
//! where services are opened with their buffer sizes ([`bus`]), and the
//! input log that lets any flight be replayed ([`input_log`]), and how a
//! consumer follows the frames ([`frames`]).

pub mod bus;
pub mod capture;
pub mod clock;
pub mod frames;
pub mod input_log;
pub mod names;
pub mod types;

pub use bus::{Bus, BusError};
pub use frames::FrameSequence;
pub use names::{NameError, ServiceNames, WIRE_VERSION};
pub use types::{CommandKind, Health, PilotInput, SimCommand, SimState};
