//! Filling a [`SimState`] from the in-process model. Both the served model
//! and `rotorlab sim` go through here, so a CSV written from shared memory
//! and one written in-process hold the same bits.

use crate::types::SimState;
use sim_core::state::{AZIMUTH, MAX_BLADES, ROTOR_SPEED};
use sim_core::{Model, Outputs};

/// The model's current state with `o`, its outputs for the input last
/// applied. Counters, flags and stamps are left for the caller.
pub fn capture(m: &Model, o: &Outputs) -> SimState {
    let s = m.state();
    let p = m.params();
    let (phi, theta, psi) = s.euler();
    let q = s.quat();
    let v_body = s.velocity_body();
    let v_ned = q.earth_from_body().mul_vec(v_body);
    let trim = m.trim();
    let pilot = m.last_input();
    let nb = p.rotor.blades.min(MAX_BLADES);
    let mut st = SimState::zeroed();
    st.frame = m.frame();
    st.time_s = s.time;
    st.dt_s = m.dt();
    st.position_ned_ft = s.position_ned().to_array();
    st.velocity_body_fps = v_body.to_array();
    st.rates_body_rps = s.rates_body().to_array();
    st.euler_rad = [phi, theta, psi];
    st.quat_earth_from_body = [q.w, q.x, q.y, q.z];
    st.velocity_ned_fps = v_ned.to_array();
    st.airspeed_fps = (v_ned - p.wind_ned).norm();
    st.load_factor_g = m.load_factor(o);
    st.stick_in = [o.stick.lat, o.stick.lon, o.stick.col, o.stick.ped];
    st.pilot_in = [pilot.lat, pilot.lon, pilot.col, pilot.ped];
    st.trim_in = [trim.lat, trim.lon, trim.col, trim.ped];
    let sw = &o.swashplate;
    st.swashplate_rad = [sw.collective, sw.a1s, sw.b1s, sw.tail_rotor];
    st.tpp_rad = o.tpp;
    st.inflow_ratio = o.lambda_total;
    st.rotor_thrust_lb = o.rotor_thrust;
    st.shaft_torque_ftlb = o.shaft_torque;
    st.shaft_power_ftlbps = o.shaft_power;
    st.tail_rotor_thrust_lb = o.tail_rotor.thrust;
    st.rotor_speed_rps = s.x[ROTOR_SPEED];
    st.hub_force_lb = o.hub_force.to_array();
    st.hub_moment_ftlb = o.hub_moment.to_array();
    st.blades = nb as u32;
    for i in 0..nb {
        st.flap_rad[i] = s.flap(i);
        st.lag_rad[i] = s.lag(i);
        st.azimuth_rad[i] = o.blade_azimuth[i];
        st.tip_body_ft[i] = o.tips[i].to_array();
    }
    if nb == 0 {
        st.azimuth_rad[0] = s.x[AZIMUTH];
    }
    st.hub_body_ft = p.rotor.hub.to_array();
    st.tail_rotor_body_ft = p.tail_rotor.location.to_array();
    st
}
