//! Interference velocities and dynamic-pressure ratios (FLIGHTLAB `interfer`).
//!
//! For each of fuselage, horizontal tail, vertical tail and tail rotor:
//! a dynamic-pressure ratio and fuselage down- and sidewash against the
//! fuselage (α, β), and rotor-wash velocities against wake skew χ and
//! longitudinal flapping a1s. The thesis's tables are unity and zero apart
//! from full rotor downwash on the fuselage; real tables plug in unchanged.

use crate::table::Table2;
use crate::vec3::Vec3;

#[derive(Debug, Clone, PartialEq)]
pub struct InterferenceTables {
    /// q_local / q_free against (α, β) rad.
    pub q_ratio: Table2,
    /// Fuselage-induced downwash (+z body) and sidewash (+y body) as
    /// fractions of airspeed, against (α, β) rad.
    pub fuselage_downwash: Table2,
    pub fuselage_sidewash: Table2,
    /// Rotor wash along body x, y, z as multiples of the main-rotor induced
    /// velocity λ_i·ΩR, against (χ, a1s) rad. +z is downward.
    pub rotor_wash: [Table2; 3],
}

impl InterferenceTables {
    /// No interference at all.
    pub fn none() -> Self {
        InterferenceTables {
            q_ratio: Table2::constant(1.0),
            fuselage_downwash: Table2::constant(0.0),
            fuselage_sidewash: Table2::constant(0.0),
            rotor_wash: [
                Table2::constant(0.0),
                Table2::constant(0.0),
                Table2::constant(0.0),
            ],
        }
    }
}

/// The flow state that the interference tables are read against.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlowState {
    pub alpha: f64,
    pub beta: f64,
    pub airspeed: f64,
    pub wake_skew: f64,
    pub a1s: f64,
    /// Main-rotor induced velocity, ft/s (positive down the shaft).
    pub induced_velocity: f64,
}

impl InterferenceTables {
    /// True when the rotor-wash tables depend on wake skew or flapping, so
    /// that the tip-path plane must be known to evaluate them.
    pub fn needs_flapping(&self) -> bool {
        self.rotor_wash.iter().any(|t| t.constant_value().is_none())
    }

    /// Extra air velocity at the component (body axes, ft/s) and the
    /// dynamic-pressure ratio.
    pub fn eval(&self, f: &FlowState) -> (Vec3, f64) {
        let q = self.q_ratio.eval(f.alpha, f.beta);
        let fus = Vec3::new(
            0.0,
            self.fuselage_sidewash.eval(f.alpha, f.beta),
            self.fuselage_downwash.eval(f.alpha, f.beta),
        ) * f.airspeed;
        let [x, y, z] = &self.rotor_wash;
        let rw = Vec3::new(
            x.eval(f.wake_skew, f.a1s),
            y.eval(f.wake_skew, f.a1s),
            z.eval(f.wake_skew, f.a1s),
        ) * f.induced_velocity;
        (fus + rw, q)
    }
}
