//! Trim: converged residuals, independent re-checks, and plain failure at
//! the control stops.

mod common;
use common::*;
use sim_core::dynamics::BodyMode;
use sim_core::trim::*;
use sim_core::Stick;

/// Averaged accelerations of a fresh held-body run from a trim result, with
/// a longer settling time and averaging window than the trim itself used.
fn recheck(p: &sim_core::Params, t: &TrimResult) -> f64 {
    let mut m = trimmed_model(p, t);
    m.set_body_mode(BodyMode::Held);
    let spr = m.params().steps_per_rev;
    for _ in 0..8 * spr {
        m.step(&Stick::default()).unwrap();
    }
    let acc = average_accelerations(&mut m, 4).expect("held flight from a trim");
    acc.iter().fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn trims_at_0_60_115_kt_below_1e_4_and_rechecks() {
    let p = psh();
    let mut prev: Option<TrimResult> = None;
    for kt in [0.0, 60.0, 115.0] {
        let t = trim(
            &p,
            &TrimCondition::level(kt, 90.0),
            prev.as_ref(),
            &TrimOptions::default(),
        )
        .unwrap();
        let worst = t.residual.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(t.converged, "{kt} kt: {:?}", t.message);
        assert!(worst < 1e-4, "{kt} kt residual {worst:e}");
        let again = recheck(&p, &t);
        eprintln!("{}; residual {worst:.1e}, recheck {again:.1e}", t.summary());
        assert!(
            again < 3e-4,
            "{kt} kt: independent recheck residual {again:e}"
        );
        // Free flight from the trim stays put for 2 s.
        let mut m = trimmed_model(&p, &t);
        let v0 = m.state().velocity_body();
        for _ in 0..(2.0 / m.dt()) as usize {
            m.step(&Stick::default()).unwrap();
        }
        let dv = (m.state().velocity_body() - v0).norm();
        let w = m.state().rates_body().norm();
        assert!(
            dv < 0.2 && w < 0.005,
            "{kt} kt: drifted {dv:.3} ft/s, rates {w:.4} rad/s"
        );
        prev = Some(t);
    }
}

#[test]
fn trim_beyond_the_stops_names_the_saturated_control() {
    let p = psh();
    // Sweep up to 160 kt: somewhere past ~135 kt (thesis) a control runs out.
    let mut prev: Option<TrimResult> = None;
    let mut failure = None;
    for kt in (100..=160).step_by(10) {
        let t = trim(
            &p,
            &TrimCondition::level(kt as f64, 90.0),
            prev.as_ref(),
            &TrimOptions::default(),
        )
        .unwrap();
        if !t.converged {
            failure = Some(t);
            break;
        }
        prev = Some(t);
    }
    let t = failure.expect("a control should saturate below 160 kt");
    let msg = t.message.clone().unwrap_or_default();
    let control = t.limiting_control.expect("the saturated control is named");
    eprintln!("limit at {} kt: {msg}", t.condition.airspeed_kt);
    assert!(msg.contains(control) && msg.contains("stop"), "{msg}");
    assert!(!t.history.is_empty());
}

#[test]
fn bad_trim_requests_are_errors() {
    let p = psh();
    assert!(matches!(
        trim(
            &p,
            &TrimCondition::level(-5.0, 0.0),
            None,
            &TrimOptions::default()
        ),
        Err(TrimError::Airspeed(_))
    ));
    let steep = TrimCondition {
        climb_fpm: 20_000.0,
        ..TrimCondition::level(60.0, 0.0)
    };
    assert!(matches!(
        trim(&p, &steep, None, &TrimOptions::default()),
        Err(TrimError::ClimbExceedsAirspeed { .. })
    ));
    let nan = TrimCondition {
        altitude_ft: f64::NAN,
        ..TrimCondition::level(60.0, 0.0)
    };
    assert!(trim(&p, &nan, None, &TrimOptions::default()).is_err());
}

#[test]
fn a_cold_descent_trim_walks_up_from_a_plain_hover() {
    // Regression: the walk from hover used the target's descent rate at
    // every speed, so a 2,500 ft/min descent at 80 kt began with a hover
    // descending at 1.1 times the hover induced velocity (the vortex ring)
    // and failed there, at the collective stop.
    // Then a 41° glide path (4,000 ft/min at 60 kt): the walk's one step
    // from 30 kt at 2,000 ft/min is too long for Newton, so it walks again
    // in 15 kt steps (the blade-element rotor failed here with 30 kt steps).
    let p = psh();
    for (kt, fpm) in [(80.0, -2500.0), (60.0, -4000.0)] {
        let c = TrimCondition {
            climb_fpm: fpm,
            ..TrimCondition::level(kt, 90.0)
        };
        let t = trim(&p, &c, None, &TrimOptions::default()).unwrap();
        assert!(t.converged, "{kt} kt, {fpm} ft/min: {:?}", t.message);
        assert_eq!(t.condition.airspeed_kt, kt);
        assert_eq!(t.condition.climb_fpm, fpm);
    }
}

#[test]
fn cold_start_trims_and_climb_power_follows_energy() {
    // A cold start at speed walks up from hover (regression: at 80 kt the
    // first Newton step from the config's trim offsets used to run away).
    let p = psh();
    let level = trim(
        &p,
        &TrimCondition::level(80.0, 90.0),
        None,
        &TrimOptions::default(),
    )
    .unwrap();
    assert!(level.converged, "{:?}", level.message);
    // Climbing at V_z needs about W·V_z more power (ft·lb/s), descending
    // less; within 20 %, since attitude, fuselage drag and profile power
    // change with the flight path (measured +12 % and +5 %).
    // Main plus tail rotor power averaged over one revolution, body held.
    let power = |t: &TrimResult| {
        let mut m = trimmed_model(&p, t);
        m.set_body_mode(BodyMode::Held);
        let n = m.params().steps_per_rev;
        (0..n)
            .map(|_| {
                m.step(&Stick::default()).unwrap();
                let o = m.outputs(&Stick::default());
                o.shaft_power + o.tail_rotor.power
            })
            .sum::<f64>()
            / n as f64
    };
    let p0 = power(&level);
    let weight = p.gross_mass() * p.gravity;
    for fpm in [1000.0, -1000.0] {
        let c = TrimCondition {
            climb_fpm: fpm,
            ..TrimCondition::level(80.0, 90.0)
        };
        let t = trim(&p, &c, Some(&level), &TrimOptions::default()).unwrap();
        assert!(t.converged, "{fpm} ft/min: {:?}", t.message);
        let dp = power(&t) - p0;
        let ideal = weight * fpm / 60.0;
        eprintln!(
            "{fpm:+} ft/min at 80 kt: Δpower {:.0} hp, W·V_z {:.0} hp",
            dp / 550.0,
            ideal / 550.0
        );
        assert!((dp / ideal - 1.0).abs() < 0.2, "{dp} vs {ideal}");
    }
}
