//! The blades' flapping in a manoeuvre, for a surrogate rotor: the
//! blade-element rotor's own linear flap dynamics, identified at level
//! trims along the advance ratio (derivation in docs/ROTOR_MAP.md, "Flap
//! dynamics").
//!
//! A surrogate answers with the quasi-static hub loads: the blades' flapping
//! settled for the body's present motion. In a manoeuvre the flapping lags
//! behind, and in forward flight coning, longitudinal and lateral flapping
//! answer together (the μ terms of the flap equations), which no one-load
//! filter has. So the surrogate carries the multiblade flap coordinates
//! x_f = (β0, β1c, β1s and their rates) of the blade-element rotor's linear
//! model about the trim at the present μ, with lag, differential flap and
//! inflow quasi-static (the thesis's 10-DOF model less β_d):
//!
//!   ẋ_b = A_bb x_b + A_bf x_f + B_b u,   ẋ_f = A_fb x_b + A_ff x_f + B_f u.
//!
//! Its flapping settles at x_f* = K_b x_b + K_u u (K = −A_ff⁻¹ A_f·), where
//! the body's accelerations are those of the quasi-static (6-DOF) model,
//! which is what the surrogate's loads give. The surrogate therefore adds
//! A_bf (x_f − x_f*) to the body's accelerations and steps
//! ẋ_f = A_ff (x_f − x_f*): linearised, that is the 10-DOF model exactly,
//! and in any steady state the correction is zero (trims are untouched).

use crate::linear::{linearize, qs_reduce, to_linear, LinearError, BODY8};
use crate::params::Params;
use crate::trim::{trimmed_model, TrimResult};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Flap states carried: β0, β1c, β1s and their rates.
pub const N_FLAP: usize = 6;
/// Body states the flapping answers: u, v, w (ft/s, body axes, relative to
/// the air), p, q, r (rad/s), φ, θ (rad).
pub const N_BODY: usize = 8;
/// Pilot controls, in the linear model's order: lon, lat, ped, col (in).
pub const N_CONTROLS: usize = 4;

/// Linear coordinates kept: the body, then β0, β1c, β1s and their rates.
const KEEP: [usize; N_BODY + N_FLAP] = [0, 1, 2, 3, 4, 5, 6, 7, 10, 11, 12, 18, 19, 20];
/// Quasi-static: β_d and its rate, all lag coordinates, the inflow.
const ELIMINATE: [usize; 11] = [13, 21, 14, 15, 16, 17, 22, 23, 24, 25, 26];

/// The flap dynamics about one level trim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlapPoint {
    /// In-plane advance ratio of the hub at the trim.
    pub mu: f64,
    /// The trim's body state (see [`N_BODY`]) and stick (see [`N_CONTROLS`]).
    pub body: [f64; N_BODY],
    pub stick: [f64; N_CONTROLS],
    /// A_ff (1/s, 1/s²).
    pub a_ff: [[f64; N_FLAP]; N_FLAP],
    /// Settled flapping per body state and per control: K_b, K_u.
    pub k_body: [[f64; N_BODY]; N_FLAP],
    pub k_stick: [[f64; N_CONTROLS]; N_FLAP],
    /// Body accelerations u̇, v̇, ẇ (ft/s²), ṗ, q̇, ṙ (rad/s²) per flap state.
    pub a_bf: [[f64; N_FLAP]; 6],
}

fn block<const R: usize, const C: usize>(m: &DMatrix<f64>, r0: usize, c0: usize) -> [[f64; C]; R] {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r0 + r, c0 + c)]))
}

