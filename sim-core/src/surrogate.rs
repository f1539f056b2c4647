//! Equations of motion of a body flying on a surrogate rotor
//! ([`crate::rotor_model::RotorSurrogate`]; derivation in docs/ROTOR_MAP.md).
//!
//! The blades join the fuselage's 6×6 mass matrix with their apparent mass
//! ([`BladeInertia`]: rigid, less what the flap and lag hinges free), and
//! their weight acts at the hub. The surrogate supplies everything else the blades do to the
//! hub (aerodynamics, flapping, the velocity-product and gyroscopic terms of
//! their periodic motion) as quasi-static loads. A hinged blade passes them
//! to the hub only as it moves on its hinges, so each is felt through the
//! mode that carries it ([`crate::load_modes`]: flap response, cyclic flap,
//! cyclic lag, collective lag): the blade slots of the state hold those
//! modes, and the first inflow slot the lagged λ_i.

use crate::airframe::{self, AirframeLoads, RotorWake};
use crate::controls::Stick;
use crate::dynamics::{cholesky, put3, substitute, BodyMode, FlightFrame, Outputs, NC};
use crate::load_modes::{CollectiveMode, CyclicMode, LagHinge};
use crate::params::Params;
use crate::rotor_model::{BladeInertia, HubAnswer, HubLoads, HubQuery, RotorSurrogate};
use crate::state::*;
use crate::vec3::{Mat3, Vec3};
use nalgebra::Complex;

/// First state slot of the lagged hub loads (the blade slots, unused here).
pub const LAGGED: usize = BLADES;
/// Lagged values: force (3), moment (3), tip-path-plane tilt a1s, b1s (2),
/// and the in-plane force (x, y) the hub's in-plane acceleration adds (2).
pub const N_LAGGED: usize = 10;
const F: usize = 0;
const M: usize = 3;
const TILT: usize = 6;
const INPLANE: usize = 8;
/// First state slot of the modes' rates.
pub const RATES: usize = LAGGED + N_LAGGED;
/// The hub moment (x, y) follows the cyclic flap modes.
const FLAP_PAIR: (usize, usize) = (M, RATES);
/// The blades' in-plane answer to an in-plane hub acceleration (their
/// centre of mass lagging behind) follows the cyclic lag modes.
const LAG_PAIR: (usize, usize) = (INPLANE, RATES + 2);
/// The hub yaw moment follows the collective lag mode.
const YAW: (usize, usize) = (M + 2, RATES + 4);
/// Blade slots a surrogate uses: lagged values and the modes' rates.
pub const N_SLOTS: usize = N_LAGGED + 5;

/// The lagged quantities' quasi-static targets, in state order: `l` with
/// the hub accelerating, of which `inplane` is the in-plane force that the
/// hub's inertial acceleration in the plane adds (what the lag modes
/// carry).
fn targets(l: &HubLoads, inplane: Vec3) -> [f64; N_LAGGED] {
    [
        l.force.x - inplane.x,
        l.force.y - inplane.y,
        l.force.z,
        l.moment.x,
        l.moment.y,
        l.moment.z,
        l.tpp[1],
        l.tpp[2],
        inplane.x,
        inplane.y,
    ]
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
    /// Fuselage plus blades (slug).
    pub mass: f64,
    /// ν_β² − 1 = e S1 / S2: the flap frequency's excess over 1/rev that
    /// the hinge offset gives (no flap spring).
    pub flap_stiffness: f64,
    /// The lag hinge: it sets the lag modes the in-plane loads reach the
    /// hub through.
    pub lag_hinge: LagHinge,
    /// The modes at the nominal rotor speed and the surrogate's load lag,
    /// formed once (the governed rotor stays at that speed).
    modes: LoadModes,
    /// Cholesky factor of the mass matrix over (V, ω) in shaft axes, or
    /// `None` if it is not positive definite (bad inertia data).
    factor: Option<[[f64; NC]; NC]>,
}

