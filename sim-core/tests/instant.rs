//! Issue 6: what a hinged rotor passes to the body at once
//! (`sim_core::instant`). A cyclic step changes each blade's lift at
//! once, but a blade on flap and lag hinges passes its loads to the hub
//! only as it flaps and lags, so the body's roll acceleration at the
//! instant of a lateral step is a small part of the one the rotor settles
//! at. This is the yardstick `rotorlab rotor-map instant` holds a map to.

mod common;

use sim_core::instant::{answer, Input};
use sim_core::trim::{trim, trimmed_model, TrimCondition, TrimOptions};

#[test]
fn issue6_a_hinged_rotor_passes_a_cyclic_step_only_as_it_flaps() {
    let p = common::psh();
    let t = trim(
        &p,
        &TrimCondition::level(115.0, p.initial.altitude),
        None,
        &TrimOptions::default(),
    )
    .unwrap();
    assert!(t.converged, "{:?}", t.message);
    let m = trimmed_model(&p, &t);
    let lat = answer(&m, Input::Lateral, 12).unwrap();
    let (now, settled) = (lat.at_once[3], lat.settled[3]);
    println!("lateral stick: ṗ at once {now:.4}, settled {settled:.4} rad/s² per in");
    // The settled roll acceleration is the stick's roll power, 1.77 rad/s²
    // per inch at 115 kt.
    assert!((1.5..2.1).contains(&settled), "settled ṗ {settled}");
    // At once: 0.002 (0.1 % of it); a rotor answering a tenth at once fails.
    assert!(now.abs() < 0.02 * settled, "ṗ at once {now}");
    // Roll damping: the rotor settles at ṗ = −6.6 /s per rad/s of roll
    // rate, and passes none of it at once (the hinges again).
    let p_rate = answer(&m, Input::Rate(0), 12).unwrap();
    assert!((-8.0..-5.0).contains(&p_rate.settled[3]), "{p_rate:?}");
    assert!(
        p_rate.at_once[3].abs() < 0.02 * p_rate.settled[3].abs(),
        "{p_rate:?}"
    );
}
