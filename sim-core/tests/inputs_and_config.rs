//! Rigging against the thesis limits, config validation, bad inputs,
//! determinism, snapshots and divergence handling.

mod common;
use common::*;
use sim_core::state::*;
use sim_core::{config, Model, StepError, Stick};
use std::path::Path;

#[test]
fn stick_stops_give_the_thesis_limits() {
    let p = psh();
    let r = &p.rigging;
    let deg = |v: f64| v.to_degrees();
    // (axis, stops in inches, limits in degrees): psh.prolog xcll … xpul.
    let cases = [
        ("collective", r.col, 1.25, 19.0),
        ("lateral", r.lat, -11.0, 7.0),
        ("longitudinal", r.lon, -10.0, 20.0),
        ("pedal", r.ped, -15.0, 36.875),
    ];
    for (name, axis, lo, hi) in cases {
        let (a, b) = axis.stops();
        let (oa, ob) = (deg(axis.output(a)), deg(axis.output(b)));
        let (min, max) = (oa.min(ob), oa.max(ob));
        assert!(
            (min - lo).abs() < 1e-9 && (max - hi).abs() < 1e-9,
            "{name}: {min}..{max}"
        );
        // Beyond the stops the limiter holds.
        assert!(
            (deg(axis.output(a - 3.0)) - oa).abs() < 1e-9
                && (deg(axis.output(b + 3.0)) - ob).abs() < 1e-9
        );
    }
    // psh.prolog: collective 0–12 in, longitudinal 0–10 in, pedal −0.587–5.5 in.
    assert!((r.col.stops().1 - 12.0).abs() < 1e-9 && r.col.stops().0.abs() < 1e-9);
    assert!((r.lon.stops().1 - 10.0).abs() < 1e-9);
    assert!(
        (r.ped.stops().0 + 5.0 / (46.875 / 5.5)).abs() < 1e-9
            && (r.ped.stops().1 - 5.5).abs() < 1e-9
    );
    // Right stick raises A1s; the prolog's trim Xatrm = 4.95 in gives A1s = −1.0°.
    let a1s = deg(r.lat.output(4.95));
    assert!((a1s - (4.95 * 17.5 / 9.0 - 10.625)).abs() < 1e-9);
    // Collective trim Xctrm = 10.817 in gives the prolog's mtheta = 17.25°.
    assert!((deg(r.col.output(10.817)) - 17.25).abs() < 0.01);
}

#[test]
fn fuselage_low_tables_are_the_thesis_odli_extrapolation() {
    let p = psh();
    // D/q at 90°: 32.5 + 65 × (32.5 − 27)/5 = 104 ft² (c_wfaero.exc cdw2).
    assert!((p.fuselage.drag.eval(90f64.to_radians()) - 104.0).abs() < 1e-9);
    // Inside ±25° the high-resolution table: D/q(0) = 17.5 ft².
    assert!((p.fuselage.drag.eval(0.0) - 17.5).abs() < 1e-12);
    // The pitch table is built from cmw1 (the cnw2/cmw2 typing error fixed).
    let m90 = p.fuselage.pitch.eval(90f64.to_radians());
    assert!(
        (m90 - (590.0 + 65.0 * (590.0 - 450.0) / 5.0)).abs() < 1e-9,
        "{m90}"
    );
}

#[test]
fn corrected_airfoil_values_are_in_force() {
    let p = psh();
    let c = p.rotor.airfoil.coeffs(90f64.to_radians(), 0.3);
    assert!(
        (c.cl - 0.075).abs() < 1e-12,
        "c_mrot2 α = 90° corrected to 0.075, got {}",
        c.cl
    );
}

fn expect_err(text: &str, field: &str, why: &str) {
    let e = config::parse(text, Path::new("bad.toml"))
        .err()
        .unwrap_or_else(|| panic!("accepted: {field}"));
    let msg = e.to_string();
    assert!(
        msg.contains("bad.toml") && msg.contains(field) && msg.contains(why),
        "{msg}"
    );
}

