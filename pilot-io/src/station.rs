//! The station loop: sleep until a state arrives, answer it with an input
//! stamped with its frame. Answering states (rather than sampling on a
//! clock of its own) is what makes lock-step flights deterministic and
//! keeps the stick-to-state delay at one frame in real time.

use crate::source::{HoldSource, ReplaySource, ScriptSource, StickSource};
use anyhow::{bail, Context, Result};
use rotorlab_wire::clock::{monotonic_ns, spin_window};
use rotorlab_wire::types::flags;
use rotorlab_wire::{Bus, PilotInput, SimState};
use sim_core::Stick;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Options of `pilot-station` (and `rotorlab pilot`).
#[derive(Debug, Clone, clap::Parser)]
#[command(
    name = "pilot-station",
    version,
    about = "rotorlab pilot station: answers each model frame with a stick input"
)]
pub struct StationArgs {
    /// Service prefix of the run to join.
    #[arg(long, env = "ROTORLAB_PREFIX", default_value = rotorlab_wire::names::DEFAULT_PREFIX)]
    pub prefix: String,
    /// Fly a maneuver file (configs/maneuvers/*.toml).
    #[arg(long, group = "source")]
    pub script: Option<PathBuf>,
    /// Replay a recorded input log.
    #[arg(long, group = "source")]
    pub replay: Option<PathBuf>,
    /// Hold this stick (inches from trim: lat,lon,col,ped). Values are sent
    /// unchecked, NaN included: the model's guard is what protects it.
    #[arg(
        long,
        group = "source",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub hold: Option<Vec<f64>>,
    /// Fly a joystick with this profile (configs/joystick/*.toml); needs
    /// the `joystick` cargo feature.
    #[arg(long, group = "source")]
    pub joystick: Option<PathBuf>,
    /// Give up if no model frame arrives for this long (s); default: wait.
    #[arg(long)]
    pub give_up_after: Option<f64>,
    /// Stop after answering this many frames (fault-injection tests).
    #[arg(long)]
    pub max_frames: Option<u64>,
    /// Spin up to this long (µs) around each frame's due time instead of
    /// sleeping through it: lower latency for a little CPU. 0: never spin.
    #[arg(long, default_value_t = 200)]
    pub spin_us: u64,
    /// Real-time (SCHED_FIFO) priority; 0 keeps normal scheduling.
    /// Refused without CAP_SYS_NICE: a note, not an error.
    #[arg(long, default_value_t = 20)]
    pub rt_priority: i32,
}

/// What a station run did.
#[derive(Debug, Clone, Default)]
pub struct StationSummary {
    pub inputs_sent: u64,
    pub last_frame: Option<u64>,
    pub ended_by: String,
}

impl StationSummary {
    pub fn describe(&self) -> String {
        format!(
            "pilot station: {} inputs sent, last frame {}; {}",
            self.inputs_sent,
            self.last_frame.map_or("none".into(), |f| f.to_string()),
            self.ended_by
        )
    }
}

fn stick_of(v: &[f64], what: &str) -> Result<Stick> {
    match *v {
        [lat, lon, col, ped] => Ok(Stick { lat, lon, col, ped }),
        _ => bail!(
            "{what} takes four values, lat,lon,col,ped in inches; got {}",
            v.len()
        ),
    }
}

/// Build the source the arguments ask for.
pub fn source_of(a: &StationArgs) -> Result<Box<dyn StickSource>> {
    if let Some(p) = &a.script {
        return Ok(Box::new(ScriptSource::load(p, Stick::default())?));
    }
    if let Some(p) = &a.replay {
        return Ok(Box::new(ReplaySource::load(p)?));
    }
    if let Some(v) = &a.hold {
        return Ok(Box::new(HoldSource {
            stick: stick_of(v, "--hold")?,
        }));
    }
    if let Some(p) = &a.joystick {
        return joystick_source(p);
    }
    bail!("choose a stick source: --script FILE, --replay FILE, --hold lat,lon,col,ped or --joystick PROFILE")
}

