//! Equations of motion of the coupled body–rotor system (see docs/MODEL.md).
//!
//! Generalised speeds: body velocity V and rates ω (in shaft axes S, a
//! constant rotation of body axes), rotor speed Ω (free-wheel mode only),
//! and per blade the flap and lag rates β̇, ζ̇. Kane's equations
//! Σ_k m_k v_k^j·a_k = Σ_k v_k^j·F_k hold for every speed j. Because every
//! blade point lies on the span line r = h + s ê, the sums over points reduce
//! to the mass moments m, S1, S2, and the mass matrix has an arrow shape:
//! a dense core (body and Ω) coupled to a diagonal 2×2 block per blade.
//! The blade blocks are eliminated first (Schur complement), leaving a 6×6
//! (or 7×7) symmetric positive-definite solve.

use crate::airframe::{self, AirframeLoads, RotorWake};
use crate::atmosphere;
use crate::controls::{Stick, Swashplate};
use crate::fuselage::AeroLoads;
use crate::inflow::{InflowInputs, InflowModel};
use crate::params::{Drivetrain, Params};
use crate::rotor_model::Rotor;
use crate::section::section_load;
use crate::state::*;
use crate::tail_rotor::TailRotorLoads;
use crate::vec3::{Mat3, Quat, Vec3};

/// Whether the body moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BodyMode {
    /// Six-degree-of-freedom flight.
    Free,
    /// Hub held: body velocity and rates stay as they are and do not
    /// accelerate (isolated-rotor and hub-fixed tests).
    Clamped,
    /// Body held at its velocity, rates and attitude while the rotor and
    /// inflow run free; the body accelerations it *would* have are computed
    /// (fully coupled) and reported. The thesis's trim condition.
    Held,
    /// Body held at its velocity and rates, but its accelerations
    /// prescribed: (V̇, ω̇) in shaft axes. The blades answer a hub that
    /// accelerates without changing speed (how a rotor map measures its
    /// sensitivity to hub acceleration). Governed rotor only.
    Accelerating([f64; 6]),
}

pub(crate) const NC: usize = 7;

/// Everything one evaluation computes, for output and checks.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// Total stick (trim + pilot), clamped to the stops, inches.
    pub stick: Stick,
    pub swashplate: Swashplate,
    pub rho: f64,
    pub sound_speed: f64,
    /// Body-axis accelerations du/dt, dv/dt, dw/dt (ft/s²) and dp/dt,
    /// dq/dt, dr/dt (rad/s²).
    pub body_accel: Vec3,
    pub body_ang_accel: Vec3,
    pub fuselage: AeroLoads,
    pub htail: AeroLoads,
    pub vtail: AeroLoads,
    pub tail_rotor: TailRotorLoads,
    /// Force of all blades on the hub (body axes, lb) and moment about the
    /// hub (body axes, ft·lb), inertial and aerodynamic.
    pub hub_force: Vec3,
    pub hub_moment: Vec3,
    /// Aerodynamic thrust along the shaft (lb).
    pub rotor_thrust: f64,
    /// Aerodynamic torque about the shaft opposing rotation (ft·lb).
    pub rotor_aero_torque: f64,
    /// Torque the drive delivers to the rotor (ft·lb).
    pub shaft_torque: f64,
    /// Shaft power (ft·lb/s).
    pub shaft_power: f64,
    pub ct: f64,
    pub mu: f64,
    pub mu_z: f64,
    pub lambda_induced: f64,
    pub lambda_total: f64,
    pub wake_skew: f64,
    /// Tip-path-plane coning a0, longitudinal a1s (aft tilt +) and lateral
    /// b1s (right tilt +) from the tip positions (rad).
    pub tpp: [f64; 3],
    /// Tip positions from the cg, body axes (ft).
    pub tips: [Vec3; MAX_BLADES],
    pub blade_azimuth: [f64; MAX_BLADES],
}

impl Outputs {
    /// The body accelerations u̇, v̇, ẇ (ft/s²), ṗ, q̇, ṙ (rad/s²), body
    /// axes, in the order the trim and the analyses use.
    pub fn accelerations(&self) -> [f64; 6] {
        let (v, w) = (self.body_accel, self.body_ang_accel);
        [v.x, v.y, v.z, w.x, w.y, w.z]
    }
}

#[derive(Clone, Copy, Default)]
struct BladeEval {
    k_beta: [f64; NC],
    k_zeta: [f64; NC],
    d_beta: f64,
    d_zeta: f64,
    r_beta: f64,
    r_zeta: f64,
    // For hub loads.
    e0: Vec3,
    e1: Vec3,
    torque_e: f64,
    h: Vec3,
    rho_h: Vec3,
    e_hat: Vec3,
    n_hat: Vec3,
    e_z: Vec3,
}

#[inline]
pub(crate) fn put3(a: &mut [[f64; NC]; NC], r: usize, c: usize, m: &Mat3) {
    for i in 0..3 {
        a[r + i][c] += m.r[i].x;
        a[r + i][c + 1] += m.r[i].y;
        a[r + i][c + 2] += m.r[i].z;
    }
}

