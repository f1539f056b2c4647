//! Free-flight periodic trim (the thesis's `Trim.exc`, done by Newton).
//!
//! Unknowns: pitch θ, roll φ and the four stick positions (trim offsets).
//! Residual: the six body accelerations (u̇ v̇ ẇ in ft/s², ṗ q̇ ṙ in rad/s²)
//! averaged over whole rotor revolutions with the body held at the flight
//! condition while the rotor and inflow run free (`BodyMode::Held`), after
//! the transients have settled. Newton with a finite-difference Jacobian
//! (Broyden updates between refreshes), a step limit, a backtracking line
//! search and the stick stops as bounds. Failures explain themselves: the
//! residual history, the saturated control and the last state come back in
//! the result.

use crate::controls::Stick;
use crate::dynamics::{solve6, BodyMode};
use crate::model::Model;
use crate::params::Params;
use crate::state::*;
use crate::vec3::{Quat, Vec3};

/// Largest airspeed step of the cold-start continuation from hover (kt).
pub const CONTINUATION_STEP_KT: f64 = 30.0;

/// Knots to ft/s (thesis `k2f`).
pub const KT_TO_FPS: f64 = 6076.115 / 3600.0;

/// The flight condition to trim at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimCondition {
    /// Equivalent airspeed (kt).
    pub airspeed_kt: f64,
    /// Rate of climb (ft/min), negative in descent.
    pub climb_fpm: f64,
    /// Horizontal flight-path angle relative to the nose (deg, + right):
    /// the thesis's `gamhr`. Zero for straight flight along the nose.
    pub track_deg: f64,
    pub altitude_ft: f64,
}

impl TrimCondition {
    pub fn level(airspeed_kt: f64, altitude_ft: f64) -> Self {
        TrimCondition {
            airspeed_kt,
            climb_fpm: 0.0,
            track_deg: 0.0,
            altitude_ft,
        }
    }
}

/// Settings of the trim algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimOptions {
    /// Revolutions run after each change before averaging.
    pub settle_revs: usize,
    /// Revolutions averaged.
    pub average_revs: usize,
    pub max_iterations: usize,
    /// Largest acceptable |residual| in each axis (ft/s², rad/s²).
    pub tolerance: f64,
}

impl Default for TrimOptions {
    fn default() -> Self {
        TrimOptions {
            settle_revs: 4,
            average_revs: 2,
            max_iterations: 40,
            tolerance: 1e-4,
        }
    }
}

/// Names of the unknowns, in the thesis's pairing order with the residual
/// (θ–u̇, φ–v̇, collective–ẇ, lateral–ṗ, longitudinal–q̇, pedal–ṙ).
pub const UNKNOWNS: [&str; 6] = [
    "pitch",
    "roll",
    "collective",
    "lateral",
    "longitudinal",
    "pedal",
];
/// Names of the residual components.
pub const RESIDUALS: [&str; 6] = ["du/dt", "dv/dt", "dw/dt", "dp/dt", "dq/dt", "dr/dt"];

/// One Newton iteration, for the failure report.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimIteration {
    pub residual: [f64; 6],
    pub unknowns: [f64; 6],
    pub step_fraction: f64,
}

#[derive(Debug, Clone)]
pub struct TrimResult {
    pub condition: TrimCondition,
    pub converged: bool,
    pub iterations: usize,
    /// Final averaged body accelerations.
    pub residual: [f64; 6],
    pub pitch: f64,
    pub roll: f64,
    /// Trim stick positions (inches from the reference stops).
    pub stick: Stick,
    /// Control at a stop when trim failed or converged against it.
    pub limiting_control: Option<&'static str>,
    /// Why it failed, in words, when it did.
    pub message: Option<String>,
    /// The thesis's diagonal trim matrix: d(u̇)/dθ, d(v̇)/dφ, d(ẇ)/dxc,
    /// d(ṗ)/dxa, d(q̇)/dxb, d(ṙ)/dxp (per rad or per inch).
    pub jacobian_diag: [f64; 6],
    pub history: Vec<TrimIteration>,
    /// Trimmed state (rotor periodic, body at the condition), ready to fly.
    pub state: StateVector,
}

