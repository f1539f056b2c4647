//! Main-rotor induced inflow.
//!
//! The thesis uses FLIGHTLAB `uniformiv`: momentum inflow in its forward-
//! flight (Glauert) form, λ_i = k_G·C_T / (2√(μ² + λ²)) with λ = μ_z + λ_i,
//! reached through a first-order lag of time constant τ (`dwtau`), and the
//! Cheeseman–Bennett ground-effect factor
//! k_G = 1 − gef1·(R/z)² / (1 + gef2·(μ/λ)²).
//!
//! Models implement [`InflowModel`]; the state vector reserves
//! [`MAX_INFLOW_STATES`] slots so that a 3-state Pitt–Peters model
//! (λ0, λ1s, λ1c) can be added without changing the state layout.

/// Inflow state slots reserved in the model state.
pub const MAX_INFLOW_STATES: usize = 3;

/// What the rotor tells the inflow model each evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InflowInputs {
    /// Aerodynamic thrust coefficient T/(ρπR²(ΩR)²), along the shaft.
    pub ct: f64,
    /// Aerodynamic roll and pitch moment coefficients (for Pitt–Peters).
    pub croll: f64,
    pub cpitch: f64,
    /// In-plane advance ratio.
    pub mu: f64,
    /// Hub velocity along the shaft (up) over tip speed: climb adds inflow.
    pub mu_z: f64,
    /// Hub height above ground over rotor radius.
    pub height_over_radius: f64,
    pub omega: f64,
}

/// An induced-inflow model with up to [`MAX_INFLOW_STATES`] states.
pub trait InflowModel {
    /// Induced inflow ratio (downward, over ΩR) at radius fraction `r` and
    /// blade azimuth `psi` (from the tail, in the direction of rotation).
    fn local(&self, x: &[f64; MAX_INFLOW_STATES], r: f64, psi: f64) -> f64;
    /// Time derivatives of the states.
    fn derivatives(
        &self,
        x: &[f64; MAX_INFLOW_STATES],
        inp: &InflowInputs,
    ) -> [f64; MAX_INFLOW_STATES];
    /// Wake skew angle χ = atan(μ / λ) (rad).
    fn wake_skew(&self, x: &[f64; MAX_INFLOW_STATES], inp: &InflowInputs) -> f64 {
        inp.mu.atan2(inp.mu_z + x[0])
    }
}

/// Longitudinal variation of the uniform model's inflow with wake skew.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SkewVariation {
    /// Uniform over the disc (thesis `uniformiv`).
    None,
    /// Coleman: λ(r, ψ) = λ0 (1 + tan(χ/2) r cos ψ).
    Coleman,
}

/// Uniform momentum inflow with a first-order lag and ground effect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformMomentum {
    pub time_constant: f64,
    pub gef1: f64,
    pub gef2: f64,
    pub skew: SkewVariation,
}

/// Lowest hub height over radius used by the ground-effect factor: below
/// it the Cheeseman–Bennett expression leaves its range of validity.
pub const MIN_GROUND_HEIGHT_OVER_RADIUS: f64 = 0.5;

impl UniformMomentum {
    /// Cheeseman–Bennett factor on the induced velocity.
    pub fn ground_factor(&self, inp: &InflowInputs, lambda: f64) -> f64 {
        let z = inp.height_over_radius.max(MIN_GROUND_HEIGHT_OVER_RADIUS);
        let ratio = if lambda.abs() > 1e-9 {
            inp.mu / lambda
        } else {
            1e9
        };
        1.0 - self.gef1 / (z * z) / (1.0 + self.gef2 * ratio * ratio)
    }

    /// Steady momentum inflow λ_i for the given inputs, by Newton from
    /// `guess`: the out-of-ground-effect solution times k_G.
    pub fn steady(&self, inp: &InflowInputs, guess: f64) -> f64 {
        let target = inp.ct;
        let mut li = if guess.is_finite() && guess.abs() > 1e-6 {
            guess
        } else {
            (target.abs() * 0.5).sqrt().copysign(target)
        };
        for _ in 0..25 {
            let lam = inp.mu_z + li;
            let s = (inp.mu * inp.mu + lam * lam).sqrt().max(1e-6);
            let g = 2.0 * li * s - target;
            let dg = 2.0 * s + 2.0 * li * lam / s;
            let step = if dg.abs() > 1e-9 { g / dg } else { 0.0 };
            li -= step.clamp(-0.02, 0.02);
            if step.abs() < 1e-11 {
                break;
            }
        }
        li * self.ground_factor(inp, inp.mu_z + li)
    }
}

impl InflowModel for UniformMomentum {
    #[inline]
    fn local(&self, x: &[f64; MAX_INFLOW_STATES], r: f64, psi: f64) -> f64 {
        match self.skew {
            SkewVariation::None => x[0],
            // x[1] carries tan(χ/2)·λ0, refreshed by `derivatives` as an
            // algebraic state (its derivative drives it to the target fast).
            SkewVariation::Coleman => x[0] + x[1] * r * psi.cos(),
        }
    }

    fn derivatives(
        &self,
        x: &[f64; MAX_INFLOW_STATES],
        inp: &InflowInputs,
    ) -> [f64; MAX_INFLOW_STATES] {
        let ss = self.steady(inp, x[0]);
        let d0 = (ss - x[0]) / self.time_constant;
        let d1 = match self.skew {
            SkewVariation::None => -x[1] / self.time_constant,
            SkewVariation::Coleman => {
                let chi = self.wake_skew(x, inp);
                ((0.5 * chi).tan() * x[0] - x[1]) / self.time_constant
            }
        };
        [d0, d1, -x[2] / self.time_constant]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> UniformMomentum {
        UniformMomentum {
            time_constant: 0.01959,
            gef1: 0.0625,
            gef2: 1.0,
            skew: SkewVariation::None,
        }
    }

    #[test]
    fn hover_momentum_out_of_ground_effect() {
        let m = model();
        let inp = InflowInputs {
            ct: 0.0064,
            height_over_radius: 1e6,
            ..Default::default()
        };
        let li = m.steady(&inp, 0.05);
        assert!((li - (0.0064f64 / 2.0).sqrt()).abs() < 1e-10);
    }

    #[test]
    fn glauert_high_speed_limit() {
        let m = model();
        let inp = InflowInputs {
            ct: 0.0064,
            mu: 0.3,
            height_over_radius: 1e6,
            ..Default::default()
        };
        let li = m.steady(&inp, 0.01);
        // λ_i ≈ C_T/(2μ) when μ ≫ λ.
        assert!((li - 0.0064 / 0.6).abs() < 0.002 * 0.0064 / 0.6 + 1e-4);
        let exact = 0.0064 / (2.0 * (0.09 + li * li).sqrt());
        assert!((li - exact).abs() < 1e-12);
    }

    #[test]
    fn ground_effect_reduces_inflow_in_hover() {
        let m = model();
        let far = InflowInputs {
            ct: 0.0064,
            height_over_radius: 100.0,
            ..Default::default()
        };
        let near = InflowInputs {
            height_over_radius: 1.0,
            ..far
        };
        let (a, b) = (m.steady(&far, 0.05), m.steady(&near, 0.05));
        assert!((b / a - (1.0 - 0.0625)).abs() < 1e-3, "{}", b / a);
    }
}
