//! The visual bridge with real processes: the Rerun recording it writes,
//! its Zenoh publication, a dead bridge, and the remote-pilot switch.

use rotorlab_wire::SimState;

mod procs;
use procs::{prefix, root, tmp, Watch, BIN};
use std::collections::BTreeMap;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use visual_bridge::telemetry::{Encoding, PilotRecord, StateRecord};
use visual_bridge::zenoh_link::{keys, open, Endpoints};
use zenoh::Wait;

fn spawn(args: &[String]) -> Child {
    Command::new(BIN)
        .args(args)
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap()
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// A loopback port nobody is using now.
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn endpoint(port: u16) -> String {
    format!("tcp/127.0.0.1:{port}")
}

/// A zenoh session of the test's own, connected only to `port`.
fn zenoh_client(port: u16) -> zenoh::Session {
    open(&Endpoints {
        listen: vec![],
        connect: vec![endpoint(port)],
    })
    .unwrap()
}

fn bridge(p: &str, vehicle: &str, port: u16, extra: &[&str]) -> Child {
    let mut v = strings(&[
        "bridge",
        "--prefix",
        p,
        "--rerun",
        "off",
        "--zenoh",
        "--vehicle",
        vehicle,
    ]);
    v.push(format!("--zenoh-listen={}", endpoint(port)));
    v.extend(strings(extra));
    spawn(&v)
}

#[test]
fn issue5_recording_holds_the_expected_entities_and_rows() {
    let t = "rrd";
    let rrd = tmp(t, "flight.rrd");
    let out = Command::new(BIN)
        .args(["fly", "--afap", "--duration", "2", "--prefix", &prefix(t)])
        .args(["--rerun", "save", rrd.to_str().unwrap()])
        .args(["--input-log", tmp(t, "in.csv").to_str().unwrap()])
        .current_dir(root())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("rerun ") && err.contains("pip install rerun-sdk==0.36.3"),
        "{err}"
    );
    let frames = 166 + 1; // 2 s at 24 steps/rev, and frame 0
    let stores = rerun::ChunkStore::from_rrd_reader(
        &rerun::ChunkStoreConfig::default(),
        &mut std::fs::File::open(&rrd).unwrap(),
    )
    .unwrap();
    assert!(
        stores
            .keys()
            .any(|id| id.kind() == rerun::StoreKind::Blueprint),
        "no layout shipped with the recording"
    );
    let (_, store) = stores
        .iter()
        .find(|(id, _)| id.kind() == rerun::StoreKind::Recording)
        .expect("no recording store");
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    let mut statics: Vec<String> = Vec::new();
    for c in store.iter_physical_chunks() {
        let name = c.entity_path().to_string();
        if c.is_static() {
            statics.push(name);
        } else if c.timelines().keys().any(|k| k.as_str() == "sim_time") {
            *rows.entry(name).or_default() += c.num_rows();
        }
    }
    eprintln!("rows per entity: {rows:?}");
    for e in [
        "/world/vehicle",
        "/world/vehicle/rotor/blades",
        "/world/velocity_quarter_second",
        "/plots/attitude/roll_deg",
        "/plots/flight/nz_g",
        "/plots/health/rotor_off_table",
        "/plots/stick/col_in",
        "/plots/rotor/power_hp",
        "/plots/flapping/flap4_deg",
    ] {
        assert_eq!(rows.get(e).copied(), Some(frames), "{e}");
    }
    assert_eq!(rows.get("/world/trail").copied(), Some(frames.div_ceil(4)));
    assert!(rows.get("/plots/health/overruns").copied().unwrap_or(0) >= 1);
    for e in [
        "/world/vehicle/fuselage",
        "/world/vehicle/tail_rotor",
        "/world/vehicle/rotor/disc",
    ] {
        assert!(statics.iter().any(|s| s == e), "{e} missing: {statics:?}");
    }
}

/// States received on zenoh, until `limit`.
fn collect(
    sub: &zenoh::pubsub::Subscriber<zenoh::handlers::FifoChannelHandler<zenoh::sample::Sample>>,
    limit: Duration,
) -> Vec<StateRecord> {
    let t0 = Instant::now();
    let mut v = Vec::new();
    while t0.elapsed() < limit {
        if let Ok(Some(s)) = sub.recv_timeout(Duration::from_millis(50)) {
            v.push(StateRecord::decode(&s.payload().to_bytes()).unwrap());
        }
    }
    v
}

