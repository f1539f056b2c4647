//! Equations of motion of a body flying on a surrogate rotor
//! ([`crate::rotor_model::RotorSurrogate`]; derivation in docs/ROTOR_MAP.md).
//!
//! The blades join the fuselage's 6×6 mass matrix with their apparent mass
//! ([`BladeInertia`]: rigid, less what the flap and lag hinges free). The
//! surrogate is weightless: its answers to the hub's acceleration are read
//! at a − g, which is how weightless blades move like weighted ones. It
//! supplies everything else the blades do to the
//! hub (aerodynamics, flapping, the velocity-product and gyroscopic terms of
//! their periodic motion) as quasi-static loads. A hinged blade passes them
//! to the hub only as it moves on its hinges: the loads its flapping
//! carries act at once, with the flapping's departure from its settled
//! value added ([`crate::flap_dynamics`]); the in-plane answer to the hub's
//! acceleration and the yaw moment are felt through the lag modes that
//! carry them ([`crate::load_modes`]). The blade slots of the state hold
//! those modes and the flap coordinates, the first inflow slot the lagged
//! λ_i.

use crate::airframe::RotorWake;
use crate::controls::Stick;
use crate::dynamics::{
    cholesky, put3, solve6, solve6_near_spd, BodyMode, FlightFrame, Outputs, RotorReport, NC,
};
use crate::flap_dynamics::{self, N_FLAP};
use crate::load_modes::{CollectiveMode, CyclicMode, LagHinge};
use crate::params::Params;
use crate::rotor_model::{BladeInertia, HubAnswer, HubLoads, HubQuery, RotorSurrogate};
use crate::state::*;
use crate::vec3::{Mat3, Vec3};
use nalgebra::Complex;

/// First state slot of the lagged hub loads (the blade slots, unused here).
pub const LAGGED: usize = BLADES;
/// Lagged values: the hub yaw moment, the tip-path-plane tilt a1s, b1s,
/// and the in-plane force (x, y) the hub's in-plane acceleration adds.
pub const N_LAGGED: usize = 5;
const YAW_MOMENT: usize = 0;
const TILT: usize = 1;
const INPLANE: usize = 3;
/// First state slot of the modes' rates.
pub const RATES: usize = LAGGED + N_LAGGED;
/// The blades' in-plane answer to an in-plane hub acceleration (their
/// centre of mass lagging behind) follows the cyclic lag modes.
const LAG_PAIR: (usize, usize) = (INPLANE, RATES);
/// The hub yaw moment follows the collective lag mode.
const YAW: (usize, usize) = (YAW_MOMENT, RATES + 2);
/// First state slot of the flap coordinates ([`crate::flap_dynamics`]).
pub const FLAP: usize = RATES + 3;
/// Blade slots a surrogate uses: lagged values, the modes' rates, the
/// flapping.
pub const N_SLOTS: usize = N_LAGGED + 3 + N_FLAP;
// The linear model maps 16 blade slots (`linear::to_linear_with`).
const _: () = assert!(N_SLOTS <= 16);

/// The lagged quantities' quasi-static targets, in state order: `l` with
/// the hub accelerating, and `inplane`, the in-plane force that the hub's
/// inertial acceleration in the plane adds (what the lag modes carry).
fn targets(l: &HubLoads, inplane: Vec3) -> [f64; N_LAGGED] {
    [l.moment.z, l.tpp[1], l.tpp[2], inplane.x, inplane.y]
}

/// The pair at slot `k` as one complex number.
fn pair(x: &[f64], k: usize) -> Complex<f64> {
    Complex::new(x[k], x[k + 1])
}

fn put_pair(x: &mut [f64], k: usize, w: Complex<f64>) {
    x[k] = w.re;
    x[k + 1] = w.im;
}

