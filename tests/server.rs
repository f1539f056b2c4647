//! The real-time server with real processes: `rotorlab fly`, `serve` and
//! `pilot` talking through iceoryx2 shared memory. Each test uses its own
//! service prefix and checks that nothing is left behind.

use rotorlab_wire::bus::any_service_exists;
use rotorlab_wire::types::flags;
use rotorlab_wire::{ServiceNames, SimState};

mod procs;
use procs::{cores_alone, cores_shared, prefix, root, tmp, Commander, Watch, BIN};
use std::path::PathBuf;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn rotorlab(args: &[&str]) -> Output {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "rotorlab {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn spawn(args: &[&str]) -> Child {
    Command::new(BIN)
        .args(args)
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// `rotorlab fly` with a fresh prefix, a CSV and a summary.
fn fly(test: &str, tag: &str, extra: &[&str]) -> (Vec<u8>, serde_json::Value, PathBuf) {
    let csv = tmp(test, &format!("{tag}.csv"));
    let json = tmp(test, &format!("{tag}.json"));
    let log = tmp(test, &format!("{tag}-inputs.csv"));
    let p = prefix(&format!("{test}-{tag}"));
    let mut args = vec![
        "fly",
        "--prefix",
        &p,
        "--csv",
        csv.to_str().unwrap(),
        "--summary-json",
        json.to_str().unwrap(),
        "--input-log",
        log.to_str().unwrap(),
        "--rerun",
        "off",
    ];
    args.extend_from_slice(extra);
    rotorlab(&args);
    assert_no_leftovers(&p);
    let summary = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    (std::fs::read(&csv).unwrap(), summary, log)
}

fn assert_no_leftovers(prefix: &str) {
    let names = ServiceNames::new(prefix).unwrap();
    assert!(
        !any_service_exists(&names).unwrap(),
        "services of {prefix} were left behind"
    );
}

fn sim(test: &str, script: &str, duration: &str) -> Vec<u8> {
    let csv = tmp(test, "sim.csv");
    rotorlab(&[
        "sim",
        "--script",
        script,
        "--duration",
        duration,
        "--csv",
        csv.to_str().unwrap(),
    ]);
    std::fs::read(&csv).unwrap()
}

fn rows(csv: &[u8]) -> usize {
    csv.iter().filter(|&&b| b == b'\n').count() - 1
}

#[test]
fn issue4_lockstep_flight_is_byte_identical_to_in_process_sim() {
    let _cores = cores_shared();
    let t = "lockstep";
    let script = "configs/maneuvers/long-impulse.toml";
    let args = ["--pilot", "script", script, "--duration", "3", "--lockstep"];
    // Two flights at once, on their own prefixes: also proves isolation.
    let other = std::thread::spawn(move || fly(t, "b", &args).0);
    let (a, summary, _) = fly(t, "a", &args);
    let b = other.join().unwrap();
    let s = sim(t, script, "3");
    assert_eq!(rows(&a), 249, "3 s at 24 steps/rev plus frame 0");
    assert!(
        a == s,
        "lock-step flight differs from `rotorlab sim --script`"
    );
    assert!(a == b, "two lock-step flights differ");
    assert_eq!(summary["frames"], 248);
    assert_eq!(summary["pilot_loss_events"], 0);
}

#[test]
fn issue4_replaying_an_input_log_reproduces_the_flight() {
    let _cores = cores_shared();
    let t = "replay";
    let (a, _, log) = fly(
        t,
        "orig",
        &[
            "--pilot",
            "script",
            "configs/maneuvers/lat-impulse.toml",
            "--duration",
            "4",
            "--afap",
        ],
    );
    let log_s = log.to_str().unwrap().to_string();
    let (b, summary, log2) = fly(t, "replay", &["--pilot", "replay", &log_s, "--afap"]);
    assert_eq!(summary["frames"], 331, "duration comes from the log");
    assert!(a == b, "replayed flight differs from the original");
    assert_eq!(std::fs::read(&log).unwrap(), std::fs::read(&log2).unwrap());
}

#[test]
fn issue4_real_time_and_as_fast_as_possible_agree() {
    let _cores = cores_alone();
    let t = "speed";
    let args = [
        "--pilot",
        "script",
        "configs/maneuvers/pedal-doublet.toml",
        "--duration",
        "3",
    ];
    let (rt, s_rt, _) = fly(t, "rt", &args);
    let mut fast = args.to_vec();
    fast.push("--afap");
    let (af, s_af, _) = fly(t, "afap", &fast);
    assert_eq!(s_rt["lockstep"], false);
    let rt_factor = s_rt["realtime_factor"].as_f64().unwrap();
    let af_factor = s_af["realtime_factor"].as_f64().unwrap();
    assert!(
        (0.9..1.1).contains(&rt_factor),
        "real time ran at {rt_factor}x"
    );
    assert!(
        af_factor > 3.0,
        "as fast as possible ran at only {af_factor}x"
    );
    // Real time does not wait for a late input: it flies the one it holds
    // and counts the late one. On a shared 2-core machine the station can
    // miss a 12 ms frame now and then, so a few are allowed, never more
    // than 1 % of the frames; with none the histories are bit-identical,
    // with some the doublet's reversals may move by a frame and the real-time
    // flight is judged against the lock-step one by the FAA bands.
    let late = s_rt["late_inputs"].as_u64().unwrap();
    let frames = s_rt["frames"].as_u64().unwrap();
    eprintln!("real time: {late} late inputs in {frames} frames, {rt_factor:.3}x");
    assert!(
        late * 100 <= frames,
        "{late} of {frames} inputs missed their frame in real time"
    );
    if late == 0 {
        assert!(
            rt == af,
            "real-time and as-fast-as-possible histories differ"
        );
    } else {
        let (run, reference) = (tmp(t, "rt.csv"), tmp(t, "afap.csv"));
        let out = procs::rotorlab(&[
            "compare",
            run.to_str().unwrap(),
            reference.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "with {late} late inputs the real-time flight left the bands:\n{}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
}

#[test]
fn issue4_pilot_crash_is_flagged_within_100_ms_and_a_new_station_resumes() {
    let _cores = cores_alone();
    let p = prefix("pilot-crash");
    let watch = Watch::new(&p);
    let mut model = spawn(&[
        "serve",
        "--prefix",
        &p,
        "--duration",
        "8",
        "--wait-subscribers",
        "2",
    ]);
    let mut station = spawn(&["pilot", "--prefix", &p, "--hold=0.25,0,0,0"]);
    let (s, _) = watch
        .until(Duration::from_secs(10), |s| s.pilot_in[0] == 0.25)
        .expect("the station never took control");
    assert!(!s.has(flags::PILOT_LOST));
    std::thread::sleep(Duration::from_millis(300));
    station.kill().unwrap(); // SIGKILL
    let killed = Instant::now();
    station.wait().unwrap();
    let mut last_input: Option<SimState> = None;
    let mut lost: Option<(SimState, Instant)> = None;
    let t0 = Instant::now();
    while lost.is_none() && t0.elapsed() < Duration::from_secs(2) {
        if let Some(s) = watch.next(Duration::from_millis(50)) {
            if s.has(flags::PILOT_LOST) {
                lost = Some((s, Instant::now()));
            } else if last_input.is_none_or(|l| s.input_seq > l.input_seq) {
                last_input = Some(s);
            }
        }
    }
    let (lost, seen) = lost.expect("pilot loss never flagged");
    // In the model's own frames: from the last input applied to the first
    // state that carries the flag.
    let last = last_input.expect("no input before the kill");
    let model_ms = (lost.frame - last.frame) as f64 * lost.dt_s * 1e3;
    let wall = seen.duration_since(killed);
    eprintln!(
        "pilot loss flagged {model_ms:.1} ms after the last input (model frames), {:.1} ms after kill -9 (wall, seen here)",
        wall.as_secs_f64() * 1e3
    );
    assert!(
        model_ms <= 100.0,
        "flagged {model_ms} ms after the last input"
    );
    // The wall-clock figure also carries this machine's scheduling; a
    // gross failure (a missed timeout) would be far beyond this bound.
    assert!(wall < Duration::from_millis(150), "flagged after {wall:?}");
    assert_eq!(lost.pilot_loss_events, 1);
    assert_eq!(lost.pilot_in[0], 0.25, "last valid input held");
    // The model keeps stepping while the pilot is gone.
    let (later, _) = watch
        .until(Duration::from_secs(2), |s| s.frame >= lost.frame + 40)
        .expect("the model stopped stepping");
    assert!(later.has(flags::PILOT_LOST));
    let mut station2 = spawn(&["pilot", "--prefix", &p, "--hold=-0.5,0,0,0"]);
    let (back, _) = watch
        .until(Duration::from_secs(5), |s| s.pilot_in[0] == -0.5)
        .expect("the restarted station never took control");
    assert!(!back.has(flags::PILOT_LOST));
    assert!(model.wait().unwrap().success());
    let _ = station2.wait();
    drop(watch);
    assert_no_leftovers(&p);
}

/// Stops or resumes a process (`-STOP`, `-CONT`): a station that hangs
/// instead of crashing.
fn signal(child: &Child, sig: &str) {
    let ok = procs::signal(&child.id().to_string(), sig);
    assert!(ok, "kill {sig} {} failed", child.id());
}

/// The last state received over `d`.
fn latest(watch: &Watch, d: Duration) -> SimState {
    *watch.over(d).last().expect("no state received")
}

/// A station hung for `hang`, and every state published meanwhile and for
/// `after` once it resumes.
fn hang(watch: &Watch, station: &Child, hang: Duration, after: Duration) -> Vec<SimState> {
    signal(station, "-STOP");
    let mut seen = watch.over(hang);
    signal(station, "-CONT");
    seen.extend(watch.over(after));
    seen
}

/// Model time spanned by `states` (s), from their frame numbers.
fn span_s(states: &[SimState]) -> f64 {
    let (a, b) = (states.first().unwrap(), states.last().unwrap());
    (b.frame - a.frame) as f64 * b.dt_s
}

#[test]
fn issue4_a_hung_pilot_station_is_ridden_out_or_flagged_and_the_model_keeps_time() {
    let _cores = cores_alone();
    for mode in ["real time", "lock-step"] {
        let p = prefix(&format!("pilot-hang-{}", &mode[..4]));
        let watch = Watch::new(&p);
        let mut args = vec![
            "serve",
            "--prefix",
            &p,
            "--duration",
            "6",
            "--wait-subscribers",
            "2",
        ];
        if mode == "lock-step" {
            args.push("--lockstep");
        }
        let mut model = spawn(&args);
        let mut station = spawn(&["pilot", "--prefix", &p, "--hold=0.25,0,0,0"]);
        watch
            .until(Duration::from_secs(10), |s| s.pilot_in[0] == 0.25)
            .expect("the station never took control");
        let before = latest(&watch, Duration::from_millis(200));

        // Hung for less than the pilot timeout (100 ms): in real time the
        // frames it misses fly the held input and count it late; lock-step
        // waits for it. Either way the link stays up.
        let short = hang(
            &watch,
            &station,
            Duration::from_millis(30),
            Duration::from_millis(300),
        );
        let end = *short.last().unwrap();
        assert!(
            short.iter().all(|s| !s.has(flags::PILOT_LOST)),
            "{mode}: a 30 ms hang was taken for pilot loss"
        );
        assert_eq!(end.pilot_loss_events, 0, "{mode}");
        assert!(
            end.input_seq > before.input_seq,
            "{mode}: the station never resumed"
        );
        let late = end.late_inputs - before.late_inputs;
        eprintln!("{mode}: a 30 ms hang left {late} inputs late");
        if mode == "real time" {
            assert!(
                late >= 1,
                "real time: no input was late through a 30 ms hang"
            );
        } else {
            assert_eq!(late, 0, "lock-step waits for every input");
        }

        // Hung for 500 ms: loss is flagged no later than the timeout after
        // the last input, the held input flies on, and the model keeps
        // stepping in real time; when the station resumes it takes over.
        let long = hang(
            &watch,
            &station,
            Duration::from_millis(500),
            Duration::from_millis(500),
        );
        let lost = long
            .iter()
            .find(|s| s.has(flags::PILOT_LOST))
            .unwrap_or_else(|| panic!("{mode}: a 500 ms hang was never flagged"));
        // The first state to carry the last input before the loss.
        let last_input = long
            .iter()
            .take_while(|s| !s.has(flags::PILOT_LOST))
            .fold(None::<&SimState>, |l, s| match l {
                Some(l) if s.input_seq <= l.input_seq => Some(l),
                _ => Some(s),
            })
            .expect("no state before the loss");
        // In real time the model's frames run on with the wall clock; in
        // lock-step the model first waits out the timeout at one frame, so
        // there the wall clock is the measure: from the station's sample of
        // its last input to the publication of the first state flagged.
        let dt_ms = lost.dt_s * 1e3;
        let flagged_model_ms = (lost.frame - last_input.frame) as f64 * dt_ms;
        let flagged_wall_ms = (lost.publish_ns - last_input.input_sample_ns) as f64 * 1e-6;
        let hung: Vec<SimState> = long
            .iter()
            .copied()
            .filter(|s| s.has(flags::PILOT_LOST))
            .collect();
        let stepped = span_s(&hung);
        eprintln!(
            "{mode}: loss flagged {flagged_model_ms:.1} ms of model time, {flagged_wall_ms:.1} ms of wall time after the last input; {stepped:.3} s of model time flown while lost"
        );
        // The timeout is 100 ms, counted on the model's clock from the frame
        // at which it took the last input, which is at most a frame after the
        // station sent it: so from the station's sample, the flag comes
        // between a frame before the timeout and a frame after it (plus this
        // machine's scheduling).
        if mode == "real time" {
            assert!(
                flagged_model_ms <= 100.0,
                "real time: flagged {flagged_model_ms} ms after the last input"
            );
        }
        assert!(
            (100.0 - dt_ms..100.0 + dt_ms + 30.0).contains(&flagged_wall_ms),
            "{mode}: flagged {flagged_wall_ms} ms (wall) after the last input's sample"
        );
        assert_eq!(lost.pilot_loss_events, 1, "{mode}");
        assert_eq!(
            lost.pilot_in[0], 0.25,
            "{mode}: the last valid input is held"
        );
        assert!(
            stepped > 0.3,
            "{mode}: the model flew only {stepped} s in a 0.5 s hang"
        );
        let back = long
            .iter()
            .rev()
            .find(|s| !s.has(flags::PILOT_LOST) && s.input_seq > lost.input_seq)
            .unwrap_or_else(|| panic!("{mode}: the station never took over again"));
        assert_eq!(back.pilot_loss_events, 1, "{mode}");
        assert!(model.wait().unwrap().success(), "{mode}: the model failed");
        let _ = station.wait();
        drop(watch);
        assert_no_leftovers(&p);
    }
}

#[test]
fn issue4_after_kill_9_of_the_model_the_next_fly_starts_cleanly() {
    let _cores = cores_shared();
    let p = prefix("model-crash");
    let mut model = spawn(&["serve", "--prefix", &p, "--wait-subscribers", "1"]);
    {
        let watch = Watch::new(&p);
        watch
            .until(Duration::from_secs(10), |s| s.frame > 20)
            .expect("the model never ran");
    }
    model.kill().unwrap();
    model.wait().unwrap();
    // Its services are now stale: owned by a dead process.
    let t = "model-crash";
    let csv = tmp(t, "after.csv");
    let out = rotorlab(&[
        "fly",
        "--prefix",
        &p,
        "--afap",
        "--duration",
        "1",
        "--csv",
        csv.to_str().unwrap(),
        "--input-log",
        tmp(t, "in.csv").to_str().unwrap(),
        "--rerun",
        "off",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("flew 83 frames"), "{err}");
    let expected = sim(t, "configs/maneuvers/lat-step.toml", "1");
    assert!(std::fs::read(&csv).unwrap() == expected);
    assert_no_leftovers(&p);
}

fn column(csv: &[u8], name: &str) -> Vec<f64> {
    let text = std::str::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    let k = lines
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap();
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn issue4_nan_and_beyond_stop_inputs_are_caught_and_counted() {
    let _cores = cores_shared();
    let t = "bad-input";
    // NaN on one axis: every sample rejected whole, the trim is flown.
    let (a, s, _) = fly(
        t,
        "nan",
        &[
            "--pilot",
            "hold",
            "0.5,NaN,0,0",
            "--duration",
            "1",
            "--afap",
        ],
    );
    assert_eq!(s["rejected_inputs"], 83);
    assert_eq!(s["pilot_loss_events"], 0, "a station sending NaN is alive");
    let lat = column(&a, "stick_lat_in");
    assert!(
        lat.iter().all(|&v| v == lat[0]),
        "a rejected sample moved the stick"
    );
    // 50 in of collective: clamped to the stop on every frame.
    let (b, s, _) = fly(
        t,
        "stop",
        &[
            "--pilot",
            "hold",
            "0,0,50,-1e300",
            "--duration",
            "1",
            "--afap",
        ],
    );
    assert_eq!(s["clamped_inputs"], 83);
    let col = column(&b, "stick_col_in");
    let ped = column(&b, "stick_ped_in");
    let stops = sim_core::config::load(&root().join("configs/psh.toml"))
        .unwrap()
        .rigging;
    let (_, col_hi) = stops.col.stops();
    let (ped_lo, _) = stops.ped.stops();
    for (c, p) in col[1..].iter().zip(&ped[1..]) {
        assert!(
            (c - col_hi).abs() < 1e-9,
            "collective {c} not at its stop {col_hi}"
        );
        assert!(
            (p - ped_lo).abs() < 1e-9,
            "pedal {p} not at its stop {ped_lo}"
        );
    }
}

#[test]
fn issue4_bad_options_are_refused_with_a_reason() {
    let _cores = cores_shared();
    let out = Command::new(BIN)
        .args(["serve", "--afap", "--prefix", &prefix("bad-opts")])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--afap needs --lockstep"));
    let out = Command::new(BIN)
        .args(["fly", "--pilot", "script"])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("needs a file"));
    let out = Command::new(BIN)
        .args(["pilot", "--prefix", "a/b", "--hold=0,0,0,0"])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("prefix `a/b`"));
}

#[test]
fn issue4_commands_freeze_run_save_restore_reset_and_quit() {
    let _cores = cores_shared();
    use rotorlab_wire::{CommandKind, SimCommand};
    let p = prefix("commands");
    let watch = Watch::new(&p);
    let commander = Commander::new(&p);
    let mut model = spawn(&["serve", "--prefix", &p, "--wait-subscribers", "1"]);
    let send = |k: CommandKind, slot: u32, kt: f64| commander.send(k, slot, kt);
    let long = Duration::from_secs(10);
    let (s, _) = watch.until(long, |s| s.frame >= 20).unwrap();
    send(CommandKind::Save, 1, 0.0);
    let saved_frame = s.frame;
    send(CommandKind::Freeze, 0, 0.0);
    let (f, _) = watch.until(long, |s| s.has(flags::FROZEN)).unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let (g, _) = watch.until(long, |s| s.has(flags::FROZEN)).unwrap();
    assert_eq!(f.frame, g.frame, "time moved while frozen");
    send(CommandKind::Run, 0, 0.0);
    let (ran, _) = watch
        .until(long, |s| !s.has(flags::FROZEN) && s.frame > g.frame + 10)
        .expect("did not run again");
    send(CommandKind::Restore, 1, 0.0);
    let (r, _) = watch.until(long, |s| s.epoch == 1).unwrap();
    assert!(r.time_s < ran.time_s, "restore did not go back in time");
    assert!(
        (r.time_s - saved_frame as f64 * r.dt_s).abs() < 5.0 * r.dt_s,
        "restored to {} s, saved near {} s",
        r.time_s,
        saved_frame as f64 * r.dt_s
    );
    assert!(r.frame > g.frame, "the run's frame counter never goes back");
    send(CommandKind::Reset, 0, 60.0);
    let (z, _) = watch.until(long, |s| s.epoch == 2).unwrap();
    let kt = z.airspeed_fps / sim_core::trim::KT_TO_FPS;
    assert!((kt - 60.0).abs() < 0.5, "reset to {kt} kt");
    commander.raw(SimCommand {
        kind: 99,
        ..SimCommand::new(CommandKind::Run)
    });
    send(CommandKind::Quit, 0, 0.0);
    let (end, _) = watch.until(long, |s| s.has(flags::END)).unwrap();
    assert_eq!(end.epoch, 2);
    assert!(model.wait().unwrap().success());
    drop(watch);
    drop(commander);
    assert_no_leftovers(&p);
}

#[test]
fn issue4_a_diverging_unattended_flight_ends_with_an_error_and_keeps_what_was_flown() {
    let _cores = cores_shared();
    // 4 in of aft stick held from the 115 kt trim: a blade reaches its lag
    // stop after about 3.5 s, long before the 8 s the flight asks for.
    let t = "diverge";
    let stick = "0,4,0,0";
    let (csv, json) = (tmp(t, "fly.csv"), tmp(t, "fly.json"));
    let p = prefix(t);
    // Held instead of ended, the flight would never reach its 8 s.
    let limit = Duration::from_secs(20);
    let out = procs::rotorlab_within(
        &[
            "fly",
            "--prefix",
            &p,
            "--pilot",
            "hold",
            stick,
            "--duration",
            "8",
            "--afap",
            "--csv",
            csv.to_str().unwrap(),
            "--summary-json",
            json.to_str().unwrap(),
            "--input-log",
            tmp(t, "inputs.csv").to_str().unwrap(),
            "--rerun",
            "off",
        ],
        limit,
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "a diverged flight succeeded:\n{err}");
    assert!(
        err.contains("lag") && err.contains("exceeds"),
        "no reason given:\n{err}"
    );
    assert!(err.contains("what was flown is kept"), "{err}");
    assert_no_leftovers(&p);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let at = summary["diverged_at_s"].as_f64().expect("no diverged_at_s");
    assert!((3.0..4.0).contains(&at), "diverged at {at} s");
    // Everything up to the last good state, as the in-process run has it.
    let flown = std::fs::read(&csv).unwrap();
    let sim_csv = tmp(t, "sim.csv");
    let o = procs::rotorlab(&[
        "sim",
        "--stick",
        stick,
        "--duration",
        "8",
        "--csv",
        sim_csv.to_str().unwrap(),
    ]);
    assert!(!o.status.success(), "sim did not stop at the divergence");
    assert_eq!(rows(&flown) as u64, summary["frames"].as_u64().unwrap() + 1);
    assert!(
        flown == std::fs::read(&sim_csv).unwrap(),
        "the flight's history differs from `rotorlab sim`'s up to the divergence"
    );
}

#[test]
fn issue4_an_attended_model_holds_a_diverged_state_until_reset() {
    let _cores = cores_shared();
    use rotorlab_wire::CommandKind;
    let p = prefix("diverge-held");
    let watch = Watch::new(&p);
    let commander = Commander::new(&p);
    // No --end-on-diverge: a pilot or an instructor is there to reset.
    let mut model = spawn(&[
        "serve",
        "--prefix",
        &p,
        "--lockstep",
        "--afap",
        "--wait-subscribers",
        "2",
    ]);
    let mut station = spawn(&["pilot", "--prefix", &p, "--hold=0,4,0,0"]);
    let long = Duration::from_secs(20);
    let (d, _) = watch
        .until(long, |s| s.has(flags::DIVERGED))
        .expect("the model never diverged");
    assert!(d.has(flags::FROZEN));
    std::thread::sleep(Duration::from_millis(200));
    let (e, _) = watch.until(long, |s| s.has(flags::DIVERGED)).unwrap();
    assert_eq!(d.time_s, e.time_s, "a diverged model stepped on");
    commander.send(CommandKind::Reset, 0, 115.0);
    let (r, _) = watch
        .until(long, |s| s.epoch == 1)
        .expect("reset never took");
    assert!(!r.has(flags::DIVERGED) && !r.has(flags::FROZEN));
    commander.send(CommandKind::Quit, 0, 0.0);
    assert!(model.wait().unwrap().success());
    let _ = station.wait();
    drop(watch);
    drop(commander);
    assert_no_leftovers(&p);
}

#[test]
fn issue4_a_station_that_could_not_start_is_refused_before_any_process_does() {
    let _cores = cores_shared();
    let t = "bad-station";
    let joystick_reason = if cfg!(feature = "joystick") {
        "nope.toml"
    } else {
        "no joystick support"
    };
    let cases: [(&[&str], &str); 5] = [
        (&["hold", "abc"], "invalid value 'abc'"),
        (&["hold", "1,2"], "four values"),
        (&["script", "nope.toml"], "nope.toml"),
        (&["replay", "nope.csv"], "cannot read nope.csv"),
        (&["joystick", "nope.toml"], joystick_reason),
    ];
    for (k, (pilot, reason)) in cases.iter().enumerate() {
        let csv = tmp(t, &format!("{k}.csv"));
        let log = tmp(t, &format!("{k}-inputs.csv"));
        let p = prefix(&format!("{t}-{k}"));
        let mut args = vec!["fly", "--prefix", &p, "--pilot"];
        args.extend_from_slice(pilot);
        args.extend_from_slice(&[
            "--duration",
            "1",
            "--csv",
            csv.to_str().unwrap(),
            "--input-log",
            log.to_str().unwrap(),
            "--rerun",
            "off",
        ]);
        // Before, a station that exited at once left the model flying
        // until Ctrl-C.
        let out = procs::rotorlab_within(&args, Duration::from_secs(10));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "--pilot {pilot:?} flew:\n{err}");
        assert!(
            err.contains("--pilot") && err.contains(reason),
            "--pilot {pilot:?}: no reason `{reason}` in:\n{err}"
        );
        assert!(
            !err.contains("flying on prefix"),
            "--pilot {pilot:?} started:\n{err}"
        );
        assert!(
            !csv.exists() && !log.exists(),
            "--pilot {pilot:?} wrote files"
        );
        assert_no_leftovers(&p);
    }
}

#[test]
fn issue4_a_second_model_on_a_prefix_is_refused_and_the_first_flies_on() {
    let _cores = cores_shared();
    let p = prefix("second-model");
    let watch = Watch::new(&p);
    let mut first = spawn(&[
        "serve",
        "--prefix",
        &p,
        "--duration",
        "3",
        "--wait-subscribers",
        "1",
    ]);
    watch
        .until(Duration::from_secs(10), |s| s.frame > 10)
        .expect("the first model never ran");
    let second: [&[&str]; 2] = [
        &["serve", "--prefix", &p, "--duration", "1"],
        &["fly", "--prefix", &p, "--duration", "1", "--rerun", "off"],
    ];
    for args in second {
        let cmd = args[0];
        let out = procs::rotorlab_within(args, Duration::from_secs(10));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "a second {cmd} ran on {p}:\n{err}");
        assert!(err.contains("already has a model"), "{cmd}: {err}");
        assert!(!err.contains("flying on prefix"), "{cmd} started:\n{err}");
    }
    // The first one's frames went on, one model's, one after the other.
    let seen = watch.over(Duration::from_millis(300));
    assert!(
        seen.windows(2).all(|w| w[1].frame == w[0].frame + 1),
        "frames interleaved or missing"
    );
    assert!(first.wait().unwrap().success());
    drop(watch);
    assert_no_leftovers(&p);
}