#[inline]
fn outer(a: Vec3, b: Vec3) -> Mat3 {
    Mat3::from_rows(b * a.x, b * a.y, b * a.z)
}

#[inline]
pub(crate) fn skew(c: Vec3) -> Mat3 {
    Mat3::from_rows(
        Vec3::new(0.0, -c.z, c.y),
        Vec3::new(c.z, 0.0, -c.x),
        Vec3::new(-c.y, c.x, 0.0),
    )
}

/// Solve `a x = b` for symmetric positive-definite `a` (leading n×n) in
/// place by Cholesky. Returns false if `a` is not positive definite.
pub(crate) fn solve_spd(a: &mut [[f64; NC]; NC], b: &mut [f64; NC], n: usize) -> bool {
    if !cholesky(a, n) {
        return false;
    }
    substitute(a, b, n);
    true
}

/// Solve the 6×6 system `a x = b` by Gaussian elimination with partial
/// pivoting; `None` when singular or not finite. On the surrogate model's
/// every step, so written as plain loops (of equal magnitudes the last row
/// is the pivot).
pub(crate) fn solve6(mut a: [[f64; 6]; 6], mut b: [f64; 6]) -> Option<[f64; 6]> {
    for c in 0..6 {
        let mut p = c;
        let mut big = a[c][c].abs();
        let mut finite = big.is_finite();
        for (r, row) in a.iter().enumerate().skip(c + 1) {
            let m = row[c].abs();
            finite &= m.is_finite();
            if m >= big {
                big = m;
                p = r;
            }
        }
        if !(finite && big > 1e-14) {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c];
        for r in c + 1..6 {
            let f = a[r][c] / pivot[c];
            for k in c..6 {
                a[r][k] -= f * pivot[k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 6];
    for r in (0..6).rev() {
        let mut s = 0.0;
        for k in r + 1..6 {
            s += a[r][k] * x[k];
        }
        x[r] = (b[r] - s) / a[r][r];
    }
    Some(x)
}

/// Solve `a x = b` for a 6×6 `a` close to symmetric positive definite
/// (the surrogate body's mass matrix less the direct loads' small answer
/// to the accelerations) by elimination without row exchanges, which such
/// a matrix does not need and which cost the surrogate model's every step
/// a third of its solve. Falls back to [`solve6`] when a pivot is not
/// clearly positive; `None` when singular.
pub(crate) fn solve6_near_spd(a: [[f64; 6]; 6], b: [f64; 6]) -> Option<[f64; 6]> {
    let mut u = a;
    let mut y = b;
    for c in 0..6 {
        let d = u[c][c];
        if !(d > 1e-9 * a[c][c].abs()) || !d.is_finite() {
            return solve6(a, b);
        }
        let inv = 1.0 / d;
        let pivot = u[c];
        for r in c + 1..6 {
            let f = u[r][c] * inv;
            for k in c + 1..6 {
                u[r][k] -= f * pivot[k];
            }
            y[r] -= f * y[c];
        }
        u[c][c] = inv;
    }
    let mut x = [0.0; 6];
    for r in (0..6).rev() {
        let mut s = y[r];
        for k in r + 1..6 {
            s -= u[r][k] * x[k];
        }
        x[r] = s * u[r][r];
    }
    Some(x)
}

/// Factor `a = L Lᵀ` in place (L in the lower triangle, leading n×n).
/// Returns false if `a` is not positive definite.
pub(crate) fn cholesky(a: &mut [[f64; NC]; NC], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if !(d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    true
}

/// Solve `L Lᵀ x = b` in place for a factor from [`cholesky`].
pub(crate) fn substitute(l: &[[f64; NC]; NC], b: &mut [f64; NC], n: usize) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// Core accelerations (V̇, ω̇ in shaft axes, and Ω̇ when free) after
/// eliminating each blade's diagonal 2×2 block from the arrow-shaped mass
/// matrix `a` with right-hand side `rc`. Only the rows that are solved for
/// are formed, upper triangle first (the Schur complement is symmetric).
/// A clamped hub solves for Ω̇ alone.
fn solve_core(
    a: &[[f64; NC]; NC],
    rc: &[f64; NC],
    blades: &[BladeEval],
    nc: usize,
    mode: BodyMode,
) -> [f64; NC] {
    let lo = if mode == BodyMode::Clamped { 6 } else { 0 };
    let mut s = *a;
    let mut rhs = *rc;
    for bl in blades {
        let (ib, iz) = (1.0 / bl.d_beta, 1.0 / bl.d_zeta);
        for r in lo..nc {
            let kb = bl.k_beta[r] * ib;
            let kz = bl.k_zeta[r] * iz;
            rhs[r] -= kb * bl.r_beta + kz * bl.r_zeta;
            for c in r..nc {
                s[r][c] -= kb * bl.k_beta[c] + kz * bl.k_zeta[c];
            }
        }
    }
    for r in lo..nc {
        for c in r + 1..nc {
            s[c][r] = s[r][c];
        }
    }
    let mut core = [0.0; NC];
    if mode == BodyMode::Clamped {
        core[6] = rhs[6] / s[6][6];
    } else if solve_spd(&mut s, &mut rhs, nc) {
        core[..nc].copy_from_slice(&rhs[..nc]);
    } else {
        core = [f64::NAN; NC];
    }
    core
}

/// What every evaluation starts from, whichever rotor flies: attitude, air,
/// gravity and controls, in body axes and in shaft axes.
pub(crate) struct FlightFrame {
    pub q: Quat,
    pub c_eb: Mat3,
    pub v_b: Vec3,
    pub w_b: Vec3,
    pub altitude: f64,
    pub air: atmosphere::Air,
    pub wind_b: Vec3,
    pub stick: Stick,
    pub swash: Swashplate,
    pub omega: f64,
    pub v_s: Vec3,
    pub w_s: Vec3,
    pub g_s: Vec3,
    pub wind_s: Vec3,
    pub r_hub: Vec3,
}

/// What the main rotor reports to [`Outputs`], whichever rotor flies:
/// its hub loads (shaft axes), thrust, torques, inflow and blade tips.
pub(crate) struct RotorReport {
    pub hub_force_s: Vec3,
    pub hub_moment_s: Vec3,
    pub thrust: f64,
    pub aero_torque: f64,
    pub shaft_torque: f64,
    pub ct: f64,
    pub mu: f64,
    pub mu_z: f64,
    pub lambda_induced: f64,
    pub wake_skew: f64,
    pub tpp: [f64; 3],
    pub tips: [Vec3; MAX_BLADES],
    pub blade_azimuth: [f64; MAX_BLADES],
}

impl FlightFrame {
    pub(crate) fn of(p: &Params, st: &StateVector, pilot: &Stick) -> FlightFrame {
        let x = &st.x;
        let q = st.quat();
        let c_eb = q.earth_from_body();
        let v_b = st.vec3(VEL);
        let w_b = st.vec3(RATE);
        let altitude = -x[POS + 2];
        let wind_b = c_eb.tmul_vec(p.wind_ned);
        let g_b = if p.physics.gravity {
            c_eb.tmul_vec(Vec3::Z * p.gravity)
        } else {
            Vec3::ZERO
        };
        let stick = p.rigging.clamp(p.trim + *pilot);
        let c_sb = &p.rotor.shaft_from_body;
        FlightFrame {
            q,
            c_eb,
            v_b,
            w_b,
            altitude,
            air: atmosphere::standard(altitude),
            wind_b,
            stick,
            swash: p.rigging.apply(stick),
            omega: x[ROTOR_SPEED],
            v_s: c_sb.mul_vec(v_b),
            w_s: c_sb.mul_vec(w_b),
            g_s: c_sb.mul_vec(g_b),
            wind_s: c_sb.mul_vec(wind_b),
            r_hub: c_sb.mul_vec(p.rotor.hub),
        }
    }

    /// The airframe's loads in this frame (body axes, about the cg) with the
    /// main rotor's `wake`; none with the airframe's aerodynamics off.
    /// The outputs of an evaluation in this frame: its controls and air,
    /// the airframe's loads, the body accelerations (body axes) and the
    /// rotor's report. One builder for both rotors.
    pub(crate) fn outputs(
        &self,
        p: &Params,
        af: &AirframeLoads,
        (body_accel, body_ang_accel): (Vec3, Vec3),
        r: RotorReport,
    ) -> Outputs {
        let c_sb = &p.rotor.shaft_from_body;
        Outputs {
            stick: self.stick,
            swashplate: self.swash,
            rho: self.air.rho,
            sound_speed: self.air.sound_speed,
            body_accel,
            body_ang_accel,
            fuselage: af.fuselage,
            htail: af.htail,
            vtail: af.vtail,
            tail_rotor: af.tail_rotor,
            hub_force: c_sb.tmul_vec(r.hub_force_s),
            hub_moment: c_sb.tmul_vec(r.hub_moment_s),
            rotor_thrust: r.thrust,
            rotor_aero_torque: r.aero_torque,
            shaft_torque: r.shaft_torque,
            shaft_power: r.shaft_torque * self.omega,
            ct: r.ct,
            mu: r.mu,
            mu_z: r.mu_z,
            lambda_induced: r.lambda_induced,
            lambda_total: r.lambda_induced + r.mu_z,
            wake_skew: r.wake_skew,
            tpp: r.tpp,
            tips: r.tips,
            blade_azimuth: r.blade_azimuth,
        }
    }

    pub(crate) fn airframe(&self, p: &Params, wake: RotorWake) -> AirframeLoads {
        if !p.physics.airframe_aero {
            return AirframeLoads::default();
        }
        airframe::loads(
            p,
            self.v_b,
            self.w_b,
            self.wind_b,
            (self.air.rho, self.air.sound_speed),
            self.swash.tail_rotor,
            wake,
        )
    }

    /// The body's kinematics (free flight only), the azimuth and the yaw
    /// filter into `dx`, given the body accelerations.
    pub(crate) fn kinematics(
        &self,
        p: &Params,
        x: &[f64; N_STATES],
        mode: BodyMode,
        vdot_b: Vec3,
        wdot_b: Vec3,
        dx: &mut [f64; N_STATES],
    ) {
        if mode == BodyMode::Free {
            let pos_dot = self.c_eb.mul_vec(self.v_b);
            let qd = self.q.derivative(self.w_b);
            dx[POS..POS + 3].copy_from_slice(&pos_dot.to_array());
            dx[VEL..VEL + 3].copy_from_slice(&vdot_b.to_array());
            dx[RATE..RATE + 3].copy_from_slice(&wdot_b.to_array());
            dx[QUAT..QUAT + 4].copy_from_slice(&[qd.w, qd.x, qd.y, qd.z]);
        }
        dx[AZIMUTH] = self.omega;
        let (f0, f1) =
            p.yaw_filter
                .derivative(x[YAW_FILTER], x[YAW_FILTER + 1], self.w_b.z.to_degrees());
        dx[YAW_FILTER] = f0;
        dx[YAW_FILTER + 1] = f1;
    }
}

/// The airframe's loads at state `st` as an evaluation computes them,
/// whichever rotor flies: the flight frame and the fuselage, tails and tail
/// rotor in it, with no rotor wake. Every evaluation pays for this, so
/// `rotorlab bench --ceiling` times it to bound what any rotor surrogate
/// can gain per step.
pub fn airframe_loads_at(p: &Params, st: &StateVector, pilot: &Stick) -> AirframeLoads {
    let wake = RotorWake {
        wake_skew: 0.0,
        a1s: 0.0,
        induced_velocity: 0.0,
    };
    FlightFrame::of(p, st, pilot).airframe(p, wake)
}

/// Time derivative of the state for pilot inputs `pilot` (inches, added to
/// the trim offsets). Fills `out` when given.
pub fn evaluate(
    p: &Params,
    st: &StateVector,
    pilot: &Stick,
    mode: BodyMode,
    out: Option<&mut Outputs>,
) -> [f64; N_STATES] {
    if let Rotor::Surrogate { surrogate, body } = &p.rotor_model {
        return crate::surrogate::evaluate(p, st, pilot, mode, out, surrogate.as_ref(), body);
    }
    let x = &st.x;
    let rot = &p.rotor;
    let nb = rot.blades;
    let frame = FlightFrame::of(p, st, pilot);
    let FlightFrame {
        c_eb,
        altitude,
        air,
        swash,
        omega,
        v_s,
        w_s,
        g_s,
        wind_s,
        r_hub,
        ..
    } = frame;
    let psi = x[AZIMUTH];
    let lam = st.inflow();
    let tip_speed = omega * rot.radius;
    let c_sb = &rot.shaft_from_body;
    let z = Vec3::Z;
    let big_w = w_s + z * omega;
    let w_x_oz = w_s.cross(z * omega);
    let m = rot.mass;
    let e = rot.hinge_offset;
    let tip_s = rot.radius - e;

    let mut a = [[0.0; NC]; NC];
    let mut rc = [0.0; NC];
    let mut thrust = 0.0;
    let mut aero_torque = 0.0;
    let mut hub_moment_aero = Vec3::ZERO;
    let (mut eta0, mut eta_c, mut eta_s) = (0.0, 0.0, 0.0);
    let mut tips = [Vec3::ZERO; MAX_BLADES];
    let mut azimuths = [0.0; MAX_BLADES];
    let (lag_c, lag_k) = rot.lag_restraint(p.physics.lag_damper);

    let want_tpp = out.is_some() || p.interference.needs_flapping();
    // The Ω row and column are needed when Ω is free, or for the shaft
    // torque the outputs report; a governed step without outputs skips them.
    let omega_row = out.is_some() || matches!(p.drivetrain, Drivetrain::FreeWheel { .. });
    // Blade azimuths by rotating (cos ψ, sin ψ) by 2π/N: one sin_cos a call.
    let (s_step, c_step) = (std::f64::consts::TAU / nb as f64).sin_cos();
    let (sp_phase, cp_phase) = rot.swash_phase.sin_cos();
    let (mut sp, mut cp) = psi.sin_cos();
    // Built in place, blade by blade: no zeroing and rewriting of the array.
    let blades: [BladeEval; MAX_BLADES] = std::array::from_fn(|i| {
        if i >= nb {
            return BladeEval::default();
        }
        let mut slot = BladeEval::default();
        let bl = &mut slot;
        if i > 0 {
            (sp, cp) = (sp * c_step + cp * s_step, cp * c_step - sp * s_step);
        }
        let psi_i = psi + std::f64::consts::TAU * i as f64 / nb as f64;
        let to_s = |u: f64, v: f64, w: f64| Vec3::new(cp * u - sp * v, sp * u + cp * v, w);
        let beta = x[blade(i, 0)];
        let zeta = x[blade(i, 1)];
        let bd = x[blade(i, 2)];
        let zd = x[blade(i, 3)];
        let (sb, cb) = crate::fastmath::sin_cos(beta);
        let (sz, cz) = crate::fastmath::sin_cos(zeta);
        let e_hat = to_s(cb * cz, cb * sz, sb);
        let e_z = to_s(-cb * sz, cb * cz, 0.0);
        let n_hat = to_s(-sb * cz, -sb * sz, cb);
        let c_hat = to_s(-sz, cz, 0.0);
        let e_zz = to_s(-cb * cz, -cb * sz, 0.0);
        let e_zb = to_s(sb * sz, -sb * cz, 0.0);
        let rho_h = to_s(e, 0.0, 0.0);
        let h = r_hub + rho_h;
        let edot = e_z * zd + n_hat * bd;
        let zr = z.cross(rho_h);
        let ze = z.cross(e_hat);
        let v_h = v_s + w_s.cross(h) + zr * omega;
        let v_e = big_w.cross(e_hat) + edot;

        // Aerodynamics of each strip.
        let mut f0a = Vec3::ZERO;
        let mut f1a = Vec3::ZERO;
        let mut torque_e = 0.0;
        if p.physics.rotor_aero {
            // cos and sin of ψ_i + φ_sp by the angle-sum identities.
            let (c_ph, s_ph) = (cp * cp_phase - sp * sp_phase, sp * cp_phase + cp * sp_phase);
            let cyclic = -swash.a1s * c_ph - swash.b1s * s_ph;
            // The strip velocity is v_h + s v_e, so its chord and normal
            // components are linear in s: project once per blade.
            let (air_c, air_n) = (
                wind_s.dot(c_hat) - v_h.dot(c_hat),
                wind_s.dot(n_hat) - v_h.dot(n_hat),
            );
            let (ve_c, ve_n) = (v_e.dot(c_hat), v_e.dot(n_hat));
            // Induced flow is along −ẑ: ẑ·ĉ = 0, ẑ·n̂ = cos β.
            let (zc, zn) = (z.dot(c_hat), z.dot(n_hat));
            let (mut fc, mut fn_, mut fc_s, mut fn_s) = (0.0, 0.0, 0.0, 0.0);
            for g in &rot.segments {
                let lam_k = p.inflow.local(&lam, g.r / rot.radius, psi_i) * tip_speed;
                let wy = air_c - ve_c * g.s - zc * lam_k;
                let wz = air_n - ve_n * g.s - zn * lam_k;
                let theta = swash.collective + g.twist + cyclic;
                let s = section_load(
                    &rot.airfoil,
                    wy,
                    wz,
                    theta,
                    rot.chord,
                    air.rho,
                    air.sound_speed,
                    g.lift_factor,
                );
                let (fy, fz) = (s.fy * g.width, s.fz * g.width);
                fc += fy;
                fn_ += fz;
                fc_s += fy * g.s;
                fn_s += fz * g.s;
                torque_e += s.mx * g.width;
            }
            f0a = c_hat * fc + n_hat * fn_;
            f1a = c_hat * fc_s + n_hat * fn_s;
            thrust += f0a.z;
            let m_hub = rho_h.cross(f0a) + e_hat.cross(f1a) + e_hat * torque_e;
            aero_torque -= m_hub.z;
            hub_moment_aero += m_hub;
        }

        // Velocity-product accelerations at the hinge (b0) and per unit span (b1).
        let b0 = w_s.cross(v_s)
            + w_s.cross(w_s.cross(r_hub))
            + w_x_oz.cross(rho_h)
            + big_w.cross(big_w.cross(rho_h));
        let b1 = w_x_oz.cross(e_hat)
            + big_w.cross(big_w.cross(e_hat))
            + big_w.cross(edot) * 2.0
            + e_zz * (zd * zd)
            + e_zb * (2.0 * zd * bd)
            - e_hat * (bd * bd);
        let e0 = f0a + g_s * m.mass - (b0 * m.mass + b1 * m.s1);
        let e1 = f1a + g_s * m.s1 - (b0 * m.s1 + b1 * m.s2);

        // Right-hand sides.
        let rv = e0;
        let rw = h.cross(e0) + e_hat.cross(e1) + e_hat * torque_e;
        let ro = if omega_row {
            zr.dot(e0) + ze.dot(e1) + e_hat.z * torque_e
        } else {
            0.0
        };
        for k in 0..3 {
            rc[k] += rv.to_array()[k];
            rc[3 + k] += rw.to_array()[k];
        }
        rc[6] += ro;
        bl.r_beta = n_hat.dot(e1) - rot.flap_spring * beta;
        bl.r_zeta = e_z.dot(e1) + e_hat.z * torque_e - lag_c * zd - lag_k * zeta;

        // Mass matrix: core block.
        let c1 = h * m.mass + e_hat * m.s1;
        let mvw = skew(c1);
        let hh = h.dot(h);
        let he = h.dot(e_hat);
        let j = Mat3::from_rows(
            Vec3::new(m.mass * hh + 2.0 * m.s1 * he + m.s2, 0.0, 0.0),
            Vec3::new(0.0, m.mass * hh + 2.0 * m.s1 * he + m.s2, 0.0),
            Vec3::new(0.0, 0.0, m.mass * hh + 2.0 * m.s1 * he + m.s2),
        );
        let oh = outer(h, h);
        let he_o = outer(h, e_hat);
        let ee = outer(e_hat, e_hat);
        let eh_o = he_o.transpose();
        let mut jm = j;
        for r in 0..3 {
            jm.r[r] -= oh.r[r] * m.mass + (he_o.r[r] + eh_o.r[r]) * m.s1 + ee.r[r] * m.s2;
        }
        for k in 0..3 {
            a[k][k] += m.mass;
        }
        // M_Vω = −[c]×, M_ωV = [c]× (its transpose).
        for r in 0..3 {
            let row = mvw.r[r];
            a[r][3] -= row.x;
            a[r][4] -= row.y;
            a[r][5] -= row.z;
            a[3][r] -= row.x;
            a[4][r] -= row.y;
            a[5][r] -= row.z;
        }
        put3(&mut a, 3, 3, &jm);
        if omega_row {
            let m_vo = zr * m.mass + ze * m.s1;
            let m_wo = h.cross(zr) * m.mass
                + (h.cross(ze) + e_hat.cross(zr)) * m.s1
                + e_hat.cross(ze) * m.s2;
            let m_oo = m.mass * zr.dot(zr) + 2.0 * m.s1 * zr.dot(ze) + m.s2 * ze.dot(ze);
            for k in 0..3 {
                a[k][6] += m_vo.to_array()[k];
                a[6][k] += m_vo.to_array()[k];
                a[3 + k][6] += m_wo.to_array()[k];
                a[6][3 + k] += m_wo.to_array()[k];
            }
            a[6][6] += m_oo;
        }

        // Core–blade coupling columns: the partial velocity of a blade DOF is
        // s·d (d = n̂ for flap, ∂ζê for lag), so its column against
        // (V, ω, Ω) is (S1 d, S1 h×d + S2 ê×d, S1 (ẑ×ρ_h)·d + S2 (ẑ×ê)·d).
        let coupling = |d: Vec3| {
            let v = d * m.s1;
            let w = h.cross(d) * m.s1 + e_hat.cross(d) * m.s2;
            let o = if omega_row {
                m.s1 * zr.dot(d) + m.s2 * ze.dot(d)
            } else {
                0.0
            };
            [v.x, v.y, v.z, w.x, w.y, w.z, o]
        };
        bl.k_beta = coupling(n_hat);
        bl.k_zeta = coupling(e_z);
        bl.d_beta = m.s2;
        bl.d_zeta = m.s2 * cb * cb;
        (bl.e0, bl.e1, bl.torque_e, bl.h, bl.rho_h) = (e0, e1, torque_e, h, rho_h);
        (bl.e_hat, bl.n_hat, bl.e_z) = (e_hat, n_hat, e_z);

        // Tip position for the tip-path plane.
        if want_tpp {
            let tip = rho_h + e_hat * tip_s;
            let radial = (tip.x * tip.x + tip.y * tip.y).sqrt();
            let eta = tip.z.atan2(radial);
            eta0 += eta;
            eta_c += eta * tip.x / radial;
            eta_s += eta * tip.y / radial;
            tips[i] = c_sb.tmul_vec(r_hub + tip);
            azimuths[i] = psi_i;
        }
        slot
    });
    let nbf = nb as f64;
    let tpp = [eta0 / nbf, -2.0 * eta_c / nbf, -2.0 * eta_s / nbf];

    // Inflow.
    let v_hub_air = v_s + w_s.cross(r_hub) - wind_s;
    let hub_alt = altitude - c_eb.mul_vec(rot.hub).z;
    let norm = air.rho * rot.disc_area() * tip_speed * tip_speed;
    let inflow_in = InflowInputs {
        ct: thrust / norm,
        croll: hub_moment_aero.x / (norm * rot.radius),
        cpitch: hub_moment_aero.y / (norm * rot.radius),
        mu: (v_hub_air.x * v_hub_air.x + v_hub_air.y * v_hub_air.y).sqrt() / tip_speed,
        mu_z: v_hub_air.z / tip_speed,
        height_over_radius: (hub_alt - p.ground_altitude) / rot.radius,
        omega,
    };
    let dlam = p.inflow.derivatives(&lam, &inflow_in);
    let wake_skew = p.inflow.wake_skew(&lam, &inflow_in);

    // Airframe loads (body axes, about the cg).
    let af = frame.airframe(
        p,
        RotorWake {
            wake_skew,
            a1s: tpp[1],
            induced_velocity: lam[0] * tip_speed,
        },
    );
    let (f_air, m_air) = (af.force, af.moment);

    // Fuselage rigid body at the cg.
    let i_s = c_sb.mul_mat(&p.inertia).mul_mat(&c_sb.transpose());
    for k in 0..3 {
        a[k][k] += p.fuselage_mass;
    }
    put3(&mut a, 3, 3, &i_s);
    let fv = g_s * p.fuselage_mass + c_sb.mul_vec(f_air) - w_s.cross(v_s) * p.fuselage_mass;
    let fw = c_sb.mul_vec(m_air) - w_s.cross(i_s.mul_vec(w_s));
    for k in 0..3 {
        rc[k] += fv.to_array()[k];
        rc[3 + k] += fw.to_array()[k];
    }
    let (nc, engine, j_drive) = match p.drivetrain {
        Drivetrain::Governed => (6, 0.0, 0.0),
        Drivetrain::FreeWheel {
            engine_torque,
            inertia,
        } => (7, engine_torque, inertia),
    };
    rc[6] += engine;
    if j_drive > 0.0 {
        // A drivetrain disc spinning at ω_z + Ω about the shaft.
        let h_d = z * (j_drive * (w_s.z + omega));
        a[5][5] += j_drive;
        a[5][6] += j_drive;
        a[6][5] += j_drive;
        a[6][6] += j_drive;
        let gyro = w_s.cross(h_d);
        rc[3] -= gyro.x;
        rc[4] -= gyro.y;
        rc[5] -= gyro.z;
    }
    let a_full = a;

    // Solve for the core accelerations.
    let core = match mode {
        BodyMode::Accelerating(acc) => {
            let mut c = [0.0; NC];
            c[..6].copy_from_slice(&acc);
            c
        }
        _ if mode != BodyMode::Clamped || nc == 7 => solve_core(&a, &rc, &blades[..nb], nc, mode),
        _ => [0.0; NC],
    };

    let mut dx = [0.0; N_STATES];
    let mut shaft_torque = engine;
    let mut blade_acc = [(0.0, 0.0); MAX_BLADES];
    for (i, bl) in blades.iter().enumerate().take(nb) {
        let dot = |k: &[f64; NC]| k.iter().zip(core.iter()).map(|(a, b)| a * b).sum::<f64>();
        let bdd = (bl.r_beta - dot(&bl.k_beta)) / bl.d_beta;
        let zdd = (bl.r_zeta - dot(&bl.k_zeta)) / bl.d_zeta;
        blade_acc[i] = (bdd, zdd);
        dx[blade(i, 0)] = x[blade(i, 2)];
        dx[blade(i, 1)] = x[blade(i, 3)];
        dx[blade(i, 2)] = bdd;
        dx[blade(i, 3)] = zdd;
    }
    if nc == 6 {
        // Drive torque that holds Ω constant: (M u̇)_Ω − rhs_Ω.
        let mut mu_dot = (0..6).map(|k| a_full[6][k] * core[k]).sum::<f64>();
        for (bl, &(bdd, zdd)) in blades.iter().zip(blade_acc.iter()).take(nb) {
            mu_dot += bl.k_beta[6] * bdd + bl.k_zeta[6] * zdd;
        }
        shaft_torque = mu_dot - rc[6];
    }

    let vdot_s = Vec3::new(core[0], core[1], core[2]);
    let wdot_s = Vec3::new(core[3], core[4], core[5]);
    let vdot_b = c_sb.tmul_vec(vdot_s);
    let wdot_b = c_sb.tmul_vec(wdot_s);
    frame.kinematics(p, x, mode, vdot_b, wdot_b, &mut dx);
    dx[ROTOR_SPEED] = if nc == 7 { core[6] } else { 0.0 };
    dx[INFLOW..INFLOW + dlam.len()].copy_from_slice(&dlam);

    if let Some(o) = out {
        let omega_dot = if nc == 7 { core[6] } else { 0.0 };
        let mut hub_f = Vec3::ZERO;
        let mut hub_m = Vec3::ZERO;
        for (bl, &(bdd, zdd)) in blades.iter().zip(blade_acc.iter()).take(nb) {
            let zr = z.cross(bl.rho_h);
            let ze = z.cross(bl.e_hat);
            let a_h = vdot_s + wdot_s.cross(bl.h) + zr * omega_dot;
            let a_e = wdot_s.cross(bl.e_hat) + ze * omega_dot + bl.n_hat * bdd + bl.e_z * zdd;
            let f0 = bl.e0 - (a_h * m.mass + a_e * m.s1);
            let f1 = bl.e1 - (a_h * m.s1 + a_e * m.s2);
            hub_f += f0;
            hub_m += bl.rho_h.cross(f0) + bl.e_hat.cross(f1) + bl.e_hat * bl.torque_e;
        }
        *o = frame.outputs(
            p,
            &af,
            (vdot_b, wdot_b),
            RotorReport {
                hub_force_s: hub_f,
                hub_moment_s: hub_m,
                thrust,
                aero_torque,
                shaft_torque,
                ct: inflow_in.ct,
                mu: inflow_in.mu,
                mu_z: inflow_in.mu_z,
                lambda_induced: lam[0],
                wake_skew,
                tpp,
                tips,
                blade_azimuth: azimuths,
            },
        );
    }
    dx
}

/// Kinetic energy (ft·lb) and angular momentum about the earth origin
/// (earth axes, slug·ft²/s) of body plus blades, for conservation checks.
pub fn energy_and_momentum(p: &Params, st: &StateVector) -> (f64, Vec3, Vec3) {
    let x = &st.x;
    let rot = &p.rotor;
    let c_eb = st.quat().earth_from_body();
    let c_sb = &rot.shaft_from_body;
    let v_s = c_sb.mul_vec(st.vec3(VEL));
    let w_s = c_sb.mul_vec(st.vec3(RATE));
    let omega = x[ROTOR_SPEED];
    let big_w = w_s + Vec3::Z * omega;
    let r_hub = c_sb.mul_vec(rot.hub);
    let i_s = c_sb.mul_mat(&p.inertia).mul_mat(&c_sb.transpose());
    let mf = p.fuselage_mass;
    let mut ke = 0.5 * mf * v_s.dot(v_s) + 0.5 * w_s.dot(i_s.mul_vec(w_s));
    let mut lin = v_s * mf;
    let mut ang = i_s.mul_vec(w_s); // about the cg; fuselage cg is the reference point
    let m = rot.mass;
    for i in 0..rot.blades {
        let psi_i = x[AZIMUTH] + std::f64::consts::TAU * i as f64 / rot.blades as f64;
        let (sp, cp) = psi_i.sin_cos();
        let to_s = |u: f64, v: f64, w: f64| Vec3::new(cp * u - sp * v, sp * u + cp * v, w);
        let (sb, cb) = x[blade(i, 0)].sin_cos();
        let (sz, cz) = x[blade(i, 1)].sin_cos();
        let e_hat = to_s(cb * cz, cb * sz, sb);
        let e_z = to_s(-cb * sz, cb * cz, 0.0);
        let n_hat = to_s(-sb * cz, -sb * sz, cb);
        let rho_h = to_s(rot.hinge_offset, 0.0, 0.0);
        let h = r_hub + rho_h;
        let v_h = v_s + w_s.cross(h) + Vec3::Z.cross(rho_h) * omega;
        let v_e = big_w.cross(e_hat) + e_z * x[blade(i, 3)] + n_hat * x[blade(i, 2)];
        ke += 0.5 * (m.mass * v_h.dot(v_h) + 2.0 * m.s1 * v_h.dot(v_e) + m.s2 * v_e.dot(v_e));
        lin += v_h * m.mass + v_e * m.s1;
        ang += h.cross(v_h * m.mass + v_e * m.s1) + e_hat.cross(v_h * m.s1 + v_e * m.s2);
    }
    if let Drivetrain::FreeWheel { inertia, .. } = p.drivetrain {
        let spin = w_s.z + omega;
        ke += 0.5 * inertia * spin * spin;
        ang += Vec3::Z * (inertia * spin);
    }
    let lin_e = c_eb.mul_vec(c_sb.tmul_vec(lin));
    let ang_e = c_eb.mul_vec(c_sb.tmul_vec(ang)) + st.vec3(POS).cross(lin_e);
    (ke, ang_e, lin_e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve6_solves() {
        let (a, x, b) = system(4.0);
        for y in [solve6(a, b), solve6_near_spd(a, b)] {
            let y = y.unwrap();
            for k in 0..6 {
                assert!((y[k] - x[k]).abs() < 1e-12, "{y:?}");
            }
        }
    }

    /// A 6×6 system with `diag` on the diagonal, its solution and right side.
    fn system(diag: f64) -> ([[f64; 6]; 6], [f64; 6], [f64; 6]) {
        let a: [[f64; 6]; 6] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                if i == j {
                    diag
                } else {
                    1.0 / (1.0 + (i + 2 * j) as f64)
                }
            })
        });
        let x = [1.0, -2.0, 0.5, 3.0, -1.0, 2.0];
        let b = std::array::from_fn(|i| (0..6).map(|j| a[i][j] * x[j]).sum());
        (a, x, b)
    }

    #[test]
    fn the_unpivoted_solve_falls_back_where_it_needs_row_exchanges() {
        // A zero diagonal: elimination without row exchanges would divide
        // by zero.
        let (a, x, b) = system(0.0);
        let y = solve6_near_spd(a, b).unwrap();
        assert_eq!(Some(y), solve6(a, b));
        for k in 0..6 {
            assert!((y[k] - x[k]).abs() < 1e-9, "{y:?}");
        }
        let mut nan = a;
        nan[2][3] = f64::NAN;
        assert!(solve6(nan, b).is_none());
    }
}
