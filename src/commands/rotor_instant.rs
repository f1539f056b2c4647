//! `rotorlab rotor-map instant`: how much of each input's answer the body
//! feels at once, the map against the blade-element rotor
//! ([`sim_core::instant`]). A hinged rotor passes a cyclic step to the
//! hub only as its blades flap, so the blade-element rotor answers almost
//! none of it at once; a map that answers part of it at once leads the
//! blade-element response in every fast input (docs/ROTOR_MAP.md,
//! *Accuracy*, "Session 15: at once").

use crate::commands::linearize::level_trim;
use crate::commands::rotor::{vehicle, RotorArgs};
use anyhow::{bail, Context, Result};
use serde::Serialize;
use sim_core::instant::{answer, Accelerations, Input};
use sim_core::trim::trimmed_model;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Debug, Clone, clap::Args)]
pub struct InstantArgs {
    /// The map to judge.
    pub map: PathBuf,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Level-flight airspeed of the trims (kt); each model at its own.
    #[arg(long, default_value_t = 115.0)]
    pub speed: f64,
    /// Revolutions the held rotor settles for after the input moves.
    #[arg(long, default_value_t = 12)]
    pub settle_revs: usize,
    /// Also write the report here (JSON).
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Both models' answers to one input.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub input: &'static str,
    pub blade_element_at_once: Accelerations,
    pub blade_element_settled: Accelerations,
    pub map_at_once: Accelerations,
    pub map_settled: Accelerations,
}

#[derive(Debug, Clone, Serialize)]
pub struct InstantReport {
    pub airspeed_kt: f64,
    /// u̇, v̇, ẇ (ft/s²), ṗ, q̇, ṙ (rad/s²), body axes, per unit input.
    pub rows: Vec<Row>,
}

const NAMES: [&str; 6] = ["u̇", "v̇", "ẇ", "ṗ", "q̇", "ṙ"];

impl InstantReport {
    /// One block per input: each acceleration at once and settled, both
    /// models, and the part of the settled answer felt at once.
    pub fn table(&self) -> String {
        let mut s = format!(
            "at once (rotor states held) and settled (body held, rotor settled) at {} kt; \
             u̇ v̇ ẇ in ft/s², ṗ q̇ ṙ in rad/s², body axes, per unit input\n",
            self.airspeed_kt
        );
        for r in &self.rows {
            let _ = writeln!(
                s,
                "{}\n        blade-element: at once   settled   map: at once   settled",
                r.input
            );
            for (k, name) in NAMES.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "  {:<3} {:>24.4} {:>9.4} {:>14.4} {:>9.4}",
                    name,
                    r.blade_element_at_once[k],
                    r.blade_element_settled[k],
                    r.map_at_once[k],
                    r.map_settled[k]
                );
            }
        }
        s
    }
}

pub fn run(a: &InstantArgs) -> Result<InstantReport> {
    if !(1..=200).contains(&a.settle_revs) {
        bail!(
            "--settle-revs must be between 1 and 200, got {}",
            a.settle_revs
        );
    }
    let be = vehicle(&a.config, &RotorArgs::default())?;
    let map = vehicle(&a.config, &RotorArgs::map(&a.map))?;
    let mut models = Vec::new();
    for (name, p) in [("blade-element", &be), ("map", &map)] {
        eprintln!("trimming the {name} model at {} kt", a.speed);
        let t = level_trim(p, a.speed, p.initial.altitude)
            .with_context(|| format!("{name} trim at {} kt", a.speed))?;
        models.push(trimmed_model(p, &t));
    }
    let mut rows = Vec::new();
    for input in Input::ALL {
        eprintln!("answering {}", input.name());
        let b = answer(&models[0], input, a.settle_revs).context("blade-element")?;
        let m = answer(&models[1], input, a.settle_revs).context("map")?;
        rows.push(Row {
            input: input.name(),
            blade_element_at_once: b.at_once,
            blade_element_settled: b.settled,
            map_at_once: m.at_once,
            map_settled: m.settled,
        });
    }
    let report = InstantReport {
        airspeed_kt: a.speed,
        rows,
    };
    if let Some(path) = &a.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(report)
}
