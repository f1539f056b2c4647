//! The map in memory and its evaluation: multilinear in the four axes,
//! linear in the sensitivities, harmonic in azimuth.

use crate::grid::Axes;
use crate::layout::*;
use serde::{Deserialize, Serialize};
use sim_core::flap_dynamics::{FlapDynamics, FLAP_AXES};
use sim_core::rotor_model::{HubAnswer, HubLoads, HubQuery, RotorSurrogate};
use sim_core::vec3::Vec3;
use sim_core::OffTable;

/// What a map was built from and under which conditions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// The config file as named at build time, and the SHA-256 of its bytes.
    pub config_file: String,
    pub config_sha256: String,
    pub vehicle: String,
    pub rotorlab_version: String,
    /// Altitude (ft) and density (slug/ft³) the map was built at.
    pub altitude_ft: f64,
    pub rho_slug_ft3: f64,
    pub rotor_speed_rad_s: f64,
    pub tip_speed_ft_s: f64,
    pub blades: usize,
    /// γ = ρ a c (R − e)⁴ / I_β and the load lag 16/(γΩ) it gives (s).
    pub lock_number: f64,
    pub load_lag_s: f64,
    /// Revolutions marched from the neighbouring node before the periodic
    /// solution is shot, and averaged where a solve had to march instead
    /// (a shot solve averages its last blade passage).
    pub settle_revs: usize,
    pub march_average_revs: usize,
    /// Nodes where the blade-element rotor could not run (past its lag
    /// stop, deep in stall at the table's corners), filled from the
    /// nearest node on their cyclic line.
    pub filled_nodes: usize,
    /// Solves (node or sensitivity) whose periodic solution did not
    /// converge by shooting and were marched for `MARCH_REVS` instead.
    pub marched_solves: usize,
    pub axes: Axes,
    /// Names of the values stored per node.
    pub values: Vec<String>,
    /// The blade-element rotor's flap dynamics along the level trims
    /// (format 4).
    pub flap: FlapDynamics,
    /// What the build found when it judged the map against the
    /// blade-element rotor (`rotorlab rotor-map build`; absent when built
    /// with `--no-qualify` or by the library alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qualification: Option<crate::qualification::Qualification>,
}

/// The four table axes, for messages: in-plane advance ratio, the hub's
/// own inflow along the shaft, collective and longitudinal cyclic in wind
/// axes.
pub const AXIS_NAMES: [&str; 4] = ["μ", "μz", "θ0", "B1s_w"];

/// The axes a query can lie beyond, in [`OffTable`]'s bit order: the
/// table's four, then the two of its flap dynamics, which hold their edge
/// too ([`FlapDynamics::beyond`]).
pub const OFF_TABLE_AXES: [&str; 6] = [
    AXIS_NAMES[0],
    AXIS_NAMES[1],
    AXIS_NAMES[2],
    AXIS_NAMES[3],
    FLAP_AXES[0],
    FLAP_AXES[1],
];

/// A rotor map: the header and, per node, the K tabulated values.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorMap {
    pub header: Header,
    /// Node after node, each node's values in [`MEMORY_ORDER`], as f32:
    /// half the bytes a lookup reads, and a relative rounding of 6·10⁻⁸,
    /// a thousandth of how closely the build's periodic solutions agree
    /// with a 300-revolution march. Lookups sum them in f64.
    pub(crate) table: Vec<f32>,
    /// Where it was read from, for messages.
    pub(crate) source: Option<String>,
}

/// Turn (x, y) by the angle whose cosine and sine are (c, s).
#[inline]
fn turn(x: f64, y: f64, c: f64, s: f64) -> (f64, f64) {
    (c * x - s * y, s * x + c * y)
}

impl RotorMap {
    /// A map from its header and `nodes × K` tabulated values (which must
    /// match the header's axes; [`crate::file::decode`] checks that).
    pub fn new(header: Header, data: Vec<f64>) -> RotorMap {
        let table = data
            .chunks(K)
            .flat_map(|node| {
                MEMORY_ORDER
                    .iter()
                    .map(|&i| node.get(i).copied().unwrap_or(f64::NAN) as f32)
            })
            .collect();
        RotorMap {
            header,
            table,
            source: None,
        }
    }

