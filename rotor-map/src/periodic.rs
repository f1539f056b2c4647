//! The held rotor's periodic answer, found by shooting over one blade
//! passage instead of waiting for it.
//!
//! Why: a map value is the mean of a periodic rotor solution, and a
//! sensitivity the difference of two. A settle that marches in time keeps
//! the transient of the rotor's slowest modes: PSH's regressing lag mode
//! decays at 0.36 /s (ten revolutions to 1/e), its collective lag mode in
//! about four. The old settle (two revolutions, the collective lag kicked to its
//! equilibrium once a revolution) left ∂M_z/∂p 45 % and ∂M_z/∂A1s 36 % off
//! (docs/ROTOR_MAP.md, *Periodic solutions by shooting*).
//!
//! With the hub held and N identical, equally spaced blades, the rotor's
//! answer repeats every blade passage T/N with the blades relabelled: after
//! a passage, blade k stands where blade k+1 stood. The periodic state is
//! the fixed point z = G(z) of that passage map over the rotor's states
//! (each blade's flap, lag and their rates, and the inflow states). Newton's
//! method finds it: z ← z − (∂G/∂z − I)⁻¹ (G(z) − z), with ∂G/∂z taken once
//! by finite differences at a node and reused (a chord method) for the
//! node's nearby sensitivity solves.

use nalgebra::{DMatrix, DVector};
use sim_core::inflow::MAX_INFLOW_STATES;
use sim_core::state::{blade, StateVector, INFLOW, PER_BLADE};
use sim_core::{Model, Stick};

/// Largest scaled change over a passage (rad; rates over Ω) that counts as
/// periodic. 10⁻⁹ rather than 10⁻¹⁰ (session 13) saves about one passage in
/// some solves, 6–11 % of a build, and leaves the shot values as close to a
/// 300-revolution march as before (0.0057 %, `tests/periodic.rs`); 10⁻⁸
/// saved 10 % but put a near-zero sensitivity 0.35 % off.
pub const TOLERANCE: f64 = 1e-9;
/// Newton iterations before giving up on a solve.
pub const MAX_ITERATIONS: usize = 8;

/// The passage map of one rotor: how many steps it takes and how the blades
/// relabel.
#[derive(Debug, Clone, Copy)]
pub struct Passage {
    blades: usize,
    steps: usize,
    /// Blade k's state after the passage belongs to blade k + shift.
    shift: usize,
    omega: f64,
}

/// (∂G/∂z − I)⁻¹ over the states a passage moves: the first Newton
/// operator of every solve near the point it was taken at.
pub struct Linearised {
    inverse: DMatrix<f64>,
    active: Vec<usize>,
}

/// The mean over a passage of whatever a step's sample returns.
pub type Sampler<'a, const K: usize> = &'a dyn Fn(&Model) -> [f64; K];

impl Passage {
    /// The passage of model `m`'s rotor: one blade passage if a revolution
    /// holds a whole number of steps per blade, otherwise a revolution.
    pub fn of(m: &Model) -> Passage {
        let p = m.params();
        let (blades, spr) = (p.rotor.blades, p.steps_per_rev);
        let (steps, shift) = if spr.is_multiple_of(blades) {
            (spr / blades, 1)
        } else {
            (spr, 0)
        };
        Passage {
            blades,
            steps,
            shift,
            omega: p.rotor.nominal_speed,
        }
    }

    /// Steps in one passage.
    pub fn steps(&self) -> usize {
        self.steps
    }

    fn len(&self) -> usize {
        PER_BLADE * self.blades + MAX_INFLOW_STATES
    }

    /// The rotor states of `s`, blade by blade, then the inflow.
    pub fn pack(&self, s: &StateVector) -> Vec<f64> {
        let mut z = Vec::with_capacity(self.len());
        for i in 0..self.blades {
            z.extend((0..PER_BLADE).map(|k| s.x[blade(i, k)]));
        }
        z.extend_from_slice(&s.x[INFLOW..INFLOW + MAX_INFLOW_STATES]);
        z
    }

    /// The rotor states of `s` relabelled after one passage.
    fn pack_after(&self, s: &StateVector) -> Vec<f64> {
        let mut z = vec![0.0; self.len()];
        for i in 0..self.blades {
            let to = (i + self.shift) % self.blades;
            for k in 0..PER_BLADE {
                z[PER_BLADE * to + k] = s.x[blade(i, k)];
            }
        }
        let n = PER_BLADE * self.blades;
        z[n..].copy_from_slice(&s.x[INFLOW..INFLOW + MAX_INFLOW_STATES]);
        z
    }

    fn unpack(&self, s: &mut StateVector, z: &[f64]) {
        for i in 0..self.blades {
            for k in 0..PER_BLADE {
                s.x[blade(i, k)] = z[PER_BLADE * i + k];
            }
        }
        let n = PER_BLADE * self.blades;
        s.x[INFLOW..INFLOW + MAX_INFLOW_STATES].copy_from_slice(&z[n..]);
    }

    /// Scale of state `j` in the convergence test: rates count per Ω.
    fn scale(&self, j: usize) -> f64 {
        let n = PER_BLADE * self.blades;
        if j < n && j % PER_BLADE >= 2 {
            1.0 / self.omega
        } else {
            1.0
        }
    }

