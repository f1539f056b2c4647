//! Diagnostic: blade-element hub loads at a trim against the map's.
use rotor_map::file;
use sim_core::rotor_model::RotorSurrogate;
use sim_core::trim::{trim, trimmed_model, TrimCondition, TrimOptions};
use sim_core::{BodyMode, Stick};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let map = file::read(std::path::Path::new(&args[1])).unwrap();
    let kt: f64 = args[2].parse().unwrap();
    let p = sim_core::config::load(std::path::Path::new("../configs/psh.toml")).unwrap();
    let t = trim(
        &p,
        &TrimCondition::level(kt, 90.0),
        None,
        &TrimOptions::default(),
    )
    .unwrap();
    let mut m = trimmed_model(&p, &t);
    m.set_body_mode(if std::env::var("CLAMP").is_ok() {
        BodyMode::Clamped
    } else {
        BodyMode::Held
    });
    let c_sb = p.rotor.shaft_from_body;
    let spr = p.steps_per_rev;
    let (mut f, mut mm, mut thr, mut q, mut tpp1, mut lam) = (
        sim_core::vec3::Vec3::ZERO,
        sim_core::vec3::Vec3::ZERO,
        0.0,
        0.0,
        0.0,
        0.0,
    );
    let n = 2 * spr;
    let mut qmap = None;
    for _ in 0..n {
        m.step(&Stick::default()).unwrap();
        let o = m.outputs(&Stick::default());
        f += c_sb.mul_vec(o.hub_force) * (1.0 / n as f64);
        mm += c_sb.mul_vec(o.hub_moment) * (1.0 / n as f64);
        thr += o.rotor_thrust / n as f64;
        q += o.shaft_torque / n as f64;
        tpp1 += o.tpp[1] / n as f64;
        lam += o.lambda_induced / n as f64;
        let st = m.state();
        let c_eb = st.quat().earth_from_body();
        let v_s = c_sb.mul_vec(st.vec3(sim_core::state::VEL));
        let w_s = c_sb.mul_vec(st.vec3(sim_core::state::RATE));
        let r_hub = c_sb.mul_vec(p.rotor.hub);
        let _ = c_eb;
        let sw = o.swashplate;
        qmap = Some(sim_core::HubQuery {
            hub_air_velocity: v_s + w_s.cross(r_hub),
            rates: w_s,
            collective: sw.collective,
            a1s: sw.a1s,
            b1s: sw.b1s,
            azimuth: 0.0,
            ..Default::default()
        });
    }
    let qy = qmap.unwrap();
    let l = map.loads(&qy);
    // blade weight in shaft axes
    let st = m.state();
    let g_s = c_sb.mul_vec(
        st.quat()
            .earth_from_body()
            .tmul_vec(sim_core::vec3::Vec3::Z * p.gravity),
    );
    let w = g_s * (p.rotor.blades as f64 * p.rotor.mass.mass);
    println!("query {:?}", qy);
    println!(
        "mu {:.4} mu_z {:.4}",
        (qy.hub_air_velocity.x.hypot(qy.hub_air_velocity.y))
            / (p.rotor.nominal_speed * p.rotor.radius),
        qy.hub_air_velocity.z / (p.rotor.nominal_speed * p.rotor.radius)
    );
    println!("BE  F-W {:?}\nmap F   {:?}", f - w, l.force);
    println!("BE  M {:?}\nmap M {:?}", mm, l.moment);
    println!("BE thrust {thr:.1} torque {q:.1} a1 {:.4} lam {lam:.5}\nmap thrust {:.1} torque {:.1} a1 {:.4} lam {:.5}", tpp1, l.thrust, l.shaft_torque, l.tpp[1], l.induced_inflow);
}
