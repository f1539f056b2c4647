//! `rotorlab serve`: the model process. It trims, then runs the fixed-step
//! loop and publishes every frame to shared memory.
//!
//! Each frame n: (pace to deadline n+1 in real time) → take the pilot input
//! for frame n (in lock-step, wait for the one stamped n) → guard it →
//! step → publish state n+1. The pilot station answers state n with input
//! n, so in real time a stick sample reaches a published state within one
//! frame plus the step.

pub mod guard;
pub mod link;
pub mod pacer;

use crate::commands::sim::initial_model;
use crate::stats::Histogram;
use anyhow::{bail, Context, Result};
use guard::{StickGuard, Verdict};
use link::PilotLink;
use pacer::{Clock, MonotonicClock, Pacer};
use rotorlab_wire::bus::{Receiver, Sender};
use rotorlab_wire::capture::capture;
use rotorlab_wire::input_log::{InputLogWriter, LoggedInput};
use rotorlab_wire::types::flags;
use rotorlab_wire::{Bus, CommandKind, Health, PilotInput, SimCommand, SimState};
use sim_core::{Model, Params, Snapshot};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;
use std::time::Duration;

/// Options of `rotorlab serve`.
#[derive(Debug, Clone, clap::Args)]
pub struct ServeArgs {
    #[command(flatten)]
    pub rotor: crate::commands::rotor::RotorArgs,
    /// Vehicle config.
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Trim speed (kt); default the config's initial airspeed (115 kt for PSH).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Trim altitude (ft); default the config's.
    #[arg(long)]
    pub altitude_ft: Option<f64>,
    /// Override the config's steps per rotor revolution.
    #[arg(long)]
    pub steps_per_rev: Option<usize>,
    /// Service prefix: runs with different prefixes never meet.
    #[arg(long, env = "ROTORLAB_PREFIX", default_value = rotorlab_wire::names::DEFAULT_PREFIX)]
    pub prefix: String,
    /// Wait for the pilot input stamped with each frame (deterministic).
    #[arg(long)]
    pub lockstep: bool,
    /// Do not pace to the wall clock (needs --lockstep).
    #[arg(long)]
    pub afap: bool,
    /// Stop after this much sim time (s); default: run until quit.
    #[arg(long)]
    pub duration: Option<f64>,
    /// End the run when the state diverges (publish the last good state
    /// flagged DIVERGED, then END) instead of holding it for a reset or
    /// restore. For unattended flights: a script, a replay, a regression
    /// test, where nobody is there to reset and the run could never reach
    /// its duration.
    #[arg(long)]
    pub end_on_diverge: bool,
    /// Declare pilot loss after this long without input (ms).
    #[arg(long, default_value_t = 100.0)]
    pub pilot_timeout_ms: f64,
    /// Write the input applied on every frame here (for replay).
    #[arg(long)]
    pub input_log: Option<PathBuf>,
    /// Before frame 0, wait for this many state subscribers (pilot,
    /// recorder…) so nobody misses the start.
    #[arg(long, default_value_t = 0)]
    pub wait_subscribers: usize,
    /// Give up waiting for subscribers after this long (s) and start anyway.
    #[arg(long, default_value_t = 10.0)]
    pub wait_timeout_s: f64,
    /// In lock-step, spin up to this long (µs) for the pilot's answer
    /// before sleeping. 0: never spin.
    #[arg(long, default_value_t = 200)]
    pub spin_us: u64,
    /// Real-time (SCHED_FIFO) priority of the loop when paced; 0 keeps
    /// normal scheduling. Refused without CAP_SYS_NICE: a note, not an error.
    #[arg(long, default_value_t = 20)]
    pub rt_priority: i32,
}