fn serve(p: &str, duration: &str, subscribers: &str) -> Child {
    spawn(&strings(&[
        "serve",
        "--prefix",
        p,
        "--duration",
        duration,
        "--wait-subscribers",
        subscribers,
    ]))
}

fn station(p: &str) -> Child {
    spawn(&strings(&["pilot", "--prefix", p, "--hold=0,0,0,0"]))
}

#[test]
fn issue5_zenoh_subscriber_gets_every_frame_at_the_model_rate_for_10_s() {
    let p = prefix("zenoh");
    let port = free_port();
    let vehicle = format!("zenoh{}", std::process::id());
    let mut b = bridge(&p, &vehicle, port, &[]);
    let z = zenoh_client(port);
    let sub = z
        .declare_subscriber(keys(&vehicle)[0].clone())
        .wait()
        .unwrap();
    let mut pilot = station(&p);
    let mut model = serve(&p, "12", "2");
    // Wait for the first state, then take 10 s of wall time.
    let t0 = Instant::now();
    while sub
        .recv_timeout(Duration::from_millis(50))
        .ok()
        .flatten()
        .is_none()
    {
        assert!(
            t0.elapsed() < Duration::from_secs(15),
            "nothing received on zenoh"
        );
    }
    let got = collect(&sub, Duration::from_secs(10));
    let gaps: u64 = got
        .windows(2)
        .map(|w| w[1].frame.saturating_sub(w[0].frame + 1))
        .sum();
    let dt = got[1].time_s - got[0].time_s;
    let rate = got.len() as f64 / 10.0;
    eprintln!(
        "zenoh: {} states in 10 s of wall time = {rate:.2} Hz (model {:.2} Hz), {gaps} missing",
        got.len(),
        1.0 / dt
    );
    assert_eq!(gaps, 0, "frames missing on zenoh");
    // The pilot holds the trim: the accelerometer reads 1 g, within the
    // N/rev shake.
    let nz = got.iter().map(|s| (s.load_factor_g - 1.0).abs());
    let worst = nz.fold(0.0, f64::max);
    eprintln!("zenoh: n_z within {worst:.4} g of 1 g");
    assert!(worst < 0.05, "n_z off 1 g by {worst}");
    assert!(
        (rate * dt - 1.0).abs() < 0.03,
        "{rate} Hz is not the model's rate"
    );
    assert!(model.wait().unwrap().success());
    let _ = pilot.wait();
    let _ = b.wait();
}

/// `rotorlab watch`, the remote consumer, follows a flight over Zenoh to
/// its end: every frame, the normal load factor at 1 g while the pilot
/// holds the trim, the health records, and the model's END.
#[test]
fn issue5_watch_follows_a_flight_over_zenoh_to_its_end() {
    let p = prefix("watch-cli");
    let port = free_port();
    let vehicle = format!("watch{}", std::process::id());
    let mut b = bridge(&p, &vehicle, port, &[]);
    // A client of our own notes the last frame the bridge published.
    let z = zenoh_client(port);
    let last_frame = Arc::new(AtomicU64::new(0));
    let seen = last_frame.clone();
    let _sub = z
        .declare_subscriber(keys(&vehicle)[0].clone())
        .callback(move |s| {
            if let Ok(r) = StateRecord::decode(&s.payload().to_bytes()) {
                seen.fetch_max(r.frame, Ordering::Relaxed);
            }
        })
        .wait()
        .unwrap();
    let w = Command::new(BIN)
        .args(strings(&[
            "watch",
            "--vehicle",
            &vehicle,
            "--every",
            "0.5",
            "--duration",
            "60",
        ]))
        .arg(format!("--connect={}", endpoint(port)))
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let mut pilot = station(&p);
    let mut model = serve(&p, "4", "2");
    let out = w.wait_with_output().unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    eprintln!("{stdout}{stderr}");
    assert!(out.status.success(), "watch failed: {stderr}");
    assert!(stdout.contains("the model finished"), "no END seen");
    assert!(stdout.contains("health: frame time"), "no health record");
    assert!(stderr.contains("(0 frames missing)"), "{stderr}");
    // Each frame once, from the first watch printed to the last the
    // bridge published: the END repeat of the last frame is not counted.
    let first: u64 = stdout
        .lines()
        .find_map(|l| {
            l.split("frame")
                .nth(1)?
                .split_whitespace()
                .next()?
                .parse()
                .ok()
        })
        .expect("no state line");
    let last = last_frame.load(Ordering::Relaxed);
    let states = format!("watch: {} states", last + 1 - first);
    assert!(
        last > 300 && stderr.contains(&states),
        "expected {states} (frames {first}..={last}): {stderr}"
    );
    // A state line reads "... n_z  1.00 g ...".
    let nz: Vec<f64> = stdout
        .lines()
        .filter_map(|l| l.split("n_z").nth(1))
        .filter_map(|r| r.split_whitespace().next()?.parse().ok())
        .collect();
    assert!(nz.len() >= 6, "{} state lines in 4 s at 0.5 s", nz.len());
    for g in &nz {
        assert!((g - 1.0).abs() < 0.05, "watch printed n_z {g} g");
    }
    assert!(model.wait().unwrap().success());
    let _ = pilot.wait();
    let _ = b.wait();
}

