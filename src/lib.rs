//! The `rotorlab` command line: launcher and analysis commands.
//!
//! `main.rs` only parses arguments; each command is a testable `run`
//! function here that takes its options and returns `anyhow::Result`.

pub mod bands;
pub mod commands;
pub mod fly;
pub mod history;
pub mod plot;
pub mod serve;
pub mod stability;
pub mod stats;
pub mod watch;
