//! The map's four table axes and how many nodes each gets.
//!
//! Axes (hub-wind frame, see docs/ROTOR_MAP.md): in-plane advance ratio μ,
//! the inflow from the hub's own motion along the shaft μ_z, collective θ0
//! and longitudinal cyclic in wind axes B1s_w. Breakpoints are denser near
//! hover in μ, where the induced inflow changes fastest.

use crate::error::MapError;
use serde::{Deserialize, Serialize};
use sim_core::{OffTable, Params};

/// Nodes per axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Resolution {
    pub mu: usize,
    pub mu_z: usize,
    pub collective: usize,
    pub cyclic: usize,
}

impl Default for Resolution {
    /// 17 × 14 × 16 × 17 = 64,736 nodes (docs/PERFORMANCE.md gives the
    /// build time, docs/ROTOR_MAP.md the accuracy and the other grids
    /// tried). On the sheared grid the trims lie on node lines in μz, θ0
    /// and B1s; what is left is the μ spacing along the trim line, where
    /// the stall grows between 100 and 130 kt (11 μ nodes left ∂M/∂q 21 %
    /// off at 115 kt, 13 leave every value within 10 %). With the trim
    /// line running to the top level speed, 13 μ nodes keep the trims
    /// inside the bands to 120 kt (+3.8 % torque at 122.5 kt), 17 to
    /// 127.5 kt (+0.5 % at worst).
    fn default() -> Self {
        Resolution {
            mu: 17,
            mu_z: 14,
            collective: 16,
            cyclic: 17,
        }
    }
}

impl Resolution {
    pub fn nodes(&self) -> usize {
        self.mu * self.mu_z * self.collective * self.cyclic
    }
    pub fn as_array(&self) -> [usize; 4] {
        [self.mu, self.mu_z, self.collective, self.cyclic]
    }
}

impl std::fmt::Display for Resolution {
    /// The `--resolution` form: `Nμ,Nμz,Nθ0,NB1s`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{},{},{},{}",
            self.mu, self.mu_z, self.collective, self.cyclic
        )
    }
}

impl std::str::FromStr for Resolution {
    type Err = MapError;
    /// `N` (every axis) or `Nμ,Nμz,Nθ0,NB1s`; at least 2 and at most 64
    /// per axis.
    fn from_str(s: &str) -> Result<Resolution, MapError> {
        let bad = |why: String| MapError::Resolution {
            given: s.to_string(),
            why,
        };
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        let n: Vec<usize> = parts
            .iter()
            .map(|p| {
                p.parse::<usize>()
                    .map_err(|_| bad(format!("`{p}` is not a whole number")))
            })
            .collect::<Result<_, _>>()?;
        let n = match n.len() {
            1 => vec![n[0]; 4],
            4 => n,
            k => return Err(bad(format!("expected 1 or 4 numbers, found {k}"))),
        };
        if let Some(v) = n.iter().find(|&&v| !(2..=64).contains(&v)) {
            return Err(bad(format!(
                "{v} nodes on an axis: each axis needs 2 to 64"
            )));
        }
        Ok(Resolution {
            mu: n[0],
            mu_z: n[1],
            collective: n[2],
            cyclic: n[3],
        })
    }
}

