//! Building the map from rotorlab's own blade-element rotor.
//!
//! Each node is a periodic rotor solution with the hub held (the body does
//! not move) at the node's airspeed, collective and cyclic, out of the
//! hub-wind frame's x axis, the rotor governed and the inflow free to reach
//! its momentum equilibrium. Blade weight is left out (the body carries
//! it). From the previous node's periodic state the rotor settles for
//! `SETTLE_REVS`, then `AVERAGE_REVS` are averaged and their N/rev
//! harmonics taken. Sensitivities are central differences, each settled
//! from the node's periodic state. Slices of constant μ are independent
//! (each starts cold), so the map does not depend on how many threads
//! built it.

use crate::error::MapError;
use crate::grid::{Axes, Resolution};
use crate::layout::*;
use crate::map::{Header, RotorMap, WindFrame};
use sim_core::controls::AxisRig;
use sim_core::state::{blade, StateVector, AZIMUTH, RATE, VEL};
use sim_core::vec3::Vec3;
use sim_core::{BodyMode, Drivetrain, Model, Params, Stick};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

pub const SETTLE_REVS: usize = 4;
pub const AVERAGE_REVS: usize = 2;
/// Revolutions from the cold start of each μ slice.
pub const COLD_REVS: usize = 12;
/// Revolutions settled and averaged for each sensitivity.
pub const SENS_SETTLE_REVS: usize = 2;
pub const SENS_AVERAGE_REVS: usize = 1;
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

/// The clamped blade-element rotor the map is built from.
struct Rig {
    params: Params,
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

    /// Settle, then average: the NQ quantities and the N/rev cos and sin
    /// coefficients of the six loads.
    fn solve(
        &self,
        m: &mut Model,
        from: &StateVector,
        pt: &Point,
        settle: usize,
        average: usize,
    ) -> Result<([f64; NQ], [f64; 2 * NLOADS]), String> {
        self.place(m, from, pt);
        let spr = self.params.steps_per_rev;
        let u = Stick::default();
        for rev in 0..settle {
            if rev >= 1 && rev + 1 < settle.max(3) {
                equilibrate_collective_lag(m);
            }
            for _ in 0..spr {
                m.step(&u).map_err(|e| e.to_string())?;
            }
        }
        let n = (average * spr) as f64;
        let nb = self.params.rotor.blades as f64;
        let c_sb = &self.params.rotor.shaft_from_body;
        let (mut mean, mut harm) = ([0.0; NQ], [0.0; 2 * NLOADS]);
        for _ in 0..average * spr {
            m.step(&u).map_err(|e| e.to_string())?;
            let o = m.outputs(&u);
            let f = c_sb.mul_vec(o.hub_force);
            let mm = c_sb.mul_vec(o.hub_moment);
            let v = [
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
            ];
            let (sn, cn) = (nb * m.state().x[AZIMUTH]).sin_cos();
            for k in 0..NQ {
                mean[k] += v[k] / n;
            }
            for k in 0..NLOADS {
                harm[k] += 2.0 * v[k] * cn / n;
                harm[NLOADS + k] += 2.0 * v[k] * sn / n;
            }
        }
        Ok((mean, harm))
    }

