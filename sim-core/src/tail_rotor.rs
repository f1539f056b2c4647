//! Tail rotor: Bailey's simplified rotor (NACA Report 716), FLIGHTLAB `bailey`.
//!
//! A quasi-static rotor with no flapping dynamics: thrust from the closed
//! blade-element integrals with tip loss B, inflow from momentum theory
//! solved each call, pitch–flap coupling through δ3 acting on the coning
//! that the thrust produces, and a blockage factor for the fin.
//!
//! With λ = μ_z + λ_i the inflow through the disc (against the thrust):
//!   C_T = σa/2 · [θ₀(B³/3 + Bμ²/2) + θ_tw(B⁴/4 + B²μ²/4) − λB²/2]
//!   λ_i = C_T / (2√(μ² + λ²))
//!   θ₀ = θ_control + tan δ3 · β₀,  β₀ = (∂β₀/∂T)·T
//!   C_Q = λ C_T + σ δ(ᾱ)(1 + μ²)/8,  δ(α) = d0 + d1 α + d2 α²,  ᾱ = 6C_T/(σa)

use crate::vec3::{Mat3, Vec3};

#[derive(Debug, Clone, PartialEq)]
pub struct TailRotorParams {
    /// Hub from the cg, body axes (ft).
    pub location: Vec3,
    /// `rotor_from_body`; its z axis is the thrust direction.
    pub rotor_from_body: Mat3,
    pub blades: f64,
    pub radius: f64,
    pub chord: f64,
    pub omega: f64,
    pub lift_slope: f64,
    /// Linear twist, tip minus root (rad).
    pub twist: f64,
    pub tip_loss: f64,
    pub tan_delta3: f64,
    /// Coning per unit thrust (rad/lb).
    pub coning_per_thrust: f64,
    pub drag_poly: [f64; 3],
    /// Blockage factors at hover and at and above `blockage_speed`.
    pub blockage_low: f64,
    pub blockage_high: f64,
    pub blockage_speed: f64,
    /// +1 or −1: sense of rotation about the thrust axis, for the torque.
    pub rotation_sign: f64,
}

/// Tail-rotor outputs, loads about the cg in body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TailRotorLoads {
    pub force: Vec3,
    pub moment: Vec3,
    pub thrust: f64,
    pub torque: f64,
    pub power: f64,
    pub inflow_ratio: f64,
    pub mu: f64,
}

impl TailRotorParams {
    pub fn solidity(&self) -> f64 {
        self.blades * self.chord / (std::f64::consts::PI * self.radius)
    }

