//! `rotorlab rotor-map drive`: the map's rotor driven along the
//! blade-element model's own response ([`sim_core::drive`]). The body
//! follows the blade-element run; the map marches only its rotor states.
//! The two models' body accelerations at the same states are then the
//! error of the rotor model alone, before the body's dynamics amplify it
//! (docs/ROTOR_MAP_LOG.md, "Session 14: driven").

use crate::commands::reference_flight;
use crate::commands::response::InputKind;
use crate::commands::rotor::{vehicle, RotorArgs};
use crate::plot::{panels, Panel, Series};
use anyhow::{bail, Context, Result};
use serde::Serialize;
use sim_core::drive::{drive, FlapSource, Sample};
use sim_core::Outputs;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Debug, Clone, clap::Args)]
pub struct DriveArgs {
    /// The map to drive.
    pub map: PathBuf,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// The blade-element response the map is driven along.
    #[arg(long, value_enum, default_value = "pedal-doublet")]
    pub input: InputKind,
    /// Input size (in); default the thesis's 1 in. Negative flies the
    /// mirror input, so a run at +A and one at −A separate the part of
    /// an error even in the input from the odd.
    #[arg(long, allow_negative_numbers = true)]
    pub amplitude: Option<f64>,
    /// Level-flight airspeed of the trim the response starts from (kt).
    #[arg(long, default_value_t = 115.0)]
    pub speed: f64,
    /// Length of the drive (s).
    #[arg(long, default_value_t = 5.0)]
    pub seconds: f64,
    /// Put the blade-element tip-path plane (and its rate) into the map's
    /// flap state at every step instead of marching it: what is left is
    /// the error of the quasi-static loads and the lag modes.
    #[arg(long)]
    pub reference_flapping: bool,
    /// Write every sample here (CSV): both models' one-revolution means.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Draw both models' angular accelerations and tip-path planes here (SVG).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// The quantities compared: name, unit, and how to read them from the
/// outputs (angles and angular accelerations in degrees).
/// Then some of the loads behind them: the hub's moments and forces (body
/// axes, about the hub, as each model reports them; `Outputs::hub_moment`
/// and `hub_force`: a roll acceleration error splits into the hub's own
/// moment and its side force on the hub's height), the
/// fuselage's yaw moment and the tail rotor's thrust, and the induced
/// inflow (the airframe sees the main rotor's wake, so a difference there
/// is the rotor's too).
const QUANTITIES: [(&str, &str); N_QUANTITIES] = [
    ("roll acceleration", "deg/s²"),
    ("pitch acceleration", "deg/s²"),
    ("yaw acceleration", "deg/s²"),
    ("u acceleration", "ft/s²"),
    ("v acceleration", "ft/s²"),
    ("w acceleration", "ft/s²"),
    ("tip-path plane a1s", "deg"),
    ("tip-path plane b1s", "deg"),
    ("hub roll moment", "ft·lb"),
    ("hub pitch moment", "ft·lb"),
    ("hub yaw moment", "ft·lb"),
    ("hub side force", "lb"),
    ("hub vertical force", "lb"),
    ("fuselage yaw moment", "ft·lb"),
    ("tail rotor thrust", "lb"),
    ("induced inflow", "ratio"),
];
const N_QUANTITIES: usize = 16;

fn values(o: &Outputs) -> [f64; N_QUANTITIES] {
    let d = f64::to_degrees;
    let (w, v) = (o.body_ang_accel, o.body_accel);
    [
        d(w.x),
        d(w.y),
        d(w.z),
        v.x,
        v.y,
        v.z,
        d(o.tpp[1]),
        d(o.tpp[2]),
        o.hub_moment.x,
        o.hub_moment.y,
        o.hub_moment.z,
        o.hub_force.y,
        o.hub_force.z,
        o.fuselage.moment.z,
        o.tail_rotor.thrust,
        o.lambda_induced,
    ]
}

#[derive(Debug, Clone, Serialize)]
pub struct Difference {
    pub quantity: &'static str,
    pub unit: &'static str,
    /// Largest |map − blade-element| of the one-revolution means, and when.
    pub worst: f64,
    pub at_s: f64,
    /// When |map − blade-element| first exceeds a tenth of the largest
    /// |blade-element| one-revolution mean of the same quantity.
    pub tenth_from_s: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct DriveReport {
    pub input: String,
    pub amplitude_in: f64,
    pub airspeed_kt: f64,
    pub reference_flapping: bool,
    pub differences: Vec<Difference>,
}

impl DriveReport {
    pub fn table(&self) -> String {
        let mut s = format!(
            "map driven along the blade-element {} ({} in) at {} kt{} (one-revolution means, map − blade-element):\n",
            self.input,
            self.amplitude_in,
            self.airspeed_kt,
            if self.reference_flapping {
                ", its flap state the blade-element tip-path plane"
            } else {
                ""
            }
        );
        for d in &self.differences {
            let _ = write!(
                s,
                "  {:<22} {:>8.3} {:<7} at {:.2} s",
                d.quantity, d.worst, d.unit, d.at_s
            );
            match d.tenth_from_s {
                Some(t) => {
                    let _ = write!(s, "; past a tenth of its peak from {t:.2} s");
                }
                None => s.push_str("; within a tenth of its peak"),
            }
            s.push('\n');
        }
        s
    }
}

/// Centred means over `window` samples (fewer at the ends).
fn running_mean(x: &[f64], window: usize) -> Vec<f64> {
    let mut sum = vec![0.0; x.len() + 1];
    for (i, v) in x.iter().enumerate() {
        sum[i + 1] = sum[i] + v;
    }
    let half = window / 2;
    (0..x.len())
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(x.len()));
            (sum[hi] - sum[lo]) / (hi - lo) as f64
        })
        .collect()
}

