//! Two-dimensional aerofoil section: coefficient lookup and section loads.
//!
//! Shared by the main-rotor blade segments (FLIGHTLAB `aero2d`) and the
//! stabilisers (`aero2d3d`). A high-resolution table in (α, Mach) holds for
//! |α| ≤ the switch angle (30° for PSH); a low-resolution table in α covers
//! the rest, up to ±180° for the blades (reverse flow) and ±90° for tails.

use crate::table::Breakpoints;

/// Lift, drag and pitching-moment coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coeffs {
    pub cl: f64,
    pub cd: f64,
    pub cm: f64,
}

/// Section coefficient tables with the high/low-resolution hand-over.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionTables {
    /// |α| at or below which the high-resolution table is used (rad).
    pub switch_rad: f64,
    pub high_alpha: Breakpoints,
    pub high_mach: Breakpoints,
    /// `[cl, cd, cm]` at each (α, Mach) node, α-major.
    pub high: Vec<[f64; 3]>,
    /// Cached [`SectionTables::mach_flat`]; set by [`SectionTables::new`].
    pub flat: bool,
    pub low_alpha: Breakpoints,
    /// `[cl, cd, cm]` at each low-resolution α node.
    pub low: Vec<[f64; 3]>,
}

impl From<[f64; 3]> for Coeffs {
    fn from(c: [f64; 3]) -> Coeffs {
        Coeffs {
            cl: c[0],
            cd: c[1],
            cm: c[2],
        }
    }
}

impl SectionTables {
    /// Build, caching whether the table is flat in Mach.
    pub fn new(
        switch_rad: f64,
        high_alpha: Breakpoints,
        high_mach: Breakpoints,
        high: Vec<[f64; 3]>,
        low_alpha: Breakpoints,
        low: Vec<[f64; 3]>,
    ) -> Self {
        let mut t = SectionTables {
            switch_rad,
            high_alpha,
            high_mach,
            high,
            flat: false,
            low_alpha,
            low,
        };
        t.flat = t.mach_flat();
        t
    }

    /// True when every Mach column of the high-resolution table is the same
    /// (as in all of PSH's tables): the Mach interpolation can be skipped.
    pub fn mach_flat(&self) -> bool {
        let nm = self.high_mach.len();
        self.high
            .chunks(nm)
            .all(|row| row.iter().all(|c| c == &row[0]))
    }
}

#[inline]
fn lerp3(a: [f64; 3], b: [f64; 3], f: f64) -> [f64; 3] {
    [
        a[0] + f * (b[0] - a[0]),
        a[1] + f * (b[1] - a[1]),
        a[2] + f * (b[2] - a[2]),
    ]
}

impl SectionTables {
    /// Coefficients at angle of attack `alpha` (rad, any value; wrapped to
    /// ±π) and Mach number `mach`.
    #[inline]
    pub fn coeffs(&self, alpha: f64, mach: f64) -> Coeffs {
        let a = wrap_pi(alpha);
        let c = if a.abs() <= self.switch_rad {
            let (i, f) = self.high_alpha.locate(a);
            let nm = self.high_mach.len();
            if self.flat {
                return lerp3(self.high[i * nm], self.high[(i + 1) * nm], f).into();
            }
            let (j, g) = self.high_mach.locate(mach);
            let lo = lerp3(self.high[i * nm + j], self.high[i * nm + j + 1], g);
            let hi = lerp3(
                self.high[(i + 1) * nm + j],
                self.high[(i + 1) * nm + j + 1],
                g,
            );
            lerp3(lo, hi, f)
        } else {
            let (i, f) = self.low_alpha.locate(a);
            lerp3(self.low[i], self.low[i + 1], f)
        };
        Coeffs {
            cl: c[0],
            cd: c[1],
            cm: c[2],
        }
    }
}

/// Wrap an angle to (−π, π].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > PI || a <= -PI {
        let w = (a + PI).rem_euclid(TAU) - PI;
        if w == -PI {
            PI
        } else {
            w
        }
    } else {
        a
    }
}

/// Loads on a section per unit span, in the section's chord-normal plane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SectionLoad {
    /// Force along the chord-forward axis (y) per unit span, lb/ft.
    pub fy: f64,
    /// Force along the normal (z, "up") axis per unit span, lb/ft.
    pub fz: f64,
    /// Pitching moment about the span axis (x) per unit span, ft·lb/ft.
    pub mx: f64,
    pub alpha: f64,
    pub mach: f64,
    /// Dynamic pressure of the in-plane flow, lb/ft².
    pub qdyn: f64,
}

