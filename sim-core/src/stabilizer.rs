//! Horizontal and vertical stabilisers (FLIGHTLAB `aero2d3d`).
//!
//! A single lifting surface of given chord and span at a fuselage station,
//! with section tables `c_htail*`/`c_vtail*`. The local velocity includes
//! body rates (ω × r) and the interference velocities.

use crate::fuselage::AeroLoads;
use crate::section::{section_load, SectionTables};
use crate::vec3::{Mat3, Vec3};

#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceParams {
    /// Aerodynamic centre from the cg, body axes (ft).
    pub location: Vec3,
    /// `surface_from_body`: rows are span, chord-forward and normal axes.
    pub surface_from_body: Mat3,
    pub chord: f64,
    pub span: f64,
    /// Incidence about the span axis, leading edge toward the normal (rad).
    pub incidence: f64,
    /// Lift deficiency factor (thesis `hdefic`, `vdefic`).
    pub lift_factor: f64,
    pub tables: SectionTables,
}

impl SurfaceParams {
    /// Loads (about the cg, body axes) for the surface moving at `v`
    /// relative to the local air (body axes, ft/s).
    pub fn loads(&self, v: Vec3, rho: f64, sound_speed: f64, q_ratio: f64) -> AeroLoads {
        let w = self.surface_from_body.mul_vec(-v);
        let s = section_load(
            &self.tables,
            w.y,
            w.z,
            self.incidence,
            self.chord,
            rho * q_ratio,
            sound_speed,
            self.lift_factor,
        );
        let f_surf = Vec3::new(0.0, s.fy, s.fz) * self.span;
        let force = self.surface_from_body.tmul_vec(f_surf);
        let m_surf = Vec3::new(s.mx * self.span, 0.0, 0.0);
        let moment = self.surface_from_body.tmul_vec(m_surf) + self.location.cross(force);
        AeroLoads {
            force,
            moment,
            alpha: s.alpha,
            beta: 0.0,
            qdyn: s.qdyn,
        }
    }
}
