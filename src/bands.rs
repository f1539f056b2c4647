//! The FAA Part 60 short-term response bands (14 CFR Part 60, Appendix C,
//! Table C2A; `../shared/standards/sim-qualification-tolerances.md`), and
//! judging one time history against a reference by them. Used by
//! `rotorlab rotor-map check` (map against blade-element rotor) and
//! `rotorlab compare` (a run against a stored reference).

use anyhow::Result;
use serde::Serialize;
use std::path::Path;

/// Short-term response bands: pitch attitude (deg), pitch rate (deg/s),
/// normal acceleration (g); roll and yaw rate (deg/s, or 10 % of the
/// reference's peak when that is larger). Table C2A gives the pitch part
/// as "±1.5° pitch or ±2°/s pitch rate"; both are judged here, each on its
/// own (the stricter reading: a run passes only if both hold). The roll
/// and yaw rate bands are the table's control-response ones ("roll rate
/// ±10 % or ±3°/s"), read as the wider of the two.
pub const PITCH_DEG: f64 = 1.5;
pub const PITCH_RATE_DPS: f64 = 2.0;
pub const NZ_G: f64 = 0.1;
pub const ROLL_RATE_DPS: f64 = 3.0;
pub const YAW_RATE_DPS: f64 = 2.0;
pub const RATE_FRACTION: f64 = 0.10;

/// A quantity the short-term bands judge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    PitchAttitude,
    PitchRate,
    NormalAcceleration,
    RollRate,
    YawRate,
}

impl Quantity {
    pub const ALL: [Quantity; 5] = [
        Quantity::PitchAttitude,
        Quantity::PitchRate,
        Quantity::NormalAcceleration,
        Quantity::RollRate,
        Quantity::YawRate,
    ];

    /// For people, with the unit.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::PitchAttitude => "pitch attitude (deg)",
            Quantity::PitchRate => "pitch rate (deg/s)",
            Quantity::NormalAcceleration => "normal acceleration (g)",
            Quantity::RollRate => "roll rate (deg/s)",
            Quantity::YawRate => "yaw rate (deg/s)",
        }
    }

    /// The band's half-width, given the reference's largest |value| over
    /// the window (the rate bands widen to 10 % of it).
    pub fn half_width(self, reference_peak: f64) -> f64 {
        match self {
            Quantity::PitchAttitude => PITCH_DEG,
            Quantity::PitchRate => PITCH_RATE_DPS,
            Quantity::NormalAcceleration => NZ_G,
            Quantity::RollRate => ROLL_RATE_DPS.max(RATE_FRACTION * reference_peak),
            Quantity::YawRate => YAW_RATE_DPS.max(RATE_FRACTION * reference_peak),
        }
    }
}

/// One quantity judged over a window.
#[derive(Debug, Clone, Serialize)]
pub struct Band {
    pub quantity: &'static str,
    /// Largest |run − reference| over the window, and when.
    pub worst: f64,
    pub at_s: f64,
    pub band: f64,
    pub pass: bool,
    /// When the difference first left the band.
    pub first_out_s: Option<f64>,
}

impl Band {
    /// One line for people: the worst difference, when, the band and the
    /// verdict.
    pub fn line(&self) -> String {
        format!(
            "{:24} {:8.4} at {:6.3} s (band {:.3}) {}",
            self.quantity,
            self.worst,
            self.at_s,
            self.band,
            match self.first_out_s {
                None => "ok".to_string(),
                Some(t) => format!("OUT from {t:.3} s"),
            }
        )
    }
}

/// Judge `run` against `reference`, sampled together at `time`, by the
/// band of `quantity`. A non-finite difference is outside.
pub fn judge(quantity: Quantity, time: &[f64], run: &[f64], reference: &[f64]) -> Band {
    let n = time.len().min(run.len()).min(reference.len());
    let peak = reference[..n].iter().map(|v| v.abs()).fold(0.0, f64::max);
    let band = quantity.half_width(peak);
    let (mut worst, mut at_s, mut first_out_s) = (0.0f64, 0.0, None);
    for k in 0..n {
        let d = (run[k] - reference[k]).abs();
        if d > worst || !d.is_finite() {
            (worst, at_s) = (d, time[k]);
        }
        let inside = d <= band; // false for NaN too
        if !inside && first_out_s.is_none() {
            first_out_s = Some(time[k]);
        }
    }
    Band {
        quantity: quantity.label(),
        worst,
        at_s,
        band,
        pass: worst <= band,
        first_out_s,
    }
}

