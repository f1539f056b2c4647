//! Scripted stick inputs: maneuver files (`configs/maneuvers/*.toml`).
//!
//! A maneuver is a list of input shapes (see [`crate::inputs`]), each on one
//! stick axis, summed per axis. Times in seconds from the start of the run,
//! amplitudes in inches of stick added to the trim. The same files drive
//! `rotorlab sim --script` and the scripted pilot station.
//!
//! ```toml
//! name = "long-impulse"
//! description = "thesis Long_Impulse.exc: 1 in forward cyclic impulse"
//! [[input]]
//! axis = "lon"
//! shape = "impulse"
//! delay = 0.025
//! amplitude = 1.0
//! width = 0.0121
//! ```

use crate::controls::Stick;
use crate::error::ConfigError;
use crate::inputs::Shape;
use serde::Deserialize;
use std::path::Path;

/// A stick axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StickAxis {
    Lat,
    Lon,
    Col,
    Ped,
}

/// One shape on one axis. (Unknown keys are caught by the shape itself.)
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct AxisInput {
    pub axis: StickAxis,
    #[serde(flatten)]
    pub shape: Shape,
}

/// A scripted maneuver.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Maneuver {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Suggested run length (s); commands may override it.
    #[serde(default)]
    pub duration: Option<f64>,
    #[serde(rename = "input", default)]
    pub inputs: Vec<AxisInput>,
}

impl Maneuver {
    /// Read and validate a maneuver file.
    pub fn load(path: &Path) -> Result<Maneuver, ConfigError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError::new(path, "(file)", format!("cannot read: {e}")))?;
        Maneuver::parse(&text, path)
    }

    /// Parse maneuver text; `path` names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Maneuver, ConfigError> {
        let m: Maneuver = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
            ConfigError::new(
                path,
                line.map_or("(parse)".into(), |l| format!("(line {l})")),
                e.message().to_string(),
            )
        })?;
        if m.inputs.is_empty() {
            return Err(ConfigError::new(
                path,
                "input",
                "a maneuver needs at least one [[input]]",
            ));
        }
        for (k, i) in m.inputs.iter().enumerate() {
            i.shape
                .validate()
                .map_err(|why| ConfigError::new(path, format!("input[{k}]"), why))?;
        }
        if let Some(d) = m.duration {
            if !(d.is_finite() && d > 0.0) {
                return Err(ConfigError::new(
                    path,
                    "duration",
                    "must be a positive number of seconds",
                ));
            }
        }
        Ok(m)
    }

    /// Pilot stick (inches added to trim) at time `t`.
    pub fn stick(&self, t: f64) -> Stick {
        let mut s = Stick::default();
        for i in &self.inputs {
            let v = i.shape.value(t);
            match i.axis {
                StickAxis::Lat => s.lat += v,
                StickAxis::Lon => s.lon += v,
                StickAxis::Col => s.col += v,
                StickAxis::Ped => s.ped += v,
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_sums_and_rejects() {
        let text = r#"
name = "combo"
[[input]]
axis = "lat"
shape = "step"
delay = 0.0
amplitude = 1.0
duration = 1.0
rise = 0.0
fall = 0.0
[[input]]
axis = "lat"
shape = "ramp"
delay = 0.0
amplitude = 0.5
duration = 0.0
"#;
        let m = Maneuver::parse(text, Path::new("m.toml")).unwrap();
        assert_eq!(m.stick(0.5).lat, 1.5);
        assert_eq!(m.stick(2.0).lat, 0.5);
        let bad = text.replace("rise = 0.0", "rise = -1.0");
        let e = Maneuver::parse(&bad, Path::new("m.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("m.toml") && e.contains("input[0]") && e.contains("rise"),
            "{e}"
        );
        let unknown = text.replace("rise = 0.0", "rise = 0.0\nwobble = 1");
        assert!(Maneuver::parse(&unknown, Path::new("m.toml")).is_err());
    }
}
