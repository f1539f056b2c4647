//! Criterion: one map lookup, and one model step on the map against the
//! blade-element rotor (a 6-node-per-axis map, built at the start).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rotor_map::{file, ConfigId, Resolution};
use sim_core::rotor_model::{HubQuery, RotorSurrogate};
use sim_core::vec3::Vec3;
use sim_core::{Model, Stick};
use std::path::PathBuf;
use std::sync::Arc;

fn bench_lookup(c: &mut Criterion) {
    let cfg = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs/psh.toml");
    let (p, text) = match (sim_core::config::load(&cfg), std::fs::read(&cfg)) {
        (Ok(p), Ok(t)) => (p, t),
        _ => panic!("cannot read {}", cfg.display()),
    };
    let id = ConfigId {
        file: cfg.display().to_string(),
        sha256: file::sha256_hex(&text),
    };
    let res: Resolution = match "6".parse() {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let map = match rotor_map::build(&p, &id, &res, 2, &|_, _| {}) {
        Ok(m) => Arc::new(m),
        Err(e) => panic!("{e}"),
    };
    let q = HubQuery {
        hub_air_velocity: Vec3::new(-190.0, 2.0, 20.0),
        rates: Vec3::new(0.05, -0.02, 0.1),
        collective: 0.28,
        a1s: -0.02,
        b1s: 0.05,
        azimuth: 0.3,
        hub_acceleration: Vec3::new(0.0, 0.0, 3.0),
        angular_acceleration: Vec3::new(0.2, 0.1, 0.0),
    };
    c.bench_function("map_loads", |b| {
        b.iter(|| black_box(map.loads(black_box(&q))))
    });
    c.bench_function("map_answer", |b| {
        b.iter(|| black_box(map.answer(black_box(&q))))
    });
    let mut pm = p.clone();
    pm.rotor_model = sim_core::Rotor::surrogate(&pm, map.clone());
    for (name, params) in [("step_map", pm), ("step_blade_element", p)] {
        let mut m = Model::new(params);
        let start = m.snapshot();
        let u = Stick::default();
        c.bench_function(name, |b| {
            b.iter(|| {
                if m.step(black_box(&u)).is_err() || m.frame().is_multiple_of(500) {
                    m.restore(&start);
                }
            })
        });
    }
}

criterion_group!(benches, bench_lookup);
criterion_main!(benches);
