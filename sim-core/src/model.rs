//! The model: parameters, state and a fixed-step integrator.
//!
//! `step` is a pure function of (parameters, state, inputs, and for a
//! surrogate rotor the last derivative): no clock, no IO. Freeze, snapshot
//! and restore give the thesis's saveic/restoreic.
//!
//! The blade-element rotor steps by classical RK4: its blades flap at
//! about once per revolution and the step is 1/24 of one. A surrogate
//! rotor has no blade states, only its load modes, so it steps by
//! third-order Adams–Bashforth: one evaluation per step instead of four,
//! and stable for the lightly damped lag modes near 1.7/rev (see
//! docs/ROTOR_MAP.md, "Integration").

use crate::config;
use crate::controls::Stick;
use crate::dynamics::{evaluate, BodyMode, Outputs};
use crate::error::{ConfigError, StepError};
use crate::off_table::OffTable;
use crate::params::Params;
use crate::rotor_model::{HubQuery, Rotor, RotorSurrogate};
use crate::state::*;
use crate::surrogate::hub_query;
use crate::vec3::{Quat, Vec3};
use std::path::Path;

/// Envelope beyond which the state is treated as diverged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    pub max_speed: f64,
    pub max_rate: f64,
    pub max_blade_angle: f64,
    pub max_inflow: f64,
}

impl Default for Envelope {
    fn default() -> Self {
        Envelope {
            max_speed: 1000.0,
            max_rate: 10.0,
            max_blade_angle: 1.2,
            max_inflow: 1.0,
        }
    }
}

/// A saved copy of the whole state (thesis `saveic`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    state: StateVector,
    frame: u64,
    trim: Stick,
    history: History,
}

/// The derivatives at the start of the last two steps (Adams–Bashforth
/// history, surrogate rotors only). Empty after the state was set: the
/// next steps then start at lower order (Euler, then AB2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct History {
    last: Option<[f64; N_STATES]>,
    before: Option<[f64; N_STATES]>,
}

/// One helicopter model.
#[derive(Debug, Clone)]
pub struct Model {
    params: Params,
    state: StateVector,
    frame: u64,
    frozen: bool,
    mode: BodyMode,
    envelope: Envelope,
    last_input: Stick,
    /// Adams–Bashforth history (surrogate rotors only).
    history: History,
}

impl Model {
    /// Load `configs/*.toml` and start from its initial condition.
    pub fn from_config(path: impl AsRef<Path>) -> Result<Model, ConfigError> {
        Ok(Model::new(config::load(path.as_ref())?))
    }

    pub fn new(params: Params) -> Model {
        let state = initial_state(&params);
        Model {
            params,
            state,
            frame: 0,
            frozen: false,
            mode: BodyMode::Free,
            envelope: Envelope::default(),
            last_input: Stick::default(),
            history: History::default(),
        }
    }

