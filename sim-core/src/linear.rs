//! Linear models: central-difference Jacobians, azimuth averaging about the
//! periodic trim, quasi-static reduction (the thesis's `qsreduce`), modes.
//!
//! The linear state uses Euler angles and multi-blade coordinates (MBC):
//! for four blades at ψ_i = ψ + iπ/2, x0 = ¼Σx_i, x1c = ½Σx_i cos ψ_i,
//! x1s = ½Σx_i sin ψ_i, xd = ¼Σx_i (−1)^i, for flap and lag and their rates.

use crate::controls::Stick;
use crate::dynamics::{evaluate, BodyMode};
use crate::params::Params;
use crate::state::*;
use crate::trim::TrimResult;
use crate::vec3::{Quat, Vec3};
use nalgebra::{Complex, DMatrix, DVector};

/// A system ẋ = f(x, u) as a closure.
pub type System<'a> = dyn FnMut(&[f64], &[f64]) -> Vec<f64> + 'a;

/// A reduced model: A, B and the names of the kept states.
pub type Reduced = (DMatrix<f64>, DMatrix<f64>, Vec<&'static str>);

/// Central-difference Jacobians A = ∂f/∂x, B = ∂f/∂u of `f(x, u)` at
/// (x0, u0) with steps `dx`, `du`.
pub fn jacobians(
    f: &mut System,
    x0: &[f64],
    u0: &[f64],
    dx: &[f64],
    du: &[f64],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = x0.len();
    let m = u0.len();
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, m);
    for j in 0..n {
        let (mut xp, mut xm) = (x0.to_vec(), x0.to_vec());
        xp[j] += dx[j];
        xm[j] -= dx[j];
        let (fp, fm) = (f(&xp, u0), f(&xm, u0));
        for i in 0..n {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * dx[j]);
        }
    }
    for j in 0..m {
        let (mut up, mut um) = (u0.to_vec(), u0.to_vec());
        up[j] += du[j];
        um[j] -= du[j];
        let (fp, fm) = (f(x0, &up), f(x0, &um));
        for i in 0..n {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * du[j]);
        }
    }
    (a, b)
}

/// Errors from linearisation and reduction.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearError {
    #[error("multi-blade coordinates are implemented for 4 blades; this rotor has {0}")]
    Blades(usize),
    #[error("the eliminated block is singular: those states cannot be treated as quasi-static")]
    SingularEliminated,
    #[error("reduced model must be 0 (none), 6, 10, 11, 12 or 15 degrees of freedom, not {0}")]
    Dof(usize),
    #[error("the rotor, held about the point, diverged before it settled")]
    Diverged,
    #[error(
        "the tip-path plane does not follow the hinge flapping there: its derivative is singular"
    )]
    SingularTipPath,
    #[error("a surrogate rotor has no blade states: only the 6-DOF (or the full, 0) model exists, not {0}")]
    NoBladeStates(usize),
}

/// Quasi-static reduction: keep `keep`, set the derivatives of `elim` to
/// zero, and drop every other state (it must not feed back):
/// A_r = A_kk − A_ke A_ee⁻¹ A_ek, B_r = B_k − A_ke A_ee⁻¹ B_e.
pub fn qs_reduce(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    keep: &[usize],
    elim: &[usize],
) -> Result<(DMatrix<f64>, DMatrix<f64>), LinearError> {
    let sub = |m: &DMatrix<f64>, r: &[usize], c: &[usize]| {
        DMatrix::from_fn(r.len(), c.len(), |i, j| m[(r[i], c[j])])
    };
    let cols: Vec<usize> = (0..b.ncols()).collect();
    let (akk, ake, aek, aee) = (
        sub(a, keep, keep),
        sub(a, keep, elim),
        sub(a, elim, keep),
        sub(a, elim, elim),
    );
    let (bk, be) = (sub(b, keep, &cols), sub(b, elim, &cols));
    if elim.is_empty() {
        return Ok((akk, bk));
    }
    let lu = aee.lu();
    let x_a = lu.solve(&aek).ok_or(LinearError::SingularEliminated)?;
    let x_b = lu.solve(&be).ok_or(LinearError::SingularEliminated)?;
    Ok((akk - &ake * x_a, bk - ake * x_b))
}

