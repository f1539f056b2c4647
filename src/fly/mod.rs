//! `rotorlab fly`: the launcher. It starts the model (`rotorlab serve`)
//! and the pilot station (`rotorlab pilot`) as separate processes on a
//! fresh service prefix, records the flight as a subscriber, and shuts
//! everything down at the end of the script, on Ctrl-C or when the model
//! dies.

pub mod recorder;

use anyhow::{bail, Context, Result};
use recorder::Recorder;
use rotorlab_wire::types::flags;
use rotorlab_wire::{Bus, CommandKind, Health, SimCommand, SimState};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant};

/// Options of `rotorlab fly`.
#[derive(Debug, Clone, clap::Args)]
pub struct FlyArgs {
    #[command(flatten)]
    pub rotor: crate::commands::rotor::RotorArgs,
    /// Vehicle config.
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Who flies: `script FILE`, `replay FILE`, `joystick [PROFILE]` or
    /// `hold lat,lon,col,ped`.
    #[arg(long, num_args = 1..=2, value_names = ["KIND", "FILE"],
          default_values = ["script", "configs/maneuvers/lat-step.toml"])]
    pub pilot: Vec<String>,
    /// Trim speed (kt); default the config's (115 kt for PSH).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Sim time to fly (s); default the script's or the replayed log's.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Wait for the pilot's input on every frame (deterministic).
    #[arg(long)]
    pub lockstep: bool,
    /// Lock-step without pacing: as fast as model and pilot can go.
    #[arg(long)]
    pub afap: bool,
    /// Override the config's steps per rotor revolution.
    #[arg(long)]
    pub steps_per_rev: Option<usize>,
    /// Write the state history as received from shared memory (CSV, the
    /// `rotorlab sim --csv` format).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write frames, overruns, pilot-loss events, timing and the final state.
    #[arg(long)]
    pub summary_json: Option<PathBuf>,
    /// Where the pilot input log of this flight goes (replay it with
    /// `--pilot replay FILE`).
    #[arg(long, default_value = "flight-inputs.csv")]
    pub input_log: PathBuf,
    /// Service prefix; default a fresh one per flight.
    #[arg(long)]
    pub prefix: Option<String>,
    /// Declare pilot loss after this long without input (ms).
    #[arg(long, default_value_t = 100.0)]
    pub pilot_timeout_ms: f64,
    /// Rerun output of the visual bridge: `save FILE.rrd`, `spawn`,
    /// `connect [URL]` or `off`.
    #[arg(long, num_args = 1..=2, value_names = ["MODE", "TARGET"],
          default_values = ["save", "flight.rrd"])]
    pub rerun: Vec<String>,
    /// Publish state and health on Zenoh (see docs/TELEMETRY.md).
    #[arg(long)]
    pub zenoh: bool,
    /// Zenoh endpoints the bridge listens on.
    #[arg(long)]
    pub zenoh_listen: Vec<String>,
    /// Accept pilot input from Zenoh (off by default).
    #[arg(long)]
    pub remote_pilot: bool,
    /// Processes spin up to this long (µs) around each frame's due time
    /// instead of sleeping through it. 0: never spin.
    #[arg(long, default_value_t = 200)]
    pub spin_us: u64,
}

/// The pilot as parsed from `--pilot`.
#[derive(Debug, Clone, PartialEq)]
pub enum Pilot {
    Script(PathBuf),
    Replay(PathBuf),
    Joystick(PathBuf),
    Hold(String),
}

impl Pilot {
    pub fn parse(v: &[String]) -> Result<Pilot> {
        let file = |what: &str| -> Result<PathBuf> {
            match v.get(1) {
                Some(f) => Ok(PathBuf::from(f)),
                None => bail!("--pilot {what} needs a file: --pilot {what} FILE"),
            }
        };
        match v.first().map(String::as_str) {
            Some("script") => Ok(Pilot::Script(file("script")?)),
            Some("replay") => Ok(Pilot::Replay(file("replay")?)),
            Some("joystick") => Ok(Pilot::Joystick(
                v.get(1)
                    .map_or_else(|| PathBuf::from("configs/joystick/gamepad.toml"), PathBuf::from),
            )),
            Some("hold") => match v.get(1) {
                Some(s) => Ok(Pilot::Hold(s.clone())),
                None => bail!("--pilot hold needs the stick: --pilot hold lat,lon,col,ped"),
            },
            other => bail!(
                "--pilot must be `script FILE`, `replay FILE`, `joystick [PROFILE]` or `hold lat,lon,col,ped`; got {:?}",
                other.unwrap_or("")
            ),
        }
    }

