//! What the integration tests share: PSH and a map of it.

use rotor_map::{file, ConfigId, Resolution, RotorMap};
use std::path::PathBuf;

/// The PSH config file.
pub fn config() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs/psh.toml")
}

/// PSH and a map of it at `resolution` (see [`Resolution`]), built on two
/// threads.
pub fn psh_and_map(resolution: &str) -> (sim_core::Params, RotorMap) {
    let text = std::fs::read(config()).unwrap();
    let p = sim_core::config::load(&config()).unwrap();
    let id = ConfigId {
        file: "configs/psh.toml".into(),
        sha256: file::sha256_hex(&text),
    };
    let r: Resolution = resolution.parse().unwrap();
    let map = rotor_map::build(&p, &id, &r, 2, &|_, _| {}).unwrap();
    (p, map)
}