/// Names (with units) of the full linear state.
pub const FULL_STATES: [&str; 27] = [
    "u_fps",
    "v_fps",
    "w_fps",
    "p_rps",
    "q_rps",
    "r_rps",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "h_ft",
    "beta0_rad",
    "beta1c_rad",
    "beta1s_rad",
    "betad_rad",
    "zeta0_rad",
    "zeta1c_rad",
    "zeta1s_rad",
    "zetad_rad",
    "beta0_dot_rps",
    "beta1c_dot_rps",
    "beta1s_dot_rps",
    "betad_dot_rps",
    "zeta0_dot_rps",
    "zeta1c_dot_rps",
    "zeta1s_dot_rps",
    "zetad_dot_rps",
    "lambda0",
];
/// Inputs: pilot stick (inches), in the thesis's order [xb xa xp xc].
pub const INPUTS: [&str; 4] = ["lon_in", "lat_in", "ped_in", "col_in"];
/// The 6-DOF reduced state order of the thesis (u v w p q r φ θ).
pub const BODY8: [usize; 8] = [0, 1, 2, 3, 4, 5, 6, 7];
const FLAP: [usize; 8] = [10, 11, 12, 13, 18, 19, 20, 21];
const LAG: [usize; 8] = [14, 15, 16, 17, 22, 23, 24, 25];
const INFLOW_IX: usize = 26;

fn stick_of(u: &[f64]) -> Stick {
    Stick {
        lon: u[0],
        lat: u[1],
        ped: u[2],
        col: u[3],
    }
}

/// MBC of per-blade values `x` at azimuths ψ_i.
fn mbc(x: [f64; 4], psi: f64) -> [f64; 4] {
    let mut o = [0.0; 4];
    for (i, v) in x.iter().enumerate() {
        let p = psi + std::f64::consts::FRAC_PI_2 * i as f64;
        let sgn = if i % 2 == 0 { 1.0 } else { -1.0 };
        o[0] += 0.25 * v;
        o[1] += 0.5 * v * p.cos();
        o[2] += 0.5 * v * p.sin();
        o[3] += 0.25 * v * sgn;
    }
    o
}

/// How the state's blade slots map onto linear coordinates 10–25.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BladeSlots {
    /// Flap and lag in multi-blade coordinates (blade-element rotor).
    Multiblade,
    /// Slot for slot: a surrogate rotor's lagged hub loads, which are
    /// already in the non-rotating frame.
    Direct,
}

impl BladeSlots {
    pub fn of(p: &Params) -> BladeSlots {
        if p.rotor_model.is_blade_element() {
            BladeSlots::Multiblade
        } else {
            BladeSlots::Direct
        }
    }
}

/// Full state → linear coordinates.
pub fn to_linear(s: &StateVector) -> [f64; 27] {
    to_linear_with(s, BladeSlots::Multiblade)
}

/// Full state → linear coordinates, with the blade slots mapped by `slots`.
pub fn to_linear_with(s: &StateVector, slots: BladeSlots) -> [f64; 27] {
    let mut o = [0.0; 27];
    let v = s.velocity_body();
    let w = s.rates_body();
    let (phi, theta, psi) = s.euler();
    o[..6].copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
    o[6] = phi;
    o[7] = theta;
    o[8] = psi;
    o[9] = -s.x[POS + 2];
    o[INFLOW_IX] = s.x[INFLOW];
    if slots == BladeSlots::Direct {
        o[10..26].copy_from_slice(&s.x[BLADES..BLADES + 16]);
        return o;
    }
    let az = s.x[AZIMUTH];
    let om = s.x[ROTOR_SPEED];
    for (k, base) in [(0usize, 10usize), (1, 14)] {
        let x: [f64; 4] = std::array::from_fn(|i| s.x[blade(i, k)]);
        let xd: [f64; 4] = std::array::from_fn(|i| s.x[blade(i, k + 2)]);
        let m = mbc(x, az);
        let md = mbc(xd, az);
        o[base..base + 4].copy_from_slice(&m);
        // Time derivatives of the MBC coordinates.
        o[base + 8] = md[0];
        o[base + 9] = md[1] - om * m[2];
        o[base + 10] = md[2] + om * m[1];
        o[base + 11] = md[3];
    }
    o
}

