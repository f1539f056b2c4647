//! Which main rotor a model flies with: the blade-element rotor, or a
//! surrogate of it that answers with hub loads (the thesis's "rotor map").
//!
//! The blade-element rotor is part of the multibody equations
//! ([`crate::dynamics`]). A surrogate cannot stand in for it term by term;
//! it stands in for the rotor as the body sees it: the azimuth-averaged hub
//! force and moment of the periodic rotor response, the shaft torque, the
//! tip-path plane and the induced inflow, for the hub's motion through the
//! air and the swashplate. [`crate::surrogate`] flies a body on it.
//! Implementations (the `rotor-map` crate) only implement
//! [`RotorSurrogate`]; everything else in sim-core takes a [`Rotor`].

use crate::flap_dynamics::FlapDynamics;
use crate::off_table::OffTable;
use crate::params::Params;
use crate::surrogate::SurrogateBody;
use crate::vec3::Vec3;
use std::sync::Arc;

/// What the body tells a surrogate rotor, in shaft axes (x aft toward
/// blade 1 at ψ = 0, y right, z up the shaft).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HubQuery {
    /// Velocity of the hub relative to the air (ft/s).
    pub hub_air_velocity: Vec3,
    /// Body angular rates (rad/s).
    pub rates: Vec3,
    /// Collective θ0 and cyclic A1s, B1s at the swashplate (rad), as in
    /// [`crate::controls::Swashplate`]: pitch = θ0 − A1s cos(ψ+φ) − B1s sin(ψ+φ).
    pub collective: f64,
    pub a1s: f64,
    pub b1s: f64,
    /// Blade-1 azimuth (rad), for the N/rev loads.
    pub azimuth: f64,
    /// Acceleration of the hub (ft/s²) and the body's angular acceleration
    /// (rad/s²), without the velocity-product parts (those follow from the
    /// velocity and rates).
    pub hub_acceleration: Vec3,
    pub angular_acceleration: Vec3,
}

/// A surrogate's answer, in shaft axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HubLoads {
    /// Force of all blades on the hub (lb) and moment about the hub centre
    /// (ft·lb): aerodynamic plus the blades' inertia in their periodic
    /// response, excluding their weight and their rigid-body acceleration
    /// with the hub (the body carries those, see `docs/ROTOR_MAP.md`). A
    /// surrogate is weightless: its answer to the hub's acceleration is
    /// read at a − g, which is how weighted blades answer (*Apparent mass*).
    /// Azimuth-averaged.
    pub force: Vec3,
    pub moment: Vec3,
    /// The N/rev part of the same loads at the query's azimuth.
    pub force_nrev: Vec3,
    pub moment_nrev: Vec3,
    /// Aerodynamic thrust along the shaft (lb) and torque opposing rotation
    /// (ft·lb); torque the drive delivers (ft·lb).
    pub thrust: f64,
    pub aero_torque: f64,
    pub shaft_torque: f64,
    /// Tip-path plane a0, a1s, b1s (rad), as [`crate::Outputs::tpp`].
    pub tpp: [f64; 3],
    /// Induced inflow ratio λ_i at its momentum equilibrium.
    pub induced_inflow: f64,
}

impl HubLoads {
    /// `self + k·d`, field by field (the answer is linear in the hub's
    /// accelerations; see [`HubAnswer`]).
    pub fn plus_scaled(&self, d: &HubLoads, k: f64) -> HubLoads {
        let v = |a: Vec3, b: Vec3| a + b * k;
        HubLoads {
            force: v(self.force, d.force),
            moment: v(self.moment, d.moment),
            force_nrev: v(self.force_nrev, d.force_nrev),
            moment_nrev: v(self.moment_nrev, d.moment_nrev),
            thrust: self.thrust + k * d.thrust,
            aero_torque: self.aero_torque + k * d.aero_torque,
            shaft_torque: self.shaft_torque + k * d.shaft_torque,
            tpp: std::array::from_fn(|i| self.tpp[i] + k * d.tpp[i]),
            induced_inflow: self.induced_inflow + k * d.induced_inflow,
        }
    }
}

/// A surrogate's answer with the hub's accelerations left open. The
/// equations of motion need the N/rev loads before they can solve for the
/// accelerations, and the quasi-static loads only after; one answer serves
/// both, so a map is looked up once per evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HubAnswer {
    /// The loads for the query's motion and swashplate, unaccelerated.
    pub unaccelerated: HubLoads,
    /// Their change per unit hub acceleration along x, y, z (ft/s²), then
    /// per unit angular acceleration about x, y, z (rad/s²), shaft axes.
    pub per_acceleration: [HubLoads; 6],
}