/// The body a surrogate rotor flies: the fuselage and the blades' rigid
/// and apparent mass. None of it changes in flight, so the 6×6 mass matrix
/// is formed and factored once, when the surrogate is installed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurrogateBody {
    pub blades: BladeInertia,
    /// Fuselage inertia about the cg in shaft axes (slug·ft²).
    pub fuselage_inertia: Mat3,
    /// ν_β² − 1 = e S1 / S2: the flap frequency's excess over 1/rev that
    /// the hinge offset gives (no flap spring).
    pub flap_stiffness: f64,
    /// The lag hinge: it sets the lag modes the in-plane loads reach the
    /// hub through.
    pub lag_hinge: LagHinge,
    /// The modes at the nominal rotor speed and the surrogate's load lag,
    /// formed once (the governed rotor stays at that speed).
    modes: LoadModes,
    /// The mass matrix over (V, ω) in shaft axes, and whether it is
    /// positive definite (if not, the inertia data are bad and every
    /// acceleration is NaN).
    mass_matrix: [[f64; 6]; 6],
    /// Its inverse (NaN if it is singular), to turn a load back into the
    /// accelerations it gives.
    mass_inverse: [[f64; 6]; 6],
    positive_definite: bool,
}

impl SurrogateBody {
    /// The part of the blades' weight in gravity `g_s` (shaft axes) that
    /// their apparent mass carries at once: M_app·(g, 0), a force and a
    /// moment about the cg (shaft axes).
    pub fn apparent_weight(&self, g_s: Vec3) -> (Vec3, Vec3) {
        let m = &self.blades.mass_matrix;
        let row = |r: usize| m[r][0] * g_s.x + m[r][1] * g_s.y + m[r][2] * g_s.z;
        (
            Vec3::new(row(0), row(1), row(2)),
            Vec3::new(row(3), row(4), row(5)),
        )
    }

    /// The body of vehicle `p` on a surrogate whose loads lag by `tau` (s).
    pub fn of(p: &Params, tau: f64) -> SurrogateBody {
        let blades = BladeInertia::of(p);
        let c_sb = &p.rotor.shaft_from_body;
        let i_f = c_sb.mul_mat(&p.inertia).mul_mat(&c_sb.transpose());
        let mut a = [[0.0; NC]; NC];
        for r in 0..6 {
            a[r][..6].copy_from_slice(&blades.mass_matrix[r]);
        }
        for k in 0..3 {
            a[k][k] += p.fuselage_mass;
        }
        put3(&mut a, 3, 3, &i_f);
        let mass_matrix: [[f64; 6]; 6] = std::array::from_fn(|r| std::array::from_fn(|c| a[r][c]));
        let columns: [[f64; 6]; 6] = std::array::from_fn(|c| {
            let unit = std::array::from_fn(|r| f64::from(u8::from(r == c)));
            solve6(mass_matrix, unit).unwrap_or([f64::NAN; 6])
        });
        let mass_inverse = std::array::from_fn(|r| std::array::from_fn(|c| columns[c][r]));
        let (lag_c, lag_k) = p.rotor.lag_restraint(p.physics.lag_damper);
        let flap_stiffness = p.rotor.hinge_offset * p.rotor.mass.s1 / p.rotor.mass.s2;
        let lag_hinge = LagHinge {
            damping: lag_c / p.rotor.mass.s2,
            spring: lag_k / p.rotor.mass.s2,
            centrifugal: flap_stiffness,
        };
        SurrogateBody {
            blades,
            fuselage_inertia: i_f,
            flap_stiffness,
            lag_hinge,
            modes: LoadModes::at(p.rotor.nominal_speed, tau, &lag_hinge),
            mass_matrix,
            mass_inverse,
            positive_definite: cholesky(&mut a, 6),
        }
    }
}

/// The query a state and swashplate put to the surrogate, from the frame
/// the evaluation has already computed.
fn query(f: &FlightFrame, azimuth: f64) -> HubQuery {
    HubQuery {
        hub_air_velocity: f.v_s + f.w_s.cross(f.r_hub) - f.wind_s,
        rates: f.w_s,
        collective: f.swash.collective,
        a1s: f.swash.a1s,
        b1s: f.swash.b1s,
        azimuth,
        hub_acceleration: Vec3::ZERO,
        angular_acceleration: Vec3::ZERO,
    }
}

