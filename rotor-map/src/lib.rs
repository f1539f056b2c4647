//! # rotor-map
//!
//! The thesis's closing recommendation: a precomputed "rotor map" that
//! stands in for the blade-element rotor in real-time flight. Built from
//! rotorlab's own blade-element rotor ([`build`]), stored in a versioned
//! file tied to its config ([`file`]), and flown through sim-core's
//! [`sim_core::RotorSurrogate`] interface ([`RotorMap`]). Design and
//! accuracy: docs/ROTOR_MAP.md.

// `!(x > 0.0)` is used on purpose: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod build;
pub mod error;
pub mod file;
pub mod grid;
pub mod layout;
pub mod map;
pub mod periodic;
pub mod qualification;
pub mod trim_line;

pub use build::{build, ConfigId};
pub use error::MapError;
pub use grid::{Axes, Resolution};
pub use map::{Header, RotorMap};
pub use qualification::Qualification;

use std::path::Path;
use std::sync::Arc;

/// Read the map at `map_path`, check it against the config at
/// `config_path`, and put it in `params` as the model's rotor.
pub fn install(
    params: &mut sim_core::Params,
    map_path: &Path,
    config_path: &Path,
) -> Result<Arc<RotorMap>, MapError> {
    let text = std::fs::read(config_path).map_err(|source| MapError::Io {
        path: config_path.to_path_buf(),
        what: "read",
        source,
    })?;
    let map = file::read(map_path)?;
    map.check_config(config_path, &file::sha256_hex(&text))?;
    if params.drivetrain != sim_core::Drivetrain::Governed {
        return Err(MapError::Unsupported(
            "a rotor map flies only with the governed drivetrain".into(),
        ));
    }
    let map = Arc::new(map);
    params.rotor_model = sim_core::Rotor::surrogate(params, map.clone());
    Ok(map)
}
