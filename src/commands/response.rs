//! `rotorlab response`: the thesis's standard inputs from trim, nonlinear
//! and reduced-linear side by side (Figures 16–20), as CSV and SVG.

use crate::commands::linearize::trim_and_linearize;
use anyhow::{bail, Context, Result};
use nalgebra::DVector;
use sim_core::controls::{AxisRig, Rigging};
use sim_core::inputs::Shape;
use sim_core::{Params, Stick};
use std::path::PathBuf;

/// Which stick axis an input moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    Lon,
    Lat,
    Ped,
    Col,
}

impl Axis {
    /// Column of the linear model's B matrix ([xb xa xp xc]).
    pub fn column(self) -> usize {
        match self {
            Axis::Lon => 0,
            Axis::Lat => 1,
            Axis::Ped => 2,
            Axis::Col => 3,
        }
    }
    pub fn stick(self, v: f64) -> Stick {
        let mut s = Stick::default();
        self.add_to(&mut s, v);
        s
    }
    /// Add `v` to this axis of `s`; returns the axis's new value.
    pub fn add_to(self, s: &mut Stick, v: f64) -> f64 {
        let axis = match self {
            Axis::Lon => &mut s.lon,
            Axis::Lat => &mut s.lat,
            Axis::Ped => &mut s.ped,
            Axis::Col => &mut s.col,
        };
        *axis += v;
        *axis
    }
    /// This axis of `s`.
    pub fn of(self, s: &Stick) -> f64 {
        match self {
            Axis::Lon => s.lon,
            Axis::Lat => s.lat,
            Axis::Ped => s.ped,
            Axis::Col => s.col,
        }
    }
    /// This axis's rigging.
    pub fn rig(self, r: &Rigging) -> &AxisRig {
        match self {
            Axis::Lon => &r.lon,
            Axis::Lat => &r.lat,
            Axis::Ped => &r.ped,
            Axis::Col => &r.col,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Axis::Lon => "longitudinal",
            Axis::Lat => "lateral",
            Axis::Ped => "pedal",
            Axis::Col => "collective",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputKind {
    LongImpulse,
    LatStep,
    LatImpulse,
    PedalDoublet,
    CollStep,
    Sweep,
}

#[derive(Debug, Clone, clap::Args)]
pub struct ResponseArgs {
    #[command(flatten)]
    pub point: crate::commands::rotor::TrimPointArgs,
    #[arg(long, value_enum)]
    pub input: InputKind,
    /// Input amplitude (in); default 1 in (the thesis's tests). Negative
    /// flies the mirror input.
    #[arg(long, allow_negative_numbers = true)]
    pub amplitude: Option<f64>,
    /// Delay before the input (s); default 0.025 s.
    #[arg(long)]
    pub delay: Option<f64>,
    /// Length of a step or of each doublet half (s); of the sweep for `sweep`.
    #[arg(long)]
    pub hold: Option<f64>,
    /// Rise and fall times (s); default 0.025 s.
    #[arg(long)]
    pub rise: Option<f64>,
    /// Run length (s); default the thesis's for each test.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Reduced linear model to compare against: 6, 10, 11, 12 or 15 DOF.
    #[arg(long, default_value_t = 6)]
    pub dof: usize,
    /// Output directory (created).
    #[arg(long, default_value = "response")]
    pub out: PathBuf,
}

/// The size of the thesis's standard inputs (in).
pub const STANDARD_AMPLITUDE_IN: f64 = 1.0;

/// The input shape, axis and run length for a test, with the thesis's
/// parameters as defaults (`Long_Impulse.exc` … `Ped_Doublet.exc`).
pub fn shape_for(a: &ResponseArgs, dt: f64) -> (Axis, Shape, f64) {
    let amp = a.amplitude.unwrap_or(STANDARD_AMPLITUDE_IN);
    let delay = a.delay.unwrap_or(0.025);
    let rise = a.rise.unwrap_or(0.025);
    match a.input {
        InputKind::LongImpulse => (
            Axis::Lon,
            Shape::Impulse {
                delay,
                amplitude: amp,
                width: a.hold.unwrap_or(dt),
            },
            a.duration.unwrap_or(60.0),
        ),
        InputKind::LatImpulse => (
            Axis::Lat,
            Shape::Impulse {
                delay,
                amplitude: amp,
                width: a.hold.unwrap_or(dt),
            },
            a.duration.unwrap_or(30.0),
        ),
        InputKind::LatStep => (
            Axis::Lat,
            Shape::Step {
                delay,
                amplitude: amp,
                duration: a.hold.unwrap_or(2.5),
                rise,
                fall: rise,
            },
            a.duration.unwrap_or(15.0),
        ),
        InputKind::PedalDoublet => (
            Axis::Ped,
            Shape::Doublet {
                delay,
                amplitude: amp,
                duration: a.hold.unwrap_or(1.5),
                rise,
                fall: rise,
                gap: 0.025,
            },
            a.duration.unwrap_or(20.0),
        ),
        InputKind::CollStep => (
            Axis::Col,
            Shape::Step {
                delay,
                amplitude: amp,
                duration: a.hold.unwrap_or(5.0),
                rise,
                fall: rise,
            },
            a.duration.unwrap_or(10.0),
        ),
        InputKind::Sweep => {
            let len = a.hold.unwrap_or(90.0);
            (
                Axis::Lon,
                Shape::Chirp {
                    delay,
                    amplitude: a.amplitude.unwrap_or(0.25),
                    duration: len,
                    f0: 0.2,
                    f1: 15.0,
                    fade: 3.0,
                },
                a.duration.unwrap_or(len + delay + 5.0),
            )
        }
    }
}

/// Time histories of (u v w p q r φ θ) and the normal load factor n_z
/// (`Model::load_factor`: the accelerometer reading, 1 in level flight),
/// nonlinear and linear.
///
/// `nonlinear` is the trim value plus the response to the input: the run
/// with the input minus the same run without it. That removes the rotor's
/// periodic (4/rev) vibration and any residual drift of the trim, which the
/// azimuth-averaged linear model does not contain; `nonlinear_raw` keeps
/// the run as flown.
#[derive(Debug, Clone)]
pub struct Response {
    pub axis: Axis,
    pub time: Vec<f64>,
    pub input: Vec<f64>,
    pub nonlinear: Vec<[f64; 9]>,
    pub nonlinear_raw: Vec<[f64; 9]>,
    pub linear: Vec<[f64; 9]>,
    /// With a rotor map: the nonlinear run's samples beyond its table, and
    /// the warning for people (`None` when every sample was inside).
    pub off_table: sim_core::OffTableTally,
    pub off_table_warning: Option<String>,
}

pub const COLUMNS: [&str; 9] = [
    "u_fps",
    "v_fps",
    "w_fps",
    "p_dps",
    "q_dps",
    "r_dps",
    "phi_deg",
    "theta_deg",
    "nz_g",
];

pub fn simulate(a: &ResponseArgs) -> Result<Response> {
    let p = crate::commands::rotor::vehicle(&a.point.config, &a.point.rotor)?;
    simulate_vehicle(&p, a)
}

/// With a surrogate rotor: its maker's caution about this response at this
/// size (for a rotor map, where its build's envelope did not find it
/// inside the bands), for the command to print.
pub fn response_note(p: &Params, a: &ResponseArgs) -> Option<String> {
    let sim_core::Rotor::Surrogate { surrogate, .. } = &p.rotor_model else {
        return None;
    };
    let input = clap::ValueEnum::to_possible_value(&a.input)?;
    let amplitude = a.amplitude.unwrap_or(STANDARD_AMPLITUDE_IN);
    surrogate.response_note(input.get_name(), a.point.speed, amplitude)
}

/// Refuse an input that would take its stick past a stop from the trim:
/// the rigging would clamp the nonlinear run there while the linear
/// model flew the whole input, and the comparison would mean nothing.
pub fn within_travel(
    p: &Params,
    trim: &Stick,
    axis: Axis,
    input: impl Iterator<Item = f64>,
) -> Result<()> {
    let (stop_lo, stop_hi) = axis.rig(&p.rigging).stops();
    let at_trim = axis.of(trim);
    let (lo, hi) = input.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    // A stick exactly at its stop is allowed; the rounding of the stops
    // (degrees of rigging over degrees per inch) is not a reason to refuse.
    let slack = 1e-9 * (stop_hi - stop_lo).abs().max(1.0);
    let (reach, stop) = if at_trim + hi > stop_hi + slack {
        (at_trim + hi, stop_hi)
    } else if at_trim + lo < stop_lo - slack {
        (at_trim + lo, stop_lo)
    } else {
        return Ok(());
    };
    bail!(
        "the input would take the {} stick to {reach:.2} in, past its stop at {stop:.2} in \
         (trim at {at_trim:.2} in, travel {stop_lo:.2} to {stop_hi:.2} in): \
         choose an --amplitude within {:.2} in of the trim on that side",
        axis.name(),
        // Rounded down, so that the size named is one that flies.
        ((stop - at_trim).abs() * 100.0).floor() / 100.0
    )
}

/// [`simulate`] on a vehicle already read.
pub fn simulate_vehicle(p: &Params, a: &ResponseArgs) -> Result<Response> {
    let altitude = a.point.altitude(p);
    let (t, lm) = trim_and_linearize(p, a.point.speed, altitude, 24)?;
    let (ar, br, _) = lm.reduced(a.dof)?;
    let mut m = sim_core::trim::trimmed_model(p, &t);
    let mut unforced = sim_core::trim::trimmed_model(p, &t);
    let dt = m.dt();
    let (axis, shape, duration) = shape_for(a, dt);
    shape
        .validate()
        .map_err(|e| anyhow::anyhow!("input shape: {e}"))?;
    if !(duration.is_finite() && duration > 0.0 && duration <= 3600.0) {
        bail!("--duration must be between 0 and 3600 s, got {duration}");
    }
    let n = (duration / dt).round() as usize;
    within_travel(
        p,
        &t.stick,
        axis,
        (0..=n).map(|k| shape.value(k as f64 * dt)),
    )?;
    let g = p.gravity;
    let d = f64::to_degrees;
    let row = |m: &sim_core::Model, u: &Stick| {
        let s = m.state();
        let (v, w) = (s.velocity_body(), s.rates_body());
        let (phi, theta, _) = s.euler();
        // The accelerometer's normal load factor (`Model::load_factor`).
        let nz = m.load_factor(&m.outputs(u));
        [v.x, v.y, v.z, d(w.x), d(w.y), d(w.z), d(phi), d(theta), nz]
    };
    let (mut time, mut input, mut nl, mut raw) = (vec![], vec![], vec![], vec![]);
    let x0 = row(&m, &Stick::default());
    let zero = Stick::default();
    let mut off_table = sim_core::OffTableTally::default();
    for k in 0..=n {
        let tk = k as f64 * dt;
        let uk = shape.value(tk);
        let stick = axis.stick(uk);
        time.push(tk);
        input.push(uk);
        let (xf, xb) = (row(&m, &stick), row(&unforced, &zero));
        off_table.record(tk, m.off_table(&stick));
        raw.push(xf);
        nl.push(std::array::from_fn(|i| x0[i] + xf[i] - xb[i]));
        if k < n {
            m.step(&stick)
                .with_context(|| format!("nonlinear run stopped at {tk:.2} s"))?;
            unforced
                .step(&zero)
                .with_context(|| format!("unforced run stopped at {tk:.2} s"))?;
        }
    }
    // Linear: deviations from trim about the same trim values.
    let us: Vec<Vec<f64>> = input
        .iter()
        .map(|&v| {
            let mut u = vec![0.0; 4];
            u[axis.column()] = v;
            u
        })
        .collect();
    let xs = sim_core::linear::simulate(&ar, &br, &us, dt);
    let (u0, v0) = (x0[0], x0[1]);
    let (p0, q0) = (x0[3].to_radians(), x0[4].to_radians());
    let (phi0, theta0) = (x0[6].to_radians(), x0[7].to_radians());
    let lin = xs
        .iter()
        .zip(&us)
        .map(|(x, u): (&DVector<f64>, &Vec<f64>)| {
            let xd = &ar * x + &br * DVector::from_column_slice(u);
            // Δn_z = Δ(cos θ cos φ) − Δ(ẇ + p v − q u)/g, linearised
            // about trim.
            let daz = xd[2] + p0 * x[1] + v0 * x[3] - q0 * x[0] - u0 * x[4];
            let dgz = -theta0.sin() * phi0.cos() * x[7] - theta0.cos() * phi0.sin() * x[6];
            [
                x0[0] + x[0],
                x0[1] + x[1],
                x0[2] + x[2],
                x0[3] + d(x[3]),
                x0[4] + d(x[4]),
                x0[5] + d(x[5]),
                x0[6] + d(x[6]),
                x0[7] + d(x[7]),
                x0[8] + dgz - daz / g,
            ]
        })
        .collect();
    Ok(Response {
        axis,
        time,
        input,
        nonlinear: nl,
        nonlinear_raw: raw,
        linear: lin,
        off_table_warning: off_table.warning(p.rotor_model.table_axes()),
        off_table,
    })
}

pub fn run(a: &ResponseArgs) -> Result<Response> {
    let p = crate::commands::rotor::vehicle(&a.point.config, &a.point.rotor)?;
    if let Some(n) = response_note(&p, a) {
        eprintln!("note: {n}");
    }
    let r = simulate_vehicle(&p, a)?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let mut csv = String::from("time_s,input_in");
    for pre in ["nl", "lin", "nl_raw"] {
        for c in COLUMNS {
            csv += &format!(",{pre}_{c}");
        }
    }
    csv.push('\n');
    for k in 0..r.time.len() {
        let mut line = format!("{},{}", r.time[k], r.input[k]);
        for v in r.nonlinear[k]
            .iter()
            .chain(r.linear[k].iter())
            .chain(r.nonlinear_raw[k].iter())
        {
            line += &format!(",{v}");
        }
        csv += &line;
        csv.push('\n');
    }
    let csv_path = a.out.join("response.csv");
    std::fs::write(&csv_path, csv)
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    plot(&a.out.join("response.svg"), a, &r)?;
    Ok(r)
}

fn plot(path: &std::path::Path, a: &ResponseArgs, r: &Response) -> Result<()> {
    use crate::plot::{panels, Panel, Series};
    let pair = |i: usize, label: &str| {
        vec![
            Series::line(
                format!("{label} nonlinear"),
                r.time
                    .iter()
                    .zip(&r.nonlinear)
                    .map(|(t, x)| (*t, x[i]))
                    .collect(),
            ),
            Series::limit(
                format!("{label} linear ({}-DOF)", a.dof),
                r.time
                    .iter()
                    .zip(&r.linear)
                    .map(|(t, x)| (*t, x[i]))
                    .collect(),
            ),
        ]
    };
    let mut att = pair(7, "pitch θ");
    att.extend(pair(6, "roll φ"));
    let mut rates = pair(4, "q");
    rates.extend(pair(3, "p"));
    rates.extend(pair(5, "r"));
    let mut vel = pair(0, "u");
    vel.extend(pair(1, "v"));
    panels(
        path,
        &format!(
            "{} input at {} kt: nonlinear against linear",
            r.axis.name(),
            a.point.speed
        ),
        "time (s)",
        &[
            Panel {
                y_label: format!("{} stick (in)", r.axis.name()),
                series: vec![Series::line(
                    "input",
                    r.time
                        .iter()
                        .copied()
                        .zip(r.input.iter().copied())
                        .collect(),
                )],
            },
            Panel {
                y_label: "attitude (deg)".into(),
                series: att,
            },
            Panel {
                y_label: "body rate (deg/s)".into(),
                series: rates,
            },
            Panel {
                y_label: "body velocity (ft/s)".into(),
                series: vel,
            },
        ],
    )
}
