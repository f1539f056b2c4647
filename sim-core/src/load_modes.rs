//! The blade modes a surrogate rotor's loads reach the hub through.
//!
//! A hinged blade passes a change of its loads to the hub only as it moves
//! on its hinges, so each quasi-static load the surrogate answers with is
//! felt through the mode that carries it (derivations in docs/ROTOR_MAP.md,
//! "Load dynamics"):
//! - the in-plane hub force of an in-plane hub acceleration: the cyclic lag
//!   modes;
//! - hub yaw moment: the collective lag mode.
//!
//! (The flapping has its own model, [`crate::flap_dynamics`].)
//!
//! An in-plane pair (x, y) is one complex number w = x + i y in the
//! non-rotating frame. Each mode is ẅ + C ẇ + K w = K w_qs, and the hub
//! feels w + G ẇ. These are pure functions of the mode's state; the state
//! itself lives in the surrogate's blade slots.

use nalgebra::Complex;

/// The lag hinge, per unit of the blade's second moment S2 about it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagHinge {
    /// Lag damper c/S2 (1/s).
    pub damping: f64,
    /// Lag spring k/S2 (1/s²).
    pub spring: f64,
    /// Centrifugal stiffening e S1/S2 (the lag frequency's square per rev
    /// without a spring).
    pub centrifugal: f64,
}

impl LagHinge {
    /// Rotating lag frequency squared ν_ζ² Ω² (rad²/s²).
    pub fn frequency_squared(&self, omega: f64) -> f64 {
        self.centrifugal * omega * omega + self.spring
    }
}

/// A complex second-order mode of an in-plane pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CyclicMode {
    c: Complex<f64>,
    k: Complex<f64>,
    /// What the hub feels is w + G ẇ.
    g: Complex<f64>,
}

impl CyclicMode {
    /// The cyclic lag modes: C = c' − 2iΩ, K = (ν_ζ² − 1)Ω² − i c'Ω. The
    /// in-plane force a blade passes through its hinge is its lag
    /// restraint and Coriolis force, so the hub feels the cyclic lag and
    /// its rate, G = (2Ω + i c') / (Ω (c' − iΩ(1 − ν_ζ²))).
    pub fn lag(omega: f64, hinge: &LagHinge) -> CyclicMode {
        let cd = hinge.damping;
        let nu2 = hinge.frequency_squared(omega) / (omega * omega);
        let g = Complex::new(2.0 * omega, cd) / (Complex::new(cd, -omega * (1.0 - nu2)) * omega);
        CyclicMode {
            c: Complex::new(cd, -2.0 * omega),
            k: Complex::new((nu2 - 1.0) * omega * omega, -cd * omega),
            g,
        }
    }

    /// What the hub feels from the mode's state (w, ẇ).
    pub fn felt(&self, w: Complex<f64>, wdot: Complex<f64>) -> Complex<f64> {
        w + self.g * wdot
    }

    /// ẅ for the state (w, ẇ) and the quasi-static value `target`.
    pub fn acceleration(
        &self,
        w: Complex<f64>,
        wdot: Complex<f64>,
        target: Complex<f64>,
    ) -> Complex<f64> {
        self.k * (target - w) - self.c * wdot
    }
}

/// The collective lag mode: z̈ + c' ż + ω² z = ω² T_qs, felt as the torque
/// T = z + (c'/ω²) ż that the damper and the centrifugal stiffness pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollectiveMode {
    damping: f64,
    stiffness: f64,
}

impl CollectiveMode {
    /// `None` if the hinge has no stiffness (it cannot pass a steady
    /// torque; the load then follows its plain first-order lag).
    pub fn lag(omega: f64, hinge: &LagHinge) -> Option<CollectiveMode> {
        let stiffness = hinge.frequency_squared(omega);
        (stiffness > 0.0).then_some(CollectiveMode {
            damping: hinge.damping,
            stiffness,
        })
    }
    pub fn felt(&self, z: f64, zdot: f64) -> f64 {
        z + self.damping / self.stiffness * zdot
    }
    pub fn acceleration(&self, z: f64, zdot: f64, target: f64) -> f64 {
        self.stiffness * (target - z) - self.damping * zdot
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Roots of s² + C s + K.
    fn roots(m: &CyclicMode) -> [Complex<f64>; 2] {
        let disc = (m.c * m.c - m.k * 4.0).sqrt();
        [(-m.c + disc) / 2.0, (-m.c - disc) / 2.0]
    }

    /// A rotating mode at ν Ω decaying at σ appears in the fixed frame at
    /// (1 ± ν) Ω with the same decay.
    #[test]
    fn lag_modes_sit_at_one_plus_and_minus_nu_per_rev() {
        let hinge = LagHinge {
            damping: 1.4,
            spring: 0.0,
            centrifugal: 0.079,
        };
        let om = 21.67;
        let m = CyclicMode::lag(om, &hinge);
        let nu = (0.079f64 - 0.49 / (om * om)).sqrt(); // damped frequency
        let mut im: Vec<f64> = roots(&m).iter().map(|r| r.im).collect();
        im.sort_by(f64::total_cmp);
        assert!((im[0] - om * (1.0 - nu)).abs() < 1e-9, "{im:?}");
        assert!((im[1] - om * (1.0 + nu)).abs() < 1e-9, "{im:?}");
        for r in roots(&m) {
            assert!((r.re + 0.7).abs() < 1e-9, "{r}");
        }
    }

    /// At rest on its quasi-static value the hub feels exactly that value.
    #[test]
    fn settled_modes_pass_their_target() {
        let hinge = LagHinge {
            damping: 1.4,
            spring: 50.0,
            centrifugal: 0.079,
        };
        let t = Complex::new(3.0, -2.0);
        let m = CyclicMode::lag(21.0, &hinge);
        let z = Complex::new(0.0, 0.0);
        assert_eq!(m.acceleration(t, z, t), z);
        assert_eq!(m.felt(t, z), t);
        let c = CollectiveMode::lag(21.0, &hinge).expect("stiff hinge");
        assert_eq!(c.acceleration(2.5, 0.0, 2.5), 0.0);
        assert_eq!(c.felt(2.5, 0.0), 2.5);
        let free = LagHinge {
            centrifugal: 0.0,
            spring: 0.0,
            ..hinge
        };
        assert!(CollectiveMode::lag(21.0, &free).is_none());
    }
}