    pub fn params(&self) -> &Params {
        &self.params
    }
    /// Change parameters (for tests and analysis). The step size follows
    /// `steps_per_rev`.
    pub fn params_mut(&mut self) -> &mut Params {
        self.history = History::default();
        &mut self.params
    }
    pub fn state(&self) -> &StateVector {
        &self.state
    }
    pub fn set_state(&mut self, s: StateVector) {
        self.state = s;
        self.history = History::default();
    }
    /// Put a surrogate rotor's lagged loads and inflow at their
    /// quasi-static values for zero pilot input (a rotor that has settled);
    /// the blade-element rotor's blades are left as they are.
    pub fn settle_rotor(&mut self) {
        if let Rotor::Surrogate { surrogate, .. } = &self.params.rotor_model {
            crate::surrogate::settle(
                &self.params,
                &mut self.state,
                &Stick::default(),
                surrogate.as_ref(),
            );
            self.history = History::default();
        }
    }
    pub fn frame(&self) -> u64 {
        self.frame
    }
    pub fn time(&self) -> f64 {
        self.state.time
    }
    pub fn dt(&self) -> f64 {
        self.params.dt()
    }
    pub fn set_body_mode(&mut self, m: BodyMode) {
        self.mode = m;
        self.history = History::default();
    }
    pub fn body_mode(&self) -> BodyMode {
        self.mode
    }
    pub fn set_envelope(&mut self, e: Envelope) {
        self.envelope = e;
    }
    /// Frozen models ignore `step` (time stands still).
    pub fn set_frozen(&mut self, f: bool) {
        self.frozen = f;
    }
    pub fn is_frozen(&self) -> bool {
        self.frozen
    }
    /// Trim offsets (Xatrm, Xbtrm, Xctrm, Xptrm), kept apart from pilot input.
    pub fn trim(&self) -> Stick {
        self.params.trim
    }
    pub fn set_trim(&mut self, t: Stick) {
        self.params.trim = t;
    }
    /// The last pilot input accepted by `step`.
    pub fn last_input(&self) -> Stick {
        self.last_input
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.state,
            frame: self.frame,
            trim: self.params.trim,
            history: self.history,
        }
    }
    pub fn restore(&mut self, s: &Snapshot) {
        self.state = s.state;
        self.frame = s.frame;
        self.params.trim = s.trim;
        self.history = s.history;
    }

    /// Advance one fixed step with pilot input `u` (inches added to trim).
    /// A non-finite input or a diverging state returns an error and leaves
    /// the state untouched.
    pub fn step(&mut self, u: &Stick) -> Result<(), StepError> {
        u.check_finite()?;
        if self.frozen {
            return Ok(());
        }
        let dt = self.params.dt();
        // `Rotor::evaluations_per_step` counts what each branch evaluates.
        let (mut next, derivative) = if self.params.rotor_model.is_blade_element() {
            (rk4(&self.params, &self.state, u, self.mode, dt), None)
        } else {
            let f = evaluate(&self.params, &self.state, u, self.mode, None);
            let mut next = self.state;
            adams_bashforth_into(&mut next, &f, &self.history, dt);
            (next, Some(f))
        };
        normalise(&mut next);
        next.time = (self.frame + 1) as f64 * dt;
        check_envelope(&self.params, &next, &self.envelope)?;
        self.state = next;
        match derivative {
            Some(f) => self.history.push(f),
            None => self.history = History::default(),
        }
        self.frame += 1;
        self.last_input = *u;
        Ok(())
    }

    /// The table axes a surrogate rotor is read beyond at the current
    /// state for input `u` (always inside for the blade-element rotor).
    pub fn off_table(&self, u: &Stick) -> OffTable {
        self.surrogate_off_table(u, |s, q| s.off_table(q))
    }

    /// Of those, the axes a steady state here (a trim) depends on: a
    /// surrogate's transient dynamics held at their edge do not move it.
    pub fn off_table_steady(&self, u: &Stick) -> OffTable {
        self.surrogate_off_table(u, |s, q| s.off_table_steady(q))
    }

    /// `f` of the surrogate at the hub's query now (inside for the
    /// blade-element rotor, which has no table).
    fn surrogate_off_table(
        &self,
        u: &Stick,
        f: impl Fn(&dyn RotorSurrogate, &HubQuery) -> OffTable,
    ) -> OffTable {
        match &self.params.rotor_model {
            Rotor::BladeElement => OffTable::INSIDE,
            Rotor::Surrogate { surrogate, .. } => {
                f(surrogate.as_ref(), &hub_query(&self.params, &self.state, u))
            }
        }
    }

    /// The normal load factor at the current state, from its outputs `o`:
    /// n_z = cos θ cos φ − (u̇_z + p v − q u)/g, gravity's share along body
    /// z less the cg's inertial acceleration along it (z down), what an
    /// accelerometer at the cg reads (1 in level flight).
    pub fn load_factor(&self, o: &Outputs) -> f64 {
        let s = &self.state;
        let (phi, theta, _) = s.euler();
        let (v, w) = (s.velocity_body(), s.rates_body());
        let a_z = o.body_accel.z + w.x * v.y - w.y * v.x;
        theta.cos() * phi.cos() - a_z / self.params.gravity
    }

    /// Everything the model computes at the current state for input `u`.
    pub fn outputs(&self, u: &Stick) -> Outputs {
        let mut o = Outputs::default();
        evaluate(&self.params, &self.state, u, self.mode, Some(&mut o));
        o
    }

    /// State derivative at the current state (for trim and linearisation).
    pub fn derivative(&self, u: &Stick) -> [f64; N_STATES] {
        evaluate(&self.params, &self.state, u, self.mode, None)
    }

    /// Euler angles roll, pitch, yaw (rad).
    pub fn euler(&self) -> (f64, f64, f64) {
        self.state.euler()
    }
}