/// Invalid trim requests.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    #[error("airspeed must be a finite number from 0 to 250 kt, got {0}")]
    Airspeed(f64),
    #[error("climb rate {climb_fpm} ft/min is faster than the airspeed ({airspeed_fps:.1} ft/s true) allows")]
    ClimbExceedsAirspeed { climb_fpm: f64, airspeed_fps: f64 },
    #[error("{0} must be a finite number")]
    NotFinite(&'static str),
}

/// Body-axis velocity for the condition at attitude (φ, θ), heading 0.
fn body_velocity(cond: &TrimCondition, rho: f64, phi: f64, theta: f64) -> Result<Vec3, TrimError> {
    let vt = cond.airspeed_kt * KT_TO_FPS * (crate::atmosphere::RHO_SL / rho).sqrt();
    let vz = cond.climb_fpm / 60.0;
    let vh = if vt < vz.abs() {
        if cond.airspeed_kt > 0.0 {
            return Err(TrimError::ClimbExceedsAirspeed {
                climb_fpm: cond.climb_fpm,
                airspeed_fps: vt,
            });
        }
        0.0 // vertical climb or descent from hover
    } else {
        (vt * vt - vz * vz).sqrt()
    };
    let chi = cond.track_deg.to_radians();
    let v_e = Vec3::new(vh * chi.cos(), vh * chi.sin(), -vz);
    Ok(Quat::from_euler(phi, theta, 0.0)
        .earth_from_body()
        .tmul_vec(v_e))
}

struct Evaluator<'a> {
    params: &'a Params,
    cond: TrimCondition,
    opts: TrimOptions,
    rho: f64,
    /// Multiplies the settling and averaging revolutions; raised when the
    /// residual is too noisy for the line search to make progress.
    patience: usize,
}

impl Evaluator<'_> {
    /// Averaged accelerations for unknowns `x`, starting the rotor from
    /// `rotor` (its body part is overwritten). Returns the end state too.
    fn residual(
        &mut self,
        x: &[f64; 6],
        rotor: &StateVector,
        settle: usize,
    ) -> ([f64; 6], StateVector) {
        let mut p = self.params.clone();
        p.trim = stick_of(x);
        let mut m = Model::new(p);
        m.set_body_mode(BodyMode::Held);
        let mut s = *rotor;
        s.time = 0.0;
        s.set_vec3(POS, Vec3::new(0.0, 0.0, -self.cond.altitude_ft));
        s.set_quat(Quat::from_euler(x[1], x[0], 0.0));
        s.set_vec3(RATE, Vec3::ZERO);
        match body_velocity(&self.cond, self.rho, x[1], x[0]) {
            Ok(v) => s.set_vec3(VEL, v),
            Err(_) => return ([f64::NAN; 6], s),
        }
        m.set_state(s);
        // A surrogate starts each trial settled: its load modes decay more
        // slowly than the averaging window (a blade-element rotor carries
        // its blades over from the last trial instead).
        m.settle_rotor();
        let spr = m.params().steps_per_rev;
        let u = Stick::default();
        for _ in 0..settle * self.patience * spr {
            if m.step(&u).is_err() {
                return ([f64::NAN; 6], *m.state());
            }
        }
        match average_accelerations(&mut m, self.opts.average_revs * self.patience) {
            Some(acc) => (acc, *m.state()),
            None => ([f64::NAN; 6], *m.state()),
        }
    }
}

/// Body accelerations (u̇ v̇ ẇ in ft/s², ṗ q̇ ṙ in rad/s²) averaged over
/// `revs` whole revolutions of `m`'s current mode, stepping it with zero
/// pilot input; `None` if a step fails.
pub fn average_accelerations(m: &mut Model, revs: usize) -> Option<[f64; 6]> {
    let u = Stick::default();
    let n = revs * m.params().steps_per_rev;
    let mut acc = [0.0; 6];
    for _ in 0..n {
        m.step(&u).ok()?;
        let a = m.outputs(&u).accelerations();
        for k in 0..6 {
            acc[k] += a[k] / n as f64;
        }
    }
    Some(acc)
}