/// The query the state `st` with pilot input `pilot` puts to a surrogate.
pub fn hub_query(p: &Params, st: &StateVector, pilot: &Stick) -> HubQuery {
    query(&FlightFrame::of(p, st, pilot), st.x[AZIMUTH])
}

/// Put the lagged loads and inflow of `st` at their quasi-static values for
/// pilot input `pilot`, unaccelerated (a start with the rotor settled).
pub fn settle(p: &Params, st: &mut StateVector, pilot: &Stick, s: &dyn RotorSurrogate) {
    let frame = FlightFrame::of(p, st, pilot);
    let q = query(&frame, st.x[AZIMUTH]);
    let qs = s.loads(&q);
    st.x[INFLOW] = qs.induced_inflow;
    for k in 1..crate::inflow::MAX_INFLOW_STATES {
        st.x[INFLOW + k] = 0.0;
    }
    for k in LAGGED..N_STATES {
        st.x[k] = 0.0;
    }
    st.x[LAGGED..LAGGED + N_LAGGED].copy_from_slice(&targets(&qs, Vec3::ZERO));
    if s.flap().is_some() {
        st.x[FLAP..FLAP + N_FLAP].copy_from_slice(&flap_dynamics::settled(qs.tpp));
    }
}

/// The lag modes at one rotor speed and load lag.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LoadModes {
    omega: f64,
    tau: f64,
    lag: CyclicMode,
    collective: Option<CollectiveMode>,
}

impl LoadModes {
    fn at(omega: f64, tau: f64, hinge: &LagHinge) -> LoadModes {
        LoadModes {
            omega,
            tau,
            lag: CyclicMode::lag(omega, hinge),
            collective: CollectiveMode::lag(omega, hinge),
        }
    }
}

impl SurrogateBody {
    /// The load modes at rotor speed `omega` and load lag `tau`: the ones
    /// formed at install when they match (always, on the governed rotor).
    fn modes_at(&self, omega: f64, tau: f64) -> LoadModes {
        if omega == self.modes.omega && tau == self.modes.tau {
            self.modes
        } else {
            LoadModes::at(omega, tau, &self.lag_hinge)
        }
    }
}

/// The in-plane force an in-plane hub acceleration `hub` adds to the
/// answer (beyond the apparent mass the body carries).
fn inplane_answer(answer: &HubAnswer, hub: Vec3) -> Vec3 {
    let [ax, ay, ..] = &answer.per_acceleration;
    let f = ax.force * hub.x + ay.force * hub.y;
    Vec3::new(f.x, f.y, 0.0)
}

/// The loads the hub feels at once, not through a lag mode: the force but
/// its lag-carried in-plane part, and the moment but its yaw. `turn` is the
/// inertial in-plane acceleration of a hub turning at constant body-axis
/// velocity (see `evaluate`).
fn direct(answer: &HubAnswer, hub: Vec3, angular: Vec3, turn: Vec3) -> (Vec3, Vec3) {
    let l = answer.accelerated(hub, angular);
    direct_part(l.force, l.moment, inplane_answer(answer, hub + turn))
}

/// Of a force and moment, the part the hub feels at once: the force less
/// the `inplane` part the lag modes carry, the moment less its yaw (the
/// collective lag mode carries that).
fn direct_part(force: Vec3, moment: Vec3, inplane: Vec3) -> (Vec3, Vec3) {
    (force - inplane, Vec3::new(moment.x, moment.y, 0.0))
}

