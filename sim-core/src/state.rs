//! The model's integrated state as one flat vector.
//!
//! A flat array keeps the integrator, snapshots and finite-difference
//! linearisation trivial and allocation-free. Named accessors give meaning.

use crate::inflow::MAX_INFLOW_STATES;
use crate::vec3::{Quat, Vec3};

/// Most blades a rotor may have.
pub const MAX_BLADES: usize = 8;
/// Slots per blade: flap β, lag ζ, β̇, ζ̇.
pub const PER_BLADE: usize = 4;

pub const POS: usize = 0; // NED position of the cg, ft (3)
pub const QUAT: usize = 3; // earth_from_body quaternion (4)
pub const VEL: usize = 7; // body-axis velocity u v w, ft/s (3)
pub const RATE: usize = 10; // body rates p q r, rad/s (3)
pub const AZIMUTH: usize = 13; // blade-1 azimuth ψ, rad
pub const ROTOR_SPEED: usize = 14; // Ω, rad/s
pub const INFLOW: usize = 15; // inflow states (MAX_INFLOW_STATES)
pub const YAW_FILTER: usize = INFLOW + MAX_INFLOW_STATES; // SOLO filter x, ẋ
pub const BLADES: usize = YAW_FILTER + 2;
/// Length of the state vector.
pub const N_STATES: usize = BLADES + PER_BLADE * MAX_BLADES;

/// Index of blade `i`'s slot `k` (0 flap, 1 lag, 2 flap rate, 3 lag rate).
#[inline]
pub const fn blade(i: usize, k: usize) -> usize {
    BLADES + PER_BLADE * i + k
}

/// The whole integrated state. `Copy` so that snapshots are cheap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateVector {
    pub time: f64,
    pub x: [f64; N_STATES],
}

impl Default for StateVector {
    fn default() -> Self {
        let mut x = [0.0; N_STATES];
        x[QUAT] = 1.0;
        StateVector { time: 0.0, x }
    }
}

impl StateVector {
    #[inline]
    pub fn vec3(&self, at: usize) -> Vec3 {
        Vec3::new(self.x[at], self.x[at + 1], self.x[at + 2])
    }
    #[inline]
    pub fn set_vec3(&mut self, at: usize, v: Vec3) {
        self.x[at] = v.x;
        self.x[at + 1] = v.y;
        self.x[at + 2] = v.z;
    }
    #[inline]
    pub fn quat(&self) -> Quat {
        Quat {
            w: self.x[QUAT],
            x: self.x[QUAT + 1],
            y: self.x[QUAT + 2],
            z: self.x[QUAT + 3],
        }
    }
    #[inline]
    pub fn set_quat(&mut self, q: Quat) {
        self.x[QUAT] = q.w;
        self.x[QUAT + 1] = q.x;
        self.x[QUAT + 2] = q.y;
        self.x[QUAT + 3] = q.z;
    }
    pub fn position_ned(&self) -> Vec3 {
        self.vec3(POS)
    }
    pub fn velocity_body(&self) -> Vec3 {
        self.vec3(VEL)
    }
    pub fn rates_body(&self) -> Vec3 {
        self.vec3(RATE)
    }
    /// Roll, pitch, yaw (rad).
    pub fn euler(&self) -> (f64, f64, f64) {
        self.quat().to_euler()
    }
    pub fn flap(&self, i: usize) -> f64 {
        self.x[blade(i, 0)]
    }
    pub fn lag(&self, i: usize) -> f64 {
        self.x[blade(i, 1)]
    }
    pub fn inflow(&self) -> [f64; MAX_INFLOW_STATES] {
        let mut a = [0.0; MAX_INFLOW_STATES];
        a.copy_from_slice(&self.x[INFLOW..INFLOW + MAX_INFLOW_STATES]);
        a
    }
    /// Name of state slot `i`, for error messages and linear-model output.
    pub fn name(i: usize) -> String {
        const FIXED: [&str; 20] = [
            "north_ft",
            "east_ft",
            "down_ft",
            "q0",
            "q1",
            "q2",
            "q3",
            "u_fps",
            "v_fps",
            "w_fps",
            "p_rps",
            "q_rps",
            "r_rps",
            "azimuth_rad",
            "rotor_speed_rps",
            "inflow0",
            "inflow1",
            "inflow2",
            "yaw_filter",
            "yaw_filter_rate",
        ];
        if i < BLADES {
            FIXED[i].to_string()
        } else {
            let b = (i - BLADES) / PER_BLADE + 1;
            let k =
                ["flap_rad", "lag_rad", "flap_rate_rps", "lag_rate_rps"][(i - BLADES) % PER_BLADE];
            format!("blade{b}_{k}")
        }
    }
}
