//! Issue 6: the default rotor map against the blade-element rotor it was
//! built from, by the FAA Part 60 bands (rotorlab::commands::rotor_check),
//! and a deliberately coarse map caught by the same checks.
//!
//! The default map takes four to five minutes to build on two
//! cores; it is built once, in this process.

use rotor_map::{file, ConfigId, Resolution};
use rotorlab::commands::rotor_check::{self, CheckArgs, CheckReport};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn build(resolution: &str, name: &str) -> PathBuf {
    let cfg = root().join("configs/psh.toml");
    let text = std::fs::read(&cfg).unwrap();
    let p = sim_core::config::load(&cfg).unwrap();
    let id = ConfigId {
        file: "configs/psh.toml".into(),
        sha256: file::sha256_hex(&text),
    };
    let r: Resolution = resolution.parse().unwrap();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let map = rotor_map::build(&p, &id, &r, threads, &|_, _| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("rotorlab-acc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join(name);
    file::write(&map, &out).unwrap();
    out
}

fn check(map: &Path) -> CheckReport {
    check_with_plots(map, None)
}

fn check_with_plots(map: &Path, plots: Option<PathBuf>) -> CheckReport {
    check_at(map, "0:120:10", plots)
}

/// When a response first leaves a band (s); `f64::MAX` if it never does.
fn first_out_s(resp: &rotor_check::ResponseAgreement) -> f64 {
    rotorlab::bands::first_out(&resp.bands).map_or(f64::MAX, |f| f.0)
}

fn check_at(map: &Path, speeds: &str, plots: Option<PathBuf>) -> CheckReport {
    check_with(map, speeds, plots, false, None)
}

fn check_with(
    map: &Path,
    speeds: &str,
    plots: Option<PathBuf>,
    envelope: bool,
    stability: Option<&str>,
) -> CheckReport {
    let a = CheckArgs {
        map: map.to_path_buf(),
        config: root().join("configs/psh.toml"),
        speeds: speeds.into(),
        response_speed: 115.0,
        seconds: 5.0,
        amplitude: None,
        envelope,
        stability: stability.map(Into::into),
        json: None,
        plots,
        to_reference_top: false,
    };
    let r = rotor_check::run(&a, &mut |_| {}).unwrap();
    eprintln!("{}\n{}", map.display(), r.table());
    r
}

/// Eigenvalues of the full linear model at 115 kt whose frequency lies in
/// `band` (rad/s), as (real, imaginary).
fn modes_in(p: &sim_core::Params, band: std::ops::Range<f64>) -> Vec<(f64, f64)> {
    let (_, lm) = rotorlab::commands::linearize::trim_and_linearize(p, 115.0, 90.0, 24).unwrap();
    let eig = lm.a.clone().complex_eigenvalues();
    let mut v: Vec<(f64, f64)> = eig
        .iter()
        .filter(|e| band.contains(&e.im))
        .map(|e| (e.re, e.im))
        .collect();
    v.sort_by(|a, b| a.1.total_cmp(&b.1));
    v
}

/// The rotor modes of the map model, coupled with the body, against the
/// blade-element rotor's own (docs/ROTOR_MAP.md, "Load dynamics" and "Flap
/// dynamics"): the regressing and advancing cyclic lag modes, the
/// collective lag mode with the body's yaw, the roll–flap mode and the
/// advancing flap mode.
fn check_rotor_modes(map: &Path) {
    let cfg = root().join("configs/psh.toml");
    let be = sim_core::config::load(&cfg).unwrap();
    let mut mp = be.clone();
    rotor_map::install(&mut mp, map, &cfg).unwrap();
    for (name, band) in [
        ("collective lag", 6.8..8.0),
        ("regressing lag", 10.0..20.0),
        ("advancing lag", 28.0..40.0),
        ("roll–flap", 5.0..5.95),
        ("advancing flap", 40.0..45.0),
    ] {
        let (b, m) = (modes_in(&be, band.clone()), modes_in(&mp, band));
        eprintln!("{name}: blade-element {b:?}, map {m:?}");
        assert_eq!((b.len(), m.len()), (1, 1), "{name}");
        let (b, m) = (b[0], m[0]);
        assert!(
            (m.1 / b.1 - 1.0).abs() < 0.03,
            "{name} frequency {m:?} vs {b:?}"
        );
        assert!((m.0 - b.0).abs() < 0.3, "{name} decay {m:?} vs {b:?}");
    }
}

#[test]
fn issue6_default_map_against_the_blade_element_rotor() {
    let map = build(&Resolution::default().to_string(), "default.rmap");
    check_rotor_modes(&map);
    let r = check(&map);
    // Trim, hover to 120 kt every 10 kt: every point inside every band.
    assert_eq!(r.trim.len(), 13);
    for t in &r.trim {
        assert!(t.pass, "{t:?}");
    }
    let worst_torque = r
        .trim
        .iter()
        .map(|t| t.torque_diff_pct.abs())
        .fold(0.0, f64::max);
    // The sheared grid puts the trims on node lines: +0.33 % measured (at
    // 40 kt; +0.30 % at 120 kt) since the trim line runs to the top level
    // speed on 17 μ nodes (session 12). Before, on 13 nodes with the shear
    // held from 117 kt: +1.68 % at 120 kt; plain grids of about the same
    // size 2.3–3.5 %.
    assert!(worst_torque < 1.0, "{worst_torque}");
    // Past 120 kt, up to 127.5 kt, still inside (+0.47 % torque at worst).
    // With the shear held from 117 kt the map was 10.7 % off at 125 kt.
    let fast = check_at(&map, "122.5:127.5:2.5", None);
    assert_eq!(fast.trim.len(), 3);
    for t in &fast.trim {
        assert!(t.pass, "{t:?}");
    }
    // The two impulses stay inside the short-term bands for 5 s, n_z
    // included: the loads follow the blades' flapping (a quasi-static
    // rotor misses the one-frame impulse's n_z, see tests/analysis.rs).
    for name in ["long-impulse", "lat-impulse"] {
        let resp = r.responses.iter().find(|x| x.input == name).unwrap();
        assert!(resp.pass, "{name}: {:?}", resp.bands);
    }
    // The 1 in lateral step and the pedal doublet leave the bands once the
    // aircraft departs: recorded in docs/ROTOR_MAP.md as the open part of
    // issue 6; the check must say so, not hide it. With the flap dynamics
    // on a grid of loadings, settling at the map's own tip-path plane, the
    // lateral step stays inside for its first 2.90 s and the doublet for
    // 1.82 s (session 12, 17 μ nodes; 2.82 s for the step on the 13-node
    // grid of sessions 10–11; session 10: the flap dynamics turn with the wind, 1.73 s
    // before, when n_z left first; session 9, with the flap dynamics of the level trims only,
    // 2.21 and 1.44 s; session 6, flap-carried loads on their own
    // filters: 2.30 and 0.27 s; marched values 1.8 s; a first-order lag
    // 0.25 s).
    for (name, inside_s) in [("lat-step", 2.85), ("pedal-doublet", 1.76)] {
        let resp = r.responses.iter().find(|x| x.input == name).unwrap();
        let first = first_out_s(resp);
        assert!(first > inside_s, "{name} leaves a band at {first} s");
    }
    assert!(!r.passed);
    // Smaller inputs (`check --envelope`: each input at 0.1, 0.2, … 1 in
    // until it leaves a band). The map's error grows faster than the
    // input between 0.5 and 1 in (session 23). Measured (session 24): both
    // impulses inside at every size; the lateral step inside up to 0.3 in,
    // out at 0.4 in only in pitch, from 4.54 s, as the aircraft departs;
    // the doublet inside up to 0.5 in, out at 0.6 in from 3.47 s.
    let with_more = check_with(&map, "0", None, true, Some("60,115"));
    let env = with_more.envelope;
    let row = |name: &str| env.iter().find(|e| e.input == name).unwrap();
    for name in ["long-impulse", "lat-impulse"] {
        assert_eq!(row(name).inside_up_to_in, Some(1.0), "{:?}", row(name));
    }
    let step = row("lat-step");
    assert!(step.inside_up_to_in >= Some(0.3 - 1e-9), "{step:?}");
    if let Some(exit) = step.first_out.as_ref().filter(|x| x.amplitude_in < 0.45) {
        assert!(exit.at_s > Some(4.0), "{step:?}");
    }
    let doublet = row("pedal-doublet");
    assert!(doublet.inside_up_to_in >= Some(0.5 - 1e-9), "{doublet:?}");
    // The linear models' modes (`check --stability`), by the Part 60
    // dynamic-stability bands. Measured (session 25): at 60 kt both the
    // phugoid (ζ −0.078 against −0.064) and the Dutch roll inside; at
    // 115 kt the Dutch roll inside (period 2.83 against 2.80 s) but the
    // map's phugoid doubles in 5.8 s against the blade-element rotor's
    // 12.0 s (ζ −0.309 against −0.173): its pitching moment's slopes in
    // speed and in w, read across the stall's knee between the μ nodes
    // at 112 and 127 kt (docs/ROTOR_MAP.md, *Linear models*). The check
    // must say so.
    let st = &with_more.stability;
    let verdict = |kt: f64, mode: &str| {
        let row = st.iter().find(|r| r.airspeed_kt == kt).unwrap();
        let m = row.modes.iter().find(|m| m.mode == mode).unwrap();
        eprintln!("{kt} kt {}", m.line());
        (m.pass, m.reference, m.test)
    };
    assert_eq!(verdict(60.0, "phugoid").0, Some(true));
    assert_eq!(verdict(60.0, "Dutch roll").0, Some(true));
    assert_eq!(verdict(115.0, "Dutch roll").0, Some(true));
    let (pass, be_phugoid, map_phugoid) = verdict(115.0, "phugoid");
    assert_eq!(pass, Some(false));
    let doubling = |m: Option<rotorlab::stability::ModeFigures>| {
        m.filter(|m| m.unstable)
            .and_then(|m| m.time_to_half_or_double_s)
    };
    let ratio = doubling(map_phugoid)
        .zip(doubling(be_phugoid))
        .map(|(m, b)| m / b);
    assert!(ratio.is_some_and(|r| r < 0.75), "{ratio:?}");
    assert!(!with_more.passed);
    // What `rotor-map build` keeps in the file: the same check, its level
    // trims every 2.5 kt up to the blade-element rotor's top level speed
    // (132.5 kt; it does not trim at 135). Measured: inside from hover to
    // 127.5 kt, out at 130 kt (torque +10.6 %), and the map does not trim
    // at 132.5 kt.
    let q =
        rotorlab::commands::rotor_map::qualify(&map, &root().join("configs/psh.toml"), &mut |_| {})
            .unwrap();
    eprintln!("{}", q.summary());
    let last = q.trims.last().map(|t| t.airspeed_kt);
    assert_eq!((q.trims.len(), last), (54, Some(132.5)), "{q:?}");
    assert!(
        q.trims_inside_to_kt().is_some_and(|kt| kt >= 125.0),
        "{}",
        q.summary()
    );
    // Its verdicts are the check's: the speeds both sweeps share, and the
    // responses.
    for t in &r.trim {
        let v = q
            .trims
            .iter()
            .find(|v| v.airspeed_kt == t.airspeed_kt)
            .unwrap();
        assert_eq!(v.inside, t.pass, "{v:?}");
    }
    for (v, resp) in q.responses.iter().zip(&r.responses) {
        let first = rotorlab::bands::first_out(&resp.bands).map(|f| f.0);
        assert_eq!(
            (v.input.as_str(), v.inside, v.first_out_s),
            (resp.input, resp.pass, first)
        );
        // ... and the envelope the file keeps is the check's.
        let kept = v.envelope.as_ref().map(|e| e.inside_up_to_in);
        assert_eq!(kept, Some(row(resp.input).inside_up_to_in), "{v:?}");
    }
}

#[test]
fn issue6_a_coarse_map_is_caught() {
    let map = build("3", "coarse.rmap");
    let plots = map.with_file_name("coarse-plots");
    let r = check_with_plots(&map, Some(plots.clone()));
    // The plots say what the table says: each response's title gives its
    // verdict, and every panel carries its band.
    let svg = |name: &str| std::fs::read_to_string(plots.join(format!("{name}.svg"))).unwrap();
    assert!(svg("trim").contains("band ±"));
    // (A response the map could not fly has no bands and no plot.)
    for resp in r.responses.iter().filter(|x| !x.bands.is_empty()) {
        let s = svg(resp.input);
        let inside = resp.bands.iter().all(|b| b.first_out_s.is_none());
        assert!(s.contains("band ±"), "{}", resp.input);
        assert_eq!(s.contains("inside every band"), inside, "{}", resp.input);
    }
    let trim_out = r.trim.iter().filter(|t| !t.pass).count();
    let impulses_out = r
        .responses
        .iter()
        .filter(|x| x.input.ends_with("impulse") && !x.pass)
        .count();
    assert!(
        trim_out + impulses_out > 0,
        "a 3-node map passed everything the default map passes"
    );
    assert!(!r.passed);
}