/// ∂(generalised force)/∂(V̇, ω̇) of the direct loads: they follow the
/// accelerations at once, so the equations of motion solve for both.
fn direct_jacobian(answer: &HubAnswer, r_hub: Vec3) -> [[f64; 6]; 6] {
    let mut j = [[0.0; 6]; 6];
    let unit = |k: usize| Vec3::from_array(std::array::from_fn(|i| f64::from(u8::from(i == k))));
    for c in 0..6 {
        // A unit V̇ moves the hub with it; a unit ω̇ turns it about the cg.
        let (hub, angular) = if c < 3 {
            (unit(c), Vec3::ZERO)
        } else {
            (unit(c - 3).cross(r_hub), unit(c - 3))
        };
        let a = [hub.x, hub.y, hub.z, angular.x, angular.y, angular.z];
        let mut f = Vec3::ZERO;
        let mut m = Vec3::ZERO;
        for (d, k) in answer.per_acceleration.iter().zip(a) {
            f += d.force * k;
            m += d.moment * k;
        }
        let (f, m) = direct_part(f, m, inplane_answer(answer, hub));
        let m = m + r_hub.cross(f);
        for r in 0..3 {
            j[r][c] = f.to_array()[r];
            j[3 + r][c] = m.to_array()[r];
        }
    }
    j
}

/// cos and sin of the angle from the level trims' direction of the hub's
/// in-plane airspeed to that of `v_air` (shaft axes). Shaft x points aft,
/// so the trims' hub moves along −x (within 0.2° at 115 kt: a sideslip of
/// 0.6 ft/s); with no in-plane airspeed, none (1, 0): there is no
/// direction to hold, and at hover the flap dynamics are the same in every
/// frame.
fn from_identified_wind(v_air: Vec3) -> (f64, f64) {
    let v_xy = (v_air.x * v_air.x + v_air.y * v_air.y).sqrt();
    if v_xy > 1e-9 {
        (-v_air.x / v_xy, -v_air.y / v_xy)
    } else {
        (1.0, 0.0)
    }
}

/// Flap coordinates turned about the shaft by the angle whose cosine and
/// sine are (c, s): (a1s, b1s) and their rates turn like the x, y of a
/// vector (η = a0 − a1s cos ψ − b1s sin ψ), the coning does not.
fn turn_flap(x: &[f64], c: f64, s: f64) -> [f64; N_FLAP] {
    let mut out = [0.0; N_FLAP];
    out.copy_from_slice(&x[..N_FLAP]);
    for k in [1, 4] {
        out[k] = c * x[k] - s * x[k + 1];
        out[k + 1] = s * x[k] + c * x[k + 1];
    }
    out
}

impl SurrogateBody {
    /// The accelerations `a` (shaft axes, about the cg) a hub load gives,
    /// with that load turned about the shaft by (c, s): M⁻¹ R M a. The hub
    /// force and moment turn; the body, whose inertia is not axisymmetric,
    /// answers the turned load.
    fn turn_hub_load(&self, a: [f64; 6], r_hub: Vec3, c: f64, s: f64) -> [f64; 6] {
        let m = |r: usize| (0..6).map(|k| self.mass_matrix[r][k] * a[k]).sum::<f64>();
        let f = Vec3::new(m(0), m(1), m(2));
        let hub_moment = Vec3::new(m(3), m(4), m(5)) - r_hub.cross(f);
        let turn = |v: Vec3| Vec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z);
        let (f, hub_moment) = (turn(f), turn(hub_moment));
        let moment = hub_moment + r_hub.cross(f);
        let l = [f.x, f.y, f.z, moment.x, moment.y, moment.z];
        std::array::from_fn(|r| (0..6).map(|k| self.mass_inverse[r][k] * l[k]).sum())
    }
}

/// In-plane advance ratio of a hub moving through the air at `v_air`
/// (shaft axes).
pub(crate) fn advance_ratio(v_air: Vec3, tip_speed: f64) -> f64 {
    (v_air.x * v_air.x + v_air.y * v_air.y).sqrt() / tip_speed
}

