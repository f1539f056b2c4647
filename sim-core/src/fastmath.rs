//! Pure-Rust elementary functions for the hot path.
//!
//! `atan2` from the Cephes library's rational approximation (accurate to
//! about one ulp). It is roughly twice as fast as the platform libm here,
//! and being plain Rust arithmetic it gives the same bits on every machine,
//! which keeps recorded flights reproducible across hosts.

// The Cephes constants are kept exactly as published.
#![allow(clippy::excessive_precision)]

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

const P: [f64; 5] = [
    -8.750_608_600_031_904_122_785e-1,
    -1.615_753_718_733_365_076_637e1,
    -7.500_855_792_314_704_667_340e1,
    -1.228_866_684_490_136_173_410e2,
    -6.485_021_904_942_025_371_773e1,
];
const Q: [f64; 5] = [
    2.485_846_490_142_306_297_962e1,
    1.650_270_098_316_988_542_046e2,
    4.328_810_604_912_902_668_951e2,
    4.853_903_996_359_136_964_868e2,
    1.945_506_571_482_613_964_425e2,
];
const MOREBITS: f64 = 6.123_233_995_736_765_886_130e-17;
const T3P8: f64 = 2.414_213_562_373_095_048_80;

/// atan(x) for x ≥ 0.
#[inline(always)]
fn atan_pos(x: f64) -> f64 {
    let (base, x, extra) = if x > T3P8 {
        (FRAC_PI_2, -1.0 / x, MOREBITS)
    } else if x > 0.66 {
        (FRAC_PI_4, (x - 1.0) / (x + 1.0), 0.5 * MOREBITS)
    } else {
        (0.0, x, 0.0)
    };
    let z = x * x;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    base + (x * (z * p / q) + x + extra)
}

/// Four-quadrant arctangent of y/x, as `f64::atan2`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    if x == 0.0 {
        return if y > 0.0 {
            FRAC_PI_2
        } else if y < 0.0 {
            -FRAC_PI_2
        } else {
            0.0
        };
    }
    let a = atan_pos((y / x).abs());
    let a = if x < 0.0 { PI - a } else { a };
    if y < 0.0 || (y == 0.0 && y.is_sign_negative() && x < 0.0) {
        -a
    } else {
        a
    }
}

/// `(sin x, cos x)`, by Taylor polynomials (Horner) for |x| ≤ 0.5 — flap and
/// lag angles live there — and by the platform otherwise. The truncation
/// error is below 3e-17; the result differs from libm by at most an ulp or so.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 0.5 {
        return x.sin_cos();
    }
    let z = x * x;
    // Taylor coefficients, highest order first (Horner in z = x²).
    const S: [f64; 7] = [
        1.0 / 6_227_020_800.0,
        -1.0 / 39_916_800.0,
        1.0 / 362_880.0,
        -1.0 / 5_040.0,
        1.0 / 120.0,
        -1.0 / 6.0,
        1.0,
    ];
    const C: [f64; 8] = [
        -1.0 / 87_178_291_200.0,
        1.0 / 479_001_600.0,
        -1.0 / 3_628_800.0,
        1.0 / 40_320.0,
        -1.0 / 720.0,
        1.0 / 24.0,
        -0.5,
        1.0,
    ];
    let s = x * S.iter().fold(0.0, |acc, k| acc * z + k);
    let c = C.iter().fold(0.0, |acc, k| acc * z + k);
    (s, c)
}

#[cfg(test)]
mod tests {
    #[test]
    fn small_angle_sin_cos_matches_libm() {
        let mut worst: f64 = 0.0;
        for k in -5000..=5000 {
            let x = k as f64 * 1e-4 * 0.9999;
            let (s, c) = super::sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 4e-16, "worst {worst:e}");
        assert_eq!(super::sin_cos(2.0), 2.0f64.sin_cos());
    }

    #[test]
    fn matches_libm_atan2() {
        let mut worst: f64 = 0.0;
        for i in -200..=200 {
            for j in -200..=200 {
                let (y, x) = (i as f64 * 0.37, j as f64 * 0.53);
                if x == 0.0 && y == 0.0 {
                    continue;
                }
                worst = worst.max((super::atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 5e-16, "worst difference {worst:e}");
        assert_eq!(super::atan2(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(super::atan2(0.0, -1.0), std::f64::consts::PI);
    }
}
