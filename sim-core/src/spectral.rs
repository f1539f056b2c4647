//! Frequency-response identification from time histories: a radix-2 FFT
//! and Welch-averaged auto- and cross-spectra (Hann window, 50 % overlap),
//! giving H(jω) = S_uy / S_uu and the coherence |S_uy|² / (S_uu S_yy).

use nalgebra::Complex;
use std::f64::consts::PI;

type C = Complex<f64>;

/// In-place radix-2 FFT; `x.len()` must be a power of two.
pub fn fft(x: &mut [C]) {
    let n = x.len();
    debug_assert!(n.is_power_of_two());
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            x.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let w = C::from_polar(1.0, -2.0 * PI / len as f64);
        for start in (0..n).step_by(len) {
            let mut wk = C::new(1.0, 0.0);
            for k in 0..len / 2 {
                let a = x[start + k];
                let b = x[start + k + len / 2] * wk;
                x[start + k] = a + b;
                x[start + k + len / 2] = a - b;
                wk *= w;
            }
        }
        len <<= 1;
    }
}

/// One frequency of an identified response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrfPoint {
    /// rad/s
    pub omega: f64,
    pub h: C,
    pub coherence: f64,
}

/// Welch estimate of the frequency response from input `u` to output `y`
/// sampled every `dt`, with segments of `seg` samples (a power of two).
pub fn frf(u: &[f64], y: &[f64], dt: f64, seg: usize) -> Vec<FrfPoint> {
    let seg = seg.next_power_of_two().max(16);
    let n = u.len().min(y.len());
    if n < seg {
        return vec![];
    }
    let win: Vec<f64> = (0..seg)
        .map(|k| 0.5 - 0.5 * (2.0 * PI * k as f64 / seg as f64).cos())
        .collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let half = seg / 2;
    let (mut suu, mut syy, mut suy) = (
        vec![0.0; half],
        vec![0.0; half],
        vec![C::new(0.0, 0.0); half],
    );
    let mut start = 0;
    while start + seg <= n {
        let (us, ys) = (&u[start..start + seg], &y[start..start + seg]);
        let (mu, my) = (mean(us), mean(ys));
        let mut fu: Vec<C> = us
            .iter()
            .zip(&win)
            .map(|(v, w)| C::new((v - mu) * w, 0.0))
            .collect();
        let mut fy: Vec<C> = ys
            .iter()
            .zip(&win)
            .map(|(v, w)| C::new((v - my) * w, 0.0))
            .collect();
        fft(&mut fu);
        fft(&mut fy);
        for k in 0..half {
            suu[k] += fu[k].norm_sqr();
            syy[k] += fy[k].norm_sqr();
            suy[k] += fu[k].conj() * fy[k];
        }
        start += half;
    }
    (1..half)
        .filter(|&k| suu[k] > 0.0)
        .map(|k| FrfPoint {
            omega: 2.0 * PI * k as f64 / (seg as f64 * dt),
            h: suy[k] / suu[k],
            coherence: if syy[k] > 0.0 {
                suy[k].norm_sqr() / (suu[k] * syy[k])
            } else {
                0.0
            },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inputs::Shape;

    #[test]
    fn fft_of_a_sine_peaks_at_its_bin() {
        let n = 64;
        let mut x: Vec<C> = (0..n)
            .map(|k| C::new((2.0 * PI * 5.0 * k as f64 / n as f64).sin(), 0.0))
            .collect();
        fft(&mut x);
        assert!((x[5].norm() - 32.0).abs() < 1e-9 && x[6].norm() < 1e-9);
    }

    #[test]
    fn identifies_a_first_order_lag_from_a_sweep() {
        // ẏ = (u − y)/τ: H = 1/(1 + jωτ).
        let (tau, dt) = (0.5, 0.01);
        let s = Shape::Chirp {
            delay: 0.0,
            amplitude: 1.0,
            duration: 200.0,
            f0: 0.2,
            f1: 30.0,
            fade: 2.0,
        };
        let n = (200.0 / dt) as usize;
        let u: Vec<f64> = (0..n).map(|k| s.value(k as f64 * dt)).collect();
        let mut y = vec![0.0; n];
        for k in 1..n {
            // Exact discretisation of the lag for a held input.
            let a = (-dt / tau).exp();
            y[k] = a * y[k - 1] + (1.0 - a) * u[k - 1];
        }
        let pts = frf(&u, &y, dt, 2048);
        let mut checked = 0;
        for p in pts
            .iter()
            .filter(|p| p.omega > 0.5 && p.omega < 20.0 && p.coherence > 0.95)
        {
            // Compare with the zero-order-hold discrete response.
            let z = C::from_polar(1.0, p.omega * dt);
            let a = (-dt / tau).exp();
            let exact = C::new(1.0 - a, 0.0) / (z - a);
            assert!(
                (p.h - exact).norm() < 0.03 * exact.norm(),
                "{}: {} vs {}",
                p.omega,
                p.h,
                exact
            );
            checked += 1;
        }
        assert!(checked > 50, "{checked}");
    }
}