impl HubAnswer {
    /// The loads with the hub accelerating at `hub` (ft/s²) and `angular`
    /// (rad/s²).
    pub fn accelerated(&self, hub: Vec3, angular: Vec3) -> HubLoads {
        let a = [hub.x, hub.y, hub.z, angular.x, angular.y, angular.z];
        let mut l = self.unaccelerated;
        for (d, k) in self.per_acceleration.iter().zip(a) {
            if k != 0.0 {
                l = l.plus_scaled(d, k);
            }
        }
        l
    }

    /// The tip-path plane alone of [`HubAnswer::accelerated`].
    pub fn tpp_at(&self, hub: Vec3, angular: Vec3) -> [f64; 3] {
        let a = [hub.x, hub.y, hub.z, angular.x, angular.y, angular.z];
        let mut t = self.unaccelerated.tpp;
        for (d, k) in self.per_acceleration.iter().zip(a) {
            for (v, dv) in t.iter_mut().zip(d.tpp) {
                *v += k * dv;
            }
        }
        t
    }
}

/// A rotor that answers with hub loads instead of blade states.
pub trait RotorSurrogate: Send + Sync + std::fmt::Debug {
    /// One line for people: what it is and where it came from.
    fn describe(&self) -> String;
    /// Quasi-static hub loads for the query's motion and swashplate, with
    /// the accelerations left open (the query's are ignored).
    fn answer(&self, q: &HubQuery) -> HubAnswer;
    /// [`RotorSurrogate::answer`] for a step that computes no outputs: the
    /// quantities only outputs read (the aerodynamic thrust and torque and
    /// the shaft torque) may be left out. Everything
    /// else must be bit-identical to `answer`.
    fn answer_dynamics(&self, q: &HubQuery) -> HubAnswer {
        self.answer(q)
    }
    /// Quasi-static hub loads for the query, accelerations included.
    fn loads(&self, q: &HubQuery) -> HubLoads {
        self.answer(q)
            .accelerated(q.hub_acceleration, q.angular_acceleration)
    }
    /// Time constant (s) with which the hub loads follow their quasi-static
    /// value: the blades' flap response, 16/(γΩ).
    fn load_lag(&self) -> f64;
    /// The blades' linear flap dynamics along the level trims, if the
    /// surrogate carries them ([`crate::flap_dynamics`]); without them its
    /// flap-carried loads are quasi-static.
    fn flap(&self) -> Option<&FlapDynamics> {
        None
    }
    /// The table axes `q` lies beyond, where the surrogate holds its edge
    /// values (not called by the equations of motion: a diagnostic).
    fn off_table(&self, _q: &HubQuery) -> OffTable {
        OffTable::INSIDE
    }
    /// Of those, the axes a steady state at `q` depends on. A trim is the
    /// quasi-static answer; dynamics held at an edge (the flapping's,
    /// identified at level trims) do not move it. By default all of them.
    fn off_table_steady(&self, q: &HubQuery) -> OffTable {
        self.off_table(q)
    }
    /// Names of the table's axes, in [`OffTable`]'s bit order.
    fn table_axes(&self) -> &[&'static str] {
        &[]
    }
    /// A caution about a level trim at `airspeed_kt` (kt) from whoever
    /// made the surrogate, where its own judgement against the rotor it
    /// stands for did not find it inside (a rotor map keeps its build's);
    /// `None` where it did, or when there is none.
    fn level_trim_note(&self, _airspeed_kt: f64) -> Option<String> {
        None
    }
    /// The same for a standard response (`input` by its command-line
    /// name, `lat-step` …) from a level trim at `airspeed_kt` (kt), its
    /// input `amplitude_in` (in): where the maker's judgement did not find
    /// a response of that size inside.
    fn response_note(&self, _input: &str, _airspeed_kt: f64, _amplitude_in: f64) -> Option<String> {
        None
    }
}

/// The blades as the body feels them when it accelerates: their mass and
/// first moment about the cg (for their weight, at the hub) and their
/// apparent mass matrix. A blade on flap and lag hinges follows a sudden
/// hub acceleration only through its hinges, so its contribution to the
/// body's 6×6 mass matrix is its rigid one less what each hinge frees: the
/// Schur complement K K^T / S2 of each hinge's coupling column K (the same
/// elimination [`crate::dynamics`] does every step), taken at zero flap and
/// lag. For a uniform blade that transmits a quarter of its mass to a
/// vertical hub acceleration at once; the blades' further response to a
/// hub acceleration is the surrogate's (its acceleration terms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeInertia {
    pub mass: f64,
    /// Mass times the rotor's centre of mass (the hub) from the cg.
    pub first_moment: Vec3,
    /// Apparent mass matrix over (V, ω), shaft axes, about the cg.
    pub mass_matrix: [[f64; 6]; 6],
}

impl BladeInertia {
    /// About the vehicle's cg, summed over the azimuths of all blades
    /// (axisymmetric for N ≥ 3).
    pub fn of(p: &Params) -> BladeInertia {
        BladeInertia::about(p, p.rotor.shaft_from_body.mul_vec(p.rotor.hub))
    }