impl SurrogateBody {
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
            mass: p.fuselage_mass + blades.mass,
            flap_stiffness,
            lag_hinge,
            modes: LoadModes::at(p.rotor.nominal_speed, tau, flap_stiffness, &lag_hinge),
            factor: cholesky(&mut a, 6).then_some(a),
        }
    }

    /// Accelerations (V̇, ω̇ in shaft axes) for generalised forces `rc`;
    /// NaN if the mass matrix could not be factored.
    fn accelerations(&self, mut rc: [f64; NC]) -> [f64; NC] {
        match &self.factor {
            Some(l) => {
                substitute(l, &mut rc, 6);
                rc
            }
            None => [f64::NAN; NC],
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
    let qs = s.loads(&query(&FlightFrame::of(p, st, pilot), st.x[AZIMUTH]));
    st.x[LAGGED..LAGGED + N_LAGGED].copy_from_slice(&targets(&qs, Vec3::ZERO));
    st.x[INFLOW] = qs.induced_inflow;
    for k in 1..crate::inflow::MAX_INFLOW_STATES {
        st.x[INFLOW + k] = 0.0;
    }
    for k in LAGGED + N_LAGGED..N_STATES {
        st.x[k] = 0.0;
    }
}

/// The three load modes at one rotor speed and load lag.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LoadModes {
    omega: f64,
    tau: f64,
    flap: CyclicMode,
    lag: CyclicMode,
    collective: Option<CollectiveMode>,
}

