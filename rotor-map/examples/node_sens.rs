//! Diagnostic: a node's rate sensitivity against long-settled blade-element runs.
use sim_core::controls::AxisRig;
use sim_core::state::*;
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Model, Stick};

fn run(p: &sim_core::Params, v: Vec3, w: Vec3, settle: usize, avg: usize) -> Vec3 {
    let c_sb = p.rotor.shaft_from_body;
    let r_hub = c_sb.mul_vec(p.rotor.hub);
    let mut m = Model::new(p.clone());
    m.set_body_mode(BodyMode::Clamped);
    let mut s = *m.state();
    s.set_vec3(VEL, c_sb.tmul_vec(v - w.cross(r_hub)));
    s.set_vec3(RATE, c_sb.tmul_vec(w));
    m.set_state(s);
    let spr = p.steps_per_rev;
    for _ in 0..settle * spr { m.step(&Stick::default()).unwrap(); }
    let mut mm = Vec3::ZERO;
    for _ in 0..avg * spr {
        m.step(&Stick::default()).unwrap();
        mm += c_sb.mul_vec(m.outputs(&Stick::default()).hub_moment) * (1.0 / (avg * spr) as f64);
    }
    mm
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let map = rotor_map::file::read(std::path::Path::new(&a[1])).unwrap();
    let ix: Vec<usize> = a[2..6].iter().map(|s| s.parse().unwrap()).collect();
    let ax = &map.header.axes;
    let (mu, muz, col, cyc) = (ax.mu[ix[0]], ax.mu_z[ix[1]], ax.collective[ix[2]], ax.cyclic[ix[3]]);
    let node = map.node(ix[0], ix[1], ix[2], ix[3]);
    let sens = rotor_map::layout::SENS;
    let nq = rotor_map::layout::NQ;
    println!("map dM/dq_w = ({:.0}, {:.0}, {:.0})", node[sens + 2 * nq + 3], node[sens + 2 * nq + 4], node[sens + 2 * nq + 5]);
    let mut p = sim_core::config::load(std::path::Path::new("../configs/psh.toml")).unwrap();
    p.physics.gravity = false;
    p.physics.airframe_aero = false;
    let unit = AxisRig { bias: 0.0, gain: 1.0, lower: -10.0, upper: 10.0 };
    p.rigging.col = unit; p.rigging.lat = unit; p.rigging.lon = unit;
    p.trim = Stick { col, lat: 0.0, lon: cyc, ped: 0.0 };
    let tip = p.rotor.nominal_speed * p.rotor.radius;
    let v = Vec3::new(mu * tip, 0.0, muz * tip);
    for (settle, avg) in [(40, 4), (6, 1), (3, 1), (2, 1)] {
        let d = 0.05;
        let mp = run(&p, v, Vec3::new(0.0, d, 0.0), settle, avg);
        let mm = run(&p, v, Vec3::new(0.0, -d, 0.0), settle, avg);
        let g = (mp - mm) * (1.0 / (2.0 * d));
        println!("BE settle {settle} avg {avg}: dM/dq = ({:.0}, {:.0}, {:.0})", g.x, g.y, g.z);
    }
}
