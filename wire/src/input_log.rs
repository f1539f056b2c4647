//! The pilot input log: the input the model applied on each frame, so that
//! any flight (joystick ones included) can be replayed through a pilot
//! station and reproduce the state history bit for bit.
//!
//! Format (CSV, shortest round-trip floats):
//! ```text
//! # rotorlab input log v1
//! frame,time_s,lat_in,lon_in,col_in,ped_in
//! 0,0,0,0,0,0
//! ```
//! The stick columns are pilot inputs in inches from trim. A frame missing
//! from the log holds the row before it.

use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

pub const MAGIC: &str = "# rotorlab input log v1";
pub const HEADER: &str = "frame,time_s,lat_in,lon_in,col_in,ped_in";

#[derive(Debug, Error)]
pub enum InputLogError {
    /// The reason is in the message, not a `source` as well: printed as a
    /// chain it would say it twice.
    #[error("cannot read {path}: {cause}")]
    Io {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("{path}: not a rotorlab input log (the first line must be `{MAGIC}`)")]
    NotALog { path: PathBuf },
    #[error("{path}, line {line}: {reason}")]
    Row {
        path: PathBuf,
        line: usize,
        reason: String,
    },
}

/// One applied input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoggedInput {
    pub frame: u64,
    pub time_s: f64,
    pub stick_in: [f64; 4],
}

/// A whole log, in frame order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InputLog {
    pub rows: Vec<LoggedInput>,
}

impl InputLog {
    pub fn load(path: &Path) -> Result<InputLog, InputLogError> {
        let text = std::fs::read_to_string(path).map_err(|cause| InputLogError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        InputLog::parse(&text, path)
    }

    pub fn parse(text: &str, path: &Path) -> Result<InputLog, InputLogError> {
        let mut lines = text.lines();
        if lines.next().map(str::trim) != Some(MAGIC) {
            return Err(InputLogError::NotALog {
                path: path.to_path_buf(),
            });
        }
        let row_err = |line: usize, reason: String| InputLogError::Row {
            path: path.to_path_buf(),
            line,
            reason,
        };
        match lines.next() {
            Some(h) if h.trim() == HEADER => {}
            _ => return Err(row_err(2, format!("the header must be `{HEADER}`"))),
        }
        let mut rows: Vec<LoggedInput> = Vec::new();
        for (i, line) in lines.enumerate() {
            let n = i + 3;
            if line.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            if f.len() != 6 {
                return Err(row_err(n, format!("expected 6 columns, found {}", f.len())));
            }
            let frame: u64 = f[0]
                .parse()
                .map_err(|_| row_err(n, format!("frame `{}` is not a whole number", f[0])))?;
            let mut v = [0.0; 5];
            for (k, s) in f[1..].iter().enumerate() {
                let x: f64 = s
                    .parse()
                    .map_err(|_| row_err(n, format!("`{s}` is not a number")))?;
                if !x.is_finite() {
                    return Err(row_err(n, format!("`{s}` is not finite")));
                }
                v[k] = x;
            }
            if let Some(last) = rows.last() {
                if frame <= last.frame {
                    return Err(row_err(
                        n,
                        format!("frame {frame} does not follow frame {}", last.frame),
                    ));
                }
            }
            rows.push(LoggedInput {
                frame,
                time_s: v[0],
                stick_in: [v[1], v[2], v[3], v[4]],
            });
        }
        Ok(InputLog { rows })
    }

    /// The input in effect on `frame`: the last row at or before it, or no
    /// input (trim) before the first row.
    pub fn at(&self, frame: u64) -> [f64; 4] {
        match self.rows.partition_point(|r| r.frame <= frame) {
            0 => [0.0; 4],
            k => self.rows[k - 1].stick_in,
        }
    }

    /// The last frame the log covers.
    pub fn last_frame(&self) -> Option<u64> {
        self.rows.last().map(|r| r.frame)
    }
}

/// Writes a log as the flight goes.
pub struct InputLogWriter<W: Write> {
    w: W,
}

impl<W: Write> InputLogWriter<W> {
    pub fn new(mut w: W) -> std::io::Result<Self> {
        writeln!(w, "{MAGIC}")?;
        writeln!(w, "{HEADER}")?;
        Ok(InputLogWriter { w })
    }

    pub fn write(&mut self, r: &LoggedInput) -> std::io::Result<()> {
        let [a, b, c, d] = r.stick_in;
        writeln!(self.w, "{},{},{a},{b},{c},{d}", r.frame, r.time_s)
    }

    pub fn flush(&mut self) -> std::io::Result<()> {
        self.w.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_log_reads_back_exactly() {
        let mut buf = Vec::new();
        let mut w = InputLogWriter::new(&mut buf).unwrap();
        let rows = [
            LoggedInput {
                frame: 0,
                time_s: 0.0,
                stick_in: [0.1, -0.2, 1.0 / 3.0, 0.0],
            },
            LoggedInput {
                frame: 5,
                time_s: 0.06,
                stick_in: [f64::MIN_POSITIVE, 2.0, 3.0, -4.0],
            },
        ];
        for r in &rows {
            w.write(r).unwrap();
        }
        let log = InputLog::parse(std::str::from_utf8(&buf).unwrap(), Path::new("x")).unwrap();
        assert_eq!(log.rows, rows);
        assert_eq!(log.at(3), rows[0].stick_in);
        assert_eq!(log.at(9), rows[1].stick_in);
    }

    #[test]
    fn bad_logs_name_the_line() {
        let p = Path::new("log.csv");
        let e = InputLog::parse("hello", p).unwrap_err().to_string();
        assert!(e.contains("not a rotorlab input log"), "{e}");
        let text = format!("{MAGIC}\n{HEADER}\n0,0,0,0,0,0\n0,0,NaN,0,0,0\n");
        let e = InputLog::parse(&text, p).unwrap_err().to_string();
        assert!(e.contains("line 4"), "{e}");
    }
}
