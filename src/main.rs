//! `rotorlab`: wires the command line to the commands' `run` functions.

use anyhow::Result;
use clap::{Parser, Subcommand};
use rotorlab::commands::{bench, compare, freq, linearize, response, rotor_map, sim, trim};

#[derive(Parser)]
#[command(
    name = "rotorlab",
    version,
    about = "Real-time piloted helicopter simulation: launcher and analysis"
)]
struct Cli {
    /// Without a command: `fly` with its defaults (the default scripted
    /// flight, recorded to flight.rrd).
    #[command(subcommand)]
    command: Option<Command>,
}

/// `fly`'s defaults, for a bare `rotorlab`.
#[derive(Parser)]
struct DefaultFly {
    #[command(flatten)]
    fly: rotorlab::fly::FlyArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Run the model in-process with controls held; write a time history.
    Sim(sim::SimArgs),
    /// Measure how fast the model steps.
    Bench(bench::BenchArgs),
    /// Trim across airspeeds (JSON, optional CSV).
    Trim(trim::TrimArgs),
    /// Linear model about a trim: full and reduced A, B, modes.
    Linearize(linearize::LinearizeArgs),
    /// Standard input from trim: nonlinear against linear (CSV and SVG).
    Response(response::ResponseArgs),
    /// Frequency response: linear Bode and a nonlinear sweep (CSV and SVG).
    Freq(freq::FreqArgs),
    /// Judge a time history against a stored reference by the FAA
    /// short-term bands (exit code 1 when outside).
    Compare(compare::CompareArgs),
    /// Fly: start the model and the pilot station, record the flight.
    Fly(rotorlab::fly::FlyArgs),
    /// The model process: trim, then fly in real time over shared memory.
    Serve(rotorlab::serve::ServeArgs),
    /// The pilot station (the same program as the `pilot-station` binary).
    Pilot(pilot_io::StationArgs),
    /// The visual bridge (the same program as the `visual-bridge` binary).
    Bridge(visual_bridge::BridgeArgs),
    /// Build or inspect a rotor map (the blade-element rotor's surrogate).
    #[command(subcommand)]
    RotorMap(rotor_map::RotorMapCommand),
    /// Follow a flight over Zenoh and print it (a remote consumer).
    Watch(rotorlab::watch::WatchArgs),
}

