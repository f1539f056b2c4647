//! `rotorlab rotor-map check`: judge a rotor map against the blade-element
//! rotor it was built from, by the FAA Part 60 bands
//! (`../shared/standards/sim-qualification-tolerances.md`, Table C2A):
//! a level-flight trim sweep and the four standard responses; with
//! `--stability`, the linear models' phugoid and Dutch roll too.

use crate::bands::{self, outline, Band, Quantity, Traces};
use crate::commands::response::{self, ResponseArgs};
use crate::commands::rotor::RotorArgs;
use crate::commands::trim::{parse_speeds, parse_speeds_for, sweep, TrimPoint};
use anyhow::{bail, Context, Result};
use clap::Parser;
use rotor_map::qualification::ENVELOPE_STEPS;
use serde::Serialize;
use sim_core::trim::TrimCondition;
use std::path::{Path, PathBuf};

/// Level-flight trim bands: pitch (deg), each control (% of travel),
/// torque (% of the reference's).
pub const TRIM_PITCH_DEG: f64 = 1.5;
pub const TRIM_CONTROL_PCT: f64 = 5.0;
pub const TRIM_TORQUE_PCT: f64 = 3.0;
/// The four standard responses (thesis Figures 16–19).
pub const RESPONSES: [&str; 4] = ["long-impulse", "lat-step", "lat-impulse", "pedal-doublet"];

