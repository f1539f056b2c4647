//! What each node stores, in order: the azimuth-averaged loads, their N/rev
//! harmonics and their sensitivities to cyclic and hub rates. All in the
//! hub-wind frame (shaft axes turned about the shaft until the hub's
//! in-plane airspeed lies along +x).

/// Quantities that are averaged, lagged and sensitised, in this order.
pub const QUANTITIES: [&str; 13] = [
    "force_x_lb",
    "force_y_lb",
    "force_z_lb",
    "moment_x_ftlb",
    "moment_y_ftlb",
    "moment_z_ftlb",
    "thrust_lb",
    "aero_torque_ftlb",
    "shaft_torque_ftlb",
    "tpp_a0_rad",
    "tpp_a1s_rad",
    "tpp_b1s_rad",
    "induced_inflow",
];
/// Number of averaged quantities.
pub const NQ: usize = QUANTITIES.len();
/// Hub force and moment: the six loads that also get N/rev harmonics.
pub const NLOADS: usize = 6;
/// Start of cos(Nψ_w) and sin(Nψ_w) coefficients of the six loads.
pub const NREV_COS: usize = NQ;
pub const NREV_SIN: usize = NQ + NLOADS;
/// Sensitivities d/dA1s_w (per rad), d/dp_w, d/dq_w, d/dr (per rad/s),
/// d/dṗ_w, d/dq̇_w, d/dṙ (per rad/s²) and d/da of the hub along x_w, y_w
/// and z (per ft/s²), each a block of NQ. The acceleration ones are the
/// blades' answer to an accelerating hub beyond their apparent mass, which
/// the body carries. The in-plane ones matter in turning flight: a body
/// turning at r while flying at V accelerates its hub by rV sideways, and
/// the blades, hinged in lag, follow that through the lag hinge.
pub const SENS: usize = NQ + 2 * NLOADS;
pub const SENSITIVITIES: [&str; 10] = [
    "a1s_w", "p_w", "q_w", "r", "pdot_w", "qdot_w", "rdot", "ax_hub_w", "ay_hub_w", "az_hub",
];
/// The first acceleration sensitivity.
pub const FIRST_ACCELERATION: usize = 4;
/// Values per node.
pub const K: usize = SENS + SENSITIVITIES.len() * NQ;

/// Names of all K stored values, for the file header.
pub fn names() -> Vec<String> {
    let mut v: Vec<String> = QUANTITIES.iter().map(|s| s.to_string()).collect();
    for h in ["cos", "sin"] {
        v.extend(QUANTITIES[..NLOADS].iter().map(|s| format!("{s}_nrev_{h}")));
    }
    for d in SENSITIVITIES {
        v.extend(QUANTITIES.iter().map(|s| format!("d_{s}_d_{d}")));
    }
    v
}

#[cfg(test)]
mod tests {
    #[test]
    fn names_cover_every_value() {
        assert_eq!(super::names().len(), super::K);
    }
}
