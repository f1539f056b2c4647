//! Building the map from rotorlab's own blade-element rotor.
//!
//! Each node is a periodic rotor solution with the hub held (the body does
//! not move) at the node's airspeed, collective and cyclic, out of the
//! hub-wind frame's x axis, the rotor governed and the inflow free to reach
//! its momentum equilibrium. Blade weight is left out (the body carries
//! it). From the previous node's periodic state the rotor marches
//! `SETTLE_REVS`, then the periodic solution is shot over a blade passage
//! ([`crate::periodic`]) and its mean and N/rev harmonics taken.
//! Sensitivities are differences of periodic solutions shot the same way
//! from the node's. Slices of constant μ are independent (each starts
//! cold), so the map does not depend on how many threads built it.

use crate::error::MapError;
use crate::grid::{Axes, Resolution};
use crate::layout::*;
use crate::map::{Header, RotorMap};
use crate::periodic::{Linearised, Passage};
use crate::trim_line::trim_line;
use sim_core::controls::AxisRig;
use sim_core::state::{blade, StateVector, AZIMUTH, RATE, VEL};
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Drivetrain, Model, Params, Stick};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Revolutions marched from the neighbour's periodic state before the
/// shooting ([`crate::periodic`]) takes over.
pub const SETTLE_REVS: usize = 1;
/// Revolutions from the cold start of each μ slice.
pub const COLD_REVS: usize = 12;
/// Where the shooting does not converge (deep stall, the vortex ring, a lag
/// stop at the table's corners, where the rotor may have no periodic
/// answer at all): the revolutions marched and averaged instead.
pub const MARCH_REVS: usize = 12;
/// The sensitivities of a node that had no periodic solution: marched this
/// many revolutions and averaged over one (an estimate; such nodes sit far
/// outside the flight envelope, at the table's corners).
pub const CORNER_REVS: usize = 2;
/// Revolutions a marched solve averages (a shot one averages its last
/// blade passage).
pub const AVERAGE_REVS: usize = 2;

/// Where a node's solve starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Start {
    /// The neighbouring node's periodic state: `SETTLE_REVS` marched.
    Neighbour,
    /// Cold (the first node of a slice, or a retry): `COLD_REVS` marched,
    /// the collective lag mode hastened to its equilibrium on the way.
    Cold,
}

impl Start {
    fn revs(self) -> usize {
        match self {
            Start::Neighbour => SETTLE_REVS,
            Start::Cold => COLD_REVS,
        }
    }
}
/// Values sampled per step: the NQ quantities and the loads' N/rev parts.
const NS: usize = NQ + 2 * NLOADS;
/// Central-difference steps: cyclic (rad), hub rates (rad/s).
pub const DELTA_CYCLIC: f64 = 0.5 * std::f64::consts::PI / 180.0;
pub const DELTA_RATE: f64 = 0.05;
/// Angular acceleration (rad/s²) and vertical hub acceleration (ft/s²).
pub const DELTA_ANGULAR_ACCELERATION: f64 = 0.5;
pub const DELTA_HUB_ACCELERATION: f64 = 3.0;

/// Which config a map comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigId {
    pub file: String,
    pub sha256: String,
}

/// One node's operating point in the hub-wind frame.
#[derive(Debug, Clone, Copy)]
struct Point {
    mu: f64,
    mu_z: f64,
    collective: f64,
    a1s: f64,
    b1s: f64,
    rates: Vec3,
    /// ṗ, q̇, ṙ (rad/s²) and the hub's acceleration x, y, z (ft/s²).
    acc: [f64; 6],
}

impl Point {
    /// The node at map coordinates (μ, μz, θ0, B1s_w): no lateral cyclic,
    /// rates or accelerations (those are sensitivities).
    fn at(x: [f64; 4]) -> Point {
        Point {
            mu: x[0],
            mu_z: x[1],
            collective: x[2],
            a1s: 0.0,
            b1s: x[3],
            rates: Vec3::ZERO,
            acc: [0.0; 6],
        }
    }
}

/// How a node's periodic solutions are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Shooting over a blade passage ([`crate::periodic`]); what a build uses.
    Shoot,
    /// Marching this many revolutions (then averaging `AVERAGE_REVS`): the
    /// slow, plain reference the shooting is tested against.
    March(usize),
}

