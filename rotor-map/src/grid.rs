//! The map's four table axes and how many nodes each gets.
//!
//! Axes (hub-wind frame, see docs/ROTOR_MAP.md): in-plane advance ratio μ,
//! the inflow from the hub's own motion along the shaft μ_z, collective θ0
//! and longitudinal cyclic in wind axes B1s_w. Breakpoints are denser near
//! hover in μ, where the induced inflow changes fastest.

use crate::error::MapError;
use serde::{Deserialize, Serialize};
use sim_core::Params;

/// Nodes per axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Resolution {
    pub mu: usize,
    pub mu_z: usize,
    pub collective: usize,
    pub cyclic: usize,
}

impl Default for Resolution {
    /// 11 × 14 × 16 × 17 = 41,888 nodes (docs/PERFORMANCE.md gives the
    /// build time, docs/ROTOR_MAP.md the accuracy and the other grids
    /// tried). Between 100 and 130 kt the retreating-blade stall boundary
    /// crosses the cells around the trims; collective, cyclic and μz need
    /// the finest spacing there, μ the least.
    fn default() -> Self {
        Resolution {
            mu: 11,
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

/// Breakpoints of each axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axes {
    pub mu: Vec<f64>,
    pub mu_z: Vec<f64>,
    /// rad
    pub collective: Vec<f64>,
    /// rad
    pub cyclic: Vec<f64>,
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
        }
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
        Ok(())
    }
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
        let r: Resolution = "11, 14,16,17".parse().unwrap();
        assert_eq!(r, Resolution::default());
        for bad in ["", "1", "3,3", "a,3,3,3", "3,3,3,65"] {
            let e = bad.parse::<Resolution>().unwrap_err().to_string();
            assert!(e.contains("resolution"), "{bad}: {e}");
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
