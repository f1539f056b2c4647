//! `rotorlab compare RUN REFERENCE`: judge one time history against a
//! stored reference by the FAA Part 60 short-term bands (`crate::bands`),
//! for regression tests of scripted flights. Exit code 1 when a quantity
//! leaves its band.

use crate::bands::{self, Band, Quantity, Traces};
use crate::history;
use anyhow::{bail, Context, Result};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, Clone, clap::Args)]
pub struct CompareArgs {
    /// The run to judge: a time-history CSV (`rotorlab sim --csv`, `fly
    /// --csv`).
    pub run: PathBuf,
    /// The reference it is judged against, in the same format.
    pub reference: PathBuf,
    /// Start of the window judged (s of sim time, as in the files).
    #[arg(long, default_value_t = 0.0)]
    pub from: f64,
    /// End of the window (s; default: the end of the shorter file).
    #[arg(long)]
    pub to: Option<f64>,
    /// Judge the values themselves. Without it each file is judged by its
    /// increments from its own first sample in the window, as the FAA
    /// response tests are (from each model's own trim).
    #[arg(long)]
    pub absolute: bool,
    /// Also write the report here (JSON).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also draw both histories with the bands about the reference (SVG).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// The history column each judged quantity is read from.
fn column(q: Quantity) -> &'static str {
    match q {
        Quantity::PitchAttitude => "pitch_deg",
        Quantity::PitchRate => "q_dps",
        Quantity::NormalAcceleration => "nz_g",
        Quantity::RollRate => "p_dps",
        Quantity::YawRate => "r_dps",
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct CompareReport {
    pub run: String,
    pub reference: String,
    pub from_s: f64,
    pub to_s: f64,
    /// The run's samples in the window; the reference is interpolated
    /// linearly at their times.
    pub samples: usize,
    pub absolute: bool,
    pub bands: Vec<Band>,
    pub pass: bool,
}

/// `values` at `time` interpolated linearly at `t` (inside its span).
fn at(time: &[f64], values: &[f64], t: f64) -> f64 {
    let i = time.partition_point(|&s| s <= t).clamp(1, time.len() - 1) - 1;
    let span = time[i + 1] - time[i];
    let w = if span > 0.0 {
        ((t - time[i]) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    values[i] + w * (values[i + 1] - values[i])
}

/// A file's time column, checked to have two samples and to increase.
fn times(t: &history::Table) -> Result<Vec<f64>> {
    let time = t.column("time_s")?;
    if time.len() < 2 {
        bail!(
            "{}: {} samples; a time history needs two",
            t.path.display(),
            time.len()
        );
    }
    // Finite (the reader refuses others), so `<=` is "does not increase".
    if let Some(k) = time.windows(2).position(|w| w[1] <= w[0]) {
        bail!(
            "{}: time_s does not increase at data row {} ({} then {})",
            t.path.display(),
            k + 2,
            time[k],
            time[k + 1]
        );
    }
    Ok(time)
}

pub fn run(a: &CompareArgs) -> Result<CompareReport> {
    let run = history::read(&a.run)?;
    let reference = history::read(&a.reference)?;
    let (tr, tf) = (times(&run)?, times(&reference)?);
    let start = tr[0].max(tf[0]);
    let end = tr[tr.len() - 1].min(tf[tf.len() - 1]);
    let from = a.from;
    let to = a.to.unwrap_or(end);
    if !(from.is_finite() && to.is_finite() && to > from) {
        bail!("the window --from {from} --to {to} is empty");
    }
    // A hair of slack for the last sample's rounding.
    let slack = 1e-9 * (1.0 + end.abs());
    if from < start - slack || to > end + slack {
        bail!(
            "the window {from}–{to} s is not covered by both files: {} spans {}–{} s and {} {}–{} s",
            a.run.display(),
            tr[0],
            tr[tr.len() - 1],
            a.reference.display(),
            tf[0],
            tf[tf.len() - 1]
        );
    }
    let ks: Vec<usize> = (0..tr.len())
        .filter(|&k| tr[k] >= from - slack && tr[k] <= to + slack)
        .collect();
    let time: Vec<f64> = ks.iter().map(|&k| tr[k]).collect();
    let mut traces = Vec::new();
    for q in Quantity::ALL {
        let name = column(q);
        let (vr, vf) = (run.column(name)?, reference.column(name)?);
        let mut r: Vec<f64> = ks.iter().map(|&k| vr[k]).collect();
        let mut f: Vec<f64> = time.iter().map(|&t| at(&tf, &vf, t)).collect();
        if !a.absolute {
            let (r0, f0) = (r[0], f[0]);
            r.iter_mut().for_each(|v| *v -= r0);
            f.iter_mut().for_each(|v| *v -= f0);
        }
        traces.push((q, r, f));
    }
    let traces = Traces { time, traces };
    let bands = traces.judge();
    let time = &traces.time;
    let report = CompareReport {
        run: a.run.display().to_string(),
        reference: a.reference.display().to_string(),
        from_s: time[0],
        to_s: time[time.len() - 1],
        samples: time.len(),
        absolute: a.absolute,
        pass: bands.iter().all(|b| b.pass),
        bands,
    };
    if let Some(path) = &a.plot {
        let how = if a.absolute { "values" } else { "increments" };
        traces.plot(
            path,
            &format!(
                "{} against {} ({how}): {}",
                a.run.display(),
                a.reference.display(),
                bands::verdict(&report.bands)
            ),
            ("run", "reference"),
            &report.bands,
        )?;
    }
    if let Some(path) = &a.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)? + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(report)
}

impl CompareReport {
    /// A table for people.
    pub fn table(&self) -> String {
        let mut s = format!(
            "{} against {}, {:.3} to {:.3} s ({} samples), {}\n",
            self.run,
            self.reference,
            self.from_s,
            self.to_s,
            self.samples,
            if self.absolute {
                "values"
            } else {
                "increments from each file's first sample"
            }
        );
        for b in &self.bands {
            s += &format!("  {}\n", b.line());
        }
        s + if self.pass {
            "PASS: within every band\n"
        } else {
            "FAIL: outside a band\n"
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_and_exact_on_samples() {
        let t = [0.0, 1.0, 3.0];
        let v = [0.0, 10.0, 30.0];
        assert_eq!(at(&t, &v, 1.0), 10.0);
        assert_eq!(at(&t, &v, 2.0), 20.0);
        assert_eq!(at(&t, &v, 3.0), 30.0);
    }
}
