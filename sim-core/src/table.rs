//! Lookup tables: 1-D and 2-D linear interpolation, and the thesis's `odli`.
//!
//! Tables clamp at their ends (as FLIGHTLAB's table components do); only
//! [`odli`] extrapolates, because that is what the thesis used it for: to
//! stretch the ±25° fuselage data to ±90°.

use crate::error::TableError;

/// Strictly increasing breakpoints, with a fast path when they are uniform.
#[derive(Debug, Clone, PartialEq)]
pub struct Breakpoints {
    x: Vec<f64>,
    /// `(x0, 1/dx)` when the spacing is uniform to 1e-9 relative.
    uniform: Option<(f64, f64)>,
}

impl Breakpoints {
    pub fn new(x: Vec<f64>) -> Result<Self, TableError> {
        if x.len() < 2 {
            return Err(TableError::TooShort(x.len()));
        }
        for (i, w) in x.windows(2).enumerate() {
            if !(w[1] > w[0]) || !w[0].is_finite() || !w[1].is_finite() {
                return Err(TableError::NotIncreasing {
                    index: i + 1,
                    prev: w[0],
                    value: w[1],
                });
            }
        }
        let dx = (x[x.len() - 1] - x[0]) / (x.len() - 1) as f64;
        let uniform = x
            .iter()
            .enumerate()
            .all(|(i, &v)| (v - (x[0] + dx * i as f64)).abs() <= 1e-9 * dx.abs().max(1.0))
            .then_some((x[0], 1.0 / dx));
        Ok(Breakpoints { x, uniform })
    }

    /// Evenly spaced breakpoints from `start` to `end` inclusive.
    pub fn linspace(start: f64, end: f64, n: usize) -> Result<Self, TableError> {
        if n < 2 {
            return Err(TableError::TooShort(n));
        }
        let dx = (end - start) / (n - 1) as f64;
        Breakpoints::new((0..n).map(|i| start + dx * i as f64).collect())
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    pub fn values(&self) -> &[f64] {
        &self.x
    }
    pub fn first(&self) -> f64 {
        self.x[0]
    }
    pub fn last(&self) -> f64 {
        self.x[self.x.len() - 1]
    }

    /// Segment index `i` and fraction `f` so that the value is
    /// `(1-f)·y[i] + f·y[i+1]`, clamped to the table's range.
    #[inline(always)]
    pub fn locate(&self, v: f64) -> (usize, f64) {
        let n = self.x.len();
        if !(v > self.x[0]) {
            return (0, 0.0);
        }
        if v >= self.x[n - 1] {
            return (n - 2, 1.0);
        }
        match self.uniform {
            Some((x0, inv_dx)) => {
                let u = (v - x0) * inv_dx;
                let i = (u as usize).min(n - 2);
                (i, (u - i as f64).clamp(0.0, 1.0))
            }
            None => {
                let i = self
                    .x
                    .partition_point(|&b| b <= v)
                    .saturating_sub(1)
                    .min(n - 2);
                (
                    i,
                    ((v - self.x[i]) / (self.x[i + 1] - self.x[i])).clamp(0.0, 1.0),
                )
            }
        }
    }
}

/// y(x) by linear interpolation, clamped at the ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    pub x: Breakpoints,
    pub y: Vec<f64>,
}

impl Table1 {
    pub fn new(x: Breakpoints, y: Vec<f64>) -> Result<Self, TableError> {
        if y.len() != x.len() {
            return Err(TableError::SizeMismatch {
                expected: x.len(),
                found: y.len(),
            });
        }
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(TableError::NotFinite { index: i });
        }
        Ok(Table1 { x, y })
    }
    #[inline]
    pub fn eval(&self, v: f64) -> f64 {
        let (i, f) = self.x.locate(v);
        self.y[i] + f * (self.y[i + 1] - self.y[i])
    }
}

/// z(x, y) by bilinear interpolation, clamped; `z` is stored row by row
/// (one row per x breakpoint).
#[derive(Debug, Clone, PartialEq)]
pub struct Table2 {
    pub x: Breakpoints,
    pub y: Breakpoints,
    pub z: Vec<f64>,
    /// `Some(v)` when every entry is `v`: lookups are then free.
    constant: Option<f64>,
}

impl Table2 {
    pub fn new(x: Breakpoints, y: Breakpoints, z: Vec<f64>) -> Result<Self, TableError> {
        let n = x.len() * y.len();
        if z.len() != n {
            return Err(TableError::SizeMismatch {
                expected: n,
                found: z.len(),
            });
        }
        if let Some(i) = z.iter().position(|v| !v.is_finite()) {
            return Err(TableError::NotFinite { index: i });
        }
        let constant = z.iter().all(|&v| v == z[0]).then_some(z[0]);
        Ok(Table2 { x, y, z, constant })
    }
    /// The value if the table is the same everywhere.
    pub fn constant_value(&self) -> Option<f64> {
        self.constant
    }
    /// A table that is `value` everywhere (used for absent interference data).
    pub fn constant(value: f64) -> Self {
        let bp = || Breakpoints {
            x: vec![-1.0, 1.0],
            uniform: Some((-1.0, 0.5)),
        };
        Table2 {
            x: bp(),
            y: bp(),
            z: vec![value; 4],
            constant: Some(value),
        }
    }
    #[inline]
    pub fn eval(&self, u: f64, v: f64) -> f64 {
        if let Some(c) = self.constant {
            return c;
        }
        let (i, f) = self.x.locate(u);
        let (j, g) = self.y.locate(v);
        let ny = self.y.len();
        let z00 = self.z[i * ny + j];
        let z01 = self.z[i * ny + j + 1];
        let z10 = self.z[(i + 1) * ny + j];
        let z11 = self.z[(i + 1) * ny + j + 1];
        let a = z00 + g * (z01 - z00);
        let b = z10 + g * (z11 - z10);
        a + f * (b - a)
    }
}

