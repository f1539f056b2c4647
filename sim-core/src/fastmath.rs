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

#[cfg(test)]
mod tests {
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
