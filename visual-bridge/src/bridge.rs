//! The bridge loop: sleep until states arrive, log them to Rerun, publish
//! them on Zenoh, forward remote pilot inputs when enabled.

use crate::scene::{Geometry, Scene};
use crate::telemetry::Encoding;
use crate::zenoh_link::{Endpoints, ZenohLink};
use anyhow::{bail, Context, Result};
use rotorlab_wire::clock::monotonic_ns;
use rotorlab_wire::types::{flags, InputSource};
use rotorlab_wire::{Bus, PilotInput};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Options of `visual-bridge` (and `rotorlab bridge`).
#[derive(Debug, Clone, clap::Parser)]
#[command(
    name = "visual-bridge",
    version,
    about = "rotorlab visual bridge: Rerun view and recording, Zenoh publication"
)]
pub struct BridgeArgs {
    /// Service prefix of the run to follow.
    #[arg(long, env = "ROTORLAB_PREFIX", default_value = rotorlab_wire::names::DEFAULT_PREFIX)]
    pub prefix: String,
    /// Vehicle config (rotor radii for the drawing).
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Rerun output: `save FILE.rrd`, `spawn` (a viewer), `connect [URL]`
    /// (a running viewer, default rerun+http://127.0.0.1:9876/proxy) or `off`.
    #[arg(long, num_args = 1..=2, value_names = ["MODE", "TARGET"], default_values = ["off"])]
    pub rerun: Vec<String>,
    /// Publish state and health on Zenoh under rotorlab/<vehicle>/….
    #[arg(long)]
    pub zenoh: bool,
    /// Vehicle name in the Zenoh keys.
    #[arg(long, default_value = "psh")]
    pub vehicle: String,
    /// Zenoh endpoints to listen on (default loopback only).
    #[arg(long, default_values = ["tcp/127.0.0.1:7447"])]
    pub zenoh_listen: Vec<String>,
    /// Zenoh endpoints to connect to (remote stations or routers).
    #[arg(long)]
    pub zenoh_connect: Vec<String>,
    /// Payload encoding on Zenoh.
    #[arg(long, value_enum, default_value = "compact")]
    pub zenoh_encoding: Encoding,
    /// Accept PilotInput from Zenoh (rotorlab/<vehicle>/pilot). Off by
    /// default, so the network cannot fly the aircraft by accident.
    #[arg(long)]
    pub remote_pilot: bool,
    /// Give up if no model frame arrives for this long (s); default: wait.
    #[arg(long)]
    pub give_up_after: Option<f64>,
}

/// What a bridge run did.
#[derive(Debug, Clone, Default)]
pub struct BridgeSummary {
    pub frames: u64,
    pub dropped_frames: u64,
    pub remote_inputs: u64,
    pub ended_by: String,
}

impl BridgeSummary {
    pub fn describe(&self) -> String {
        format!(
            "visual bridge: {} frames logged, {} dropped, {} remote inputs; {}",
            self.frames, self.dropped_frames, self.remote_inputs, self.ended_by
        )
    }
}

fn recording(a: &BridgeArgs) -> Result<Option<rerun::RecordingStream>> {
    let b = rerun::RecordingStreamBuilder::new("rotorlab");
    let mode = a.rerun.first().map(String::as_str).unwrap_or("off");
    let target = a.rerun.get(1);
    Ok(match mode {
        "off" => None,
        "save" => {
            let Some(path) = target else {
                bail!("--rerun save needs a file: --rerun save flight.rrd");
            };
            Some(b.save(path).with_context(|| format!("cannot write the recording {path}"))?)
        }
        "spawn" => Some(b.spawn().context(
            "cannot spawn the Rerun viewer (install it with `pip install rerun-sdk==0.36.3`); or use --rerun save FILE.rrd",
        )?),
        "connect" => {
            let url = target
                .cloned()
                .unwrap_or_else(|| "rerun+http://127.0.0.1:9876/proxy".into());
            Some(
                b.connect_grpc_opts(url.clone())
                    .with_context(|| format!("cannot connect to the Rerun viewer at {url}"))?,
            )
        }
        other => bail!("--rerun must be `save FILE`, `spawn`, `connect [URL]` or `off`; got `{other}`"),
    })
}

