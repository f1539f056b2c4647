//! Issue 6: a map driven along a trajectory (`sim_core::drive`, `rotorlab
//! rotor-map drive`). Driven along its own free flight, a map must give
//! back that flight's accelerations: only the integrator of its rotor
//! states differs (RK4 with the body interpolated, against the free run's
//! Adams–Bashforth). A body slot taken as a rotor slot, or the azimuth
//! interpolated across its wrap, would not.

mod common;

use sim_core::drive::{drive, DriveError, FlapSource, Sample};
use sim_core::{Model, Stick};
use std::sync::Arc;

/// Free-flight steps per sample.
const FINE: usize = 4;

/// A map model flown free for `steps` samples with a lateral stick step:
/// its samples and its body accelerations (ṗ, q̇, ṙ in rad/s², ẇ in
/// ft/s²).
fn free_flight(steps: usize) -> (sim_core::Params, Vec<Sample>, Vec<[f64; 4]>) {
    let (mut p, map) = common::psh_and_map("3");
    p.rotor_model = sim_core::Rotor::surrogate(&p, Arc::new(map));
    let mut fine = p.clone();
    fine.steps_per_rev *= FINE;
    let mut m = Model::new(fine);
    m.settle_rotor();
    let (mut samples, mut acc) = (vec![], vec![]);
    for k in 0..=steps {
        // Held over the sample's step, as the drive holds it.
        let stick = Stick {
            lat: if k > 5 { 0.5 } else { 0.0 },
            ..Stick::default()
        };
        let o = m.outputs(&stick);
        samples.push(Sample {
            state: *m.state(),
            stick,
            tpp: o.tpp,
        });
        let (w, v) = (o.body_ang_accel, o.body_accel);
        acc.push([w.x, w.y, w.z, v.z]);
        if k < steps {
            for _ in 0..FINE {
                m.step(&stick).unwrap();
            }
        }
    }
    (p, samples, acc)
}

#[test]
fn issue6_a_map_driven_along_its_own_flight_gives_its_own_accelerations() {
    // Two revolutions past the azimuth's first wrap.
    let (p, samples, free) = free_flight(72);
    assert!(
        samples.windows(2).any(
            |w| w[1].state.x[sim_core::state::AZIMUTH] < w[0].state.x[sim_core::state::AZIMUTH]
        ),
        "the flight must cross the azimuth's wrap"
    );
    let driven = drive(&p, &samples, FlapSource::Own).unwrap();
    assert_eq!(driven.len(), samples.len());
    for j in 0..4 {
        let peak = free.iter().fold(0.0f64, |m, a| m.max(a[j].abs()));
        let worst = driven
            .iter()
            .zip(&free)
            .map(|(o, a)| {
                let d = [
                    o.body_ang_accel.x,
                    o.body_ang_accel.y,
                    o.body_ang_accel.z,
                    o.body_accel.z,
                ];
                (d[j] - a[j]).abs()
            })
            .fold(0.0f64, f64::max);
        assert!(
            worst < 0.01 * peak,
            "acceleration {j}: driven differs from free by {worst:.3e}, peak {peak:.3e}"
        );
        eprintln!("acceleration {j}: driven − free at most {worst:.3e} (peak {peak:.3e})");
    }
}

#[test]
fn issue6_a_drive_refuses_what_it_cannot_drive() {
    let (p, samples, _) = free_flight(4);
    let be = sim_core::config::load(&common::config()).unwrap();
    assert_eq!(
        drive(&be, &samples, FlapSource::Own).unwrap_err(),
        DriveError::NotASurrogate
    );
    assert_eq!(
        drive(&p, &samples[..1], FlapSource::Own).unwrap_err(),
        DriveError::TooShort(1)
    );
    let mut back = samples.clone();
    back[2].state.time = back[1].state.time;
    assert!(matches!(
        drive(&p, &back, FlapSource::Own).unwrap_err(),
        DriveError::NotIncreasing { index: 2, .. }
    ));
}