    /// A table already in memory order (the file's reader).
    pub(crate) fn from_table(header: Header, table: Vec<f32>) -> RotorMap {
        RotorMap {
            header,
            table,
            source: None,
        }
    }

    /// The K tabulated values, node after node, as stored (what the file
    /// holds).
    pub fn file_values(&self) -> impl Iterator<Item = f32> + '_ {
        self.table
            .chunks(K)
            .flat_map(|node| MEMORY_PLACE.iter().map(|&m| node[m]))
    }

    /// The same, widened.
    pub fn tabulated(&self) -> impl Iterator<Item = f64> + '_ {
        self.file_values().map(f64::from)
    }

    /// The K values of node (i, j, k, l), in file order.
    pub fn node(&self, i: usize, j: usize, k: usize, l: usize) -> [f64; K] {
        let n = self.header.axes.index(i, j, k, l);
        let node = &self.table[n * K..(n + 1) * K];
        std::array::from_fn(|i| f64::from(node[MEMORY_PLACE[i]]))
    }

    /// Size of the table in memory (bytes).
    pub fn data_bytes(&self) -> usize {
        self.table.len() * std::mem::size_of::<f32>()
    }

    /// All K values at a point of the four axes, multilinear. (A
    /// curvature correction, exact for quadratics, helped the plain grid
    /// near stall; on the sheared grid it made the trims worse, 4 % of
    /// longitudinal stick at 10 kt against 0.06 % without, and cost a
    /// third more values per lookup, so it went.)
    pub fn interpolate(&self, x: [f64; 4]) -> [f64; K] {
        let sums = self.interpolate_cells(&self.header.axes.locate(x), Needed::All);
        std::array::from_fn(|i| sums.at(i))
    }

    /// The values at a located point, in memory order; the output-only
    /// values are left zero unless `needed` is `All`.
    fn interpolate_cells(&self, cells: &[(usize, f64); 4], needed: Needed) -> Sums {
        let n = match needed {
            Needed::All => K,
            Needed::Dynamics => N_DYNAMIC,
        };
        let mut sums = Sums([0.0; K]);
        self.accumulate(cells, 0..n, &mut sums.0);
        sums
    }

    /// Multilinear sum of values `range` of the 16 corners into `out`.
    fn accumulate(
        &self,
        cells: &[(usize, f64); 4],
        range: std::ops::Range<usize>,
        out: &mut [f64],
    ) {
        let mut weights = [0.0; 16];
        let mut starts = [0usize; 16];
        for corner in 0..16 {
            let mut w = 1.0;
            let mut ix = [0usize; 4];
            for d in 0..4 {
                let (i, t) = cells[d];
                if corner >> d & 1 == 1 {
                    ix[d] = i + 1;
                    w *= t;
                } else {
                    ix[d] = i;
                    w *= 1.0 - t;
                }
            }
            weights[corner] = w;
            starts[corner] = self.header.axes.index(ix[0], ix[1], ix[2], ix[3]) * K + range.start;
        }
        let out = &mut out[range.clone()];
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            unsafe { weighted_sum_avx2(&self.table, &starts, &weights, out) };
            return;
        }
        weighted_sum(&self.table, &starts, &weights, out);
    }

    /// Where a query sits on the map's axes (μ, μz, θ0, B1s_w).
    pub fn coordinates(&self, q: &HubQuery) -> [f64; 4] {
        WindFrame::of(q, self.header.tip_speed_ft_s).x
    }

    /// Where a query sits on the axes, and its wind-axis frame.
    fn frame(&self, q: &HubQuery) -> Frame {
        let w = WindFrame::of(q, self.header.tip_speed_ft_s);
        Frame {
            cells: self.header.axes.locate(w.x),
            w,
        }
    }
}

