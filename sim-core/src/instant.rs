//! How much of a rotor's answer to an input the body feels at once.
//!
//! Why: a hinged blade passes a change of its pitch, or of the hub's
//! motion, to the hub only as it flaps and lags, so at the instant of a
//! cyclic step the blade-element rotor's hub loads have hardly moved; they
//! reach their settled value over the flap and lag modes. A surrogate that
//! answers part of the settled value at once gives the body an
//! acceleration the real rotor does not, and it shows first in the fast
//! inputs (a step, a doublet). This compares, for one input, the body
//! accelerations the model gives at once (every rotor state held) with
//! those it settles at (body held, rotor run to its periodic answer),
//! both averaged over a revolution (docs/ROTOR_MAP_LOG.md, "Session 15:
//! at once").

use crate::controls::Stick;
use crate::dynamics::BodyMode;
use crate::model::Model;
use crate::settled_parts::settled;
use crate::state::{RATE, VEL};

/// An input whose answer is measured, per unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// A stick axis, per inch.
    Lateral,
    Longitudinal,
    Collective,
    Pedal,
    /// The body's velocity u, v, w (0, 1, 2), per ft/s.
    Velocity(usize),
    /// The body's rate p, q, r (0, 1, 2), per rad/s.
    Rate(usize),
}

impl Input {
    /// Every input, in the order a table lists them.
    pub const ALL: [Input; 10] = [
        Input::Lateral,
        Input::Longitudinal,
        Input::Collective,
        Input::Pedal,
        Input::Velocity(0),
        Input::Velocity(1),
        Input::Velocity(2),
        Input::Rate(0),
        Input::Rate(1),
        Input::Rate(2),
    ];

    pub fn name(self) -> &'static str {
        match self {
            Input::Lateral => "lateral stick (per in)",
            Input::Longitudinal => "longitudinal stick (per in)",
            Input::Collective => "collective (per in)",
            Input::Pedal => "pedal (per in)",
            Input::Velocity(0) => "u (per ft/s)",
            Input::Velocity(1) => "v (per ft/s)",
            Input::Velocity(_) => "w (per ft/s)",
            Input::Rate(0) => "p (per rad/s)",
            Input::Rate(1) => "q (per rad/s)",
            Input::Rate(_) => "r (per rad/s)",
        }
    }

    /// The central-difference step: small against the input's range, large
    /// against rounding.
    fn step(self) -> f64 {
        match self {
            Input::Velocity(_) => 0.5,
            Input::Rate(_) => 0.005,
            _ => 0.1,
        }
    }

    /// A model whose stick or state is moved by `d` of this input.
    fn apply(self, m: &mut Model, d: f64) -> Stick {
        let mut u = Stick::default();
        match self {
            Input::Lateral => u.lat = d,
            Input::Longitudinal => u.lon = d,
            Input::Collective => u.col = d,
            Input::Pedal => u.ped = d,
            Input::Velocity(k) | Input::Rate(k) => {
                let at = if matches!(self, Input::Velocity(_)) {
                    VEL
                } else {
                    RATE
                };
                let mut s = *m.state();
                s.x[at + k] += d;
                m.set_state(s);
            }
        }
        u
    }
}

/// Body accelerations u̇, v̇, ẇ (ft/s²), ṗ, q̇, ṙ (rad/s²), body axes.
pub type Accelerations = [f64; 6];

/// The answer to one input: at once, and settled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Answer {
    pub input: Input,
    /// Rotor states held where they were (the mean over a revolution of
    /// the settled orbit).
    pub at_once: Accelerations,
    /// Body held, the rotor settled for `revs` revolutions at the moved
    /// input, mean over the next revolution.
    pub settled: Accelerations,
}

/// Why an answer could not be measured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InstantError {
    #[error("the model diverged while its rotor settled at {0:?}")]
    Diverged(Input),
}

/// The answer of `model` (placed at its trim; its body is held here, on a
/// copy) to `input`, its rotor settled `revs` revolutions after the input
/// moves.
pub fn answer(model: &Model, input: Input, revs: usize) -> Result<Answer, InstantError> {
    let spr = model.params().steps_per_rev;
    let mut orbit = model.clone();
    orbit.set_body_mode(BodyMode::Held);
    let h = input.step();
    let mut at_once = [0.0; 6];
    for _ in 0..spr {
        let moved = |d: f64| {
            let mut m = orbit.clone();
            let u = input.apply(&mut m, d);
            m.outputs(&u).accelerations()
        };
        let (up, down) = (moved(h), moved(-h));
        for k in 0..6 {
            at_once[k] += (up[k] - down[k]) / (2.0 * h * spr as f64);
        }
        orbit
            .step(&Stick::default())
            .map_err(|_| InstantError::Diverged(input))?;
    }
    let settle = |d: f64| -> Result<Accelerations, InstantError> {
        let mut m = model.clone();
        let u = input.apply(&mut m, d);
        settled(&m, &u, revs, input.name()).map_err(|_| InstantError::Diverged(input))
    };
    let (up, down) = (settle(h)?, settle(-h)?);
    let settled = std::array::from_fn(|k| (up[k] - down[k]) / (2.0 * h));
    Ok(Answer {
        input,
        at_once,
        settled,
    })
}
