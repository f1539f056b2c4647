//! Which of a flown state's departures from trim a rotor's settled answer
//! comes from.
//!
//! Why: a surrogate can agree with the blade-element rotor on the answer
//! to each departure alone (a sideslip, a roll rate, air coming up through
//! the disc) and still be wrong where they come together, because near
//! the retreating blade's stall they do not add. Holding the body at a
//! state taken from a flight, with one departure or a set of them put on
//! the trim and the rest left at trim, and letting the rotor settle there,
//! separates the two (docs/ROTOR_MAP_LOG.md, *Session 27*).

use crate::controls::Stick;
use crate::dynamics::{BodyMode, Outputs};
use crate::error::StepError;
use crate::instant::Accelerations;
use crate::model::Model;
use crate::state::{StateVector, QUAT, RATE, VEL};

/// A set of state slots taken from the flown state, the rest at trim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Part {
    pub name: &'static str,
    slots: &'static [usize],
    /// Whether `slots` are the departures left at trim, every other one
    /// taken, rather than the ones taken.
    all_but: bool,
}

const U: usize = VEL;
const V: usize = VEL + 1;
const W: usize = VEL + 2;
const P: usize = RATE;
const Q: usize = RATE + 1;
const R: usize = RATE + 2;
const ATTITUDE: [usize; 4] = [QUAT, QUAT + 1, QUAT + 2, QUAT + 3];
const ALL: [usize; 10] = [U, V, W, P, Q, R, QUAT, QUAT + 1, QUAT + 2, QUAT + 3];

/// The stick alone (no departure: what every other part includes when
/// the stick is off its trim), each departure alone, then the pairs with w
/// (the loading the stall follows), then all of them, then all but one
/// (where a pair agrees and all do not, which departure the difference
/// needs).
pub const PARTS: [Part; 20] = [
    part("stick", &[]),
    part("u", &[U]),
    part("v", &[V]),
    part("w", &[W]),
    part("p", &[P]),
    part("q", &[Q]),
    part("r", &[R]),
    part("attitude", &ATTITUDE),
    part("v+w", &[V, W]),
    part("p+w", &[P, W]),
    part("q+w", &[Q, W]),
    part("p+q", &[P, Q]),
    part("all", &ALL),
    all_but("all but u", &[U]),
    all_but("all but v", &[V]),
    all_but("all but w", &[W]),
    all_but("all but p", &[P]),
    all_but("all but q", &[Q]),
    all_but("all but r", &[R]),
    all_but("all but attitude", &ATTITUDE),
];

const fn part(name: &'static str, slots: &'static [usize]) -> Part {
    Part {
        name,
        slots,
        all_but: false,
    }
}

/// Every departure but `slots`.
const fn all_but(name: &'static str, slots: &'static [usize]) -> Part {
    Part {
        name,
        slots,
        all_but: true,
    }
}

impl Part {
    /// The trim's state with this part's slots taken from `flown`.
    pub fn applied(&self, trim: &StateVector, flown: &StateVector) -> StateVector {
        let mut s = *trim;
        for i in ALL {
            if self.slots.contains(&i) != self.all_but {
                s.x[i] = flown.x[i];
            }
        }
        s
    }
}

/// Why a settled answer could not be measured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettleError {
    #[error("the rotor diverged while it settled with the body held at `{0}`")]
    Diverged(&'static str),
}

/// The body accelerations of `model` held at its present state, stick `u`
/// (from trim) held: the rotor run `revs` revolutions, then the mean over
/// the next.
pub fn settled(
    model: &Model,
    u: &Stick,
    revs: usize,
    part: &'static str,
) -> Result<Accelerations, SettleError> {
    held_revolution_mean(model.clone(), u, revs, Outputs::accelerations)
        .map_err(|_| SettleError::Diverged(part))
}

/// `m` with its body held, then [`revolution_mean`].
fn held_revolution_mean<const N: usize>(
    mut m: Model,
    u: &Stick,
    revs: usize,
    of: impl Fn(&Outputs) -> [f64; N],
) -> Result<[f64; N], StepError> {
    m.set_body_mode(BodyMode::Held);
    revolution_mean(&mut m, u, revs, of)
}