/// Interpolated values in memory order ([`MEMORY_ORDER`]), read by file
/// index: no second copy to put them back in file order.
struct Sums([f64; K]);

impl Sums {
    /// Value `i` in file order.
    #[inline(always)]
    fn at(&self, i: usize) -> f64 {
        self.0[MEMORY_PLACE[i]]
    }
}

/// Which values a lookup sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Needed {
    All,
    /// Only those the equations of motion read ([`output_only`]).
    Dynamics,
}

/// The wind frame's direction (cos β, sin β) where the hub has no
/// in-plane airspeed to give it one: that of forward flight, in which the
/// hub moves along shaft −x (shaft x points aft). Every direction is the
/// same to an axisymmetric rotor at μ = 0, but the grid's shear is not:
/// the hover trim goes on the trim line in this frame, so that its
/// longitudinal cyclic in wind axes joins the forward-flight trims'
/// (+4.96° at hover, +4.78° at the next μ node for PSH) instead of
/// flipping sign across the first μ cell (−4.96°, format 6 and before).
pub const FORWARD: (f64, f64) = (-1.0, 0.0);

/// A query in the hub-wind frame: the shaft axes turned about the shaft
/// until the hub's in-plane airspeed lies along +x ([`FORWARD`] where it
/// has none).
#[derive(Debug, Clone, Copy)]
pub struct WindFrame {
    /// cos β, sin β of the wind's direction in the shaft plane.
    pub c: f64,
    pub s: f64,
    /// Lateral cyclic in wind axes (a sensitivity, not an axis).
    pub a_w: f64,
    /// (μ, μz, θ0, B1s_w): the map's coordinates.
    pub x: [f64; 4],
}

impl WindFrame {
    pub fn of(q: &HubQuery, tip_speed: f64) -> WindFrame {
        let v = q.hub_air_velocity;
        let v_xy = (v.x * v.x + v.y * v.y).sqrt();
        let (c, s) = if v_xy > 1e-9 {
            (v.x / v_xy, v.y / v_xy)
        } else {
            FORWARD
        };
        // Shaft → wind axes is a turn by −β.
        let (a_w, b_w) = turn(q.a1s, q.b1s, c, -s);
        WindFrame {
            c,
            s,
            a_w,
            x: [v_xy / tip_speed, v.z / tip_speed, q.collective, b_w],
        }
    }

    /// Hub rates (shaft axes, rad/s) in wind axes.
    pub fn rates(&self, w: Vec3) -> Vec3 {
        let (p_w, q_w) = turn(w.x, w.y, self.c, -self.s);
        Vec3::new(p_w, q_w, w.z)
    }
}

/// out += Σ_c w_c · table[start_c ..]. Each value's sum runs over the
/// corners in order, each term a fused multiply-add (one rounding, the
/// same in hardware and in software), so the result does not depend on how
/// many values are summed at once or on the CPU: the AVX2 build gives
/// bit-identical answers. The values go in blocks whose partial sums stay
/// in registers while the corners stream past; a block of 32 is eight
/// independent chains of additions, enough to keep the adder busy (a
/// corner at a time would load and store `out` sixteen times, one value at
/// a time wait on each addition).
#[inline(always)]
fn weighted_sum(table: &[f32], starts: &[usize; 16], weights: &[f64; 16], out: &mut [f64]) {
    // The corners that count (a cell's face has weight 0 on the far side).
    let mut live = [(0usize, 0.0f64); 16];
    let mut m = 0;
    for (&s, &w) in starts.iter().zip(weights) {
        if w != 0.0 {
            live[m] = (s, w);
            m += 1;
        }
    }
    let live = &live[..m];
    let mut i = 0;
    i = blocks::<32>(table, live, out, i);
    i = blocks::<8>(table, live, out, i);
    blocks::<1>(table, live, out, i);
}

