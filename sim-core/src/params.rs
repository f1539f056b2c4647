//! The complete, validated parameter set of one vehicle.
//!
//! Built from a config file by [`crate::config`]; every component reads its
//! own part. Values are in ft, slug, s and rad.

use crate::controls::{Rigging, SecondOrderFilter, Stick};
use crate::fuselage::FuselageParams;
use crate::inflow::UniformMomentum;
use crate::interference::InterferenceTables;
use crate::rotor::RotorParams;
use crate::rotor_model::Rotor;
use crate::stabilizer::SurfaceParams;
use crate::tail_rotor::TailRotorParams;
use crate::vec3::{Mat3, Vec3};

/// How the rotor speed is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drivetrain {
    /// Constant rotor speed (the thesis's drivetrain group).
    Governed,
    /// Rotor speed is a degree of freedom driven by `engine_torque` (ft·lb);
    /// with zero torque the rotor free-wheels (used for conservation tests).
    /// `inertia` (slug·ft²) is the drivetrain's polar inertia referred to
    /// the rotor shaft; without it the collective-lag/shaft mode is stiff.
    FreeWheel { engine_torque: f64, inertia: f64 },
}

/// Switches for testing parts of the physics in isolation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physics {
    pub rotor_aero: bool,
    pub airframe_aero: bool,
    pub gravity: bool,
    pub lag_damper: bool,
}

impl Default for Physics {
    fn default() -> Self {
        Physics {
            rotor_aero: true,
            airframe_aero: true,
            gravity: true,
            lag_damper: true,
        }
    }
}

/// Per-component interference tables.
#[derive(Debug, Clone, PartialEq)]
pub struct Interference {
    pub fuselage: InterferenceTables,
    pub htail: InterferenceTables,
    pub vtail: InterferenceTables,
    pub tail_rotor: InterferenceTables,
}

impl Interference {
    /// True when any component's rotor-wash tables vary with flapping.
    pub fn needs_flapping(&self) -> bool {
        [&self.fuselage, &self.htail, &self.vtail, &self.tail_rotor]
            .iter()
            .any(|t| t.needs_flapping())
    }
}

/// Where a run starts when no state is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialCondition {
    /// True airspeed along the body x axis before pitching (ft/s).
    pub airspeed: f64,
    pub altitude: f64,
    pub pitch: f64,
    pub roll: f64,
    pub heading: f64,
    /// Initial coning guess (rad).
    pub coning: f64,
    /// Initial induced inflow ratio.
    pub inflow: f64,
}

/// Installed engine ratings at sea level, standard day (for plots and
/// performance checks; the drivetrain itself is governed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineLimits {
    pub count: usize,
    /// Per engine, shaft horsepower.
    pub takeoff_hp: f64,
    pub intermediate_hp: f64,
    pub max_continuous_hp: f64,
    pub installation_efficiency: f64,
}

impl EngineLimits {
    /// Installed power of all engines at a per-engine rating (hp).
    pub fn installed(&self, per_engine_hp: f64) -> f64 {
        per_engine_hp * self.count as f64 * self.installation_efficiency
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    pub name: String,
    pub gravity: f64,
    /// Fuselage (non-rotor) mass, slug, at the reference cg.
    pub fuselage_mass: f64,
    /// Fuselage inertia about the cg, body axes (slug·ft²).
    pub inertia: Mat3,
    pub rotor: RotorParams,
    /// Which main rotor flies: the blade-element rotor described by
    /// `rotor`, or a surrogate built from it.
    pub rotor_model: Rotor,
    pub fuselage: FuselageParams,
    pub htail: SurfaceParams,
    pub vtail: SurfaceParams,
    pub tail_rotor: TailRotorParams,
    pub inflow: UniformMomentum,
    pub interference: Interference,
    pub rigging: Rigging,
    pub yaw_filter: SecondOrderFilter,
    pub drivetrain: Drivetrain,
    pub steps_per_rev: usize,
    /// Ground elevation (ft above sea level) for ground effect.
    pub ground_altitude: f64,
    /// Steady wind, NED (ft/s).
    pub wind_ned: Vec3,
    pub physics: Physics,
    /// Trim offsets (Xatrm, Xbtrm, Xctrm, Xptrm), inches.
    pub trim: Stick,
    pub initial: InitialCondition,
    pub engines: EngineLimits,
}

impl Params {
    /// Integration step: one rotor revolution over `steps_per_rev`.
    pub fn dt(&self) -> f64 {
        std::f64::consts::TAU / (self.rotor.nominal_speed * self.steps_per_rev as f64)
    }
    /// Gross mass: fuselage plus blades (slug).
    pub fn gross_mass(&self) -> f64 {
        self.fuselage_mass + self.rotor.blades as f64 * self.rotor.mass.mass
    }
}