fn rate(v: &[SimState], wall: Duration) -> f64 {
    (v.last().unwrap().frame - v[0].frame) as f64 / wall.as_secs_f64()
}

#[test]
fn issue5_a_dead_bridge_leaves_the_model_on_time_and_a_new_one_resumes() {
    let p = prefix("dead-bridge");
    let vehicle = format!("dead{}", std::process::id());
    let (port1, port2) = (free_port(), free_port());
    let watch = Watch::new(&p);
    let mut b1 = bridge(&p, &vehicle, port1, &[]);
    let mut pilot = station(&p);
    let mut model = serve(&p, "9", "3");
    let w = Duration::from_secs(2);
    watch.over(Duration::from_millis(500));
    let before = watch.over(w);
    b1.kill().unwrap();
    b1.wait().unwrap();
    let after = watch.over(w);
    let (r0, r1) = (rate(&before, w), rate(&after, w));
    eprintln!("model rate with the bridge {r0:.2} Hz, after kill -9 {r1:.2} Hz");
    assert!(
        (r1 / r0 - 1.0).abs() < 0.03,
        "frame rate changed: {r0} -> {r1}"
    );
    let overruns = |v: &[SimState]| v.last().unwrap().overruns - v[0].overruns;
    // A model held up by its dead peer would overrun frame after frame for
    // the whole window; one late frame is the host (this file's other tests
    // run their processes on the same two cores at the same time).
    assert!(
        overruns(&after) <= 1,
        "{} overruns in the {w:?} after the bridge died",
        overruns(&after)
    );
    // A new bridge picks the flight up.
    let mut b2 = bridge(&p, &vehicle, port2, &[]);
    let z = zenoh_client(port2);
    let sub = z
        .declare_subscriber(keys(&vehicle)[0].clone())
        .wait()
        .unwrap();
    let got = collect(&sub, Duration::from_secs(2));
    assert!(
        got.len() > 50,
        "restarted bridge published {} states",
        got.len()
    );
    assert!(got[0].frame > after.last().unwrap().frame, "stale frames");
    assert!(model.wait().unwrap().success());
    let _ = pilot.wait();
    let _ = b2.wait();
}

fn remote_pilot_reaches_model(on: bool) -> f64 {
    let tag = if on { "remote-on" } else { "remote-off" };
    let p = prefix(tag);
    let vehicle = format!("{tag}{}", std::process::id());
    let port = free_port();
    let watch = Watch::new(&p);
    let extra: &[&str] = if on { &["--remote-pilot"] } else { &[] };
    let mut b = bridge(&p, &vehicle, port, extra);
    let mut model = serve(&p, "4", "2");
    watch.over(Duration::from_millis(300));
    let z = zenoh_client(port);
    let publisher = z
        .declare_publisher(keys(&vehicle)[2].clone())
        .wait()
        .unwrap();
    let t0 = Instant::now();
    let mut seen = 0.0;
    let mut k = 0u64;
    while t0.elapsed() < Duration::from_secs(2) {
        let r = PilotRecord {
            frame: 0,
            time_s: 0.0,
            stick_in: [0.75, 0.0, 0.0, 0.0],
            buttons: 0,
            epoch: 0,
            seq: k,
        };
        k += 1;
        publisher.put(r.encode(Encoding::Compact)).wait().unwrap();
        for s in watch.over(Duration::from_millis(20)) {
            seen = s.pilot_in[0];
        }
    }
    assert!(model.wait().unwrap().success());
    let _ = b.wait();
    seen
}

#[test]
fn issue5_remote_pilot_is_off_by_default_and_reaches_the_model_when_on() {
    assert_eq!(
        remote_pilot_reaches_model(false),
        0.0,
        "the network flew the aircraft"
    );
    assert_eq!(remote_pilot_reaches_model(true), 0.75);
}
