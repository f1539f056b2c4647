//! First-principles checks of the blade dynamics: hinge-offset frequencies,
//! lag-damper decay, and mass data (Lock number, blade weight).

mod common;
use common::*;
use sim_core::state::*;
use sim_core::{BodyMode, Model};

/// Spinning rotor, hub fixed, aero, gravity and damper off.
fn vacuum_rotor(damper: bool) -> Model {
    let mut p = psh();
    p.physics.rotor_aero = false;
    p.physics.airframe_aero = false;
    p.physics.gravity = false;
    p.physics.lag_damper = damper;
    let mut m = Model::new(p);
    m.set_body_mode(BodyMode::Clamped);
    zero_body(&mut m);
    m
}

fn uniform_blade_nu2(e_over_r: f64) -> f64 {
    // ν² − 1 (flap) = ν_ζ² (lag) = 3e / (2(R − e)) for a uniform blade.
    1.5 * e_over_r / (1.0 - e_over_r)
}

#[test]
fn flap_frequency_matches_uniform_blade_formula() {
    let mut m = vacuum_rotor(false);
    let mut s = *m.state();
    s.x[blade(0, 0)] = 0.02;
    m.set_state(s);
    let omega = m.params().rotor.nominal_speed;
    let (t, y) = record(&mut m, 24 * 20, |m| m.state().flap(0));
    let nu = frequency(&t, &y) / omega;
    let expected = (1.0 + uniform_blade_nu2(0.05)).sqrt();
    eprintln!("flap: measured {nu:.5}/rev, uniform-blade formula {expected:.5}/rev");
    assert!(
        (nu / expected - 1.0).abs() < 0.005,
        "flap {nu:.5}/rev vs {expected:.5}/rev"
    );
    assert!(
        (nu - 1.04).abs() < 0.005,
        "flap {nu:.4}/rev, thesis supplement 1.04"
    );
}

#[test]
fn lag_frequency_matches_uniform_blade_formula() {
    let mut m = vacuum_rotor(false);
    let mut s = *m.state();
    s.x[blade(1, 1)] = 0.02;
    m.set_state(s);
    let omega = m.params().rotor.nominal_speed;
    let (t, y) = record(&mut m, 24 * 40, |m| m.state().lag(1));
    let nu = frequency(&t, &y) / omega;
    let expected = uniform_blade_nu2(0.05).sqrt();
    eprintln!("lag: measured {nu:.5}/rev, uniform-blade formula {expected:.5}/rev");
    assert!(
        (nu / expected - 1.0).abs() < 0.005,
        "lag {nu:.5}/rev vs {expected:.5}/rev"
    );
}

#[test]
fn lag_damper_gives_the_predicted_decay() {
    // S2 ζ̈ + C ζ̇ + e S1 Ω² ζ = 0 with the hub fixed: damping ratio
    // C / (2 S2 ω_n).
    let mut m = vacuum_rotor(true);
    let mut s = *m.state();
    s.x[blade(2, 1)] = 0.02;
    m.set_state(s);
    let r = &m.params().rotor;
    let wn = r.lag_frequency_per_rev() * r.nominal_speed;
    let zeta = r.lag_damper / (2.0 * r.mass.s2 * wn);
    let (t, y) = record(&mut m, 24 * 30, |m| m.state().lag(2));
    // Successive positive peaks give the logarithmic decrement.
    let peaks: Vec<(f64, f64)> = (1..y.len() - 1)
        .filter(|&k| y[k] > y[k - 1] && y[k] >= y[k + 1] && y[k] > 0.0)
        .map(|k| (t[k], y[k]))
        .collect();
    assert!(peaks.len() >= 3);
    let cycles = (peaks.len() - 1) as f64;
    let delta = (peaks[0].1 / peaks[peaks.len() - 1].1).ln() / cycles;
    let measured = delta / (std::f64::consts::TAU.powi(2) + delta * delta).sqrt();
    eprintln!("lag damping ratio: measured {measured:.5}, predicted {zeta:.5}");
    assert!(
        (measured / zeta - 1.0).abs() < 0.03,
        "damping ratio {measured:.4} vs {zeta:.4}"
    );
}

#[test]
fn lock_number_and_blade_weight_from_config() {
    let p = psh();
    let gamma = p.rotor.lock_number(sim_core::atmosphere::RHO_SL, 6.0);
    eprintln!(
        "Lock number {gamma:.3}, blade {:.1} lb, I_beta {:.1} slug ft2",
        p.rotor.mass.mass * p.gravity,
        p.rotor.mass.s2
    );
    assert!((gamma - 8.1).abs() <= 0.2, "Lock number {gamma:.3}");
    let weight = p.rotor.mass.mass * p.gravity;
    assert!((weight - 341.0).abs() < 2.0, "blade weight {weight:.1} lb");
    // Flap inertia about the hinge ≈ 2,870 slug·ft² (supplement).
    assert!(
        (p.rotor.mass.s2 - 2870.0).abs() < 5.0,
        "I_beta {:.1}",
        p.rotor.mass.s2
    );
}
