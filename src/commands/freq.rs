//! `rotorlab freq`: frequency response of one output to one stick input,
//! from the reduced linear model (Bode) and identified from a frequency
//! sweep of the nonlinear model (Welch FFT estimate with coherence): the
//! thesis's Figure 21, with the nonlinear check it could not make.

use crate::commands::linearize::trim_and_linearize;
use crate::commands::response::Axis;
use anyhow::{bail, Context, Result};
use sim_core::inputs::Shape;
use sim_core::linear::bode;
use sim_core::spectral::frf;
use sim_core::Stick;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputAxis {
    Lon,
    Lat,
    Ped,
    Col,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Output {
    U,
    V,
    W,
    P,
    Q,
    R,
    Phi,
    Theta,
}

impl Output {
    /// Index in the reduced (u v w p q r φ θ) state.
    fn index(self) -> usize {
        self as usize
    }
    fn label(self) -> &'static str {
        [
            "u (ft/s)",
            "v (ft/s)",
            "w (ft/s)",
            "p (rad/s)",
            "q (rad/s)",
            "r (rad/s)",
            "φ (rad)",
            "θ (rad)",
        ][self as usize]
    }
}

#[derive(Debug, Clone, clap::Args)]
pub struct FreqArgs {
    #[command(flatten)]
    pub point: crate::commands::rotor::TrimPointArgs,
    #[arg(long, value_enum, default_value = "lon")]
    pub input: InputAxis,
    #[arg(long, value_enum, default_value = "theta")]
    pub output: Output,
    #[arg(long, default_value_t = 6)]
    pub dof: usize,
    /// Sweep amplitude (in).
    #[arg(long, default_value_t = 0.2)]
    pub amplitude: f64,
    /// Sweep length (s).
    #[arg(long, default_value_t = 240.0)]
    pub sweep_s: f64,
    #[arg(long, default_value = "freq")]
    pub out: PathBuf,
}

/// The linear and identified responses.
pub struct FreqResult {
    /// (ω rad/s, dB, deg) from the linear model, 0.1–100 rad/s.
    pub linear: Vec<(f64, f64, f64)>,
    /// (ω, dB, deg, coherence) identified from the nonlinear sweep.
    pub nonlinear: Vec<(f64, f64, f64, f64)>,
}

pub fn compute(a: &FreqArgs) -> Result<FreqResult> {
    if !(a.amplitude.is_finite() && a.amplitude > 0.0 && a.amplitude <= 2.0) {
        bail!("--amplitude must be in (0, 2] in, got {}", a.amplitude);
    }
    if !(a.sweep_s.is_finite() && (30.0..=3600.0).contains(&a.sweep_s)) {
        bail!("--sweep-s must be between 30 and 3600 s, got {}", a.sweep_s);
    }
    let (p, altitude) = a.point.vehicle()?;
    let (t, lm) = trim_and_linearize(&p, a.point.speed, altitude, 24)?;
    let (ar, br, _) = lm.reduced(a.dof)?;
    let axis = match a.input {
        InputAxis::Lon => Axis::Lon,
        InputAxis::Lat => Axis::Lat,
        InputAxis::Ped => Axis::Ped,
        InputAxis::Col => Axis::Col,
    };
    let out_ix = a.output.index();
    let w: Vec<f64> = (0..200)
        .map(|k| 0.1 * 1000f64.powf(k as f64 / 199.0))
        .collect();
    let linear = bode(&ar, &br, axis.column(), out_ix, &w);

    // Nonlinear sweep about trim, held near trim by a light attitude loop on
    // every axis. Inside a loop, S_uy/S_uu tends to −1/K where the loop gain
    // is high (the rotor's vibration acts as noise), so the plant is found
    // from the sweep r as instrument: H = (S_ry/S_rr) / (S_ru/S_rr).
    let mut m = sim_core::trim::trimmed_model(&p, &t);
    let dt = m.dt();
    let sweep = Shape::Chirp {
        delay: 2.0,
        amplitude: a.amplitude,
        duration: a.sweep_s,
        f0: 0.1,
        f1: 25.0,
        fade: 5.0,
    };
    let n = ((a.sweep_s + 4.0) / dt) as usize;
    let (phi0, theta0, psi0) = m.euler();
    let (mut us, mut ys, mut rs) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for k in 0..n {
        let s = m.state();
        let (phi, theta, psi) = s.euler();
        let r = s.rates_body();
        let v = s.velocity_body();
        let x = [v.x, v.y, v.z, r.x, r.y, r.z, phi, theta];
        let mut stick = Stick {
            lon: 3.0 * (theta - theta0) + 1.5 * r.y,
            lat: -(phi - phi0) - 0.3 * r.x,
            ped: -0.5 * (psi - psi0) - 1.0 * r.z,
            col: 0.0,
        };
        let sw = sweep.value(k as f64 * dt);
        let total = axis.add_to(&mut stick, sw);
        us.push(total);
        ys.push(x[out_ix]);
        rs.push(sw);
        m.step(&stick)
            .with_context(|| format!("nonlinear sweep stopped at {:.1} s", k as f64 * dt))?;
    }
    let seg = ((40.0 / dt) as usize).next_power_of_two();
    let (ry, ru) = (frf(&rs, &ys, dt, seg), frf(&rs, &us, dt, seg));
    let nonlinear = ry
        .iter()
        .zip(&ru)
        .filter(|(q, _)| q.omega >= 0.1 && q.omega <= 100.0)
        .map(|(y, u)| {
            let h = y.h / u.h;
            (
                y.omega,
                20.0 * h.norm().log10(),
                h.arg().to_degrees(),
                y.coherence.min(u.coherence),
            )
        })
        .collect();
    Ok(FreqResult { linear, nonlinear })
}