/// Highest advance ratio tabulated (about 150 kt at sea level for PSH).
pub const MU_MAX: f64 = 0.40;
/// μ nodes go as (k/(n−1))^power: a little denser near hover, where the
/// induced inflow falls fastest, without starving the stall region.
pub const MU_POWER: f64 = 1.5;
/// Range of μ_z, the hub's own velocity along the shaft over tip speed:
/// level flight from hover to 150 kt spans 0 to 0.05 for PSH, and climbs,
/// descents and manoeuvres add about ±0.05.
pub const MU_Z_RANGE: (f64, f64) = (-0.06, 0.10);
/// Stretch of the μ_z axis of a sheared grid about the trim line: the
/// retreating blade's stall margin near the high-speed trims is a few
/// degrees of inflow angle, about 0.02 in μ_z, so the nodes cluster there.
pub const MU_Z_STRETCH: f64 = 2.5;
/// Stretch of the cyclic axis: nodes are sinh-spaced about zero, about
/// 2.3 times denser near zero than uniform spacing, because trimmed
/// forward flight uses only the middle of the range (|B1s_w| < 10°) while
/// the ends are reached only at low speed, where the rotor is nearly linear
/// in cyclic.
pub const CYCLIC_STRETCH: f64 = 2.5;
/// Collective nodes are spaced finer toward the top of the travel, where
/// the whole flight envelope sits (PSH trims between 78 % and 93 % of
/// travel) and where high-speed trims meet the retreating-blade stall
/// boundary: the spacing at the top is this fraction of a uniform grid's,
/// rising linearly to 2 − this at the bottom.
pub const COLLECTIVE_TOP_SPACING: f64 = 0.35;

/// Breakpoints of each axis, and the shear that makes the grid follow
/// the vehicle's trim.
///
/// Node (i, j, k, l) sits at μ_i and at (μz_j, θ0_k, B1s_l) plus
/// `shear[i]`: the level-flight trim's (μz, θ0, B1s_w) at μ_i, less a
/// reference. Moving along μ at fixed (j, k, l) therefore follows the trim
/// line rather than a fixed collective and cyclic, which at high speed
/// would run into retreating-blade stall between two nodes (see
/// docs/ROTOR_MAP.md, "Grid"). No shear (an empty list) is a plain grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axes {
    pub mu: Vec<f64>,
    pub mu_z: Vec<f64>,
    /// rad
    pub collective: Vec<f64>,
    /// rad
    pub cyclic: Vec<f64>,
    /// Per μ node: the shift of μz, θ0 (rad) and B1s_w (rad).
    #[serde(default)]
    pub shear: Vec<[f64; 3]>,
}

impl Axes {
    /// The axes for vehicle `p`: μ and μ_z over fixed ranges, collective
    /// over the rigging's travel, and cyclic over ± the largest cyclic
    /// magnitude the rigging allows (any direction can be the wind's).
    pub fn for_vehicle(p: &Params, r: &Resolution) -> Axes {
        let rig = &p.rigging;
        let lin = |a: f64, b: f64, n: usize| -> Vec<f64> {
            (0..n)
                .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
                .collect()
        };
        let a_max = rig.lat.lower.abs().max(rig.lat.upper.abs());
        let b_max = rig.lon.lower.abs().max(rig.lon.upper.abs());
        let c = (a_max * a_max + b_max * b_max).sqrt();
        Axes {
            mu: (0..r.mu)
                .map(|k| MU_MAX * (k as f64 / (r.mu - 1) as f64).powf(MU_POWER))
                .collect(),
            mu_z: lin(MU_Z_RANGE.0, MU_Z_RANGE.1, r.mu_z),
            collective: (0..r.collective)
                .map(|k| {
                    let s = k as f64 / (r.collective - 1) as f64;
                    let a = COLLECTIVE_TOP_SPACING;
                    let g = a * s + (1.0 - a) * s * (2.0 - s);
                    rig.col.lower + (rig.col.upper - rig.col.lower) * g
                })
                .collect(),
            cyclic: (0..r.cyclic)
                .map(|k| {
                    let s = -1.0 + 2.0 * k as f64 / (r.cyclic - 1) as f64;
                    c * (CYCLIC_STRETCH * s).sinh() / CYCLIC_STRETCH.sinh()
                })
                .collect(),
            shear: Vec::new(),
        }
    }

