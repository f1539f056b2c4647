//! The analysis commands against their acceptance numbers: linear against
//! nonlinear within the FAA Part 60 short-term bands
//! (`../shared/standards/sim-qualification-tolerances.md`), Bode exactness.

use rotorlab::commands::response::{simulate, InputKind, ResponseArgs};
use rotorlab::commands::rotor::TrimPointArgs;
use std::path::PathBuf;

fn args(input: InputKind) -> ResponseArgs {
    ResponseArgs {
        point: TrimPointArgs::thesis(
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/psh.toml"),
        ),
        input,
        amplitude: None,
        delay: None,
        hold: None,
        rise: None,
        duration: Some(2.0),
        dof: 6,
        out: std::env::temp_dir(),
    }
}

/// Largest |nonlinear − linear| over the run for column `c`.
fn worst(r: &rotorlab::commands::response::Response, c: usize) -> f64 {
    r.nonlinear
        .iter()
        .zip(&r.linear)
        .map(|(a, b)| (a[c] - b[c]).abs())
        .fold(0.0, f64::max)
}

fn check_bands(dof: usize, amplitude: f64, hold: Option<f64>) -> (f64, f64, f64) {
    let mut a = args(InputKind::LongImpulse);
    a.dof = dof;
    a.amplitude = Some(amplitude);
    a.hold = hold;
    let r = simulate(&a).unwrap();
    let (dtheta, dq, dnz) = (worst(&r, 7), worst(&r, 4), worst(&r, 8));
    let peak_q = r
        .nonlinear
        .iter()
        .map(|x| (x[4] - r.nonlinear[0][4]).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "115 kt, {dof}-DOF, {amplitude} in impulse for {}: |Δθ| {dtheta:.3}°, |Δq| {dq:.3}°/s, |Δn_z| {dnz:.4} g (peak q response {peak_q:.3}°/s)",
        hold.map_or("one frame".to_string(), |h| format!("{h} s"))
    );
    assert!(
        peak_q > 0.1,
        "the impulse must move the aircraft for the check to mean anything"
    );
    // Short-term pitch response: ±1.5° pitch or ±2°/s pitch rate, and normal
    // acceleration ±0.1 g, over the first 2 s.
    assert!(dtheta < 1.5 || dq < 2.0, "pitch {dtheta}°, rate {dq}°/s");
    assert!(dnz < 0.1, "normal acceleration {dnz} g");
    (dtheta, dq, dnz)
}

#[test]
fn linear_model_predicts_small_longitudinal_impulse_within_faa_short_term_bands() {
    // The thesis's impulse (1 in for one frame) excites the rotor, so the
    // reduced model that keeps flapping (10-DOF) is the one to judge it by.
    check_bands(10, 1.0, None);
    // The 6-DOF quasi-static model on a small, smooth impulse.
    check_bands(6, 0.1, Some(0.5));
}

#[test]
fn six_dof_quasi_static_model_cannot_follow_a_one_frame_impulse_in_nz() {
    // Recorded limitation, so that it cannot change unnoticed: without flap
    // dynamics the hub force of a 12 ms, 1 in impulse arrives at once.
    let mut a = args(InputKind::LongImpulse);
    a.dof = 6;
    let r = simulate(&a).unwrap();
    let dnz = worst(&r, 8);
    eprintln!("6-DOF, thesis impulse: |Δn_z| {dnz:.3} g");
    assert!(dnz > 0.1 && worst(&r, 7) < 1.5);
}

#[test]
fn bode_of_a_known_second_order_system_is_exact() {
    use nalgebra::DMatrix;
    // ẍ + 2ζω ẋ + ω² x = ω² u, output x: |H| and ∠H in closed form.
    let (wn, z) = (2.0, 0.3);
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -wn * wn, -2.0 * z * wn]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, wn * wn]);
    let w: Vec<f64> = (0..60).map(|k| 0.1 * 10f64.powf(k as f64 / 20.0)).collect();
    for (wk, db, ph) in sim_core::linear::bode(&a, &b, 0, 0, &w) {
        let re = wn * wn - wk * wk;
        let im = 2.0 * z * wn * wk;
        let mag = wn * wn / (re * re + im * im).sqrt();
        let phase = -im.atan2(re).to_degrees();
        assert!((db - 20.0 * mag.log10()).abs() < 1e-9, "{wk}: {db}");
        assert!((ph - phase).abs() < 1e-9, "{wk}: {ph} vs {phase}");
    }
}

#[test]
fn sweep_identification_matches_the_linear_model_in_the_handling_band() {
    use rotorlab::commands::freq::{compute, FreqArgs, InputAxis, Output};
    let a = FreqArgs {
        point: TrimPointArgs::thesis(
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/psh.toml"),
        ),
        input: InputAxis::Lon,
        output: Output::Theta,
        dof: 10,
        amplitude: 0.2,
        sweep_s: 240.0,
        out: std::env::temp_dir(),
    };
    let r = compute(&a).unwrap();
    let near = |w: f64| {
        r.linear
            .iter()
            .min_by(|x, y| (x.0 - w).abs().total_cmp(&(y.0 - w).abs()))
            .copied()
            .unwrap()
    };
    let mut n = 0;
    let (mut worst_db, mut worst_deg) = (0.0f64, 0.0f64);
    for &(w, db, ph, _) in r
        .nonlinear
        .iter()
        .filter(|q| (2.0..=8.0).contains(&q.0) && q.3 > 0.9)
    {
        let (_, ldb, lph) = near(w);
        let mut d = ph - lph;
        while d > 180.0 {
            d -= 360.0;
        }
        while d < -180.0 {
            d += 360.0;
        }
        worst_db = worst_db.max((db - ldb).abs());
        worst_deg = worst_deg.max(d.abs());
        n += 1;
    }
    eprintln!(
        "θ/lon, 2–8 rad/s: {n} points, worst |ΔdB| {worst_db:.2}, worst |Δphase| {worst_deg:.1}°"
    );
    assert!(n > 20);
    assert!(worst_db < 2.0 && worst_deg < 15.0);
}

/// An input past a stop is refused, naming the stick, where it would go
/// and the travel left: the rigging would clamp the nonlinear run there
/// while the linear model flew it whole. PSH trims at 115 kt with its
/// pedals at 2.60 in of a travel from −0.59 to 5.50 in, so a 3 in doublet
/// (to 5.60 in) is refused and one of the size the message names flies.
#[test]
fn an_input_past_a_stop_is_refused_with_the_travel_left() {
    let mut a = args(InputKind::PedalDoublet);
    a.amplitude = Some(3.0);
    let e = format!("{:#}", simulate(&a).unwrap_err());
    assert!(
        e.contains("pedal stick to 5.60 in, past its stop at 5.50 in")
            && e.contains("within 2.89 in of the trim"),
        "{e}"
    );
    a.amplitude = Some(2.89);
    a.duration = Some(0.5);
    simulate(&a).unwrap();
    // The mirror input leaves the same way on the other side.
    let mut a = args(InputKind::LatStep);
    a.amplitude = Some(-1e6);
    let e = format!("{:#}", simulate(&a).unwrap_err());
    assert!(e.contains("past its stop at -0.19 in"), "{e}");
}