#[derive(Debug, Clone, clap::Args)]
pub struct CheckArgs {
    /// The map to judge.
    pub map: PathBuf,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Trim speeds (kt): a list or `a:b:step`.
    #[arg(long, default_value = "0:120:10")]
    pub speeds: String,
    /// Airspeed of the standard responses (kt).
    #[arg(long, default_value_t = 115.0)]
    pub response_speed: f64,
    /// Length of each response compared (s).
    #[arg(long, default_value_t = 5.0)]
    pub seconds: f64,
    /// Size of the four standard inputs (in); default 1 in, the thesis's.
    /// Smaller inputs show how much of a response's error grows faster
    /// than the input (docs/ROTOR_MAP.md, *What limits the responses*).
    #[arg(long)]
    pub amplitude: Option<f64>,
    /// Also fly each standard input at a tenth of its size, two tenths,
    /// and so on up to its full size, and report the largest size up to
    /// which every size flown stays inside the bands: where the map can
    /// stand in for the blade-element rotor in responses.
    #[arg(long)]
    pub envelope: bool,
    /// Also linearise both models about their own level trims at these
    /// speeds (kt: a list or `a:b:step`) and judge the map's phugoid and
    /// Dutch roll by the Part 60 dynamic-stability bands (period; time to
    /// half or double, or damping ratio).
    #[arg(long)]
    pub stability: Option<String>,
    /// Also write the report here (JSON).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also draw the comparison into this folder (SVG): `trim.svg`, the
    /// differences against airspeed with their bands, and one file per
    /// response, both models' increments with the band about the
    /// blade-element one.
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Judge the trims only up to the blade-element rotor's fastest level
    /// trim among `speeds`, instead of refusing a speed it does not trim
    /// at (the build's qualification sweeps to the top speed this way).
    #[arg(skip)]
    pub to_reference_top: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct TrimAgreement {
    pub airspeed_kt: f64,
    pub pitch_diff_deg: f64,
    /// lat, lon, col, ped (% of travel).
    pub control_diff_pct: [f64; 4],
    pub torque_diff_pct: f64,
    pub pass: bool,
    /// Why a point has no differences (a trim that failed), or that the
    /// map's trim lies beyond its table.
    pub note: Option<String>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ResponseAgreement {
    pub input: &'static str,
    pub bands: Vec<Band>,
    pub pass: bool,
    /// Why there are no bands (the map could not fly the response), or
    /// that the map's run went beyond its table.
    pub note: Option<String>,
}

/// The linear models' modes at one speed (`--stability`).
#[derive(Debug, Clone, Serialize)]
pub struct StabilityRow {
    pub airspeed_kt: f64,
    pub modes: Vec<crate::stability::ModeAgreement>,
    /// Why there are no modes (a trim or linearisation that failed).
    pub note: Option<String>,
}

impl StabilityRow {
    /// Inside every band that judged it; a failed linearisation is out.
    pub fn pass(&self) -> bool {
        self.note.is_none() && self.modes.iter().all(|m| m.pass != Some(false))
    }
}

/// How large a standard input the map follows inside the bands
/// (`--envelope`).
#[derive(Debug, Clone, Serialize)]
pub struct EnvelopeRow {
    pub input: &'static str,
    /// The largest size flown (in) up to which every size flown stayed
    /// inside every band; `None` when even the smallest left one.
    pub inside_up_to_in: Option<f64>,
    /// The next size (in), the first that left a band, and when and in
    /// which quantity it first left; `None` when every size stayed inside.
    pub first_out: Option<EnvelopeExit>,
}

#[derive(Debug, Clone, Serialize)]
pub struct EnvelopeExit {
    pub amplitude_in: f64,
    pub at_s: Option<f64>,
    pub quantity: Option<&'static str>,
    /// Why the map has no verdict there (it could not fly the response).
    pub note: Option<String>,
}

#[derive(Debug, Clone, Serialize)]
pub struct CheckReport {
    pub map: String,
    /// Size of the standard inputs the responses were flown with (in).
    pub amplitude_in: f64,
    pub trim: Vec<TrimAgreement>,
    pub responses: Vec<ResponseAgreement>,
    /// Empty unless `--envelope` was asked for.
    pub envelope: Vec<EnvelopeRow>,
    /// Empty unless `--stability` was asked for.
    pub stability: Vec<StabilityRow>,
    pub passed: bool,
}

fn trims(
    config: &Path,
    rotor: &RotorArgs,
    speeds: &[f64],
    keep_going: bool,
) -> Result<Vec<TrimPoint>> {
    let p = crate::commands::rotor::vehicle(config, rotor)?;
    let conds: Vec<TrimCondition> = speeds
        .iter()
        .map(|&kt| TrimCondition::level(kt, p.initial.altitude))
        .collect();
    sweep(&p, &conds, keep_going, |_| {})
}

/// Response increments (from each model's own trim) over the window.
fn response(
    a: &CheckArgs,
    rotor: &RotorArgs,
    input: &str,
    amplitude_in: f64,
) -> Result<response::Response> {
    #[derive(Parser)]
    struct W {
        #[command(flatten)]
        r: ResponseArgs,
    }
    let speed = a.response_speed.to_string();
    let secs = a.seconds.to_string();
    let cfg = a.config.display().to_string();
    let amplitude = amplitude_in.to_string();
    let mut args = vec![
        "response",
        "--config",
        &cfg,
        "--speed",
        &speed,
        "--input",
        input,
        "--duration",
        &secs,
        "--amplitude",
        &amplitude,
    ];
    let owned: Vec<String> = rotor.forward();
    args.extend(owned.iter().map(String::as_str));
    let w = W::try_parse_from(args)?;
    response::simulate(&w.r)
}

/// Increment of response column `i` at sample `k` from the trim.
fn increment(r: &response::Response, k: usize, i: usize) -> f64 {
    r.nonlinear[k][i] - r.nonlinear[0][i]
}

/// The response column (`response::COLUMNS`) each judged quantity is.
fn column(q: Quantity) -> usize {
    match q {
        Quantity::PitchAttitude => 7,
        Quantity::PitchRate => 4,
        Quantity::NormalAcceleration => 8,
        Quantity::RollRate => 3,
        Quantity::YawRate => 5,
    }
}

/// Per judged quantity, the map's and the blade-element rotor's
/// increments from their trims over their common samples.
fn increments(be: &response::Response, map: &response::Response) -> Traces {
    let n = be.time.len().min(map.time.len());
    let inc = |r: &response::Response, i: usize| (0..n).map(|k| increment(r, k, i)).collect();
    Traces {
        time: be.time[..n].to_vec(),
        traces: Quantity::ALL
            .iter()
            .map(|&q| (q, inc(map, column(q)), inc(be, column(q))))
            .collect(),
    }
}

fn compare(input: &'static str, inc: &Traces) -> ResponseAgreement {
    let bands = inc.judge();
    ResponseAgreement {
        input,
        pass: bands.iter().all(|b| b.pass),
        bands,
        note: None,
    }
}

/// One standard input flown by both rotors at `amplitude_in` and judged;
/// with the increments, unless the map could not fly it (then the
/// verdict says why).
fn fly_both(
    a: &CheckArgs,
    be: &RotorArgs,
    map: &RotorArgs,
    input: &'static str,
    amplitude_in: f64,
) -> Result<(ResponseAgreement, Option<Traces>)> {
    let rb = response(a, be, input, amplitude_in)?;
    Ok(match response(a, map, input, amplitude_in) {
        Ok(rm) => {
            let inc = increments(&rb, &rm);
            let mut agreement = compare(input, &inc);
            agreement.note = rm.off_table_warning.clone();
            (agreement, Some(inc))
        }
        Err(e) => (
            ResponseAgreement {
                input,
                bands: Vec::new(),
                pass: false,
                note: Some(format!("the map could not fly it: {e:#}")),
            },
            None,
        ),
    })
}

/// The input of `full` (already flown at `amplitude_in`) flown at
/// 1/[`ENVELOPE_STEPS`], 2/[`ENVELOPE_STEPS`], … of that size until a
/// size leaves a band. Every size below the first exit is flown, so no
/// monotony in the size is assumed.
fn envelope(
    a: &CheckArgs,
    be: &RotorArgs,
    map: &RotorArgs,
    full: &ResponseAgreement,
    amplitude_in: f64,
    progress: &mut dyn FnMut(&str),
) -> Result<EnvelopeRow> {
    let mut inside_up_to_in = None;
    for k in 1..=ENVELOPE_STEPS {
        let size = amplitude_in * k as f64 / ENVELOPE_STEPS as f64;
        let verdict = if k == ENVELOPE_STEPS {
            full.clone()
        } else {
            progress(&format!("envelope: {} at {size:.3} in", full.input));
            fly_both(a, be, map, full.input, size)?.0
        };
        if !verdict.pass {
            let first = bands::first_out(&verdict.bands);
            return Ok(EnvelopeRow {
                input: full.input,
                inside_up_to_in,
                first_out: Some(EnvelopeExit {
                    amplitude_in: size,
                    at_s: first.map(|f| f.0),
                    quantity: first.map(|f| f.1),
                    note: verdict.note,
                }),
            });
        }
        inside_up_to_in = Some(size);
    }
    Ok(EnvelopeRow {
        input: full.input,
        inside_up_to_in,
        first_out: None,
    })
}

pub fn run(a: &CheckArgs, progress: &mut dyn FnMut(&str)) -> Result<CheckReport> {
    if !(a.seconds > 0.0 && a.seconds <= 60.0) {
        bail!("--seconds must be between 0 and 60, got {}", a.seconds);
    }
    if let Some(x) = a.amplitude.filter(|x| !(*x > 0.0 && x.is_finite())) {
        bail!("--amplitude must be a positive number of inches, got {x}");
    }
    let amplitude_in = a.amplitude.unwrap_or(response::STANDARD_AMPLITUDE_IN);
    let stability_speeds = match &a.stability {
        Some(list) => parse_speeds_for("--stability", list)?,
        None => Vec::new(),
    };
    let range = crate::commands::linearize::SPEED_RANGE_KT;
    if let Some(kt) = stability_speeds.iter().find(|kt| !range.contains(*kt)) {
        bail!(
            "--stability speeds must be between {} and {} kt, got {kt}",
            range.start(),
            range.end()
        );
    }
    // Before the work, so that a folder that cannot be made costs nothing.
    if let Some(dir) = &a.plots {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let be = RotorArgs::default();
    let map = RotorArgs::map(&a.map);
    progress("trim sweep, blade-element rotor and map");
    let speeds = parse_speeds(&a.speeds)?;
    // The blade-element sweep stops at its first failure when the check
    // runs to its top speed; the map's attempts every speed the reference
    // trimmed at: a map that cannot trim where the blade-element rotor can
    // is a failed point, not a failed check.
    let mut tb = trims(&a.config, &be, &speeds, !a.to_reference_top)?;
    if a.to_reference_top && tb.len() > 1 && tb.last().is_some_and(|t| !t.converged) {
        tb.pop();
    }
    let tm = trims(&a.config, &map, &speeds[..tb.len()], true)?;
    if let Some(bad) = tb.iter().find(|t| !t.converged) {
        bail!(
            "the blade-element rotor does not trim at {} kt ({}): choose other --speeds",
            bad.airspeed_kt,
            bad.message.clone().unwrap_or_default()
        );
    }
    let trim: Vec<TrimAgreement> = tb
        .iter()
        .zip(&tm)
        .map(|(b, m)| {
            if !m.converged {
                return TrimAgreement {
                    airspeed_kt: b.airspeed_kt,
                    pitch_diff_deg: f64::NAN,
                    control_diff_pct: [f64::NAN; 4],
                    torque_diff_pct: f64::NAN,
                    pass: false,
                    note: Some(format!(
                        "the map does not trim: {}",
                        m.message.clone().unwrap_or_default()
                    )),
                };
            }
            let c = [
                m.stick_pct.lat - b.stick_pct.lat,
                m.stick_pct.lon - b.stick_pct.lon,
                m.stick_pct.col - b.stick_pct.col,
                m.stick_pct.ped - b.stick_pct.ped,
            ];
            let pitch = m.pitch_deg - b.pitch_deg;
            let torque = 100.0 * (m.main_rotor_torque_ftlb - b.main_rotor_torque_ftlb)
                / b.main_rotor_torque_ftlb;
            TrimAgreement {
                airspeed_kt: b.airspeed_kt,
                pitch_diff_deg: pitch,
                control_diff_pct: c,
                torque_diff_pct: torque,
                pass: pitch.abs() <= TRIM_PITCH_DEG
                    && c.iter().all(|v| v.abs() <= TRIM_CONTROL_PCT)
                    && torque.abs() <= TRIM_TORQUE_PCT,
                note: m
                    .off_table
                    .as_ref()
                    .map(|w| format!("the map's trim lies beyond its table ({w})")),
            }
        })
        .collect();
    if let Some(dir) = &a.plots {
        plot_trim(&dir.join("trim.svg"), &trim)?;
    }
    let mut responses = Vec::new();
    for input in RESPONSES {
        progress(&format!("{input} at {} kt", a.response_speed));
        let (agreement, inc) = fly_both(a, &be, &map, input, amplitude_in)?;
        if let (Some(dir), Some(inc)) = (&a.plots, &inc) {
            let path = dir.join(format!("{input}.svg"));
            plot_response(&path, a.response_speed, amplitude_in, &agreement, inc)?;
        }
        responses.push(agreement);
    }
    let stability = if stability_speeds.is_empty() {
        Vec::new()
    } else {
        stability(a, &be, &map, &stability_speeds, progress)?
    };
    let envelope = if a.envelope {
        responses
            .iter()
            .map(|full| envelope(a, &be, &map, full, amplitude_in, progress))
            .collect::<Result<Vec<_>>>()?
    } else {
        Vec::new()
    };
    let report = CheckReport {
        map: a.map.display().to_string(),
        amplitude_in,
        passed: trim.iter().all(|t| t.pass)
            && responses.iter().all(|r| r.pass)
            && stability.iter().all(StabilityRow::pass),
        trim,
        responses,
        envelope,
        stability,
    };
    if let Some(path) = &a.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)? + "\n")
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
    }
    Ok(report)
}