/// The thesis's `odli` user function: one-dimensional linear interpolation
/// of `(xi, yi)` at each `x`, extrapolating linearly from the end segments.
pub fn odli(x: &[f64], xi: &Breakpoints, yi: &[f64]) -> Result<Vec<f64>, TableError> {
    if yi.len() != xi.len() {
        return Err(TableError::SizeMismatch {
            expected: xi.len(),
            found: yi.len(),
        });
    }
    let b = xi.values();
    let n = b.len();
    Ok(x.iter()
        .map(|&v| {
            let i = if v <= b[0] {
                0
            } else if v >= b[n - 1] {
                n - 2
            } else {
                xi.locate(v).0
            };
            let f = (v - b[i]) / (b[i + 1] - b[i]);
            yi[i] + f * (yi[i + 1] - yi[i])
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bp(v: &[f64]) -> Breakpoints {
        Breakpoints::new(v.to_vec()).unwrap()
    }

    #[test]
    fn interpolates_and_clamps() {
        let t = Table1::new(bp(&[0.0, 1.0, 3.0]), vec![0.0, 10.0, 30.0]).unwrap();
        assert_eq!(t.eval(0.5), 5.0);
        assert_eq!(t.eval(2.0), 20.0);
        assert_eq!(t.eval(-5.0), 0.0);
        assert_eq!(t.eval(99.0), 30.0);
    }

    #[test]
    fn uniform_fast_path_matches_search() {
        let u = Breakpoints::linspace(-30.0, 30.0, 25).unwrap();
        let mut x = u.values().to_vec();
        x[3] += 1e-3; // breaks uniformity: binary search path
        let nu = Breakpoints::new(x).unwrap();
        assert!(u.uniform.is_some() && nu.uniform.is_none());
        let y: Vec<f64> = (0..25).map(|i| (i as f64).powi(2)).collect();
        let a = Table1::new(u, y.clone()).unwrap();
        let b = Table1::new(nu, y).unwrap();
        for k in 0..200 {
            let v = -29.0 + 0.29 * k as f64;
            if v > -20.0 {
                assert!((a.eval(v) - b.eval(v)).abs() < 1e-12, "at {v}");
            }
        }
    }

    #[test]
    fn rejects_non_monotonic_and_mismatched() {
        assert!(matches!(
            Breakpoints::new(vec![0.0, 2.0, 1.0]),
            Err(TableError::NotIncreasing { index: 2, .. })
        ));
        assert!(matches!(
            Table1::new(bp(&[0.0, 1.0]), vec![1.0]),
            Err(TableError::SizeMismatch {
                expected: 2,
                found: 1
            })
        ));
    }

    #[test]
    fn bilinear_is_exact_on_bilinear_data() {
        let x = bp(&[0.0, 1.0, 2.0]);
        let y = bp(&[0.0, 10.0]);
        let z: Vec<f64> = [0.0, 1.0, 2.0]
            .iter()
            .flat_map(|&a| [0.0, 10.0].map(move |b| 2.0 * a + 0.5 * b + 0.1 * a * b))
            .collect();
        let t = Table2::new(x, y, z).unwrap();
        let (a, b) = (1.3, 7.0);
        assert!((t.eval(a, b) - (2.0 * a + 0.5 * b + 0.1 * a * b)).abs() < 1e-12);
    }

    #[test]
    fn odli_extrapolates_like_the_thesis() {
        // Thesis c_wfaero.exc: D/q at 20° and 25° is 27.0 and 32.5 ft²; odli
        // carries that slope (1.1 ft²/deg) out to 90°.
        let xi = Breakpoints::linspace(-25.0, 25.0, 11).unwrap();
        let cdw1 = [
            30.0, 25.0, 22.5, 20.0, 18.0, 17.5, 18.5, 21.0, 23.5, 27.0, 32.5,
        ];
        let out = odli(&[-90.0, 0.0, 2.5, 90.0], &xi, &cdw1).unwrap();
        assert!((out[0] - (30.0 + 65.0)).abs() < 1e-12); // slope -1 per deg below -20°
        assert!((out[1] - 17.5).abs() < 1e-12);
        assert!((out[2] - 18.0).abs() < 1e-12);
        assert!((out[3] - (32.5 + 65.0 * 1.1)).abs() < 1e-9);
    }
}