/// The clamped blade-element rotor the map is built from.
struct Rig {
    params: Params,
    method: Method,
    tip_speed: f64,
    /// The blades' apparent mass about the hub (what the body carries).
    apparent: [[f64; 6]; 6],
}

impl Rig {
    fn new(p: &Params) -> Result<Rig, MapError> {
        if p.drivetrain != Drivetrain::Governed {
            return Err(MapError::Unsupported(
                "the map tabulates a governed rotor; this config's drivetrain is free-wheeling"
                    .into(),
            ));
        }
        if !p.rotor_model.is_blade_element() {
            return Err(MapError::Unsupported(
                "a map is built from the blade-element rotor, not from another map".into(),
            ));
        }
        let mut params = p.clone();
        params.physics.gravity = false;
        params.physics.airframe_aero = false;
        params.wind_ned = Vec3::ZERO;
        // Unit rigging: the stick is the swashplate angle in radians, so
        // any collective and cyclic on the axes can be set.
        let unit = AxisRig {
            bias: 0.0,
            gain: 1.0,
            lower: -10.0,
            upper: 10.0,
        };
        params.rigging.col = unit;
        params.rigging.lat = unit;
        params.rigging.lon = unit;
        Ok(Rig {
            method: Method::Shoot,
            tip_speed: p.rotor.nominal_speed * p.rotor.radius,
            apparent: sim_core::rotor_model::BladeInertia::about(p, Vec3::ZERO).mass_matrix,
            params,
        })
    }

    /// Place `m` at `pt`, keeping the rotor state of `from`.
    fn place(&self, m: &mut Model, from: &StateVector, pt: &Point) {
        let rot = &self.params.rotor;
        let c_sb = &rot.shaft_from_body;
        let r_hub = c_sb.mul_vec(rot.hub);
        let v_hub = Vec3::new(pt.mu * self.tip_speed, 0.0, pt.mu_z * self.tip_speed);
        // The hub, not the cg, moves at the node's velocity.
        let v_cg = v_hub - pt.rates.cross(r_hub);
        let mut s = *from;
        s.set_vec3(VEL, c_sb.tmul_vec(v_cg));
        s.set_vec3(RATE, c_sb.tmul_vec(pt.rates));
        m.set_trim(Stick {
            col: pt.collective,
            lat: pt.a1s,
            lon: pt.b1s,
            ped: 0.0,
        });
        m.set_state(s);
        let wdot = Vec3::new(pt.acc[0], pt.acc[1], pt.acc[2]);
        let a_hub = Vec3::new(pt.acc[3], pt.acc[4], pt.acc[5]);
        m.set_body_mode(if pt.acc == [0.0; 6] {
            BodyMode::Clamped
        } else {
            let vdot = a_hub - wdot.cross(r_hub);
            BodyMode::Accelerating([vdot.x, vdot.y, vdot.z, wdot.x, wdot.y, wdot.z])
        });
    }

    /// One step's values: the NQ quantities, then each load times
    /// 2 cos(Nψ) and 2 sin(Nψ) (their means are the N/rev coefficients).
    fn sample(&self, m: &Model) -> [f64; NS] {
        let u = Stick::default();
        let o = m.outputs(&u);
        let c_sb = &self.params.rotor.shaft_from_body;
        let f = c_sb.mul_vec(o.hub_force);
        let mm = c_sb.mul_vec(o.hub_moment);
        let mut v = [0.0; NS];
        v[..NQ].copy_from_slice(&[
            f.x,
            f.y,
            f.z,
            mm.x,
            mm.y,
            mm.z,
            o.rotor_thrust,
            o.rotor_aero_torque,
            o.shaft_torque,
            o.tpp[0],
            o.tpp[1],
            o.tpp[2],
            o.lambda_induced,
        ]);
        let nb = self.params.rotor.blades as f64;
        let (sn, cn) = (nb * m.state().x[AZIMUTH]).sin_cos();
        for k in 0..NLOADS {
            v[NQ + k] = 2.0 * v[k] * cn;
            v[NQ + NLOADS + k] = 2.0 * v[k] * sn;
        }
        v
    }

