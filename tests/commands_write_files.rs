//! Each analysis command runs end to end and writes readable files.

use rotorlab::commands::rotor::TrimPointArgs;
use std::path::PathBuf;

fn config() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/psh.toml")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorlab-cmd-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn trim_writes_json_csv_and_svg() {
    use rotorlab::commands::trim::{run, TrimArgs};
    let d = dir("trim");
    let a = TrimArgs {
        rotor: Default::default(),
        config: config(),
        speeds: "0,60".into(),
        climb_fpm: 0.0,
        altitude_ft: None,
        track_deg: 0.0,
        out: d.join("trim.json"),
        csv: Some(d.join("trim.csv")),
        plot: Some(d.join("trim.svg")),
        keep_going: false,
    };
    let s = run(&a, |_| {}).unwrap();
    assert_eq!(s.points.len(), 2);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&a.out).unwrap()).unwrap();
    let p = &json["points"][1];
    for key in [
        "airspeed_kt",
        "converged",
        "stick_pct",
        "swashplate_deg",
        "main_rotor_power_hp",
        "trim_matrix_diag",
        "flapping_deg",
    ] {
        assert!(!p[key].is_null(), "missing {key}");
    }
    assert_eq!(
        std::fs::read_to_string(d.join("trim.csv"))
            .unwrap()
            .lines()
            .count(),
        3
    );
    assert!(std::fs::read_to_string(d.join("trim.svg"))
        .unwrap()
        .contains("<svg"));
}

#[test]
fn linearize_response_and_freq_write_their_files() {
    let d = dir("lin");
    let lin = rotorlab::commands::linearize::LinearizeArgs {
        point: TrimPointArgs::thesis(config()),
        dof: 6,
        azimuths: 24,
        out: d.join("lin.json"),
        plot: Some(d.join("eig.svg")),
    };
    let out = rotorlab::commands::linearize::run(&lin).unwrap();
    assert_eq!(out.eigenvalues.len(), 8);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&lin.out).unwrap()).unwrap();
    assert_eq!(
        json["modes"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| m["name"] == "phugoid")
            .count(),
        1
    );
    assert!(std::fs::read_to_string(d.join("eig.svg"))
        .unwrap()
        .contains("<svg"));

    use rotorlab::commands::response::{run, InputKind, ResponseArgs};
    let r = ResponseArgs {
        point: TrimPointArgs::thesis(config()),
        input: InputKind::PedalDoublet,
        amplitude: None,
        delay: None,
        hold: None,
        rise: None,
        duration: Some(4.0),
        dof: 6,
        out: d.join("resp"),
    };
    run(&r).unwrap();
    let csv = std::fs::read_to_string(d.join("resp/response.csv")).unwrap();
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .starts_with("time_s,input_in,nl_u_fps"));
    assert!(std::fs::read_to_string(d.join("resp/response.svg"))
        .unwrap()
        .contains("<svg"));

    use rotorlab::commands::freq::{FreqArgs, InputAxis, Output};
    let f = FreqArgs {
        point: TrimPointArgs::thesis(config()),
        input: InputAxis::Lat,
        output: Output::Phi,
        dof: 6,
        amplitude: 0.2,
        sweep_s: 60.0,
        out: d.join("freq"),
    };
    rotorlab::commands::freq::run(&f).unwrap();
    assert!(
        std::fs::read_to_string(d.join("freq/freq.csv"))
            .unwrap()
            .lines()
            .count()
            > 200
    );
    assert!(std::fs::read_to_string(d.join("freq/freq.svg"))
        .unwrap()
        .contains("<svg"));
}