/// [`weighted_sum`] over whole blocks of `B` values from value `i` on;
/// returns where they end.
#[inline(always)]
fn blocks<const B: usize>(
    table: &[f32],
    live: &[(usize, f64)],
    out: &mut [f64],
    mut i: usize,
) -> usize {
    while i + B <= out.len() {
        let mut acc = [0.0; B];
        acc.copy_from_slice(&out[i..i + B]);
        for &(s, w) in live {
            let v = &table[s + i..s + i + B];
            for k in 0..B {
                acc[k] = w.mul_add(f64::from(v[k]), acc[k]);
            }
        }
        out[i..i + B].copy_from_slice(&acc);
        i += B;
    }
    i
}

/// [`weighted_sum`] compiled for AVX2 and FMA (four values per
/// instruction).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn weighted_sum_avx2(table: &[f32], starts: &[usize; 16], weights: &[f64; 16], out: &mut [f64]) {
    weighted_sum(table, starts, weights, out)
}

/// A query in the map's terms.
struct Frame {
    w: WindFrame,
    cells: [(usize, f64); 4],
}

impl Frame {
    /// Wind-axis vector back to shaft axes.
    fn back(&self, x: f64, y: f64, z: f64) -> Vec3 {
        let (a, b) = turn(x, y, self.w.c, self.w.s);
        Vec3::new(a, b, z)
    }
    /// Hub loads (no N/rev part) from NQ values in wind axes.
    fn loads(&self, v: &[f64; NQ]) -> HubLoads {
        let (a1, b1) = turn(v[10], v[11], self.w.c, self.w.s);
        HubLoads {
            force: self.back(v[0], v[1], v[2]),
            moment: self.back(v[3], v[4], v[5]),
            thrust: v[6],
            aero_torque: v[7],
            shaft_torque: v[8],
            tpp: [v[9], a1, b1],
            induced_inflow: v[12],
            ..HubLoads::default()
        }
    }
    /// cos and sin of N times the blade azimuth from the wind: the blade's
    /// azimuth turned back by the wind's direction, raised to the N-th
    /// power as a unit complex number (no angle, so no arctangent).
    fn nrev(&self, blades: usize, azimuth: f64) -> (f64, f64) {
        let (sp, cp) = azimuth.sin_cos();
        let (c, s) = (cp * self.w.c + sp * self.w.s, sp * self.w.c - cp * self.w.s);
        let (mut cn, mut sn) = (1.0, 0.0);
        for _ in 0..blades {
            (cn, sn) = (cn * c - sn * s, cn * s + sn * c);
        }
        (cn, sn)
    }
}

impl RotorSurrogate for RotorMap {
    fn describe(&self) -> String {
        let r = self.header.axes.resolution();
        format!(
            "rotor map {}({}×{}×{}×{} nodes in μ, μz, θ0, B1s; built from {} sha256 {})",
            self.source
                .as_ref()
                .map(|s| format!("{s} "))
                .unwrap_or_default(),
            r.mu,
            r.mu_z,
            r.collective,
            r.cyclic,
            self.header.config_file,
            &self.header.config_sha256[..12.min(self.header.config_sha256.len())]
        )
    }

    fn load_lag(&self) -> f64 {
        self.header.load_lag_s
    }

    fn flap(&self) -> Option<&FlapDynamics> {
        (!self.header.flap.points().is_empty()).then_some(&self.header.flap)
    }

    fn off_table(&self, q: &HubQuery) -> OffTable {
        let x = self.coordinates(q);
        let flap = self.header.flap.beyond(x[0], x[1]);
        self.header
            .axes
            .off_table(x)
            .union(flap.after(AXIS_NAMES.len() as u32))
    }

    fn off_table_steady(&self, q: &HubQuery) -> OffTable {
        self.header.axes.off_table(self.coordinates(q))
    }

    fn table_axes(&self) -> &[&'static str] {
        &OFF_TABLE_AXES
    }

    fn level_trim_note(&self, airspeed_kt: f64) -> Option<String> {
        self.header
            .qualification
            .as_ref()?
            .level_trim_note(airspeed_kt)
    }

