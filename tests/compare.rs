//! `rotorlab compare`: a scripted run judged against a stored reference by
//! the FAA short-term bands, the way a regression test uses it.

mod procs;
use procs::{rotorlab, tmp};
use std::path::{Path, PathBuf};
use std::process::Output;

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The thesis's lateral step flown for 3 s, with `extra` sim arguments.
fn flown(name: &str, extra: &[&str]) -> PathBuf {
    let csv = tmp("compare", name);
    let mut a = vec![
        "sim",
        "--script",
        "configs/maneuvers/lat-step.toml",
        "--duration",
        "3",
        "--csv",
        csv.to_str().unwrap(),
    ];
    a.extend(extra);
    let o = rotorlab(&a);
    assert!(o.status.success(), "{}", text(&o.stderr));
    csv
}

fn compare(run: &Path, reference: &Path, extra: &[&str]) -> Output {
    let mut a = vec![
        "compare",
        run.to_str().unwrap(),
        reference.to_str().unwrap(),
    ];
    a.extend(extra);
    rotorlab(&a)
}

/// The worst difference printed for `quantity`, and whether it is `ok`.
fn worst(stdout: &str, quantity: &str) -> (f64, bool) {
    let line = stdout
        .lines()
        .find(|l| l.trim_start().starts_with(quantity))
        .unwrap_or_else(|| panic!("no `{quantity}` in {stdout}"));
    let v = line
        .split_whitespace()
        .find_map(|t| t.parse().ok())
        .unwrap_or(f64::NAN);
    (v, line.ends_with(" ok"))
}

#[test]
fn a_run_is_judged_against_its_reference_by_the_faa_bands() {
    let reference = flown("reference.csv", &[]);
    // The same script and config: bit-identical, so every difference is 0.
    let again = flown("again.csv", &[]);
    let o = compare(&again, &reference, &[]);
    let s = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{s}{}", text(&o.stderr));
    for q in [
        "pitch attitude",
        "pitch rate",
        "normal acceleration",
        "roll rate",
        "yaw rate",
    ] {
        assert_eq!(worst(&s, q), (0.0, true), "{q}: {s}");
    }
    assert!(
        s.contains("(249 samples)") && s.ends_with("PASS: within every band\n"),
        "{s}"
    );
    // Twice the steps per revolution: another integration of the same
    // model, well inside every band (0.24 °/s of roll rate over 5 s).
    let fine = flown("fine.csv", &["--steps-per-rev", "48"]);
    let o = compare(&fine, &reference, &[]);
    let s = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{s}");
    let (p, ok) = worst(&s, "roll rate");
    assert!(ok && p > 0.0 && p < 0.5, "{s}");
    // A quarter inch more right stick on top of the script: the roll rate
    // leaves its band, the exit code says so, the JSON and plot record it.
    let pushed = flown("pushed.csv", &["--stick", "0.25,0,0,0"]);
    let json = tmp("compare", "pushed.json");
    let svg = tmp("compare", "pushed.svg");
    let o = compare(
        &pushed,
        &reference,
        &[
            "--json",
            json.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
        ],
    );
    let s = text(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{s}");
    assert!(
        !worst(&s, "roll rate").1 && s.ends_with("FAIL: outside a band\n"),
        "{s}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["pass"], false);
    assert!(
        report["bands"][3]["first_out_s"].as_f64().is_some(),
        "{report}"
    );
    assert!(std::fs::read_to_string(&svg).unwrap().contains("band ±"));
    // Judged as values, the extra stick's trim offset is in the difference
    // from the first sample; as increments it is not. Same file: 0 either way.
    let o = compare(
        &again,
        &reference,
        &["--absolute", "--from", "1", "--to", "2"],
    );
    let s = text(&o.stdout);
    assert!(
        o.status.success() && s.contains("1.003 to 1.994 s") && s.contains(", values\n"),
        "{s}"
    );
}

#[test]
fn bad_histories_are_refused_by_file_line_and_field() {
    let reference = flown("bad-reference.csv", &[]);
    let refused = |name: &str, body: &str, extra: &[&str], why: &str| {
        let bad = tmp("compare", name);
        std::fs::write(&bad, body).unwrap();
        let o = compare(&bad, &reference, extra);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(!e.contains("panicked"), "{e}");
        assert!(e.contains(why), "expected `{why}` in: {e}");
        assert!(e.contains(name), "{e}");
    };
    refused("empty.csv", "", &[], "empty, not a time history");
    refused(
        "narrow.csv",
        "time_s,p_dps\n0,1\n0.1,2\n",
        &[],
        "no column `pitch_deg`",
    );
    refused(
        "short-row.csv",
        "time_s,p_dps\n0,1\n0.1\n",
        &[],
        "line 3: 1 fields, but the header has 2",
    );
    refused(
        "garbled.csv",
        "time_s,p_dps\n0,1\n0.1,NaN\n",
        &[],
        "line 3: `p_dps` is `NaN`, not a finite number",
    );
    refused(
        "backwards.csv",
        "time_s\n0\n0.2\n0.1\n",
        &[],
        "time_s does not increase",
    );
    // A window past the end of either file.
    let again = flown("bad-again.csv", &[]);
    let o = compare(&again, &reference, &["--to", "9"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("not covered by both files"),
        "{}",
        text(&o.stderr)
    );
}