/// One classical fourth-order Runge–Kutta step.
pub fn rk4(p: &Params, s: &StateVector, u: &Stick, mode: BodyMode, dt: f64) -> StateVector {
    let k1 = evaluate(p, s, u, mode, None);
    let mut tmp = *s;
    let add = |tmp: &mut StateVector, k: &[f64; N_STATES], h: f64| {
        for i in 0..N_STATES {
            tmp.x[i] = s.x[i] + h * k[i];
        }
    };
    add(&mut tmp, &k1, 0.5 * dt);
    let k2 = evaluate(p, &tmp, u, mode, None);
    add(&mut tmp, &k2, 0.5 * dt);
    let k3 = evaluate(p, &tmp, u, mode, None);
    add(&mut tmp, &k3, dt);
    let k4 = evaluate(p, &tmp, u, mode, None);
    let mut out = *s;
    let h6 = dt / 6.0;
    for i in 0..N_STATES {
        out.x[i] = s.x[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    out
}

/// One third-order Adams–Bashforth update of `x` (the state at the
/// step's start) with its derivative `f` there, in place:
/// x' = x + dt (23 f(x) − 16 f₋₁ + 5 f₋₂)/12, from the derivatives at the
/// start of the last two steps (AB2, then Euler, with fewer). AB3 is stable
/// on the imaginary axis up to |λ| dt = 0.72, which the surrogate's lightly
/// damped advancing lag mode (≈ 0.44 at 24 steps per revolution) needs;
/// AB2 is not.
fn adams_bashforth_into(x: &mut StateVector, f: &[f64; N_STATES], history: &History, dt: f64) {
    let x = &mut x.x;
    match (&history.last, &history.before) {
        (Some(g), Some(h)) => {
            for i in 0..N_STATES {
                x[i] += dt * (23.0 * f[i] - 16.0 * g[i] + 5.0 * h[i]) / 12.0;
            }
        }
        (Some(g), None) => {
            for i in 0..N_STATES {
                x[i] += dt * (1.5 * f[i] - 0.5 * g[i]);
            }
        }
        _ => {
            for i in 0..N_STATES {
                x[i] += dt * f[i];
            }
        }
    }
}

impl History {
    /// The derivative at the start of the step just taken becomes the
    /// last; the last, the one before.
    fn push(&mut self, f: [f64; N_STATES]) {
        self.before = self.last.replace(f);
    }
}

/// Unit quaternion, blade-1 azimuth in [0, 2π).
fn normalise(s: &mut StateVector) {
    let q = s.quat().normalized();
    s.set_quat(q);
    let tau = std::f64::consts::TAU;
    if s.x[AZIMUTH] >= tau {
        s.x[AZIMUTH] -= tau;
    }
}

fn check_envelope(p: &Params, s: &StateVector, env: &Envelope) -> Result<(), StepError> {
    let fail = |reason: String| {
        Err(StepError::Diverged {
            time_s: s.time,
            reason,
        })
    };
    if let Some(i) = s.x.iter().position(|v| !v.is_finite()) {
        return fail(format!("state `{}` is not finite", StateVector::name(i)));
    }
    let v = s.velocity_body().norm();
    if v > env.max_speed {
        return fail(format!(
            "airspeed {v:.0} ft/s exceeds {:.0} ft/s",
            env.max_speed
        ));
    }
    let w = s.rates_body().norm();
    if w > env.max_rate {
        return fail(format!(
            "body rate {w:.2} rad/s exceeds {:.2} rad/s",
            env.max_rate
        ));
    }
    let blades = if p.rotor_model.is_blade_element() {
        p.rotor.blades
    } else {
        0 // the blade slots hold the surrogate's lagged loads
    };
    for i in 0..blades {
        for (k, what) in [(0, "flap"), (1, "lag")] {
            let a = s.x[blade(i, k)];
            if a.abs() > env.max_blade_angle {
                return fail(format!(
                    "blade {} {what} {:.1}° exceeds ±{:.1}°",
                    i + 1,
                    a.to_degrees(),
                    env.max_blade_angle.to_degrees()
                ));
            }
        }
    }
    if s.x[INFLOW].abs() > env.max_inflow {
        return fail(format!(
            "inflow ratio {:.3} exceeds {}",
            s.x[INFLOW], env.max_inflow
        ));
    }
    Ok(())
}

/// The config's simple level-flight guess: body at the given attitude moving
/// at the given airspeed along its x axis, blades coned, rotor at speed.
pub fn initial_state(p: &Params) -> StateVector {
    let ic = &p.initial;
    let mut s = StateVector::default();
    s.set_vec3(POS, Vec3::new(0.0, 0.0, -ic.altitude));
    s.set_quat(Quat::from_euler(ic.roll, ic.pitch, ic.heading));
    // Level flight: velocity horizontal in earth axes, seen in body axes.
    let c_eb = s.quat().earth_from_body();
    let v_e = Vec3::new(ic.heading.cos(), ic.heading.sin(), 0.0) * ic.airspeed;
    s.set_vec3(VEL, c_eb.tmul_vec(v_e));
    s.x[ROTOR_SPEED] = p.rotor.nominal_speed;
    s.x[INFLOW] = ic.inflow;
    match &p.rotor_model {
        Rotor::BladeElement => {
            for i in 0..p.rotor.blades {
                s.x[blade(i, 0)] = ic.coning;
            }
        }
        Rotor::Surrogate { surrogate, .. } => {
            crate::surrogate::settle(p, &mut s, &Stick::default(), surrogate.as_ref())
        }
    }
    s
}