pub fn run(a: &FreqArgs) -> Result<FreqResult> {
    let r = compute(a)?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let mut csv = String::from("source,omega_rad_s,magnitude_db,phase_deg,coherence\n");
    for (w, db, ph) in &r.linear {
        csv += &format!("linear,{w},{db},{ph},\n");
    }
    for (w, db, ph, c) in &r.nonlinear {
        csv += &format!("nonlinear,{w},{db},{ph},{c}\n");
    }
    let path = a.out.join("freq.csv");
    std::fs::write(&path, csv).with_context(|| format!("cannot write {}", path.display()))?;
    plot(&a.out.join("freq.svg"), a, &r)
}

fn plot(path: &std::path::Path, a: &FreqArgs, r: &FreqResult) -> Result<FreqResult> {
    use crate::plot::{panels, Panel, Series};
    let lg = f64::log10;
    // Identified points with poor coherence are not drawn.
    let good: Vec<&(f64, f64, f64, f64)> = r.nonlinear.iter().filter(|q| q.3 > 0.6).collect();
    // Align the identified phase branch with the linear one at each ω.
    let lin_phase = |w: f64| {
        r.linear
            .iter()
            .min_by(|x, y| (x.0 - w).abs().total_cmp(&(y.0 - w).abs()))
            .map_or(0.0, |x| x.2)
    };
    let nl_phase: Vec<(f64, f64)> = good
        .iter()
        .map(|q| {
            let mut ph = q.2;
            let target = lin_phase(q.0);
            while ph - target > 180.0 {
                ph -= 360.0;
            }
            while ph - target < -180.0 {
                ph += 360.0;
            }
            (lg(q.0), ph)
        })
        .collect();
    let label = format!("{} / {:?} stick", a.output.label(), a.input);
    panels(
        path,
        &format!("Frequency response {label} at {} kt", a.point.speed),
        "frequency log10(ω / 1 rad/s)",
        &[
            Panel {
                y_label: "magnitude (dB re 1 unit/in)".into(),
                series: vec![
                    Series::line(
                        format!("linear {}-DOF", a.dof),
                        r.linear.iter().map(|x| (lg(x.0), x.1)).collect(),
                    ),
                    Series::limit(
                        "nonlinear sweep (coherence > 0.6)",
                        good.iter().map(|q| (lg(q.0), q.1)).collect(),
                    ),
                ],
            },
            Panel {
                y_label: "phase (deg)".into(),
                series: vec![
                    Series::line("linear", r.linear.iter().map(|x| (lg(x.0), x.2)).collect()),
                    Series::limit("nonlinear sweep", nl_phase),
                ],
            },
            Panel {
                y_label: "coherence".into(),
                series: vec![Series::line(
                    "nonlinear sweep",
                    r.nonlinear.iter().map(|q| (lg(q.0), q.3)).collect(),
                )],
            },
        ],
    )?;
    Ok(FreqResult {
        linear: r.linear.clone(),
        nonlinear: r.nonlinear.clone(),
    })
}
