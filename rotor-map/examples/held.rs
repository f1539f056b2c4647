//! Diagnostic: body accelerations with a body rate held, both rotors.
use sim_core::state::*;
use sim_core::trim::{trim, trimmed_model, TrimCondition, TrimOptions};
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Stick};

fn acc(p: &sim_core::Params, t: &sim_core::trim::TrimResult, w: Vec3) -> [f64; 6] {
    let mut m = trimmed_model(p, t);
    m.set_body_mode(BodyMode::Held);
    let mut s = *m.state();
    s.set_vec3(RATE, s.vec3(RATE) + w);
    m.set_state(s);
    let spr = p.steps_per_rev;
    for _ in 0..30 * spr { m.step(&Stick::default()).unwrap(); }
    let n = 2 * spr;
    let (mut hm, mut hf, mut aa) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
    for _ in 0..n {
        m.step(&Stick::default()).unwrap();
        let o = m.outputs(&Stick::default());
        hm += o.hub_moment * (1.0 / n as f64);
        hf += o.hub_force * (1.0 / n as f64);
        aa += o.body_ang_accel * (1.0 / n as f64);
    }
    [hm.x, hm.y, hm.z, aa.x, aa.y, aa.z]
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let cfg = std::path::Path::new("../configs/psh.toml");
    let pb = sim_core::config::load(cfg).unwrap();
    let mut pm = pb.clone();
    rotor_map::install(&mut pm, std::path::Path::new(&a[1]), cfg).unwrap();
    for (name, p) in [("BE", &pb), ("map", &pm)] {
        let t = trim(p, &TrimCondition::level(115.0, 90.0), None, &TrimOptions::default()).unwrap();
        let a0 = acc(p, &t, Vec3::ZERO);
        for (k, w) in [("p", Vec3::X), ("q", Vec3::Y), ("r", Vec3::Z)] {
            let d = 0.05;
            let ap = acc(p, &t, w * d);
            let am = acc(p, &t, w * -d);
            let der: Vec<String> = (0..6).map(|i| format!("{:9.2}", (ap[i] - am[i]) / (2.0 * d))).collect();
            println!("{name} d(hubM xyz, pdot,qdot,rdot)/d{k}: {}", der.join(" "));
        }
        let _ = a0;
    }
}
