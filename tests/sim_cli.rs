//! `rotorlab sim`: determinism of the recorded time history, and a saved
//! state that continues a run bit for bit.

use rotorlab::commands::sim::{run, SimArgs};
use std::path::PathBuf;

fn args(csv: PathBuf, duration: f64) -> SimArgs {
    SimArgs {
        rotor: Default::default(),
        config: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/psh.toml"),
        duration: Some(duration),
        script: None,
        csv: Some(csv),
        steps_per_rev: None,
        speed: None,
        untrimmed: false,
        state: None,
        save_state: None,
        stick: Some(vec![0.1, -0.05, 0.0, 0.02]),
    }
}

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("rotorlab-test-{}-{name}", std::process::id()))
}

#[test]
fn two_runs_write_byte_identical_csv() {
    let (a, b) = (tmp("a.csv"), tmp("b.csv"));
    run(&args(a.clone(), 3.0)).unwrap();
    run(&args(b.clone(), 3.0)).unwrap();
    let (ta, tb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(ta.len() > 10_000 && ta == tb);
}

#[test]
fn a_saved_state_continues_the_run_exactly() {
    let (whole, first, second, state) = (
        tmp("whole.csv"),
        tmp("first.csv"),
        tmp("second.csv"),
        tmp("state.json"),
    );
    // 83 + 83 frames = 166 frames (2 s at 12.08 ms rounds to 166).
    run(&args(whole.clone(), 2.0)).unwrap();
    let mut a = args(first, 1.0);
    a.save_state = Some(state.clone());
    run(&a).unwrap();
    let mut b = args(second.clone(), 1.0);
    b.state = Some(state);
    run(&b).unwrap();
    // Compare the state columns (after time and frame) of the last rows.
    let last = |p: &PathBuf| {
        let t = std::fs::read_to_string(p).unwrap();
        t.lines()
            .last()
            .unwrap()
            .split(',')
            .skip(2)
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    assert_eq!(last(&whole), last(&second));
}

#[test]
fn bad_arguments_are_errors() {
    assert!(run(&args(tmp("x.csv"), -1.0))
        .unwrap_err()
        .to_string()
        .contains("--duration"));
    let mut a = args(tmp("y.csv"), 1.0);
    a.speed = Some(400.0);
    assert!(run(&a).unwrap_err().to_string().contains("--speed"));
    let mut a = args(tmp("w.csv"), 1.0);
    a.stick = Some(vec![1.0, 2.0]);
    assert!(run(&a).unwrap_err().to_string().contains("four values"));
    let mut a = args(tmp("v.csv"), 1.0);
    a.stick = Some(vec![f64::NAN, 0.0, 0.0, 0.0]);
    assert!(format!("{:#}", run(&a).unwrap_err()).contains("not a finite number"));
    let mut a = args(tmp("z.csv"), 1.0);
    a.state = Some(tmp("missing.json"));
    assert!(run(&a).unwrap_err().to_string().contains("cannot read"));
}

#[test]
fn thesis_maneuver_scripts_load_and_fly() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/maneuvers");
    for name in ["long-impulse", "lat-step", "lat-impulse", "pedal-doublet"] {
        let mut a = args(tmp(&format!("{name}.csv")), 3.0);
        a.stick = None;
        a.script = Some(dir.join(format!("{name}.toml")));
        run(&a).unwrap_or_else(|e| panic!("{name}: {e:#}"));
        let text = std::fs::read_to_string(a.csv.as_ref().unwrap()).unwrap();
        // The scripted axis moves off trim at some row.
        let col = match name {
            "long-impulse" => "stick_lon_in",
            "pedal-doublet" => "stick_ped_in",
            _ => "stick_lat_in",
        };
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let c = header.iter().position(|h| *h == col).unwrap();
        let vals: Vec<f64> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(c).unwrap().parse().unwrap())
            .collect();
        let moved = vals.iter().map(|v| (v - vals[0]).abs()).fold(0.0, f64::max);
        assert!((moved - 1.0).abs() < 1e-9, "{name}: stick moved {moved} in");
    }
}
