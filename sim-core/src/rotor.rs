//! Main-rotor geometry and mass: rigid articulated blades.
//!
//! Each blade hangs from coincident lag and flap hinges at offset e
//! (lag first, then flap, then feathering, as in the thesis's blade group,
//! Figure 8). Its mass is a spar point mass plus one point mass per
//! aerodynamic segment; the segments sweep equal annular areas outboard of
//! the root cutout (the thesis's `blade_seg_geom`); each strip's aerodynamic
//! node and point mass sit at its mid-span, and each mass keeps its strip's
//! own flap/lag inertia m·w²/12 so that the blade's moments equal those of
//! the `mpl.exc` distribution exactly (lumping alone would put the lag
//! frequency 0.6 % high). All masses lie on the feathering axis, so
//! feathering moves no mass and the blade's inertia about its hinges reduces
//! to three moments: m, S1 = Σ m s, S2 = Σ (m s² + i).

use crate::section::SectionTables;
use crate::vec3::{Mat3, Vec3};

/// One aerodynamic strip and its point mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Distance from the hinge along the span (ft).
    pub s: f64,
    /// Radius from the shaft, undeflected (ft): `e + s`.
    pub r: f64,
    /// Strip width (ft).
    pub width: f64,
    /// Point mass (slug).
    pub mass: f64,
    /// Built-in twist at `r` (rad).
    pub twist: f64,
    /// Fraction of lift kept: the part of the strip inboard of B·R.
    pub lift_factor: f64,
}

/// Mass moments of one blade about its hinge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeMass {
    pub mass: f64,
    pub s1: f64,
    pub s2: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RotorParams {
    pub blades: usize,
    pub radius: f64,
    pub chord: f64,
    pub hinge_offset: f64,
    pub root_cutout: f64,
    /// Nominal rotor speed (rad/s).
    pub nominal_speed: f64,
    /// Lag damper (ft·lb·s/rad) and springs (ft·lb/rad).
    pub lag_damper: f64,
    pub lag_spring: f64,
    pub flap_spring: f64,
    /// Swashplate phase φ: cyclic pitch is −A1s cos(ψ+φ) − B1s sin(ψ+φ).
    pub swash_phase: f64,
    /// Hub from the cg, body axes (ft).
    pub hub: Vec3,
    /// `shaft_from_body`: shaft frame x aft (toward blade 1 at ψ = 0), y
    /// right, z up the shaft; includes the forward shaft tilt.
    pub shaft_from_body: Mat3,
    pub segments: Vec<Segment>,
    /// Every mass as (s, m, own inertia about its node), spar first.
    pub points: Vec<(f64, f64, f64)>,
    pub mass: BladeMass,
    pub airfoil: SectionTables,
}

/// Inputs from which the blade is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeLayout {
    pub radius: f64,
    pub hinge_offset: f64,
    pub root_cutout: f64,
    pub segments: usize,
    pub mass_per_length: f64,
    /// Linear twist from 0 at the shaft to `twist` at the tip (rad).
    pub twist: f64,
    /// Tip-loss factor B, if used.
    pub tip_loss: Option<f64>,
}

impl BladeLayout {
    /// Segments and point masses (spar at half the spar length, as the
    /// thesis's `spar_LEN = sl/2`).
    pub fn build(&self) -> (Vec<Segment>, Vec<(f64, f64, f64)>) {
        let (r0, rt, e) = (self.root_cutout, self.radius, self.hinge_offset);
        let n = self.segments;
        let edge = |j: usize| (r0 * r0 + j as f64 * (rt * rt - r0 * r0) / n as f64).sqrt();
        let b_r = self.tip_loss.map_or(rt, |b| b * rt);
        let segments: Vec<Segment> = (0..n)
            .map(|j| {
                let (a, b) = (edge(j), edge(j + 1));
                // Node at the strip's mid-span (midpoint rule: exact first
                // moment of a uniform blade, second moment low by w³/12).
                let r = 0.5 * (a + b);
                let width = b - a;
                Segment {
                    s: r - e,
                    r,
                    width,
                    mass: self.mass_per_length * width,
                    twist: self.twist * r / rt,
                    lift_factor: ((b_r - a) / width).clamp(0.0, 1.0),
                }
            })
            .collect();
        let spar_len = r0 - e;
        let strip = |s: f64, w: f64| {
            (
                s,
                self.mass_per_length * w,
                self.mass_per_length * w * w * w / 12.0,
            )
        };
        let mut points = vec![strip(0.5 * spar_len, spar_len)];
        points.extend(segments.iter().map(|g| strip(g.s, g.width)));
        (segments, points)
    }
}

