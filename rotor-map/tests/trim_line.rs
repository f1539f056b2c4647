//! Issue 6: the sheared grid follows the level trims to the vehicle's top
//! speed, not only to the last μ node that trims.
//!
//! On the default grid PSH's μ nodes trim up to 126 kt (μ 0.327); the
//! next, at 140 kt, is past the collective stop. On session 11's 13-node
//! grid they trimmed to 117 kt, the shear was held from there on, and the
//! map was 10.7 % off in torque at 125 kt (`rotorlab rotor-map check
//! --speeds 0:132.5:2.5`).

use rotor_map::trim_line::{trim_line, FASTEST_TRIM_STEP_KT};
use rotor_map::Resolution;
use sim_core::trim::KT_TO_FPS;
use std::path::PathBuf;

#[test]
fn issue6_the_trim_line_reaches_the_top_level_speed() {
    let config = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs/psh.toml");
    let p = sim_core::config::load(&config).unwrap();
    let (line, flap) = trim_line(&p, &Resolution::default(), 2);
    let tip = p.rotor.nominal_speed * p.rotor.radius;
    let last_mu = line.last().map(|x| x[0]).unwrap();
    // The blade-element vehicle trims level to 132.5 kt and not at 135
    // (`rotorlab trim --speeds 110:140:2.5`), so the search in 2.5 kt steps
    // from 126.1 kt ends past 130 kt (the line ends at μ 0.344). The hub's
    // in-plane advance ratio is the airspeed's less the shaft's tilt to the
    // flow (7–8° there): the 126 kt node alone would give about 0.325.
    let top = (132.5 - FASTEST_TRIM_STEP_KT) * KT_TO_FPS / tip;
    assert!(
        last_mu > 0.98 * top,
        "the trim line ends at μ {last_mu:.4}, short of {top:.4} (about 130 kt)"
    );
    // The flap dynamics are identified about the same trims.
    let flap_top = flap.points().iter().map(|x| x.mu).fold(0.0, f64::max);
    assert!(
        (flap_top - last_mu).abs() < 1e-9,
        "flap dynamics end at μ {flap_top:.4}, the trim line at {last_mu:.4}"
    );
}