/// The earliest exit of a set of judged bands: when, and which quantity.
pub fn first_out(bands: &[Band]) -> Option<(f64, &'static str)> {
    bands
        .iter()
        .filter_map(|b| b.first_out_s.map(|t| (t, b.quantity)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// The earliest exit of a set of judged bands, for a title.
pub fn verdict(bands: &[Band]) -> String {
    first_out(bands).map_or("inside every band".to_string(), |(t, q)| {
        format!("out from {t:.2} s: {q}")
    })
}

/// A band drawn as one closed line: along its upper edge, back along its
/// lower one.
pub fn outline(upper: Vec<(f64, f64)>, lower: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let first = upper.first().copied();
    let mut v = upper;
    v.extend(lower.into_iter().rev());
    v.extend(first);
    v
}

/// A run and its reference sampled together: per judged quantity, the
/// run's trace and the reference's.
pub struct Traces {
    pub time: Vec<f64>,
    pub traces: Vec<(Quantity, Vec<f64>, Vec<f64>)>,
}

impl Traces {
    /// Each quantity judged by its band ([`judge`]).
    pub fn judge(&self) -> Vec<Band> {
        self.traces
            .iter()
            .map(|(q, run, reference)| judge(*q, &self.time, run, reference))
            .collect()
    }

    /// Each judged quantity in its own panel: the run, the reference and
    /// the band about the reference (SVG). `bands` are [`Traces::judge`]'s.
    pub fn plot(
        &self,
        path: &Path,
        title: &str,
        (run_name, reference_name): (&str, &str),
        bands: &[Band],
    ) -> Result<()> {
        use crate::plot::{panels, Panel, Series};
        let trace = |v: &[f64], off: f64| -> Vec<(f64, f64)> {
            self.time
                .iter()
                .zip(v)
                .map(|(&t, &y)| (t, y + off))
                .collect()
        };
        let all: Vec<Panel> = bands
            .iter()
            .zip(&self.traces)
            .map(|(b, (_, run, reference))| Panel {
                y_label: b.quantity.into(),
                series: vec![
                    Series::line(reference_name, trace(reference, 0.0)),
                    Series::line(run_name, trace(run, 0.0)),
                    Series::limit(
                        format!("band ±{:.2}", b.band),
                        outline(trace(reference, b.band), trace(reference, -b.band)),
                    ),
                ],
            })
            .collect();
        panels(path, title, "time (s)", &all)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_band_is_left_where_the_difference_first_exceeds_it() {
        let t = [0.0, 0.1, 0.2, 0.3];
        let reference = [0.0, 10.0, 40.0, 20.0];
        // Roll rate: 10 % of the 40 °/s peak is 4 °/s, wider than 3.
        let b = judge(Quantity::RollRate, &t, &[0.0, 13.0, 44.0, 25.0], &reference);
        assert_eq!(b.band, 4.0);
        assert_eq!((b.worst, b.at_s, b.first_out_s), (5.0, 0.3, Some(0.3)));
        assert!(!b.pass);
        // Pitch rate keeps its 2 °/s whatever the peak.
        let b = judge(
            Quantity::PitchRate,
            &t,
            &[0.0, 11.0, 41.0, 21.0],
            &reference,
        );
        assert!(b.pass && b.band == 2.0 && b.first_out_s.is_none());
        // A NaN is outside.
        let b = judge(
            Quantity::NormalAcceleration,
            &t,
            &[0.0, f64::NAN, 0.0, 0.0],
            &[0.0; 4],
        );
        assert!(!b.pass && b.first_out_s == Some(0.1));
        assert_eq!(verdict(&[b]), "out from 0.10 s: normal acceleration (g)");
    }
}
