//! `rotorlab bench`: how fast the full model steps on one core.
//!
//! Steps the model from a fixed state for about `--seconds` of wall time,
//! restoring that state every few hundred steps (and on any error) so that
//! an untrimmed flight never wanders far from the start. Reports steps per
//! second, per-step percentiles and the real-time factor (sim seconds per
//! wall second).

use anyhow::{bail, Context, Result};
use serde::Serialize;
use sim_core::rotor_model::{HubAnswer, HubQuery, RotorSurrogate};
use sim_core::{Model, Stick};
use std::path::PathBuf;
use std::sync::Arc;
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
    /// With a rotor map: skip the blade-element run beside it (for
    /// profiling the map model alone; no ratio is reported).
    #[arg(long)]
    pub alone: bool,
    /// With a rotor map: also step the same model on a surrogate that
    /// answers one constant (the map's answer at the start, no flap
    /// dynamics). That is everything but the rotor lookup: its speed-up is
    /// the most any surrogate could give this model.
    #[arg(long, conflicts_with = "alone")]
    pub ceiling: bool,
    /// With a rotor map: step this many vehicles with the map and as many
    /// with the blade-element rotor on every core, trimmed across 0–120 kt
    /// (what a fleet's vehicle-step costs, `bench_fleet`).
    #[arg(long, conflicts_with_all = ["alone", "ceiling", "steps_per_rev"])]
    pub fleet: Option<usize>,
    /// With `--fleet`: threads to step it on (default: every core).
    #[arg(long, requires = "fleet")]
    pub threads: Option<usize>,
}

/// One model's figures.
#[derive(Debug, Clone, Serialize)]
pub struct BenchFigures {
    pub rotor: String,
    /// Steps taken, both kinds of chunk.
    pub steps: u64,
    /// From the chunks timed as a whole (no clock reads between steps).
    pub steps_per_second: f64,
    pub step_us_mean: f64,
    /// From the chunks timed step by step (each includes a clock read).
    pub step_us_p50: f64,
    pub step_us_p99: f64,
    /// Sim seconds per wall second, from the chunks timed as a whole.
    pub realtime_factor: f64,
    pub resets: u64,
}

#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub config: String,
    pub steps_per_rev: usize,
    pub dt_s: f64,
    pub wall_s: f64,
    /// The rotor asked for.
    pub figures: BenchFigures,
    /// With a rotor map: the blade-element rotor, stepped in the same run
    /// (alternating 100-step chunks, so that both see the same machine).
    pub blade_element: Option<BenchFigures>,
    /// Blade-element cost over map cost per step (mean and median).
    pub speedup_mean: Option<f64>,
    pub speedup_p50: Option<f64>,
    /// With `--ceiling`: the model on a constant surrogate, and the
    /// blade-element cost over its cost (mean).
    pub ceiling: Option<BenchFigures>,
    pub ceiling_speedup_mean: Option<f64>,
    /// With `--ceiling`: one evaluation of the airframe alone (flight
    /// frame, fuselage, tails, tail rotor) at the start, µs, and the
    /// blade-element step over it. Every model step evaluates the airframe
    /// at least once, so no rotor surrogate, however cheap, and no cheaper
    /// body equations can make a step faster than that ratio.
    pub airframe_us_mean: Option<f64>,
    pub airframe_bound: Option<f64>,
    /// With `--ceiling`: the ceiling again with the airframe's cost taken
    /// out of both steps (the blade-element step pays it once per
    /// evaluation, four times; the constant surrogate's once): what a
    /// surrogate that cost nothing would reach even if the airframe cost
    /// nothing too. An estimate from the same run's timings.
    pub free_airframe_ceiling: Option<f64>,
}

/// A surrogate that answers the same loads whatever it is asked: the
/// model around the rotor, with the rotor's own cost taken out.
#[derive(Debug)]
struct Frozen {
    answer: HubAnswer,
    load_lag: f64,
}

impl RotorSurrogate for Frozen {
    fn describe(&self) -> String {
        "constant surrogate (the ceiling)".into()
    }
    fn answer(&self, _q: &HubQuery) -> HubAnswer {
        self.answer
    }
    fn load_lag(&self) -> f64 {
        self.load_lag
    }
}

/// Vehicle `p` on a [`Frozen`] copy of its surrogate's answer at the start.
fn frozen(p: &sim_core::Params) -> Option<sim_core::Params> {
    let sim_core::Rotor::Surrogate { surrogate, .. } = &p.rotor_model else {
        return None;
    };
    let start = Model::new(p.clone());
    let q = sim_core::surrogate::hub_query(p, start.state(), &Stick::default());
    let f = Frozen {
        answer: surrogate.answer(&q),
        load_lag: surrogate.load_lag(),
    };
    let mut c = p.clone();
    c.rotor_model = sim_core::Rotor::surrogate(&c, Arc::new(f));
    Some(c)
}