/// Linear coordinates → full state, with everything else from `base`.
pub fn to_full(base: &StateVector, x: &[f64]) -> StateVector {
    to_full_with(base, x, BladeSlots::Multiblade)
}

/// Linear coordinates → full state, blade slots mapped by `slots`.
pub fn to_full_with(base: &StateVector, x: &[f64], slots: BladeSlots) -> StateVector {
    let mut s = *base;
    s.set_vec3(VEL, Vec3::new(x[0], x[1], x[2]));
    s.set_vec3(RATE, Vec3::new(x[3], x[4], x[5]));
    s.set_quat(Quat::from_euler(x[6], x[7], x[8]));
    s.x[POS + 2] = -x[9];
    s.x[INFLOW] = x[INFLOW_IX];
    if slots == BladeSlots::Direct {
        s.x[BLADES..BLADES + 16].copy_from_slice(&x[10..26]);
        return s;
    }
    let az = s.x[AZIMUTH];
    let om = s.x[ROTOR_SPEED];
    for (k, base_ix) in [(0usize, 10usize), (1, 14)] {
        let (x0, xc, xs, xdf) = (x[base_ix], x[base_ix + 1], x[base_ix + 2], x[base_ix + 3]);
        let (d0, dc, ds, dd) = (
            x[base_ix + 8],
            x[base_ix + 9],
            x[base_ix + 10],
            x[base_ix + 11],
        );
        for i in 0..4 {
            let p = az + std::f64::consts::FRAC_PI_2 * i as f64;
            let sgn = if i % 2 == 0 { 1.0 } else { -1.0 };
            let (sp, cp) = p.sin_cos();
            s.x[blade(i, k)] = x0 + xc * cp + xs * sp + xdf * sgn;
            s.x[blade(i, k + 2)] = d0 + (dc + om * xs) * cp + (ds - om * xc) * sp + dd * sgn;
        }
    }
    s
}

/// Time derivative of the linear coordinates, from the full state and its
/// derivative.
pub fn linear_derivative(s: &StateVector, ds: &[f64; N_STATES]) -> [f64; 27] {
    linear_derivative_with(s, ds, BladeSlots::Multiblade)
}

/// [`linear_derivative`] with the blade slots mapped by `slots`.
pub fn linear_derivative_with(
    s: &StateVector,
    ds: &[f64; N_STATES],
    slots: BladeSlots,
) -> [f64; 27] {
    let mut o = [0.0; 27];
    o[..3].copy_from_slice(&ds[VEL..VEL + 3]);
    o[3..6].copy_from_slice(&ds[RATE..RATE + 3]);
    let (phi, theta, _) = s.euler();
    let w = s.rates_body();
    let (sf, cf) = phi.sin_cos();
    o[6] = w.x + theta.tan() * (w.y * sf + w.z * cf);
    o[7] = w.y * cf - w.z * sf;
    o[8] = (w.y * sf + w.z * cf) / theta.cos();
    o[9] = -ds[POS + 2];
    o[INFLOW_IX] = ds[INFLOW];
    if slots == BladeSlots::Direct {
        o[10..26].copy_from_slice(&ds[BLADES..BLADES + 16]);
        return o;
    }
    let az = s.x[AZIMUTH];
    let om = s.x[ROTOR_SPEED];
    for (k, base) in [(0usize, 10usize), (1, 14)] {
        let x: [f64; 4] = std::array::from_fn(|i| s.x[blade(i, k)]);
        let xd: [f64; 4] = std::array::from_fn(|i| s.x[blade(i, k + 2)]);
        let xdd: [f64; 4] = std::array::from_fn(|i| ds[blade(i, k + 2)]);
        let (m, md, mdd) = (mbc(x, az), mbc(xd, az), mbc(xdd, az));
        // First derivatives of the coordinates.
        o[base] = md[0];
        o[base + 1] = md[1] - om * m[2];
        o[base + 2] = md[2] + om * m[1];
        o[base + 3] = md[3];
        // Second derivatives (Ω constant).
        o[base + 8] = mdd[0];
        o[base + 9] = mdd[1] - 2.0 * om * md[2] - om * om * m[1];
        o[base + 10] = mdd[2] + 2.0 * om * md[1] - om * om * m[2];
        o[base + 11] = mdd[3];
    }
    o
}

