//! `rotorlab sim`: run the in-process model with controls held and write a
//! time history.

use crate::history;
use anyhow::{bail, Context, Result};
use rotorlab_wire::capture::capture;
use sim_core::state::N_STATES;
use sim_core::{Model, StateVector, Stick};
use std::io::{BufWriter, Write};
use std::path::PathBuf;

/// Options of `rotorlab sim`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimArgs {
    #[command(flatten)]
    pub rotor: crate::commands::rotor::RotorArgs,
    /// Vehicle config.
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Simulated time to run (s); default the script's, else 10 s.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Scripted stick inputs (configs/maneuvers/*.toml), added to `--stick`.
    #[arg(long)]
    pub script: Option<PathBuf>,
    /// Write the time history here (CSV, one row per step).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Override the config's steps per rotor revolution.
    #[arg(long)]
    pub steps_per_rev: Option<usize>,
    /// Trim speed (kt, equivalent); default: the config's initial airspeed.
    #[arg(long)]
    pub speed: Option<f64>,
    /// Start from the config's level-flight guess instead of a trim.
    #[arg(long)]
    pub untrimmed: bool,
    /// Start from a state saved by `--save-state` (with its trim offsets).
    #[arg(long, conflicts_with_all = ["speed", "untrimmed"])]
    pub state: Option<PathBuf>,
    /// Save the final state here (JSON), to continue a run later.
    #[arg(long)]
    pub save_state: Option<PathBuf>,
    /// Pilot stick held for the whole run, inches added to trim: lat,lon,col,ped.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub stick: Option<Vec<f64>>,
}

/// A whole model state on disk: the thesis's saveic/restoreic across runs.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedState {
    pub format: u32,
    pub config: String,
    pub time_s: f64,
    /// Trim offsets (inches): lat, lon, col, ped.
    pub trim_in: [f64; 4],
    /// Named slots of the state vector.
    pub names: Vec<String>,
    pub values: Vec<f64>,
}

impl SavedState {
    pub fn of(m: &Model, config: &std::path::Path) -> Self {
        let s = m.state();
        let t = m.trim();
        SavedState {
            format: 1,
            config: config.display().to_string(),
            time_s: s.time,
            trim_in: [t.lat, t.lon, t.col, t.ped],
            names: (0..N_STATES).map(StateVector::name).collect(),
            values: s.x.to_vec(),
        }
    }

    /// Read a saved state, checking its layout, into `m`.
    pub fn load_into(path: &std::path::Path, m: &mut Model) -> Result<()> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let saved: SavedState = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a saved rotorlab state", path.display()))?;
        if saved.format != 1 {
            bail!(
                "{}: state format {} is not supported (expected 1)",
                path.display(),
                saved.format
            );
        }
        if saved.values.len() != N_STATES
            || saved
                .names
                .iter()
                .enumerate()
                .any(|(i, n)| *n != StateVector::name(i))
        {
            bail!(
                "{}: the state layout does not match this build of rotorlab",
                path.display()
            );
        }
        if let Some(i) = saved.values.iter().position(|v| !v.is_finite()) {
            bail!(
                "{}: `{}` is not a finite number",
                path.display(),
                saved.names[i]
            );
        }
        let mut s = StateVector {
            time: 0.0,
            ..StateVector::default()
        };
        s.x.copy_from_slice(&saved.values);
        let [lat, lon, col, ped] = saved.trim_in;
        m.set_trim(Stick { lat, lon, col, ped });
        m.set_state(s);
        Ok(())
    }
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct SimSummary {
    pub frames: u64,
    pub sim_time: f64,
    /// The trim the run started from, if any.
    pub trim: Option<sim_core::trim::TrimResult>,
    /// Frames a rotor map was read beyond its table, and the warning for
    /// people (`None` when every frame was inside).
    pub off_table: sim_core::OffTableTally,
    pub off_table_warning: Option<String>,
}