    /// March `revs` revolutions from `from` placed at `pt`. From cold,
    /// `hasten` puts the collective lag mode at its equilibrium once a
    /// revolution on the way: near the periodic solution, not on it (the
    /// kick is taken at one azimuth), so only as a start for the shooting.
    fn settle(
        &self,
        m: &mut Model,
        from: &StateVector,
        pt: &Point,
        revs: usize,
        hasten: bool,
    ) -> Result<(), String> {
        self.place(m, from, pt);
        let u = Stick::default();
        for rev in 0..revs {
            if hasten && rev >= 1 && rev + 1 < revs {
                equilibrate_collective_lag(m);
            }
            for _ in 0..self.params.steps_per_rev {
                m.step(&u).map_err(|e| e.to_string())?;
            }
        }
        Ok(())
    }

    /// Plain marching: `settle` revolutions, then the mean of `average`.
    fn march(
        &self,
        m: &mut Model,
        from: &StateVector,
        pt: &Point,
        settle: usize,
        average: usize,
    ) -> Result<[f64; NS], String> {
        self.settle(m, from, pt, settle, false)?;
        let spr = self.params.steps_per_rev;
        let u = Stick::default();
        let n = (average * spr) as f64;
        let mut mean = [0.0; NS];
        for _ in 0..average * spr {
            m.step(&u).map_err(|e| e.to_string())?;
            for (a, v) in mean.iter_mut().zip(self.sample(m)) {
                *a += v / n;
            }
        }
        Ok(mean)
    }

    /// The periodic solution at `pt` from `from` (its rotor states, or
    /// `guess`) by shooting with `lin`; without one, or if the shooting does
    /// not converge, by marching. Counts the fallbacks. Returns the mean
    /// values and the periodic rotor states.
    fn periodic(
        &self,
        m: &mut Model,
        from: &StateVector,
        guess: Option<&[f64]>,
        pt: &Point,
        lin: Option<&Linearised>,
        marched: &mut usize,
    ) -> Result<([f64; NS], Vec<f64>), String> {
        let passage = Passage::of(m);
        if let Some(lin) = lin {
            self.place(m, from, pt);
            let start = *m.state();
            let sample = |m: &Model| self.sample(m);
            if let Ok((mean, s)) = passage.solve(m, &start, guess, lin, &sample) {
                return Ok((mean, passage.pack(&s)));
            }
        }
        let (settle, average) = match (self.method, lin) {
            (Method::Shoot, None) => (CORNER_REVS, 1),
            _ => (self.march_revs(), AVERAGE_REVS),
        };
        if self.method == Method::Shoot {
            *marched += 1;
        }
        let mean = self.march(m, from, pt, settle, average)?;
        Ok((mean, passage.pack(m.state())))
    }

    /// Revolutions a solve marches when it is not shot.
    fn march_revs(&self) -> usize {
        match self.method {
            Method::March(revs) => revs,
            Method::Shoot => MARCH_REVS,
        }
    }