/// The full-state linear model and its reductions.
#[derive(Debug, Clone)]
pub struct LinearModel {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    /// Azimuth positions averaged.
    pub azimuths: usize,
    /// What coordinates 10–25 are.
    pub slots: BladeSlots,
}

fn steps() -> ([f64; 27], [f64; 4]) {
    let mut dx = [0.0; 27];
    for (i, d) in dx.iter_mut().enumerate() {
        *d = match i {
            0..=2 => 0.1,
            3..=5 => 0.002,
            6..=8 => 0.002,
            9 => 1.0,
            10..=17 => 0.001,
            18..=25 => 0.01,
            _ => 0.0005,
        };
    }
    (dx, [0.02; 4])
}

/// Linearise about a trim: central differences of the free-flight model at
/// `azimuths` points spread over one revolution of the periodic trim orbit,
/// averaged (the thesis averaged three).
pub fn linearize(
    params: &Params,
    t: &TrimResult,
    azimuths: usize,
) -> Result<LinearModel, LinearError> {
    let slots = BladeSlots::of(params);
    if slots == BladeSlots::Multiblade && params.rotor.blades != 4 {
        return Err(LinearError::Blades(params.rotor.blades));
    }
    let mut orbit = crate::trim::trimmed_model(params, t);
    orbit.set_body_mode(BodyMode::Held);
    let mut p = params.clone();
    p.trim = t.stick;
    let spr = p.steps_per_rev;
    let n_az = azimuths.clamp(1, spr);
    let (dx, du) = steps();
    let mut a = DMatrix::zeros(27, 27);
    let mut b = DMatrix::zeros(27, 4);
    let mut taken = 0;
    for k in 0..spr {
        if k * n_az / spr == taken {
            let base = *orbit.state();
            let x0 = to_linear_with(&base, slots);
            let mut f = |x: &[f64], u: &[f64]| {
                let s = to_full_with(&base, x, slots);
                let d = evaluate(&p, &s, &stick_of(u), BodyMode::Free, None);
                linear_derivative_with(&s, &d, slots).to_vec()
            };
            let (ak, bk) = jacobians(&mut f, &x0, &[0.0; 4], &dx, &du);
            a += ak;
            b += bk;
            taken += 1;
        }
        // The held orbit cannot diverge from its own trim; stop quietly if so.
        if orbit.step(&Stick::default()).is_err() {
            break;
        }
    }
    let n = taken.max(1) as f64;
    Ok(LinearModel {
        a: a / n,
        b: b / n,
        azimuths: taken,
        slots,
    })
}

