//! What the process-level tests share: the binary and a runner for it,
//! per-test paths and prefixes, and a state subscriber in the test process.
#![allow(dead_code)] // each test file uses its own subset

use rotorlab_wire::bus::{Receiver, Sender};
use rotorlab_wire::{Bus, CommandKind, SimCommand, SimState};
use std::path::{Path, PathBuf};
use std::sync::{RwLock, RwLockReadGuard, RwLockWriteGuard};
use std::time::{Duration, Instant};

pub const BIN: &str = env!("CARGO_BIN_EXE_rotorlab");

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A file in this test's own temporary folder.
pub fn tmp(test: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorlab-it-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// Run the `rotorlab` binary from the repository root and wait for it.
pub fn rotorlab(args: &[&str]) -> std::process::Output {
    std::process::Command::new(BIN)
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

/// Run the `rotorlab` binary and wait up to `limit` for it; a run that
/// outlives it is killed, with every process it started (its own process
/// group), and fails the test: a hang is a failure too, not a stuck CI.
pub fn rotorlab_within(args: &[&str], limit: Duration) -> std::process::Output {
    use std::os::unix::process::CommandExt;
    let mut child = std::process::Command::new(BIN)
        .args(args)
        .current_dir(root())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .process_group(0)
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > limit {
            signal(&format!("-{}", child.id()), "-KILL");
            let out = child.wait_with_output().unwrap();
            panic!(
                "rotorlab {args:?} still ran after {limit:?}:\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Send `sig` (`-STOP`, `-CONT`, `-KILL`) to `target`: a pid, or `-pgid`
/// for a whole process group. True when `kill` succeeded.
pub fn signal(target: &str, sig: &str) -> bool {
    std::process::Command::new("kill")
        .args([sig, "--", target])
        .status()
        .is_ok_and(|s| s.success())
}

/// The machine's cores, as the tests of one binary share them. The harness
/// runs a binary's tests in parallel, and on a 2-core machine three flights
/// at once (each a model, a station and a bridge) leave a real-time model
/// waiting tens of milliseconds for a core. A test that judges wall-clock
/// timing holds the cores alone; every other process test holds them shared.
static CORES: RwLock<()> = RwLock::new(());

/// For a test whose assertions are about wall-clock time.
pub fn cores_alone() -> RwLockWriteGuard<'static, ()> {
    CORES
        .write()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// For a process test that does not time anything.
pub fn cores_shared() -> RwLockReadGuard<'static, ()> {
    CORES
        .read()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// A service prefix no other test (or run) uses.
pub fn prefix(test: &str) -> String {
    format!("t{}-{test}", std::process::id())
}

/// A shared-memory state subscriber in the test process.
pub struct Watch {
    _bus: Bus,
    rx: Receiver<SimState>,
}

impl Watch {
    pub fn new(prefix: &str) -> Watch {
        let bus = Bus::open(prefix, "test-watch").unwrap();
        let rx = bus.state_receiver(2048).unwrap();
        Watch { _bus: bus, rx }
    }

    /// The next state, waiting up to `limit`.
    pub fn next(&self, limit: Duration) -> Option<SimState> {
        let t0 = Instant::now();
        while t0.elapsed() < limit {
            if let Some(s) = self.rx.try_recv().unwrap() {
                return Some(s);
            }
            self.rx.wait(Duration::from_millis(5)).unwrap();
        }
        None
    }

    /// The first state for which `f` holds, and when it came.
    pub fn until(
        &self,
        limit: Duration,
        f: impl Fn(&SimState) -> bool,
    ) -> Option<(SimState, Instant)> {
        let t0 = Instant::now();
        while t0.elapsed() < limit {
            if let Some(s) = self.next(Duration::from_millis(50)) {
                if f(&s) {
                    return Some((s, Instant::now()));
                }
            }
        }
        None
    }

    /// Every state received over `d` of wall time.
    pub fn over(&self, d: Duration) -> Vec<SimState> {
        let t0 = Instant::now();
        let mut v = Vec::new();
        while t0.elapsed() < d {
            while let Some(s) = self.rx.try_recv().unwrap() {
                v.push(s);
            }
            self.rx.wait(Duration::from_millis(5)).unwrap();
        }
        v
    }
}

/// A command port to the model on a prefix, as an instructor station has.
pub struct Commander {
    _bus: Bus,
    tx: Sender<SimCommand>,
}

impl Commander {
    pub fn new(prefix: &str) -> Commander {
        let bus = Bus::open(prefix, "test-commander").unwrap();
        let tx = bus.command_sender().unwrap();
        Commander { _bus: bus, tx }
    }

    /// `kind` with its snapshot slot and reset speed (kt); the altitude
    /// is left to the config.
    pub fn send(&self, kind: CommandKind, slot: u32, speed_kt: f64) {
        let mut c = SimCommand::new(kind);
        c.slot = slot;
        c.speed_kt = speed_kt;
        c.altitude_ft = f64::NAN;
        self.raw(c);
    }

    /// A command as given, unknown kinds included.
    pub fn raw(&self, c: SimCommand) {
        self.tx.send(c).unwrap();
    }
}
