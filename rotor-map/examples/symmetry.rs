//! Diagnostic: the clamped blade-element rotor under a turn of the inputs
//! about the shaft, against the map.
use sim_core::controls::AxisRig;
use sim_core::rotor_model::RotorSurrogate;
use sim_core::state::*;
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Model, Stick};

fn clamped(v_hub: Vec3, col: f64, a: f64, b: f64) -> (Vec3, Vec3, f64) {
    run(v_hub, col, a, b, false, BodyMode::Clamped)
}

fn run(v_hub: Vec3, col: f64, a: f64, b: f64, gravity: bool, mode: BodyMode) -> (Vec3, Vec3, f64) {
    let mut p = sim_core::config::load(std::path::Path::new("../configs/psh.toml")).unwrap();
    p.physics.gravity = gravity;
    p.physics.airframe_aero = std::env::var("AF").is_ok();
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
    m.set_body_mode(mode);
    let mut s = *m.state();
    s.set_vec3(VEL, c_sb.tmul_vec(v_hub));
    m.set_state(s);
    let spr = p.steps_per_rev;
    let settle: usize = std::env::var("SETTLE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12);
    for r in 0..settle {
        if (r == 1 || r == 2 || r == 3) && std::env::var("EQ").is_ok() {
            rotor_map::build::equilibrate_collective_lag(&mut m);
        }
        for _ in 0..spr {
            m.step(&Stick::default()).unwrap();
        }
    }
    let (mut f, mut mm, mut t) = (Vec3::ZERO, Vec3::ZERO, 0.0);
    let n = 2 * spr;
    for _ in 0..n {
        m.step(&Stick::default()).unwrap();
        let o = m.outputs(&Stick::default());
        f += c_sb.mul_vec(o.hub_force) * (1.0 / n as f64);
        mm += c_sb.mul_vec(o.hub_moment) * (1.0 / n as f64);
        t += o.rotor_thrust / n as f64;
    }
    (f, mm, t)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let map = rotor_map::file::read(std::path::Path::new(&args[1])).unwrap();
    let v = Vec3::new(-201.40, 0.638, 23.79);
    let (col, a, b) = (0.29946, -0.027307, 0.059264);
    println!("BE  fwd  {:?}", clamped(v, col, a, b));
    println!("BE  grav {:?}", run(v, col, a, b, true, BodyMode::Clamped));
    println!("BE  held {:?}", run(v, col, a, b, false, BodyMode::Held));
    println!(
        "BE  turn {:?}",
        clamped(Vec3::new(-v.x, -v.y, v.z), col, -a, -b)
    );
    let l = map.loads(&sim_core::HubQuery {
        hub_air_velocity: v,
        rates: Vec3::ZERO,
        collective: col,
        a1s: a,
        b1s: b,
        azimuth: 0.0,
        ..Default::default()
    });
    println!("map      {:?} {:?} {}", l.force, l.moment, l.thrust);
    // Linear-interpolation error over a half spacing h on each axis:
    // (f(x−h) + f(x+h))/2 − f(x).
    let t0 = clamped(v, col, a, b).2;
    let tip = 650.0;
    for (name, h) in [
        ("mu", 0.02),
        ("mu_z", 0.01),
        ("col", 0.0172),
        ("cyc", 0.0362),
    ] {
        let f = |sgn: f64| match name {
            "mu" => clamped(Vec3::new(v.x - sgn * h * tip, v.y, v.z), col, a, b).2,
            "mu_z" => clamped(Vec3::new(v.x, v.y, v.z + sgn * h * tip), col, a, b).2,
            "col" => clamped(v, col + sgn * h, a, b).2,
            _ => clamped(v, col, a, b + sgn * h).2,
        };
        println!(
            "{name}: curvature error in thrust {:.1} lb",
            0.5 * (f(1.0) + f(-1.0)) - t0
        );
    }
}