    fn response_note(&self, input: &str, airspeed_kt: f64, amplitude_in: f64) -> Option<String> {
        self.header
            .qualification
            .as_ref()?
            .response_note(input, airspeed_kt, amplitude_in)
    }

    fn answer(&self, q: &HubQuery) -> HubAnswer {
        self.answer_with(q, Needed::All)
    }

    fn answer_dynamics(&self, q: &HubQuery) -> HubAnswer {
        self.answer_with(q, Needed::Dynamics)
    }
}

impl RotorMap {
    /// The answer to `q` in the table's own terms: the NQ averaged
    /// quantities in wind axes, unaccelerated (what a node solved at `q`'s
    /// coordinates, lateral cyclic and rates would hold;
    /// [`crate::build::reference_at`]).
    pub fn answer_values(&self, q: &HubQuery) -> [f64; NQ] {
        let f = self.frame(q);
        let t = self.interpolate_cells(&f.cells, Needed::All);
        Self::values(&f, &t, q)
    }

    /// The averaged quantities at `q` (wind axes): the interpolated values
    /// and their sensitivities to the lateral cyclic and the rates.
    fn values(f: &Frame, t: &Sums, q: &HubQuery) -> [f64; NQ] {
        let Vec3 {
            x: p_w,
            y: q_w,
            z: r,
        } = f.w.rates(q.rates);
        // The motion's sensitivities, in wind axes.
        let d = [f.w.a_w, p_w, q_w, r];
        // The in-plane rates together (format 8).
        let pq = p_w * q_w;
        std::array::from_fn(|i| {
            t.at(i)
                + (0..d.len())
                    .map(|j| t.at(SENS + j * NQ + i) * d[j])
                    .sum::<f64>()
                + t.at(SENS + PQ * NQ + i) * pq
        })
    }