/// The model a run starts from: trimmed at `speed_kt` (or the config's
/// initial airspeed) and the config's altitude, unless `untrimmed`.
pub fn initial_model(
    p: sim_core::Params,
    speed_kt: Option<f64>,
    untrimmed: bool,
) -> Result<(Model, Option<sim_core::trim::TrimResult>)> {
    use sim_core::trim::{trimmed_model, KT_TO_FPS};
    let kt = match speed_kt {
        Some(kt) if !(kt.is_finite() && (0.0..=250.0).contains(&kt)) => {
            bail!("--speed must be between 0 and 250 kt, got {kt}")
        }
        Some(kt) => kt,
        None => p.initial.airspeed / KT_TO_FPS,
    };
    if !untrimmed && !(0.0..=250.0).contains(&kt) {
        // Only reached from the config (the flag is checked above).
        bail!("the config's initial.airspeed is {kt:.1} kt; a trim needs 0–250 kt (or fly --untrimmed)");
    }
    if untrimmed {
        let mut p = p;
        p.initial.airspeed = kt * KT_TO_FPS;
        return Ok((Model::new(p), None));
    }
    let t = crate::commands::linearize::level_trim(&p, kt, p.initial.altitude)
        .map_err(|e| anyhow::anyhow!("{e:#}; start from the untrimmed guess with --untrimmed"))?;
    Ok((trimmed_model(&p, &t), Some(t)))
}

pub fn run(a: &SimArgs) -> Result<SimSummary> {
    let script = a
        .script
        .as_ref()
        .map(|p| sim_core::maneuver::Maneuver::load(p))
        .transpose()?;
    let duration = a
        .duration
        .or(script.as_ref().and_then(|s| s.duration))
        .unwrap_or(10.0);
    if !(duration.is_finite() && duration > 0.0) {
        bail!("--duration must be a positive number of seconds, got {duration}");
    }
    let mut p = crate::commands::rotor::vehicle(&a.config, &a.rotor)?;
    if let Some(n) = a.steps_per_rev {
        if !(4..=100_000).contains(&n) {
            bail!("--steps-per-rev must be between 4 and 100000, got {n}");
        }
        p.steps_per_rev = n;
    }
    let u = match a.stick.as_deref() {
        Some(&[lat, lon, col, ped]) => Stick { lat, lon, col, ped },
        Some(v) => bail!(
            "--stick takes four values, lat,lon,col,ped in inches; got {}",
            v.len()
        ),
        None => Stick::default(),
    };
    let (mut m, trim) = match &a.state {
        Some(path) => {
            let mut m = Model::new(p);
            SavedState::load_into(path, &mut m)?;
            (m, None)
        }
        None => initial_model(p, a.speed, a.untrimmed)?,
    };
    let steps = (duration / m.dt()).round() as u64;
    let t0 = m.time();
    let pilot = |t: f64| match &script {
        Some(s) => u + s.stick(t - t0),
        None => u,
    };
    let mut out: Option<Box<dyn Write>> = match &a.csv {
        Some(path) => {
            let f = std::fs::File::create(path)
                .with_context(|| format!("cannot create {}", path.display()))?;
            Some(Box::new(BufWriter::new(f)))
        }
        None => None,
    };
    // Each row is the state at a frame with the controls applied over the
    // step that led to it, as the served model publishes it.
    let row = |m: &Model| capture(m, &m.outputs(&m.last_input()));
    let mut off_table = sim_core::OffTableTally::default();
    let mut tally = |m: &Model| off_table.record(m.time(), m.off_table(&m.last_input()));
    tally(&m);
    if let Some(w) = out.as_mut() {
        history::write_header(w)?;
        history::write_row(w, &row(&m))?;
    }
    for _ in 0..steps {
        m.step(&pilot(m.time()))
            .with_context(|| format!("simulation stopped at frame {}", m.frame()))?;
        tally(&m);
        if let Some(w) = out.as_mut() {
            history::write_row(w, &row(&m))?;
        }
    }
    if let Some(w) = out.as_mut() {
        w.flush()?;
    }
    if let Some(path) = &a.save_state {
        let saved = SavedState::of(&m, &a.config);
        std::fs::write(path, serde_json::to_string_pretty(&saved)? + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(SimSummary {
        frames: m.frame(),
        sim_time: m.time(),
        trim,
        off_table_warning: off_table.warning(m.params().rotor_model.table_axes()),
        off_table,
    })
}
