//! Shared helpers for sim-core's integration tests.
#![allow(dead_code)]

use sim_core::state::*;
use sim_core::{Model, Params, Stick};
use std::path::PathBuf;

pub fn psh_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs/psh.toml")
}

pub fn psh_text() -> String {
    std::fs::read_to_string(psh_path()).expect("configs/psh.toml is readable")
}

pub fn psh() -> Params {
    sim_core::config::load(&psh_path()).unwrap_or_else(|e| panic!("{e}"))
}

/// Times of upward zero crossings of `y(t)`, linearly interpolated.
pub fn up_crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    let mut out = vec![];
    for k in 1..y.len() {
        if y[k - 1] < 0.0 && y[k] >= 0.0 {
            let f = -y[k - 1] / (y[k] - y[k - 1]);
            out.push(t[k - 1] + f * (t[k] - t[k - 1]));
        }
    }
    out
}

/// Mean frequency (rad/s) from the first to the last upward crossing.
pub fn frequency(t: &[f64], y: &[f64]) -> f64 {
    let c = up_crossings(t, y);
    assert!(c.len() >= 3, "too few crossings: {}", c.len());
    std::f64::consts::TAU * (c.len() - 1) as f64 / (c[c.len() - 1] - c[0])
}

/// Run `n` steps with zero pilot input, recording `f(model)` after each.
pub fn record(m: &mut Model, n: usize, f: impl Fn(&Model) -> f64) -> (Vec<f64>, Vec<f64>) {
    let (mut t, mut y) = (vec![], vec![]);
    for _ in 0..n {
        m.step(&Stick::default()).unwrap_or_else(|e| panic!("{e}"));
        t.push(m.time());
        y.push(f(m));
    }
    (t, y)
}

pub fn zero_body(m: &mut Model) {
    let mut s = *m.state();
    s.set_vec3(VEL, sim_core::vec3::Vec3::ZERO);
    s.set_vec3(RATE, sim_core::vec3::Vec3::ZERO);
    for i in 0..MAX_BLADES {
        for k in 0..PER_BLADE {
            s.x[blade(i, k)] = 0.0;
        }
    }
    m.set_state(s);
}

/// PSH trimmed in level flight at `kt` and 90 ft, from a cold start.
pub fn trim_level(p: &Params, kt: f64) -> sim_core::trim::TrimResult {
    use sim_core::trim::{trim, TrimCondition, TrimOptions};
    let t = trim(
        p,
        &TrimCondition::level(kt, 90.0),
        None,
        &TrimOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(t.converged, "{kt} kt: {:?}", t.message);
    t
}
