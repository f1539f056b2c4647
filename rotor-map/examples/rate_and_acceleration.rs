//! How the blade-element rotor's answer to a hub roll acceleration depends
//! on the roll rate it meets it at (docs/ROTOR_MAP_LOG.md, *Session 29*).
//!
//! Why: a rotor map holds the answer to rates and accelerations as slopes
//! taken at zero rate. Session 28 found the clamped rotor at a steady roll
//! rate and the same rotor on the held vehicle 440 ft·lb of roll moment
//! apart. The held vehicle differs only in that its blades feel the body's
//! would-be accelerations, so this measures that answer at nonzero rates.
//!
//! `cargo run --release -p rotor-map --example rate_and_acceleration -- [CONFIG] [KT]`
//! (run from the repository root; defaults configs/psh.toml, 115 kt).

use sim_core::settled_parts::revolution_mean;
use sim_core::trim::{trim, trimmed_model, TrimCondition, TrimOptions};
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Model, Stick};
use std::error::Error;

/// Revolutions settled before the one-revolution mean.
const SETTLE_REVS: usize = 12;

/// One-revolution means after the settle: body accelerations (body axes)
/// and the hub force and moment (body axes).
struct Settled {
    acc: [f64; 6],
    force: Vec3,
    moment: Vec3,
}

fn settled(m: &mut Model) -> Result<Settled, Box<dyn Error>> {
    let mean = revolution_mean(m, &Stick::default(), SETTLE_REVS, |o| {
        let [a0, a1, a2, a3, a4, a5] = o.accelerations();
        let (f, l) = (o.hub_force, o.hub_moment);
        [a0, a1, a2, a3, a4, a5, f.x, f.y, f.z, l.x, l.y, l.z]
    })?;
    let v = |k: usize| Vec3::new(mean[k], mean[k + 1], mean[k + 2]);
    Ok(Settled {
        acc: std::array::from_fn(|k| mean[k]),
        force: v(6),
        moment: v(9),
    })
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let config = args.get(1).map_or("configs/psh.toml", String::as_str);
    let speed: f64 = args.get(2).map_or(Ok(115.0), |s| s.parse())?;
    let p = sim_core::config::load(std::path::Path::new(config))?;
    let t = trim(
        &p,
        &TrimCondition::level(speed, p.initial.altitude),
        None,
        &TrimOptions::default(),
    )?;
    let base = trimmed_model(&p, &t);
    let c_sb = p.rotor.shaft_from_body;
    // The trim with `dp` (rad/s) added to the body roll rate, in `mode`.
    let at = |dp: f64, mode: BodyMode| {
        let mut m = base.clone();
        let mut s = *base.state();
        s.x[sim_core::state::RATE] += dp;
        m.set_state(s);
        m.set_body_mode(mode);
        settled(&mut m)
    };
    // Hub accelerations (V̇, ω̇ in shaft axes) from body-axis ones.
    let accelerating = |a: &[f64; 6]| {
        let v = c_sb.mul_vec(Vec3::new(a[0], a[1], a[2]));
        let w = c_sb.mul_vec(Vec3::new(a[3], a[4], a[5]));
        BodyMode::Accelerating([v.x, v.y, v.z, w.x, w.y, w.z])
    };

    // The blades' weight: the map's build leaves it out (a clamped hub, no
    // gravity). Held, blades and body fall together, so the held vehicle
    // does not feel it; on a clamped hub it flaps the blades.
    let clamped_without_weight = {
        let mut q = base.params().clone();
        q.physics.gravity = false;
        let mut m = Model::new(q);
        m.set_state(*base.state());
        m.set_body_mode(BodyMode::Clamped);
        settled(&mut m)?
    };
    let (held, clamped) = (at(0.0, BodyMode::Held)?, at(0.0, BodyMode::Clamped)?);
    println!(
        "{speed} kt trim, hub moment Mx (ft·lb): held {:+.1}, clamped {:+.1}, clamped without the blades' weight {:+.1}",
        held.moment.x, clamped.moment.x, clamped_without_weight.moment.x
    );
    let up = 1.0;
    let lifted = at(0.0, accelerating(&[0.0, 0.0, -up, 0.0, 0.0, 0.0]))?;
    println!(
        "  the clamped hub's ΔMx per ft/s² of upward acceleration: {:+.2} (times g: {:+.1})",
        (lifted.moment.x - clamped.moment.x) / up,
        (lifted.moment.x - clamped.moment.x) / up * p.gravity
    );

    let dp = 0.471;
    println!(
        "{speed} kt trim, roll rate {dp:+.3} rad/s added; ΔMx in ft·lb, ΔFz in lb (body axes)"
    );
    let (h0, h1) = (at(0.0, BodyMode::Held)?, at(dp, BodyMode::Held)?);
    let (c0, c1) = (at(0.0, BodyMode::Clamped)?, at(dp, BodyMode::Clamped)?);
    println!(
        "  held vehicle: ΔMx {:+8.1}  (its ṗ {:+.3} rad/s²); clamped hub: ΔMx {:+8.1}",
        h1.moment.x - h0.moment.x,
        h1.acc[3] - h0.acc[3],
        c1.moment.x - c0.moment.x
    );
    let a_dp = at(dp, accelerating(&h1.acc))?;
    let a_0 = at(0.0, accelerating(&h1.acc))?;
    println!(
        "  answer to the held accelerations: ΔMx {:+8.1} at the rate, {:+8.1} at zero rate",
        a_dp.moment.x - c1.moment.x,
        a_0.moment.x - c0.moment.x
    );
    println!("roll-acceleration answer ΔMx/ṗ (ft·lb per rad/s²) and ΔFz/ṗ (lb per rad/s²):");
    for rate in [-0.47, -0.235, 0.0, 0.235, 0.47] {
        let c = at(rate, BodyMode::Clamped)?;
        let mut line = format!("  p {rate:+.3} rad/s:");
        for pdot in [-3.0, -1.5, -0.5, 0.5, 1.5, 3.0] {
            let a = at(rate, accelerating(&[0.0, 0.0, 0.0, pdot, 0.0, 0.0]))?;
            line += &format!(
                "  ṗ {pdot:+.1}: {:+7.1} {:+6.1}",
                (a.moment.x - c.moment.x) / pdot,
                (a.force.z - c.force.z) / pdot
            );
        }
        println!("{line}");
    }
    Ok(())
}