pub fn run(a: &BridgeArgs) -> Result<BridgeSummary> {
    let params = sim_core::config::load(&a.config)?;
    let geometry = Geometry {
        rotor_radius_ft: params.rotor.radius,
        tail_rotor_radius_ft: params.tail_rotor.radius,
    };
    let mut scene = recording(a)?.map(|r| Scene::new(r, geometry));
    let mut zenoh = if a.zenoh || a.remote_pilot {
        let e = Endpoints {
            listen: a.zenoh_listen.clone(),
            connect: a.zenoh_connect.clone(),
        };
        Some(ZenohLink::open(
            &a.vehicle,
            &e,
            a.zenoh_encoding,
            a.remote_pilot,
        )?)
    } else {
        None
    };
    if scene.is_none() && zenoh.is_none() {
        bail!("nothing to do: choose --rerun save FILE|spawn|connect and/or --zenoh");
    }
    let bus = Bus::open(&a.prefix, "visual-bridge")?;
    let states = bus.state_receiver(1024)?;
    let health = bus.health_receiver()?;
    let inputs = if a.remote_pilot {
        Some(bus.input_sender()?)
    } else {
        None
    };
    let mut sum = BridgeSummary::default();
    let mut frames = rotorlab_wire::FrameSequence::default();
    let mut last_seen = Instant::now();
    let mut seq = 0u64;
    'run: loop {
        if bus.termination_requested() {
            sum.ended_by = "stopped by signal".into();
            break;
        }
        states.wait(Duration::from_millis(20))?;
        let mut got = false;
        while let Some(s) = states.try_recv()? {
            got = true;
            // A frozen model repeats its frame, and the last frame comes
            // again flagged END: each frame is logged once.
            let fresh = frames.fresh(s.frame);
            (sum.frames, sum.dropped_frames) = (frames.count(), frames.missing());
            if fresh {
                // Zenoh first: remote consumers should not wait for the
                // recording.
                if let Some(z) = &zenoh {
                    z.state(&s)?;
                }
                if let Some(sc) = scene.as_mut() {
                    sc.state(&s)?;
                }
            }
            if s.has(flags::END) {
                sum.ended_by = "the model finished".into();
                // Remote consumers learn the end from the flag.
                if let (false, Some(z)) = (fresh, &zenoh) {
                    z.state(&s)?;
                }
                // Its final Health was published just before.
                while let Some(h) = health.try_recv()? {
                    if let Some(sc) = scene.as_mut() {
                        sc.health(&h, sum.dropped_frames)?;
                    }
                    if let Some(z) = &zenoh {
                        z.health(&h, sum.dropped_frames)?;
                    }
                }
                break 'run;
            }
        }
        while let Some(h) = health.try_recv()? {
            if let Some(sc) = scene.as_mut() {
                sc.health(&h, sum.dropped_frames)?;
            }
            if let Some(z) = &zenoh {
                z.health(&h, sum.dropped_frames)?;
            }
        }
        if let (Some(z), Some(tx)) = (zenoh.as_mut(), &inputs) {
            for r in z.pilot_inputs() {
                let mut i = PilotInput::new(r.frame, r.time_s, r.stick_in, InputSource::Remote);
                i.seq = seq;
                i.sample_ns = monotonic_ns();
                i.buttons = r.buttons;
                i.epoch = r.epoch;
                tx.send(i)?;
                seq += 1;
                sum.remote_inputs += 1;
            }
        }
        if got {
            last_seen = Instant::now();
        } else if a
            .give_up_after
            .is_some_and(|limit| last_seen.elapsed().as_secs_f64() > limit)
        {
            sum.ended_by = "no model frame".into();
            break;
        }
    }
    if let Some(sc) = &scene {
        sc.recording()
            .flush_blocking()
            .map_err(|e| anyhow::anyhow!("cannot flush the recording: {e}"))?;
    }
    Ok(sum)
}
