//! The blade-element vehicle flown from its level trim through one of the
//! thesis's standard inputs: the flight `rotor-map drive` and `rotor-map
//! settled` set a map against, step by step.

use crate::commands::linearize::level_trim;
use crate::commands::response::{
    shape_for, within_travel, InputKind, ResponseArgs, STANDARD_AMPLITUDE_IN,
};
use crate::commands::rotor::{vehicle, RotorArgs, TrimPointArgs};
use anyhow::{bail, Context, Result};
use sim_core::trim::{trimmed_model, TrimResult};
use sim_core::{Outputs, Params, StateVector, Stick};
use std::path::{Path, PathBuf};

/// One step of the flight: the state, the stick (from trim) held over the
/// step that follows, and the outputs there.
#[derive(Debug, Clone)]
pub struct FlownStep {
    pub state: StateVector,
    pub stick: Stick,
    pub outputs: Outputs,
}

#[derive(Debug, Clone)]
pub struct ReferenceFlight {
    /// The blade-element vehicle and its level trim.
    pub params: Params,
    pub trim: TrimResult,
    /// Step length (s) and every step from the trim, t = 0 first.
    pub dt: f64,
    pub steps: Vec<FlownStep>,
}

/// The input size (in) a command asked for, the thesis's by default; a
/// size that is not a finite number is refused before any work (a map
/// read, a trim flown).
pub fn amplitude(asked: Option<f64>) -> Result<f64> {
    let a = asked.unwrap_or(STANDARD_AMPLITUDE_IN);
    if !a.is_finite() {
        bail!("input shape: `amplitude` must be a finite number, got {a}");
    }
    Ok(a)
}

/// Fly the blade-element vehicle of `config` from its level trim at
/// `speed` (kt) through `input` of `amplitude` (in; default the thesis's)
/// for `seconds`.
pub fn fly(
    config: &Path,
    speed: f64,
    input: InputKind,
    amplitude: Option<f64>,
    seconds: f64,
) -> Result<ReferenceFlight> {
    let params = vehicle(config, &RotorArgs::default())?;
    let dt = params.dt();
    let response = ResponseArgs {
        point: TrimPointArgs {
            speed,
            ..TrimPointArgs::thesis(config.to_path_buf())
        },
        input,
        amplitude,
        delay: None,
        hold: None,
        rise: None,
        duration: Some(seconds),
        dof: 6,
        out: PathBuf::new(),
    };
    let (axis, shape, _) = shape_for(&response, dt);
    shape
        .validate()
        .map_err(|e| anyhow::anyhow!("input shape: {e}"))?;
    eprintln!("trimming the blade-element model at {speed} kt");
    let trim = level_trim(&params, speed, params.initial.altitude)
        .with_context(|| format!("blade-element trim at {speed} kt"))?;
    let mut m = trimmed_model(&params, &trim);
    let n = (seconds / dt).round() as usize;
    within_travel(
        &params,
        &trim.stick,
        axis,
        (0..=n).map(|k| shape.value(k as f64 * dt)),
    )?;
    eprintln!("flying the blade-element {input:?} ({n} steps)");
    let mut steps = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let stick = axis.stick(shape.value(k as f64 * dt));
        steps.push(FlownStep {
            state: *m.state(),
            stick,
            outputs: m.outputs(&stick),
        });
        if k < n {
            m.step(&stick)
                .with_context(|| format!("blade-element run stopped at {:.2} s", k as f64 * dt))?;
        }
    }
    Ok(ReferenceFlight {
        params,
        trim,
        dt,
        steps,
    })
}
