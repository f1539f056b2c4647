//! Conservation laws with aero, gravity and damping off, and rigid-body
//! checks: free fall at g and Euler's gyroscopic moments.

mod common;
use common::*;
use sim_core::dynamics::energy_and_momentum;
use sim_core::state::*;
use sim_core::vec3::{Mat3, Vec3};
use sim_core::{Drivetrain, Model, Stick};

fn vacuum(p: &mut sim_core::Params) {
    p.physics.rotor_aero = false;
    p.physics.airframe_aero = false;
    p.physics.gravity = false;
    p.physics.lag_damper = false;
}

/// A tumbling, flapping, lagging free-wheeling rotorcraft in vacuum.
fn tumbling(steps_per_rev: usize) -> Model {
    let mut p = psh();
    vacuum(&mut p);
    // Drivetrain inertia referred to the shaft: an illustrative 1,000 slug·ft².
    // (With none, collective lag against the shaft is a stiff 6.7/rev mode;
    // with 10,000 the undamped lag modes and the light-in-roll body coalesce
    // into a mechanical instability; with 100,000 gyroscopic nutation of the
    // body reaches 440 rad/s. Each is physics, not drift, so avoid them here.)
    p.drivetrain = Drivetrain::FreeWheel {
        engine_torque: 0.0,
        inertia: 1_000.0,
    };
    p.steps_per_rev = steps_per_rev;
    let mut m = Model::new(p);
    let mut s = *m.state();
    s.set_vec3(VEL, Vec3::new(60.0, 5.0, -3.0));
    s.set_vec3(RATE, Vec3::new(0.15, -0.08, 0.25));
    for i in 0..4 {
        s.x[blade(i, 0)] = 0.05 + 0.01 * i as f64;
        s.x[blade(i, 1)] = -0.02 * i as f64;
        s.x[blade(i, 2)] = 0.1 * (i as f64 - 1.5);
    }
    m.set_state(s);
    m
}

fn drift(steps_per_rev: usize) -> (f64, f64, f64) {
    let mut m = tumbling(steps_per_rev);
    let (e0, h0, p0) = energy_and_momentum(m.params(), m.state());
    let n = (10.0 / m.dt()).round() as usize;
    let (mut de, mut dh, mut dp) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..n {
        m.step(&Stick::default()).unwrap();
        let (e, h, p) = energy_and_momentum(m.params(), m.state());
        de = de.max(((e - e0) / e0).abs());
        dh = dh.max((h - h0).norm() / h0.norm());
        dp = dp.max((p - p0).norm() / p0.norm());
    }
    (de, dh, dp)
}

#[test]
fn energy_and_momentum_are_conserved_over_10s() {
    // RK4's truncation error is the only source of drift (the next test shows
    // it falls as h⁴). At 96 steps/rev (dt = 3.0 ms) all three are < 1e-6.
    let (de, dh, dp) = drift(96);
    eprintln!(
        "96 steps/rev, 10 s: energy {de:.2e}, angular momentum {dh:.2e}, linear momentum {dp:.2e}"
    );
    assert!(de < 1e-6, "energy drift {de:.3e}");
    assert!(dh < 1e-6, "angular momentum drift {dh:.3e}");
    assert!(dp < 1e-6, "linear momentum drift {dp:.3e}");
}

#[test]
fn conservation_bound_at_the_default_step() {
    // At the thesis's 24 steps/rev (15° of azimuth) energy stays below 1e-6,
    // but angular momentum on this deliberately violent case (tumbling at
    // 0.3 rad/s, flap rates 0.15 rad/s) drifts 5.3e-6: the integrator's own
    // bound at this step is 1e-5.
    let (de, dh, _) = drift(24);
    eprintln!("24 steps/rev, 10 s: energy {de:.2e}, angular momentum {dh:.2e}");
    assert!(de < 1e-6, "energy {de:.3e}");
    assert!(dh < 1e-5, "angular momentum {dh:.3e}");
}

#[test]
fn integrator_error_falls_at_fourth_order() {
    // Halving the step should cut RK4's energy error by about 2⁴ = 16.
    let (coarse, _, _) = drift(24);
    let (fine, _, _) = drift(48);
    eprintln!(
        "energy drift: 24/rev {coarse:.3e}, 48/rev {fine:.3e}, ratio {:.1}",
        coarse / fine
    );
    assert!(coarse / fine > 10.0, "ratio {}", coarse / fine);
}

#[test]
fn free_fall_accelerates_at_g() {
    let mut p = psh();
    p.physics.rotor_aero = false;
    p.physics.airframe_aero = false;
    let g = p.gravity;
    let mut m = Model::new(p);
    zero_body(&mut m);
    let n = (2.0 / m.dt()).round() as usize;
    for _ in 0..n {
        m.step(&Stick::default()).unwrap();
    }
    let t = m.time();
    let w = m.state().velocity_body().z;
    let dz = m.state().position_ned().z + m.params().initial.altitude;
    assert!((w - g * t).abs() < 1e-9 * g * t, "w {w} vs {}", g * t);
    assert!((dz - 0.5 * g * t * t).abs() < 1e-9 * g * t * t, "drop {dz}");
    assert!(
        m.state().flap(0).abs() < 1e-12,
        "blades stay put in free fall"
    );
}

#[test]
fn steady_rates_give_eulers_gyroscopic_moments() {
    // With negligible blade mass the vehicle is the fuselage rigid body, and
    // I ω̇ = −ω × I ω with every cross term, products of inertia included.
    let mut p = psh();
    vacuum(&mut p);
    let ib = 1e-9;
    p.rotor.mass = sim_core::rotor::BladeMass {
        mass: ib,
        s1: ib,
        s2: ib,
    };
    p.inertia = Mat3::from_rows(
        Vec3::new(5000.0, 300.0, -1200.0),
        Vec3::new(300.0, 40000.0, 500.0),
        Vec3::new(-1200.0, 500.0, 35000.0),
    );
    let mut m = Model::new(p.clone());
    zero_body(&mut m);
    let w = Vec3::new(0.4, -0.3, 0.5);
    let mut s = *m.state();
    s.set_vec3(RATE, w);
    m.set_state(s);
    let o = m.outputs(&Stick::default());
    let torque = -w.cross(p.inertia.mul_vec(w));
    let lhs = p.inertia.mul_vec(o.body_ang_accel);
    eprintln!("I·dω/dt = {lhs:?}, −ω×Iω = {torque:?}");
    assert!(
        (lhs - torque).norm() < 1e-6 * torque.norm(),
        "{lhs:?} vs {torque:?}"
    );
}