/// What a served run did.
#[derive(Debug, Clone)]
pub struct ServeSummary {
    pub health: Health,
    pub final_state: SimState,
    pub cleaned_dead_nodes: u64,
    pub trim: Option<sim_core::trim::TrimResult>,
    /// Frames a rotor map was read beyond its table, and the warning for
    /// people (`None` when every frame was inside).
    pub off_table: sim_core::OffTableTally,
    pub off_table_warning: Option<String>,
    /// Why the run ended early, when `--end-on-diverge` ended it.
    pub diverged: Option<String>,
}

/// The model and everything the loop keeps about it.
struct Runtime {
    params: Params,
    model: Model,
    frame: u64,
    epoch: u32,
    epoch_time: f64,
    frozen: bool,
    diverged: bool,
    lockstep: bool,
    /// Lock-step without pacing: the model is waiting when an input lands,
    /// so sample-to-receipt is the transport's latency.
    measure_hop: bool,
    last_input_flags: u32,
    guard: StickGuard,
    link: PilotLink,
    snapshots: BTreeMap<u32, Snapshot>,
    unknown_commands: u64,
    overruns: u64,
    /// Frames stepped beyond a rotor map's table.
    off_table: sim_core::OffTableTally,
    /// Where the state now lies on the rotor map's table: found once
    /// each time the state changes ([`Runtime::locate`]), read by every
    /// publish.
    off_table_now: sim_core::OffTable,
}

impl Runtime {
    fn state(&self, extra: u32) -> SimState {
        let m = &self.model;
        let mut s = capture(m, &m.outputs(&m.last_input()));
        s.frame = self.frame;
        s.epoch = self.epoch;
        s.epoch_time_s = self.epoch_time;
        let mut f = extra | self.last_input_flags;
        if self.link.lost {
            f |= flags::PILOT_LOST;
        }
        if self.frozen || self.diverged {
            f |= flags::FROZEN;
        }
        if self.diverged {
            f |= flags::DIVERGED;
        }
        if self.lockstep {
            f |= flags::LOCKSTEP;
        }
        if self.off_table_now.any() {
            f |= flags::ROTOR_OFF_TABLE;
        }
        s.flags = f;
        s.input_seq = self.link.seq;
        s.input_sample_ns = self.link.sample_ns;
        s.pilot_loss_events = self.link.loss_events;
        s.rejected_inputs = self.guard.rejected;
        s.clamped_inputs = self.guard.clamped;
        s.late_inputs = self.link.late_inputs;
        s.overruns = self.overruns;
        s
    }

    fn publish(&self, tx: &Sender<SimState>, extra: u32) -> Result<SimState> {
        let mut s = self.state(extra);
        s.publish_ns = rotorlab_wire::clock::monotonic_ns();
        tx.send(s)?;
        Ok(s)
    }

    /// Take one input through the guard into the link.
    fn take(&mut self, i: &PilotInput, now: u64, hop: &mut Histogram) {
        if i.epoch != self.epoch {
            // Answers a state from before a reset: alive, but stale.
            self.link.heard(now);
            return;
        }
        if self.measure_hop {
            hop.record_ns(now.saturating_sub(i.sample_ns));
        }
        match self.guard.check(i.stick_in, self.model.trim()) {
            Verdict::Rejected => {
                self.last_input_flags = flags::INPUT_REJECTED;
                self.link.rejected(i.frame, now);
            }
            Verdict::Clamped(s) => {
                self.last_input_flags = flags::INPUT_CLAMPED;
                self.link.receive(i.frame, s, i.seq, i.sample_ns, now);
            }
            Verdict::Accepted(s) => {
                self.last_input_flags = 0;
                self.link.receive(i.frame, s, i.seq, i.sample_ns, now);
            }
        }
    }

    /// Where the state now lies on a rotor map's table (inside for the
    /// blade-element rotor), after a step, a restore or a reset.
    fn locate(&mut self) -> sim_core::OffTable {
        let m = &self.model;
        self.off_table_now = m.off_table(&m.last_input());
        self.off_table_now
    }

    fn new_epoch(&mut self, now: u64) {
        self.locate();
        self.epoch += 1;
        self.epoch_time = self.model.time();
        self.diverged = false;
        self.link.restart(now);
    }