impl LoadModes {
    fn at(omega: f64, tau: f64, flap_stiffness: f64, hinge: &LagHinge) -> LoadModes {
        LoadModes {
            omega,
            tau,
            flap: CyclicMode::flap(omega, tau, flap_stiffness),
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
            LoadModes::at(omega, tau, self.flap_stiffness, &self.lag_hinge)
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
        v_b,
        w_b,
        air,
        wind_b,
        stick,
        swash,
        omega,
        v_s,
        w_s,
        g_s,
        r_hub,
        ..
    } = frame;
    let tip_speed = omega * rot.radius;
    let c_sb = &rot.shaft_from_body;

    // The rotor as the body feels it now: the lagged loads (state), plus
    // the N/rev part, which does not lag. One answer, its accelerations
    // applied once they are known.
    let tau = s.load_lag();
    let lagged = &x[LAGGED..LAGGED + N_LAGGED];
    let LoadModes {
        flap,
        lag,
        collective,
        ..
    } = body.modes_at(omega, tau);
    let q = query(&frame, x[AZIMUTH]);
    let answer = s.answer(&q);
    let (f_nrev, m_nrev) = (
        answer.unaccelerated.force_nrev,
        answer.unaccelerated.moment_nrev,
    );
    // What the hub feels: the lagged values through their modes.
    let mut felt = [0.0; N_LAGGED];
    felt.copy_from_slice(lagged);
    for (k, rate, mode) in [
        (FLAP_PAIR.0, FLAP_PAIR.1, &flap),
        (LAG_PAIR.0, LAG_PAIR.1, &lag),
    ] {
        put_pair(&mut felt, k, mode.felt(pair(lagged, k), pair(x, rate)));
    }
    if let Some(c) = &collective {
        felt[YAW.0] = c.felt(lagged[YAW.0], x[YAW.1]);
    }
    let lam_i = x[INFLOW];
    let inplane = Vec3::new(felt[INPLANE], felt[INPLANE + 1], 0.0);
    let hub_f = Vec3::new(felt[F], felt[F + 1], felt[F + 2]) + inplane + f_nrev;
    let hub_m = Vec3::new(felt[M], felt[M + 1], felt[M + 2]) + m_nrev;
    let v_air = q.hub_air_velocity;
    let mu = (v_air.x * v_air.x + v_air.y * v_air.y).sqrt() / tip_speed;
    let mu_z = v_air.z / tip_speed;
    let wake_skew = mu.atan2(mu_z + lam_i);

    let af = if p.physics.airframe_aero {
        let wake = RotorWake {
            wake_skew,
            a1s: felt[TILT],
            induced_velocity: lam_i * tip_speed,
        };
        airframe::loads(
            p,
            v_b,
            w_b,
            wind_b,
            (air.rho, air.sound_speed),
            swash.tail_rotor,
            wake,
        )
    } else {
        AirframeLoads::default()
    };

    // Fuselage plus rigid rotor about the cg (shaft axes). The rotor's
    // velocity-product terms are in the surrogate's loads.
    let i_f = &body.fuselage_inertia;
    let f_af = c_sb.mul_vec(af.force);
    let m_af = c_sb.mul_vec(af.moment);
    let fv = g_s * body.mass + f_af + hub_f - w_s.cross(v_s) * p.fuselage_mass;
    let fw = m_af + hub_m + r_hub.cross(hub_f) + body.blades.first_moment.cross(g_s)
        - w_s.cross(i_f.mul_vec(w_s));
    let mut rc = [0.0; NC];
    rc[..3].copy_from_slice(&fv.to_array());
    rc[3..6].copy_from_slice(&fw.to_array());
    let core = match mode {
        BodyMode::Clamped => [0.0; NC],
        BodyMode::Accelerating(acc) => {
            let mut c = [0.0; NC];
            c[..6].copy_from_slice(&acc);
            c
        }
        _ => body.accelerations(rc),
    };
    // The quasi-static loads the lagged ones follow, for this motion and
    // this acceleration (which the lagged loads produced: no loop).
    let wdot_s = Vec3::new(core[3], core[4], core[5]);
    let hub_acc = Vec3::new(core[0], core[1], core[2]) + wdot_s.cross(r_hub);
    let qs = answer.accelerated(hub_acc, wdot_s);
    // The blades lag behind the hub's whole inertial acceleration in the
    // plane, the turn's ω × V_hub included (the rate sensitivities hold
    // that part of the quasi-static answer): it moves to the lag modes.
    let inplane = inplane_answer(&answer, hub_acc + w_s.cross(v_s + w_s.cross(r_hub)));
    let target = targets(&qs, inplane);
    let vdot_b = c_sb.tmul_vec(Vec3::new(core[0], core[1], core[2]));
    let wdot_b = c_sb.tmul_vec(Vec3::new(core[3], core[4], core[5]));

    let mut dx = [0.0; N_STATES];
    frame.kinematics(p, x, mode, vdot_b, wdot_b, &mut dx);
    for k in 0..N_LAGGED {
        dx[LAGGED + k] = (target[k] - lagged[k]) / tau;
    }
    // The pairs and the yaw moment follow their modes (load_modes.rs).
    for (k, rate, mode) in [
        (FLAP_PAIR.0, FLAP_PAIR.1, &flap),
        (LAG_PAIR.0, LAG_PAIR.1, &lag),
    ] {
        let wdot = pair(x, rate);
        put_pair(&mut dx, LAGGED + k, wdot);
        let wddot = mode.acceleration(pair(lagged, k), wdot, pair(&target, k));
        put_pair(&mut dx, rate, wddot);
    }
    if let Some(c) = &collective {
        let (k, rate) = YAW;
        dx[LAGGED + k] = x[rate];
        dx[rate] = c.acceleration(lagged[k], x[rate], target[k]);
    }
    dx[INFLOW] = (qs.induced_inflow - lam_i) / tau;

    if let Some(o) = out {
        // The drive answers what the lag hinges pass: the shaft torque's
        // transient is the yaw moment's, opposite.
        let shaft_torque = qs.shaft_torque - (felt[YAW.0] - target[YAW.0]);
        let tpp = [qs.tpp[0], felt[TILT], felt[TILT + 1]];
        let norm = air.rho * rot.disc_area() * tip_speed * tip_speed;
        let (tips, azimuths) = tips_from_tpp(p, x[AZIMUTH], &tpp);
        *o = Outputs {
            stick,
            swashplate: swash,
            rho: air.rho,
            sound_speed: air.sound_speed,
            body_accel: vdot_b,
            body_ang_accel: wdot_b,
            fuselage: af.fuselage,
            htail: af.htail,
            vtail: af.vtail,
            tail_rotor: af.tail_rotor,
            hub_force: c_sb.tmul_vec(hub_f),
            hub_moment: c_sb.tmul_vec(hub_m),
            rotor_thrust: qs.thrust,
            rotor_aero_torque: qs.aero_torque,
            shaft_torque,
            shaft_power: shaft_torque * omega,
            ct: qs.thrust / norm,
            mu,
            mu_z,
            lambda_induced: lam_i,
            lambda_total: lam_i + mu_z,
            wake_skew,
            tpp,
            tips,
            blade_azimuth: azimuths,
        };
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