    /// All K values of one node, starting from `from` (see [`Start`]);
    /// returns the node's periodic state for the next node and how many of
    /// its solves fell back to marching.
    fn node(
        &self,
        m: &mut Model,
        from: &StateVector,
        pt: &Point,
        start: Start,
        neighbour: Option<&Linearised>,
    ) -> Result<Node, String> {
        let mut marched = 0;
        self.settle(m, from, pt, start.revs(), start == Start::Cold)?;
        let start = *m.state();
        let passage = Passage::of(m);
        let sample = |m: &Model| self.sample(m);
        let shoot = |m: &mut Model, start: &StateVector| {
            let first = passage.linearise(m, start).ok()?;
            passage.solve(m, start, None, &first, &sample).ok()
        };
        // The neighbour's Newton operator, taken at its periodic state
        // (where this node's settle began), is close enough for the chord
        // method here: a linearisation saved. Where it misses, a fresh one.
        let near = |m: &mut Model, start: &StateVector| {
            passage.solve(m, start, None, neighbour?, &sample).ok()
        };
        let shot = match self.method {
            // Where the first shot misses (the settle left the rotor far
            // from its orbit after a large step between nodes), march
            // closer and shoot again.
            Method::Shoot => near(m, &start).or_else(|| shoot(m, &start)).or_else(|| {
                self.settle(m, &start, pt, MARCH_REVS, false).ok()?;
                let closer = *m.state();
                shoot(m, &closer)
            }),
            Method::March(_) => None,
        };
        let (all, periodic) = match shot {
            Some(solved) => solved,
            None => {
                if self.method == Method::Shoot {
                    marched += 1;
                }
                let all = self.march(m, &start, pt, self.march_revs(), AVERAGE_REVS)?;
                (all, *m.state())
            }
        };
        // The sensitivities start from the periodic state: their Newton
        // operator is taken there (from where the settle left the rotor it
        // is too far off after a large step between nodes). Where the node
        // itself had no periodic solution to shoot (far past stall, in the
        // vortex ring at the table's corners) its sensitivities march too.
        let lin = match (self.method, marched) {
            (Method::Shoot, 0) => Some(passage.linearise(m, &periodic)?),
            _ => None,
        };
        let mut out = [0.0; K];
        out[..NQ].copy_from_slice(&all[..NQ]);
        out[NREV_COS..SENS].copy_from_slice(&all[NQ..]);
        let (da, dh) = (DELTA_ANGULAR_ACCELERATION, DELTA_HUB_ACCELERATION);
        let deltas = [
            DELTA_CYCLIC,
            DELTA_RATE,
            DELTA_RATE,
            DELTA_RATE,
            da,
            da,
            da,
            dh,
            dh,
            dh,
        ];
        let mut solve = |m: &mut Model, q: &Point, guess: Option<&[f64]>| {
            self.periodic(m, &periodic, guess, q, lin.as_ref(), &mut marched)
                .map(|(v, z)| (<[f64; NQ]>::try_from(&v[..NQ]).unwrap_or([f64::NAN; NQ]), z))
        };
        // The blades answer the hub's accelerations linearly (inertia, and
        // the flapping it drives), so those take one-sided differences from
        // the base.
        let (base, z0) = solve(m, pt, None)?;
        // The periodic states of the roll and pitch rate solves, plus side
        // then minus: the mixed derivative's corners start from them.
        let mut rate_states: [[Vec<f64>; 2]; 2] = Default::default();
        for (j, delta) in deltas.iter().enumerate() {
            let shift = |sign: f64| {
                let mut q = *pt;
                match j {
                    0 => q.a1s += sign * delta,
                    1 => q.rates.x += sign * delta,
                    2 => q.rates.y += sign * delta,
                    3 => q.rates.z += sign * delta,
                    k => q.acc[k - 4] += sign * delta,
                }
                q
            };
            let (plus, zp) = solve(m, &shift(1.0), None)?;
            let (minus, span) = if j >= FIRST_ACCELERATION {
                (base, *delta)
            } else {
                // The answer is nearly linear: the minus side starts from
                // the plus side's periodic state mirrored about the base.
                let guess: Vec<f64> = z0.iter().zip(&zp).map(|(b, p)| 2.0 * b - p).collect();
                let (minus, zm) = solve(m, &shift(-1.0), Some(&guess))?;
                // j = 1 and 2 are the roll and pitch rates.
                if matches!(j, 1 | 2) {
                    rate_states[j - 1] = [zp, zm];
                }
                (minus, 2.0 * delta)
            };
            for k in 0..NQ {
                out[SENS + j * NQ + k] = (plus[k] - minus[k]) / span;
            }
            // The hub loads include the apparent-mass reaction, which the
            // body applies itself: add it back (coordinates (a_hub, ω̇)).
            if j >= FIRST_ACCELERATION {
                let col = [3, 4, 5, 0, 1, 2][j - FIRST_ACCELERATION];
                for k in 0..NLOADS {
                    out[SENS + j * NQ + k] += self.apparent[k][col];
                }
            }
        }
        // The in-plane rates together: their mixed second derivative, from
        // the four corners (±δ, ±δ) about the node, each started from the
        // two rate solves' periodic states superposed (0 plus, 1 minus).
        let mut corner = |sp: usize, sq: usize| {
            let sign = [1.0, -1.0];
            let mut q = *pt;
            q.rates.x += sign[sp] * DELTA_RATE;
            q.rates.y += sign[sq] * DELTA_RATE;
            let (a, b) = (&rate_states[0][sp], &rate_states[1][sq]);
            let guess: Option<Vec<f64>> = (a.len() == z0.len() && b.len() == z0.len()).then(|| {
                a.iter()
                    .zip(b)
                    .zip(&z0)
                    .map(|((a, b), c)| a + b - c)
                    .collect()
            });
            solve(m, &q, guess.as_deref()).map(|(v, _)| v)
        };
        let (pp, pm) = (corner(0, 0)?, corner(0, 1)?);
        let (mp, mm) = (corner(1, 0)?, corner(1, 1)?);
        for k in 0..NQ {
            out[SENS + PQ * NQ + k] =
                (pp[k] - pm[k] - mp[k] + mm[k]) / (4.0 * DELTA_RATE * DELTA_RATE);
        }
        Ok(Node {
            values: out,
            periodic,
            marched,
            lin,
        })
    }
}

