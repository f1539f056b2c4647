//! `rotorlab bench`: how fast the full model steps on one core.
//!
//! Steps the model from a fixed state for about `--seconds` of wall time,
//! restoring that state every few hundred steps (and on any error) so that
//! an untrimmed flight never wanders far from the start. Reports steps per
//! second, per-step percentiles and the real-time factor (sim seconds per
//! wall second).

use anyhow::{bail, Context, Result};
use serde::Serialize;
use sim_core::{Model, Stick};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Clone, clap::Args)]
pub struct BenchArgs {
    #[command(flatten)]
    pub rotor: crate::commands::rotor::RotorArgs,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Steps per rotor revolution (default: the config's).
    #[arg(long)]
    pub steps_per_rev: Option<usize>,
    /// Wall time to measure for (s).
    #[arg(long, default_value_t = 5.0)]
    pub seconds: f64,
    /// Steps between restores of the starting state.
    #[arg(long, default_value_t = 500)]
    pub reset_every: u64,
    /// Write the figures here as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub config: String,
    pub steps_per_rev: usize,
    pub dt_s: f64,
    pub steps: u64,
    pub wall_s: f64,
    pub steps_per_second: f64,
    pub step_us_p50: f64,
    pub step_us_p99: f64,
    pub realtime_factor: f64,
    pub resets: u64,
}

pub fn run(a: &BenchArgs) -> Result<BenchReport> {
    if !(a.seconds.is_finite() && a.seconds > 0.0) {
        bail!("--seconds must be positive, got {}", a.seconds);
    }
    let mut p = crate::commands::rotor::vehicle(&a.config, &a.rotor)?;
    if let Some(n) = a.steps_per_rev {
        if n < 4 {
            bail!("--steps-per-rev must be at least 4, got {n}");
        }
        p.steps_per_rev = n;
    }
    let mut m = Model::new(p);
    let start = m.snapshot();
    let u = Stick::default();
    let mut samples: Vec<f64> = Vec::with_capacity(1 << 20);
    let (mut steps, mut resets) = (0u64, 0u64);
    let t0 = Instant::now();
    while t0.elapsed().as_secs_f64() < a.seconds {
        for _ in 0..100 {
            let s = Instant::now();
            let r = m.step(&u);
            samples.push(s.elapsed().as_secs_f64() * 1e6);
            steps += 1;
            if r.is_err() || m.frame().is_multiple_of(a.reset_every.max(1)) {
                m.restore(&start);
                resets += 1;
            }
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    samples.sort_by(f64::total_cmp);
    let pct = |q: f64| samples[((samples.len() - 1) as f64 * q) as usize];
    let dt = m.dt();
    let report = BenchReport {
        config: a.config.display().to_string(),
        steps_per_rev: m.params().steps_per_rev,
        dt_s: dt,
        steps,
        wall_s: wall,
        steps_per_second: steps as f64 / wall,
        step_us_p50: pct(0.5),
        step_us_p99: pct(0.99),
        realtime_factor: steps as f64 * dt / wall,
        resets,
    };
    if let Some(path) = &a.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)? + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(report)
}
