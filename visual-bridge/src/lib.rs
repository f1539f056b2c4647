//! # visual-bridge
//!
//! The third program of the thesis's design: it follows the model over
//! iceoryx2 (waking on events, never polling in a busy loop), draws and
//! records the flight in Rerun ([`scene`]) and publishes it on Zenoh
//! ([`zenoh_link`], payloads in [`telemetry`] and docs/TELEMETRY.md). The
//! model never waits for it: a slow or dead bridge drops frames, counted.

pub mod bridge;
pub mod scene;
pub mod telemetry;
pub mod zenoh_link;

pub use bridge::{run, BridgeArgs, BridgeSummary};

/// The Rerun version recordings are written with; open them with the
/// viewer of the same version (`pip install rerun-sdk==<this>`).
pub const RERUN_VERSION: &str = "0.36.3";
