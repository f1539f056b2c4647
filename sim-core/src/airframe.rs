//! The non-rotating airframe: fuselage, tails and tail rotor, each in its
//! local flow (body motion, wind and interference), summed about the cg.

use crate::fuselage::{flow_angles, AeroLoads};
use crate::interference::{FlowState, InterferenceTables};
use crate::params::Params;
use crate::tail_rotor::TailRotorLoads;
use crate::vec3::Vec3;

/// Each component's loads and their sum (body axes, about the cg).
#[derive(Debug, Clone, Copy, Default)]
pub struct AirframeLoads {
    pub fuselage: AeroLoads,
    pub htail: AeroLoads,
    pub vtail: AeroLoads,
    pub tail_rotor: TailRotorLoads,
    pub force: Vec3,
    pub moment: Vec3,
}

/// What the main rotor tells the interference tables.
#[derive(Debug, Clone, Copy)]
pub struct RotorWake {
    pub wake_skew: f64,
    pub a1s: f64,
    /// Induced velocity λ_i·ΩR (ft/s).
    pub induced_velocity: f64,
}

/// Airframe loads for body velocity `v_b` and rates `w_b`, wind `wind_b`
/// (body axes), air density and speed of sound, and tail-rotor pitch (rad).
pub fn loads(
    p: &Params,
    v_b: Vec3,
    w_b: Vec3,
    wind_b: Vec3,
    (rho, sound_speed): (f64, f64),
    tail_rotor_pitch: f64,
    wake: RotorWake,
) -> AirframeLoads {
    let v_rel = v_b - wind_b;
    let (alpha, beta) = flow_angles(v_rel);
    let flow = FlowState {
        alpha,
        beta,
        airspeed: v_rel.norm(),
        wake_skew: wake.wake_skew,
        a1s: wake.a1s,
        induced_velocity: wake.induced_velocity,
    };
    // Velocity of a point relative to its local air, and the q ratio there.
    let local = |loc: Vec3, tab: &InterferenceTables| {
        let (dv, qr) = tab.eval(&flow);
        (v_b + w_b.cross(loc) - wind_b - dv, qr)
    };
    let (v, qr) = local(p.fuselage.location, &p.interference.fuselage);
    let fuselage = p.fuselage.loads(v, rho, qr);
    let (v, qr) = local(p.htail.location, &p.interference.htail);
    let htail = p.htail.loads(v, rho, sound_speed, qr);
    let (v, qr) = local(p.vtail.location, &p.interference.vtail);
    let vtail = p.vtail.loads(v, rho, sound_speed, qr);
    let (v, qr) = local(p.tail_rotor.location, &p.interference.tail_rotor);
    let tail_rotor = p.tail_rotor.loads(tail_rotor_pitch, v, rho * qr);
    AirframeLoads {
        fuselage,
        htail,
        vtail,
        tail_rotor,
        force: fuselage.force + htail.force + vtail.force + tail_rotor.force,
        moment: fuselage.moment + htail.moment + vtail.moment + tail_rotor.moment,
    }
}
