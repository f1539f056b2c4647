//! Fuselage aerodynamics (FLIGHTLAB `aero3ds`), from `c_wfaero.exc`.
//!
//! Tables give forces and moments divided by dynamic pressure: lift, drag
//! (ft²) and pitching moment (ft³) against angle of attack; side force (ft²),
//! rolling and yawing moment (ft³) against sideslip. High-resolution ±25°
//! tables hand over to ±90° tables (built by the thesis with `odli`).
//!
//! Angles follow FLIGHTLAB's `aero3ds`: α = atan2(w, u) ∈ (−180°, 180°] and
//! β = asin(v/V) ∈ [−90°, 90°], so every flow direction has one (α, β) and
//! the loads stay continuous through vertical flow (hover in the downwash).
//! The α tables cover ±90° and hold their end values beyond, as FLIGHTLAB's
//! tables do: flight backwards faster than the vertical flow (|α| > 90°) is
//! outside the thesis's data. Holding (rather than mirroring) keeps the loads
//! continuous through α = ±90°, where `odli` leaves L/q nonzero and the
//! hovering fuselage sits in the downwash.

use crate::table::Table1;
use crate::vec3::Vec3;

/// One quantity's high- and low-resolution tables and their hand-over angle.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitTable {
    pub switch_rad: f64,
    pub high: Table1,
    pub low: Table1,
}

impl SplitTable {
    #[inline]
    pub fn eval(&self, a: f64) -> f64 {
        if a.abs() <= self.switch_rad {
            self.high.eval(a)
        } else {
            self.low.eval(a)
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct FuselageParams {
    /// Aerodynamic reference point from the cg, body axes (ft).
    pub location: Vec3,
    pub lift: SplitTable,
    pub drag: SplitTable,
    pub pitch: SplitTable,
    pub side: SplitTable,
    pub roll: SplitTable,
    pub yaw: SplitTable,
}

/// Loads on the fuselage, about the cg, body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroLoads {
    pub force: Vec3,
    pub moment: Vec3,
    pub alpha: f64,
    pub beta: f64,
    pub qdyn: f64,
}

/// Angle of attack atan2(w, u) and sideslip asin(v/|v|) of a velocity.
pub fn flow_angles(v: Vec3) -> (f64, f64) {
    let vv = v.norm();
    if vv < 1e-9 {
        return (0.0, 0.0);
    }
    (
        crate::fastmath::atan2(v.z, v.x),
        (v.y / vv).clamp(-1.0, 1.0).asin(),
    )
}

impl FuselageParams {
    /// Loads for the reference point moving at `v` relative to the air
    /// (body axes, ft/s) in air of density `rho`, with dynamic-pressure ratio
    /// `q_ratio` from the interference tables.
    pub fn loads(&self, v: Vec3, rho: f64, q_ratio: f64) -> AeroLoads {
        let vv = v.norm();
        if vv < 1e-6 {
            return AeroLoads::default();
        }
        let (alpha, beta) = flow_angles(v);
        let q = 0.5 * rho * vv * vv * q_ratio;
        let lift = q * self.lift.eval(alpha);
        let drag = q * self.drag.eval(alpha);
        let side = q * self.side.eval(beta);
        let m = Vec3::new(
            q * self.roll.eval(beta),
            q * self.pitch.eval(alpha),
            q * self.yaw.eval(beta),
        );
        let vhat = v * (1.0 / vv);
        // Perpendicular to the flow's projection on the x–z plane, "up":
        // (sin α, 0, −cos α) with α = atan2(w, u), without the trigonometry.
        let vxz = (v.x * v.x + v.z * v.z).sqrt();
        let lift_dir = if vxz > 1e-9 {
            Vec3::new(v.z / vxz, 0.0, -v.x / vxz)
        } else {
            Vec3::new(0.0, 0.0, -1.0)
        };
        let force = lift_dir * lift - vhat * drag + Vec3::Y * side;
        AeroLoads {
            force,
            moment: m + self.location.cross(force),
            alpha,
            beta,
            qdyn: q,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Breakpoints;

    fn lin(slope: f64, c: f64) -> SplitTable {
        let x = Breakpoints::linspace(-std::f64::consts::PI, std::f64::consts::PI, 3).unwrap();
        let y: Vec<f64> = x.values().iter().map(|a| c + slope * a).collect();
        let t = Table1::new(x, y).unwrap();
        SplitTable {
            switch_rad: 0.4,
            high: t.clone(),
            low: t,
        }
    }

    fn fus() -> FuselageParams {
        FuselageParams {
            location: Vec3::ZERO,
            lift: lin(10.0, 0.0),
            drag: lin(0.0, 20.0),
            pitch: lin(0.0, 0.0),
            side: lin(-10.0, 0.0),
            roll: lin(0.0, 0.0),
            yaw: lin(-50.0, 0.0),
        }
    }

    #[test]
    fn drag_opposes_motion_and_lift_is_up() {
        let f = fus();
        let l = f.loads(Vec3::new(200.0, 0.0, 0.0), 0.002377, 1.0);
        let q = 0.5 * 0.002377 * 200.0f64.powi(2);
        assert!((l.force.x + 20.0 * q).abs() < 1e-9);
        let l2 = f.loads(Vec3::new(200.0, 0.0, 20.0), 0.002377, 1.0);
        assert!(l2.force.z < l.force.z, "positive α gives upward (−z) lift");
    }

    #[test]
    fn drag_opposes_motion_backwards_too() {
        let f = fus();
        let behind = f.loads(Vec3::new(-100.0, 0.0, 0.0), 0.002377, 1.0);
        assert!(behind.force.x > 0.0 && (behind.alpha - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn loads_are_continuous_through_vertical_flow() {
        // Hover in the downwash: the body moves up through the air.
        let f = fus();
        let a = f.loads(Vec3::new(1e-3, 0.0, -40.0), 0.002377, 1.0);
        let b = f.loads(Vec3::new(-1e-3, 1e-3, -40.0), 0.002377, 1.0);
        assert!(
            (a.force - b.force).norm() < 1e-2,
            "{:?} vs {:?}",
            a.force,
            b.force
        );
    }
}
