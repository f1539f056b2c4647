//! Time-history rows: the one CSV format every command writes.
//!
//! A row is a [`SimState`]: the state at the start of a frame with the
//! controls applied over the step that led to it (row 0: the trim).
//! In-process runs and subscribers to the served model build rows from
//! the same struct, so their files agree byte for byte. Numbers are printed
//! with Rust's shortest round-trip formatting: a CSV holds the exact bits.

use rotorlab_wire::SimState;
use std::io::Write;

/// Column names, with units.
pub const COLUMNS: &[&str] = &[
    "time_s",
    "frame",
    "north_ft",
    "east_ft",
    "altitude_ft",
    "u_fps",
    "v_fps",
    "w_fps",
    "p_dps",
    "q_dps",
    "r_dps",
    "nz_g",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "stick_lat_in",
    "stick_lon_in",
    "stick_col_in",
    "stick_ped_in",
    "collective_deg",
    "a1s_deg",
    "b1s_deg",
    "tail_rotor_pitch_deg",
    "tpp_a0_deg",
    "tpp_a1s_deg",
    "tpp_b1s_deg",
    "inflow_ratio",
    "rotor_thrust_lb",
    "shaft_torque_ftlb",
    "shaft_power_hp",
    "tail_rotor_thrust_lb",
    "flap1_deg",
    "flap2_deg",
    "flap3_deg",
    "flap4_deg",
    "lag1_deg",
    "lag2_deg",
    "lag3_deg",
    "lag4_deg",
];

/// Write the header line.
pub fn write_header(w: &mut impl Write) -> std::io::Result<()> {
    writeln!(w, "{}", COLUMNS.join(","))
}

/// One row.
pub fn write_row(w: &mut impl Write, s: &SimState) -> std::io::Result<()> {
    let d = f64::to_degrees;
    let [n, e, down] = s.position_ned_ft;
    let [u, v, wv] = s.velocity_body_fps;
    let [p, q, r] = s.rates_body_rps;
    let [phi, theta, psi] = s.euler_rad;
    let [lat, lon, col, ped] = s.stick_in;
    let [th0, a1s, b1s, thtr] = s.swashplate_rad;
    let [a0, a1, b1] = s.tpp_rad;
    let mut vals = vec![
        s.time_s,
        s.frame as f64,
        n,
        e,
        -down,
        u,
        v,
        wv,
        d(p),
        d(q),
        d(r),
        s.load_factor_g,
        d(phi),
        d(theta),
        d(psi),
        lat,
        lon,
        col,
        ped,
        d(th0),
        d(a1s),
        d(b1s),
        d(thtr),
        d(a0),
        d(a1),
        d(b1),
        s.inflow_ratio,
        s.rotor_thrust_lb,
        s.shaft_torque_ftlb,
        s.shaft_power_ftlbps / 550.0,
        s.tail_rotor_thrust_lb,
    ];
    let nb = (s.blades as usize).min(4);
    for i in 0..4 {
        vals.push(if i < nb { d(s.flap_rad[i]) } else { 0.0 });
    }
    for i in 0..4 {
        vals.push(if i < nb { d(s.lag_rad[i]) } else { 0.0 });
    }
    let line: Vec<String> = vals.iter().map(|x| format!("{x}")).collect();
    writeln!(w, "{}", line.join(","))
}

/// A time history read back (any CSV of numbers with a header line; the
/// files this module writes are one).
#[derive(Debug, Clone)]
pub struct Table {
    /// Where it was read from, for messages.
    pub path: std::path::PathBuf,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

/// Read a time history, refusing (with the file, the line and the field)
/// a missing header, a row of another width and a field that is not a
/// finite number.
pub fn read(path: &std::path::Path) -> anyhow::Result<Table> {
    use anyhow::{bail, Context};
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut lines = text.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        bail!("{}: empty, not a time history", path.display());
    };
    let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != columns.len() {
            bail!(
                "{}: line {}: {} fields, but the header has {}",
                path.display(),
                i + 1,
                fields.len(),
                columns.len()
            );
        }
        let row = fields
            .iter()
            .zip(&columns)
            .map(|(f, c)| match f.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => bail!(
                    "{}: line {}: `{c}` is `{}`, not a finite number",
                    path.display(),
                    i + 1,
                    f.trim()
                ),
            })
            .collect::<anyhow::Result<Vec<f64>>>()?;
        rows.push(row);
    }
    Ok(Table {
        path: path.to_path_buf(),
        columns,
        rows,
    })
}

impl Table {
    /// Column `name`, or an error naming the file and the column.
    pub fn column(&self, name: &str) -> anyhow::Result<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name).ok_or_else(|| {
            anyhow::anyhow!(
                "{}: no column `{name}` (is it a rotorlab time history? `rotorlab sim --csv` writes one)",
                self.path.display()
            )
        })?;
        Ok(self.rows.iter().map(|r| r[i]).collect())
    }
}
