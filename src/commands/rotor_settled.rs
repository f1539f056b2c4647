//! `rotorlab rotor-map settled`: at states of the blade-element vehicle's
//! own flight, each departure from trim alone and together, the body held
//! and the rotor settled: the map beside the blade-element rotor
//! ([`sim_core::settled_parts`]). It tells an error in the answer to one
//! departure from one in how the departures combine, which near the
//! retreating blade's stall they do not do by adding (docs/ROTOR_MAP_LOG.md,
//! *Session 27*).

use crate::commands::reference_flight;
use crate::commands::response::InputKind;
use crate::commands::rotor::{vehicle, RotorArgs};
use anyhow::{bail, Context, Result};
use serde::Serialize;
use sim_core::instant::Accelerations;
use sim_core::settled_parts::{increments, Increments};
use sim_core::state::{RATE, VEL};
use sim_core::trim::trimmed_model;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Debug, Clone, clap::Args)]
pub struct SettledArgs {
    /// The map to judge.
    pub map: PathBuf,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// The blade-element response whose states are taken.
    #[arg(long, value_enum, default_value = "lat-step")]
    pub input: InputKind,
    /// Input size (in); default the thesis's 1 in.
    #[arg(long, allow_negative_numbers = true)]
    pub amplitude: Option<f64>,
    /// Level-flight airspeed of the trim the response starts from (kt).
    #[arg(long, default_value_t = 115.0)]
    pub speed: f64,
    /// Times of the flight (s) whose states are taken, comma-separated.
    /// The default is where the map's lateral step leaves its roll-rate
    /// band.
    #[arg(long, value_delimiter = ',', default_value = "2.9")]
    pub at: Vec<f64>,
    /// Revolutions the held rotor settles for at each state.
    #[arg(long, default_value_t = 12)]
    pub settle_revs: usize,
    /// Also write the report here (JSON).
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// One part of one state: both rotors' settled increments from trim.
#[derive(Debug, Clone, Serialize)]
pub struct PartRow {
    pub part: &'static str,
    /// u̇, v̇, ẇ (ft/s²), ṗ, q̇, ṙ (rad/s²), body axes.
    pub blade_element: Accelerations,
    pub map: Accelerations,
}

#[derive(Debug, Clone, Serialize)]
pub struct StateBlock {
    pub time_s: f64,
    /// The flown state's departures from trim: u, v, w (ft/s), p, q, r
    /// (rad/s), body axes.
    pub departures: [f64; 6],
    /// The stick (in, from trim) held while the rotor settles.
    pub stick_in: [f64; 4],
    /// The blade-element accelerations as flown (its rotor not settled),
    /// less its settled trim.
    pub blade_element_as_flown: Accelerations,
    pub parts: Vec<PartRow>,
    /// The tip-path plane's longitudinal and lateral tilt (a1s, b1s, deg,
    /// shaft axes) at the flown state, held and settled: the quasi-static
    /// flapping each rotor's flap dynamics go to. Beside the
    /// blade-element's as flown, it tells an error in where the map's
    /// flapping goes from one in how it gets there.
    pub tip_path_plane: TipPathPlaneRow,
}

#[derive(Debug, Clone, Serialize)]
pub struct TipPathPlaneRow {
    pub blade_element_as_flown: [f64; 2],
    pub blade_element: [f64; 2],
    pub map: [f64; 2],
}

#[derive(Debug, Clone, Serialize)]
pub struct SettledReport {
    pub input: String,
    pub amplitude_in: f64,
    pub airspeed_kt: f64,
    pub states: Vec<StateBlock>,
}

impl SettledReport {
    pub fn table(&self) -> String {
        let d = f64::to_degrees;
        let mut s = format!(
            "settled increments from trim, body held at the blade-element {} ({} in) at {} kt; \
             ṗ q̇ ṙ in deg/s², ẇ in ft/s², body axes (blade-element / map)\n",
            self.input, self.amplitude_in, self.airspeed_kt
        );
        for b in &self.states {
            let x = &b.departures;
            let _ = writeln!(
                s,
                "t {:.3} s: Δu Δv Δw {:+.2} {:+.2} {:+.2} ft/s, Δp Δq Δr {:+.2} {:+.2} {:+.2} deg/s; \
                 blade-element ṗ as flown {:+.2} deg/s²",
                b.time_s,
                x[0],
                x[1],
                x[2],
                d(x[3]),
                d(x[4]),
                d(x[5]),
                d(b.blade_element_as_flown[3])
            );
            // Each quantity's title over the blade-element column of its
            // "blade-element / map" pair, after the part's column.
            let mut header = format!("  {:<PART_COLUMN$}", "part");
            for (k, title) in ["ṗ", "q̇", "ṙ", "ẇ"].into_iter().enumerate() {
                // " be" first; " / map be" between the pairs.
                let gap = if k == 0 { 1 + NUMBER } else { 3 + 2 * NUMBER };
                header += &" ".repeat(gap - shown_width(title));
                header += title;
            }
            s.push_str(&header);
            s.push('\n');
            for r in &b.parts {
                let (be, m) = (&r.blade_element, &r.map);
                let _ = write!(s, "  {:<PART_COLUMN$}", r.part);
                for (x, y) in [
                    (d(be[3]), d(m[3])),
                    (d(be[4]), d(m[4])),
                    (d(be[5]), d(m[5])),
                    (be[2], m[2]),
                ] {
                    let _ = write!(s, " {x:>NUMBER$.2} /{y:>NUMBER$.2}");
                }
                s.push('\n');
            }
            let t = &b.tip_path_plane;
            let _ = writeln!(
                s,
                "  tip-path plane a1s b1s (deg), all held and settled: blade-element {:+.3} {:+.3} \
                 (as flown {:+.3} {:+.3}) / map {:+.3} {:+.3}",
                t.blade_element[0],
                t.blade_element[1],
                t.blade_element_as_flown[0],
                t.blade_element_as_flown[1],
                t.map[0],
                t.map[1]
            );
        }
        s
    }
}

/// Width of the settled table's part column, and of each number in it.
const PART_COLUMN: usize = 16;
const NUMBER: usize = 8;

/// How many columns `s` takes on a terminal: its characters less the
/// combining marks (q̇ is q and a combining dot, one column).
fn shown_width(s: &str) -> usize {
    s.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

pub fn run(a: &SettledArgs) -> Result<SettledReport> {
    if !(1..=200).contains(&a.settle_revs) {
        bail!(
            "--settle-revs must be between 1 and 200, got {}",
            a.settle_revs
        );
    }
    if let Some(t) =
        a.at.iter()
            .find(|t| !(t.is_finite() && (0.0..=60.0).contains(*t)))
    {
        bail!("--at times must be between 0 and 60 s, got {t}");
    }
    let amplitude_in = reference_flight::amplitude(a.amplitude)?;
    let mut map = vehicle(&a.config, &RotorArgs::map(&a.map))?;
    let last = a.at.iter().fold(0.0f64, |m, t| m.max(*t));
    let flight = reference_flight::fly(&a.config, a.speed, a.input, a.amplitude, last)?;
    // Both rotors are placed at the blade-element trim: the states taken
    // are its own, and the map's increments are from the same point.
    map.trim = flight.trim.stick;
    let models = [
        trimmed_model(&flight.params, &flight.trim),
        trimmed_model(&map, &flight.trim),
    ];
    let trim_state = flight.trim.state;
    let mut states = Vec::new();
    for &t in &a.at {
        let k = ((t / flight.dt).round() as usize).min(flight.steps.len() - 1);
        let step = &flight.steps[k];
        eprintln!("settling both rotors at t = {:.3} s", k as f64 * flight.dt);
        let [be, mp] = [&models[0], &models[1]].map(|m| {
            increments(m, &step.state, &step.stick, a.settle_revs)
                .with_context(|| format!("at t = {t} s"))
        });
        let (be, mp) = (be?, mp?);
        // The tip-path plane of the part with every departure.
        let all = |i: &Increments| -> [f64; 2] {
            i.parts
                .iter()
                .zip(&i.tip_path_plane)
                .find(|((name, _), _)| *name == "all")
                .map_or([f64::NAN; 2], |(_, t)| t.map(f64::to_degrees))
        };
        let tip_path_plane = TipPathPlaneRow {
            blade_element_as_flown: [step.outputs.tpp[1], step.outputs.tpp[2]].map(f64::to_degrees),
            blade_element: all(&be),
            map: all(&mp),
        };
        let as_flown = step.outputs.accelerations();
        let x = |i: usize| step.state.x[i] - trim_state.x[i];
        states.push(StateBlock {
            time_s: k as f64 * flight.dt,
            departures: [
                x(VEL),
                x(VEL + 1),
                x(VEL + 2),
                x(RATE),
                x(RATE + 1),
                x(RATE + 2),
            ],
            stick_in: [
                step.stick.lat,
                step.stick.lon,
                step.stick.col,
                step.stick.ped,
            ],
            blade_element_as_flown: std::array::from_fn(|i| as_flown[i] - be.at_trim[i]),
            parts: be
                .parts
                .iter()
                .zip(&mp.parts)
                .map(|((part, b), (_, m))| PartRow {
                    part,
                    blade_element: *b,
                    map: *m,
                })
                .collect(),
            tip_path_plane,
        });
    }
    let report = SettledReport {
        input: format!("{:?}", a.input),
        amplitude_in,
        airspeed_kt: a.speed,
        states,
    };
    if let Some(path) = &a.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::shown_width;

    #[test]
    fn a_combining_dot_takes_no_column() {
        assert_eq!(shown_width("ṗ"), 1);
        assert_eq!(shown_width("q̇"), 1);
        assert_eq!(shown_width("part"), 4);
    }
}