impl BladeMass {
    pub fn from_points(points: &[(f64, f64, f64)]) -> Self {
        let mut m = BladeMass {
            mass: 0.0,
            s1: 0.0,
            s2: 0.0,
        };
        for &(s, dm, di) in points {
            m.mass += dm;
            m.s1 += dm * s;
            m.s2 += dm * s * s + di;
        }
        m
    }
}

impl RotorParams {
    /// Lock number γ = ρ a c R⁴ / I_β for lift slope `a` and density `rho`.
    pub fn lock_number(&self, rho: f64, lift_slope: f64) -> f64 {
        rho * lift_slope * self.chord * self.radius.powi(4) / self.mass.s2
    }
    /// Rotating flap frequency (per rev) of the hinged blade, no spring:
    /// ν_β² = 1 + e·S1/S2.
    pub fn flap_frequency_per_rev(&self) -> f64 {
        (1.0 + self.hinge_offset * self.mass.s1 / self.mass.s2).sqrt()
    }
    /// Rotating lag frequency (per rev), undamped: ν_ζ² = e·S1/S2.
    pub fn lag_frequency_per_rev(&self) -> f64 {
        (self.hinge_offset * self.mass.s1 / self.mass.s2).sqrt()
    }
    /// Lag damper (ft·lb·s/rad) and lag spring (ft·lb/rad), or none when
    /// the physics switch `lag_damper` is off.
    pub fn lag_restraint(&self, lag_damper: bool) -> (f64, f64) {
        if lag_damper {
            (self.lag_damper, self.lag_spring)
        } else {
            (0.0, 0.0)
        }
    }
    pub fn solidity(&self) -> f64 {
        self.blades as f64 * self.chord / (std::f64::consts::PI * self.radius)
    }
    pub fn disc_area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn psh() -> BladeLayout {
        BladeLayout {
            radius: 30.0,
            hinge_offset: 1.5,
            root_cutout: 4.5,
            segments: 5,
            mass_per_length: 0.372,
            twist: -10f64.to_radians(),
            tip_loss: Some(0.97),
        }
    }

    #[test]
    fn segments_sweep_equal_areas_and_span_the_blade() {
        let (seg, pts) = psh().build();
        let mut edge = 4.5;
        let mut annuli = vec![];
        for g in &seg {
            let outer = edge + g.width;
            annuli.push(outer * outer - edge * edge);
            assert!(g.r > edge && g.r < outer);
            edge = outer;
        }
        assert!((edge - 30.0).abs() < 1e-9);
        for a in &annuli {
            assert!((a - annuli[0]).abs() < 1e-9);
        }
        let total: f64 = pts.iter().map(|p| p.1).sum();
        assert!((total - 0.372 * 28.5).abs() < 1e-12);
        // Moments equal the continuous uniform blade's: m L²/2 and m L³/3.
        let m = BladeMass::from_points(&pts);
        assert!((m.s1 - 0.372 * 28.5f64.powi(2) / 2.0).abs() < 1e-9);
        assert!((m.s2 - 0.372 * 28.5f64.powi(3) / 3.0).abs() < 1e-9);
        // Only the tip strip loses lift, by the share of it outboard of 0.97 R.
        assert!(seg[..4].iter().all(|g| g.lift_factor == 1.0));
        let last = seg[4];
        assert!(
            (last.lift_factor - (0.97 * 30.0 - (30.0 - last.width)) / last.width).abs() < 1e-12
        );
    }
}