fn main() -> Result<()> {
    let command = Cli::parse()
        .command
        .unwrap_or_else(|| Command::Fly(DefaultFly::parse_from(["rotorlab"]).fly));
    match command {
        Command::RotorMap(rotor_map::RotorMapCommand::Build(a)) => {
            let r = rotor_map::build(&a)?;
            eprintln!(
                "built {} nodes in {:.1} s on {} threads ({} past the rotor's lag stop, filled from a neighbour): {} ({:.2} MB file, {:.2} MB in memory); load lag {:.4} s (Lock number {:.2}); flap dynamics at {} points about {} level trims",
                r.nodes,
                r.seconds,
                r.threads,
                r.filled_nodes,
                r.out,
                r.file_bytes as f64 / 1e6,
                r.memory_bytes as f64 / 1e6,
                r.load_lag_s,
                r.lock_number,
                r.flap_points,
                r.flap_trims
            );
            eprintln!(
                "qualification ({:.1} s, kept in the file): {}",
                r.qualify_seconds, r.qualification
            );
        }
        Command::RotorMap(rotor_map::RotorMapCommand::Check(a)) => {
            let r = rotorlab::commands::rotor_check::run(&a, &mut |s| eprintln!("{s}"))?;
            print!("{}", r.table());
            if let Some(dir) = &a.plots {
                eprintln!(
                    "plots: {} (trim.svg and one SVG per response)",
                    dir.display()
                );
            }
            if !r.passed {
                std::process::exit(1);
            }
        }
        Command::RotorMap(rotor_map::RotorMapCommand::Probe(a)) => {
            let r = rotorlab::commands::rotor_probe::run(&a)?;
            print!("{}", r.table(a.threshold_pct));
            if let Some(s) = a.corners.as_deref().and_then(|n| r.corners(n)) {
                print!("{s}");
            }
        }
        Command::RotorMap(rotor_map::RotorMapCommand::Drive(a)) => {
            let r = rotorlab::commands::rotor_drive::run(&a)?;
            print!("{}", r.table());
        }
        Command::RotorMap(rotor_map::RotorMapCommand::Instant(a)) => {
            let r = rotorlab::commands::rotor_instant::run(&a)?;
            print!("{}", r.table());
        }
        Command::RotorMap(rotor_map::RotorMapCommand::Settled(a)) => {
            let r = rotorlab::commands::rotor_settled::run(&a)?;
            print!("{}", r.table());
        }
        Command::RotorMap(rotor_map::RotorMapCommand::Info(a)) => {
            println!("{}", rotor_map::info(&a)?);
        }
        Command::Sim(a) => {
            let s = sim::run(&a)?;
            if let Some(t) = &s.trim {
                eprintln!("trimmed at {}", t.summary());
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
            if let Some(w) = &s.off_table_warning {
                eprintln!("warning: {w}");
            }
        }
        Command::Trim(a) => {
            let sweep = trim::run(&a, |p| {
                let status = if p.converged {
                    format!(
                        "trimmed in {:2} iterations (residual {:.1e})",
                        p.iterations, p.residual
                    )
                } else {
                    p.message
                        .clone()
                        .unwrap_or_else(|| "did not converge".into())
                };
                eprintln!(
                    "{:6.1} kt: {status}; pitch {:6.2}°, roll {:5.2}°, stick % lat {:5.1} lon {:5.1} col {:5.1} ped {:5.1}, {:5.0} hp",
                    p.airspeed_kt,
                    p.pitch_deg,
                    p.roll_deg,
                    p.stick_pct.lat,
                    p.stick_pct.lon,
                    p.stick_pct.col,
                    p.stick_pct.ped,
                    p.main_rotor_power_hp
                );
                if let Some(w) = &p.off_table {
                    eprintln!("         warning: beyond the rotor map's table ({w}): it holds its edge values there");
                }
            })?;
            let ok = sweep.points.iter().filter(|p| p.converged).count();
            eprintln!(
                "{ok}/{} points trimmed in {:.2} s; written to {}",
                sweep.points.len(),
                sweep.wall_s,
                a.out.display()
            );
        }
        Command::Linearize(a) => {
            let t0 = std::time::Instant::now();
            let out = linearize::run(&a)?;
            eprintln!(
                "{} kt: {}-DOF model, {} azimuths averaged, in {:.0} ms; modes:",
                out.airspeed_kt,
                out.reduced_dof,
                out.azimuths_averaged,
                t0.elapsed().as_secs_f64() * 1e3
            );
            let width = out
                .modes
                .iter()
                .map(|m| m.name.chars().count())
                .max()
                .unwrap_or(0);
            for m in &out.modes {
                let when = match (m.period_s, m.time_to_half_s, m.time_to_double_s) {
                    (Some(p), _, _) => format!("period {p:.2} s"),
                    (None, Some(h), _) => format!("time to half {h:.2} s"),
                    (None, None, Some(d)) => format!("time to double {d:.2} s"),
                    _ => String::new(),
                };
                eprintln!(
                    "  {:width$} {:+8.4} {:+8.4}i  ω {:.3} rad/s  ζ {:+.3}  {when}",
                    m.name, m.real, m.imag, m.frequency_rad_s, m.damping_ratio
                );
            }
            eprintln!("written to {}", a.out.display());
        }
        Command::Response(a) => {
            let r = response::run(&a)?;
            eprintln!(
                "{} input: {} samples over {:.1} s; written to {}/response.csv and response.svg",
                r.axis.name(),
                r.time.len(),
                r.time.last().copied().unwrap_or(0.0),
                a.out.display()
            );
            if let Some(w) = &r.off_table_warning {
                eprintln!("warning: {w}");
            }
        }
        Command::Compare(a) => {
            let r = compare::run(&a)?;
            print!("{}", r.table());
            if !r.pass {
                std::process::exit(1);
            }
        }
        Command::Freq(a) => {
            let r = freq::run(&a)?;
            let good = r.nonlinear.iter().filter(|q| q.3 > 0.6).count();
            eprintln!(
                "{} linear points, {} identified ({} with coherence > 0.6); written to {}/freq.csv and freq.svg",
                r.linear.len(),
                r.nonlinear.len(),
                good,
                a.out.display()
            );
        }
        Command::Fly(a) => {
            let s = rotorlab::fly::run(&a, &mut |m| eprintln!("{m}"))?;
            eprintln!(
                "flew {} frames ({} recorded) in {:.1} s wall ({:.1}x real time): {} overruns, {} pilot-loss events, {} inputs rejected, {} clamped, {} late",
                s.frames,
                s.frames_recorded,
                s.wall_s,
                s.realtime_factor,
                s.overruns,
                s.pilot_loss_events,
                s.rejected_inputs,
                s.clamped_inputs,
                s.late_inputs
            );
            eprintln!(
                "frame time p50 {:.0} us / p99 {:.0} us; state hop p50 {:.0} us / p99 {:.0} us; stick to state p99 {:.0} us",
                s.frame_time.p50_us, s.frame_time.p99_us, s.state_hop.p50_us, s.state_hop.p99_us, s.stick_to_state.p99_us
            );
            if let Some(c) = &a.csv {
                eprintln!("state history: {}", c.display());
            }
            eprintln!(
                "pilot input log: {} (replay: --pilot replay {})",
                s.input_log.display(),
                s.input_log.display()
            );
            if let Some(r) = &s.recording {
                eprintln!(
                    "Rerun recording: {} — open it with `rerun {}` (the viewer: `pip install rerun-sdk=={}`)",
                    r.display(),
                    r.display(),
                    visual_bridge::RERUN_VERSION
                );
            }
        }
        Command::Serve(a) => {
            let s = rotorlab::serve::run(&a)?;
            let h = &s.health;
            eprintln!(
                "serve: {} frames stepped in {:.1} s ({:.1}x real time); frame time p50 {:.0} us, p99 {:.0} us; {} overruns, {} pilot-loss events, {} inputs rejected, {} clamped",
                h.frames_stepped,
                h.wall_s,
                h.realtime_factor,
                h.frame_time_p50_us,
                h.frame_time_p99_us,
                h.overruns,
                h.pilot_loss_events,
                h.rejected_inputs,
                h.clamped_inputs
            );
            if let Some(w) = &s.off_table_warning {
                eprintln!("serve: warning: {w}");
            }
            if let Some(d) = &s.diverged {
                anyhow::bail!("the run ended {d} (--end-on-diverge)");
            }
        }
        Command::Bridge(a) => {
            let s = visual_bridge::run(&a)?;
            eprintln!("{}", s.describe());
        }
        Command::Watch(a) => {
            let s = rotorlab::watch::run(&a, &mut |l| println!("{l}"))?;
            eprintln!(
                "watch: {} states ({} frames missing), {} health records; model publish to here p50 {:.0} us, p99 {:.0} us (same machine only)",
                s.states, s.gaps, s.health, s.latency_p50_us, s.latency_p99_us
            );
        }
        Command::Pilot(a) => {
            let s = pilot_io::run(&a)?;
            eprintln!("{}", s.describe());
        }
        Command::Bench(a) if a.fleet.is_some() => {
            let r = bench::run_fleet(&a, &|line| eprintln!("{line}"))?;
            for line in r.lines() {
                println!("{line}");
            }
        }
        Command::Bench(a) => {
            let r = bench::run(&a)?;
            println!("{} steps/rev (dt {:.3} ms)", r.steps_per_rev, r.dt_s * 1e3);
            let all = std::iter::once(&r.figures)
                .chain(r.blade_element.iter())
                .chain(r.ceiling.iter());
            for f in all {
                println!(
                    "  {}: {:.0} steps/s, mean {:.3} µs, p50 {:.3} µs, p99 {:.3} µs, {:.0}× real time",
                    f.rotor,
                    f.steps_per_second,
                    f.step_us_mean,
                    f.step_us_p50,
                    f.step_us_p99,
                    f.realtime_factor
                );
            }
            if let (Some(m), Some(p50)) = (r.speedup_mean, r.speedup_p50) {
                println!("  map speed-up per step (same run): {m:.2}× mean, {p50:.2}× median");
            }
            if let Some(c) = r.ceiling_speedup_mean {
                println!(
                    "  ceiling (any surrogate, same run): {c:.2}× mean; the map reaches {:.0} % of it",
                    100.0 * r.speedup_mean.unwrap_or(f64::NAN) / c
                );
            }
            if let (Some(us), Some(b)) = (r.airframe_us_mean, r.airframe_bound) {
                println!(
                    "  airframe alone (frame, fuselage, tails, tail rotor): {us:.3} µs an evaluation; \
                     blade-element step over it: {b:.2}× (no rotor surrogate can pass this)"
                );
            }
            if r.airframe_us_mean.is_some() {
                let what = match r.free_airframe_ceiling {
                    Some(f) => format!(
                        "{f:.2}× (a surrogate that costs nothing, on an airframe that costs nothing; estimate)"
                    ),
                    None => "not measurable in this run (the airframe timed above the surrogate step; run longer)".into(),
                };
                println!(
                    "  ceiling with the airframe's cost taken out of both steps as well: {what}"
                );
            }
        }
    }
    Ok(())
}