    /// All K values of one node, starting from `from`; returns the node's
    /// periodic state for the next node.
    fn node(
        &self,
        m: &mut Model,
        from: &StateVector,
        pt: &Point,
        settle: usize,
    ) -> Result<([f64; K], StateVector), String> {
        let (mean, harm) = self.solve(m, from, pt, settle, AVERAGE_REVS)?;
        let periodic = *m.state();
        let mut out = [0.0; K];
        out[..NQ].copy_from_slice(&mean);
        out[NREV_COS..SENS].copy_from_slice(&harm);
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
        let short = |m: &mut Model, q: &Point| {
            self.solve(m, &periodic, q, SENS_SETTLE_REVS, SENS_AVERAGE_REVS)
                .map(|(mean, _)| mean)
        };
        // The blades answer the hub's accelerations linearly (inertia, and
        // the flapping it drives), so those take one-sided differences from
        // a base solved the same short way.
        let base = short(m, pt)?;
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
            let plus = short(m, &shift(1.0))?;
            let (minus, span) = if j >= FIRST_ACCELERATION {
                (base, *delta)
            } else {
                (short(m, &shift(-1.0))?, 2.0 * delta)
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
        Ok((out, periodic))
    }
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
    let line = trim_line(p, resolution);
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
    let mut filled = 0;
    for (i, s) in slices
        .into_inner()
        .map_err(|_| MapError::Unsupported("a build thread panicked".into()))?
        .into_iter()
        .enumerate()
    {
        let (s, f) = s.ok_or_else(|| MapError::Unsupported(format!("slice {i} was not built")))?;
        debug_assert_eq!(s.len(), per_slice * K);
        data.extend_from_slice(&s);
        filled += f;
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
        average_revs: AVERAGE_REVS,
        filled_nodes: filled,
        axes,
        values: names(),
    };
    Ok(RotorMap::new(header, data))
}

/// The vehicle's level-flight trim line on the map's coordinates (μ, μz,
/// θ0, B1s_w), from the blade-element trims at the airspeeds of the μ
/// nodes, each continued from the last; it ends at the first speed that
/// does not trim. The grid is sheared along it ([`Axes::sheared`]).
pub fn trim_line(p: &Params, r: &Resolution) -> Vec<[f64; 4]> {
    use sim_core::trim::{trim, trimmed_model, TrimCondition, TrimOptions, KT_TO_FPS};
    let tip = p.rotor.nominal_speed * p.rotor.radius;
    let opts = TrimOptions::default();
    let mut prev = None;
    let mut line: Vec<[f64; 4]> = Vec::new();
    for mu in Axes::for_vehicle(p, r).mu {
        let cond = TrimCondition::level(mu * tip / KT_TO_FPS, p.initial.altitude);
        let Ok(t) = trim(p, &cond, prev.as_ref(), &opts) else {
            break;
        };
        if !t.converged {
            break;
        }
        let m = trimmed_model(p, &t);
        let q = sim_core::surrogate::hub_query(m.params(), m.state(), &Stick::default());
        let x = WindFrame::of(&q, tip).x;
        if line.last().is_none_or(|l| x[0] > l[0]) {
            line.push(x);
        }
        prev = Some(t);
    }
    line
}

/// The K values a node at map coordinates `x` (μ, μz, θ0, B1s_w) would
/// hold, solved from cold: what the map should answer between its nodes.
/// For judging a map's interpolation ([`crate::RotorMap::interpolate`]).
pub fn reference(p: &Params, x: [f64; 4]) -> Result<[f64; K], MapError> {
    let rig = Rig::new(p)?;
    let mut m = Model::new(rig.params.clone());
    m.set_body_mode(BodyMode::Clamped);
    let cold = *m.state();
    let pt = Point::at(x);
    rig.node(&mut m, &cold, &pt, COLD_REVS)
        .map(|(v, _)| v)
        .map_err(|reason| MapError::BuildDiverged {
            node: 0,
            mu: x[0],
            mu_z: x[1],
            collective_deg: x[2].to_degrees(),
            cyclic_deg: x[3].to_degrees(),
            reason,
        })
}

/// A built slice's values and how many of its nodes were filled.
type Slice = (Vec<f64>, usize);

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
    let mut settle = COLD_REVS;
    let mut out = vec![0.0; r.mu_z * r.collective * r.cyclic * K];
    let mut failed = Vec::new();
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
                let solved = rig.node(&mut m, &from, &pt, settle).or_else(|_| {
                    let cold = *Model::new(rig.params.clone()).state();
                    rig.node(&mut m, &cold, &pt, COLD_REVS)
                });
                match solved {
                    Ok((v, periodic)) => {
                        out[local * K..(local + 1) * K].copy_from_slice(&v);
                        from = periodic;
                        settle = SETTLE_REVS;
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
    Ok((out, failed.len()))
}
