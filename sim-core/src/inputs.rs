//! Standard control-input shapes, as functions of time (inches of stick).
//!
//! One module for the analysis commands and the scripted pilot station:
//! impulse, step with rise and fall, doublet, 3-2-1-1, chirp, ramp and a
//! piecewise-linear table (the thesis's `ipulse`, `istep`, `idoublet`).

/// A shape of stick displacement against time.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Shape {
    /// A rectangular pulse of `amplitude` for `width` seconds from `delay`.
    Impulse {
        delay: f64,
        amplitude: f64,
        width: f64,
    },
    /// Up over `rise`, hold until `delay + duration`, down over `fall`.
    Step {
        delay: f64,
        amplitude: f64,
        duration: f64,
        rise: f64,
        fall: f64,
    },
    /// A step of +amplitude, `gap` seconds, then −amplitude, each `duration` long.
    Doublet {
        delay: f64,
        amplitude: f64,
        duration: f64,
        rise: f64,
        fall: f64,
        gap: f64,
    },
    /// Alternating steps 3, 2, 1, 1 units of `unit` seconds long.
    ThreeTwoOneOne {
        delay: f64,
        amplitude: f64,
        unit: f64,
    },
    /// A sine sweep from `f0` to `f1` rad/s over `duration`, exponential in
    /// frequency, with a half-cosine fade in and out of `fade` seconds.
    Chirp {
        delay: f64,
        amplitude: f64,
        duration: f64,
        f0: f64,
        f1: f64,
        fade: f64,
    },
    /// A ramp from 0 to `amplitude` over `duration`, then held.
    Ramp {
        delay: f64,
        amplitude: f64,
        duration: f64,
    },
    /// Linear between `(time, value)` points, held beyond them.
    Table { points: Vec<(f64, f64)> },
}

/// Trapezoid: 0 before `t0`, 1 between `t0 + rise` and `t1`, 0 after `t1 + fall`.
fn trapezoid(t: f64, t0: f64, rise: f64, t1: f64, fall: f64) -> f64 {
    if t < t0 || t > t1 + fall {
        0.0
    } else if t < t0 + rise {
        if rise > 0.0 {
            (t - t0) / rise
        } else {
            1.0
        }
    } else if t <= t1 {
        1.0
    } else if fall > 0.0 {
        1.0 - (t - t1) / fall
    } else {
        0.0
    }
}

