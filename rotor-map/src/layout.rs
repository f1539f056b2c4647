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
///
/// Last (format 8), the mixed second derivative d²/dp_w dq_w (per
/// (rad/s)²): near the retreating blade's stall the answers to roll and
/// pitch rate do not add (docs/ROTOR_MAP.md, *The in-plane rates
/// together*).
pub const SENS: usize = NQ + 2 * NLOADS;
pub const SENSITIVITIES: [&str; 11] = [
    "a1s_w", "p_w", "q_w", "r", "pdot_w", "qdot_w", "rdot", "ax_hub_w", "ay_hub_w", "az_hub",
    "pq_w",
];
/// The mixed rate sensitivity's block.
pub const PQ: usize = 10;
/// The first acceleration sensitivity.
pub const FIRST_ACCELERATION: usize = 4;
/// Values per node.
pub const K: usize = SENS + SENSITIVITIES.len() * NQ;

/// Whether value `i` (file order) serves only the outputs: the
/// aerodynamic thrust and torque and the shaft torque, and their
/// sensitivities (the coning is the flapping's settled value, so the
/// equations read it). The equations of motion never read these, so a
/// step that computes no outputs leaves them out of its lookup.
pub const fn output_only(i: usize) -> bool {
    let q = if i < NQ {
        i
    } else if i < SENS {
        return false;
    } else {
        (i - SENS) % NQ
    };
    matches!(q, 6..=8)
}

/// Values the equations of motion read (the rest are [`output_only`]).
pub const N_DYNAMIC: usize = K - 3 * (1 + SENSITIVITIES.len());

/// Where the map keeps each value in memory: the `N_DYNAMIC` values the
/// equations of motion read first, then the output-only ones, each group
/// in file order. `MEMORY_ORDER[m]` is the file index at memory place `m`.
pub const MEMORY_ORDER: [usize; K] = {
    let mut order = [0; K];
    let (mut hot, mut cold) = (0, N_DYNAMIC);
    let mut i = 0;
    while i < K {
        if output_only(i) {
            order[cold] = i;
            cold += 1;
        } else {
            order[hot] = i;
            hot += 1;
        }
        i += 1;
    }
    assert!(hot == N_DYNAMIC && cold == K);
    order
};

/// The inverse of [`MEMORY_ORDER`]: the memory place of file index `i`.
pub const MEMORY_PLACE: [usize; K] = {
    let mut place = [0; K];
    let mut m = 0;
    while m < K {
        place[MEMORY_ORDER[m]] = m;
        m += 1;
    }
    place
};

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
    use super::*;

    #[test]
    fn names_cover_every_value() {
        assert_eq!(names().len(), K);
    }

    #[test]
    fn output_only_values_are_the_thrust_and_torques() {
        let names = names();
        let cold: Vec<&str> = (0..K)
            .filter(|&i| output_only(i))
            .map(|i| names[i].as_str())
            .collect();
        assert_eq!(cold.len(), K - N_DYNAMIC);
        assert!(cold
            .iter()
            .all(|n| ["thrust_lb", "aero_torque_ftlb", "shaft_torque_ftlb"]
                .iter()
                .any(|q| n.starts_with(q) || n.starts_with(&format!("d_{q}_")))));
        for i in 0..K {
            assert_eq!(MEMORY_ORDER[MEMORY_PLACE[i]], i);
            assert_eq!(MEMORY_PLACE[i] < N_DYNAMIC, !output_only(i));
        }
    }
}