pub fn run(a: &DriveArgs) -> Result<DriveReport> {
    if !(a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 600.0) {
        bail!("--seconds must be between 0 and 600 s, got {}", a.seconds);
    }
    let amplitude_in = reference_flight::amplitude(a.amplitude)?;
    let mut map = vehicle(&a.config, &RotorArgs::map(&a.map))?;
    let flight = reference_flight::fly(&a.config, a.speed, a.input, a.amplitude, a.seconds)?;
    let (be, dt) = (&flight.params, flight.dt);
    map.trim = flight.trim.stick;
    let samples: Vec<Sample> = flight
        .steps
        .iter()
        .map(|s| Sample {
            state: s.state,
            stick: s.stick,
            tpp: s.outputs.tpp,
        })
        .collect();
    let reference: Vec<[f64; N_QUANTITIES]> =
        flight.steps.iter().map(|s| values(&s.outputs)).collect();
    eprintln!("driving the map along it");
    let flap = if a.reference_flapping {
        FlapSource::Reference
    } else {
        FlapSource::Own
    };
    let driven: Vec<[f64; N_QUANTITIES]> = drive(&map, &samples, flap)
        .context("driving the map")?
        .iter()
        .map(values)
        .collect();

    let per_rev = (std::f64::consts::TAU / (be.rotor.nominal_speed * dt)).round() as usize;
    let time: Vec<f64> = samples.iter().map(|s| s.state.time).collect();
    let column = |rows: &[[f64; N_QUANTITIES]], j: usize| {
        running_mean(&rows.iter().map(|r| r[j]).collect::<Vec<_>>(), per_rev)
    };
    let mut means = Vec::new();
    let mut differences = Vec::new();
    for (j, (quantity, unit)) in QUANTITIES.iter().enumerate() {
        let (b, mm) = (column(&reference, j), column(&driven, j));
        let diff: Vec<f64> = mm.iter().zip(&b).map(|(x, y)| x - y).collect();
        let (k, worst) = diff.iter().enumerate().fold((0, 0.0f64), |acc, (k, v)| {
            if v.abs() > acc.1.abs() {
                (k, *v)
            } else {
                acc
            }
        });
        let peak = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let tenth_from_s = diff
            .iter()
            .position(|d| d.abs() > 0.1 * peak)
            .map(|k| time[k]);
        differences.push(Difference {
            quantity,
            unit,
            worst,
            at_s: time[k],
            tenth_from_s,
        });
        means.push((b, mm));
    }
    if let Some(path) = &a.csv {
        let mut s = String::from("time_s");
        for (q, unit) in QUANTITIES {
            let name = q.replace([' ', '-'], "_");
            let unit = unit.replace("/s²", "_per_s2").replace('·', "_");
            let _ = write!(s, ",{name}_blade_element_{unit},{name}_map_{unit}");
        }
        s.push('\n');
        for (k, t) in time.iter().enumerate() {
            let _ = write!(s, "{t:.6}");
            for (b, mm) in &means {
                let _ = write!(s, ",{:.6},{:.6}", b[k], mm[k]);
            }
            s.push('\n');
        }
        std::fs::write(path, s).with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let Some(path) = &a.plot {
        let panel = |j: usize| {
            let pts = |v: &[f64]| time.iter().copied().zip(v.iter().copied()).collect();
            Panel {
                y_label: format!("{} ({})", QUANTITIES[j].0, QUANTITIES[j].1),
                series: vec![
                    Series::line("blade-element", pts(&means[j].0)),
                    Series::line("map, driven", pts(&means[j].1)),
                ],
            }
        };
        let title = format!(
            "map driven along the blade-element {:?} ({} in), {} kt (one-revolution means)",
            a.input, amplitude_in, a.speed
        );
        panels(path, &title, "time (s)", &[0, 1, 2, 6, 7].map(panel))?;
    }
    Ok(DriveReport {
        input: format!("{:?}", a.input),
        amplitude_in,
        airspeed_kt: a.speed,
        reference_flapping: a.reference_flapping,
        differences,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bad input size is refused by name before the map is read or a
    /// trim flown (the map named here does not exist, so getting past the
    /// check would fail differently).
    #[test]
    fn a_bad_amplitude_is_refused_before_the_work() {
        let args = |amplitude| DriveArgs {
            map: PathBuf::from("no-such.rmap"),
            config: PathBuf::from("configs/psh.toml"),
            input: InputKind::LatStep,
            amplitude,
            speed: 115.0,
            seconds: 1.0,
            reference_flapping: false,
            csv: None,
            plot: None,
        };
        for bad in [f64::NAN, f64::INFINITY] {
            let e = format!("{:#}", run(&args(Some(bad))).unwrap_err());
            assert!(
                e.contains("`amplitude` must be a finite number"),
                "{bad}: {e}"
            );
        }
        let e = format!("{:#}", run(&args(Some(-0.5))).unwrap_err());
        assert!(
            e.contains("no-such.rmap") && !e.contains("amplitude"),
            "{e}"
        );
    }
}