    /// The axes for vehicle `p` sheared to follow `trim`: the level-flight
    /// trim's (μ, μz, θ0, B1s_w) at a run of airspeeds, μ increasing. Each
    /// μ node's shift is the trim interpolated at its μ (held beyond the
    /// last trim) less the reference (μz 0, the highest trim collective,
    /// B1s_w 0), so every trim sits on the same (μz, θ0, B1s) offsets. The
    /// other axes are widened by the shifts' spread, so that at every μ they
    /// still cover the plain grid's ranges, and clustered about the trim.
    pub fn sheared(p: &Params, r: &Resolution, trim: &[[f64; 4]]) -> Axes {
        let plain = Axes::for_vehicle(p, r);
        if trim.is_empty() {
            return plain;
        }
        let at = |mu: f64, d: usize| -> f64 {
            let n = trim.len();
            let i = trim.partition_point(|t| t[0] <= mu);
            if i == 0 {
                trim[0][d]
            } else if i >= n {
                trim[n - 1][d]
            } else {
                let (a, b) = (trim[i - 1], trim[i]);
                let w = if b[0] > a[0] {
                    (mu - a[0]) / (b[0] - a[0])
                } else {
                    0.0
                };
                a[d] + w * (b[d] - a[d])
            }
        };
        let reference = [
            0.0,
            trim.iter().map(|t| t[2]).fold(f64::NEG_INFINITY, f64::max),
            0.0,
        ];
        let shear: Vec<[f64; 3]> = plain
            .mu
            .iter()
            .map(|&mu| std::array::from_fn(|d| at(mu, d + 1) - reference[d]))
            .collect();
        let spread = |d: usize| {
            let v = shear.iter().map(|s| s[d]);
            (
                v.clone().fold(f64::INFINITY, f64::min),
                v.fold(f64::NEG_INFINITY, f64::max),
            )
        };
        let widen = |a: &[f64], d: usize| {
            let (lo, hi) = spread(d);
            (a[0] - hi, a[a.len() - 1] - lo)
        };
        let (zl, zh) = widen(&plain.mu_z, 0);
        let (cl, ch) = widen(&plain.collective, 1);
        let (bl, bh) = widen(&plain.cyclic, 2);
        Axes {
            mu_z: clustered(zl, 0.0, zh, r.mu_z, MU_Z_STRETCH),
            collective: clustered(cl, reference[1], ch, r.collective, CYCLIC_STRETCH),
            cyclic: clustered(bl, 0.0, bh, r.cyclic, CYCLIC_STRETCH),
            mu: plain.mu,
            shear,
        }
    }

    /// Where node (i, j, k, l) is: (μ, μz, θ0, B1s_w).
    pub fn point(&self, i: usize, j: usize, k: usize, l: usize) -> [f64; 4] {
        let s = self.shear_at_node(i);
        [
            self.mu[i],
            self.mu_z[j] + s[0],
            self.collective[k] + s[1],
            self.cyclic[l] + s[2],
        ]
    }

    fn shear_at_node(&self, i: usize) -> [f64; 3] {
        self.shear.get(i).copied().unwrap_or([0.0; 3])
    }

    /// Cell and fraction on each axis of the point `x` = (μ, μz, θ0,
    /// B1s_w): μ first, then the others less the shear interpolated there
    /// (so a point on the trim line lies at the same offsets at every μ).
    #[inline]
    pub fn locate(&self, x: [f64; 4]) -> [(usize, f64); 4] {
        let (m, v) = self.offsets(x);
        [
            m,
            locate(&self.mu_z, v[1]),
            locate(&self.collective, v[2]),
            locate(&self.cyclic, v[3]),
        ]
    }

    /// The axes the point `x` lies beyond (where [`Axes::locate`] clamps):
    /// bit d for axis d in (μ, μz, θ0, B1s_w).
    pub fn off_table(&self, x: [f64; 4]) -> OffTable {
        let (_, v) = self.offsets(x);
        let mut o = OffTable::INSIDE;
        for (d, (a, v)) in self.all().into_iter().zip(v).enumerate() {
            if v < a[0] {
                o.below |= 1 << d;
            }
            if v > a[a.len() - 1] {
                o.above |= 1 << d;
            }
        }
        o
    }