/// Section loads for air velocity `(wy, wz)` relative to the section (ft/s,
/// chord-forward and normal components, span component ignored as in strip
/// theory), geometric pitch `theta` (rad, nose up about the span axis),
/// chord `chord` (ft) and lift factor `lift_factor` (tip loss / deficiency).
///
/// α = θ + atan2(w_z, −w_y): air arriving from ahead (w_y < 0) and from
/// below (w_z > 0) raises α. Drag acts along the relative air velocity,
/// lift at +90° to it (rotating the wind direction (d_y, d_z) to (d_z, −d_y)),
/// so positive c_l pushes the section up for flow from ahead.
#[inline]
#[allow(clippy::too_many_arguments)] // flat scalars keep the hot path register-friendly
pub fn section_load(
    tables: &SectionTables,
    wy: f64,
    wz: f64,
    theta: f64,
    chord: f64,
    rho: f64,
    sound_speed: f64,
    lift_factor: f64,
) -> SectionLoad {
    let v2 = wy * wy + wz * wz;
    if v2 < 1e-12 {
        return SectionLoad::default();
    }
    let v = v2.sqrt();
    let alpha = theta + crate::fastmath::atan2(wz, -wy);
    let mach = v / sound_speed;
    let c = tables.coeffs(alpha, mach);
    let q = 0.5 * rho * v2;
    // With the wind direction d = w/|w|: drag q c c_d d, lift q c c_l (d_z, −d_y).
    // Folding 1/|w| into q avoids a division: q/|w| = ½ρ|w|.
    let k = 0.5 * rho * v * chord;
    let cl = c.cl * lift_factor;
    SectionLoad {
        fy: k * (c.cd * wy + cl * wz),
        fz: k * (c.cd * wz - cl * wy),
        mx: q * chord * chord * c.cm,
        alpha: wrap_pi(alpha),
        mach,
        qdyn: q,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat_plate() -> SectionTables {
        // cl = 2π α, cd = 0.01 inside ±30°, crude outside.
        let ha = Breakpoints::linspace(-30f64.to_radians(), 30f64.to_radians(), 25).unwrap();
        let hm = Breakpoints::new(vec![0.0, 1.0]).unwrap();
        let high = ha
            .values()
            .iter()
            .flat_map(|&a| [[6.0 * a, 0.01, 0.0], [6.0 * a, 0.01, 0.0]])
            .collect();
        let la = Breakpoints::linspace(-std::f64::consts::PI, std::f64::consts::PI, 73).unwrap();
        let low = la
            .values()
            .iter()
            .map(|&a| [(2.0 * a).sin(), 1.0 - (2.0 * a).cos(), 0.0])
            .collect();
        SectionTables::new(30f64.to_radians(), ha, hm, high, la, low)
    }

    #[test]
    fn lift_is_up_for_flow_from_ahead_and_below() {
        let t = flat_plate();
        // Section moving forward at 100 ft/s, air rising at 5 ft/s.
        let s = section_load(&t, -100.0, 5.0, 0.0, 1.0, 0.002377, 1116.0, 1.0);
        assert!(s.fz > 0.0, "{s:?}");
        assert!((s.alpha - (5.0f64).atan2(100.0)).abs() < 1e-12);
        // Drag pulls backwards (−y).
        let s0 = section_load(&t, -100.0, 0.0, 0.0, 1.0, 0.002377, 1116.0, 1.0);
        assert!(s0.fy < 0.0 && s0.fz.abs() < 1e-12);
    }

    #[test]
    fn hand_over_happens_at_switch_angle() {
        let t = flat_plate();
        let inside = t.coeffs(29.9f64.to_radians(), 0.3);
        let outside = t.coeffs(30.1f64.to_radians(), 0.3);
        assert!((inside.cl - 6.0 * 29.9f64.to_radians()).abs() < 1e-9);
        assert!((outside.cl - (2.0 * 30.1f64.to_radians()).sin()).abs() < 1e-3);
    }

    #[test]
    fn wraps_reverse_flow() {
        assert!((wrap_pi(3.5) - (3.5 - std::f64::consts::TAU)).abs() < 1e-12);
        assert_eq!(wrap_pi(std::f64::consts::PI), std::f64::consts::PI);
        assert!((wrap_pi(-7.0) - (-7.0 + std::f64::consts::TAU)).abs() < 1e-12);
    }
}
