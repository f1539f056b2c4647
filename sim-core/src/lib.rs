//! # sim-core
//!
//! The nonlinear model of Prouty's Sample Helicopter as the 1993 McVaney
//! thesis built it in FLIGHTLAB: a 6-DOF body coupled in full to a rigid
//! four-blade rotor with flap and lag hinges, blade-element aerodynamics,
//! momentum inflow, fuselage and tail tables, a Bailey tail rotor and the
//! mechanical control system. A pure library: no IO beyond reading its
//! config, no clocks, no IPC.
//!
//! ```no_run
//! use sim_core::{Model, Stick};
//! let mut m = Model::from_config("configs/psh.toml").unwrap();
//! for _ in 0..240 {
//!     m.step(&Stick::default()).unwrap();
//! }
//! println!("pitch {:.2}°", m.euler().1.to_degrees());
//! ```

// Numeric kernels index several arrays with one loop variable; iterator
// chains would obscure the equations they mirror.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is used on purpose: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod airframe;
pub mod atmosphere;
pub mod config;
pub mod controls;
pub mod drive;
pub mod dynamics;
pub mod error;
pub mod fastmath;
pub mod flap_dynamics;
pub mod fuselage;
pub mod inflow;
pub mod inputs;
pub mod instant;
pub mod interference;
pub mod linear;
pub mod load_modes;
pub mod maneuver;
pub mod model;
pub mod off_table;
pub mod params;
pub mod quantity;
pub mod rotor;
pub mod rotor_model;
pub mod section;
pub mod settled_parts;
pub mod spectral;
pub mod stabilizer;
pub mod state;
pub mod surrogate;
pub mod table;
pub mod tail_rotor;
pub mod trim;
pub mod vec3;

pub use controls::{ControlInputs, Stick};
pub use dynamics::{BodyMode, Outputs};
pub use error::{ConfigError, StepError, TableError};
pub use model::{Model, Snapshot};
pub use off_table::{OffTable, OffTableTally};
pub use params::{Drivetrain, Params, Physics};
pub use rotor_model::{HubAnswer, HubLoads, HubQuery, Rotor, RotorSurrogate};
pub use state::StateVector;