    /// The μ cell of `x`, and `x` on the unsheared axes: μ itself, the
    /// others less the shear interpolated at that cell (clamped at the
    /// ends of μ).
    #[inline]
    fn offsets(&self, x: [f64; 4]) -> ((usize, f64), [f64; 4]) {
        let m = locate(&self.mu, x[0]);
        let (a, b) = (self.shear_at_node(m.0), self.shear_at_node(m.0 + 1));
        let s = |d: usize| a[d] + m.1 * (b[d] - a[d]);
        (m, [x[0], x[1] - s(0), x[2] - s(1), x[3] - s(2)])
    }

    pub fn all(&self) -> [&[f64]; 4] {
        [&self.mu, &self.mu_z, &self.collective, &self.cyclic]
    }

    pub fn resolution(&self) -> Resolution {
        Resolution {
            mu: self.mu.len(),
            mu_z: self.mu_z.len(),
            collective: self.collective.len(),
            cyclic: self.cyclic.len(),
        }
    }

    /// Flat index of node (i, j, k, l).
    #[inline]
    pub fn index(&self, i: usize, j: usize, k: usize, l: usize) -> usize {
        ((i * self.mu_z.len() + j) * self.collective.len() + k) * self.cyclic.len() + l
    }

    /// Each axis's breakpoints must be finite and increase strictly.
    pub fn check(&self) -> Result<(), String> {
        for (name, a) in ["mu", "mu_z", "collective", "cyclic"]
            .iter()
            .zip(self.all())
        {
            if a.len() < 2 {
                return Err(format!("axis `{name}` has {} breakpoints", a.len()));
            }
            if a.iter().any(|v| !v.is_finite()) || a.windows(2).any(|w| !(w[1] > w[0])) {
                return Err(format!("axis `{name}` does not increase strictly"));
            }
        }
        if !self.shear.is_empty() && self.shear.len() != self.mu.len() {
            return Err(format!(
                "shear has {} rows for {} μ breakpoints",
                self.shear.len(),
                self.mu.len()
            ));
        }
        if self.shear.iter().flatten().any(|v| !v.is_finite()) {
            return Err("shear is not finite".into());
        }
        Ok(())
    }
}

/// `n` breakpoints from `lo` to `hi`, sinh-clustered about `centre` (which
/// is a breakpoint when inside): each side gets nodes in proportion to its
/// length, spaced `stretch / sinh(stretch)` times the uniform spacing next
/// to the centre.
pub fn clustered(lo: f64, centre: f64, hi: f64, n: usize, stretch: f64) -> Vec<f64> {
    let c = centre.clamp(lo, hi);
    if n < 3 {
        // Two nodes: the ends, whatever the centre.
        return vec![lo, hi][..n.max(1)].to_vec();
    }
    let span = hi - lo;
    let below = if span > 0.0 {
        ((n - 1) as f64 * (c - lo) / span).round() as usize
    } else {
        0
    };
    // Each side that has length keeps at least one interval.
    let below = below.clamp(usize::from(c > lo), n - 1 - usize::from(c < hi));
    let above = n - 1 - below;
    let side = |k: usize, m: usize, len: f64| {
        if m == 0 {
            0.0
        } else {
            len * (stretch * k as f64 / m as f64).sinh() / stretch.sinh()
        }
    };
    let mut v: Vec<f64> = (0..below)
        .map(|k| c - side(below - k, below, c - lo))
        .collect();
    v.extend((0..=above).map(|k| c + side(k, above, hi - c)));
    v
}