/// Time derivative of the state with a surrogate rotor (see
/// [`crate::dynamics::evaluate`] for the blade-element one).
pub fn evaluate(
    p: &Params,
    st: &StateVector,
    pilot: &Stick,
    mode: BodyMode,
    out: Option<&mut Outputs>,
    s: &dyn RotorSurrogate,
    body: &SurrogateBody,
) -> [f64; N_STATES] {
    let x = &st.x;
    let rot = &p.rotor;
    let frame = FlightFrame::of(p, st, pilot);
    let FlightFrame {
        air,
        omega,
        v_s,
        w_s,
        g_s,
        r_hub,
        ..
    } = frame;
    let tip_speed = omega * rot.radius;
    let c_sb = &rot.shaft_from_body;

    // The rotor as the body feels it now: the quasi-static loads, those a
    // lag mode carries through it (state), and the N/rev part, which does
    // not lag. One answer, its accelerations applied once they are known.
    let tau = s.load_lag();
    let lagged = &x[LAGGED..LAGGED + N_LAGGED];
    let LoadModes {
        lag, collective, ..
    } = body.modes_at(omega, tau);
    let q = query(&frame, x[AZIMUTH]);
    let answer = if out.is_some() {
        s.answer(&q)
    } else {
        s.answer_dynamics(&q)
    };
    let (f_nrev, m_nrev) = (
        answer.unaccelerated.force_nrev,
        answer.unaccelerated.moment_nrev,
    );
    let mut felt = [0.0; N_LAGGED];
    felt.copy_from_slice(lagged);
    put_pair(
        &mut felt,
        LAG_PAIR.0,
        lag.felt(pair(lagged, LAG_PAIR.0), pair(x, LAG_PAIR.1)),
    );
    if let Some(c) = &collective {
        felt[YAW.0] = c.felt(lagged[YAW.0], x[YAW.1]);
    }
    // The blades lag behind the hub's whole inertial acceleration in the
    // plane, the turn's ω × V_hub included (the rate sensitivities hold
    // that part of the quasi-static answer): it moves to the lag modes.
    let turn = w_s.cross(v_s + w_s.cross(r_hub));
    let lam_i = x[INFLOW];
    let inplane = Vec3::new(felt[INPLANE], felt[INPLANE + 1], 0.0);
    let lag_f = inplane + f_nrev;
    let lag_m = Vec3::new(0.0, 0.0, felt[YAW_MOMENT]) + m_nrev;
    let v_air = q.hub_air_velocity;
    let mu = advance_ratio(v_air, tip_speed);
    let mu_z = v_air.z / tip_speed;
    let wake_skew = mu.atan2(mu_z + lam_i);
    // The tip-path plane: the flapping's own where the surrogate carries
    // it, else the quasi-static tilt lagged.
    let flap_tpp = s.flap().map(|_| [x[FLAP], x[FLAP + 1], x[FLAP + 2]]);

    let af = frame.airframe(
        p,
        RotorWake {
            wake_skew,
            a1s: flap_tpp.map_or(felt[TILT], |t| t[1]),
            induced_velocity: lam_i * tip_speed,
        },
    );

    // Fuselage plus rigid rotor about the cg (shaft axes), the direct loads
    // unaccelerated. The rotor's velocity-product terms are in the
    // surrogate's loads.
    let i_f = &body.fuselage_inertia;
    let f_af = c_sb.mul_vec(af.force);
    let m_af = c_sb.mul_vec(af.moment);
    // The map is built weightless. By the equivalence principle, blades in
    // gravity g on a hub accelerating at a move as weightless blades on a
    // hub accelerating at a − g: every answer of the map to the hub's
    // acceleration reads a − g, and of the blades' weight the body carries
    // at once what their apparent mass does, M_app·(g, 0); the rest reaches
    // it through the map's answer to −g (docs/ROTOR_MAP.md, *Apparent mass*).
    let (f0, m0) = direct(&answer, -g_s, Vec3::ZERO, turn);
    let (w_f, w_m) = body.apparent_weight(g_s);
    let fv = g_s * p.fuselage_mass + w_f + f_af + f0 + lag_f - w_s.cross(v_s) * p.fuselage_mass;
    let fw = m_af + m0 + lag_m + r_hub.cross(f0 + lag_f) + w_m - w_s.cross(i_f.mul_vec(w_s));
    let mut rc = [0.0; 6];
    rc[..3].copy_from_slice(&fv.to_array());
    rc[3..6].copy_from_slice(&fw.to_array());
    // The quasi-static accelerations: (M − J) a = rc, the direct loads'
    // own answer J to the accelerations included.
    let quasi_static = match mode {
        BodyMode::Clamped => [0.0; 6],
        BodyMode::Accelerating(acc) => acc,
        _ => {
            let j = direct_jacobian(&answer, r_hub);
            let m: [[f64; 6]; 6] =
                std::array::from_fn(|r| std::array::from_fn(|c| body.mass_matrix[r][c] - j[r][c]));
            if body.positive_definite {
                solve6_near_spd(m, rc).unwrap_or([f64::NAN; 6])
            } else {
                [f64::NAN; 6]
            }
        }
    };
    // The hub's quasi-static acceleration and the body's angular one.
    let qa = |i: usize| Vec3::new(quasi_static[i], quasi_static[i + 1], quasi_static[i + 2]);
    let (hub_qs, wdot_qs) = (qa(0) + qa(3).cross(r_hub), qa(3));
    // The flapping's departure from its settled value, the tip-path plane
    // of the quasi-static answer, adds to them. The rotor is axisymmetric,
    // so its flap dynamics, identified at level trims, turn with the
    // wind's direction away from the trims' (sideslip).
    let (wc, ws) = from_identified_wind(v_air);
    let flapping = s.flap().map(|f| {
        let tpp = answer.tpp_at(hub_qs - g_s, wdot_qs);
        let settled = turn_flap(&flap_dynamics::settled(tpp), wc, -ws);
        let x_w = turn_flap(&x[FLAP..FLAP + N_FLAP], wc, -ws);
        let mut a = f.answer((mu, mu_z), &settled, &x_w);
        a.rate = turn_flap(&a.rate, wc, ws);
        a
    });
    let mut core = quasi_static;
    if let (Some(fa), BodyMode::Free | BodyMode::Held) = (&flapping, mode) {
        let dv = c_sb.mul_vec(Vec3::from_array([0, 1, 2].map(|i| fa.acceleration[i])));
        let dw = c_sb.mul_vec(Vec3::from_array([3, 4, 5].map(|i| fa.acceleration[i])));
        let a_w = [dv.x, dv.y, dv.z, dw.x, dw.y, dw.z];
        let a = body.turn_hub_load(a_w, r_hub, wc, ws);
        for k in 0..6 {
            core[k] += a[k];
        }
    }
    let wdot_s = Vec3::new(core[3], core[4], core[5]);
    let hub_acc = Vec3::new(core[0], core[1], core[2]) + wdot_s.cross(r_hub);
    // The quasi-static loads the lagged ones follow, for this motion and
    // this acceleration (solved above; the lagged ones only follow).
    let qs = answer.accelerated(hub_acc - g_s, wdot_s);
    let target = targets(&qs, inplane_answer(&answer, hub_acc - g_s + turn));
    let vdot_b = c_sb.tmul_vec(Vec3::new(core[0], core[1], core[2]));
    let wdot_b = c_sb.tmul_vec(wdot_s);

    let mut dx = [0.0; N_STATES];
    frame.kinematics(p, x, mode, vdot_b, wdot_b, &mut dx);
    for k in [TILT, TILT + 1] {
        dx[LAGGED + k] = (target[k] - lagged[k]) / tau;
    }
    // The pair and the yaw moment follow their modes (load_modes.rs).
    let (k, rate) = LAG_PAIR;
    let wdot = pair(x, rate);
    put_pair(&mut dx, LAGGED + k, wdot);
    put_pair(
        &mut dx,
        rate,
        lag.acceleration(pair(lagged, k), wdot, pair(&target, k)),
    );
    let (k, rate) = YAW;
    match &collective {
        Some(c) => {
            dx[LAGGED + k] = x[rate];
            dx[rate] = c.acceleration(lagged[k], x[rate], target[k]);
        }
        None => dx[LAGGED + k] = (target[k] - lagged[k]) / tau,
    }
    if let Some(fa) = &flapping {
        dx[FLAP..FLAP + N_FLAP].copy_from_slice(&fa.rate);
    }
    dx[INFLOW] = (qs.induced_inflow - lam_i) / tau;

    if let Some(o) = out {
        // What the hub feels: the direct loads at the quasi-static
        // accelerations, the lag-carried ones, and the flapping's
        // transient, M (a − a_qs) (force, and moment about the hub).
        let (fd, md) = direct(&answer, hub_qs - g_s, wdot_qs, turn);
        let da: [f64; 6] = std::array::from_fn(|i| core[i] - quasi_static[i]);
        let mf = |r: usize| -> f64 { (0..6).map(|c| body.mass_matrix[r][c] * da[c]).sum() };
        let df = Vec3::new(mf(0), mf(1), mf(2));
        let dm = Vec3::new(mf(3), mf(4), mf(5)) - r_hub.cross(df);
        let hub_f = fd + lag_f + df;
        let hub_m = md + lag_m + dm;
        // The drive answers what the lag hinges pass: the shaft torque's
        // transient is the yaw moment's, opposite.
        let shaft_torque = qs.shaft_torque - (felt[YAW.0] - target[YAW.0]);
        let tpp = flap_tpp.unwrap_or([qs.tpp[0], felt[TILT], felt[TILT + 1]]);
        let norm = air.rho * rot.disc_area() * tip_speed * tip_speed;
        let (tips, azimuths) = tips_from_tpp(p, x[AZIMUTH], &tpp);
        *o = frame.outputs(
            p,
            &af,
            (vdot_b, wdot_b),
            RotorReport {
                hub_force_s: hub_f,
                hub_moment_s: hub_m,
                thrust: qs.thrust,
                aero_torque: qs.aero_torque,
                shaft_torque,
                ct: qs.thrust / norm,
                mu,
                mu_z,
                lambda_induced: lam_i,
                wake_skew,
                tpp,
                tips,
                blade_azimuth: azimuths,
            },
        );
    }
    dx
}

