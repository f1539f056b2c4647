//! `rotorlab bench --rotor map FILE --fleet N`: many vehicles at once.
//!
//! A map is built for fleets (issue 6: many vehicles, batches), and a fleet
//! is not one vehicle stepped over and over from one state: its vehicles sit
//! in different cells of the table, so they share the cores' caches with
//! each other, and every core is busy. This steps N vehicles with the map
//! and N with the blade-element rotor on every core, the two kinds in
//! alternate rounds so that both see the same machine, and reports what a
//! vehicle-step costs each and how many vehicles each could fly in real
//! time.
//!
//! The vehicles are trimmed in level flight at airspeeds spread over
//! hover to 120 kt (each rotor trims its own), and each holds its own small
//! stick offset from its trim, so no two fly the same state; each is put
//! back at its trim every `--reset-every` steps (and on a diverged step).

use anyhow::{bail, Result};
use serde::Serialize;
use sim_core::trim::{trimmed_model, TrimCondition, TrimResult};
use sim_core::{Model, Params, Rotor, Snapshot, Stick};
use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Barrier;
use std::time::{Duration, Instant};

/// The trim speeds the fleet is spread over (kt).
pub const FLEET_SPEEDS_KT: [f64; 7] = [0.0, 20.0, 40.0, 60.0, 80.0, 100.0, 120.0];

/// Steps each vehicle takes in a round, between the two kinds' turns.
const ROUND_STEPS: u64 = 20;

/// One kind of rotor across the fleet.
#[derive(Debug, Clone, Serialize)]
pub struct FleetFigures {
    pub rotor: String,
    /// Vehicle-steps taken, every thread.
    pub vehicle_steps: u64,
    /// Thread time per vehicle-step (µs): the cost of one vehicle's step on
    /// a core shared with the rest of the fleet.
    pub vehicle_step_us: f64,
    /// Vehicles the machine could fly in real time at this cost, on every
    /// thread: threads × dt / cost.
    pub real_time_vehicles: f64,
    /// Vehicles put back at their trims.
    pub resets: u64,
}

#[derive(Debug, Clone, Serialize)]
pub struct FleetReport {
    pub vehicles: usize,
    pub threads: usize,
    pub dt_s: f64,
    pub wall_s: f64,
    /// The level trims the vehicles are spread over (kt).
    pub speeds_kt: Vec<f64>,
    /// Why the fleet stops short of 120 kt, when it does.
    pub short_of_top: Option<String>,
    pub map: FleetFigures,
    pub blade_element: FleetFigures,
    /// Blade-element cost over map cost per vehicle-step, same run.
    pub speedup: f64,
}

impl FleetReport {
    /// For people.
    pub fn lines(&self) -> Vec<String> {
        let mut out = vec![format!(
            "fleet of {} vehicles per rotor on {} threads (trimmed at {} kt, each with its own stick offset), dt {:.3} ms, {:.1} s",
            self.vehicles,
            self.threads,
            self.speeds_kt
                .iter()
                .map(|v| format!("{v:.0}"))
                .collect::<Vec<_>>()
                .join(", "),
            self.dt_s * 1e3,
            self.wall_s
        )];
        if let Some(why) = &self.short_of_top {
            out.push(format!("  {why}: no vehicle flies faster"));
        }
        for f in [&self.map, &self.blade_element] {
            out.push(format!(
                "  {}: {:.3} µs per vehicle-step ({} steps, {} resets): {:.0} vehicles in real time",
                f.rotor, f.vehicle_step_us, f.vehicle_steps, f.resets, f.real_time_vehicles
            ));
        }
        out.push(format!(
            "  map speed-up per vehicle-step, fleet (same run): {:.2}×",
            self.speedup
        ));
        out
    }
}

/// A vehicle of the fleet: its model, its trim to go back to, its stick.
struct Vehicle {
    m: Model,
    start: Snapshot,
    stick: Stick,
}

/// What a fleet thread steps: a vehicle, or in tests one that fails on
/// purpose.
trait Steps: Send {
    /// `n` steps, resetting every `reset_every`; returns the resets.
    fn steps(&mut self, n: u64, reset_every: u64) -> u64;
}

impl Vehicle {
    fn new(p: &Params, t: &TrimResult, i: usize) -> Vehicle {
        let m = trimmed_model(p, t);
        // Offsets up to 0.2 in of cyclic: small enough to stay near the
        // trim for the steps between resets, different for every vehicle of
        // a speed (15 combinations).
        let stick = Stick {
            lat: 0.1 * ((i % 5) as f64 - 2.0),
            lon: 0.1 * ((i / 5 % 3) as f64 - 1.0),
            col: 0.0,
            ped: 0.0,
        };
        Vehicle {
            start: m.snapshot(),
            m,
            stick,
        }
    }
}

