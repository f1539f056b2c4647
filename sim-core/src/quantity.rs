//! Config values that carry their unit and source.
//!
//! Every number in `configs/*.toml` is written as
//! `{ value = 30.0, unit = "ft", source = "psh.prolog rmr" }`. A deliberate
//! correction keeps the printed value as `original` and says why in `note`.

use crate::error::ConfigError;
use crate::table::Breakpoints;
use serde::Deserialize;
use std::path::Path;

/// A scalar with its unit and provenance.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Quantity {
    pub value: f64,
    pub unit: String,
    pub source: String,
    #[serde(default)]
    pub original: Option<f64>,
    #[serde(default)]
    pub note: Option<String>,
}

/// Evenly spaced breakpoints in the thesis's `[start end step count]` form.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    pub start: f64,
    pub end: f64,
    pub step: f64,
    pub count: usize,
    pub unit: String,
}

/// Converts a unit to the model's base unit for that dimension.
fn factor(found: &str, expected: &str) -> Option<f64> {
    match (found, expected) {
        (f, e) if f == e => Some(1.0),
        ("deg", "rad") => Some(std::f64::consts::PI / 180.0),
        ("in", "ft") => Some(1.0 / 12.0),
        ("kt", "ft/s") => Some(6076.115 / 3600.0),
        ("rpm", "rad/s") => Some(std::f64::consts::PI / 30.0),
        ("deg/in", "rad/in") => Some(std::f64::consts::PI / 180.0),
        ("deg/lb", "rad/lb") => Some(std::f64::consts::PI / 180.0),
        _ => None,
    }
}

/// Reads typed config values, naming the file and field in every error.
pub struct Reader<'a> {
    pub file: &'a Path,
}

impl Reader<'_> {
    pub fn err(&self, field: &str, reason: impl Into<String>) -> ConfigError {
        ConfigError::new(self.file, field, reason)
    }

    /// The value in `unit` (converting deg→rad, in→ft, kt→ft/s, rpm→rad/s).
    pub fn get(&self, q: &Quantity, field: &str, unit: &str) -> Result<f64, ConfigError> {
        let k = factor(&q.unit, unit).ok_or_else(|| {
            self.err(
                field,
                format!("unit `{}` is not a unit of `{}` here", q.unit, unit),
            )
        })?;
        if !q.value.is_finite() {
            return Err(self.err(field, "value is not a finite number"));
        }
        if q.source.trim().is_empty() {
            return Err(self.err(
                field,
                "every value needs a `source` (thesis file or supplement row)",
            ));
        }
        Ok(q.value * k)
    }

    /// As [`Reader::get`], and the value must be > 0.
    pub fn positive(&self, q: &Quantity, field: &str, unit: &str) -> Result<f64, ConfigError> {
        let v = self.get(q, field, unit)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, format!("must be positive, found {}", q.value)))
        }
    }

    /// As [`Reader::get`], and the value must be ≥ 0.
    pub fn non_negative(&self, q: &Quantity, field: &str, unit: &str) -> Result<f64, ConfigError> {
        let v = self.get(q, field, unit)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, format!("must not be negative, found {}", q.value)))
        }
    }

    /// A whole count (blades, segments) ≥ `min`.
    pub fn count(&self, q: &Quantity, field: &str, min: usize) -> Result<usize, ConfigError> {
        let v = self.get(q, field, "count")?;
        if v.fract() != 0.0 || v < min as f64 || v > 64.0 {
            return Err(self.err(
                field,
                format!("must be a whole number from {min} to 64, found {v}"),
            ));
        }
        Ok(v as usize)
    }

    /// Breakpoints in `unit`, checking that start/end/step/count agree.
    pub fn axis(&self, a: &Axis, field: &str, unit: &str) -> Result<Breakpoints, ConfigError> {
        let k = factor(&a.unit, unit).ok_or_else(|| {
            self.err(
                field,
                format!("unit `{}` is not a unit of `{}`", a.unit, unit),
            )
        })?;
        if a.count < 2 || !(a.step > 0.0) {
            return Err(self.err(
                field,
                "needs count ≥ 2 and a positive step (breakpoints must increase)",
            ));
        }
        let span = a.step * (a.count - 1) as f64;
        if ((a.end - a.start) - span).abs() > 1e-9 * span.max(1.0) {
            return Err(self.err(
                field,
                format!(
                    "start {} + step {} × (count {} − 1) = {} does not reach end {}",
                    a.start,
                    a.step,
                    a.count,
                    a.start + span,
                    a.end
                ),
            ));
        }
        Breakpoints::linspace(a.start * k, a.end * k, a.count)
            .map_err(|e| self.err(field, e.to_string()))
    }

    /// Explicit breakpoints in `unit`.
    pub fn breakpoints(
        &self,
        v: &[f64],
        given_unit: &str,
        field: &str,
        unit: &str,
    ) -> Result<Breakpoints, ConfigError> {
        let k = factor(given_unit, unit).ok_or_else(|| {
            self.err(
                field,
                format!("unit `{given_unit}` is not a unit of `{unit}`"),
            )
        })?;
        Breakpoints::new(v.iter().map(|x| x * k).collect())
            .map_err(|e| self.err(field, e.to_string()))
    }

    /// A value list whose length must equal `n`.
    pub fn values<'v>(
        &self,
        v: &'v [f64],
        n: usize,
        field: &str,
    ) -> Result<&'v [f64], ConfigError> {
        if v.len() != n {
            return Err(self.err(
                field,
                format!("has {} values but its breakpoints need {n}", v.len()),
            ));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(self.err(field, format!("entry {i} is not a finite number")));
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(value: f64, unit: &str) -> Quantity {
        Quantity {
            value,
            unit: unit.into(),
            source: "test".into(),
            original: None,
            note: None,
        }
    }

    #[test]
    fn converts_and_names_field_on_error() {
        let r = Reader {
            file: Path::new("x.toml"),
        };
        assert!(
            (r.get(&q(180.0, "deg"), "a", "rad").unwrap() - std::f64::consts::PI).abs() < 1e-12
        );
        let e = r.get(&q(1.0, "kg"), "vehicle.mass", "slug").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("x.toml") && msg.contains("vehicle.mass") && msg.contains("kg"),
            "{msg}"
        );
        assert!(r.positive(&q(-3.0, "slug"), "m", "slug").is_err());
    }

    #[test]
    fn axis_must_be_consistent() {
        let r = Reader {
            file: Path::new("x.toml"),
        };
        let good = Axis {
            start: -30.0,
            end: 30.0,
            step: 2.5,
            count: 25,
            unit: "deg".into(),
        };
        assert_eq!(r.axis(&good, "a", "rad").unwrap().len(), 25);
        let bad = Axis { count: 24, ..good };
        assert!(r
            .axis(&bad, "a", "rad")
            .unwrap_err()
            .to_string()
            .contains("does not reach"));
    }
}