impl Shape {
    /// Stick displacement (inches) at time `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Shape::Impulse {
                delay,
                amplitude,
                width,
            } => {
                if t >= delay && t < delay + width {
                    amplitude
                } else {
                    0.0
                }
            }
            Shape::Step {
                delay,
                amplitude,
                duration,
                rise,
                fall,
            } => amplitude * trapezoid(t, delay, rise, delay + duration, fall),
            Shape::Doublet {
                delay,
                amplitude,
                duration,
                rise,
                fall,
                gap,
            } => {
                let second = delay + duration + fall + gap;
                amplitude
                    * (trapezoid(t, delay, rise, delay + duration, fall)
                        - trapezoid(t, second, rise, second + duration, fall))
            }
            Shape::ThreeTwoOneOne {
                delay,
                amplitude,
                unit,
            } => {
                let k = (t - delay) / unit;
                if !(0.0..7.0).contains(&k) {
                    0.0
                } else if k < 3.0 {
                    amplitude
                } else if k < 5.0 {
                    -amplitude
                } else if k < 6.0 {
                    amplitude
                } else {
                    -amplitude
                }
            }
            Shape::Chirp {
                delay,
                amplitude,
                duration,
                f0,
                f1,
                fade,
            } => {
                let tau = t - delay;
                if tau < 0.0 || tau > duration {
                    return 0.0;
                }
                // Phase of an exponential sweep: ∫ f0 (f1/f0)^(s/T) ds.
                let k = (f1 / f0).ln() / duration;
                let phase = f0 * ((k * tau).exp() - 1.0) / k;
                let env = |x: f64| {
                    if fade > 0.0 && x < fade {
                        0.5 * (1.0 - (std::f64::consts::PI * x / fade).cos())
                    } else {
                        1.0
                    }
                };
                amplitude * env(tau) * env(duration - tau) * phase.sin()
            }
            Shape::Ramp {
                delay,
                amplitude,
                duration,
            } => {
                if t < delay {
                    0.0
                } else if duration > 0.0 {
                    amplitude * ((t - delay) / duration).min(1.0)
                } else {
                    amplitude
                }
            }
            Shape::Table { ref points } => {
                if points.is_empty() {
                    return 0.0;
                }
                if t <= points[0].0 {
                    return points[0].1;
                }
                for w in points.windows(2) {
                    let ((t0, v0), (t1, v1)) = (w[0], w[1]);
                    if t <= t1 {
                        return if t1 > t0 {
                            v0 + (v1 - v0) * (t - t0) / (t1 - t0)
                        } else {
                            v1
                        };
                    }
                }
                points[points.len() - 1].1
            }
        }
    }

    /// Checks a shape for impossible parameters, naming the first one.
    pub fn validate(&self) -> Result<(), String> {
        let finite = |name: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("`{name}` must be a finite number"))
            }
        };
        let nonneg = |name: &str, v: f64| {
            if v >= 0.0 {
                Ok(())
            } else {
                Err(format!("`{name}` must not be negative, got {v}"))
            }
        };
        match *self {
            Shape::Impulse {
                delay,
                amplitude,
                width,
            } => {
                finite("amplitude", amplitude)?;
                nonneg("delay", delay)?;
                nonneg("width", width)
            }
            Shape::Step {
                delay,
                amplitude,
                duration,
                rise,
                fall,
            }
            | Shape::Doublet {
                delay,
                amplitude,
                duration,
                rise,
                fall,
                ..
            } => {
                finite("amplitude", amplitude)?;
                for (n, v) in [
                    ("delay", delay),
                    ("duration", duration),
                    ("rise", rise),
                    ("fall", fall),
                ] {
                    nonneg(n, v)?;
                }
                if let Shape::Doublet { gap, .. } = self {
                    nonneg("gap", *gap)?;
                }
                Ok(())
            }
            Shape::ThreeTwoOneOne {
                delay,
                amplitude,
                unit,
            } => {
                finite("amplitude", amplitude)?;
                nonneg("delay", delay)?;
                if unit > 0.0 {
                    Ok(())
                } else {
                    Err("`unit` must be positive".into())
                }
            }
            Shape::Chirp {
                delay,
                amplitude,
                duration,
                f0,
                f1,
                fade,
            } => {
                finite("amplitude", amplitude)?;
                nonneg("delay", delay)?;
                nonneg("fade", fade)?;
                if !(duration > 0.0 && f0 > 0.0 && f1 > 0.0) {
                    return Err("`duration`, `f0` and `f1` must be positive".into());
                }
                Ok(())
            }
            Shape::Ramp {
                delay,
                amplitude,
                duration,
            } => {
                finite("amplitude", amplitude)?;
                nonneg("delay", delay)?;
                nonneg("duration", duration)
            }
            Shape::Table { ref points } => {
                for (k, w) in points.windows(2).enumerate() {
                    if !(w[1].0 >= w[0].0) {
                        return Err(format!("table times must not decrease (point {})", k + 1));
                    }
                }
                if points.iter().any(|p| !p.0.is_finite() || !p.1.is_finite()) {
                    return Err("table points must be finite".into());
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Shape;

    #[test]
    fn thesis_lateral_step() {
        // Lat_Step.exc: 1 in for 2.5 s, 0.025 s delay, rise and fall.
        let s = Shape::Step {
            delay: 0.025,
            amplitude: 1.0,
            duration: 2.5,
            rise: 0.025,
            fall: 0.025,
        };
        assert_eq!(s.value(0.0), 0.0);
        assert!((s.value(0.0375) - 0.5).abs() < 1e-12);
        assert_eq!(s.value(1.0), 1.0);
        assert!((s.value(2.5375) - 0.5).abs() < 1e-12);
        assert_eq!(s.value(3.0), 0.0);
    }

    #[test]
    fn doublet_is_antisymmetric_and_3211_integrates_to_one_unit() {
        let d = Shape::Doublet {
            delay: 0.0,
            amplitude: 1.0,
            duration: 1.5,
            rise: 0.0,
            fall: 0.0,
            gap: 0.0,
        };
        assert_eq!(d.value(0.5), 1.0);
        assert_eq!(d.value(2.0), -1.0);
        let s = Shape::ThreeTwoOneOne {
            delay: 0.0,
            amplitude: 1.0,
            unit: 1.0,
        };
        let area: f64 = (0..7000)
            .map(|k| s.value(k as f64 * 1e-3 + 5e-4) * 1e-3)
            .sum();
        assert!((area - 1.0).abs() < 1e-9, "{area}");
    }

    #[test]
    fn chirp_sweeps_and_table_interpolates() {
        let c = Shape::Chirp {
            delay: 0.0,
            amplitude: 1.0,
            duration: 60.0,
            f0: 0.3,
            f1: 12.0,
            fade: 2.0,
        };
        assert!(c.validate().is_ok());
        assert!(c.value(30.0).abs() <= 1.0 && c.value(-1.0) == 0.0 && c.value(0.0) == 0.0);
        let t = Shape::Table {
            points: vec![(0.0, 0.0), (1.0, 2.0), (2.0, 2.0)],
        };
        assert_eq!(t.value(0.5), 1.0);
        assert_eq!(t.value(5.0), 2.0);
        assert!(Shape::Table {
            points: vec![(1.0, 0.0), (0.0, 1.0)]
        }
        .validate()
        .is_err());
    }
}
