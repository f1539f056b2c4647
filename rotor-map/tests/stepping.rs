//! Issue 6: a model flying a map steps by Adams–Bashforth with the last
//! two derivatives as history. Snapshots carry that history, so a restored run
//! repeats the original bit for bit, and a fresh run from the same start
//! gives the same states.

mod common;

use sim_core::{Model, Stick};
use std::sync::Arc;

fn model() -> Model {
    let (mut p, map) = common::psh_and_map("3");
    p.rotor_model = sim_core::Rotor::surrogate(&p, Arc::new(map));
    Model::new(p)
}

fn run(m: &mut Model, steps: usize) {
    for k in 0..steps {
        let u = Stick {
            lat: if k > 5 { 0.3 } else { 0.0 },
            ..Stick::default()
        };
        m.step(&u).unwrap();
    }
}

#[test]
fn issue6_map_model_restores_and_repeats_bit_for_bit() {
    let mut m = model();
    let mut fresh = m.clone();
    run(&mut m, 40);
    let snap = m.snapshot();
    run(&mut m, 40);
    let end = *m.state();
    m.restore(&snap);
    run(&mut m, 40);
    assert_eq!(
        *m.state(),
        end,
        "restore did not carry the integrator history"
    );
    run(&mut fresh, 40);
    run(&mut fresh, 40);
    assert_eq!(*fresh.state(), end, "two runs from the same start differ");
    // The history matters: restarting from the state alone (an Euler
    // start) is a different, though close, trajectory.
    m.restore(&snap);
    let s = *m.state();
    m.set_state(s);
    run(&mut m, 40);
    assert_ne!(*m.state(), end);
}