/// One node's solve: its values, its periodic rotor state and Newton
/// operator (where the next node starts from), and how many of its solves
/// were marched instead of shot.
struct Node {
    values: [f64; K],
    periodic: StateVector,
    marched: usize,
    lin: Option<Linearised>,
}

/// Put the collective lag mode (all blades lagging together) at its
/// equilibrium. Its damping is light (a time constant of about four
/// revolutions for PSH), so without this each node would carry a torque
/// transient from the last. The mode's coordinate is the blades' mean lag
/// ζ0; at one instant, with stiffness ω² = −∂ζ̈0/∂ζ0 and damping
/// 2σ = −∂ζ̈0/∂ζ̇0 from the model itself, its equilibrium is
/// ζ0 + (ζ̈0 + 2σ ζ̇0)/ω², where ζ̇0 → 0. The periodic lag motion (the
/// rest of each blade's ζ) is left as it is.
pub fn equilibrate_collective_lag(m: &mut Model) {
    let nb = m.params().rotor.blades;
    let u = Stick::default();
    let mean_acc = |m: &Model| {
        let d = m.derivative(&u);
        (0..nb).map(|i| d[blade(i, 3)]).sum::<f64>() / nb as f64
    };
    let shifted = |m: &Model, k: usize, by: f64| {
        let mut c = m.clone();
        let mut s = *m.state();
        for i in 0..nb {
            s.x[blade(i, k)] += by;
        }
        c.set_state(s);
        mean_acc(&c)
    };
    let s = *m.state();
    let zd0 = (0..nb).map(|i| s.x[blade(i, 3)]).sum::<f64>() / nb as f64;
    let (ez, ezd) = (1e-4, 1e-3);
    let omega2 = -(shifted(m, 1, ez) - shifted(m, 1, -ez)) / (2.0 * ez);
    let two_sigma = -(shifted(m, 3, ezd) - shifted(m, 3, -ezd)) / (2.0 * ezd);
    if !(omega2 > 0.0) || !two_sigma.is_finite() {
        return;
    }
    // A Newton step on a mode that is nearly linear; limited to 2° so that a
    // stalled node's poor estimate cannot throw the blades off.
    let limit = 2f64.to_radians();
    let shift = ((mean_acc(m) + two_sigma * zd0) / omega2).clamp(-limit, limit);
    let mut s = s;
    for i in 0..nb {
        s.x[blade(i, 1)] += shift;
        s.x[blade(i, 3)] -= zd0;
    }
    m.set_state(s);
}

/// Lift-curve slope of the blade section (per rad), from the airfoil
/// tables at low Mach and small angle.
fn lift_slope(p: &Params, rho: f64, sound_speed: f64) -> f64 {
    let rot = &p.rotor;
    let v = 0.3 * sound_speed;
    let load = |theta: f64| {
        sim_core::section::section_load(
            &rot.airfoil,
            v,
            0.0,
            theta,
            rot.chord,
            rho,
            sound_speed,
            1.0,
        )
        .fz
    };
    let d = 2f64.to_radians();
    ((load(d) - load(-d)) / (2.0 * d)).abs() / (0.5 * rho * v * v * rot.chord)
}