/// Blade tips (body axes, from the cg) on the tip-path plane: blade i at
/// azimuth ψ_i flaps by η = a0 − a1s cos ψ_i − b1s sin ψ_i, the inverse of
/// the tip-path-plane fit in [`crate::dynamics`].
fn tips_from_tpp(p: &Params, psi: f64, tpp: &[f64; 3]) -> ([Vec3; MAX_BLADES], [f64; MAX_BLADES]) {
    let rot = &p.rotor;
    let c_sb = &rot.shaft_from_body;
    let r_hub = c_sb.mul_vec(rot.hub);
    let mut tips = [Vec3::ZERO; MAX_BLADES];
    let mut az = [0.0; MAX_BLADES];
    for i in 0..rot.blades {
        let psi_i = psi + std::f64::consts::TAU * i as f64 / rot.blades as f64;
        let (sp, cp) = psi_i.sin_cos();
        let eta = tpp[0] - tpp[1] * cp - tpp[2] * sp;
        let (se, ce) = eta.sin_cos();
        let tip = Vec3::new(cp * ce, sp * ce, se) * rot.radius;
        tips[i] = c_sb.tmul_vec(r_hub + tip);
        az[i] = psi_i;
    }
    (tips, az)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flap_turn_keeps_the_coning_and_undoes() {
        let x = [0.05, 0.02, -0.01, 0.3, -0.2, 0.1];
        let (c, s) = (0.6, 0.8);
        let y = turn_flap(&x, c, s);
        assert_eq!((y[0], y[3]), (x[0], x[3]));
        // (a1s, b1s) = (0.02, −0.01) turned by 53.13°.
        assert!((y[1] - (0.6 * 0.02 + 0.8 * 0.01)).abs() < 1e-15);
        let back = turn_flap(&y, c, -s);
        assert!(back.iter().zip(&x).all(|(a, b)| (a - b).abs() < 1e-15));
    }

    /// A surrogate that answers the same loads whatever it is asked.
    #[derive(Debug)]
    struct Fixed(HubAnswer);

    impl RotorSurrogate for Fixed {
        fn describe(&self) -> String {
            "fixed answer (test)".into()
        }
        fn answer(&self, _q: &HubQuery) -> HubAnswer {
            self.0
        }
        fn load_lag(&self) -> f64 {
            0.1
        }
    }

    /// The equivalence principle (session 29): a weightless surrogate whose
    /// answers to the hub's acceleration are read at a − g, on a vehicle
    /// with no airframe loads, falls with it at g, and gravity turns
    /// nothing, whatever the blades' answer to an acceleration. Before, the
    /// blades' weight was carried rigidly at the hub while the body moved
    /// their apparent mass, and the held vehicle rolled (`ROTOR_MAP.md`).
    #[test]
    fn issue6_a_weightless_surrogate_falls_with_its_vehicle() {
        let mut p = crate::config::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs/psh.toml"),
        )
        .unwrap();
        p.physics.airframe_aero = false;
        let mut a = HubAnswer::default();
        // The clamped blade-element hub's roll moment per ft/s² of upward
        // acceleration at 115 kt is about −9.65 ft·lb (example
        // rate_and_acceleration); the other numbers are made up.
        a.per_acceleration[2].moment = Vec3::new(9.65, -4.0, 1.5);
        a.per_acceleration[2].force = Vec3::new(3.0, -2.0, 25.0);
        a.per_acceleration[2].tpp = [0.001, -0.0005, 0.0002];
        a.per_acceleration[0].moment = Vec3::new(0.5, 7.0, -0.3);
        a.per_acceleration[0].force = Vec3::new(-12.0, 0.4, 1.0);
        a.unaccelerated.force = Vec3::new(150.0, -40.0, -19000.0);
        p.rotor_model = crate::Rotor::surrogate(&p, std::sync::Arc::new(Fixed(a)));
        let m = crate::Model::new(p.clone());
        let held = |gravity: bool| {
            let mut q = p.clone();
            q.physics.gravity = gravity;
            let mut o = Outputs::default();
            crate::dynamics::evaluate(
                &q,
                m.state(),
                &Stick::default(),
                BodyMode::Held,
                Some(&mut o),
            );
            o.accelerations()
        };
        let (on, off) = (held(true), held(false));
        let fall = Vec3::new(on[0] - off[0], on[1] - off[1], on[2] - off[2]);
        let g_b = m.params().gravity;
        assert!((fall.norm() - g_b).abs() < 1e-9, "{fall:?}");
        for k in 3..6 {
            assert!((on[k] - off[k]).abs() < 1e-12, "{on:?} against {off:?}");
        }
    }

    #[test]
    fn a_turned_hub_load_is_the_load_turned() {
        let p = crate::config::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs/psh.toml"),
        )
        .unwrap();
        let body = SurrogateBody::of(&p, 0.1);
        let r_hub = p.rotor.shaft_from_body.mul_vec(p.rotor.hub);
        let a = [0.3, -0.2, 1.5, 0.04, -0.03, 0.01];
        // Not turned: the same accelerations.
        let same = body.turn_hub_load(a, r_hub, 1.0, 0.0);
        assert!(
            same.iter().zip(&a).all(|(x, y)| (x - y).abs() < 1e-12),
            "{same:?}"
        );
        // Turned by 90°: M a' is the hub force and moment of M a turned.
        let turned = body.turn_hub_load(a, r_hub, 0.0, 1.0);
        let load = |a: &[f64; 6]| -> (Vec3, Vec3) {
            let m = |r: usize| (0..6).map(|k| body.mass_matrix[r][k] * a[k]).sum::<f64>();
            let f = Vec3::new(m(0), m(1), m(2));
            (f, Vec3::new(m(3), m(4), m(5)) - r_hub.cross(f))
        };
        let ((f, h), (f2, h2)) = (load(&a), load(&turned));
        let close = |u: Vec3, v: Vec3| (u - v).norm() < 1e-9 * (1.0 + v.norm());
        assert!(close(f2, Vec3::new(-f.y, f.x, f.z)), "{f2:?} vs {f:?}");
        assert!(close(h2, Vec3::new(-h.y, h.x, h.z)), "{h2:?} vs {h:?}");
    }
}
