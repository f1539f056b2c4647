//! Time-history rows: the one CSV format every command writes.
//!
//! Numbers are printed with Rust's shortest round-trip formatting, so a CSV
//! holds the exact bits of the state and two runs can be compared byte for
//! byte.

use sim_core::{Model, Outputs};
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

/// One row for the model's current state, with `o` its outputs.
pub fn write_row(w: &mut impl Write, m: &Model, o: &Outputs) -> std::io::Result<()> {
    let s = m.state();
    let pos = s.position_ned();
    let v = s.velocity_body();
    let r = s.rates_body();
    let (phi, theta, psi) = s.euler();
    let d = f64::to_degrees;
    let mut vals = vec![
        s.time,
        m.frame() as f64,
        pos.x,
        pos.y,
        -pos.z,
        v.x,
        v.y,
        v.z,
        d(r.x),
        d(r.y),
        d(r.z),
        d(phi),
        d(theta),
        d(psi),
        o.stick.lat,
        o.stick.lon,
        o.stick.col,
        o.stick.ped,
        d(o.swashplate.collective),
        d(o.swashplate.a1s),
        d(o.swashplate.b1s),
        d(o.swashplate.tail_rotor),
        d(o.tpp[0]),
        d(o.tpp[1]),
        d(o.tpp[2]),
        o.lambda_total,
        o.rotor_thrust,
        o.shaft_torque,
        o.shaft_power / 550.0,
        o.tail_rotor.thrust,
    ];
    let nb = m.params().rotor.blades.min(4);
    for i in 0..4 {
        vals.push(if i < nb { d(s.flap(i)) } else { 0.0 });
    }
    for i in 0..4 {
        vals.push(if i < nb { d(s.lag(i)) } else { 0.0 });
    }
    let line: Vec<String> = vals.iter().map(|x| format!("{x}")).collect();
    writeln!(w, "{}", line.join(","))
}
