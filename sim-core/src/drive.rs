//! A surrogate rotor driven along another model's trajectory.
//!
//! Why: a surrogate flown free is judged by responses, and there an error
//! of the rotor model grows through the body's own dynamics. Driving
//! separates the two. The body (velocity, rates, attitude, azimuth and the
//! control system's filter) follows a reference run, usually the
//! blade-element model's, sample by sample; only the surrogate's own rotor
//! states (its load modes, flap state and inflow) are marched by its own
//! equations along that trajectory. The body accelerations it gives at
//! each sample, set against the reference's at the same state, are the
//! error of the rotor model alone (docs/ROTOR_MAP_LOG.md, "Session 14: driven").

use crate::controls::Stick;
use crate::dynamics::{evaluate, BodyMode, Outputs};
use crate::flap_dynamics::{self, N_FLAP};
use crate::params::Params;
use crate::state::{StateVector, AZIMUTH, BLADES, INFLOW, N_STATES, YAW_FILTER};
use crate::surrogate::{self, FLAP};

/// One sample of the reference run: its state, the pilot input held over
/// the step that starts there, and its tip-path plane a0, a1s, b1s (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub state: StateVector,
    pub stick: Stick,
    pub tpp: [f64; 3],
}

/// Where the surrogate's flap state comes from while it is driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlapSource {
    /// Its own flap dynamics, marched with the other rotor states.
    Own,
    /// The reference's tip-path plane and its rate, put into the flap
    /// state at every sample and stage: what is left is the error of the
    /// quasi-static loads and the load modes.
    Reference,
}

/// Why a surrogate could not be driven.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriveError {
    #[error("the model flies the blade-element rotor; only a surrogate rotor can be driven")]
    NotASurrogate,
    #[error("the surrogate carries no flap dynamics, so there is no flap state to replace")]
    NoFlapState,
    #[error("a drive needs at least two samples, got {0}")]
    TooShort(usize),
    #[error("sample {index}: time {time_s} s does not follow the last sample's")]
    NotIncreasing { index: usize, time_s: f64 },
    #[error("the surrogate's rotor states diverged at t = {time_s:.3} s (state `{state}`)")]
    Diverged { time_s: f64, state: String },
}

/// Is slot `i` a rotor slot of a surrogate model (marched by it), rather
/// than the body's (taken from the reference)?
fn is_rotor_slot(i: usize) -> bool {
    (INFLOW..YAW_FILTER).contains(&i) || i >= BLADES
}

/// The reference's body at fraction `f` of the way from `a` to `b` (the
/// azimuth unwrapped, the attitude renormalised), with `rotor`'s rotor
/// slots.
fn between(a: &StateVector, b: &StateVector, f: f64, rotor: &StateVector) -> StateVector {
    let mut s = *rotor;
    let tau = std::f64::consts::TAU;
    for i in (0..N_STATES).filter(|&i| !is_rotor_slot(i)) {
        let mut end = b.x[i];
        if i == AZIMUTH && end < a.x[i] {
            end += tau;
        }
        s.x[i] = a.x[i] + f * (end - a.x[i]);
    }
    s.set_quat(s.quat().normalized());
    s.time = a.time + f * (b.time - a.time);
    s
}

/// Put the reference's tip-path plane, at fraction `f` of a step of
/// length `dt` from `a` to `b`, into the flap slots of `s`.
fn impose_tpp(s: &mut StateVector, a: &Sample, b: &Sample, f: f64, dt: f64) {
    let tpp = std::array::from_fn(|k| a.tpp[k] + f * (b.tpp[k] - a.tpp[k]));
    let mut x: [f64; N_FLAP] = flap_dynamics::settled(tpp);
    for k in 0..3 {
        x[3 + k] = (b.tpp[k] - a.tpp[k]) / dt;
    }
    s.x[FLAP..FLAP + N_FLAP].copy_from_slice(&x);
}

/// Drive the surrogate of `p` along `samples`: its rotor states start
/// settled at the first sample and are marched by RK4 between samples,
/// the body interpolated linearly within each step. Returns the
/// surrogate's outputs at every sample (its body accelerations are what it
/// would give the reference's body there).
pub fn drive(p: &Params, samples: &[Sample], flap: FlapSource) -> Result<Vec<Outputs>, DriveError> {
    let s = match &p.rotor_model {
        crate::rotor_model::Rotor::Surrogate { surrogate, .. } => surrogate.as_ref(),
        _ => return Err(DriveError::NotASurrogate),
    };
    if flap == FlapSource::Reference && s.flap().is_none() {
        return Err(DriveError::NoFlapState);
    }
    if samples.len() < 2 {
        return Err(DriveError::TooShort(samples.len()));
    }
    if let Some(k) = (1..samples.len()).find(|&k| {
        let (t0, t1) = (samples[k - 1].state.time, samples[k].state.time);
        !(t1 > t0 && t1.is_finite())
    }) {
        return Err(DriveError::NotIncreasing {
            index: k,
            time_s: samples[k].state.time,
        });
    }
    let mut rotor = samples[0].state;
    surrogate::settle(p, &mut rotor, &samples[0].stick, s);
    let n = samples.len();
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        // The step from sample k (the last sample ends the step before it).
        let (a, b, f) = match samples.get(k + 1) {
            Some(b) => (&samples[k], b, 0.0),
            None => (&samples[k - 1], &samples[k], 1.0),
        };
        let dt = b.state.time - a.state.time;
        let stage = |r: &StateVector, f: f64| {
            let mut x = between(&a.state, &b.state, f, r);
            if flap == FlapSource::Reference {
                impose_tpp(&mut x, a, b, f, dt);
            }
            x
        };
        let now = stage(&rotor, f);
        out.push(outputs(p, &now, &samples[k].stick));
        if k + 1 == n {
            break;
        }
        let d = |x: &StateVector| evaluate(p, x, &a.stick, BodyMode::Free, None);
        let moved = |k: &[f64; N_STATES], h: f64| {
            let mut r = rotor;
            for i in (0..N_STATES).filter(|&i| is_rotor_slot(i)) {
                r.x[i] += h * k[i];
            }
            r
        };
        let k1 = d(&now);
        let k2 = d(&stage(&moved(&k1, dt / 2.0), 0.5));
        let k3 = d(&stage(&moved(&k2, dt / 2.0), 0.5));
        let k4 = d(&stage(&moved(&k3, dt), 1.0));
        for i in (0..N_STATES).filter(|&i| is_rotor_slot(i)) {
            rotor.x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            if !rotor.x[i].is_finite() {
                return Err(DriveError::Diverged {
                    time_s: b.state.time,
                    state: StateVector::name(i),
                });
            }
        }
    }
    Ok(out)
}

fn outputs(p: &Params, s: &StateVector, stick: &Stick) -> Outputs {
    let mut o = Outputs::default();
    evaluate(p, s, stick, BodyMode::Free, Some(&mut o));
    o
}
