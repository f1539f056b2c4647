//! Raw joystick axis to stick inches, as pure functions: calibration,
//! inversion, deadband, expo, then travel. And the force-trim system:
//! beep trim moves the trim point at a fixed rate; trim release (on the
//! button's release) moves it to where the stick is, and the axis is then
//! held there until the spring-centred joystick comes back to centre, so
//! the aircraft does not jump.

/// How one joystick axis maps to one stick axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisMap {
    pub invert: bool,
    /// Raw readings at full low, centre and full high deflection.
    pub raw_min: f64,
    pub raw_centre: f64,
    pub raw_max: f64,
    /// Fraction of half-travel around centre that reads as zero.
    pub deadband: f64,
    /// 0 linear, 1 pure cubic: y = (1 − e)·x + e·x³.
    pub expo: f64,
    /// Stick inches at full deflection from centre.
    pub travel_in: f64,
}

impl AxisMap {
    /// Raw reading to −1..1 about the calibrated centre (clamped).
    pub fn normalise(&self, raw: f64) -> f64 {
        if !raw.is_finite() {
            return 0.0;
        }
        let x = if raw >= self.raw_centre {
            let span = self.raw_max - self.raw_centre;
            if span > 0.0 {
                (raw - self.raw_centre) / span
            } else {
                0.0
            }
        } else {
            let span = self.raw_centre - self.raw_min;
            if span > 0.0 {
                (raw - self.raw_centre) / span
            } else {
                0.0
            }
        };
        let x = x.clamp(-1.0, 1.0);
        if self.invert {
            -x
        } else {
            x
        }
    }

    /// Deadband, rescaled so that full deflection is still 1.
    pub fn deadband(&self, x: f64) -> f64 {
        let db = self.deadband.clamp(0.0, 0.99);
        if x.abs() <= db {
            0.0
        } else {
            x.signum() * (x.abs() - db) / (1.0 - db)
        }
    }

    pub fn expo(&self, x: f64) -> f64 {
        let e = self.expo.clamp(0.0, 1.0);
        (1.0 - e) * x + e * x * x * x
    }

    /// Raw reading to inches of pilot input about the trim point.
    pub fn inches(&self, raw: f64) -> f64 {
        self.travel_in * self.expo(self.deadband(self.normalise(raw)))
    }

    /// Whether the joystick is back in its deadband (at centre).
    pub fn centred(&self, raw: f64) -> bool {
        self.deadband(self.normalise(raw)) == 0.0
    }
}

/// Trim buttons held this frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrimButtons {
    pub release: bool,
    pub fwd: bool,
    pub aft: bool,
    pub left: bool,
    pub right: bool,
}

/// The station-side trim: an offset added to the joystick deflection.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrimState {
    /// Inches added to the deflection: lat, lon, col, ped.
    pub offset: [f64; 4],
    /// Axis held at the offset until the joystick re-centres.
    pub holding: [bool; 4],
    release_was_down: bool,
}

impl TrimState {
    /// Pilot inches for this frame from the deflection (inches) of each
    /// axis, whether each is centred, the buttons and the beep rate.
    pub fn update(
        &mut self,
        deflection: [f64; 4],
        centred: [bool; 4],
        b: TrimButtons,
        beep_in_per_s: f64,
        dt: f64,
    ) -> [f64; 4] {
        let beep = beep_in_per_s * dt;
        if b.fwd {
            self.offset[1] += beep;
        }
        if b.aft {
            self.offset[1] -= beep;
        }
        if b.right {
            self.offset[0] += beep;
        }
        if b.left {
            self.offset[0] -= beep;
        }
        // Trim is set on the release of the button, for the cyclic only.
        if self.release_was_down && !b.release {
            for a in 0..2 {
                if !centred[a] {
                    self.offset[a] += deflection[a];
                    self.holding[a] = true;
                }
            }
        }
        self.release_was_down = b.release;
        let mut out = [0.0; 4];
        for a in 0..4 {
            if self.holding[a] && centred[a] {
                self.holding[a] = false;
            }
            out[a] = self.offset[a] + if self.holding[a] { 0.0 } else { deflection[a] };
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> AxisMap {
        AxisMap {
            invert: false,
            raw_min: -1.0,
            raw_centre: 0.0,
            raw_max: 1.0,
            deadband: 0.1,
            expo: 0.0,
            travel_in: 5.0,
        }
    }

    #[test]
    fn full_deflection_is_full_travel_and_centre_is_zero() {
        let m = map();
        assert_eq!(m.inches(1.0), 5.0);
        assert_eq!(m.inches(-1.0), -5.0);
        assert_eq!(m.inches(0.05), 0.0);
        assert_eq!(m.inches(2.0), 5.0, "beyond calibration clamps");
        assert_eq!(m.inches(f64::NAN), 0.0, "a NaN reading is centre");
        // Deadband rescales: halfway between deadband and full is half travel.
        assert!((m.inches(0.55) - 2.5).abs() < 1e-12);
    }

    #[test]
    fn inversion_expo_and_asymmetric_calibration() {
        let mut m = map();
        m.invert = true;
        assert_eq!(m.inches(1.0), -5.0);
        m.invert = false;
        m.deadband = 0.0;
        m.expo = 1.0;
        assert!((m.inches(0.5) - 5.0 * 0.125).abs() < 1e-12);
        m.expo = 0.0;
        // A throttle lever reading 0..1 with centre 0.5.
        m.raw_min = 0.0;
        m.raw_centre = 0.5;
        m.raw_max = 1.0;
        assert_eq!(m.inches(0.0), -5.0);
        assert_eq!(m.inches(0.75), 2.5);
    }

    #[test]
    fn beep_trim_moves_the_trim_point_at_its_rate() {
        let mut t = TrimState::default();
        let b = TrimButtons {
            fwd: true,
            ..Default::default()
        };
        for _ in 0..100 {
            t.update([0.0; 4], [true; 4], b, 0.5, 0.01);
        }
        assert!((t.offset[1] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn trim_release_holds_the_stick_until_the_joystick_recentres() {
        let mut t = TrimState::default();
        let none = TrimButtons::default();
        let held = TrimButtons {
            release: true,
            ..Default::default()
        };
        let defl = [1.5, -0.5, 0.0, 0.0];
        let off = [false, false, true, true];
        assert_eq!(t.update(defl, off, held, 0.5, 0.01)[0], 1.5);
        // Button released: the trim point moves to the stick; no jump.
        let out = t.update(defl, off, none, 0.5, 0.01);
        assert_eq!(out[0], 1.5);
        assert_eq!(out[1], -0.5);
        // Joystick springs back through half way: still held.
        let out = t.update([0.7, -0.2, 0.0, 0.0], off, none, 0.5, 0.01);
        assert_eq!(out[0], 1.5);
        // Back at centre: control returns, about the new trim point.
        let out = t.update([0.0; 4], [true; 4], none, 0.5, 0.01);
        assert_eq!(out, [1.5, -0.5, 0.0, 0.0]);
        let out = t.update(
            [0.2, 0.0, 0.0, 0.0],
            [false, true, true, true],
            none,
            0.5,
            0.01,
        );
        assert!((out[0] - 1.7).abs() < 1e-12);
    }
}