/// Check the source the arguments ask for without opening a device: what
/// a launcher runs before it starts any process, so that a bad file, stick
/// or build is refused with its reason instead of by a station that exits
/// at once while the model flies on.
pub fn check(a: &StationArgs) -> Result<()> {
    if let Some(p) = &a.joystick {
        if !cfg!(feature = "joystick") {
            bail!("{NO_JOYSTICK}");
        }
        crate::joystick::profile::Profile::load(p)?;
        return Ok(());
    }
    source_of(a).map(drop)
}

/// Why a build without the `joystick` feature cannot fly one.
const NO_JOYSTICK: &str = "this build has no joystick support: rebuild with \
     `--features joystick` (needs libudev-dev), or fly a script";

#[cfg(feature = "joystick")]
fn joystick_source(profile: &std::path::Path) -> Result<Box<dyn StickSource>> {
    let p = crate::joystick::profile::Profile::load(profile)?;
    Ok(Box::new(crate::joystick::device::JoystickSource::open(p)?))
}

#[cfg(not(feature = "joystick"))]
fn joystick_source(_: &std::path::Path) -> Result<Box<dyn StickSource>> {
    bail!("{NO_JOYSTICK}")
}

/// Run the station until the model's last frame, a signal, or `give_up_after`.
pub fn run(a: &StationArgs) -> Result<StationSummary> {
    let mut source = source_of(a)?;
    if a.rt_priority > 0 {
        if let Err(e) = rotorlab_wire::clock::request_realtime(a.rt_priority) {
            eprintln!(
                "pilot station: real-time priority refused ({e}); running at normal priority"
            );
        }
    }
    let bus = Bus::open(&a.prefix, "pilot-station")?;
    let states = bus.state_receiver(16)?;
    let inputs = bus.input_sender()?;
    let mut sum = StationSummary::default();
    let mut answered: Option<(u32, u64)> = None;
    let mut last_seen = Instant::now();
    let mut due: Option<(u64, std::time::Duration)> = None;
    loop {
        if bus.termination_requested() {
            sum.ended_by = "stopped by signal".into();
            break;
        }
        let timeout = Duration::from_millis(20);
        match due {
            Some((at, spin)) => states.wait_hot(timeout, at, spin)?,
            None => states.wait(timeout)?,
        }
        let mut newest: Option<SimState> = None;
        while let Some(s) = states.try_recv()? {
            newest = Some(s);
        }
        let Some(s) = newest else {
            if let Some(limit) = a.give_up_after {
                if last_seen.elapsed().as_secs_f64() > limit {
                    sum.ended_by = format!("no model frame for {limit} s");
                    break;
                }
            }
            continue;
        };
        last_seen = Instant::now();
        due = Some((
            s.publish_ns + (s.dt_s * 1e9) as u64,
            spin_window(s.dt_s, a.spin_us),
        ));
        if s.has(flags::END) {
            sum.ended_by = "the model finished".into();
            break;
        }
        if answered == Some((s.epoch, s.frame)) {
            continue;
        }
        let (stick, buttons) = source
            .sample(&s)
            .with_context(|| format!("stick source failed at frame {}", s.frame))?;
        let mut input = PilotInput::new(
            s.frame,
            s.time_s,
            [stick.lat, stick.lon, stick.col, stick.ped],
            source.kind(),
        );
        input.seq = sum.inputs_sent;
        input.sample_ns = monotonic_ns();
        input.buttons = buttons;
        input.epoch = s.epoch;
        inputs.send(input)?;
        answered = Some((s.epoch, s.frame));
        sum.inputs_sent += 1;
        sum.last_frame = Some(s.frame);
        if a.max_frames.is_some_and(|m| sum.inputs_sent >= m) {
            sum.ended_by = format!("stopped after {} frames (--max-frames)", sum.inputs_sent);
            break;
        }
    }
    Ok(sum)
}