/// Cell and fraction of `x` on breakpoints `a` (clamped to the ends).
#[inline]
pub fn locate(a: &[f64], x: f64) -> (usize, f64) {
    let n = a.len();
    let i = a.partition_point(|&b| b <= x).clamp(1, n - 1) - 1;
    let t = ((x - a[i]) / (a[i + 1] - a[i])).clamp(0.0, 1.0);
    (i, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolution_parses_and_refuses() {
        let r: Resolution = "3".parse().unwrap();
        assert_eq!(r.nodes(), 81);
        let r: Resolution = "17, 14,16,17".parse().unwrap();
        assert_eq!(r, Resolution::default());
        for bad in ["", "1", "3,3", "a,3,3,3", "3,3,3,65"] {
            let e = bad.parse::<Resolution>().unwrap_err().to_string();
            assert!(e.contains("resolution"), "{bad}: {e}");
        }
    }

    #[test]
    fn clustered_axes_hold_their_ends_and_centre() {
        for (lo, c, hi, n) in [
            (0.0, 0.3, 1.0, 16),
            (-0.4, 0.0, 0.5, 17),
            (0.0, 1.0, 1.0, 5),
        ] {
            let a = clustered(lo, c, hi, n, 2.5);
            assert_eq!(a.len(), n);
            assert!(
                (a[0] - lo).abs() < 1e-12 && (a[n - 1] - hi).abs() < 1e-12,
                "{a:?}"
            );
            assert!(a.iter().any(|&v| (v - c).abs() < 1e-12), "{a:?}");
            assert!(a.windows(2).all(|w| w[1] > w[0]), "{a:?}");
        }
    }

    #[test]
    fn sheared_grid_reproduces_linear_functions_of_the_true_coordinates() {
        // Nodes at μ_i carry shifted (μz, θ0, B1s); a point's offsets are
        // taken from the shift interpolated at its μ. Then a linear
        // function of the true coordinates is linear in the offsets within
        // a cell, so multilinear weights give it exactly.
        let ax = Axes {
            mu: vec![0.0, 0.1, 0.25, 0.4],
            mu_z: vec![-0.05, 0.0, 0.1],
            collective: vec![0.1, 0.2, 0.3],
            cyclic: vec![-0.2, 0.0, 0.2],
            shear: vec![
                [0.0, 0.0, 0.0],
                [0.01, -0.02, -0.03],
                [0.03, 0.01, -0.08],
                [0.05, 0.04, -0.1],
            ],
        };
        // Points inside the table in offset terms (outside, locate clamps).
        let f = |x: [f64; 4]| 1.0 + 2.0 * x[0] - 3.0 * x[1] + 0.7 * x[2] + 5.0 * x[3];
        let r = ax.resolution();
        for x in [
            [0.05, 0.01, 0.15, -0.05],
            [0.3, 0.04, 0.25, -0.1],
            [0.26, 0.0, 0.2, 0.1],
        ] {
            let cells = ax.locate(x);
            let mut v = 0.0;
            for corner in 0..16 {
                let mut w = 1.0;
                let ix: [usize; 4] = std::array::from_fn(|d| {
                    let (i, t) = cells[d];
                    let up = corner >> d & 1;
                    w *= if up == 1 { t } else { 1.0 - t };
                    i + up
                });
                assert!(ix.iter().zip(r.as_array()).all(|(&i, n)| i < n));
                v += w * f(ax.point(ix[0], ix[1], ix[2], ix[3]));
            }
            assert!((v - f(x)).abs() < 1e-12, "{x:?}: {v} vs {}", f(x));
        }
    }

    #[test]
    fn locate_clamps_and_interpolates() {
        let a = [0.0, 1.0, 3.0];
        assert_eq!(locate(&a, -1.0), (0, 0.0));
        assert_eq!(locate(&a, 0.5), (0, 0.5));
        assert_eq!(locate(&a, 2.0), (1, 0.5));
        assert_eq!(locate(&a, 3.0), (1, 1.0));
        assert_eq!(locate(&a, 9.0), (1, 1.0));
    }
}
