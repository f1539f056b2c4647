//! Diagnostic: one map node against a long-settled blade-element rotor.
use sim_core::controls::AxisRig;
use sim_core::state::*;
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Model, Stick};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let map = rotor_map::file::read(std::path::Path::new(&a[1])).unwrap();
    let ix: Vec<usize> = a[2..6].iter().map(|s| s.parse().unwrap()).collect();
    let ax = &map.header.axes;
    let (mu, muz, col, cyc) = (
        ax.mu[ix[0]],
        ax.mu_z[ix[1]],
        ax.collective[ix[2]],
        ax.cyclic[ix[3]],
    );
    println!(
        "node mu {mu:.4} mu_z {muz:.4} col {:.2} cyc {:.2}",
        col.to_degrees(),
        cyc.to_degrees()
    );
    let v = map.node(ix[0], ix[1], ix[2], ix[3]);
    println!(
        "map  F ({:.1}, {:.1}, {:.1}) M ({:.1}, {:.1}, {:.1}) T {:.1} Q {:.1}",
        v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[8]
    );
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
        lat: 0.0,
        lon: cyc,
        ped: 0.0,
    };
    let c_sb = p.rotor.shaft_from_body;
    let tip = p.rotor.nominal_speed * p.rotor.radius;
    let mut m = Model::new(p.clone());
    m.set_body_mode(BodyMode::Clamped);
    let mut s = *m.state();
    s.set_vec3(VEL, c_sb.tmul_vec(Vec3::new(mu * tip, 0.0, muz * tip)));
    m.set_state(s);
    let spr = p.steps_per_rev;
    for settle in [48usize] {
        let mut mm = m.clone();
        for _ in 0..settle * spr {
            mm.step(&Stick::default()).unwrap();
        }
        let (mut f, mut q, mut t) = (Vec3::ZERO, Vec3::ZERO, 0.0);
        let n = 4 * spr;
        for _ in 0..n {
            mm.step(&Stick::default()).unwrap();
            let o = mm.outputs(&Stick::default());
            f += c_sb.mul_vec(o.hub_force) * (1.0 / n as f64);
            q += c_sb.mul_vec(o.hub_moment) * (1.0 / n as f64);
            t += o.rotor_thrust / n as f64;
        }
        println!(
            "BE{settle:3} F ({:.1}, {:.1}, {:.1}) M ({:.1}, {:.1}, {:.1}) T {:.1}",
            f.x, f.y, f.z, q.x, q.y, q.z, t
        );
    }
}