    fn station_args(&self) -> Vec<String> {
        match self {
            Pilot::Script(f) => vec!["--script".into(), f.display().to_string()],
            Pilot::Replay(f) => vec!["--replay".into(), f.display().to_string()],
            Pilot::Joystick(f) => vec!["--joystick".into(), f.display().to_string()],
            Pilot::Hold(s) => vec![format!("--hold={s}")],
        }
    }
}

/// Percentiles of one measurement (µs).
#[derive(Debug, Clone, Serialize)]
pub struct Spread {
    pub p50_us: f64,
    pub p99_us: f64,
    pub max_us: f64,
}

impl Spread {
    fn of(h: &crate::stats::Histogram) -> Spread {
        Spread {
            p50_us: h.quantile_us(0.5),
            p99_us: h.quantile_us(0.99),
            max_us: h.max_us(),
        }
    }
}

/// The final state, in engineering units.
#[derive(Debug, Clone, Serialize)]
pub struct FinalState {
    pub frame: u64,
    pub time_s: f64,
    pub north_ft: f64,
    pub east_ft: f64,
    pub altitude_ft: f64,
    pub airspeed_kt: f64,
    pub roll_deg: f64,
    pub pitch_deg: f64,
    pub yaw_deg: f64,
    pub stick_in: [f64; 4],
    pub flags: u32,
}

impl FinalState {
    fn of(s: &SimState) -> FinalState {
        let d = f64::to_degrees;
        FinalState {
            frame: s.frame,
            time_s: s.time_s,
            north_ft: s.position_ned_ft[0],
            east_ft: s.position_ned_ft[1],
            altitude_ft: -s.position_ned_ft[2],
            airspeed_kt: s.airspeed_fps / sim_core::trim::KT_TO_FPS,
            roll_deg: d(s.euler_rad[0]),
            pitch_deg: d(s.euler_rad[1]),
            yaw_deg: d(s.euler_rad[2]),
            stick_in: s.stick_in,
            flags: s.flags,
        }
    }
}

/// What `--summary-json` holds.
#[derive(Debug, Clone, Serialize)]
pub struct FlySummary {
    pub prefix: String,
    pub lockstep: bool,
    pub afap: bool,
    /// Frames the model stepped.
    pub frames: u64,
    /// Distinct frames the recorder received (frames + 1 with frame 0).
    pub frames_recorded: u64,
    pub frames_missed_by_recorder: u64,
    /// Frames recorded with the rotor map read beyond its table
    /// (`flags::ROTOR_OFF_TABLE`; the model process names the axes).
    pub rotor_off_table_frames: u64,
    pub overruns: u64,
    pub pilot_loss_events: u64,
    pub rejected_inputs: u64,
    pub clamped_inputs: u64,
    pub late_inputs: u64,
    pub frame_time: Spread,
    pub lateness: Spread,
    /// Model publish to recorder receive.
    pub state_hop: Spread,
    /// Pilot sample to the recorder receiving the first state it drove.
    pub stick_to_state: Spread,
    /// Pilot sample to model wake-up, lock-step only.
    pub input_hop_p50_us: f64,
    pub input_hop_p99_us: f64,
    pub realtime_factor: f64,
    pub wall_s: f64,
    pub input_log: PathBuf,
    /// The Rerun recording written, if any.
    pub recording: Option<PathBuf>,
    pub final_state: Option<FinalState>,
    /// Sim time of the last good state when the model diverged and ended
    /// the flight (`None`: it did not).
    pub diverged_at_s: Option<f64>,
}

/// The Rerun recording a flight writes (`--rerun save FILE`), if any.
fn recording_of(a: &FlyArgs) -> Option<PathBuf> {
    match a.rerun.as_slice() {
        [m, f] if m == "save" => Some(PathBuf::from(f)),
        _ => None,
    }
}