/// What `of` reads from the outputs of `m`, stick `u` held, in whatever
/// body mode `m` is in: the rotor run `revs` revolutions, then the mean
/// over the next one (a held or clamped rotor's answer, free of its N/rev
/// part).
pub fn revolution_mean<const N: usize>(
    m: &mut Model,
    u: &Stick,
    revs: usize,
    of: impl Fn(&Outputs) -> [f64; N],
) -> Result<[f64; N], StepError> {
    let spr = m.params().steps_per_rev;
    let mut mean = [0.0; N];
    for n in 0..(revs + 1) * spr {
        if n >= revs * spr {
            let a = of(&m.outputs(u));
            for k in 0..N {
                mean[k] += a[k] / spr as f64;
            }
        }
        m.step(u)?;
    }
    Ok(mean)
}

/// What `of` reads from `trimmed` (not moved) held at state `s`, stick
/// `u` held, its rotor started at its quasi-static values (a surrogate's)
/// or from the trim's orbit (a blade-element rotor's), run `revs`
/// revolutions and averaged over the next.
pub fn held_mean<const N: usize>(
    trimmed: &Model,
    s: StateVector,
    u: &Stick,
    revs: usize,
    of: impl Fn(&Outputs) -> [f64; N],
) -> Result<[f64; N], StepError> {
    let mut m = trimmed.clone();
    m.set_state(s);
    m.settle_rotor();
    held_revolution_mean(m, u, revs, of)
}

/// The settled answers at a flown state, part by part.
#[derive(Debug, Clone, PartialEq)]
pub struct Increments {
    /// Settled at the trim itself, stick at trim.
    pub at_trim: Accelerations,
    /// Each of [`PARTS`], settled, less `at_trim`.
    pub parts: Vec<(&'static str, Accelerations)>,
    /// Each part's tip-path plane, settled: the longitudinal and lateral
    /// tilt (a1s, b1s, rad, shaft axes) its flapping goes to, in the order
    /// of `parts`.
    pub tip_path_plane: Vec<[f64; 2]>,
}

/// Each part's settled accelerations less the trim's, for `trimmed` (a
/// model placed at a trim, which is not moved) held at `flown`'s
/// departures with stick `u` (from trim). A surrogate's rotor states start
/// at their quasi-static values there (so a surrogate may be placed at
/// another rotor's trim state); a blade-element rotor starts from the
/// trim's orbit.
pub fn increments(
    trimmed: &Model,
    flown: &StateVector,
    u: &Stick,
    revs: usize,
) -> Result<Increments, SettleError> {
    // The six accelerations, then the tip-path plane's tilt.
    let read = |o: &Outputs| {
        let [a0, a1, a2, a3, a4, a5] = o.accelerations();
        [a0, a1, a2, a3, a4, a5, o.tpp[1], o.tpp[2]]
    };
    let held = |s: StateVector, u: &Stick, name: &'static str| {
        held_mean(trimmed, s, u, revs, read).map_err(|_| SettleError::Diverged(name))
    };
    let trim = held(*trimmed.state(), &Stick::default(), "trim")?;
    let at_trim: Accelerations = std::array::from_fn(|k| trim[k]);
    let mut parts = Vec::with_capacity(PARTS.len());
    let mut tip_path_plane = Vec::with_capacity(PARTS.len());
    for part in &PARTS {
        let a = held(part.applied(trimmed.state(), flown), u, part.name)?;
        parts.push((part.name, std::array::from_fn(|k| a[k] - at_trim[k])));
        tip_path_plane.push([a[6], a[7]]);
    }
    Ok(Increments {
        at_trim,
        parts,
        tip_path_plane,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_part_takes_only_its_slots() {
        let trim = StateVector::default();
        let mut flown = trim;
        for x in flown.x.iter_mut() {
            *x = 2.0;
        }
        let q_w = PARTS
            .iter()
            .find(|p| p.name == "q+w")
            .map(|p| p.applied(&trim, &flown));
        let s = q_w.expect("the q+w part");
        let set: Vec<usize> = (0..s.x.len()).filter(|&i| s.x[i] == 2.0).collect();
        assert_eq!(set, vec![W, Q]);
        let part = |name: &str| {
            let p = PARTS.iter().find(|p| p.name == name);
            p.map(|p| p.applied(&trim, &flown)).expect(name)
        };
        assert_eq!(part("all").x.iter().filter(|&&x| x == 2.0).count(), 10);
        // Each "all but" leaves exactly its own slots at trim.
        for (name, left) in [
            ("all but v", vec![V]),
            ("all but attitude", ATTITUDE.to_vec()),
        ] {
            let s = part(name);
            let at_trim: Vec<usize> = ALL.iter().copied().filter(|&i| s.x[i] != 2.0).collect();
            assert_eq!(at_trim, left, "{name}");
        }
    }
}
