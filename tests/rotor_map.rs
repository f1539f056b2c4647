//! Issue 6: the rotor map from the command line: built, refused when it is
//! not the right file, and flown by every command through `--rotor`.

mod procs;
use procs::{root, rotorlab, tmp};
use std::path::{Path, PathBuf};
use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A coarse map (`resolution` nodes per axis: 2 builds in a tenth of a
/// second, 5 in about three seconds and flies) in this test's folder,
/// without the build's qualification (a few seconds more).
fn coarse_map(test: &str, resolution: &str) -> PathBuf {
    build_map(test, resolution, &["--no-qualify"])
}

/// The coarsest map measured to trim PSH at the default 115 kt from the
/// config's guess, for tests that fly there: 9 μ nodes (the stall's knee
/// in μ is what a 5-node map cannot trim across, ROTOR_MAP.md *Known
/// limits*), 5 on each other axis; 1,125 nodes in about 7 s.
const COARSE_115: &str = "9,5,5,5";

fn build_map(test: &str, resolution: &str, extra: &[&str]) -> PathBuf {
    let out = tmp(test, "coarse.rmap");
    let mut args = vec![
        "rotor-map",
        "build",
        "--resolution",
        resolution,
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let o = rotorlab(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

/// `sim` with the given map: must fail with exit code 1 (an error, not a
/// panic) and say why, naming the file.
fn refused(map: &Path, config: &str, why: &str) {
    let o = rotorlab(&[
        "sim",
        "--config",
        config,
        "--duration",
        "0.1",
        "--rotor",
        "map",
        map.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(e.contains(why), "expected `{why}` in: {e}");
    assert!(
        e.contains(map.file_name().unwrap().to_str().unwrap()),
        "{e}"
    );
}

#[test]
fn issue6_bad_map_files_are_refused_by_name_and_reason() {
    let good = coarse_map("refuse", "2");
    let bytes = std::fs::read(&good).unwrap();
    // Built with --no-qualify: `info` says it carries no verdicts.
    let o = rotorlab(&["rotor-map", "info", good.to_str().unwrap()]);
    assert!(
        String::from_utf8_lossy(&o.stdout)
            .contains("not qualified at build (built with --no-qualify"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let write = |name: &str, b: &[u8]| {
        let p = tmp("refuse", name);
        std::fs::write(&p, b).unwrap();
        p
    };
    refused(
        &tmp("refuse", "missing.rmap"),
        "configs/psh.toml",
        "cannot read",
    );
    refused(
        &write("truncated.rmap", &bytes[..bytes.len() / 2]),
        "configs/psh.toml",
        "truncated",
    );
    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 1;
    refused(
        &write("flipped.rmap", &flipped),
        "configs/psh.toml",
        "corrupt",
    );
    let mut old = bytes.clone();
    old[8..12].copy_from_slice(&0u32.to_le_bytes());
    refused(
        &write("old.rmap", &old),
        "configs/psh.toml",
        "format version 0",
    );
    refused(
        &write("text.rmap", b"rotor map, honest"),
        "configs/psh.toml",
        "not a rotor map",
    );
    // The same vehicle with one parameter changed is another config.
    let text = std::fs::read_to_string(root().join("configs/psh.toml")).unwrap();
    let other = tmp("refuse", "heavier.toml");
    std::fs::write(
        &other,
        text.replacen("value = 20000.0", "value = 21000.0", 1),
    )
    .unwrap();
    refused(
        &good,
        other.to_str().unwrap(),
        "built from a different config",
    );
    // And a usage mistake is a clear error too.
    let o = rotorlab(&["sim", "--duration", "0.1", "--rotor", "map"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--rotor map needs the map file"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn issue6_every_command_flies_the_map() {
    // 9 μ nodes, 5 on each other axis (COARSE_115): the coarsest map
    // measured to trim at the default 115 kt (docs/ROTOR_MAP.md, *Known
    // limits*). Qualified, as `rotor-map build` is by default.
    let map = build_map("every", COARSE_115, &[]);
    let m = map.to_str().unwrap();
    let csv_be = tmp("every", "be.csv");
    let csv_map = tmp("every", "map.csv");
    for (csv, rotor) in [(&csv_be, None), (&csv_map, Some(m))] {
        let mut a = vec!["sim", "--duration", "1", "--csv", csv.to_str().unwrap()];
        if let Some(m) = rotor {
            a.extend(["--rotor", "map", m]);
        }
        let o = rotorlab(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        // This map's qualification found its level trims inside the bands
        // from hover to 127.5 kt (measured in session 29; to 97.5 kt
        // before the blades' weight reached the map's flapping): a run
        // trimmed at the default 115 kt is told nothing, with either rotor.
        assert!(
            !stderr(&o).contains("note: the map's qualification found its level trims"),
            "{}",
            stderr(&o)
        );
    }
    // A trim past the qualified speeds is told so (the map does not trim
    // at 130 kt; the sweep still runs and writes what trimmed).
    let sweep = tmp("every", "sweep130.json");
    let o = rotorlab(&[
        "trim",
        "--speeds",
        "0,130",
        "--out",
        sweep.to_str().unwrap(),
        "--rotor",
        "map",
        m,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "note: the map's qualification found its level trims inside the FAA bands from hover to 127.5 kt"
        ) && stderr(&o).contains("130 kt is outside that"),
        "{}",
        stderr(&o)
    );
    // Same rows and columns, different rotor.
    let (a, b) = (
        std::fs::read_to_string(&csv_be).unwrap(),
        std::fs::read_to_string(&csv_map).unwrap(),
    );
    assert_eq!(a.lines().count(), b.lines().count());
    assert_eq!(a.lines().next(), b.lines().next());
    assert_ne!(a, b, "the map run must differ from the blade-element run");
    let out = tmp("every", "out.json");
    let o_ = out.to_str().unwrap();
    let lin = tmp("every", "lin.json");
    let resp = tmp("every", "resp");
    let runs: Vec<Vec<&str>> = vec![
        vec!["bench", "--seconds", "0.3"],
        vec!["trim", "--speeds", "0,60", "--out", o_],
        vec!["linearize", "--speed", "60", "--out", lin.to_str().unwrap()],
        vec![
            "response",
            "--input",
            "lat-impulse",
            "--duration",
            "1",
            "--out",
            resp.to_str().unwrap(),
        ],
        vec![
            "response",
            "--input",
            "lat-step",
            "--duration",
            "0.5",
            "--out",
            resp.to_str().unwrap(),
        ],
    ];
    let mut response_stderr = std::collections::BTreeMap::new();
    for mut a in runs {
        a.extend(["--rotor", "map", m]);
        let o = rotorlab(&a);
        assert!(o.status.success(), "{a:?}: {}", stderr(&o));
        if a[0] == "response" {
            response_stderr.insert(a[2], stderr(&o));
        }
    }
    // bench measures the blade-element rotor in the same run.
    let o = rotorlab(&["bench", "--seconds", "0.3", "--rotor", "map", m]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        s.contains("blade-element rotor:") && s.contains("speed-up"),
        "{s}"
    );
    // --alone steps the map model by itself (for profiling): no ratio.
    let o = rotorlab(&["bench", "--seconds", "0.3", "--alone", "--rotor", "map", m]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        s.contains("rotor map") && !s.contains("blade-element rotor:") && !s.contains("speed-up"),
        "{s}"
    );
    // --ceiling steps the model on a constant surrogate beside them.
    let o = rotorlab(&[
        "bench",
        "--seconds",
        "0.3",
        "--ceiling",
        "--rotor",
        "map",
        m,
    ]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        s.contains("constant surrogate") && s.contains("ceiling (any surrogate"),
        "{s}"
    );
    // ... and times the airframe alone, the bound no surrogate can pass.
    let bound = s
        .lines()
        .find(|l| l.contains("airframe alone"))
        .and_then(|l| l.split("blade-element step over it: ").nth(1))
        .and_then(|t| t.split('×').next())
        .and_then(|t| t.trim().parse::<f64>().ok());
    assert!(bound.is_some_and(|b| b > 1.0), "{s}");
    // ... and the ceiling with the airframe's cost out of both steps.
    assert!(
        s.contains("ceiling with the airframe's cost taken out of both steps as well"),
        "{s}"
    );
    let o = rotorlab(&["bench", "--seconds", "0.3", "--ceiling"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--ceiling needs a rotor map"),
        "{}",
        stderr(&o)
    );
    // --fleet steps as many vehicles with each rotor on every core, in
    // alternate rounds: both kinds take the same steps.
    let fleet = tmp("every", "fleet.json");
    let o = rotorlab(&[
        "bench",
        "--seconds",
        "0.3",
        "--fleet",
        "9",
        "--rotor",
        "map",
        m,
        "--json",
        fleet.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&fleet).unwrap()).unwrap();
    let steps = |k: &str| j[k]["vehicle_steps"].as_u64().unwrap_or(0);
    assert_eq!(j["vehicles"], 9, "{j}");
    assert!(steps("map") >= 2 * 20 * 9, "{j}");
    assert_eq!(steps("map"), steps("blade_element"), "{j}");
    assert!(j["speedup"].as_f64().is_some_and(f64::is_finite), "{j}");
    let o = rotorlab(&["bench", "--seconds", "0.3", "--fleet", "3"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("give --rotor map FILE"),
        "{}",
        stderr(&o)
    );
    // `info` says what the map carries: the flap dynamics identified at the
    // level trims of its μ nodes (0, 0.018, 0.05, … 0.327; the 0.4 one
    // does not trim) and at the fastest level trim short of it (μ 0.344),
    // each with its loadings.
    let o = rotorlab(&["rotor-map", "info", m]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(s.contains(": 9 level trims, μ 0.000 to 0.344"), "{s}");
    // ... and what its build's qualification found, kept in the file: the
    // check's level trims every 2.5 kt to the blade-element rotor's top
    // level speed, and the four responses, each verdict the one `rotor-map
    // check` gives for the same speeds.
    let q = rotor_map::file::read(&map)
        .unwrap()
        .header
        .qualification
        .expect("a map built by `rotor-map build` is qualified");
    assert!(
        s.contains(&format!(
            "qualified at build against the blade-element rotor: {}",
            q.summary()
        )),
        "{s}"
    );
    assert_eq!(q.trims.last().map(|t| t.airspeed_kt), Some(132.5), "{q:?}");
    assert_eq!(q.responses.len(), 4);
    // The 1 in responses flown above get a note exactly when the envelope
    // kept did not find them inside at that size (measured on this map:
    // the lateral impulse inside to 1 in, the lateral step not at 0.1 in).
    for (input, err) in &response_stderr {
        let v = q.responses.iter().find(|r| r.input == *input).unwrap();
        let inside_at_1in = v
            .envelope
            .as_ref()
            .and_then(|e| e.inside_up_to_in)
            .is_some_and(|x| x >= 1.0 - 1e-9);
        let note = format!("note: the map's qualification found the {input} at 115 kt");
        assert_eq!(err.contains(&note), !inside_at_1in, "{v:?}: {err}");
    }
    let check_json = tmp("every", "check.json");
    let o = rotorlab(&[
        "rotor-map",
        "check",
        m,
        "--speeds",
        "0:7.5:2.5",
        "--envelope",
        "--stability",
        "60",
        "--json",
        check_json.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&check_json).unwrap()).unwrap();
    // --stability: both linear models' phugoid and Dutch roll at 60 kt,
    // each with its figures and a verdict, in the table and the JSON.
    let st = &c["stability"][0];
    assert_eq!(st["airspeed_kt"].as_f64(), Some(60.0), "{st}");
    for (k, mode) in ["phugoid", "Dutch roll"].iter().enumerate() {
        let m = &st["modes"][k];
        assert_eq!(m["mode"].as_str(), Some(*mode), "{m}");
        assert!(m["reference"]["period_s"].as_f64().is_some(), "{m}");
        assert!(m["pass"].is_boolean(), "{m}");
        let table = String::from_utf8_lossy(&o.stdout);
        assert!(
            table.contains(&format!("   60  {mode:<10} period ")),
            "{table}"
        );
    }
    // A speed outside the model's range is refused before any work.
    let o = rotorlab(&["rotor-map", "check", m, "--stability", "0,300"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--stability speeds must be between 0 and 250 kt, got 300"),
        "{}",
        stderr(&o)
    );
    for (k, v) in q.trims.iter().take(4).enumerate() {
        let t = &c["trim"][k];
        assert_eq!(
            (t["airspeed_kt"].as_f64(), t["pass"].as_bool()),
            (Some(v.airspeed_kt), Some(v.inside)),
            "{t}"
        );
        assert_eq!(t["torque_diff_pct"].as_f64(), v.torque_diff_pct, "{t}");
    }
    for (k, v) in q.responses.iter().enumerate() {
        let r = &c["responses"][k];
        assert_eq!(
            (r["input"].as_str(), r["pass"].as_bool()),
            (Some(v.input.as_str()), Some(v.inside)),
            "{r}"
        );
        // The envelope too: 0.1 in steps, and the largest size inside.
        let e = &c["envelope"][k];
        let kept = v.envelope.as_ref().expect("the build keeps the envelope");
        assert_eq!(kept.step_in, 0.1, "{v:?}");
        assert_eq!(
            (e["input"].as_str(), e["inside_up_to_in"].as_f64()),
            (Some(v.input.as_str()), kept.inside_up_to_in),
            "{e}"
        );
    }
    // ... and where its table ends (μ 0.40 at 650 ft/s is 154 kt).
    assert!(
        s.contains("table: μ to 0.400 (an in-plane airspeed of 154 kt); at μ 0.000: μz -0.10"),
        "{s}"
    );
    // `rotor-map drive` sets the map, marched along the blade-element
    // lateral step, against it: one CSV row a sample, both models' columns.
    let drive_csv = tmp("every", "drive.csv");
    let o = rotorlab(&[
        "rotor-map",
        "drive",
        m,
        "--input",
        "lat-step",
        "--seconds",
        "0.5",
        "--csv",
        drive_csv.to_str().unwrap(),
    ]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        s.contains("roll acceleration") && s.contains("deg/s²"),
        "{s}"
    );
    let text = std::fs::read_to_string(&drive_csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header
        .contains("roll_acceleration_blade_element_deg_per_s2,roll_acceleration_map_deg_per_s2"));
    assert!(header.ends_with("induced_inflow_blade_element_ratio,induced_inflow_map_ratio"));
    // 0.5 s at 24 steps a revolution of 21.67 rad/s: 41 steps, 42 samples.
    assert_eq!(lines.count(), 42);
    let o = rotorlab(&["rotor-map", "drive", m, "--seconds", "0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--seconds must be"), "{}", stderr(&o));
    // A map has no blade states for a 10-DOF model, and says so.
    let o = rotorlab(&["linearize", "--dof", "10", "--out", o_, "--rotor", "map", m]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no blade states"), "{}", stderr(&o));
    // fly hands --rotor to the model process; the flight matches `sim`.
    let fly_csv = tmp("every", "fly.csv");
    let o = rotorlab(&[
        "fly",
        "--lockstep",
        "--afap",
        "--duration",
        "1",
        "--rerun",
        "off",
        "--prefix",
        &procs::prefix("every"),
        "--input-log",
        tmp("every", "inputs.csv").to_str().unwrap(),
        "--csv",
        fly_csv.to_str().unwrap(),
        "--rotor",
        "map",
        m,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn issue6_probe_sets_the_map_beside_the_blade_element_rotor() {
    let map = coarse_map("probe", "3");
    let o = rotorlab(&[
        "rotor-map",
        "probe",
        map.to_str().unwrap(),
        "--speed",
        "60",
        "--threshold-pct",
        "0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("blade-element trim at 60 kt sits at μ"), "{s}");
    assert!(
        s.contains("in its cell (node + fraction to the next): μ "),
        "{s}"
    );
    // Threshold 0 lists every value: one row each after the four header
    // lines; then the whole answer's two header lines and its NQ rows.
    let (k, nq) = (rotor_map::layout::K, rotor_map::layout::NQ);
    assert_eq!(s.lines().count(), 4 + k + 2 + nq, "{s}");
    // A 3-node map is far off somewhere between its nodes.
    let worst = s
        .lines()
        .skip(4)
        .take(k)
        .filter_map(|l| l.split_whitespace().nth(3)?.parse::<f64>().ok())
        .fold(0.0, f64::max);
    assert!(worst > 10.0, "worst error {worst} % on a 3-node map");
    // Past the collective stop (135 kt) there is no level trim to probe
    // about: refused with the trim's reason, not probed at a guess.
    refuses_speed("probe", &map, "160", "trim at 160 kt");
    // --corners: the 16 corner values of one value's cell, whose extremes
    // are the table's "cell corners" columns for it.
    let name = "d_moment_y_ftlb_d_q_w";
    let probe = |extra: &[&str]| {
        let mut a = vec!["rotor-map", "probe", map.to_str().unwrap(), "--speed", "60"];
        a.extend(extra);
        rotorlab(&a)
    };
    let o = probe(&["--threshold-pct", "0", "--corners", name]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    let row: Vec<f64> = s
        .lines()
        .find(|l| l.starts_with(name))
        .unwrap()
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let corners: Vec<f64> = s
        .lines()
        .filter(|l| l.starts_with("  μ "))
        .filter_map(|l| l.rsplit(": ").next()?.parse().ok())
        .collect();
    assert_eq!(corners.len(), 16, "{s}");
    let (lo, hi) = corners
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    // map, blade-element, error %, corner min, corner max (4 significant
    // figures printed).
    assert!(
        (lo - row[3]).abs() <= 1e-3 * row[3].abs(),
        "{lo} vs {row:?}"
    );
    assert!(
        (hi - row[4]).abs() <= 1e-3 * row[4].abs(),
        "{hi} vs {row:?}"
    );
    let o = probe(&["--corners", "no_such_value"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is not a tabulated value"),
        "{}",
        stderr(&o)
    );
    assert!(o.stdout.is_empty());
    // --dw: the same trim displaced in w. Air up through the disc (w > 0,
    // body axes) lowers μz by dw / ΩR and raises the thrust, in the map as
    // in the blade-element rotor.
    // (map, blade-element) of row `name`, the first after a line starting
    // with `after` ("" for the node list).
    let row = |s: &str, after: &str, name: &str| -> (f64, f64) {
        let r: Vec<f64> = s
            .lines()
            .skip_while(|l| !l.starts_with(after))
            .find(|l| l.starts_with(&format!("{name} ")))
            .unwrap_or_else(|| panic!("no {name} after {after:?} in {s}"))
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        (r[0], r[1])
    };
    let value = |s: &str, name: &str| row(s, "", name);
    let mu_z = |s: &str| -> f64 {
        let l = s.lines().next().unwrap();
        l.split("μz ")
            .nth(1)
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let at = |dw: &str| {
        let o = probe(&["--threshold-pct", "0", &format!("--dw={dw}")]);
        assert!(o.status.success(), "{}", stderr(&o));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let (s0, s5) = (at("0"), at("5"));
    assert!(
        s5.contains("blade-element trim at 60 kt with w +5 ft/s sits at"),
        "{s5}"
    );
    let tip_speed = 650.0; // ft/s, PSH: Ω 21.67 rad/s × R 30 ft
    let d_mu_z = mu_z(&s5) - mu_z(&s0);
    assert!((d_mu_z + 5.0 / tip_speed).abs() < 0.002, "Δμz {d_mu_z}");
    let (t0, t5) = (value(&s0, "thrust_lb"), value(&s5, "thrust_lb"));
    assert!(
        t5.0 > t0.0 + 500.0 && t5.1 > t0.1 + 500.0,
        "{t0:?} → {t5:?}"
    );
    for bad in ["nan", "80"] {
        let o = probe(&[&format!("--dw={bad}")]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains("--dw"), "{}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
    // --rates: the whole answer (the nodes and their sensitivities) at a
    // body pitch rate, against the rotor solved at it. Both rotors' hub
    // pitch moment opposes the rate (pitch damping: the disc lags behind
    // the shaft), by the same sign in wind axes, where q_w is ±10 deg/s.
    let whole = |s: &str, name: &str| row(s, "the whole answer at the query", name);
    let with_rates = |r: &str| {
        let o = probe(&[&format!("--rates={r}")]);
        assert!(o.status.success(), "{}", stderr(&o));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let (still, pitching) = (with_rates("0,0,0"), with_rates("0,10,0"));
    let q_w: f64 = pitching
        .lines()
        .find(|l| l.starts_with("the whole answer at the query"))
        .and_then(|l| l.split("rates p_w q_w r ").nth(1))
        .and_then(|r| r.split_whitespace().nth(1)?.parse().ok())
        .unwrap_or_else(|| panic!("no q_w in {pitching}"));
    assert!((q_w.abs() - 10.0).abs() < 0.5, "q_w {q_w} deg/s");
    let (m0, m1) = (
        whole(&still, "moment_y_ftlb"),
        whole(&pitching, "moment_y_ftlb"),
    );
    for (who, d) in [("map", m1.0 - m0.0), ("blade-element", m1.1 - m0.1)] {
        assert!(
            d * q_w < 0.0 && d.abs() > 100.0,
            "{who}: ΔM_y {d} ft·lb at q_w {q_w}"
        );
    }
    for bad in ["0,0,90", "1,2", "nan,0,0"] {
        let o = probe(&[&format!("--rates={bad}")]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains("--rates"), "{}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
}

/// `rotor-map COMMAND MAP --speed SPEED` exits with code 1, says `why`,
/// and prints no table.
fn refuses_speed(command: &str, map: &Path, speed: &str, why: &str) {
    let o = rotorlab(&[
        "rotor-map",
        command,
        map.to_str().unwrap(),
        "--speed",
        speed,
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains(why), "{}", stderr(&o));
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn issue6_instant_sets_each_answer_at_once_beside_settled() {
    let map = coarse_map("instant", "3");
    let json = tmp("instant", "instant.json");
    let o = rotorlab(&[
        "rotor-map",
        "instant",
        map.to_str().unwrap(),
        "--speed",
        "60",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("lateral stick (per in)"), "{s}");
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let rows = r["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 10);
    // Both models settle at a real roll power for the lateral stick.
    let settled = |who: &str| rows[0][who][3].as_f64().unwrap();
    for who in ["blade_element_settled", "map_settled"] {
        assert!(settled(who) > 0.5, "{who}: {}", settled(who));
    }
    // A bad speed is refused, not panicked on.
    refuses_speed("instant", &map, "300", "--speed");
}

#[test]
fn issue6_a_flight_beyond_the_table_is_named() {
    // The map clamps at its edges; a run that goes there says so, naming
    // the axes, and one that stays inside says nothing.
    let map = coarse_map("beyond", COARSE_115);
    let m = map.to_str().unwrap();
    let sim = |extra: &[&str]| {
        let mut a = vec!["sim", "--duration", "0.5", "--rotor", "map", m];
        a.extend(extra);
        let o = rotorlab(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        stderr(&o)
    };
    let inside = sim(&[]);
    assert!(!inside.contains("beyond its table"), "{inside}");
    // 200 kt is μ 0.52, past the last μ node (0.40), from the first frame.
    let fast = sim(&["--untrimmed", "--speed", "200"]);
    assert!(
        fast.contains(
            "beyond its table in 42 of 42 frames, first at t = 0.000 s (μ above its last node"
        ),
        "{fast}"
    );
    // A trim in a 4,000 ft/min descent lies below the μz axis.
    let out = tmp("beyond", "trim.json");
    let (json, _) = with_json(
        &[
            "trim",
            "--climb-fpm",
            "-4000",
            "--speeds",
            "100",
            "--out",
            out.to_str().unwrap(),
            "--rotor",
            "map",
            m,
        ],
        &out,
    );
    // Only the table's axes are named for a trim: the flap dynamics,
    // identified at level trims and held beyond their loadings, do not
    // move a steady state.
    assert_eq!(
        json["points"][0]["off_table"].as_str(),
        Some("μz below its first node"),
        "{json}"
    );
    // A flight names the flap dynamics' held edges as well: the lateral
    // step at 115 kt loads the rotor past the +24 ft/s column (in μz,
    // below its first node) while μ, μz, θ0 and B1s_w stay in the table.
    let resp = tmp("beyond", "lat-step");
    let o = rotorlab(&[
        "response",
        "--input",
        "lat-step",
        "--duration",
        "5",
        "--out",
        resp.to_str().unwrap(),
        "--rotor",
        "map",
        m,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let step = stderr(&o);
    assert!(
        step.contains("s (flap-dynamics loading μz − μz_trim below its first node)"),
        "{step}"
    );
    assert!(!step.contains("t = 0.000 s"), "{step}");
    // The served model flags each state beyond the table, and the flight
    // summary counts them: with the collective down 4 in from the 115 kt
    // trim, PSH dives off the table within 10 s.
    let fly = |pilot: &str, name: &str| {
        let summary = tmp("beyond", &format!("{name}.json"));
        let (json, e) = with_json(
            &[
                "fly",
                "--lockstep",
                "--afap",
                "--duration",
                "10",
                "--rerun",
                "off",
                "--pilot",
                "hold",
                pilot,
                "--prefix",
                &procs::prefix(&format!("beyond-{name}")),
                "--input-log",
                tmp("beyond", &format!("{name}.csv")).to_str().unwrap(),
                "--summary-json",
                summary.to_str().unwrap(),
                "--rotor",
                "map",
                m,
            ],
            &summary,
        );
        (json["rotor_off_table_frames"].as_u64(), e)
    };
    let (frames, e) = fly("0,0,-4,0", "dive");
    assert!(frames.is_some_and(|n| n > 0), "{frames:?} {e}");
    // The flags the recorder counted are the model's own tally: one
    // location of the state per frame serves both.
    let n = frames.unwrap_or(0);
    assert!(
        e.contains(&format!(
            "serve: warning: the rotor surrogate was read beyond its table in {n} of"
        )),
        "{e}"
    );
    let (frames, e) = fly("0,0,0,0", "level");
    assert_eq!(frames, Some(0), "{e}");
    assert!(!e.contains("beyond its table"), "{e}");
}

/// Run `args`, which must succeed, and read the JSON it wrote to `json`;
/// with its standard error.
fn with_json(args: &[&str], json: &Path) -> (serde_json::Value, String) {
    let o = rotorlab(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    let text = std::fs::read_to_string(json).unwrap();
    (serde_json::from_str(&text).unwrap(), stderr(&o))
}

/// Format 7: the hover trim goes on the trim line in the forward-flight
/// wind frame, so the shear's longitudinal cyclic runs on from hover into
/// forward flight. Before, hover sat at B1s_w −4.96° (the shaft frame)
/// and every forward trim in the frame turned by 180° (+3.38° at this
/// map's next μ node, 19 kt): a jump of 8.3° across the first μ cell.
#[test]
fn issue6_the_hover_trim_joins_the_forward_trims_on_the_grid() {
    let map = coarse_map("hover_frame", "5");
    let m = rotor_map::file::read(&map).unwrap();
    let shear = &m.header.axes.shear;
    let (hover, next) = (shear[0][2].to_degrees(), shear[1][2].to_degrees());
    assert!(hover > 0.0 && next > 0.0, "{hover}° then {next}°");
    assert!((hover - next).abs() < 3.0, "{hover}° then {next}°");
    // Between them, near hover, the map agrees with the solved rotor.
    let o = rotorlab(&[
        "rotor-map",
        "probe",
        map.to_str().unwrap(),
        "--speed",
        "1",
        "--threshold-pct",
        "0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    let row: Vec<f64> = s
        .lines()
        .find(|l| l.starts_with("moment_y_ftlb "))
        .unwrap()
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert!(
        (row[0] - row[1]).abs() < 1e-3 * row[1].abs(),
        "pitching moment at 1 kt: map {} against {}",
        row[0],
        row[1]
    );
}

/// `rotor-map settled` holds the body at states of the blade-element
/// flight, each departure from trim alone and together, and lets both
/// rotors settle there.
#[test]
fn issue6_settled_parts_split_a_flown_state_by_departure() {
    let map = coarse_map("settled", "5");
    let json = tmp("settled", "settled.json");
    let (j, _) = with_json(
        &[
            "rotor-map",
            "settled",
            map.to_str().unwrap(),
            "--at",
            "0,0.5",
            "--json",
            json.to_str().unwrap(),
        ],
        &json,
    );
    let states = j["states"].as_array().unwrap();
    assert_eq!(states.len(), 2, "{j}");
    let part = |s: &serde_json::Value, name: &str, rotor: &str, k: usize| {
        s["parts"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["part"] == name)
            .and_then(|p| p[rotor][k].as_f64())
            .unwrap()
    };
    // At t = 0 the state is the trim's: every increment of both rotors is
    // the trim's own settled answer less itself, exactly.
    for rotor in ["blade_element", "map"] {
        for p in states[0]["parts"].as_array().unwrap() {
            for k in 0..6 {
                assert_eq!(p[rotor][k].as_f64(), Some(0.0), "{rotor} {p}");
            }
        }
    }
    // At the trim the blade-element flapping settles where it flies: the
    // tip-path plane held and settled is the one flown (a 4-per-rev
    // ripple apart), in deg.
    let tpp = &states[0]["tip_path_plane"];
    for k in 0..2 {
        let (settled, flown) = (
            tpp["blade_element"][k].as_f64().unwrap(),
            tpp["blade_element_as_flown"][k].as_f64().unwrap(),
        );
        assert!((settled - flown).abs() < 0.05, "{tpp}");
    }
    // At 0.5 s of the lateral step, with the stick still held: the roll
    // rate's part less the stick's, over the roll rate, is the settled roll
    // damping L_p (`rotor-map instant` at 115 kt: −6.58 /s).
    let s = &states[1];
    let dp = s["departures"][3].as_f64().unwrap();
    assert!(dp > 0.2, "{s}");
    let l_p = (part(s, "p", "blade_element", 3) - part(s, "stick", "blade_element", 3)) / dp;
    assert!((-7.5..-5.5).contains(&l_p), "L_p {l_p} /s");
    // A bad time is refused before any work.
    let o = rotorlab(&["rotor-map", "settled", map.to_str().unwrap(), "--at", "NaN"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--at times must be between 0 and 60 s, got NaN"),
        "{}",
        stderr(&o)
    );
}
