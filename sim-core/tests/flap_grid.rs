//! The flap dynamics a rotor map carries (issue 6), checked on the
//! blade-element rotor they come from: the tip-path plane against the
//! hinge flapping, and the flap damping against the disc's loading.

mod common;
use common::*;
use sim_core::flap_dynamics::{tpp_per_flap, FlapPoint};
use sim_core::trim::{trim, TrimCondition, TrimOptions, TrimResult};

/// PSH and its level trim at 115 kt, 90 ft.
fn psh_at_115_kt() -> (sim_core::Params, TrimResult) {
    let p = psh();
    let t = trim(
        &p,
        &TrimCondition::level(115.0, 90.0),
        None,
        &TrimOptions::default(),
    )
    .unwrap();
    (p, t)
}

/// The slowest decay among the flap modes of a point (1/s).
fn slowest_decay(p: &FlapPoint) -> f64 {
    let a = nalgebra::DMatrix::from_fn(6, 6, |i, j| p.a_ff[i][j]);
    a.complex_eigenvalues()
        .iter()
        .map(|e| -e.re)
        .fold(f64::INFINITY, f64::min)
}

/// A tip at R on a blade hinged at e rises (R − e) β: the tip-path plane
/// moves (R − e)/R = 0.95 per radian of multiblade flapping, turned by
/// the blades' mean lag (the tips trail the hinges by about it).
#[test]
fn issue6_tip_path_plane_moves_with_the_hinge_flapping() {
    let (p, t) = psh_at_115_kt();
    let m = tpp_per_flap(&p, &t).unwrap();
    let k = (p.rotor.radius - p.rotor.hinge_offset) / p.rotor.radius;
    assert!((m[(0, 0)] / k - 1.0).abs() < 0.01, "{m}");
    // a1s = −(2/N) Σ η cos ψ: minus β1c and β1s, less a turn.
    let scale = (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)]).sqrt();
    assert!((scale / k - 1.0).abs() < 0.01, "{m}");
    assert!(m[(1, 1)] < 0.0 && m[(2, 2)] < 0.0, "{m}");
    let turn = m[(1, 2)].atan2(-m[(1, 1)]).to_degrees();
    assert!((1.0..10.0).contains(&turn.abs()), "{turn}° {m}");
    assert!(
        (m[(1, 2)] + m[(2, 1)]).abs() < 0.01,
        "a turn, not a shear: {m}"
    );
}

/// Loading the disc (more air up through it, body held) brings the
/// retreating blade towards stall, and the flapping's damping falls: at
/// 115 kt the slowest flap mode goes from about −7.6 /s at the trim to
/// about −3.7 /s at w +12 ft/s (docs/ROTOR_MAP.md, "Flap dynamics").
#[test]
fn issue6_flap_damping_falls_with_the_loading() {
    let (p, t) = psh_at_115_kt();
    let col = FlapPoint::column(&p, &t, &[-8.0, 12.0]).unwrap();
    assert_eq!(col.len(), 3);
    let trim_point = col.iter().find(|q| q.loading == 0.0).unwrap();
    // More air up through the disc is a smaller μz (shaft axes, z up).
    let (unloaded, loaded) = (&col[2], &col[0]);
    assert!(loaded.loading < 0.0 && unloaded.loading > 0.0);
    let (d0, d_lo, d_hi) = (
        slowest_decay(trim_point),
        slowest_decay(unloaded),
        slowest_decay(loaded),
    );
    assert!((6.5..9.0).contains(&d0), "trim {d0}");
    assert!(d_hi < 0.6 * d0, "loaded {d_hi} against the trim's {d0}");
    assert!(d_lo > 0.9 * d0, "unloaded {d_lo} against the trim's {d0}");
}

/// The rotor is axisymmetric, so its flap dynamics turn with the wind: a
/// surrogate carries them in the hub-wind frame (docs/ROTOR_MAP.md, "Flap
/// dynamics in sideslip"). The body held at 115 kt with its air turned by
/// 20° in body axes (−20° about the shaft, whose z points up) gives an
/// A_ff that the trim's, turned by that angle, matches about twice as well
/// as the trim's unturned (measured: 24.8 against 47.3, |A_ff| 751).
#[test]
fn issue6_flap_dynamics_turn_with_the_wind() {
    let (p, t) = psh_at_115_kt();
    let trim = &FlapPoint::column(&p, &t, &[]).unwrap()[0];
    let beta = 20f64.to_radians();
    let mut m = sim_core::trim::trimmed_model(&p, &t);
    let mut s = *m.state();
    let (u, v) = (s.x[sim_core::state::VEL], s.x[sim_core::state::VEL + 1]);
    let (sb, cb) = beta.sin_cos();
    s.x[sim_core::state::VEL] = cb * u - sb * v;
    s.x[sim_core::state::VEL + 1] = sb * u + cb * v;
    m.set_state(s);
    m.set_body_mode(sim_core::BodyMode::Held);
    for _ in 0..12 * p.steps_per_rev {
        m.step(&sim_core::Stick::default()).unwrap();
    }
    let mut held = t.clone();
    held.state = *m.state();
    let turned_air = &FlapPoint::column(&p, &held, &[]).unwrap()[0];
    // R acts on (a1s, b1s) and on their rates; the coning does not turn.
    let r = nalgebra::DMatrix::from_fn(6, 6, |i, j| {
        let (s, c) = (-beta).sin_cos();
        match (i, j) {
            (0, 0) | (3, 3) => 1.0,
            (1, 1) | (2, 2) | (4, 4) | (5, 5) => c,
            (1, 2) | (4, 5) => -s,
            (2, 1) | (5, 4) => s,
            _ => 0.0,
        }
    });
    let a = |x: &FlapPoint| nalgebra::DMatrix::from_fn(6, 6, |i, j| x.a_ff[i][j]);
    let held_a = a(turned_air);
    let turned = (&r * a(trim) * r.transpose() - &held_a).norm();
    let unturned = (a(trim) - &held_a).norm();
    assert!(turned < 0.6 * unturned, "{turned} vs {unturned}");
    // Turned the other way it is worse than not at all: the sign is the
    // shaft's.
    let wrong = (r.transpose() * a(trim) * &r - &held_a).norm();
    assert!(wrong > unturned, "{wrong} vs {unturned}");
}
