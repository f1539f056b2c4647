//! Diagnostic: map against blade-element rotor along one axis.
use sim_core::controls::AxisRig;
use sim_core::rotor_model::RotorSurrogate;
use sim_core::state::*;
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Model, Stick};

fn be(v_hub: Vec3, col: f64, a: f64, b: f64) -> (f64, f64) {
    let mut p = sim_core::config::load(std::path::Path::new("../configs/psh.toml")).unwrap();
    p.physics.gravity = false;
    p.physics.airframe_aero = false;
    let unit = AxisRig {
        bias: 0.0,
        gain: 1.0,
        lower: -10.0,
        upper: 10.0,
    };
    p.rigging.col = unit;
    p.rigging.lat = unit;
    p.rigging.lon = unit;
    p.trim = Stick {
        col,
        lat: a,
        lon: b,
        ped: 0.0,
    };
    let c_sb = p.rotor.shaft_from_body;
    let mut m = Model::new(p.clone());
    m.set_body_mode(BodyMode::Clamped);
    let mut s = *m.state();
    s.set_vec3(VEL, c_sb.tmul_vec(v_hub));
    m.set_state(s);
    let spr = p.steps_per_rev;
    for _ in 0..48 * spr {
        m.step(&Stick::default()).unwrap();
    }
    let (mut t, mut q) = (0.0, 0.0);
    let n = 2 * spr;
    for _ in 0..n {
        m.step(&Stick::default()).unwrap();
        let o = m.outputs(&Stick::default());
        t += o.rotor_thrust / n as f64;
        q += o.shaft_torque / n as f64;
    }
    (t, q)
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let map = rotor_map::file::read(std::path::Path::new(&a[1])).unwrap();
    let axis = a[2].as_str();
    let f: Vec<f64> = a[3..].iter().map(|s| s.parse().unwrap()).collect();
    let (mut v, mut col, a1, mut b1) = (Vec3::new(f[0], f[1], f[2]), f[3], f[4], f[5]);
    for k in -6..=6 {
        let d = k as f64;
        let (v2, c2, b2) = match axis {
            "col" => (v, col + d * 0.25f64.to_radians(), b1),
            "cyc" => (v, col, b1 + d * 0.5f64.to_radians()),
            "muz" => (Vec3::new(v.x, v.y, v.z + d * 2.0), col, b1),
            _ => (Vec3::new(v.x + d * 5.0, v.y, v.z), col, b1),
        };
        let l = map.loads(&sim_core::HubQuery {
            hub_air_velocity: v2,
            rates: Vec3::ZERO,
            collective: c2,
            a1s: a1,
            b1s: b2,
            azimuth: 0.0,
            ..Default::default()
        });
        let (t, q) = be(v2, c2, a1, b2);
        println!(
            "{k:3}: BE T {t:8.1} Q {q:8.1} | map T {:8.1} Q {:8.1} | err T {:+.2}% Q {:+.2}%",
            l.thrust,
            l.shaft_torque,
            100.0 * (l.thrust / t - 1.0),
            100.0 * (l.shaft_torque / q - 1.0)
        );
    }
    let _ = (&mut v, &mut col, &mut b1);
}