impl FlapPoint {
    /// Identify the flap dynamics of the blade-element vehicle `p` about
    /// its trim `t` (24-azimuth linearisation, reduced). `mu` is the trim's
    /// advance ratio as the surrogate measures it.
    pub fn identify(p: &Params, t: &TrimResult, mu: f64) -> Result<FlapPoint, LinearError> {
        let lin = linearize(p, t, 24)?;
        let (a, b) = qs_reduce(&lin.a, &lin.b, &KEEP, &ELIMINATE)?;
        let n = N_BODY;
        let a_ff = a.view((n, n), (N_FLAP, N_FLAP)).into_owned();
        let inv = a_ff
            .clone()
            .try_inverse()
            .ok_or(LinearError::SingularEliminated)?;
        let k_b = -&inv * a.view((n, 0), (N_FLAP, N_BODY));
        let k_u = -&inv * b.view((n, 0), (N_FLAP, N_CONTROLS));
        let x0 = to_linear(trimmed_model(p, t).state());
        let s = t.stick;
        Ok(FlapPoint {
            mu,
            body: std::array::from_fn(|i| x0[BODY8[i]]),
            stick: [s.lon, s.lat, s.ped, s.col],
            a_ff: block(&a_ff, 0, 0),
            k_body: block(&k_b, 0, 0),
            k_stick: block(&k_u, 0, 0),
            a_bf: block(&a, 0, n),
        })
    }

    /// Every number it holds.
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        std::iter::once(self.mu)
            .chain(self.body)
            .chain(self.stick)
            .chain(self.a_ff.iter().flatten().copied())
            .chain(self.k_body.iter().flatten().copied())
            .chain(self.k_stick.iter().flatten().copied())
            .chain(self.a_bf.iter().flatten().copied())
    }
}

/// Why a flap-dynamics table is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlapTableError {
    #[error("point {0} holds a non-finite value")]
    NonFinite(usize),
    #[error("point {0} is not at a larger advance ratio than the one before")]
    NotAscending(usize),
}

/// The flap dynamics along the level-flight trims, by advance ratio.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FlapDynamics {
    pub points: Vec<FlapPoint>,
}

/// What the flapping does at one instant: its state's derivative and the
/// body accelerations it adds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlapAnswer {
    pub rate: [f64; N_FLAP],
    /// u̇, v̇, ẇ (ft/s², body axes), ṗ, q̇, ṙ (rad/s², body axes).
    pub acceleration: [f64; 6],
}

impl FlapDynamics {
    /// Check a table read from outside: finite values, ascending μ.
    pub fn validate(&self) -> Result<(), FlapTableError> {
        for (i, p) in self.points.iter().enumerate() {
            if !p.values().all(f64::is_finite) {
                return Err(FlapTableError::NonFinite(i));
            }
            if i > 0 && p.mu <= self.points[i - 1].mu {
                return Err(FlapTableError::NotAscending(i));
            }
        }
        Ok(())
    }

    /// The two points about `mu` and the weight of the second (held at the
    /// ends); `None` for an empty table.
    fn bracket(&self, mu: f64) -> Option<(&FlapPoint, &FlapPoint, f64)> {
        let pts = &self.points;
        let first = pts.first()?;
        let last = pts.last()?;
        if mu <= first.mu || pts.len() == 1 {
            return Some((first, first, 0.0));
        }
        if mu >= last.mu {
            return Some((last, last, 0.0));
        }
        let k = pts.partition_point(|p| p.mu <= mu).clamp(1, pts.len() - 1);
        let (a, b) = (&pts[k - 1], &pts[k]);
        Some((a, b, (mu - a.mu) / (b.mu - a.mu)))
    }

    /// Settled flapping x_f* for body state `body` and stick `stick` at
    /// advance ratio `mu` (zeros for an empty table).
    pub fn settled(
        &self,
        mu: f64,
        body: &[f64; N_BODY],
        stick: &[f64; N_CONTROLS],
    ) -> [f64; N_FLAP] {
        match self.bracket(mu) {
            Some(at) => settled_between(at, body, stick),
            None => [0.0; N_FLAP],
        }
    }