    /// About a point the hub is at `r_hub` from (shaft axes); `Vec3::ZERO`
    /// gives it about the hub.
    pub fn about(p: &Params, r_hub: Vec3) -> BladeInertia {
        let rot = &p.rotor;
        let m = rot.mass;
        let mut mass = 0.0;
        let mut first = Vec3::ZERO;
        let mut a = [[0.0; 6]; 6];
        for i in 0..rot.blades {
            let psi = std::f64::consts::TAU * i as f64 / rot.blades as f64;
            let e_hat = Vec3::new(psi.cos(), psi.sin(), 0.0);
            let h = r_hub + e_hat * rot.hinge_offset;
            mass += m.mass;
            first += h * m.mass + e_hat * m.s1;
            // Rigid: ∫ dm over r = h + s ê of the partial velocities
            // (I, −[r]×) against themselves.
            let c1 = h * m.mass + e_hat * m.s1;
            let (ha, ea) = (h.to_array(), e_hat.to_array());
            let diag = m.mass * h.dot(h) + 2.0 * m.s1 * h.dot(e_hat) + m.s2;
            let sk = [[0.0, -c1.z, c1.y], [c1.z, 0.0, -c1.x], [-c1.y, c1.x, 0.0]];
            for r in 0..3 {
                a[r][r] += m.mass;
                for c in 0..3 {
                    a[r][3 + c] -= sk[r][c];
                    a[3 + c][r] -= sk[r][c];
                    let rr = m.mass * ha[r] * ha[c]
                        + m.s1 * (ha[r] * ea[c] + ea[r] * ha[c])
                        + m.s2 * ea[r] * ea[c];
                    a[3 + r][3 + c] += if r == c { diag } else { 0.0 } - rr;
                }
            }
            // What the flap (about ê×ẑ, moving along ẑ) and lag (moving
            // along ẑ×ê) hinges free.
            for d in [Vec3::Z, Vec3::Z.cross(e_hat)] {
                let w = h.cross(d) * m.s1 + e_hat.cross(d) * m.s2;
                let k = [d.x * m.s1, d.y * m.s1, d.z * m.s1, w.x, w.y, w.z];
                for r in 0..6 {
                    for c in 0..6 {
                        a[r][c] -= k[r] * k[c] / m.s2;
                    }
                }
            }
        }
        BladeInertia {
            mass,
            first_moment: first,
            mass_matrix: a,
        }
    }
}

/// The main rotor a model flies with.
#[derive(Debug, Clone, Default)]
pub enum Rotor {
    /// Rigid blades on flap and lag hinges, strip aerodynamics: the
    /// reference model.
    #[default]
    BladeElement,
    /// A surrogate answering with hub loads, and the body it flies (the
    /// fuselage and the blades' apparent mass).
    Surrogate {
        surrogate: Arc<dyn RotorSurrogate>,
        body: Box<SurrogateBody>,
    },
}

impl Rotor {
    /// A surrogate rotor for the vehicle `p`. The body's inertia is taken
    /// from `p` now: install the surrogate after changing masses.
    pub fn surrogate(p: &Params, surrogate: Arc<dyn RotorSurrogate>) -> Rotor {
        let body = Box::new(SurrogateBody::of(p, surrogate.load_lag()));
        Rotor::Surrogate { surrogate, body }
    }
    pub fn is_blade_element(&self) -> bool {
        matches!(self, Rotor::BladeElement)
    }
    /// Derivative evaluations in one `Model::step`: four for the
    /// blade-element rotor (RK4: its blades flap at about 1/rev), one for a
    /// surrogate (Adams–Bashforth 3, docs/ROTOR_MAP.md, *Integration*).
    /// Each evaluation pays for the airframe once.
    pub fn evaluations_per_step(&self) -> usize {
        match self {
            Rotor::BladeElement => 4,
            Rotor::Surrogate { .. } => 1,
        }
    }
    /// Names of a surrogate's table axes (none for the blade-element rotor).
    pub fn table_axes(&self) -> &[&'static str] {
        match self {
            Rotor::BladeElement => &[],
            Rotor::Surrogate { surrogate, .. } => surrogate.table_axes(),
        }
    }
    /// One line for people.
    pub fn describe(&self) -> String {
        match self {
            Rotor::BladeElement => "blade-element rotor".to_string(),
            Rotor::Surrogate { surrogate, .. } => surrogate.describe(),
        }
    }
}

impl PartialEq for Rotor {
    /// Two surrogates are equal when they are the same object.
    fn eq(&self, other: &Rotor) -> bool {
        match (self, other) {
            (Rotor::BladeElement, Rotor::BladeElement) => true,
            (Rotor::Surrogate { surrogate: a, .. }, Rotor::Surrogate { surrogate: b, .. }) => {
                Arc::ptr_eq(a, b)
            }
            _ => false,
        }
    }
}
