//! `rotorlab linearize`: full-state and reduced linear models about a trim,
//! with eigenvalues, named modes and the characteristic polynomial.

use anyhow::{bail, Context, Result};
use nalgebra::DMatrix;
use serde::Serialize;
use sim_core::linear::{
    characteristic_polynomial, linearize, modes_with_rotor, LinearModel, Mode, FULL_STATES, INPUTS,
};
use sim_core::trim::{trim, TrimCondition, TrimOptions, TrimResult, KT_TO_FPS};
use sim_core::Params;
use std::path::PathBuf;

#[derive(Debug, Clone, clap::Args)]
pub struct LinearizeArgs {
    #[command(flatten)]
    pub point: crate::commands::rotor::TrimPointArgs,
    /// Degrees of freedom of the reduced model: 6, 10, 11, 12 or 15.
    #[arg(long, default_value_t = 6)]
    pub dof: usize,
    /// Azimuth positions over one revolution to average.
    #[arg(long, default_value_t = 24)]
    pub azimuths: usize,
    #[arg(long, default_value = "lin.json")]
    pub out: PathBuf,
    /// Also plot the reduced model's eigenvalues by mode (SVG; thesis Figure 15).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
pub struct Matrices {
    pub states: Vec<String>,
    pub inputs: Vec<String>,
    pub a: Vec<Vec<f64>>,
    pub b: Vec<Vec<f64>>,
}

#[derive(Debug, Serialize)]
pub struct LinearOut {
    pub config: String,
    pub airspeed_kt: f64,
    pub altitude_ft: f64,
    pub trim_pitch_deg: f64,
    pub trim_roll_deg: f64,
    pub azimuths_averaged: usize,
    pub reduced_dof: usize,
    /// Reduced model.
    pub reduced: Matrices,
    pub eigenvalues: Vec<[f64; 2]>,
    pub modes: Vec<Mode>,
    /// det(sI − A) coefficients, highest power first.
    pub characteristic_polynomial: Vec<f64>,
    pub full: Matrices,
    pub full_eigenvalues: Vec<[f64; 2]>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn eigs(a: &DMatrix<f64>) -> Vec<[f64; 2]> {
    let mut e: Vec<[f64; 2]> = a
        .clone()
        .complex_eigenvalues()
        .iter()
        .map(|c| [c.re, c.im])
        .collect();
    e.sort_by(|x, y| x[0].total_cmp(&y[0]).then(x[1].total_cmp(&y[1])));
    e
}

/// A converged level-flight trim at `speed` (kt), or why there is none:
/// shared by every command that starts from one.
/// The level speeds (kt) a linear model may be asked for.
pub const SPEED_RANGE_KT: std::ops::RangeInclusive<f64> = 0.0..=250.0;

pub fn level_trim(p: &Params, speed: f64, altitude: f64) -> Result<TrimResult> {
    if !(speed.is_finite() && SPEED_RANGE_KT.contains(&speed)) {
        bail!(
            "--speed must be between {} and {} kt, got {speed}",
            SPEED_RANGE_KT.start(),
            SPEED_RANGE_KT.end()
        );
    }
    if let Some(n) = crate::commands::rotor::level_trim_note(p, speed) {
        eprintln!("note: {n}");
    }
    let t = trim(
        p,
        &TrimCondition::level(speed, altitude),
        None,
        &TrimOptions::default(),
    )?;
    if !t.converged {
        bail!(
            "{}",
            t.message
                .clone()
                .unwrap_or_else(|| format!("no trim at {speed} kt"))
        );
    }
    Ok(t)
}

/// Trim at `speed` and linearise: shared by `linearize`, `response`, `freq`.
pub fn trim_and_linearize(
    p: &Params,
    speed: f64,
    altitude: f64,
    azimuths: usize,
) -> Result<(TrimResult, LinearModel)> {
    let t = level_trim(p, speed, altitude)?;
    let lm = linearize(p, &t, azimuths).context("linearisation")?;
    Ok((t, lm))
}

pub fn run(a: &LinearizeArgs) -> Result<LinearOut> {
    let (p, altitude) = a.point.vehicle()?;
    let (t, lm) = trim_and_linearize(&p, a.point.speed, altitude, a.azimuths)?;
    let (ar, br, names) = lm.reduced(a.dof)?;
    let speed_fps = a.point.speed * KT_TO_FPS;
    let ms = if a.dof == 0 {
        vec![]
    } else {
        modes_with_rotor(&ar, speed_fps, &names, p.rotor.nominal_speed)
    };
    let inputs: Vec<String> = INPUTS.iter().map(|s| s.to_string()).collect();
    let out = LinearOut {
        config: a.point.config.display().to_string(),
        airspeed_kt: a.point.speed,
        altitude_ft: altitude,
        trim_pitch_deg: t.pitch.to_degrees(),
        trim_roll_deg: t.roll.to_degrees(),
        azimuths_averaged: lm.azimuths,
        reduced_dof: a.dof,
        reduced: Matrices {
            states: names.iter().map(|s| s.to_string()).collect(),
            inputs: inputs.clone(),
            a: rows(&ar),
            b: rows(&br),
        },
        eigenvalues: eigs(&ar),
        modes: ms,
        characteristic_polynomial: characteristic_polynomial(&ar),
        full: Matrices {
            states: FULL_STATES.iter().map(|s| s.to_string()).collect(),
            inputs,
            a: rows(&lm.a),
            b: rows(&lm.b),
        },
        full_eigenvalues: eigs(&lm.a),
    };
    if let Some(path) = &a.plot {
        plot(path, &out)?;
    }
    std::fs::write(&a.out, serde_json::to_string_pretty(&out)? + "\n")
        .with_context(|| format!("cannot write {}", a.out.display()))?;
    Ok(out)
}

/// Eigenvalues of the reduced model in the complex plane, one marker series
/// per named mode (the thesis's Figure 15).
fn plot(path: &std::path::Path, out: &LinearOut) -> Result<()> {
    use crate::plot::{panels, Panel, Series};
    let mut names: Vec<&str> = out.modes.iter().map(|m| m.name.as_str()).collect();
    names.dedup();
    let mut series: Vec<Series> = vec![];
    for name in names {
        let pts: Vec<(f64, f64)> = out
            .modes
            .iter()
            .filter(|m| m.name == name)
            .flat_map(|m| [(m.real, m.imag), (m.real, -m.imag)])
            .collect();
        series.push(Series::markers(name, pts));
    }
    panels(
        path,
        &format!(
            "Eigenvalues, {}-DOF model at {} kt",
            out.reduced_dof, out.airspeed_kt
        ),
        "real part (1/s)",
        &[Panel {
            y_label: "imaginary part (rad/s)".into(),
            series,
        }],
    )
}
