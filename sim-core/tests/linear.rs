//! Linearisation, quasi-static reduction and the MBC mapping.

mod common;
use common::*;
use nalgebra::DMatrix;
use sim_core::linear::*;
use sim_core::trim::*;

#[test]
fn jacobians_reproduce_an_analytic_system() {
    // f = [x1² + 3 x0 u0, sin x0 − 2 x1 + u1] at x = (0.5, 1), u = (0.2, 0).
    let mut f = |x: &[f64], u: &[f64]| {
        vec![
            x[1] * x[1] + 3.0 * x[0] * u[0],
            x[0].sin() - 2.0 * x[1] + u[1],
        ]
    };
    let (a, b) = jacobians(
        &mut f,
        &[0.5, 1.0],
        &[0.2, 0.0],
        &[1e-5, 1e-5],
        &[1e-5, 1e-5],
    );
    let ea = DMatrix::from_row_slice(2, 2, &[0.6, 2.0, 0.5f64.cos(), -2.0]);
    let eb = DMatrix::from_row_slice(2, 2, &[1.5, 0.0, 0.0, 1.0]);
    assert!((a - ea).abs().max() < 1e-9 && (b - eb).abs().max() < 1e-9);
}

#[test]
fn quasi_static_reduction_gives_the_known_slow_system() {
    // Slow x0: ẋ0 = −0.5 x0 + 2 x1 + u; fast x1: ε ẋ1 = 0.3 x0 − x1 + 4 u.
    // Setting ẋ1 = 0: x1 = 0.3 x0 + 4 u, so ẋ0 = 0.1 x0 + 9 u for every ε.
    for eps in [1e-3, 1e-1] {
        let a = DMatrix::from_row_slice(2, 2, &[-0.5, 2.0, 0.3 / eps, -1.0 / eps]);
        let b = DMatrix::from_row_slice(2, 1, &[1.0, 4.0 / eps]);
        let (ar, br) = qs_reduce(&a, &b, &[0], &[1]).unwrap();
        assert!(
            (ar[(0, 0)] - 0.1).abs() < 1e-12 && (br[(0, 0)] - 9.0).abs() < 1e-12,
            "{ar} {br}"
        );
    }
    // A singular fast block is refused, not divided by.
    let a = DMatrix::from_row_slice(2, 2, &[-0.5, 2.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
    assert_eq!(
        qs_reduce(&a, &b, &[0], &[1]).unwrap_err(),
        LinearError::SingularEliminated
    );
}

#[test]
fn mbc_mapping_round_trips_and_matches_the_state_derivative() {
    let p = psh();
    let t = trim_level(&p, 115.0);
    let m = trimmed_model(&p, &t);
    let s0 = *m.state();
    let x0 = to_linear(&s0);
    let back = to_linear(&to_full(&s0, &x0));
    assert!(x0
        .iter()
        .zip(back.iter())
        .all(|(a, b)| (a - b).abs() < 1e-12));
    // ẋ_lin from the chain rule against a tiny step of the model.
    let xd = linear_derivative(&s0, &m.derivative(&sim_core::Stick::default()));
    let mut fine = p.clone();
    fine.steps_per_rev = 24_000;
    fine.trim = t.stick;
    let mut mf = sim_core::Model::new(fine);
    mf.set_state(s0);
    mf.step(&sim_core::Stick::default()).unwrap();
    let x1 = to_linear(mf.state());
    for i in 10..26 {
        let fd = (x1[i] - x0[i]) / mf.dt();
        assert!(
            (fd - xd[i]).abs() < 2e-3 * (1.0 + xd[i].abs()),
            "{}: {} vs {}",
            FULL_STATES[i],
            xd[i],
            fd
        );
    }
}

#[test]
fn psh_at_115_kt_has_the_thesis_unstable_phugoid() {
    // Thesis Figure 15 and Prouty: one unstable complex pair, the phugoid.
    let (_, lm) = psh_linear_at_115();
    let (a, _, names) = lm.reduced(6).unwrap();
    assert_eq!(
        names,
        [
            "u_fps",
            "v_fps",
            "w_fps",
            "p_rps",
            "q_rps",
            "r_rps",
            "phi_rad",
            "theta_rad"
        ]
    );
    let ms = modes(&a, 115.0 * KT_TO_FPS);
    for m in &ms {
        eprintln!("{:22} {:+.4} {:+.4}i", m.name, m.real, m.imag);
    }
    let unstable: Vec<_> = ms.iter().filter(|m| m.real > 0.0 && m.imag > 0.0).collect();
    assert_eq!(unstable.len(), 1, "one unstable oscillatory mode");
    assert_eq!(unstable[0].name, "phugoid");
    let period = unstable[0].period_s.unwrap();
    assert!((10.0..40.0).contains(&period), "phugoid period {period} s");
    // Every other mode is stable or a slow real root.
    assert!(ms
        .iter()
        .filter(|m| m.imag > 0.0 && m.name != "phugoid")
        .all(|m| m.real < 0.0));
}

/// Issue 6, session 16: where the lag matters. Made quasi-static, it
/// hardly changes the flap modes with the body held; but in the body-free
/// 10-DOF model it moves the roll–flap mode by 4 % and lets a cyclic step
/// reach the roll acceleration at once. Kept as a load path, with only the
/// differential modes and the inflow quasi-static (12-DOF), both are the
/// full model's (docs/ROTOR_MAP_LOG.md, session 16).
#[test]
fn issue6_the_lag_reaches_the_body_as_a_load_path() {
    let (_, lm) = psh_linear_at_115();
    let roll_flap = |dof: usize| {
        let (a, b, _) = lm.reduced(dof).unwrap();
        let ev = sim_core::linear::eigen(&a);
        let (z, _) = ev
            .iter()
            .find(|(z, _)| z.re < -3.0 && (4.0..7.0).contains(&z.im))
            .unwrap_or_else(|| panic!("{dof}-DOF: no roll–flap mode"));
        // Lateral stick (input 1) → ṗ (state 3), rad/s² per inch.
        (*z, b[(3, 1)])
    };
    // Body held: the flap modes with the lag quasi-static are within 3 %
    // of those with it free.
    let (flap, lag, rest) = (
        [10, 11, 12, 18, 19, 20],
        [14, 15, 16, 22, 23, 24],
        [13, 21, 17, 25, 26],
    );
    let held = |keep: &[usize], elim: &[usize]| {
        let (a, _) = qs_reduce(&lm.a, &lm.b, keep, elim).unwrap();
        eigen(&a).into_iter().map(|(z, _)| z).collect::<Vec<_>>()
    };
    let qs_lag = held(&flap, &[&lag[..], &rest[..]].concat());
    let free_lag = held(&[&flap[..], &lag[..]].concat(), &rest);
    for z in &qs_lag {
        let near = free_lag
            .iter()
            .map(|w| (w - z).norm() / z.norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            near < 0.03,
            "held flap mode {z:.3}: {near:.3} from any with the lag free"
        );
    }
    let (full, direct_full) = roll_flap(0);
    let (kept, direct_kept) = roll_flap(12);
    let (qs, direct_qs) = roll_flap(10);
    eprintln!("roll–flap: full {full:.3}, 12-DOF {kept:.3}, 10-DOF {qs:.3}");
    eprintln!("lateral stick → ṗ at once: {direct_full:.4}, {direct_kept:.4}, {direct_qs:.4}");
    let off = |z: nalgebra::Complex<f64>| (z - full).norm() / full.norm();
    assert!(off(kept) < 0.01, "12-DOF roll–flap {kept} against {full}");
    assert!(off(qs) > 0.03, "10-DOF roll–flap {qs} against {full}");
    assert!(direct_full.abs() < 0.02 && direct_kept.abs() < 0.02);
    assert!(
        direct_qs > 0.1,
        "10-DOF lateral stick → ṗ at once {direct_qs}"
    );
}

/// Modes of a model with rotor states are named after the rotor
/// coordinate that leads them; the body modes keep their names.
#[test]
fn rotor_modes_are_named_after_the_rotor() {
    let (p, lm) = psh_linear_at_115();
    let (a, _, names) = lm.reduced(15).unwrap();
    let ms = modes_with_rotor(&a, 115.0 * KT_TO_FPS, &names, p.rotor.nominal_speed);
    let named = |name: &str, w: std::ops::Range<f64>| {
        ms.iter()
            .any(|m| m.name == name && m.imag > 0.0 && w.contains(&m.frequency_rad_s))
    };
    for m in &ms {
        eprintln!("{:30} {:+.3} {:+.3}i", m.name, m.real, m.imag);
    }
    assert!(named("phugoid", 0.2..0.5));
    assert!(named("Dutch roll", 2.0..2.6));
    assert!(named("collective lag", 6.5..8.0));
    assert!(named("regressing lag", 13.0..15.0));
    assert!(named("advancing lag", 32.0..35.0));
    assert!(named("coning", 20.0..24.0));
    assert!(named("advancing flap", 40.0..46.0));
    assert!(ms.iter().any(|m| m.name == "inflow" && m.real < -30.0));
    // No rotor mode is left with a body mode's name.
    assert!(ms.iter().filter(|m| m.frequency_rad_s > 10.0).all(|m| ![
        "Dutch roll",
        "pitch short period",
        "roll subsidence"
    ]
    .contains(&m.name.as_str())));
}

/// PSH and its 24-azimuth linear model about the 115 kt level trim.
fn psh_linear_at_115() -> (sim_core::Params, LinearModel) {
    let p = psh();
    let t = trim_level(&p, 115.0);
    let lm = linearize(&p, &t, 24).unwrap();
    (p, lm)
}