/// Both models linearised about their own level trims at each of
/// `speeds`, their 6-DOF modes judged by the dynamic-stability bands.
fn stability(
    a: &CheckArgs,
    be: &RotorArgs,
    map: &RotorArgs,
    speeds: &[f64],
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<StabilityRow>> {
    use crate::commands::linearize::trim_and_linearize;
    let pb = crate::commands::rotor::vehicle(&a.config, be)?;
    let pm = crate::commands::rotor::vehicle(&a.config, map)?;
    let modes = |p: &sim_core::Params, kt: f64| -> Result<Vec<sim_core::linear::Mode>> {
        let (_, lm) = trim_and_linearize(p, kt, p.initial.altitude, STABILITY_AZIMUTHS)?;
        let (ar, _, names) = lm.reduced(6)?;
        let v = kt * sim_core::trim::KT_TO_FPS;
        Ok(sim_core::linear::modes_with_rotor(
            &ar,
            v,
            &names,
            p.rotor.nominal_speed,
        ))
    };
    let mut rows = Vec::new();
    for &kt in speeds {
        progress(&format!("linear models at {kt} kt"));
        // The reference must linearise: a speed it cannot trim at is the
        // user's to change. The map failing there is a failed row.
        let reference = modes(&pb, kt).with_context(|| {
            format!("the blade-element rotor at {kt} kt: choose other --stability speeds")
        })?;
        rows.push(match modes(&pm, kt) {
            Ok(test) => StabilityRow {
                airspeed_kt: kt,
                modes: crate::stability::judge(&reference, &test),
                note: None,
            },
            Err(e) => StabilityRow {
                airspeed_kt: kt,
                modes: Vec::new(),
                note: Some(format!("the map's model does not linearise: {e:#}")),
            },
        });
    }
    Ok(rows)
}

/// Azimuths the linear models average over (the `linearize` default).
const STABILITY_AZIMUTHS: usize = 24;

/// The trim differences against airspeed, each panel with its band.
fn plot_trim(path: &Path, trim: &[TrimAgreement]) -> Result<()> {
    use crate::plot::{panels, Panel, Series};
    let series = |name: &str, f: &dyn Fn(&TrimAgreement) -> f64| {
        Series::line(
            name,
            trim.iter()
                .map(|t| (t.airspeed_kt, f(t)))
                .collect::<Vec<_>>(),
        )
    };
    let kt = trim.iter().map(|t| t.airspeed_kt);
    let (lo, hi) = (
        kt.clone().fold(f64::INFINITY, f64::min),
        kt.fold(0.0, f64::max),
    );
    let band = |half: f64| {
        let along = |v: f64| vec![(lo, v), (hi, v)];
        Series::limit(format!("band ±{half}"), outline(along(half), along(-half)))
    };
    let mut pitch = vec![series("pitch", &|t| t.pitch_diff_deg)];
    pitch.push(band(TRIM_PITCH_DEG));
    let mut controls: Vec<Series> = ["lateral", "longitudinal", "collective", "pedal"]
        .iter()
        .enumerate()
        .map(|(i, name)| series(name, &|t| t.control_diff_pct[i]))
        .collect();
    controls.push(band(TRIM_CONTROL_PCT));
    let mut torque = vec![series("torque", &|t| t.torque_diff_pct)];
    torque.push(band(TRIM_TORQUE_PCT));
    panels(
        path,
        "level-flight trim: map − blade-element rotor (dashed: FAA bands)",
        "airspeed (kt)",
        &[
            Panel {
                y_label: "pitch difference (deg)".into(),
                series: pitch,
            },
            Panel {
                y_label: "control difference (% of travel)".into(),
                series: controls,
            },
            Panel {
                y_label: "torque difference (%)".into(),
                series: torque,
            },
        ],
    )
}

/// One response: both models' increments from their trims, each judged
/// quantity in its own panel with the band about the blade-element one.
fn plot_response(
    path: &Path,
    speed_kt: f64,
    amplitude_in: f64,
    agreement: &ResponseAgreement,
    inc: &Traces,
) -> Result<()> {
    inc.plot(
        path,
        &format!(
            "{} ({amplitude_in} in) at {speed_kt} kt, increments from trim: {}",
            agreement.input,
            bands::verdict(&agreement.bands)
        ),
        ("rotor map", "blade-element rotor"),
        &agreement.bands,
    )
}

impl CheckReport {
    /// A table for people.
    pub fn table(&self) -> String {
        let mut s = format!(
            "trim: map − blade-element (bands: pitch ±{TRIM_PITCH_DEG}°, controls ±{TRIM_CONTROL_PCT} % travel, torque ±{TRIM_TORQUE_PCT} %)\n  kt   pitch°    lat%    lon%    col%    ped%  torque%\n"
        );
        for t in &self.trim {
            if t.pitch_diff_deg.is_nan() {
                let n = t.note.as_deref().unwrap_or("no differences");
                s += &format!("{:5.0}  OUT: {n}\n", t.airspeed_kt);
                continue;
            }
            let c = t.control_diff_pct;
            s += &format!(
                "{:5.0} {:+7.2} {:+7.2} {:+7.2} {:+7.2} {:+7.2} {:+7.2}  {}\n",
                t.airspeed_kt,
                t.pitch_diff_deg,
                c[0],
                c[1],
                c[2],
                c[3],
                t.torque_diff_pct,
                if t.pass { "ok" } else { "OUT" }
            );
            if let Some(n) = &t.note {
                s += &format!("       {n}\n");
            }
        }
        s += &format!(
            "responses to {} in inputs: worst |map − blade-element| of the increments from trim\n",
            self.amplitude_in
        );
        for r in &self.responses {
            s += &format!("  {}: {}\n", r.input, if r.pass { "ok" } else { "OUT" });
            if let Some(n) = &r.note {
                s += &format!("    {n}\n");
            }
            for b in &r.bands {
                s += &format!("    {}\n", b.line());
            }
        }
        if !self.stability.is_empty() {
            s += &format!(
                "stability: 6-DOF linear models about each one's trim, blade-element / map (bands: period ±{:.0} %, the Dutch roll's or ±{} s; time to half or double ±{:.0} % or ζ ±{})\n",
                100.0 * crate::stability::PERIOD_FRACTION,
                crate::stability::DUTCH_ROLL_PERIOD_S,
                100.0 * crate::stability::TIME_FRACTION,
                crate::stability::DAMPING_RATIO,
            );
            for row in &self.stability {
                if let Some(n) = &row.note {
                    s += &format!("{:5.0}  OUT: {n}\n", row.airspeed_kt);
                }
                for m in &row.modes {
                    s += &format!("{:5.0}  {}\n", row.airspeed_kt, m.line());
                }
            }
        }
        if !self.envelope.is_empty() {
            s += &format!(
                "envelope: each input flown at 1/{ENVELOPE_STEPS}, 2/{ENVELOPE_STEPS}, … of {} in until it leaves a band\n",
                self.amplitude_in
            );
            for e in &self.envelope {
                s += &format!("  {}: {}\n", e.input, e.line());
            }
        }
        s += if self.passed {
            "PASS: within every band\n"
        } else {
            "FAIL: outside a band (see OUT)\n"
        };
        s
    }
}

impl EnvelopeRow {
    /// One line for people.
    pub fn line(&self) -> String {
        let inside = match self.inside_up_to_in {
            Some(x) => format!("inside up to {x:.3} in"),
            None => "outside at every size".to_string(),
        };
        match &self.first_out {
            None => inside,
            Some(x) => {
                let how = match (x.at_s, x.quantity, &x.note) {
                    (Some(t), Some(q), _) => format!("{q} out from {t:.3} s"),
                    (_, _, Some(n)) => n.clone(),
                    _ => "out".to_string(),
                };
                format!("{inside}; at {:.3} in {how}", x.amplitude_in)
            }
        }
    }
}

impl CheckReport {
    /// The verdicts a map's header keeps ([`rotor_map::Qualification`]).
    pub fn qualification(&self, a: &CheckArgs) -> rotor_map::Qualification {
        use rotor_map::qualification::{ResponseVerdict, SizeEnvelope, TrimVerdict};
        let finite = |v: f64| v.is_finite().then_some(v);
        rotor_map::Qualification {
            bands: format!(
                "14 CFR Part 60 App. C Table C2A: level-flight trim pitch ±{TRIM_PITCH_DEG}°, controls ±{TRIM_CONTROL_PCT} % of travel, torque ±{TRIM_TORQUE_PCT} %; short-term response pitch ±{}°, pitch rate ±{} °/s, n_z ±{} g, roll rate ±{} °/s and yaw rate ±{} °/s or {} % of the peak",
                bands::PITCH_DEG,
                bands::PITCH_RATE_DPS,
                bands::NZ_G,
                bands::ROLL_RATE_DPS,
                bands::YAW_RATE_DPS,
                100.0 * bands::RATE_FRACTION
            ),
            trims: self
                .trim
                .iter()
                .map(|t| TrimVerdict {
                    airspeed_kt: t.airspeed_kt,
                    inside: t.pass,
                    torque_diff_pct: finite(t.torque_diff_pct),
                    worst_control_pct: finite(
                        t.control_diff_pct
                            .iter()
                            .copied()
                            .max_by(|x, y| x.abs().total_cmp(&y.abs()))
                            .unwrap_or(f64::NAN),
                    ),
                    note: t.note.clone(),
                })
                .collect(),
            response_speed_kt: a.response_speed,
            response_seconds: a.seconds,
            responses: self
                .responses
                .iter()
                .map(|r| {
                    let first = bands::first_out(&r.bands);
                    let envelope = self.envelope.iter().find(|e| e.input == r.input).map(|e| {
                        SizeEnvelope {
                            step_in: self.amplitude_in / ENVELOPE_STEPS as f64,
                            inside_up_to_in: e.inside_up_to_in,
                        }
                    });
                    ResponseVerdict {
                        input: r.input.to_string(),
                        inside: r.pass,
                        first_out_s: first.map(|f| f.0),
                        first_out: first.map(|f| f.1.to_string()),
                        note: r.note.clone(),
                        envelope,
                    }
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(amplitude: Option<f64>) -> CheckArgs {
        CheckArgs {
            map: PathBuf::from("no-such.rmap"),
            config: PathBuf::from("configs/psh.toml"),
            speeds: "0".into(),
            response_speed: 115.0,
            seconds: 5.0,
            amplitude,
            envelope: false,
            stability: None,
            json: None,
            plots: None,
            to_reference_top: false,
        }
    }

    /// A bad input size is refused by name before any trim is flown (the
    /// map named here does not exist, so getting past the check would
    /// fail differently).
    #[test]
    fn a_bad_amplitude_is_refused_before_the_work() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = run(&args(Some(bad)), &mut |_| {}).unwrap_err().to_string();
            assert!(
                e.starts_with("--amplitude must be a positive"),
                "{bad}: {e}"
            );
        }
        let e = run(&args(Some(0.5)), &mut |_| {}).unwrap_err();
        assert!(!e.to_string().contains("--amplitude"), "{e:#}");
    }
}
