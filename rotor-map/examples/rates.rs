//! Diagnostic: hub loads under steady body rates, map against blade-element.
use sim_core::controls::AxisRig;
use sim_core::rotor_model::RotorSurrogate;
use sim_core::state::*;
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Model, Stick};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let map = rotor_map::file::read(std::path::Path::new(&a[1])).unwrap();
    let f: Vec<f64> = a[2..].iter().map(|s| s.parse().unwrap()).collect();
    let v_hub = Vec3::new(f[0], f[1], f[2]);
    let (col, aa, bb) = (f[3], f[4], f[5]);
    let w = Vec3::new(f[6], f[7], f[8]);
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
        lat: aa,
        lon: bb,
        ped: 0.0,
    };
    let c_sb = p.rotor.shaft_from_body;
    let r_hub = c_sb.mul_vec(p.rotor.hub);
    let mut m = Model::new(p.clone());
    m.set_body_mode(BodyMode::Clamped);
    let mut s = *m.state();
    s.set_vec3(VEL, c_sb.tmul_vec(v_hub - w.cross(r_hub)));
    s.set_vec3(RATE, c_sb.tmul_vec(w));
    m.set_state(s);
    let spr = p.steps_per_rev;
    for _ in 0..40 * spr {
        m.step(&Stick::default()).unwrap();
    }
    let (mut ff, mut mm) = (Vec3::ZERO, Vec3::ZERO);
    let n = 2 * spr;
    for _ in 0..n {
        m.step(&Stick::default()).unwrap();
        let o = m.outputs(&Stick::default());
        ff += c_sb.mul_vec(o.hub_force) * (1.0 / n as f64);
        mm += c_sb.mul_vec(o.hub_moment) * (1.0 / n as f64);
    }
    let l = map.loads(&sim_core::HubQuery {
        hub_air_velocity: v_hub,
        rates: w,
        collective: col,
        a1s: aa,
        b1s: bb,
        azimuth: 0.0,
        ..Default::default()
    });
    println!(
        "BE  F {:8.1} {:8.1} {:8.1}  M {:9.1} {:9.1} {:9.1}",
        ff.x, ff.y, ff.z, mm.x, mm.y, mm.z
    );
    println!(
        "map F {:8.1} {:8.1} {:8.1}  M {:9.1} {:9.1} {:9.1}",
        l.force.x, l.force.y, l.force.z, l.moment.x, l.moment.y, l.moment.z
    );
}
