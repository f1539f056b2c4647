//! `rotorlab watch`: a remote consumer over Zenoh. It subscribes to a
//! vehicle's state and health and prints them, a line per `--every`
//! seconds of sim time. The example for stations on other machines.

use anyhow::{Context, Result};
use std::time::{Duration, Instant};
use visual_bridge::telemetry::{HealthRecord, StateRecord};
use visual_bridge::zenoh_link::{keys, open, Endpoints};
use zenoh::Wait;

/// Options of `rotorlab watch`.
#[derive(Debug, Clone, clap::Args)]
pub struct WatchArgs {
    /// Vehicle name in the keys.
    #[arg(long, default_value = "psh")]
    pub vehicle: String,
    /// Zenoh endpoint(s) of the bridge (or a router).
    #[arg(long, default_values = ["tcp/127.0.0.1:7447"])]
    pub connect: Vec<String>,
    /// Print a state line every this many seconds of sim time.
    #[arg(long, default_value_t = 1.0)]
    pub every: f64,
    /// Stop after this long (s of wall time); default: until the model ends.
    #[arg(long)]
    pub duration: Option<f64>,
}

/// What a watch saw.
#[derive(Debug, Clone, Default)]
pub struct WatchSummary {
    /// Distinct frames received.
    pub states: u64,
    /// Frame numbers skipped between consecutive states.
    pub gaps: u64,
    pub health: u64,
    /// Model publish to this process receiving it over Zenoh (µs); only
    /// meaningful on the machine that runs the model.
    pub latency_p50_us: f64,
    pub latency_p99_us: f64,
}

pub fn run(a: &WatchArgs, out: &mut dyn FnMut(&str)) -> Result<WatchSummary> {
    let e = Endpoints {
        listen: vec![],
        connect: a.connect.clone(),
    };
    let session = open(&e)?;
    let [state_key, health_key, _] = keys(&a.vehicle);
    let states = session
        .declare_subscriber(state_key.clone())
        .wait()
        .map_err(|e| anyhow::anyhow!("cannot subscribe to {state_key}: {e}"))?;
    let health = session
        .declare_subscriber(health_key.clone())
        .wait()
        .map_err(|e| anyhow::anyhow!("cannot subscribe to {health_key}: {e}"))?;
    out(&format!(
        "watching {state_key} via {}",
        a.connect.join(", ")
    ));
    let t0 = Instant::now();
    let mut sum = WatchSummary::default();
    let mut frames = rotorlab_wire::FrameSequence::default();
    let mut next_print = f64::NEG_INFINITY;
    let mut latency = crate::stats::Histogram::default();
    loop {
        if a.duration.is_some_and(|d| t0.elapsed().as_secs_f64() > d) {
            break;
        }
        let Some(sample) = states
            .recv_timeout(Duration::from_millis(100))
            .map_err(|e| anyhow::anyhow!("zenoh: {e}"))?
        else {
            continue;
        };
        let s = StateRecord::decode(&sample.payload().to_bytes()).context("state payload")?;
        // The bridge sends the last frame again flagged END (and a frozen
        // model repeats its frame): count and time each frame once.
        let fresh = frames.fresh(s.frame);
        if fresh {
            latency.record_ns(rotorlab_wire::clock::monotonic_ns().saturating_sub(s.publish_ns));
        }
        if fresh && s.time_s >= next_print {
            next_print = s.time_s + a.every;
            let d = f64::to_degrees;
            out(&format!(
                "t {:7.2} s  frame {:6}  {:6.1} kt  alt {:7.1} ft  roll {:6.2}°  pitch {:6.2}°  hdg {:6.1}°  n_z {:5.2} g  stick {:.2} {:.2} {:.2} {:.2} in{}{}",
                s.time_s,
                s.frame,
                s.airspeed_fps / sim_core::trim::KT_TO_FPS,
                -s.position_ned_ft[2],
                d(s.euler_rad[0]),
                d(s.euler_rad[1]),
                d(s.euler_rad[2]),
                s.load_factor_g,
                s.stick_in[0],
                s.stick_in[1],
                s.stick_in[2],
                s.stick_in[3],
                if s.flags & rotorlab_wire::types::flags::PILOT_LOST != 0 { "  PILOT LOST" } else { "" },
                if s.flags & rotorlab_wire::types::flags::ROTOR_OFF_TABLE != 0 { "  ROTOR MAP OFF TABLE" } else { "" }
            ));
        }
        while let Ok(Some(h)) = health.try_recv() {
            if let Ok(h) = HealthRecord::decode(&h.payload().to_bytes()) {
                sum.health += 1;
                out(&format!(
                    "health: frame time p99 {:.0} us, lateness p99 {:.0} us, {} overruns, {} pilot-loss events, bridge dropped {}",
                    h.frame_time_p99_us, h.lateness_p99_us, h.overruns, h.pilot_loss_events, h.bridge_dropped_frames
                ));
            }
        }
        if s.flags & rotorlab_wire::types::flags::END != 0 {
            out("the model finished");
            break;
        }
    }
    sum.states = frames.count();
    sum.gaps = frames.missing();
    sum.latency_p50_us = latency.quantile_us(0.5);
    sum.latency_p99_us = latency.quantile_us(0.99);
    Ok(sum)
}
