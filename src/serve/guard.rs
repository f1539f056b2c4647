//! The model's guard on pilot input: the boundary where samples from
//! another process become controls. A sample with any NaN or infinite
//! axis is rejected whole (the last valid input stays); an axis that would
//! put the total stick (trim + input) beyond its stop is clamped to the
//! stop. Both are counted and flagged; neither reaches the model unseen.

use sim_core::controls::Rigging;
use sim_core::Stick;

/// What the guard made of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    Accepted(Stick),
    Clamped(Stick),
    Rejected,
}

#[derive(Debug, Clone)]
pub struct StickGuard {
    /// (low, high) stops of each axis in inches, lat lon col ped.
    stops: [(f64, f64); 4],
    pub rejected: u64,
    pub clamped: u64,
}

impl StickGuard {
    pub fn new(r: &Rigging) -> StickGuard {
        StickGuard {
            stops: [r.lat.stops(), r.lon.stops(), r.col.stops(), r.ped.stops()],
            rejected: 0,
            clamped: 0,
        }
    }

    /// Check `input` (inches from `trim`).
    pub fn check(&mut self, input: [f64; 4], trim: Stick) -> Verdict {
        if input.iter().any(|v| !v.is_finite()) {
            self.rejected += 1;
            return Verdict::Rejected;
        }
        let t = [trim.lat, trim.lon, trim.col, trim.ped];
        let mut out = input;
        let mut clamped = false;
        for a in 0..4 {
            let (lo, hi) = self.stops[a];
            let total = t[a] + input[a];
            if total < lo || total > hi {
                out[a] = total.clamp(lo, hi) - t[a];
                clamped = true;
            }
        }
        let [lat, lon, col, ped] = out;
        let s = Stick { lat, lon, col, ped };
        if clamped {
            self.clamped += 1;
            Verdict::Clamped(s)
        } else {
            Verdict::Accepted(s)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 115 kt trim, roughly.
    const TRIM: Stick = Stick {
        lat: 4.7,
        lon: 4.3,
        col: 10.5,
        ped: 2.6,
    };

    fn guard() -> StickGuard {
        let p = sim_core::config::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/configs/psh.toml"
        )))
        .unwrap();
        StickGuard::new(&p.rigging)
    }

    #[test]
    fn inside_the_stops_passes_bit_for_bit() {
        let mut g = guard();
        let trim = TRIM;
        let v = [0.1 + 0.2, -1.0 / 3.0, 0.5, -0.25];
        let Verdict::Accepted(s) = g.check(v, trim) else {
            panic!()
        };
        assert_eq!([s.lat, s.lon, s.col, s.ped], v);
    }

    #[test]
    fn nan_is_rejected_and_beyond_stop_is_clamped_and_both_counted() {
        let mut g = guard();
        let trim = TRIM;
        assert_eq!(g.check([f64::NAN, 0.0, 0.0, 0.0], trim), Verdict::Rejected);
        assert_eq!(
            g.check([0.0, f64::INFINITY, 0.0, 0.0], trim),
            Verdict::Rejected
        );
        let Verdict::Clamped(s) = g.check([0.0, 0.0, 50.0, 0.0], trim) else {
            panic!()
        };
        let (_, hi) = g.stops[2];
        assert!((trim.col + s.col - hi).abs() < 1e-12);
        assert_eq!((g.rejected, g.clamped), (2, 1));
    }
}
