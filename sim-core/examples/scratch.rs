use sim_core::*;
fn main() {
    let mut m = Model::from_config("configs/psh.toml").unwrap_or_else(|e| panic!("{e}"));
    let p = m.params().clone();
    println!("blade m={:.4} slug ({:.1} lb) s1={:.2} s2={:.1}", p.rotor.mass.mass, p.rotor.mass.mass*32.2, p.rotor.mass.s1, p.rotor.mass.s2);
    println!("lock {:.3} nu_flap {:.4} nu_lag {:.4}", p.rotor.lock_number(0.00237689, 6.0), p.rotor.flap_frequency_per_rev(), p.rotor.lag_frequency_per_rev());
    println!("stops lat {:?} lon {:?} col {:?} ped {:?}", p.rigging.lat.stops(), p.rigging.lon.stops(), p.rigging.col.stops(), p.rigging.ped.stops());
    println!("dt {}", m.dt());
    for seg in &p.rotor.segments { println!("{:?}", seg); }
    let o = m.outputs(&Stick::default());
    println!("T {:.0} Q {:.0} P {:.0} hp  ct {:.5} acc {:?} ang {:?}", o.rotor_thrust, o.shaft_torque, o.shaft_power/550.0, o.ct, o.body_accel, o.body_ang_accel);
    println!("fus {:?}\nht {:?}\nvt {:?}\ntr {:?}", o.fuselage.force, o.htail.force, o.vtail.force, o.tail_rotor);
    for k in 0..500 {
        if let Err(e) = m.step(&Stick::default()) { println!("{e}"); break; }
        if k % 50 == 0 {
            let o = m.outputs(&Stick::default());
            let (ph, th, ps) = m.euler();
            println!("t {:.2} uvw {:?} pqr {:?} att {:.1} {:.1} {:.1} T {:.0} P {:.0}hp tpp {:.2?} lam {:.4} tr {:.0}", m.time(), m.state().velocity_body(), m.state().rates_body(), ph.to_degrees(), th.to_degrees(), ps.to_degrees(), o.rotor_thrust, o.shaft_power/550.0, o.tpp.map(|v| v.to_degrees()), o.lambda_induced, o.tail_rotor.thrust);
        }
    }
}