    /// G(z): from `start` with rotor states `z`, one passage; the mean of
    /// `sample` over its steps is added to `mean`.
    fn run<const K: usize>(
        &self,
        m: &mut Model,
        start: &StateVector,
        z: &[f64],
        sample: Sampler<K>,
        mean: &mut [f64; K],
    ) -> Result<Vec<f64>, String> {
        let mut s = *start;
        self.unpack(&mut s, z);
        m.set_state(s);
        let u = Stick::default();
        *mean = [0.0; K];
        for _ in 0..self.steps {
            m.step(&u).map_err(|e| e.to_string())?;
            let v = sample(m);
            for k in 0..K {
                mean[k] += v[k] / self.steps as f64;
            }
        }
        Ok(self.pack_after(m.state()))
    }

    /// ∂G/∂z − I at the rotor state of `start`, by forward differences,
    /// over the states a passage moves (an unused inflow slot stays put).
    pub fn linearise(&self, m: &mut Model, start: &StateVector) -> Result<Linearised, String> {
        let none: Sampler<0> = &|_| [];
        let z0 = self.pack(start);
        let g0 = self.run(m, start, &z0, none, &mut [])?;
        let n = z0.len();
        let mut cols = Vec::with_capacity(n);
        for j in 0..n {
            let h = 1e-6 / self.scale(j);
            let mut z = z0.clone();
            z[j] += h;
            let g = self.run(m, start, &z, none, &mut [])?;
            let col: Vec<f64> = (0..n)
                .map(|i| (g[i] - g0[i]) / h - if i == j { 1.0 } else { 0.0 })
                .collect();
            cols.push(col);
        }
        let active: Vec<usize> = (0..n)
            .filter(|&j| cols[j].iter().any(|c| c.abs() > 1e-9))
            .collect();
        let a = DMatrix::from_fn(active.len(), active.len(), |r, c| {
            cols[active[c]][active[r]]
        });
        let inverse = a
            .try_inverse()
            .ok_or("the passage map's linearisation is singular")?;
        Ok(Linearised { inverse, active })
    }

    /// The periodic solution from `start`, its rotor states `guess` (or
    /// `start`'s own): the passage mean of `sample` on it and the periodic
    /// state at `start`'s azimuth, or why it did not converge. `sample` is
    /// only taken on passages predicted to be the last.
    ///
    /// Newton's steps start from `lin` and are corrected by Broyden's
    /// update as the solve goes (the blade-element rotor is not linear near
    /// stall); a step that does not shrink the change is halved.
    pub fn solve<const K: usize>(
        &self,
        m: &mut Model,
        start: &StateVector,
        guess: Option<&[f64]>,
        lin: &Linearised,
        sample: Sampler<K>,
    ) -> Result<([f64; K], StateVector), String> {
        let none: Sampler<K> = &|_| [0.0; K];
        let n = lin.active.len();
        let mut z = guess.map_or_else(|| self.pack(start), <[f64]>::to_vec);
        let mut h = lin.inverse.clone();
        let mut mean = [0.0; K];
        // The last accepted point's change and the step taken from it.
        let mut last: Option<(DVector<f64>, f64)> = None;
        let mut step = DVector::zeros(n);
        // Each iteration shrinks the change by about this (measured 0.01–0.05).
        let mut ratio = 0.1;
        let mut halvings = 0;
        for _ in 0..MAX_ITERATIONS {
            let predicted = last.as_ref().map_or(f64::INFINITY, |l| l.1 * ratio);
            let sampled = predicted < TOLERANCE;
            let g = self.run(m, start, &z, if sampled { sample } else { none }, &mut mean)?;
            let f = DVector::from_iterator(n, lin.active.iter().map(|&j| g[j] - z[j]));
            let size = lin
                .active
                .iter()
                .zip(f.iter())
                .map(|(&j, d)| (d * self.scale(j)).abs())
                .fold(0.0, f64::max);
            if !size.is_finite() {
                return Err("the periodic solution diverged".into());
            }
            if size < TOLERANCE {
                if !sampled {
                    self.run(m, start, &z, sample, &mut mean)?;
                }
                let mut s = *start;
                self.unpack(&mut s, &z);
                return Ok((mean, s));
            }
            if let Some((f_last, size_last)) = &last {
                if !(size < 0.9 * size_last) {
                    // Back along the step, at most three times.
                    if halvings == 3 {
                        return Err(format!(
                            "the periodic solution did not converge (change over a passage {size:.1e})"
                        ));
                    }
                    halvings += 1;
                    step *= 0.5;
                    for (&j, d) in lin.active.iter().zip(step.iter()) {
                        z[j] -= d;
                    }
                    continue;
                }
                // Broyden's ("good") update of the inverse along the step.
                let df = &f - f_last;
                let hdf = &h * &df;
                let denom = step.dot(&hdf);
                if denom.abs() > 1e-300 {
                    let u = (&step - &hdf) / denom;
                    let sth = step.transpose() * &h;
                    h += u * sth;
                }
                ratio = size / size_last;
            }
            halvings = 0;
            step = -(&h * &f);
            for (&j, d) in lin.active.iter().zip(step.iter()) {
                z[j] += d;
            }
            last = Some((f, size));
        }
        Err(format!(
            "the periodic solution did not converge in {MAX_ITERATIONS} iterations (change over a passage {:.1e})",
            last.map_or(f64::NAN, |l| l.1)
        ))
    }
}
