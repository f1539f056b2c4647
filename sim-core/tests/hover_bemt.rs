//! Isolated rotor in hover against blade-element momentum theory (BEMT).
//!
//! The reference is an independent annulus BEMT for the same blade: same
//! chord, twist, root cutout, tip-loss cut at B·R and NACA 0012 tables, on a
//! fine radial grid, each annulus in its own momentum balance
//! dT = 4πρ r v_i² dr. The model trims nothing: the hub is held, the
//! blades flap freely under aerodynamics, gravity and inertia, and inflow
//! comes from its first-order momentum lag.

mod common;
use common::*;
use sim_core::{BodyMode, Model, Params, Stick};

/// Stick (inches) for collective `theta0` and zero cyclic.
fn stick_for(p: &Params, theta0: f64) -> Stick {
    let inv = |r: &sim_core::controls::AxisRig, v: f64| (v - r.bias) / r.gain;
    Stick {
        lat: inv(&p.rigging.lat, 0.0),
        lon: inv(&p.rigging.lon, 0.0),
        col: inv(&p.rigging.col, theta0),
        ped: 0.0,
    }
}

/// Thrust (lb) and torque (ft·lb) from annulus BEMT, or with `uniform`
/// one momentum balance for the whole disc, T = 2ρA v_i² (the combined
/// blade-element/momentum theory of Prouty ch. 1, and the thesis's
/// `uniformiv` assumption).
fn bemt(p: &Params, theta0: f64, rho: f64, uniform: bool, fine: bool) -> (f64, f64) {
    let strips = strips(p, fine);
    if uniform {
        let area = p.rotor.disc_area();
        let tip = p.rotor.nominal_speed * p.rotor.radius;
        let (mut lo, mut hi) = (0.0, 0.3 * tip);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if blade_loads(p, &strips, theta0, rho, mid).0 > 2.0 * rho * area * mid * mid {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        return blade_loads(p, &strips, theta0, rho, 0.5 * (lo + hi));
    }
    annulus(p, &strips, theta0, rho)
}

/// Radial strips (radius, width, lift factor): the model's own five, or a
/// fine grid with the tip-loss cut at B·R.
fn strips(p: &Params, fine: bool) -> Vec<(f64, f64, f64)> {
    let r = &p.rotor;
    if !fine {
        return r
            .segments
            .iter()
            .map(|g| (g.r, g.width, g.lift_factor))
            .collect();
    }
    let n = 400;
    let dr = (r.radius - r.root_cutout) / n as f64;
    (0..n)
        .map(|k| {
            let x = r.root_cutout + (k as f64 + 0.5) * dr;
            (
                x,
                dr,
                ((0.97 * r.radius - (x - 0.5 * dr)) / dr).clamp(0.0, 1.0),
            )
        })
        .collect()
}

/// Blade-element thrust and torque over `strips` for induced velocity `vi`.
fn blade_loads(
    p: &Params,
    strips: &[(f64, f64, f64)],
    theta0: f64,
    rho: f64,
    vi: f64,
) -> (f64, f64) {
    strips.iter().fold((0.0, 0.0), |(t, q), &(x, dr, f)| {
        let (dt, dq) = element(p, theta0, rho, x, dr, f, vi);
        (t + dt, q + dq)
    })
}

/// Thrust and torque of the annulus of width `dr` at radius `x`.
fn element(p: &Params, theta0: f64, rho: f64, x: f64, dr: f64, f_tip: f64, vi: f64) -> (f64, f64) {
    let r = &p.rotor;
    let theta = theta0 + r.segments[0].twist / r.segments[0].r * x;
    let (ut, up) = (r.nominal_speed * x, vi);
    let phi = up.atan2(ut);
    let c = r.airfoil.coeffs(theta - phi, 0.0);
    let q_dyn = 0.5 * rho * (ut * ut + up * up) * r.chord * dr * r.blades as f64;
    let cl = c.cl * f_tip;
    (
        q_dyn * (cl * phi.cos() - c.cd * phi.sin()),
        q_dyn * (cl * phi.sin() + c.cd * phi.cos()) * x,
    )
}

fn annulus(p: &Params, strips: &[(f64, f64, f64)], theta0: f64, rho: f64) -> (f64, f64) {
    let (mut t, mut q) = (0.0, 0.0);
    for &(x, dr, f) in strips {
        let momentum = |vi: f64| 4.0 * std::f64::consts::PI * rho * x * vi * vi * dr;
        let (mut lo, mut hi) = (0.0, 0.3 * p.rotor.nominal_speed * p.rotor.radius);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if element(p, theta0, rho, x, dr, f, mid).0 > momentum(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (dt, dq) = element(p, theta0, rho, x, dr, f, 0.5 * (lo + hi));
        t += dt;
        q += dq;
    }
    (t, q)
}

/// Model thrust, aerodynamic torque and shaft torque averaged over the last
/// revolution of 60.
fn model_hover(theta0: f64) -> (f64, f64, f64) {
    model_hover_with(theta0, psh())
}

fn model_hover_with(theta0: f64, mut p: Params) -> (f64, f64, f64) {
    p.physics.airframe_aero = false;
    let stick = stick_for(&p, theta0);
    p.trim = Stick::default();
    let mut m = Model::new(p);
    m.set_body_mode(BodyMode::Clamped);
    zero_body(&mut m);
    let spr = m.params().steps_per_rev;
    let (mut t, mut qa, mut qs) = (0.0, 0.0, 0.0);
    for k in 0..60 * spr {
        m.step(&stick).unwrap_or_else(|e| panic!("{e}"));
        if k >= 59 * spr {
            let o = m.outputs(&stick);
            t += o.rotor_thrust;
            qa += o.rotor_aero_torque;
            qs += o.shaft_torque;
        }
    }
    let n = spr as f64;
    (t / n, qa / n, qs / n)
}

#[test]
fn hover_thrust_and_torque_agree_with_bemt_within_2_percent() {
    let rho = sim_core::atmosphere::standard(psh().initial.altitude).rho;
    let pct = |a: f64, b: f64| 100.0 * (a / b - 1.0);
    for deg in [13.0f64, 16.0, 19.0] {
        let theta0 = deg.to_radians();
        let p = psh();
        // Same blade: the model's five strips, uniform and annulus inflow.
        let (tu, qu) = bemt(&p, theta0, rho, true, false);
        let (ta, qa5) = bemt(&p, theta0, rho, false, false);
        // Continuous blade (400 strips), for the discretisation error.
        let (tf, qf) = bemt(&p, theta0, rho, false, true);
        let (tm, qa, qs) = model_hover(theta0);
        eprintln!(
            "θ0 {deg:>4}°: model T {tm:6.0} lb Q {qs:6.0} ft·lb | BEMT same strips, uniform inflow: {:+.2} % T, {:+.2} % Q; \
             annulus inflow: {:+.2} % T, {:+.2} % Q | 400-strip annulus BEMT T {tf:6.0} Q {qf:6.0}: {:+.2} % T, {:+.2} % Q",
            pct(tm, tu), pct(qs, qu), pct(tm, ta), pct(qs, qa5), pct(tm, tf), pct(qs, qf)
        );
        // The check of the dynamic model: BEMT for the same blade and the
        // same (uniform momentum) inflow assumption, within 2 %.
        for (name, model, reference) in [("thrust", tm, tu), ("torque", qs, qu)] {
            assert!(
                (model / reference - 1.0).abs() < 0.02,
                "{name} {model:.0} vs BEMT {reference:.0} at {deg}°"
            );
        }
        // What the thesis's uniform inflow and five strips cost against
        // annulus BEMT: reported above, bounded here so it cannot grow.
        for (name, model, reference, band) in [
            ("thrust", tm, ta, 0.03),
            ("torque", qs, qa5, 0.04),
            ("thrust", tm, tf, 0.04),
            ("torque", qs, qf, 0.06),
        ] {
            assert!(
                (model / reference - 1.0).abs() < band,
                "{name} {model:.0} vs annulus BEMT {reference:.0} at {deg}°"
            );
        }
        assert!(
            (qs / qa - 1.0).abs() < 0.002,
            "steady shaft torque equals aero torque"
        );
    }
}
