//! Typed errors of the rotor map: every refusal names the file and why.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum MapError {
    #[error("rotor-map resolution `{given}`: {why}")]
    Resolution { given: String, why: String },
    #[error("cannot build a rotor map for this vehicle: {0}")]
    Unsupported(String),
    #[error("the blade-element rotor diverged while building node {node} (μ {mu:.3}, μz {mu_z:.3}, θ0 {collective_deg:.2}°, B1s {cyclic_deg:.2}°): {reason}")]
    BuildDiverged {
        node: usize,
        mu: f64,
        mu_z: f64,
        collective_deg: f64,
        cyclic_deg: f64,
        reason: String,
    },
    #[error("{}: cannot {what}: {source}", path.display())]
    Io {
        path: PathBuf,
        what: &'static str,
        source: std::io::Error,
    },
    #[error("{}: not a rotor map (its first bytes are not the rotorlab map signature)", path.display())]
    NotAMap { path: PathBuf },
    #[error("{}: rotor-map format version {found}, but this rotorlab reads version {expected}; rebuild it with `rotorlab rotor-map build`", path.display())]
    Version {
        path: PathBuf,
        found: u32,
        expected: u32,
    },
    #[error("{}: truncated: {why}", path.display())]
    Truncated { path: PathBuf, why: String },
    #[error("{}: corrupt: {why}", path.display())]
    Corrupt { path: PathBuf, why: String },
    #[error("{}: built from a different config: it records {built_from} with SHA-256 {map_hash}, but {config} has {config_hash}; rebuild it with `rotorlab rotor-map build --config {config}`", path.display())]
    OtherConfig {
        path: PathBuf,
        built_from: String,
        map_hash: String,
        config: String,
        config_hash: String,
    },
}