/// States kept and eliminated for an n-DOF reduction (the thesis's
/// `qsreduce.exc`): 6 body; 10 + flapping; 11 + inflow; 15 + lag. And 12:
/// the body with the flapping and lag that react on the hub (β0, β1c,
/// β1s, ζ0, ζ1c, ζ1s; the differential modes of the 4-blade rotor and the
/// inflow quasi-static), the smallest model with the lag as a load path
/// (docs/ROTOR_MAP_LOG.md, session 16). Heading and altitude are
/// always dropped (they do not feed back).
pub fn reduction(dof: usize) -> Result<(Vec<usize>, Vec<usize>), LinearError> {
    let mut keep: Vec<usize> = BODY8.to_vec();
    let mut elim: Vec<usize> = FLAP
        .iter()
        .chain(LAG.iter())
        .copied()
        .chain([INFLOW_IX])
        .collect();
    let mut take = |ix: &[usize], keep: &mut Vec<usize>| {
        keep.extend_from_slice(ix);
        elim.retain(|e| !ix.contains(e));
    };
    match dof {
        6 => {}
        10 => take(&FLAP, &mut keep),
        11 => {
            take(&FLAP, &mut keep);
            take(&[INFLOW_IX], &mut keep);
        }
        12 => {
            let reacting = |ix: &[usize; 8]| [ix[0], ix[1], ix[2], ix[4], ix[5], ix[6]];
            take(&reacting(&FLAP), &mut keep);
            take(&reacting(&LAG), &mut keep);
        }
        15 => {
            take(&FLAP, &mut keep);
            take(&LAG, &mut keep);
            take(&[INFLOW_IX], &mut keep);
        }
        0 => {
            keep = (0..27).collect();
            elim.clear();
        }
        d => return Err(LinearError::Dof(d)),
    }
    Ok((keep, elim))
}

/// States kept and eliminated with a surrogate rotor: its lagged loads
/// and inflow are eliminated (6-DOF) or all kept (0); unused slots dropped.
pub fn surrogate_reduction(dof: usize) -> Result<(Vec<usize>, Vec<usize>), LinearError> {
    let rotor: Vec<usize> = (10..10 + crate::surrogate::N_SLOTS)
        .chain([INFLOW_IX])
        .collect();
    match dof {
        6 => Ok((BODY8.to_vec(), rotor)),
        0 => Ok(((0..10).chain(rotor).collect(), Vec::new())),
        d => Err(LinearError::NoBladeStates(d)),
    }
}

impl LinearModel {
    /// The n-DOF quasi-statically reduced model and its state names.
    pub fn reduced(&self, dof: usize) -> Result<Reduced, LinearError> {
        let (keep, elim) = match self.slots {
            BladeSlots::Multiblade => reduction(dof)?,
            BladeSlots::Direct => surrogate_reduction(dof)?,
        };
        let (a, b) = qs_reduce(&self.a, &self.b, &keep, &elim)?;
        Ok((a, b, keep.iter().map(|&i| FULL_STATES[i]).collect()))
    }
}

/// One eigen-mode.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Mode {
    pub name: String,
    pub real: f64,
    pub imag: f64,
    pub frequency_rad_s: f64,
    pub damping_ratio: f64,
    /// Period (s) of an oscillatory mode.
    pub period_s: Option<f64>,
    /// Time to half (stable) or double (unstable) amplitude (s).
    pub time_to_half_s: Option<f64>,
    pub time_to_double_s: Option<f64>,
    /// Unit eigenvector over the model's states, as [re, im] pairs.
    pub eigenvector: Vec<[f64; 2]>,
}

/// Eigenvalues and unit eigenvectors (by inverse iteration) of `a`.
pub fn eigen(a: &DMatrix<f64>) -> Vec<(Complex<f64>, Vec<Complex<f64>>)> {
    let n = a.nrows();
    let vals = a.clone().complex_eigenvalues();
    let ac: DMatrix<Complex<f64>> = a.map(|v| Complex::new(v, 0.0));
    let mut out = vec![];
    for &lam in vals.iter() {
        let shift = lam + Complex::new(1e-9 * (1.0 + lam.norm()), 1e-9 * (1.0 + lam.norm()));
        let m = &ac - DMatrix::<Complex<f64>>::identity(n, n) * shift;
        let lu = m.lu();
        let mut v = DVector::from_element(n, Complex::new(1.0, 0.3));
        for _ in 0..3 {
            if let Some(w) = lu.solve(&v) {
                let nrm = w.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
                if nrm > 0.0 && nrm.is_finite() {
                    v = w / Complex::new(nrm, 0.0);
                }
            }
        }
        // Make the largest component real and positive.
        let big = v
            .iter()
            .copied()
            .max_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap_or(Complex::new(1.0, 0.0));
        let rot = big.conj() / Complex::new(big.norm().max(1e-300), 0.0);
        out.push((lam, v.iter().map(|c| c * rot).collect()));
    }
    out
}