/// The files a flight writes, for people.
fn kept(a: &FlyArgs) -> Vec<String> {
    let mut v = Vec::new();
    if let Some(c) = &a.csv {
        v.push(format!("history {}", c.display()));
    }
    v.push(format!("pilot input log {}", a.input_log.display()));
    if let Some(f) = recording_of(a) {
        v.push(format!("recording {}", f.display()));
    }
    if let Some(j) = &a.summary_json {
        v.push(format!("summary {}", j.display()));
    }
    v
}

fn fresh_prefix() -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    format!("fly-{}-{nanos}", std::process::id())
}

/// The program that runs the other processes: this one.
fn me() -> Result<PathBuf> {
    std::env::current_exe().context("cannot find the rotorlab executable to start its processes")
}

fn spawn(args: &[String], what: &str) -> Result<Child> {
    Command::new(me()?)
        .args(args)
        .spawn()
        .with_context(|| format!("cannot start the {what} process"))
}

/// Sim time the flight lasts, from the options or its script or log.
fn duration_of(a: &FlyArgs, pilot: &Pilot, dt: f64) -> Result<Option<f64>> {
    if a.duration.is_some() {
        return Ok(a.duration);
    }
    Ok(match pilot {
        Pilot::Script(f) => Some(
            sim_core::maneuver::Maneuver::load(f)?
                .duration
                .unwrap_or(10.0),
        ),
        Pilot::Replay(f) => {
            let log = rotorlab_wire::input_log::InputLog::load(f)?;
            log.last_frame().map(|n| (n + 1) as f64 * dt)
        }
        Pilot::Joystick(_) | Pilot::Hold(_) => None,
    })
}

/// Refuse a station that could not start, here, before any process does:
/// its arguments as the station would parse them, and its source (file,
/// stick, joystick build and profile) as it would load it.
fn check_station(args: &[String]) -> Result<()> {
    let parsed = <pilot_io::StationArgs as clap::Parser>::try_parse_from(
        std::iter::once("rotorlab pilot".to_string()).chain(args.iter().skip(1).cloned()),
    )
    .map_err(|e| anyhow::anyhow!("--pilot: {}", first_line(&e.to_string())))?;
    pilot_io::check(&parsed).map_err(|e| anyhow::anyhow!("--pilot: {e:#}"))
}

/// The first line of a clap message (the rest is usage).
fn first_line(s: &str) -> String {
    s.lines()
        .next()
        .unwrap_or(s)
        .trim_start_matches("error: ")
        .to_string()
}

fn ended(c: &mut Child) -> Option<ExitStatus> {
    c.try_wait().ok().flatten()
}