impl Steps for Vehicle {
    /// `n` steps; back to the trim on a diverged step or every `reset_every`.
    fn steps(&mut self, n: u64, reset_every: u64) -> u64 {
        let mut resets = 0;
        for _ in 0..n {
            let r = self.m.step(&self.stick);
            if r.is_err() || self.m.frame().is_multiple_of(reset_every.max(1)) {
                self.m.restore(&self.start);
                resets += 1;
            }
        }
        resets
    }
}

/// Each rotor's level trims at [`FLEET_SPEEDS_KT`], continued in 5 kt
/// steps from hover as `rotorlab trim --speeds 0:120:5` does. The sweep
/// stops at the first speed that does not trim (a coarse map may stall
/// short of 120 kt) and says why; the fleet then flies the speeds below.
fn trims(p: &Params, progress: &dyn Fn(&str)) -> Result<(Vec<TrimResult>, Option<String>)> {
    const STEP_KT: f64 = 5.0;
    let top = FLEET_SPEEDS_KT[FLEET_SPEEDS_KT.len() - 1];
    let conds: Vec<TrimCondition> = (0..=(top / STEP_KT).round() as usize)
        .map(|k| TrimCondition::level(k as f64 * STEP_KT, p.initial.altitude))
        .collect();
    // A trim the fleet flies: converged, at one of its speeds.
    let flown = |t: &TrimResult| t.converged && FLEET_SPEEDS_KT.contains(&t.condition.airspeed_kt);
    let mut results = crate::commands::trim::continued(p, &conds, false, |t| {
        if flown(t) {
            progress(&format!("  trimmed at {:.0} kt", t.condition.airspeed_kt));
        }
    })?;
    let short = match results.last() {
        Some(t) if !t.converged => Some(format!(
            "the {} does not trim at {} kt ({})",
            p.rotor_model.describe(),
            t.condition.airspeed_kt,
            t.message.as_deref().unwrap_or("no reason given")
        )),
        _ => None,
    };
    results.retain(flown);
    Ok((results, short))
}

/// Per-thread sums for one kind of rotor.
#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    steps: u64,
    busy: Duration,
    resets: u64,
}

impl Tally {
    fn add(self, o: Tally) -> Tally {
        Tally {
            steps: self.steps + o.steps,
            busy: self.busy + o.busy,
            resets: self.resets + o.resets,
        }
    }
}