    /// Apply a command; false when it asks to quit.
    fn command(&mut self, c: &SimCommand, now: u64) -> bool {
        match CommandKind::try_from(c.kind) {
            Ok(CommandKind::Freeze) => self.frozen = true,
            Ok(CommandKind::Run) => self.frozen = false,
            Ok(CommandKind::Quit) => return false,
            Ok(CommandKind::Save) => {
                self.snapshots.insert(c.slot, self.model.snapshot());
            }
            Ok(CommandKind::Restore) => match self.snapshots.get(&c.slot) {
                Some(s) => {
                    self.model.restore(s);
                    self.new_epoch(now);
                }
                None => eprintln!("serve: no snapshot in slot {}; ignored", c.slot),
            },
            Ok(CommandKind::Reset) => {
                let mut p = self.params.clone();
                if c.altitude_ft.is_finite() {
                    p.initial.altitude = c.altitude_ft;
                }
                match initial_model(p, Some(c.speed_kt), false) {
                    Ok((m, t)) => {
                        if let Some(t) = t {
                            eprintln!("serve: reset, trimmed at {}", t.summary());
                        }
                        self.model = m;
                        self.new_epoch(now);
                    }
                    Err(e) => eprintln!("serve: reset refused: {e:#}"),
                }
            }
            Err(k) => {
                self.unknown_commands += 1;
                eprintln!("serve: unknown command kind {k}; ignored");
            }
        }
        true
    }
}

/// Timing statistics of the loop.
#[derive(Default)]
struct Timing {
    frame: Histogram,
    lateness: Histogram,
    hop: Histogram,
}

fn health(rt: &Runtime, t: &Timing, steps: u64, wall_s: f64, sim_s: f64) -> Health {
    Health {
        frame: rt.frame,
        wall_s,
        frame_time_p50_us: t.frame.quantile_us(0.5),
        frame_time_p99_us: t.frame.quantile_us(0.99),
        frame_time_max_us: t.frame.max_us(),
        lateness_p50_us: t.lateness.quantile_us(0.5),
        lateness_p99_us: t.lateness.quantile_us(0.99),
        lateness_max_us: t.lateness.max_us(),
        overruns: rt.overruns,
        pilot_loss_events: rt.link.loss_events,
        pilot_lost: rt.link.lost as u32,
        lockstep: rt.lockstep as u32,
        rejected_inputs: rt.guard.rejected,
        clamped_inputs: rt.guard.clamped,
        late_inputs: rt.link.late_inputs,
        unknown_commands: rt.unknown_commands,
        input_hop_p50_us: t.hop.quantile_us(0.5),
        input_hop_p99_us: t.hop.quantile_us(0.99),
        frames_stepped: steps,
        realtime_factor: if wall_s > 0.0 { sim_s / wall_s } else { 0.0 },
    }
}

fn drain(
    rx: &Receiver<PilotInput>,
    rt: &mut Runtime,
    clock: &impl Clock,
    hop: &mut Histogram,
) -> Result<()> {
    while let Some(i) = rx.try_recv()? {
        rt.take(&i, clock.now_ns(), hop);
    }
    Ok(())
}

/// Check the options before anything is opened.
fn validate(a: &ServeArgs) -> Result<()> {
    if a.afap && !a.lockstep {
        bail!("--afap needs --lockstep: with neither a clock nor a pilot to wait for, inputs would land on arbitrary frames");
    }
    if !(a.pilot_timeout_ms.is_finite() && a.pilot_timeout_ms > 0.0) {
        bail!(
            "--pilot-timeout-ms must be a positive number, got {}",
            a.pilot_timeout_ms
        );
    }
    if let Some(d) = a.duration {
        if !(d.is_finite() && d > 0.0) {
            bail!("--duration must be a positive number of seconds, got {d}");
        }
    }
    if let Some(h) = a.altitude_ft {
        if !(h.is_finite() && (-1000.0..=30_000.0).contains(&h)) {
            bail!("--altitude-ft must be between -1000 and 30000 ft, got {h}");
        }
    }
    Ok(())
}