/// The rotor coordinate a state name belongs to, for naming modes:
/// flapping and lag by multiblade component, and the inflow.
fn rotor_group(name: &str) -> Option<&'static str> {
    let base = name.split('_').next()?;
    Some(match base {
        "beta0" => "coning",
        "beta1c" | "beta1s" => "cyclic flap",
        "betad" => "differential flap",
        "zeta0" => "collective lag",
        "zeta1c" | "zeta1s" => "cyclic lag",
        "zetad" => "differential lag",
        "lambda0" => "inflow",
        _ => return None,
    })
}

/// Name the modes of a model whose first 8 states are the body (u v w p q
/// r φ θ) and whose others are named by `names` (as [`LinearModel::reduced`]
/// gives them). A mode whose rotor coordinates outweigh the body's (angles
/// and rates over |λ|, velocities over the speed) is named after the rotor
/// coordinate that leads it, a cyclic one regressing or advancing by its
/// frequency against the rotor speed `omega` (rad/s); a body mode with a
/// rotor coordinate at least half its weight says so ("with …"). Why: the
/// body-mode rules alone call the advancing flap mode a Dutch roll.
pub fn modes_with_rotor(a: &DMatrix<f64>, speed: f64, names: &[&str], omega: f64) -> Vec<Mode> {
    let vref = speed.max(30.0);
    let mut list = modes(a, speed);
    for m in list.iter_mut() {
        let lm = m.frequency_rad_s.max(1e-6);
        let c = |i: usize| {
            let [re, im] = m.eigenvector[i];
            re.hypot(im)
        };
        let body = (0..3).map(|i| c(i) / vref).sum::<f64>()
            + (3..6).map(|i| c(i) / lm).sum::<f64>()
            + c(6)
            + c(7);
        let mut groups: Vec<(&str, f64)> = Vec::new();
        for (i, n) in names.iter().enumerate().skip(8) {
            let Some(g) = rotor_group(n) else { continue };
            let w = if n.contains("_dot_") { c(i) / lm } else { c(i) };
            match groups.iter_mut().find(|(k, _)| *k == g) {
                Some(e) => e.1 += w,
                None => groups.push((g, w)),
            }
        }
        let Some(&(g, w)) = groups.iter().max_by(|x, y| x.1.total_cmp(&y.1)) else {
            continue;
        };
        let rotor_name = |g: &str| match g {
            "cyclic flap" | "cyclic lag" => {
                let side = if m.frequency_rad_s < omega {
                    "regressing"
                } else {
                    "advancing"
                };
                format!("{side} {}", g.trim_start_matches("cyclic "))
            }
            _ => g.to_string(),
        };
        if w > body {
            m.name = rotor_name(g);
        } else if w > 0.5 * body {
            m.name = format!("{} (with {})", m.name, rotor_name(g));
        }
    }
    list
}

