//! Issue 6, known limit: on a coarse map the level-flight trim meets the
//! multilinear cells' faces, where the residual's slope jumps. A Newton step
//! from a Jacobian differenced across a face points the wrong way; the trim
//! then differences the other way, and closer, before it gives up.

mod common;

use sim_core::trim::{trim, TrimCondition, TrimOptions};
use std::sync::Arc;

#[test]
fn issue6_a_7_node_map_trims_to_110_kt() {
    let (mut p, map) = common::psh_and_map("7");
    p.rotor_model = sim_core::Rotor::surrogate(&p, Arc::new(map));
    let mut prev = None;
    // As `rotorlab trim --speeds 0:110:5` does: each trim from the last.
    for kt in (0..=110).step_by(5) {
        let cond = TrimCondition::level(kt as f64, p.initial.altitude);
        let t = trim(&p, &cond, prev.as_ref(), &TrimOptions::default()).unwrap();
        // Before the other-way differences this map stopped at 110 kt with
        // "no step along the Newton direction reduces the residual".
        assert!(t.converged, "{kt} kt: {:?} {:?}", t.message, t.residual);
        prev = Some(t);
    }
}
