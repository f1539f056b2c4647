//! ARDC 1962 (U.S. Standard Atmosphere 1962) density and speed of sound.
//!
//! The thesis reads this model from `atmo.tab` (0–240,000 ft). The 1962
//! standard is defined by layers of constant temperature gradient in
//! geopotential altitude; below 84.852 km it coincides with the 1976
//! standard, so the closed form below reproduces the table.

/// Sea-level density, slug/ft³ (ARDC 1962).
pub const RHO_SL: f64 = 0.002_376_89;

const FT_PER_M: f64 = 3.280_839_895;
const SLUG_FT3_PER_KG_M3: f64 = 0.001_940_320;
const R_AIR: f64 = 287.053; // J/(kg K)
const GAMMA: f64 = 1.4;
const G0: f64 = 9.806_65;
const EARTH_RADIUS_M: f64 = 6_356_766.0;

/// Layer bases: geopotential altitude (m) and lapse rate (K/m).
const LAYERS: [(f64, f64); 7] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
];
const TOP_M: f64 = 84_852.0;

/// Air properties at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// Density, slug/ft³.
    pub rho: f64,
    /// Speed of sound, ft/s.
    pub sound_speed: f64,
    /// Temperature, K.
    pub temperature_k: f64,
}

/// Standard-day air at geometric altitude `alt_ft` (clamped to the model's
/// range, −1,000 ft to 278,000 ft).
pub fn standard(alt_ft: f64) -> Air {
    let z = (alt_ft / FT_PER_M).clamp(-300.0, 84_000.0);
    let h = (EARTH_RADIUS_M * z / (EARTH_RADIUS_M + z)).min(TOP_M);
    let (mut t, mut p) = (288.15, 101_325.0);
    for (k, &(base, lapse)) in LAYERS.iter().enumerate() {
        let top = LAYERS.get(k + 1).map_or(TOP_M, |l| l.0);
        let dh = if k + 1 < LAYERS.len() && h > top {
            top - base
        } else {
            h - base
        };
        let t1 = t + lapse * dh;
        p *= if lapse == 0.0 {
            (-G0 * dh / (R_AIR * t)).exp()
        } else {
            (t1 / t).powf(-G0 / (R_AIR * lapse))
        };
        t = t1;
        if h <= top {
            break;
        }
    }
    let rho_si = p / (R_AIR * t);
    Air {
        rho: rho_si * SLUG_FT3_PER_KG_M3,
        sound_speed: (GAMMA * R_AIR * t).sqrt() * FT_PER_M,
        temperature_k: t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_matches_ardc_1962() {
        let a = standard(0.0);
        assert!((a.rho - RHO_SL).abs() < 2e-7, "{}", a.rho);
        assert!((a.sound_speed - 1116.45).abs() < 0.1, "{}", a.sound_speed);
    }

    #[test]
    fn published_points() {
        // 10,000 ft: 0.0017556 slug/ft³, 1077.4 ft/s; 40,000 ft: 0.00058727, 968.1.
        let a = standard(10_000.0);
        assert!((a.rho - 0.001_755_6).abs() < 2e-6, "{}", a.rho);
        assert!((a.sound_speed - 1077.4).abs() < 0.5);
        let b = standard(40_000.0);
        assert!((b.rho - 0.000_587_27).abs() < 2e-6, "{}", b.rho);
        assert!((b.sound_speed - 968.1).abs() < 0.5);
    }

    #[test]
    fn density_falls_monotonically() {
        let mut last = f64::INFINITY;
        for k in 0..=120 {
            let r = standard(2000.0 * k as f64).rho;
            assert!(r < last && r > 0.0);
            last = r;
        }
    }
}
