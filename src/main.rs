//! `rotorlab`: wires the command line to the commands' `run` functions.

use anyhow::Result;
use clap::{Parser, Subcommand};
use rotorlab::commands::{bench, sim};

#[derive(Parser)]
#[command(
    name = "rotorlab",
    version,
    about = "Real-time piloted helicopter simulation: launcher and analysis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the model in-process with controls held; write a time history.
    Sim(sim::SimArgs),
    /// Measure how fast the model steps.
    Bench(bench::BenchArgs),
}

fn main() -> Result<()> {
    match Cli::parse().command {
        Command::Sim(a) => {
            let s = sim::run(&a)?;
            if let Some(t) = &s.trim {
                eprintln!(
                    "trimmed at {:.1} kt in {} iterations: pitch {:.2}°, roll {:.2}°, stick lat {:.3} lon {:.3} col {:.3} ped {:.3} in",
                    t.condition.airspeed_kt,
                    t.iterations,
                    t.pitch.to_degrees(),
                    t.roll.to_degrees(),
                    t.stick.lat,
                    t.stick.lon,
                    t.stick.col,
                    t.stick.ped
                );
            }
            eprintln!(
                "simulated {:.3} s in {} frames{}",
                s.sim_time,
                s.frames,
                a.csv.as_ref().map_or(String::new(), |p| format!(
                    "; time history in {}",
                    p.display()
                ))
            );
        }
        Command::Bench(a) => {
            let r = bench::run(&a)?;
            println!(
                "{} steps/rev (dt {:.3} ms): {:.0} steps/s, p50 {:.2} µs, p99 {:.2} µs, {:.0}× real time",
                r.steps_per_rev,
                r.dt_s * 1e3,
                r.steps_per_second,
                r.step_us_p50,
                r.step_us_p99,
                r.realtime_factor
            );
        }
    }
    Ok(())
}