fn stick_of(x: &[f64; 6]) -> Stick {
    Stick {
        col: x[2],
        lat: x[3],
        lon: x[4],
        ped: x[5],
    }
}

/// Weighted size of a residual: angular terms count at a 10 ft lever.
fn merit(r: &[f64; 6]) -> f64 {
    let w = [1.0, 1.0, 1.0, 10.0, 10.0, 10.0];
    r.iter()
        .zip(w)
        .map(|(a, b)| (a * b) * (a * b))
        .sum::<f64>()
        .sqrt()
}

fn max_abs(r: &[f64; 6]) -> f64 {
    r.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Bounds of each unknown: attitude ±45°, sticks at their stops.
fn bounds(p: &Params) -> [(f64, f64); 6] {
    let r = &p.rigging;
    let a = 45f64.to_radians();
    [
        (-a, a),
        (-a, a),
        r.col.stops(),
        r.lat.stops(),
        r.lon.stops(),
        r.ped.stops(),
    ]
}

/// Trim the vehicle at `cond`, starting from `guess` (previous point of a
/// sweep) or from the config's trim offsets and a level attitude.
/// Trim at `cond` from hover in `steps` equal steps of airspeed and climb
/// rate, each from the last; the first stage that fails ends it.
fn walk(
    params: &Params,
    cond: &TrimCondition,
    opts: &TrimOptions,
    steps: usize,
) -> Result<TrimResult, TrimError> {
    let mut prev: Option<TrimResult> = None;
    for k in 0..steps {
        let f = k as f64 / steps as f64;
        let c = TrimCondition {
            airspeed_kt: cond.airspeed_kt * f,
            climb_fpm: cond.climb_fpm * f,
            ..*cond
        };
        let t = trim(params, &c, prev.as_ref(), opts)?;
        if !t.converged {
            return Ok(t);
        }
        prev = Some(t);
    }
    trim(params, cond, prev.as_ref(), opts)
}

pub fn trim(
    params: &Params,
    cond: &TrimCondition,
    guess: Option<&TrimResult>,
    opts: &TrimOptions,
) -> Result<TrimResult, TrimError> {
    for (name, v) in [
        ("altitude", cond.altitude_ft),
        ("climb rate", cond.climb_fpm),
        ("track angle", cond.track_deg),
    ] {
        if !v.is_finite() {
            return Err(TrimError::NotFinite(name));
        }
    }
    if !(cond.airspeed_kt.is_finite() && (0.0..=250.0).contains(&cond.airspeed_kt)) {
        return Err(TrimError::Airspeed(cond.airspeed_kt));
    }
    let rho = crate::atmosphere::standard(cond.altitude_ft).rho;
    body_velocity(cond, rho, 0.0, 0.0)?;
    // From a cold start, walk up from hover in steps of at most 30 kt: each
    // trim starts from the last, where Newton's first Jacobian is reliable.
    // The walk keeps the flight-path angle, so it starts from a plain
    // hover: a descent walked at its full rate would start in the vortex
    // ring, where momentum inflow has no steady answer.
    // A walk whose steps were too long for that (a steep descent, where
    // the inflow changes fast with speed) goes once more in half steps; if
    // that fails too, the walk that got further tells why.
    if guess.is_none() && cond.airspeed_kt > CONTINUATION_STEP_KT {
        let steps = (cond.airspeed_kt / CONTINUATION_STEP_KT).ceil() as usize;
        let t = walk(params, cond, opts, steps)?;
        if t.converged {
            return Ok(t);
        }
        let finer = walk(params, cond, opts, 2 * steps)?;
        let further = finer.converged || finer.condition.airspeed_kt > t.condition.airspeed_kt;
        return Ok(if further { finer } else { t });
    }
    let mut ev = Evaluator {
        params,
        cond: *cond,
        opts: *opts,
        rho,
        patience: 1,
    };
    let lim = bounds(params);
    let clamp = |x: [f64; 6]| {
        let mut y = x;
        for k in 0..6 {
            y[k] = y[k].clamp(lim[k].0, lim[k].1);
        }
        y
    };
    let (mut x, mut rotor, settle0) = match guess {
        Some(g) => (
            [
                g.pitch,
                g.roll,
                g.stick.col,
                g.stick.lat,
                g.stick.lon,
                g.stick.ped,
            ],
            g.state,
            opts.settle_revs,
        ),
        None => {
            let t = params.trim;
            let mut m = Model::new(params.clone());
            m.set_body_mode(BodyMode::Held);
            (
                [
                    params.initial.pitch,
                    params.initial.roll,
                    t.col,
                    t.lat,
                    t.lon,
                    t.ped,
                ],
                *m.state(),
                3 * opts.settle_revs,
            )
        }
    };
    x = clamp(x);
    let (mut r, s) = ev.residual(&x, &rotor, settle0);
    rotor = s;
    let delta = [0.01, 0.01, 0.05, 0.05, 0.05, 0.05];
    let max_step = [3f64.to_radians(), 3f64.to_radians(), 1.0, 1.0, 1.0, 1.0];
    let mut jac = [[0.0; 6]; 6];
    // `have_jac`: a Jacobian is at hand; `jac_fd`: it is a fresh finite-
    // difference one rather than a Broyden update.
    let (mut have_jac, mut jac_fd) = (false, false);
    let mut history = vec![TrimIteration {
        residual: r,
        unknowns: x,
        step_fraction: 0.0,
    }];
    let mut message = None;
    let mut converged = max_abs(&r) < opts.tolerance;
    let mut iterations = 0;
    // Finite-difference steps, in turn, for a Jacobian whose Newton step
    // the line search rejected: a residual that is only piecewise smooth
    // (a rotor map's multilinear cells) has a different slope on each side
    // of a cell face, and a difference across the face points the wrong way.
    const STEPS: [f64; 4] = [1.0, -1.0, 0.125, -0.125];
    let mut fd = 0;
    let jacobian = |ev: &mut Evaluator, x: &[f64; 6], r: &[f64; 6], rotor: &StateVector, k: f64| {
        let mut j = [[0.0; 6]; 6];
        for c in 0..6 {
            let mut xp = *x;
            let d = k * delta[c];
            // Step away from a bound rather than through it.
            let d = if x[c] + d > lim[c].1 || x[c] + d < lim[c].0 {
                -d
            } else {
                d
            };
            xp[c] += d;
            let (rp, _) = ev.residual(&xp, rotor, opts.settle_revs);
            for row in 0..6 {
                j[row][c] = (rp[row] - r[row]) / d;
            }
        }
        j
    };
    while !converged && iterations < opts.max_iterations {
        if !r.iter().all(|v| v.is_finite()) {
            message =
                Some("the model diverged while trimming; the last iterate is reported".into());
            break;
        }
        iterations += 1;
        if !have_jac {
            jac = jacobian(&mut ev, &x, &r, &rotor, STEPS[fd]);
            have_jac = true;
            jac_fd = true;
        }
        let Some(mut dx) = solve6(jac, r.map(|v| -v)) else {
            message = Some("the trim Jacobian is singular: a control has lost authority".into());
            break;
        };
        let scale = (0..6)
            .map(|k| (dx[k].abs() / max_step[k]).max(1.0))
            .fold(1.0f64, f64::max);
        for v in dx.iter_mut() {
            *v /= scale;
        }
        let mut frac = 1.0;
        let mut accepted = None;
        for _ in 0..5 {
            let mut xn = x;
            for k in 0..6 {
                xn[k] += frac * dx[k];
            }
            let xn = clamp(xn);
            let (rn, sn) = ev.residual(&xn, &rotor, opts.settle_revs);
            if rn.iter().all(|v| v.is_finite()) && merit(&rn) < merit(&r) {
                accepted = Some((xn, rn, sn));
                break;
            }
            frac *= 0.5;
        }
        match accepted {
            Some((xn, rn, sn)) => {
                // Broyden's rank-one update of the Jacobian.
                let s: Vec<f64> = (0..6).map(|k| xn[k] - x[k]).collect();
                let ss: f64 = s.iter().map(|v| v * v).sum();
                if ss > 0.0 {
                    for row in 0..6 {
                        let js: f64 = (0..6).map(|k| jac[row][k] * s[k]).sum();
                        let y = rn[row] - r[row];
                        for k in 0..6 {
                            jac[row][k] += (y - js) * s[k] / ss;
                        }
                    }
                }
                jac_fd = false;
                fd = 0;
                x = xn;
                r = rn;
                rotor = sn;
                history.push(TrimIteration {
                    residual: r,
                    unknowns: x,
                    step_fraction: frac,
                });
                converged = max_abs(&r) < opts.tolerance;
                // Refresh the Jacobian every few iterations.
                if iterations % 4 == 0 {
                    have_jac = false;
                }
            }
            // A Broyden Jacobian failed: retry with a fresh one.
            None if !jac_fd => have_jac = false,
            // A fresh one failed too: the residual is noisy (slow lag
            // transients). Settle and average longer, and try again.
            None if ev.patience < 4 => {
                ev.patience *= 2;
                let (rn, sn) = ev.residual(&x, &rotor, opts.settle_revs);
                r = rn;
                rotor = sn;
                have_jac = false;
                converged = max_abs(&r) < opts.tolerance;
            }
            // Still none: difference the other way, then closer.
            None if fd + 1 < STEPS.len() => {
                fd += 1;
                have_jac = false;
            }
            None => {
                message = Some("no step along the Newton direction reduces the residual".into());
                break;
            }
        }
    }
    // A control held at its stop when the residual is not zero limits trim.
    let at_stop: Vec<usize> = (2..6)
        .filter(|&k| (x[k] - lim[k].0).abs() < 1e-9 || (x[k] - lim[k].1).abs() < 1e-9)
        .collect();
    let limiting_control = at_stop.first().map(|&k| UNKNOWNS[k]);
    if !converged {
        let worst = (0..6)
            .max_by(|&a, &b| r[a].abs().total_cmp(&r[b].abs()))
            .unwrap_or(0);
        let base = message
            .take()
            .unwrap_or_else(|| format!("no convergence in {iterations} iterations"));
        let stop = match limiting_control {
            Some(c) => format!("; the {c} control is at its stop"),
            None => String::new(),
        };
        message = Some(format!(
            "trim at {:.1} kt failed: {base}{stop}; largest residual {} = {:.3e}",
            cond.airspeed_kt, RESIDUALS[worst], r[worst]
        ));
    }
    let jacobian_diag = [
        jac[0][0], jac[1][1], jac[2][2], jac[3][3], jac[4][4], jac[5][5],
    ];
    let mut state = rotor;
    state.time = 0.0;
    state.set_vec3(POS, Vec3::new(0.0, 0.0, -cond.altitude_ft));
    state.set_quat(Quat::from_euler(x[1], x[0], 0.0));
    state.set_vec3(RATE, Vec3::ZERO);
    state.set_vec3(VEL, body_velocity(cond, rho, x[1], x[0])?);
    Ok(TrimResult {
        condition: *cond,
        converged,
        iterations,
        residual: r,
        pitch: x[0],
        roll: x[1],
        stick: stick_of(&x),
        limiting_control: if converged { None } else { limiting_control },
        message,
        jacobian_diag,
        history,
        state,
    })
}

impl TrimResult {
    /// One line for people: speed, iterations, attitude and sticks.
    pub fn summary(&self) -> String {
        let s = self.stick;
        format!(
            "{:.1} kt in {} iterations: pitch {:.2}°, roll {:.2}°, stick lat {:.3} lon {:.3} col {:.3} ped {:.3} in",
            self.condition.airspeed_kt,
            self.iterations,
            self.pitch.to_degrees(),
            self.roll.to_degrees(),
            s.lat,
            s.lon,
            s.col,
            s.ped
        )
    }
}

/// A model placed at a trim result: trim offsets set, state restored,
/// body free.
pub fn trimmed_model(params: &Params, t: &TrimResult) -> Model {
    let mut p = params.clone();
    p.trim = t.stick;
    let mut m = Model::new(p);
    m.set_state(t.state);
    m
}