/// Build a map of `p`'s blade-element rotor at the config's initial
/// altitude on `threads` threads, calling `progress(done, total)` after
/// each node.
pub fn build(
    p: &Params,
    config: &ConfigId,
    resolution: &Resolution,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RotorMap, MapError> {
    let rig = Rig::new(p)?;
    let (line, flap) = trim_line(p, resolution, threads);
    let axes = Axes::sheared(p, resolution, &line);
    let total = resolution.nodes();
    let per_slice = total / resolution.mu;
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slices: Mutex<Vec<Option<Slice>>> = Mutex::new(vec![None; resolution.mu]);
    let failure: Mutex<Option<MapError>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= resolution.mu || failure.lock().map(|f| f.is_some()).unwrap_or(true) {
                    return;
                }
                match slice(&rig, &axes, i, &done, total, progress) {
                    Ok(v) => {
                        if let Ok(mut s) = slices.lock() {
                            s[i] = Some(v);
                        }
                    }
                    Err(e) => {
                        if let Ok(mut f) = failure.lock() {
                            f.get_or_insert(e);
                        }
                        return;
                    }
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut data = Vec::with_capacity(total * K);
    let (mut filled, mut marched) = (0, 0);
    for (i, s) in slices
        .into_inner()
        .map_err(|_| MapError::Unsupported("a build thread panicked".into()))?
        .into_iter()
        .enumerate()
    {
        let s = s.ok_or_else(|| MapError::Unsupported(format!("slice {i} was not built")))?;
        debug_assert_eq!(s.values.len(), per_slice * K);
        data.extend_from_slice(&s.values);
        filled += s.filled;
        marched += s.marched;
    }
    let rot = &p.rotor;
    let air = sim_core::atmosphere::standard(p.initial.altitude);
    let a = lift_slope(p, air.rho, air.sound_speed);
    let span = rot.radius - rot.hinge_offset;
    let lock = air.rho * a * rot.chord * span.powi(4) / rot.mass.s2;
    let header = Header {
        config_file: config.file.clone(),
        config_sha256: config.sha256.clone(),
        vehicle: p.name.clone(),
        rotorlab_version: env!("CARGO_PKG_VERSION").to_string(),
        altitude_ft: p.initial.altitude,
        rho_slug_ft3: air.rho,
        rotor_speed_rad_s: rot.nominal_speed,
        tip_speed_ft_s: rig.tip_speed,
        blades: rot.blades,
        lock_number: lock,
        load_lag_s: 16.0 / (lock * rot.nominal_speed),
        settle_revs: SETTLE_REVS,
        march_average_revs: AVERAGE_REVS,
        filled_nodes: filled,
        marched_solves: marched,
        axes,
        values: names(),
        flap,
        qualification: None,
    };
    Ok(RotorMap::new(header, data))
}

/// The K values a node at map coordinates `x` (μ, μz, θ0, B1s_w) would
/// hold, solved from cold: what the map should answer between its nodes.
/// For judging a map's interpolation ([`crate::RotorMap::interpolate`]);
/// `method` is how its periodic solutions are found.
pub fn reference(p: &Params, x: [f64; 4], method: Method) -> Result<[f64; K], MapError> {
    reference_at(p, x, 0.0, Vec3::ZERO, method)
}

/// [`reference`] at lateral cyclic `a1s` (wind axes, rad) and hub rates
/// `rates` (wind axes, rad/s): what the map's whole answer there
/// ([`crate::RotorMap::answer_values`]), its nodes and their
/// sensitivities, stands for.
pub fn reference_at(
    p: &Params,
    x: [f64; 4],
    a1s: f64,
    rates: Vec3,
    method: Method,
) -> Result<[f64; K], MapError> {
    let mut rig = Rig::new(p)?;
    rig.method = method;
    let mut m = Model::new(rig.params.clone());
    m.set_body_mode(BodyMode::Clamped);
    let cold = *m.state();
    let mut pt = Point::at(x);
    pt.a1s = a1s;
    pt.rates = rates;
    rig.node(&mut m, &cold, &pt, Start::Cold, None)
        .map(|n| n.values)
        .map_err(|reason| MapError::BuildDiverged {
            node: 0,
            mu: x[0],
            mu_z: x[1],
            collective_deg: x[2].to_degrees(),
            cyclic_deg: x[3].to_degrees(),
            reason,
        })
}

/// A built slice: its values, how many of its nodes were filled and how
/// many of its solves were marched rather than shot.
#[derive(Clone)]
struct Slice {
    values: Vec<f64>,
    filled: usize,
    marched: usize,
}

/// A node the blade-element rotor could not run: its place in the slice,
/// its (μz, θ0, B1s) indices, where it is and why.
struct Failed {
    local: usize,
    at: (usize, usize, usize),
    pt: Point,
    reason: String,
}

/// One slice of constant μ, walked so that each node starts from a
/// neighbour: μz outermost, then collective and cyclic back and forth.
fn slice(
    rig: &Rig,
    axes: &Axes,
    i: usize,
    done: &AtomicUsize,
    total: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Slice, MapError> {
    let r = axes.resolution();
    let mut m = Model::new(rig.params.clone());
    m.set_body_mode(BodyMode::Clamped);
    let mut from = *m.state();
    let mut start = Start::Cold;
    let mut lin: Option<Linearised> = None;
    let mut out = vec![0.0; r.mu_z * r.collective * r.cyclic * K];
    let mut failed = Vec::new();
    let mut marched = 0;
    for j in 0..r.mu_z {
        for kk in 0..r.collective {
            let k = if j.is_multiple_of(2) {
                kk
            } else {
                r.collective - 1 - kk
            };
            for ll in 0..r.cyclic {
                let l = if (j * r.collective + kk).is_multiple_of(2) {
                    ll
                } else {
                    r.cyclic - 1 - ll
                };
                let pt = Point::at(axes.point(i, j, k, l));
                let n = axes.index(i, j, k, l);
                let local = n - axes.index(i, 0, 0, 0);
                // From the neighbour's periodic state, or else from cold.
                let solved = rig
                    .node(&mut m, &from, &pt, start, lin.as_ref())
                    .or_else(|_| {
                        let cold = *Model::new(rig.params.clone()).state();
                        rig.node(&mut m, &cold, &pt, Start::Cold, None)
                    });
                match solved {
                    Ok(node) => {
                        out[local * K..(local + 1) * K].copy_from_slice(&node.values);
                        from = node.periodic;
                        marched += node.marched;
                        lin = node.lin;
                        start = Start::Neighbour;
                    }
                    Err(reason) => failed.push(Failed {
                        local,
                        at: (j, k, l),
                        pt,
                        reason,
                    }),
                }
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            }
        }
    }
    // A node where the blade-element rotor itself cannot run (far past
    // stall at the corners of the table, where the lag hinge reaches its
    // stop) takes the values of the nearest node on its cyclic line that
    // did run. They are counted in the header.
    let ok = |l: usize, j: usize, k: usize, failed: &[Failed]| {
        let n = axes.index(i, j, k, l) - axes.index(i, 0, 0, 0);
        !failed.iter().any(|f| f.local == n)
    };
    for Failed {
        local,
        at: (j, k, l),
        pt,
        reason,
    } in &failed
    {
        let near = (1..r.cyclic)
            .flat_map(|d| [l.checked_sub(d), Some(l + d)])
            .flatten()
            .find(|&c| c < r.cyclic && ok(c, *j, *k, &failed));
        let Some(c) = near else {
            return Err(MapError::BuildDiverged {
                node: axes.index(i, *j, *k, *l),
                mu: pt.mu,
                mu_z: pt.mu_z,
                collective_deg: pt.collective.to_degrees(),
                cyclic_deg: pt.b1s.to_degrees(),
                reason: format!("{reason}; no node on its cyclic line ran either"),
            });
        };
        let src = axes.index(i, *j, *k, c) - axes.index(i, 0, 0, 0);
        let v: Vec<f64> = out[src * K..(src + 1) * K].to_vec();
        out[local * K..(local + 1) * K].copy_from_slice(&v);
    }
    Ok(Slice {
        values: out,
        filled: failed.len(),
        marched,
    })
}
