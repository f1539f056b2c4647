//! `--rotor blade-element|map FILE`: which main rotor a command flies, and
//! the one place a command loads its vehicle.

use anyhow::{bail, Context, Result};
use sim_core::Params;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Default, clap::Args)]
pub struct RotorArgs {
    /// Main rotor: `blade-element` (the reference), or `map FILE` (a rotor
    /// map built by `rotorlab rotor-map build` from the same config).
    #[arg(long, num_args = 1..=2, value_names = ["KIND", "FILE"])]
    pub rotor: Vec<String>,
}

/// Where an analysis command trims: the vehicle, its rotor and the level
/// flight condition. Shared by `linearize`, `response` and `freq`.
#[derive(Debug, Clone, clap::Args)]
pub struct TrimPointArgs {
    #[command(flatten)]
    pub rotor: RotorArgs,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Equivalent airspeed of the level trim (kt).
    #[arg(long, default_value_t = 115.0)]
    pub speed: f64,
    /// Altitude of the trim (ft); default the config's initial altitude.
    #[arg(long)]
    pub altitude_ft: Option<f64>,
}

impl TrimPointArgs {
    /// The thesis's point, 115 kt at the config's altitude, for `config`
    /// on the blade-element rotor.
    pub fn thesis(config: PathBuf) -> TrimPointArgs {
        TrimPointArgs {
            rotor: RotorArgs::default(),
            config,
            speed: 115.0,
            altitude_ft: None,
        }
    }

    /// The vehicle with its chosen rotor, and the trim's altitude (ft).
    pub fn vehicle(&self) -> Result<(Params, f64)> {
        let p = vehicle(&self.config, &self.rotor)?;
        let altitude = self.altitude(&p);
        Ok((p, altitude))
    }

    /// The trim's altitude (ft) for vehicle `p`: `--altitude-ft`, else
    /// the config's initial altitude.
    pub fn altitude(&self, p: &Params) -> f64 {
        self.altitude_ft.unwrap_or(p.initial.altitude)
    }
}

/// The rotor a command line asked for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RotorChoice {
    BladeElement,
    Map(PathBuf),
}

impl RotorArgs {
    /// `--rotor map FILE`, for a command that takes the map as its
    /// argument.
    pub fn map(file: &Path) -> RotorArgs {
        RotorArgs {
            rotor: vec!["map".into(), file.display().to_string()],
        }
    }

    pub fn choice(&self) -> Result<RotorChoice> {
        match self.rotor.iter().map(String::as_str).collect::<Vec<_>>()[..] {
            [] | ["blade-element"] => Ok(RotorChoice::BladeElement),
            ["map", file] => Ok(RotorChoice::Map(PathBuf::from(file))),
            ["map"] => bail!("--rotor map needs the map file: --rotor map psh.rmap"),
            ["blade-element", extra] => {
                bail!("--rotor blade-element takes no file (got `{extra}`)")
            }
            [kind, ..] => bail!("--rotor must be `blade-element` or `map FILE`, not `{kind}`"),
        }
    }

    /// The same option for a child process's command line.
    pub fn forward(&self) -> Vec<String> {
        if self.rotor.is_empty() {
            Vec::new()
        } else {
            std::iter::once("--rotor".to_string())
                .chain(self.rotor.iter().cloned())
                .collect()
        }
    }
}

/// Load the vehicle at `config` with the chosen main rotor.
pub fn vehicle(config: &Path, rotor: &RotorArgs) -> Result<Params> {
    let mut p = sim_core::config::load(config)?;
    if let RotorChoice::Map(file) = rotor.choice()? {
        rotor_map::install(&mut p, &file, config)
            .with_context(|| format!("cannot fly the rotor map {}", file.display()))?;
    }
    Ok(p)
}

/// With a surrogate rotor: its maker's caution about a level trim at
/// `airspeed_kt` (for a rotor map, where its build's qualification did not
/// find the level trims inside their bands), for a command to print.
pub fn level_trim_note(p: &Params, airspeed_kt: f64) -> Option<String> {
    match &p.rotor_model {
        sim_core::Rotor::Surrogate { surrogate, .. } => surrogate.level_trim_note(airspeed_kt),
        sim_core::Rotor::BladeElement => None,
    }
}