/// The airframe alone, evaluated over and over at one state (see
/// [`BenchReport::airframe_us_mean`]).
struct AirframeTimer {
    p: sim_core::Params,
    state: sim_core::state::StateVector,
    calls: u64,
    wall_us: f64,
}

impl AirframeTimer {
    fn new(p: sim_core::Params) -> AirframeTimer {
        let state = *Model::new(p.clone()).state();
        AirframeTimer {
            p,
            state,
            calls: 0,
            wall_us: 0.0,
        }
    }

    /// 100 evaluations, timed as a whole; `black_box` keeps the compiler
    /// from hoisting or dropping them.
    fn chunk(&mut self) {
        use std::hint::black_box;
        const CALLS: u64 = 100;
        let u = Stick::default();
        let t = Instant::now();
        for _ in 0..CALLS {
            black_box(sim_core::dynamics::airframe_loads_at(
                black_box(&self.p),
                black_box(&self.state),
                black_box(&u),
            ));
        }
        self.wall_us += t.elapsed().as_secs_f64() * 1e6;
        self.calls += CALLS;
    }

    fn us_mean(&self) -> f64 {
        self.wall_us / self.calls.max(1) as f64
    }
}

/// A model stepped from a fixed state, restored every so often.
///
/// Reading the clock costs about 25 ns here, a few per cent of a map
/// model's step, so the mean comes from chunks timed as a whole and the
/// percentiles from chunks timed step by step, the two kinds alternating.
struct Runner {
    m: Model,
    start: sim_core::Snapshot,
    /// Per-step times (µs), for the percentiles.
    samples: Vec<f64>,
    /// Steps and wall time (µs) of the chunks timed as a whole.
    whole_steps: u64,
    whole_us: f64,
    resets: u64,
    chunks: u64,
}

impl Runner {
    fn new(p: sim_core::Params) -> Runner {
        let m = Model::new(p);
        Runner {
            start: m.snapshot(),
            m,
            samples: Vec::with_capacity(1 << 20),
            whole_steps: 0,
            whole_us: 0.0,
            resets: 0,
            chunks: 0,
        }
    }

    /// 100 steps, timed step by step or (every other chunk) as a whole.
    fn chunk(&mut self, reset_every: u64) {
        const STEPS: u64 = 100;
        let u = Stick::default();
        let per_step = self.chunks.is_multiple_of(2);
        self.chunks += 1;
        let whole = Instant::now();
        for _ in 0..STEPS {
            let s = per_step.then(Instant::now);
            let r = self.m.step(&u);
            if let Some(s) = s {
                self.samples.push(s.elapsed().as_secs_f64() * 1e6);
            }
            // A restore is rare and cheap (a copy); it stays in the time.
            if r.is_err() || self.m.frame().is_multiple_of(reset_every.max(1)) {
                self.m.restore(&self.start);
                self.resets += 1;
            }
        }
        if !per_step {
            self.whole_us += whole.elapsed().as_secs_f64() * 1e6;
            self.whole_steps += STEPS;
        }
    }

    fn figures(mut self, dt: f64) -> BenchFigures {
        let n = self.samples.len();
        self.samples.sort_by(f64::total_cmp);
        let pct = |q: f64| {
            self.samples
                .get(((n.max(1) - 1) as f64 * q) as usize)
                .copied()
                .unwrap_or(f64::NAN)
        };
        let (steps, wall_us) = (self.whole_steps as f64, self.whole_us);
        BenchFigures {
            rotor: self.m.params().rotor_model.describe(),
            steps: self.whole_steps + n as u64,
            steps_per_second: steps / (wall_us * 1e-6),
            step_us_mean: wall_us / steps,
            step_us_p50: pct(0.5),
            step_us_p99: pct(0.99),
            realtime_factor: steps * dt / (wall_us * 1e-6),
            resets: self.resets,
        }
    }
}

fn check_seconds(a: &BenchArgs) -> Result<()> {
    if !(a.seconds.is_finite() && a.seconds > 0.0) {
        bail!("--seconds must be positive, got {}", a.seconds);
    }
    Ok(())
}

