//! Issue 6: every map value is the mean of a periodic rotor solution. The
//! build shoots it over one blade passage (rotor-map/src/periodic.rs); this
//! checks that against the plain way, marching the blade-element rotor
//! until its slowest mode (the regressing lag, 0.36 /s) has died out.
//!
//! The point is PSH's 115 kt trim on the map's coordinates (what `rotorlab
//! rotor-map probe` reports): μ 0.297, μz 0.034, θ0 16.85°, B1s_w −3.04°.

use rotor_map::build::{reference, Method};
use rotor_map::layout::names;
use std::path::PathBuf;

fn psh() -> sim_core::Params {
    let cfg = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs/psh.toml");
    sim_core::config::load(&cfg).unwrap()
}

const TRIM_115_KT: [f64; 4] = [0.2971, 0.0339, 0.294_087, -0.053_058];

#[test]
fn issue6_shot_periodic_solutions_match_a_300_revolution_march() {
    let p = psh();
    let shot = reference(&p, TRIM_115_KT, Method::Shoot).unwrap();
    let marched = reference(&p, TRIM_115_KT, Method::March(300)).unwrap();
    let mut worst = (0.0, String::new());
    for ((s, m), name) in shot.iter().zip(&marched).zip(names()) {
        let err = (s - m).abs() / m.abs().max(1e-12);
        if err > worst.0 {
            worst = (err, format!("{name}: shot {s:.6e}, marched {m:.6e}"));
        }
    }
    // Measured: 0.006 % at worst (∂F_y/∂a_x). The old settle (two
    // revolutions, the collective lag kicked to its equilibrium) was 45 %
    // off in ∂M_z/∂p.
    assert!(
        worst.0 < 5e-4,
        "worst {:.4} %: {}",
        worst.0 * 100.0,
        worst.1
    );
}

#[test]
fn issue6_a_short_march_is_measurably_unsettled() {
    // The same check can fail: four revolutions of plain marching leave the
    // lag modes' transient in the sensitivities.
    let p = psh();
    let short = reference(&p, TRIM_115_KT, Method::March(4)).unwrap();
    let long = reference(&p, TRIM_115_KT, Method::March(300)).unwrap();
    let worst = short
        .iter()
        .zip(&long)
        .map(|(s, m)| (s - m).abs() / m.abs().max(1e-12))
        .fold(0.0, f64::max);
    assert!(worst > 0.01, "worst {:.4} %", worst * 100.0);
}