/// Why a model cannot start on `prefix`: one already publishes there.
pub fn prefix_taken(prefix: &str) -> anyhow::Error {
    anyhow::anyhow!(
        "prefix `{prefix}` already has a model: another `rotorlab serve` or `fly` is running on it; stop it or choose another --prefix"
    )
}

/// Run the model process until its duration, a quit command or a signal.
pub fn run(a: &ServeArgs) -> Result<ServeSummary> {
    validate(a)?;
    let mut p = crate::commands::rotor::vehicle(&a.config, &a.rotor)?;
    if let Some(n) = a.steps_per_rev {
        if !(4..=100_000).contains(&n) {
            bail!("--steps-per-rev must be between 4 and 100000, got {n}");
        }
        p.steps_per_rev = n;
    }
    if let Some(h) = a.altitude_ft {
        p.initial.altitude = h;
    }
    if a.rt_priority > 0 && !a.afap {
        if let Err(e) = rotorlab_wire::clock::request_realtime(a.rt_priority) {
            eprintln!("serve: real-time priority refused ({e}); running at normal priority");
        }
    }
    let bus = Bus::open(&a.prefix, "rotorlab-model")?;
    if bus.cleaned_dead_nodes > 0 {
        eprintln!(
            "serve: removed the shared memory left by {} dead process(es)",
            bus.cleaned_dead_nodes
        );
    }
    let states = bus.state_sender()?;
    // Two models on one prefix would interleave their states in every
    // subscriber. (Dead ones were cleaned up when the bus opened.)
    if states.publishers() > 1 {
        return Err(prefix_taken(&a.prefix));
    }
    let health_tx = bus.health_sender()?;
    let inputs = bus.input_receiver()?;
    let commands = bus.command_receiver()?;
    let (model, trim) = initial_model(p.clone(), a.speed, false)?;
    let mut log = match &a.input_log {
        Some(path) => {
            let f =
                File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
            Some(InputLogWriter::new(BufWriter::new(f))?)
        }
        None => None,
    };
    let clock = MonotonicClock::default();
    let wait_start = clock.now_ns();
    while states.subscribers() < a.wait_subscribers {
        let waited = (clock.now_ns() - wait_start) as f64 * 1e-9;
        if waited > a.wait_timeout_s {
            eprintln!(
                "serve: only {} of {} subscribers after {:.1} s; starting anyway",
                states.subscribers(),
                a.wait_subscribers,
                waited
            );
            break;
        }
        if !bus.sleep(Duration::from_millis(1)) {
            bail!("stopped by signal before the first frame");
        }
    }
    let dt = model.dt();
    let dt_ns = (dt * 1e9).round() as u64;
    let timeout_ns = (a.pilot_timeout_ms * 1e6) as u64;
    let t_start = clock.now_ns();
    let mut rt = Runtime {
        guard: StickGuard::new(&p.rigging),
        params: p,
        epoch_time: model.time(),
        model,
        frame: 0,
        epoch: 0,
        frozen: false,
        diverged: false,
        lockstep: a.lockstep,
        measure_hop: a.lockstep && a.afap,
        last_input_flags: 0,
        link: PilotLink::new(timeout_ns, dt_ns, t_start),
        snapshots: BTreeMap::new(),
        unknown_commands: 0,
        overruns: 0,
        off_table: sim_core::OffTableTally::default(),
        off_table_now: sim_core::OffTable::INSIDE,
    };
    let steps_limit = a.duration.map(|d| (d / dt).round() as u64);
    let spin = rotorlab_wire::clock::spin_window(dt, a.spin_us);
    let mut pacer = Pacer::new(t_start, dt_ns);
    let mut timing = Timing::default();
    let mut steps = 0u64;
    let mut sim_s = 0.0;
    let mut last_health = t_start;
    let mut was_lost = false;
    let mut diverged = None;
    let here = rt.locate();
    rt.off_table.record(rt.model.time(), here);
    rt.publish(&states, 0)?;
    'run: loop {
        if steps_limit.is_some_and(|n| steps >= n) || bus.termination_requested() {
            break;
        }
        while let Some(c) = commands.try_recv()? {
            if !rt.command(&c, clock.now_ns()) {
                break 'run;
            }
        }
        let idle = rt.frozen || rt.diverged;
        // As fast as possible only while the pilot drives the pace.
        let tick = if !a.afap {
            Some(pacer.wait(&clock))
        } else {
            if rt.link.lost || idle {
                std::thread::sleep(Duration::from_nanos(dt_ns));
            }
            None
        };
        if a.lockstep && !rt.link.lost && !idle {
            loop {
                drain(&inputs, &mut rt, &clock, &mut timing.hop)?;
                if rt.link.has_input_for(rt.frame) {
                    break;
                }
                let now = clock.now_ns();
                if rt.link.check(now) || bus.termination_requested() {
                    break;
                }
                let left = rt.link.remaining_ns(now).clamp(1_000, 10_000_000);
                inputs.wait_hot(Duration::from_nanos(left), now, spin)?;
            }
        } else {
            drain(&inputs, &mut rt, &clock, &mut timing.hop)?;
            rt.link.check(clock.now_ns());
        }
        if rt.link.lost != was_lost {
            was_lost = rt.link.lost;
            eprintln!(
                "serve: frame {}: pilot {}",
                rt.frame,
                if was_lost {
                    "lost; holding the last input"
                } else {
                    "back"
                }
            );
        }
        let work = clock.now_ns();
        if !idle {
            let u = rt.link.input_for(rt.frame);
            let t = rt.model.time();
            match rt.model.step(&u) {
                Ok(()) => {
                    if let Some(w) = log.as_mut() {
                        w.write(&LoggedInput {
                            frame: rt.frame,
                            time_s: t,
                            stick_in: [u.lat, u.lon, u.col, u.ped],
                        })?;
                    }
                    rt.frame += 1;
                    steps += 1;
                    sim_s += dt;
                    let here = rt.locate();
                    rt.off_table.record(rt.model.time(), here);
                }
                Err(e) => {
                    rt.diverged = true;
                    if a.end_on_diverge {
                        eprintln!("serve: frame {}: {e}; ending the run", rt.frame);
                        diverged = Some(format!("at frame {}: {e}", rt.frame));
                    } else {
                        eprintln!("serve: frame {}: {e}; holding the last good state (reset or restore to go on)", rt.frame);
                    }
                }
            }
        }
        rt.publish(&states, 0)?;
        if diverged.is_some() {
            break 'run;
        }
        let end = clock.now_ns();
        timing.frame.record_ns(end - work);
        if let Some(t) = tick {
            timing.lateness.record_ns(t.lateness_ns());
            if pacer.frame_done(end) {
                rt.overruns += 1;
            }
        }
        if end - last_health >= 1_000_000_000 {
            last_health = end;
            health_tx.send(health(
                &rt,
                &timing,
                steps,
                (end - t_start) as f64 * 1e-9,
                sim_s,
            ))?;
        }
    }
    let end = clock.now_ns();
    let h = health(&rt, &timing, steps, (end - t_start) as f64 * 1e-9, sim_s);
    health_tx.send(h)?;
    let final_state = rt.publish(&states, flags::END)?;
    if let Some(w) = log.as_mut() {
        w.flush()?;
    }
    Ok(ServeSummary {
        health: h,
        final_state,
        cleaned_dead_nodes: bus.cleaned_dead_nodes,
        trim,
        off_table_warning: rt
            .off_table
            .warning(rt.model.params().rotor_model.table_axes()),
        off_table: rt.off_table,
        diverged,
    })
}