fn write_json(path: Option<&PathBuf>, report: &impl Serialize) -> Result<()> {
    if let Some(path) = path {
        std::fs::write(path, serde_json::to_string_pretty(report)? + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// `--fleet N`: many vehicles on every core ([`crate::commands::bench_fleet`]);
/// progress goes to `progress`.
pub fn run_fleet(
    a: &BenchArgs,
    progress: &dyn Fn(&str),
) -> Result<crate::commands::bench_fleet::FleetReport> {
    check_seconds(a)?;
    let vehicles = a
        .fleet
        .ok_or_else(|| anyhow::anyhow!("run_fleet needs --fleet"))?;
    let p = crate::commands::rotor::vehicle(&a.config, &a.rotor)?;
    let report = crate::commands::bench_fleet::run(
        &p,
        vehicles,
        a.threads,
        a.seconds,
        a.reset_every,
        progress,
    )?;
    write_json(a.json.as_ref(), &report)?;
    Ok(report)
}

/// The blade-element step over the constant surrogate's, each less the
/// airframe evaluations it makes (`evaluations`: blade-element, surrogate).
/// `None` without the figures, or when the timings leave nothing to divide
/// by (a noisy run can time the airframe above the whole surrogate step).
fn free_airframe_ceiling(
    blade_element: Option<&BenchFigures>,
    ceiling: Option<&BenchFigures>,
    airframe_us: Option<f64>,
    (n_be, n_c): (usize, usize),
) -> Option<f64> {
    let (b, c, a) = (blade_element?, ceiling?, airframe_us?);
    let rest_be = b.step_us_mean - n_be as f64 * a;
    let rest_c = c.step_us_mean - n_c as f64 * a;
    (rest_be > 0.0 && rest_c > 0.0).then(|| rest_be / rest_c)
}

pub fn run(a: &BenchArgs) -> Result<BenchReport> {
    check_seconds(a)?;
    let mut p = crate::commands::rotor::vehicle(&a.config, &a.rotor)?;
    if let Some(n) = a.steps_per_rev {
        if n < 4 {
            bail!("--steps-per-rev must be at least 4, got {n}");
        }
        p.steps_per_rev = n;
    }
    let reference = (!a.alone && !p.rotor_model.is_blade_element()).then(|| {
        let mut b = p.clone();
        b.rotor_model = sim_core::Rotor::BladeElement;
        Runner::new(b)
    });
    let ceiling = a.ceiling.then(|| frozen(&p).map(Runner::new)).flatten();
    if a.ceiling && ceiling.is_none() {
        bail!("--ceiling needs a rotor map (--rotor map FILE)");
    }
    let mut airframe = a.ceiling.then(|| AirframeTimer::new(p.clone()));
    let evaluations = (
        sim_core::Rotor::BladeElement.evaluations_per_step(),
        p.rotor_model.evaluations_per_step(),
    );
    let dt = p.dt();
    let spr = p.steps_per_rev;
    let mut runners: Vec<Runner> = std::iter::once(Runner::new(p))
        .chain(reference)
        .chain(ceiling)
        .collect();
    let t0 = Instant::now();
    // At least one chunk of each kind, however short the run.
    let mut rounds = 0;
    while rounds < 2 || t0.elapsed().as_secs_f64() < a.seconds {
        rounds += 1;
        for r in runners.iter_mut() {
            r.chunk(a.reset_every);
        }
        if let Some(t) = airframe.as_mut() {
            t.chunk();
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let mut figs = runners.into_iter().map(|r| r.figures(dt));
    let figures = figs
        .next()
        .ok_or_else(|| anyhow::anyhow!("no model was stepped"))?;
    let blade_element = figs.next();
    let ceiling = figs.next();
    let report = BenchReport {
        config: a.config.display().to_string(),
        steps_per_rev: spr,
        dt_s: dt,
        wall_s: wall,
        speedup_mean: blade_element
            .as_ref()
            .map(|b| b.step_us_mean / figures.step_us_mean),
        speedup_p50: blade_element
            .as_ref()
            .map(|b| b.step_us_p50 / figures.step_us_p50),
        ceiling_speedup_mean: blade_element
            .as_ref()
            .zip(ceiling.as_ref())
            .map(|(b, c)| b.step_us_mean / c.step_us_mean),
        airframe_us_mean: airframe.as_ref().map(AirframeTimer::us_mean),
        airframe_bound: blade_element
            .as_ref()
            .zip(airframe.as_ref())
            .map(|(b, t)| b.step_us_mean / t.us_mean()),
        free_airframe_ceiling: free_airframe_ceiling(
            blade_element.as_ref(),
            ceiling.as_ref(),
            airframe.as_ref().map(AirframeTimer::us_mean),
            evaluations,
        ),
        figures,
        blade_element,
        ceiling,
    };
    write_json(a.json.as_ref(), &report)?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures(mean_us: f64) -> BenchFigures {
        BenchFigures {
            rotor: "test".into(),
            steps: 1,
            steps_per_second: 1e6 / mean_us,
            step_us_mean: mean_us,
            step_us_p50: mean_us,
            step_us_p99: mean_us,
            realtime_factor: 1.0,
            resets: 0,
        }
    }

    #[test]
    fn the_free_airframe_ceiling_takes_each_steps_evaluations_out() {
        // 4 × (2 + 0.5) µs against 0.5 + 0.5 µs: the rests are 8 and 0.5.
        let (b, c) = (figures(10.0), figures(1.0));
        let f = free_airframe_ceiling(Some(&b), Some(&c), Some(0.5), (4, 1));
        assert_eq!(f, Some(16.0));
        // An airframe timed above the whole surrogate step gives nothing.
        assert_eq!(
            free_airframe_ceiling(Some(&b), Some(&c), Some(1.2), (4, 1)),
            None
        );
        assert_eq!(
            free_airframe_ceiling(None, Some(&c), Some(0.5), (4, 1)),
            None
        );
    }
}
