//! Control rigging: stick inches to swashplate and tail-rotor pitch.
//!
//! Each axis follows the thesis's `cont` group (Figure 12):
//! `out = limit(gain · (pilot + trim) + bias)`. Stick inches are measured
//! from the reference stop (full left, full aft, full down, full left pedal).
//! Trim offsets (Xatrm, …) are kept apart from pilot inputs. The stops
//! in inches are where the limiter engages: `(limit − bias)/gain`.

use crate::error::StepError;

/// One control axis: bias, gain and limiter, all in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisRig {
    pub bias: f64,
    /// rad per inch of stick.
    pub gain: f64,
    pub lower: f64,
    pub upper: f64,
}

impl AxisRig {
    /// Output angle (rad) for a total stick position (inches).
    #[inline]
    pub fn output(&self, stick_in: f64) -> f64 {
        (self.gain * stick_in + self.bias).clamp(self.lower, self.upper)
    }
    /// Stick stops (inches), low then high.
    pub fn stops(&self) -> (f64, f64) {
        let a = (self.lower - self.bias) / self.gain;
        let b = (self.upper - self.bias) / self.gain;
        (a.min(b), a.max(b))
    }
}

/// Stick positions in inches, one per axis.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Stick {
    /// Lateral cyclic, positive right.
    pub lat: f64,
    /// Longitudinal cyclic, positive forward.
    pub lon: f64,
    /// Collective, positive up.
    pub col: f64,
    /// Pedals, positive right.
    pub ped: f64,
}

impl std::ops::Add for Stick {
    type Output = Stick;
    fn add(self, o: Stick) -> Stick {
        Stick {
            lat: self.lat + o.lat,
            lon: self.lon + o.lon,
            col: self.col + o.col,
            ped: self.ped + o.ped,
        }
    }
}

impl Stick {
    pub fn axes(&self) -> [(&'static str, f64); 4] {
        [
            ("lat", self.lat),
            ("lon", self.lon),
            ("col", self.col),
            ("ped", self.ped),
        ]
    }
    /// Rejects NaN or infinite entries.
    pub fn check_finite(&self) -> Result<(), StepError> {
        for (field, value) in self.axes() {
            if !value.is_finite() {
                return Err(StepError::NonFiniteInput { field, value });
            }
        }
        Ok(())
    }
}

/// Pilot inputs for one step: stick displacement (inches) added to the trim
/// offsets.
pub type ControlInputs = Stick;

/// The four rigged axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rigging {
    /// Lateral cyclic A1s.
    pub lat: AxisRig,
    /// Longitudinal cyclic B1s.
    pub lon: AxisRig,
    /// Main-rotor collective θ0.
    pub col: AxisRig,
    /// Tail-rotor collective.
    pub ped: AxisRig,
}

/// Swashplate and tail-rotor outputs (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Swashplate {
    pub collective: f64,
    /// Lateral cyclic: θ = θ0 − A1s cos ψ − B1s sin ψ (ψ from the tail).
    pub a1s: f64,
    pub b1s: f64,
    pub tail_rotor: f64,
}

impl Rigging {
    pub fn apply(&self, total: Stick) -> Swashplate {
        Swashplate {
            collective: self.col.output(total.col),
            a1s: self.lat.output(total.lat),
            b1s: self.lon.output(total.lon),
            tail_rotor: self.ped.output(total.ped),
        }
    }
    /// Clamp each total stick position to its stops.
    pub fn clamp(&self, s: Stick) -> Stick {
        let c = |r: &AxisRig, v: f64| {
            let (a, b) = r.stops();
            v.clamp(a, b)
        };
        Stick {
            lat: c(&self.lat, s.lat),
            lon: c(&self.lon, s.lon),
            col: c(&self.col, s.col),
            ped: c(&self.ped, s.ped),
        }
    }
}

/// The SOLO second-order low-pass on yaw rate (thesis `SOLO283`):
/// ẍ = ω²(u − x) − 2ζω ẋ, u in deg/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrderFilter {
    pub zeta: f64,
    pub omega: f64,
}

impl SecondOrderFilter {
    #[inline]
    pub fn derivative(&self, x: f64, xdot: f64, u: f64) -> (f64, f64) {
        (
            xdot,
            self.omega * self.omega * (u - x) - 2.0 * self.zeta * self.omega * xdot,
        )
    }
}
