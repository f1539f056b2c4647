//! Criterion benches: one full model step, and the rotor alone (hub held,
//! airframe aerodynamics off), at the thesis's 24 steps per revolution.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use sim_core::{BodyMode, Model, Stick};
use std::path::PathBuf;

fn psh() -> sim_core::Params {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs/psh.toml");
    match sim_core::config::load(&path) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

fn bench_step(c: &mut Criterion) {
    let mut m = Model::new(psh());
    let start = m.snapshot();
    let u = Stick::default();
    c.bench_function("model_step_24_per_rev", |b| {
        b.iter(|| {
            if m.step(black_box(&u)).is_err() || m.frame().is_multiple_of(500) {
                m.restore(&start);
            }
        })
    });
    let mut p = psh();
    p.physics.airframe_aero = false;
    let mut r = Model::new(p);
    r.set_body_mode(BodyMode::Clamped);
    let start = r.snapshot();
    c.bench_function("rotor_alone_step_24_per_rev", |b| {
        b.iter(|| {
            if r.step(black_box(&u)).is_err() || r.frame().is_multiple_of(500) {
                r.restore(&start);
            }
        })
    });
    let p = psh();
    let v = sim_core::vec3::Vec3::new(190.0, 0.0, 5.0);
    let w = sim_core::vec3::Vec3::new(0.01, 0.02, 0.0);
    let wake = sim_core::airframe::RotorWake {
        wake_skew: 1.4,
        a1s: 0.02,
        induced_velocity: 10.0,
    };
    c.bench_function("airframe_loads", |b| {
        b.iter(|| {
            black_box(sim_core::airframe::loads(
                black_box(&p),
                black_box(v),
                w,
                sim_core::vec3::Vec3::ZERO,
                (0.002377, 1116.0),
                0.1,
                wake,
            ))
        })
    });
    let m2 = Model::new(psh());
    c.bench_function("model_derivative", |b| {
        b.iter(|| black_box(m2.derivative(black_box(&u))))
    });
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