/// `shares[k]` is thread k's share of the map vehicles and of the
/// blade-element ones. Every thread runs rounds until `seconds` have passed:
/// all threads step their map vehicles, wait for each other, then their
/// blade-element vehicles, and wait again. Only a thread's own stepping is
/// timed, not its waits. A model step returns its errors and should not
/// panic; if one does, its thread still meets the others at the barriers
/// (a thread that left would leave them waiting for ever), the fleet stops
/// at the end of that round, and the run is an error.
fn race<V: Steps>(
    mut shares: Vec<[Vec<V>; 2]>,
    seconds: f64,
    reset_every: u64,
) -> Result<([Tally; 2], Duration)> {
    let threads = shares.len();
    let barrier = Barrier::new(threads);
    let stop = AtomicBool::new(false);
    let panicked = AtomicBool::new(false);
    let t0 = Instant::now();
    let deadline = Duration::from_secs_f64(seconds);
    let tallies: Option<Vec<[Tally; 2]>> = std::thread::scope(|s| {
        let handles: Vec<_> = shares
            .iter_mut()
            .enumerate()
            .map(|(k, share)| {
                let (barrier, stop, panicked) = (&barrier, &stop, &panicked);
                s.spawn(move || {
                    let mut tally = [Tally::default(); 2];
                    let mut rounds = 0u64;
                    loop {
                        // Thread 0 decides for all, before the barrier, so
                        // that every thread runs the same rounds and none
                        // is left waiting.
                        if k == 0 {
                            let done = rounds >= 2 && t0.elapsed() >= deadline;
                            stop.store(done || panicked.load(Ordering::Relaxed), Ordering::Relaxed);
                        }
                        barrier.wait();
                        if stop.load(Ordering::Relaxed) {
                            break;
                        }
                        rounds += 1;
                        for (kind, vehicles) in share.iter_mut().enumerate() {
                            let t = Instant::now();
                            let stepped = std::panic::catch_unwind(AssertUnwindSafe(|| {
                                vehicles
                                    .iter_mut()
                                    .map(|v| v.steps(ROUND_STEPS, reset_every))
                                    .sum::<u64>()
                            }));
                            let resets = stepped.unwrap_or_else(|_| {
                                panicked.store(true, Ordering::Relaxed);
                                0
                            });
                            tally[kind] = tally[kind].add(Tally {
                                steps: ROUND_STEPS * vehicles.len() as u64,
                                busy: t.elapsed(),
                                resets,
                            });
                            barrier.wait();
                        }
                    }
                    tally
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().ok())
            .collect::<Option<Vec<_>>>()
    });
    let tallies = tallies.ok_or_else(|| anyhow::anyhow!("a fleet thread panicked"))?;
    if panicked.load(Ordering::Relaxed) {
        bail!("a vehicle's step panicked (a bug: steps return their errors); the fleet stopped");
    }
    let sum = tallies.iter().fold([Tally::default(); 2], |a, t| {
        [a[0].add(t[0]), a[1].add(t[1])]
    });
    Ok((sum, t0.elapsed()))
}

/// The fleet run: `p` flies a rotor map; its blade-element twin is made
/// here.
pub fn run(
    p: &Params,
    vehicles: usize,
    threads: Option<usize>,
    seconds: f64,
    reset_every: u64,
    progress: &dyn Fn(&str),
) -> Result<FleetReport> {
    if p.rotor_model.is_blade_element() {
        bail!("--fleet compares a rotor map with the blade-element rotor: give --rotor map FILE");
    }
    if vehicles == 0 {
        bail!("--fleet must be at least 1 vehicle");
    }
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, vehicles);
    let mut be = p.clone();
    be.rotor_model = Rotor::BladeElement;
    progress("trimming the map model");
    let (map_trims, map_short) = trims(p, progress)?;
    progress("trimming the blade-element model");
    let (be_trims, be_short) = trims(&be, progress)?;
    let speeds = map_trims.len().min(be_trims.len());
    let short_of_top = map_short.or(be_short);
    if let Some(why) = &short_of_top {
        progress(&format!("{why}: the fleet flies the speeds below"));
    }
    if speeds == 0 {
        bail!(
            "no fleet speed trims with both rotors: {}",
            short_of_top.unwrap_or_default()
        );
    }
    // Vehicle i flies trim i mod `speeds`; thread i mod threads steps it.
    let mut shares: Vec<[Vec<Vehicle>; 2]> =
        (0..threads).map(|_| [Vec::new(), Vec::new()]).collect();
    for i in 0..vehicles {
        let (s, n) = (i % speeds, i / speeds);
        let share = &mut shares[i % threads];
        share[0].push(Vehicle::new(p, &map_trims[s], n));
        share[1].push(Vehicle::new(&be, &be_trims[s], n));
    }
    progress(&format!(
        "stepping {vehicles} vehicles per rotor on {threads} threads for {seconds} s"
    ));
    let ([map, blade], wall) = race(shares, seconds, reset_every)?;
    let dt = p.dt();
    let figures = |rotor: String, t: Tally| {
        let us = t.busy.as_secs_f64() * 1e6 / t.steps.max(1) as f64;
        FleetFigures {
            rotor,
            vehicle_steps: t.steps,
            vehicle_step_us: us,
            real_time_vehicles: threads as f64 * dt / (us * 1e-6),
            resets: t.resets,
        }
    };
    let map = figures(p.rotor_model.describe(), map);
    let blade_element = figures(be.rotor_model.describe(), blade);
    Ok(FleetReport {
        vehicles,
        threads,
        dt_s: dt,
        wall_s: wall.as_secs_f64(),
        speeds_kt: FLEET_SPEEDS_KT[..speeds].to_vec(),
        short_of_top,
        speedup: blade_element.vehicle_step_us / map.vehicle_step_us,
        map,
        blade_element,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts its steps, and panics at step `panic_at` if given (the
    /// fault a model step should never have).
    struct Counter {
        taken: u64,
        panic_at: Option<u64>,
    }

    impl Steps for Counter {
        fn steps(&mut self, n: u64, _reset_every: u64) -> u64 {
            for _ in 0..n {
                self.taken += 1;
                if Some(self.taken) == self.panic_at {
                    panic!("injected fault at step {}", self.taken);
                }
            }
            0
        }
    }

    fn fleet(panic_at: Option<u64>) -> Vec<[Vec<Counter>; 2]> {
        let c = |panic_at| Counter { taken: 0, panic_at };
        vec![
            [vec![c(None)], vec![c(None)]],
            [vec![c(panic_at)], vec![c(None)]],
        ]
    }

    /// `race` on another thread, given up on after 60 s (a hang fails the
    /// test instead of stalling the suite).
    fn race_within_a_minute(shares: Vec<[Vec<Counter>; 2]>, seconds: f64) -> Result<[Tally; 2]> {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(race(shares, seconds, 500).map(|(t, _)| t));
        });
        rx.recv_timeout(Duration::from_secs(60))
            .expect("the fleet hung at its barrier")
    }

    #[test]
    fn both_kinds_take_the_same_rounds() {
        let [map, blade] = race_within_a_minute(fleet(None), 0.0).expect("a healthy fleet runs");
        // Two threads, two rounds (the least a run takes), ROUND_STEPS each.
        assert_eq!(map.steps, 2 * 2 * ROUND_STEPS);
        assert_eq!(blade.steps, map.steps);
    }

    #[test]
    fn a_vehicle_that_panics_stops_the_fleet_instead_of_hanging_it() {
        let e = race_within_a_minute(fleet(Some(2 * ROUND_STEPS + 5)), 3600.0)
            .expect_err("a panicked step is an error");
        assert!(e.to_string().contains("panicked"), "{e}");
    }
}