    /// Loads for collective pitch `theta` (rad) with the hub moving at `v`
    /// relative to the local air (body axes, ft/s).
    pub fn loads(&self, theta: f64, v: Vec3, rho: f64) -> TailRotorLoads {
        let vr = self.rotor_from_body.mul_vec(v);
        let tip = self.omega * self.radius;
        let inv_tip = 1.0 / tip;
        let mu = (vr.x * vr.x + vr.y * vr.y).sqrt() * inv_tip;
        let mu_z = vr.z * inv_tip; // moving along the thrust axis adds inflow
        let sigma = self.solidity();
        let b = self.tip_loss;
        let (b2, mu2) = (b * b, mu * mu);
        let k = 0.5 * sigma * self.lift_slope;
        let a1 = k * (b2 * b * (1.0 / 3.0) + 0.5 * b * mu2);
        let a2 = k * (b2 * b2 * 0.25 + 0.25 * b2 * mu2);
        let a3 = k * 0.5 * b2;
        let norm = rho * std::f64::consts::PI * self.radius * self.radius * tip * tip;
        // δ3 feedback makes C_T implicit but linear: solve it in closed form.
        let inv_den = 1.0 / (1.0 - a1 * self.tan_delta3 * self.coning_per_thrust * norm);
        let c_fixed = (a1 * theta + a2 * self.twist) * inv_den;
        let c_lam = a3 * inv_den;
        let ct_of = |lam: f64| c_fixed - c_lam * lam;
        // Newton on g(λi) = 2λi√(μ²+λ²) − C_T(λ).
        let c0 = ct_of(mu_z);
        // Start from the Glauert estimate with the hover inflow as the
        // axial part: within a few per cent from hover to high μ.
        let hover = (c0.abs() * 0.5).sqrt();
        let mut li =
            (c0 / (2.0 * (mu2 + (mu_z.abs() + hover).powi(2)).sqrt().max(1e-6))).clamp(-0.2, 0.2);
        for _ in 0..30 {
            let lam = mu_z + li;
            let s = (mu2 + lam * lam).sqrt().max(1e-6);
            let g = 2.0 * li * s - ct_of(lam);
            let dg = 2.0 * s + 2.0 * li * lam / s + c_lam;
            let step = g / dg;
            li -= step.clamp(-0.05, 0.05);
            if step.abs() < 1e-10 {
                break;
            }
        }
        let lam = mu_z + li;
        let ct = ct_of(lam);
        let vh = (vr.x * vr.x + vr.y * vr.y + vr.z * vr.z).sqrt();
        let blockage = self.blockage_low
            + (self.blockage_high - self.blockage_low)
                * (vh * (1.0 / self.blockage_speed)).min(1.0);
        let thrust = ct * norm * blockage;
        let alpha_mean = 6.0 * ct / (sigma * self.lift_slope);
        let [d0, d1, d2] = self.drag_poly;
        let delta = d0 + d1 * alpha_mean + d2 * alpha_mean * alpha_mean;
        let cq = lam * ct + sigma * delta * (1.0 + mu2) * 0.125;
        let torque = cq * norm * self.radius;
        let axis = self.rotor_from_body.tmul_vec(Vec3::Z);
        let force = axis * thrust;
        let moment = self.location.cross(force) - axis * (self.rotation_sign * torque);
        TailRotorLoads {
            force,
            moment,
            thrust,
            torque,
            power: torque * self.omega,
            inflow_ratio: lam,
            mu,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn psh_like() -> TailRotorParams {
        TailRotorParams {
            location: Vec3::new(-37.0, -2.0, -6.0),
            rotor_from_body: Mat3::child_from_parent_x(-110f64.to_radians()),
            blades: 3.0,
            radius: 6.5,
            chord: 1.0,
            omega: 100.0,
            lift_slope: 5.73,
            twist: -5f64.to_radians(),
            tip_loss: 0.92,
            tan_delta3: 0.0,
            coning_per_thrust: 0.0,
            drag_poly: [0.0087, -0.0216, 0.4],
            blockage_low: 1.0,
            blockage_high: 1.0,
            blockage_speed: 50.0,
            rotation_sign: 1.0,
        }
    }

    #[test]
    fn thesis_rotation_points_thrust_right_and_up() {
        let t = psh_like();
        let axis = t.rotor_from_body.tmul_vec(Vec3::Z);
        assert!(axis.y > 0.93 && axis.z < -0.34 + 1e-3, "{axis:?}");
    }

    #[test]
    fn hover_obeys_momentum_theory() {
        let t = psh_like();
        let l = t.loads(12f64.to_radians(), Vec3::ZERO, 0.002377);
        let area = std::f64::consts::PI * 6.5f64.powi(2);
        let vi = (l.thrust / (2.0 * 0.002377 * area)).sqrt();
        assert!(l.thrust > 500.0);
        assert!(
            (l.inflow_ratio * 650.0 - vi).abs() < 1e-6 * vi,
            "{} vs {vi}",
            l.inflow_ratio * 650.0
        );
        // Closed-form C_T check with the converged λ.
        let s = t.solidity();
        let b: f64 = 0.92;
        let ct = 0.5
            * s
            * 5.73
            * (12f64.to_radians() * b.powi(3) / 3.0
                - 5f64.to_radians() * b.powi(4) / 4.0
                - l.inflow_ratio * b * b / 2.0);
        assert!((l.thrust - ct * 0.002377 * area * 650.0f64.powi(2)).abs() < 1e-6 * l.thrust);
    }

    #[test]
    fn negative_delta3_unloads_with_coning() {
        let mut t = psh_like();
        let base = t.loads(12f64.to_radians(), Vec3::ZERO, 0.002377).thrust;
        t.tan_delta3 = -0.5774;
        t.coning_per_thrust = 1e-5;
        let coupled = t.loads(12f64.to_radians(), Vec3::ZERO, 0.002377).thrust;
        assert!(coupled < base);
    }
}