/// Name the modes of an 8-state (u v w p q r φ θ) model from its
/// eigenvectors. `speed` (ft/s) scales the velocities.
pub fn modes(a: &DMatrix<f64>, speed: f64) -> Vec<Mode> {
    let vref = speed.max(30.0);
    let mut list: Vec<Mode> = eigen(a)
        .into_iter()
        .filter(|(l, _)| l.im >= 0.0)
        .map(|(l, v)| {
            let lm = l.norm().max(1e-6);
            let c = |i: usize| v[i].norm();
            let osc = l.im > 1e-6;
            let wn = l.norm();
            // Velocities first: speed u marks the phugoid, side velocity v
            // the Dutch roll; then attitude-like amplitudes (rate/|λ|, angle).
            let pitch = c(4) / lm + c(7);
            let roll = c(3) / lm + c(6);
            let yaw = c(5) / lm;
            let name = if osc {
                if c(1) > c(0) {
                    "Dutch roll"
                } else if wn < 1.0 {
                    "phugoid"
                } else {
                    "pitch short period"
                }
            } else if c(1) > c(0).max(c(2)) || roll + yaw > pitch {
                if roll >= yaw && wn > 1.0 {
                    "roll subsidence"
                } else if yaw > roll {
                    "yaw"
                } else {
                    "spiral"
                }
            } else if !osc && l.re > 0.0 && c(0) >= c(2) {
                "long-period divergence"
            } else if c(2) > c(0) && pitch < 0.5 * c(2) / vref {
                "heave"
            } else {
                "pitch short period"
            };
            let zeta = if wn > 0.0 { -l.re / wn } else { 0.0 };
            let ln2 = std::f64::consts::LN_2;
            Mode {
                name: name.to_string(),
                real: l.re,
                imag: l.im,
                frequency_rad_s: wn,
                damping_ratio: zeta,
                period_s: osc.then(|| std::f64::consts::TAU / l.im),
                time_to_half_s: (l.re < 0.0).then(|| ln2 / -l.re),
                time_to_double_s: (l.re > 0.0).then(|| ln2 / l.re),
                eigenvector: v.iter().map(|c| [c.re, c.im]).collect(),
            }
        })
        .collect();
    list.sort_by(|x, y| x.frequency_rad_s.total_cmp(&y.frequency_rad_s));
    list
}

/// Coefficients (highest power first) of det(sI − A), from the eigenvalues.
pub fn characteristic_polynomial(a: &DMatrix<f64>) -> Vec<f64> {
    let mut c = vec![Complex::new(1.0, 0.0)];
    for l in a.clone().complex_eigenvalues().iter() {
        let mut next = vec![Complex::new(0.0, 0.0); c.len() + 1];
        for (k, v) in c.iter().enumerate() {
            next[k] += v;
            next[k + 1] -= v * l;
        }
        c = next;
    }
    c.iter().map(|v| v.re).collect()
}

/// Response of ẋ = A x + B u by RK4 at step `dt` to input samples `u`
/// (zero-order hold within each step), from x = 0.
pub fn simulate(a: &DMatrix<f64>, b: &DMatrix<f64>, u: &[Vec<f64>], dt: f64) -> Vec<DVector<f64>> {
    let mut x = DVector::zeros(a.nrows());
    let mut out = vec![x.clone()];
    for uk in u.iter().take(u.len().saturating_sub(1)) {
        let bu = b * DVector::from_column_slice(uk);
        let f = |x: &DVector<f64>| a * x + &bu;
        let k1 = f(&x);
        let k2 = f(&(&x + &k1 * (0.5 * dt)));
        let k3 = f(&(&x + &k2 * (0.5 * dt)));
        let k4 = f(&(&x + &k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        out.push(x.clone());
    }
    out
}

/// Frequency response y/u of output `out` to input `inp` at `w` (rad/s):
/// H(jω) = C (jωI − A)⁻¹ B, magnitude (dB) and phase (deg, unwrapped).
pub fn bode(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    inp: usize,
    out: usize,
    w: &[f64],
) -> Vec<(f64, f64, f64)> {
    let n = a.nrows();
    let ac: DMatrix<Complex<f64>> = a.map(|v| Complex::new(v, 0.0));
    let bc: DVector<Complex<f64>> = DVector::from_fn(n, |i, _| Complex::new(b[(i, inp)], 0.0));
    let mut last: Option<f64> = None;
    w.iter()
        .map(|&wk| {
            let m = DMatrix::<Complex<f64>>::identity(n, n) * Complex::new(0.0, wk) - &ac;
            let h = m
                .lu()
                .solve(&bc)
                .map(|x| x[out])
                .unwrap_or(Complex::new(f64::NAN, 0.0));
            let mut ph = h.arg().to_degrees();
            if let Some(prev) = last {
                while ph - prev > 180.0 {
                    ph -= 360.0;
                }
                while ph - prev < -180.0 {
                    ph += 360.0;
                }
            }
            last = Some(ph);
            (wk, 20.0 * h.norm().log10(), ph)
        })
        .collect()
}