    /// The flapping `x_f` away from its settled value: how it moves and
    /// what it adds to the body's accelerations.
    pub fn answer(
        &self,
        mu: f64,
        body: &[f64; N_BODY],
        stick: &[f64; N_CONTROLS],
        x_f: &[f64],
    ) -> FlapAnswer {
        let Some(at) = self.bracket(mu) else {
            return FlapAnswer {
                rate: [0.0; N_FLAP],
                acceleration: [0.0; 6],
            };
        };
        let settled = settled_between(at, body, stick);
        let e: [f64; N_FLAP] = std::array::from_fn(|i| x_f[i] - settled[i]);
        let (a, b, w) = at;
        let row = |m: &[f64; N_FLAP], n: &[f64; N_FLAP]| -> f64 {
            (0..N_FLAP).map(|j| (m[j] + (n[j] - m[j]) * w) * e[j]).sum()
        };
        FlapAnswer {
            rate: std::array::from_fn(|i| row(&a.a_ff[i], &b.a_ff[i])),
            acceleration: std::array::from_fn(|i| row(&a.a_bf[i], &b.a_bf[i])),
        }
    }
}

/// x_f* between the points `a` and `b`, `w` of the way to `b`: the
/// matrices and the trim reference interpolated linearly.
fn settled_between(
    (a, b, w): (&FlapPoint, &FlapPoint, f64),
    body: &[f64; N_BODY],
    stick: &[f64; N_CONTROLS],
) -> [f64; N_FLAP] {
    let lerp = |x: f64, y: f64| x + (y - x) * w;
    let db: [f64; N_BODY] = std::array::from_fn(|j| body[j] - lerp(a.body[j], b.body[j]));
    let du: [f64; N_CONTROLS] = std::array::from_fn(|j| stick[j] - lerp(a.stick[j], b.stick[j]));
    std::array::from_fn(|i| {
        let mut s = 0.0;
        for j in 0..N_BODY {
            s += lerp(a.k_body[i][j], b.k_body[i][j]) * db[j];
        }
        for j in 0..N_CONTROLS {
            s += lerp(a.k_stick[i][j], b.k_stick[i][j]) * du[j];
        }
        s
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(mu: f64, gain: f64) -> FlapPoint {
        let mut a_ff = [[0.0; N_FLAP]; N_FLAP];
        for (i, row) in a_ff.iter_mut().enumerate() {
            row[i] = -10.0;
        }
        let mut k_body = [[0.0; N_BODY]; N_FLAP];
        k_body[0][2] = gain;
        let mut a_bf = [[0.0; N_FLAP]; 6];
        a_bf[2][0] = 3.0;
        FlapPoint {
            mu,
            body: [mu * 100.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            stick: [0.0; N_CONTROLS],
            a_ff,
            k_body,
            k_stick: [[0.0; N_CONTROLS]; N_FLAP],
            a_bf,
        }
    }

    /// On its settled value the flapping neither moves nor adds anything:
    /// a steady state (a trim) is the quasi-static model's.
    #[test]
    fn settled_flapping_adds_nothing() {
        let t = FlapDynamics {
            points: vec![point(0.0, 0.01), point(0.2, 0.03)],
        };
        let body = [12.0, 3.0, -4.0, 0.1, 0.0, 0.2, 0.05, -0.1];
        let stick = [1.0, -2.0, 0.5, 3.0];
        let x = t.settled(0.07, &body, &stick);
        let a = t.answer(0.07, &body, &stick, &x);
        assert_eq!(a.rate, [0.0; N_FLAP]);
        assert_eq!(a.acceleration, [0.0; 6]);
    }

    /// Between two trims the dynamics are interpolated linearly in μ, and
    /// held beyond the ends.
    #[test]
    fn interpolated_between_trims_and_held_beyond() {
        let t = FlapDynamics {
            points: vec![point(0.0, 0.01), point(0.2, 0.03)],
        };
        let mut body = [0.0; N_BODY];
        let stick = [0.0; N_CONTROLS];
        // Halfway: reference u = 10, w = 1, gain 0.02.
        body[0] = 10.0;
        body[2] = 2.0;
        let x = t.settled(0.1, &body, &stick);
        assert!((x[0] - 0.02).abs() < 1e-15, "{x:?}");
        body[0] = 20.0;
        assert!((t.settled(0.5, &body, &stick)[0] - 0.03).abs() < 1e-15);
        assert!(t.validate().is_ok());
        let bad = FlapDynamics {
            points: vec![point(0.2, 0.01), point(0.1, 0.03)],
        };
        assert_eq!(bad.validate(), Err(FlapTableError::NotAscending(1)));
    }
}