#[test]
fn bad_configs_are_rejected_with_file_field_and_reason() {
    let good = psh_text();
    assert!(config::parse(&good, Path::new("psh.toml")).is_ok());
    expect_err(
        &good.replace(
            "gross_weight = { value = 20000.0",
            "gross_weight = { value = -20000.0",
        ),
        "mass.gross_weight",
        "positive",
    );
    expect_err(
        &good.replace(
            "mass_per_length = { value = 0.372",
            "mass_per_length = { value = -0.372",
        ),
        "main_rotor.mass_per_length",
        "positive",
    );
    expect_err(
        &good.replace("[mass]\n", "[mass]\nballast = 3\n"),
        "line",
        "unknown field `ballast`",
    );
    expect_err(
        &good.replace(
            "unit = \"slug*ft2\", source = \"psh.prolog iyy\"",
            "unit = \"kg*m2\", source = \"psh.prolog iyy\"",
        ),
        "mass.iyy",
        "kg*m2",
    );
    // A table one value short.
    let short = good.replacen("lift = { values = [-35.0, ", "lift = { values = [", 1);
    expect_err(&short, "fuselage.lift.values", "has 10 values");
    // Non-monotonic breakpoints (negative step).
    let nonmono = good.replacen(
        "high_alpha = { start = -25.0, end = 25.0, step = 5.0",
        "high_alpha = { start = 25.0, end = -25.0, step = -5.0",
        1,
    );
    expect_err(&nonmono, "fuselage.high_alpha", "increase");
    // Breakpoint spec that does not add up.
    expect_err(
        &good.replacen(
            "start = -180.0, end = 180.0, step = 5.0, count = 73",
            "start = -180.0, end = 180.0, step = 5.0, count = 72",
            1,
        ),
        "main_rotor.airfoil.low.alpha",
        "does not reach",
    );
    // A correction whose table value was not changed.
    expect_err(
        &good.replacen("corrected = -0.075", "corrected = -0.0751", 1),
        "corrections[0]",
        "not the corrected value",
    );
    // Missing source.
    expect_err(
        &good.replacen("source = \"psh.prolog rmr\"", "source = \"\"", 1),
        "main_rotor.radius",
        "source",
    );
    // Unreadable file.
    let e = Model::from_config("no/such/file.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no/such/file.toml") && e.contains("cannot read"),
        "{e}"
    );
}

#[test]
fn nan_control_is_an_error_and_changes_nothing() {
    let mut m = Model::new(psh());
    let before = *m.state();
    for bad in [
        Stick {
            lat: f64::NAN,
            ..Stick::default()
        },
        Stick {
            ped: f64::INFINITY,
            ..Stick::default()
        },
    ] {
        let e = m.step(&bad).unwrap_err();
        assert!(matches!(e, StepError::NonFiniteInput { .. }), "{e}");
    }
    assert_eq!(*m.state(), before);
    assert_eq!(m.frame(), 0);
}

#[test]
fn out_of_stop_stick_is_clamped_to_the_stop() {
    let m = Model::new(psh());
    let far = m.outputs(&Stick {
        col: 500.0,
        ..Stick::default()
    });
    assert!((far.swashplate.collective.to_degrees() - 19.0).abs() < 1e-9);
    assert!((far.stick.col - 12.0).abs() < 1e-9);
}

#[test]
fn diverging_state_stops_with_a_message_and_keeps_the_last_state() {
    let mut m = Model::new(psh());
    let mut s = *m.state();
    s.x[RATE] = 50.0; // 50 rad/s roll: far outside the envelope
    m.set_state(s);
    let before = *m.state();
    let e = m.step(&Stick::default()).unwrap_err();
    assert!(e.to_string().contains("body rate"), "{e}");
    assert_eq!(*m.state(), before);
}

#[test]
fn runs_are_bit_identical_and_snapshots_restore_exactly() {
    let run = || {
        let mut m = Model::new(psh());
        let mut out = vec![];
        for k in 0..200 {
            let u = Stick {
                lon: if k > 50 && k < 60 { 1.0 } else { 0.0 },
                ..Stick::default()
            };
            m.step(&u).unwrap();
            out.push(m.state().x);
        }
        (m, out)
    };
    let (mut m, a) = run();
    let (_, b) = run();
    assert!(a
        .iter()
        .zip(&b)
        .all(|(x, y)| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())));
    // saveic / restoreic
    let snap = m.snapshot();
    let mut first = vec![];
    for _ in 0..50 {
        m.step(&Stick::default()).unwrap();
        first.push(m.state().x);
    }
    m.restore(&snap);
    for row in &first {
        m.step(&Stick::default()).unwrap();
        assert!(m
            .state()
            .x
            .iter()
            .zip(row)
            .all(|(p, q)| p.to_bits() == q.to_bits()));
    }
}

#[test]
fn frozen_model_does_not_move() {
    let mut m = Model::new(psh());
    m.set_frozen(true);
    let s = *m.state();
    m.step(&Stick::default()).unwrap();
    assert_eq!(*m.state(), s);
    m.set_frozen(false);
    m.step(&Stick::default()).unwrap();
    assert!(m.time() > 0.0);
}

#[test]
fn steps_per_rev_sets_the_step() {
    let mut p = psh();
    assert!(
        (Model::new(p.clone()).dt() - 0.012083).abs() < 1e-6,
        "24 steps/rev ≈ 12.08 ms"
    );
    p.steps_per_rev = 290;
    assert!((Model::new(p).dt() - 0.001).abs() < 1e-5);
}