/// Stop a child: wait up to `grace`, then kill it.
fn reap(c: &mut Child, grace: Duration) -> Option<ExitStatus> {
    let t0 = Instant::now();
    while t0.elapsed() < grace {
        if let Some(s) = ended(c) {
            return Some(s);
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = c.kill();
    c.wait().ok()
}

pub fn run(a: &FlyArgs, progress: &mut dyn FnMut(&str)) -> Result<FlySummary> {
    let pilot = Pilot::parse(&a.pilot)?;
    let mut p = crate::commands::rotor::vehicle(&a.config, &a.rotor)?;
    if let Some(n) = a.steps_per_rev {
        p.steps_per_rev = n;
    }
    let duration = duration_of(a, &pilot, p.dt())?;
    let lockstep = a.lockstep || a.afap;
    let prefix = a.prefix.clone().unwrap_or_else(fresh_prefix);
    let mut station_args = vec!["pilot".into(), "--prefix".into(), prefix.clone()];
    station_args.extend(pilot.station_args());
    station_args.push(format!("--spin-us={}", a.spin_us));
    check_station(&station_args)?;
    // The recorder subscribes before the model exists, and the model waits
    // for it and the station: nobody misses frame 0.
    let bus = Bus::open(&prefix, "rotorlab-fly")?;
    let states = bus.state_receiver(2048)?;
    if states.publishers() > 0 {
        return Err(crate::serve::prefix_taken(&prefix));
    }
    let health_rx = bus.health_receiver()?;
    let commands = bus.command_sender()?;
    let mut rec = Recorder::new(a.csv.as_deref())?;
    let mut station = spawn(&station_args, "pilot station")?;

    let bridge_args = bridge_args(a, &prefix);
    let mut bridge = match &bridge_args {
        Some(args) => match spawn(args, "visual bridge") {
            Ok(c) => Some(c),
            Err(e) => {
                let _ = station.kill();
                return Err(e);
            }
        },
        None => None,
    };
    let subscribers = 2 + bridge.is_some() as usize;
    let mut serve_args: Vec<String> = vec![
        "serve".into(),
        "--prefix".into(),
        prefix.clone(),
        "--config".into(),
        a.config.display().to_string(),
        "--wait-subscribers".into(),
        subscribers.to_string(),
        "--input-log".into(),
        a.input_log.display().to_string(),
        "--pilot-timeout-ms".into(),
        a.pilot_timeout_ms.to_string(),
        format!("--spin-us={}", a.spin_us),
    ];
    serve_args.extend(a.rotor.forward());
    if let Some(v) = a.speed {
        serve_args.extend(["--speed".into(), v.to_string()]);
    }
    if let Some(v) = duration {
        serve_args.extend(["--duration".into(), v.to_string()]);
    }
    if let Some(n) = a.steps_per_rev {
        serve_args.extend(["--steps-per-rev".into(), n.to_string()]);
    }
    if lockstep {
        serve_args.push("--lockstep".into());
    }
    // Nobody is at the controls of a script, a replay or a held stick to
    // reset a diverged model, and the flight could never reach its end.
    let unattended = !matches!(pilot, Pilot::Joystick(_));
    if unattended {
        serve_args.push("--end-on-diverge".into());
    }
    if a.afap {
        serve_args.push("--afap".into());
    }
    let mut model = match spawn(&serve_args, "model") {
        Ok(c) => c,
        Err(e) => {
            let _ = station.kill();
            if let Some(b) = bridge.as_mut() {
                let _ = b.kill();
            }
            return Err(e);
        }
    };
    progress(&format!(
        "flying on prefix {prefix} ({}{}), {}",
        if lockstep { "lock-step" } else { "real time" },
        if a.afap { ", as fast as possible" } else { "" },
        duration.map_or("until Ctrl-C".into(), |d| format!("{d} s of sim time"))
    ));
    let t0 = Instant::now();
    let mut health: Option<Health> = None;
    let mut quit_sent = false;
    let mut station_down = false;
    let mut last_progress = Instant::now();
    let outcome: Result<()> = (|| loop {
        let timeout = Duration::from_millis(20);
        match &rec.last {
            Some(s) => states.wait_hot(
                timeout,
                s.publish_ns + (s.dt_s * 1e9) as u64,
                rotorlab_wire::clock::spin_window(s.dt_s, a.spin_us),
            )?,
            None => states.wait(timeout)?,
        }
        while let Some(s) = states.try_recv()? {
            rec.take(&s)?;
        }
        while let Some(h) = health_rx.try_recv()? {
            health = Some(h);
        }
        if rec.ended {
            return Ok(());
        }
        if let Some(st) = ended(&mut model) {
            // Drain what it published before it went.
            while let Some(s) = states.try_recv()? {
                rec.take(&s)?;
            }
            if rec.ended {
                return Ok(());
            }
            bail!("the model process exited ({st}) before the end of the flight");
        }
        if let Some(b) = bridge.as_mut() {
            if let Some(st) = ended(b) {
                bridge = None;
                progress(&format!(
                    "visual bridge exited ({st}); the flight goes on without it"
                ));
            }
        }
        if !station_down {
            if let Some(st) = ended(&mut station) {
                station_down = true;
                progress(&format!(
                    "pilot station exited ({st}); the model holds the last input"
                ));
            }
        }
        if !quit_sent && bus.termination_requested() {
            quit_sent = true;
            progress("stopping: asking the model to finish");
            commands.send(SimCommand::new(CommandKind::Quit))?;
        }
        if last_progress.elapsed() > Duration::from_secs(5) {
            last_progress = Instant::now();
            if let Some(s) = &rec.last {
                progress(&format!(
                    "  t = {:.1} s, frame {}{}",
                    s.time_s,
                    s.frame,
                    if s.has(flags::PILOT_LOST) {
                        " (pilot lost)"
                    } else {
                        ""
                    }
                ));
            }
        }
    })();
    rec.finish()?;
    while let Some(h) = health_rx.try_recv()? {
        health = Some(h);
    }
    let grace = Duration::from_secs(3);
    if outcome.is_err() {
        let _ = station.kill();
    }
    let model_status = reap(&mut model, grace);
    let _ = reap(&mut station, grace);
    // The bridge flushes its recording after the last frame.
    let bridge_status = bridge.as_mut().map(|b| reap(b, Duration::from_secs(60)));
    outcome?;
    // A diverged model ends an unattended flight on purpose (and exits
    // with an error, having published everything up to it).
    let diverged = rec.last.as_ref().filter(|s| s.has(flags::DIVERGED));
    if diverged.is_none() && model_status.is_some_and(|s| !s.success()) {
        bail!(
            "the model process failed ({})",
            model_status.map_or("killed".into(), |s| s.to_string())
        );
    }
    if let Some(Some(st)) = bridge_status {
        if !st.success() {
            bail!("the visual bridge failed ({st}); the recording may be incomplete");
        }
    }
    if rec.missed_frames() > 0 {
        bail!(
            "the recorder missed {} frames (its shared-memory buffer overflowed): the history is incomplete",
            rec.missed_frames()
        );
    }
    let h = health.unwrap_or_default();
    let summary = FlySummary {
        prefix,
        lockstep,
        afap: a.afap,
        frames: h.frames_stepped,
        frames_recorded: rec.rows(),
        frames_missed_by_recorder: rec.missed_frames(),
        rotor_off_table_frames: rec.off_table_frames,
        overruns: h.overruns,
        pilot_loss_events: h.pilot_loss_events,
        rejected_inputs: h.rejected_inputs,
        clamped_inputs: h.clamped_inputs,
        late_inputs: h.late_inputs,
        frame_time: Spread {
            p50_us: h.frame_time_p50_us,
            p99_us: h.frame_time_p99_us,
            max_us: h.frame_time_max_us,
        },
        lateness: Spread {
            p50_us: h.lateness_p50_us,
            p99_us: h.lateness_p99_us,
            max_us: h.lateness_max_us,
        },
        state_hop: Spread::of(&rec.hop),
        stick_to_state: Spread::of(&rec.stick_to_state),
        input_hop_p50_us: h.input_hop_p50_us,
        input_hop_p99_us: h.input_hop_p99_us,
        realtime_factor: h.realtime_factor,
        wall_s: t0.elapsed().as_secs_f64(),
        input_log: a.input_log.clone(),
        recording: recording_of(a),
        final_state: rec.last.as_ref().map(FinalState::of),
        diverged_at_s: diverged.map(|s| s.time_s),
    };
    if let Some(path) = &a.summary_json {
        write_json(path, &summary)?;
    }
    if let Some(s) = diverged {
        bail!(
            "the model diverged after t = {:.3} s (frame {}, its last good state; the reason is above) and the flight ended there; what was flown is kept: {}",
            s.time_s,
            s.frame,
            kept(a).join(", ")
        );
    }
    Ok(summary)
}

/// The bridge's command line, or None when it has nothing to do.
fn bridge_args(a: &FlyArgs, prefix: &str) -> Option<Vec<String>> {
    let rerun_on = a.rerun.first().is_some_and(|m| m != "off");
    if !rerun_on && !a.zenoh && !a.remote_pilot {
        return None;
    }
    let mut v: Vec<String> = vec![
        "bridge".into(),
        "--prefix".into(),
        prefix.into(),
        "--config".into(),
        a.config.display().to_string(),
        "--rerun".into(),
    ];
    v.extend(a.rerun.iter().cloned());
    if a.zenoh {
        v.push("--zenoh".into());
    }
    if a.remote_pilot {
        v.push("--remote-pilot".into());
    }
    for e in &a.zenoh_listen {
        v.push(format!("--zenoh-listen={e}"));
    }
    Some(v)
}

fn write_json(path: &Path, v: &impl Serialize) -> Result<()> {
    std::fs::write(path, serde_json::to_string_pretty(v)? + "\n")
        .with_context(|| format!("cannot write {}", path.display()))
}
