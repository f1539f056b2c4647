//! The map in memory and its evaluation: multilinear in the four axes,
//! linear in the sensitivities, harmonic in azimuth.

use crate::grid::{locate, Axes};
use crate::layout::*;
use serde::{Deserialize, Serialize};
use sim_core::rotor_model::{HubLoads, HubQuery, RotorSurrogate};
use sim_core::vec3::Vec3;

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
    /// Revolutions settled and averaged per node.
    pub settle_revs: usize,
    pub average_revs: usize,
    pub axes: Axes,
    /// Names of the values stored per node.
    pub values: Vec<String>,
}

/// Values per node in memory: the K tabulated ones, then the curvature
/// of each averaged quantity along each of the four axes.
pub const KX: usize = K + 4 * NQ;

/// A rotor map: the header and, per node, the K tabulated values followed
/// by the curvatures derived from them.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorMap {
    pub header: Header,
    pub(crate) table: Vec<f64>,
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
        let nodes = data.len() / K;
        let mut table = vec![0.0; nodes * KX];
        for n in 0..nodes {
            table[n * KX..n * KX + K].copy_from_slice(&data[n * K..(n + 1) * K]);
        }
        let mut map = RotorMap {
            header,
            table,
            source: None,
        };
        map.derive_curvatures();
        map
    }

    /// The K tabulated values, node after node (what the file stores).
    pub fn tabulated(&self) -> impl Iterator<Item = f64> + '_ {
        self.table
            .chunks_exact(KX)
            .flat_map(|c| c[..K].iter().copied())
    }

    /// Second differences of each averaged quantity along each axis, at
    /// every node (three-point, non-uniform; an end node takes its
    /// neighbour's). Linear interpolation corrected by them is exact for
    /// quadratics, which is what the stall-curved thrust needs.
    fn derive_curvatures(&mut self) {
        let ax = self.header.axes.clone();
        let n = ax.resolution().as_array();
        let stride = [n[1] * n[2] * n[3], n[2] * n[3], n[3], 1];
        let nodes = n.iter().product::<usize>();
        for node in 0..nodes {
            for d in 0..4 {
                let b = ax.all()[d];
                let i = node / stride[d] % n[d];
                if n[d] < 3 {
                    continue;
                }
                let c = i.clamp(1, n[d] - 2);
                let centre = node - i * stride[d] + c * stride[d];
                let (lo, hi) = (centre - stride[d], centre + stride[d]);
                let (h0, h1) = (b[c] - b[c - 1], b[c + 1] - b[c]);
                for q in 0..NQ {
                    let f = |m: usize| self.table[m * KX + q];
                    let curv =
                        2.0 * ((f(hi) - f(centre)) / h1 - (f(centre) - f(lo)) / h0) / (h0 + h1);
                    self.table[node * KX + K + d * NQ + q] = curv;
                }
            }
        }
    }

    /// The values of node (i, j, k, l) in memory.
    pub fn node(&self, i: usize, j: usize, k: usize, l: usize) -> &[f64] {
        let n = self.header.axes.index(i, j, k, l);
        &self.table[n * KX..(n + 1) * KX]
    }

    /// Size of the table in memory (bytes).
    pub fn data_bytes(&self) -> usize {
        self.table.len() * std::mem::size_of::<f64>()
    }

    /// All K values at a point of the four axes: multilinear, and the
    /// averaged quantities corrected by their interpolated curvature,
    /// f ≈ lerp − t(1 − t) h²/2 · f″ on each axis.
    pub fn interpolate(&self, x: [f64; 4]) -> [f64; K] {
        let ax = &self.header.axes;
        let cells: [(usize, f64); 4] = std::array::from_fn(|d| locate(ax.all()[d], x[d]));
        let mut out = [0.0; KX];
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
            if w == 0.0 {
                continue;
            }
            let v = self.node(ix[0], ix[1], ix[2], ix[3]);
            for (o, &vk) in out.iter_mut().zip(v) {
                *o += w * vk;
            }
        }
        for d in 0..4 {
            let (i, t) = cells[d];
            let b = ax.all()[d];
            let h = b[i + 1] - b[i];
            let c = 0.5 * t * (1.0 - t) * h * h;
            for q in 0..NQ {
                out[q] -= c * out[K + d * NQ + q];
            }
        }
        std::array::from_fn(|k| out[k])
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
            * std::env::var("LAGSCALE")
                .ok()
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(1.0)
    }

    fn loads(&self, q: &HubQuery) -> HubLoads {
        let h = &self.header;
        let v = q.hub_air_velocity;
        let v_xy = (v.x * v.x + v.y * v.y).sqrt();
        // Wind direction in the shaft plane: (c, s) = (cos β, sin β).
        let (c, s) = if v_xy > 1e-9 {
            (v.x / v_xy, v.y / v_xy)
        } else {
            (1.0, 0.0)
        };
        // Shaft → wind axes is a turn by −β.
        let (a_w, b_w) = turn(q.a1s, q.b1s, c, -s);
        let (p_w, q_w) = turn(q.rates.x, q.rates.y, c, -s);
        let x = [
            v_xy / h.tip_speed_ft_s,
            v.z / h.tip_speed_ft_s,
            q.collective,
            b_w,
        ];
        let t = self.interpolate(x);
        let d = [a_w, p_w, q_w, q.rates.z];
        let val: [f64; NQ] = std::array::from_fn(|i| {
            t[i] + (0..4).map(|j| t[SENS + j * NQ + i] * d[j]).sum::<f64>()
        });
        let (sn, cn) = (h.blades as f64 * (q.azimuth - s.atan2(c))).sin_cos();
        let nrev: [f64; NLOADS] =
            std::array::from_fn(|i| t[NREV_COS + i] * cn + t[NREV_SIN + i] * sn);
        let back = |x: f64, y: f64, z: f64| {
            let (a, b) = turn(x, y, c, s);
            Vec3::new(a, b, z)
        };
        let (a1, b1) = turn(val[10], val[11], c, s);
        HubLoads {
            force: back(val[0], val[1], val[2]),
            moment: back(val[3], val[4], val[5]),
            force_nrev: back(nrev[0], nrev[1], nrev[2]),
            moment_nrev: back(nrev[3], nrev[4], nrev[5]),
            thrust: val[6],
            aero_torque: val[7],
            shaft_torque: val[8],
            tpp: [val[9], a1, b1],
            induced_inflow: val[12],
        }
    }
}