    /// The answer to `q` from the `needed` values.
    fn answer_with(&self, q: &HubQuery, needed: Needed) -> HubAnswer {
        let f = self.frame(q);
        let t = self.interpolate_cells(&f.cells, needed);
        let (c, s) = (f.w.c, f.w.s);
        let val = Self::values(&f, &t, q);
        let (cn, sn) = f.nrev(self.header.blades, q.azimuth);
        let nrev: [f64; NLOADS] =
            std::array::from_fn(|i| t.at(NREV_COS + i) * cn + t.at(NREV_SIN + i) * sn);
        let mut unaccelerated = f.loads(&val);
        unaccelerated.force_nrev = f.back(nrev[0], nrev[1], nrev[2]);
        unaccelerated.moment_nrev = f.back(nrev[3], nrev[4], nrev[5]);
        // The acceleration sensitivities are tabulated in wind axes: turned
        // to shaft axes, a unit ω̇x is (c, −s) in (ṗ_w, q̇_w) and a unit ω̇y
        // (s, c); the same for the hub's in-plane acceleration.
        let sens = |j: usize| -> [f64; NQ] { std::array::from_fn(|i| t.at(SENS + j * NQ + i)) };
        let (pd, qd, rd) = (sens(4), sens(5), sens(6));
        let (ax, ay, az) = (sens(7), sens(8), sens(9));
        let mix = |a: f64, b: f64, x: &[f64; NQ], y: &[f64; NQ]| -> [f64; NQ] {
            std::array::from_fn(|i| a * x[i] + b * y[i])
        };
        let per_acceleration = [
            f.loads(&mix(c, -s, &ax, &ay)),
            f.loads(&mix(s, c, &ax, &ay)),
            f.loads(&az),
            f.loads(&mix(c, -s, &pd, &qd)),
            f.loads(&mix(s, c, &pd, &qd)),
            f.loads(&rd),
        ];
        HubAnswer {
            unaccelerated,
            per_acceleration,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Axes;

    /// A map whose every value is the same function of the four axes.
    fn synthetic(f: impl Fn([f64; 4]) -> f64) -> RotorMap {
        synthetic_by_value(|x, _| f(x))
    }

    /// A map whose value `i` is `f(x, i)`.
    fn synthetic_by_value(f: impl Fn([f64; 4], usize) -> f64) -> RotorMap {
        let axes = Axes {
            mu: vec![0.0, 0.05, 0.15, 0.3, 0.4],
            mu_z: vec![-0.05, 0.0, 0.02, 0.1],
            collective: vec![0.0, 0.1, 0.15, 0.3],
            cyclic: vec![-0.3, -0.1, 0.0, 0.05, 0.3],
            shear: Vec::new(),
        };
        let r = axes.resolution();
        let mut data = Vec::new();
        for i in 0..r.mu {
            for j in 0..r.mu_z {
                for k in 0..r.collective {
                    for l in 0..r.cyclic {
                        let x = [axes.mu[i], axes.mu_z[j], axes.collective[k], axes.cyclic[l]];
                        data.extend((0..K).map(|i| f(x, i)));
                    }
                }
            }
        }
        let header = Header {
            config_file: String::new(),
            config_sha256: String::new(),
            vehicle: String::new(),
            rotorlab_version: String::new(),
            altitude_ft: 0.0,
            rho_slug_ft3: 0.002377,
            rotor_speed_rad_s: 20.0,
            tip_speed_ft_s: 600.0,
            blades: 4,
            lock_number: 8.0,
            load_lag_s: 0.1,
            settle_revs: 0,
            march_average_revs: 0,
            filled_nodes: 0,
            marched_solves: 0,
            axes,
            values: names(),
            flap: FlapDynamics::default(),
            qualification: None,
        };
        RotorMap::new(header, data)
    }

    #[test]
    fn lookup_is_exact_for_multilinear_functions() {
        let f = |x: [f64; 4]| {
            1.0 + 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[2] * x[3] + 4.0 * x[0] * x[1] * x[3]
        };
        let m = synthetic(f);
        for k in 0..200 {
            let u = |s: f64| (k as f64 * s).sin() * 0.5 + 0.5;
            let x = [
                0.4 * u(1.3),
                -0.05 + 0.15 * u(2.1),
                0.3 * u(0.7),
                -0.3 + 0.6 * u(3.3),
            ];
            let v = m.interpolate(x);
            // Exact but for the nodes' rounding to f32 (|f| < 3 here).
            assert!((v[0] - f(x)).abs() < 1e-6, "{x:?}: {} vs {}", v[0], f(x));
        }
    }

    #[test]
    fn the_dynamics_answer_is_the_full_answer_less_the_output_only_values() {
        let m = synthetic_by_value(|x, i| {
            (1.0 + i as f64 * 0.37).sin() * (1.0 + x[0] - 2.0 * x[1] + x[2] * x[3])
        });
        let q = HubQuery {
            hub_air_velocity: Vec3::new(-100.0, 20.0, 5.0),
            rates: Vec3::new(0.1, -0.2, 0.05),
            collective: 0.12,
            a1s: 0.02,
            b1s: -0.03,
            azimuth: 1.1,
            ..HubQuery::default()
        };
        let (all, dynamics) = (m.answer(&q), m.answer_dynamics(&q));
        let read = |l: &HubLoads| {
            (
                l.force,
                l.moment,
                l.force_nrev,
                l.moment_nrev,
                l.tpp,
                l.induced_inflow,
            )
        };
        let only = |l: &HubLoads| [l.thrust, l.aero_torque, l.shaft_torque];
        for (a, d) in std::iter::once((&all.unaccelerated, &dynamics.unaccelerated))
            .chain(all.per_acceleration.iter().zip(&dynamics.per_acceleration))
        {
            assert_eq!(read(a), read(d));
            assert_eq!(only(d), [0.0; 3]);
        }
        assert!(only(&all.unaccelerated).iter().all(|v| *v != 0.0));
    }

    #[test]
    fn nrev_phase_is_n_times_the_azimuth_from_the_wind() {
        for (k, beta) in [0.0f64, 0.7, -2.5, 3.1].into_iter().enumerate() {
            let q = HubQuery {
                hub_air_velocity: Vec3::new(150.0 * beta.cos(), 150.0 * beta.sin(), -3.0),
                ..HubQuery::default()
            };
            let f = Frame {
                w: WindFrame::of(&q, 650.0),
                cells: [(0, 0.0); 4],
            };
            let psi = 0.3 + k as f64;
            let (c, s) = f.nrev(4, psi);
            let (s0, c0) = (4.0 * (psi - beta)).sin_cos();
            assert!(
                (c - c0).abs() < 1e-14 && (s - s0).abs() < 1e-14,
                "{beta}: {c} {s} vs {c0} {s0}"
            );
        }
    }

    #[test]
    fn the_file_order_survives_the_memory_order() {
        let m = synthetic_by_value(|x, i| i as f64 + x[0]);
        let node = m.node(1, 2, 3, 4);
        let expected = |i: usize| f64::from((i as f64 + m.header.axes.mu[1]) as f32);
        assert!((0..K).all(|i| node[i] == expected(i)));
        let again = RotorMap::new(m.header.clone(), m.tabulated().collect());
        assert_eq!(again, m);
    }

    #[test]
    fn lookup_clamps_outside_the_table() {
        let m = synthetic(|x| x[0] + x[1] + x[2] + x[3]);
        let edge = m.interpolate([0.4, 0.1, 0.3, 0.3])[0];
        assert_eq!(m.interpolate([9.0, 9.0, 9.0, 9.0])[0], edge);
    }

    #[test]
    fn off_table_names_the_axes_a_lookup_clamps() {
        let mut m = synthetic(|x| x[0]);
        let axes = &m.header.axes;
        assert_eq!(axes.off_table([0.2, 0.0, 0.1, 0.0]), OffTable::INSIDE);
        // The ends themselves are inside.
        assert!(!axes.off_table([0.4, -0.05, 0.3, -0.3]).any());
        let o = axes.off_table([0.45, -0.06, 0.1, 0.31]);
        assert_eq!((o.below, o.above), (0b0010, 0b1001));
        // On a sheared grid each μ's range moves with the shear: μz 0.11
        // is beyond the plain axis but inside where the shear lifts it.
        m.header.axes.shear = vec![
            [0.0; 3],
            [0.0; 3],
            [0.0; 3],
            [0.05, 0.0, 0.0],
            [0.05, 0.0, 0.0],
        ];
        assert!(!m.header.axes.off_table([0.35, 0.11, 0.1, 0.0]).any());
        assert_eq!(m.header.axes.off_table([0.0, 0.11, 0.1, 0.0]).above, 0b0010);
    }

    /// Format 8: the mixed rate sensitivity adds d²V/dp_w dq_w · p_w q_w,
    /// with the rates turned into the wind frame (here the wind along the
    /// shaft frame's y: x_w = y and y_w = −x, so p_w = q and q_w = −p).
    #[test]
    fn the_mixed_rate_term_is_the_product_of_the_wind_axis_rates() {
        let (roll, k) = (3, 1000.0);
        let m = synthetic_by_value(|_, i| if i == SENS + PQ * NQ + roll { k } else { 0.0 });
        let at = |p: f64, q: f64| {
            m.answer(&HubQuery {
                hub_air_velocity: Vec3::new(0.0, 150.0, -3.0),
                rates: Vec3::new(p, q, 0.0),
                ..HubQuery::default()
            })
            .unaccelerated
        };
        // One rate alone: no product.
        assert_eq!(at(0.1, 0.0).moment, Vec3::ZERO);
        assert_eq!(at(0.0, -0.2).moment, Vec3::ZERO);
        // p_w q_w = (−0.2)(−0.1) = 0.02: a roll moment of 20 ft·lb about
        // x_w, which is +y in shaft axes.
        let l = at(0.1, -0.2);
        assert!((l.moment.y - 20.0).abs() < 1e-9, "{:?}", l.moment);
        assert!(l.moment.x.abs() < 1e-9 && l.force == Vec3::ZERO);
    }
}
