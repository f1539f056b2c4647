//! The blades' flapping in a manoeuvre, for a surrogate rotor: the
//! blade-element rotor's own linear flap dynamics, identified at level
//! trims along the advance ratio and, at each, with the rotor loaded and
//! unloaded by a change of the air's normal velocity (derivation in
//! docs/ROTOR_MAP.md, "Flap dynamics").
//!
//! A surrogate answers with the quasi-static hub loads: the blades' flapping
//! settled for the body's present motion. In a manoeuvre the flapping lags
//! behind, and in forward flight coning, longitudinal and lateral flapping
//! answer together (the μ terms of the flap equations), which no one-load
//! filter has. So the surrogate carries the flapping as state: the
//! tip-path plane x_f = (a0, a1s, b1s and their rates), with the dynamics
//! of the blade-element rotor's linear model about a point near the present
//! state (lag, differential flap and inflow quasi-static: the thesis's
//! 10-DOF model less β_d),
//!
//!   ẋ_b = A_bb x_b + A_bf x_f + B_b u,   ẋ_f = A_fb x_b + A_ff x_f + B_f u.
//!
//! The flapping settles at x_f* = −A_ff⁻¹ (A_fb x_b + B_f u), and the
//! surrogate's own quasi-static tip-path plane is that settled flapping,
//! nonlinear and from the same periodic solutions as its loads. So the
//! surrogate steps ẋ_f = A_ff (x_f − x_f*) and adds A_bf (x_f − x_f*) to the
//! body's accelerations: linearised about a trim that is the 10-DOF model,
//! and in any steady state the correction is zero (trims are untouched).
//!
//! The flap damping falls steeply as the retreating blade nears stall (at
//! 115 kt the slowest flap mode goes from −7.6 to −3.6 /s with 12 ft/s
//! more air up through the disc), so the points are a grid: a column of
//! loadings (μz off the trim's) at each trim's advance ratio, blended
//! bilinearly.

use crate::dynamics::{evaluate, Outputs};
use crate::linear::{linearize, qs_reduce, to_full, to_linear, LinearError};
use crate::off_table::OffTable;
use crate::params::Params;
use crate::state::VEL;
use crate::trim::{trimmed_model, TrimResult};
use crate::{BodyMode, Model, Stick};
use nalgebra::{DMatrix, Matrix3};
use serde::{Deserialize, Serialize};

/// Flap states carried: the tip-path plane a0, a1s, b1s (rad) and their
/// rates (rad/s).
pub const N_FLAP: usize = 6;
/// Body states of the linear model: u, v, w (ft/s), p, q, r (rad/s), φ, θ.
const N_BODY: usize = 8;

/// Linear coordinates kept: the body, then β0, β1c, β1s and their rates.
const KEEP: [usize; N_BODY + N_FLAP] = [0, 1, 2, 3, 4, 5, 6, 7, 10, 11, 12, 18, 19, 20];
/// Quasi-static: β_d and its rate, all lag coordinates, the inflow.
const ELIMINATE: [usize; 11] = [13, 21, 14, 15, 16, 17, 22, 23, 24, 25, 26];
/// Linear coordinates of the multiblade flapping β0, β1c, β1s.
const FLAP_ANGLES: [usize; 3] = [10, 11, 12];
/// Revolutions the held rotor settles for before a loaded point is taken.
const SETTLE_REVS: usize = 12;

/// The flap dynamics about one point: a level trim, or the rotor of that
/// trim settled with the body held at another normal velocity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlapPoint {
    /// In-plane advance ratio of the hub at the column's trim (every point
    /// of a column has its trim's).
    pub mu: f64,
    /// The hub's normal velocity ratio (air velocity along the shaft over
    /// the tip speed) at this point.
    pub mu_z: f64,
    /// μz less the column trim's: 0 at the trim.
    pub loading: f64,
    /// A_ff (1/s, 1/s²), in tip-path-plane coordinates.
    pub a_ff: [[f64; N_FLAP]; N_FLAP],
    /// Body accelerations u̇, v̇, ẇ (ft/s²), ṗ, q̇, ṙ (rad/s²), body axes,
    /// per tip-path-plane state.
    pub a_bf: [[f64; N_FLAP]; 6],
}

fn block<const R: usize, const C: usize>(m: &DMatrix<f64>, r0: usize, c0: usize) -> [[f64; C]; R] {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r0 + r, c0 + c)]))
}

/// The hub's (μ, μz) for the model's state, at the nominal tip speed.
fn advance_ratios(p: &Params, m: &Model) -> (f64, f64) {
    let q = crate::surrogate::hub_query(p, m.state(), &Stick::default());
    let tip = p.rotor.nominal_speed * p.rotor.radius;
    let v = q.hub_air_velocity;
    (crate::surrogate::advance_ratio(v, tip), v.z / tip)
}

/// ∂(a0, a1s, b1s)/∂(β0, β1c, β1s): how the tip-path plane (fitted to the
/// tips, [`crate::dynamics`]) moves with the multiblade flapping, averaged
/// over one revolution of the held orbit of `t`. About (R − e)/R on the
/// diagonal, turned by the blades' mean lag (the tips trail the hinges).
pub fn tpp_per_flap(p: &Params, t: &TrimResult) -> Result<Matrix3<f64>, LinearError> {
    let mut orbit = trimmed_model(p, t);
    orbit.set_body_mode(BodyMode::Held);
    let spr = p.steps_per_rev;
    let h = 1e-3;
    let mut t3 = Matrix3::zeros();
    let params = orbit.params().clone();
    for _ in 0..spr {
        let base = *orbit.state();
        let tpp = |x: &[f64; 27]| {
            let mut o = Outputs::default();
            let s = to_full(&base, x);
            evaluate(&params, &s, &Stick::default(), BodyMode::Held, Some(&mut o));
            o.tpp
        };
        let x0 = to_linear(&base);
        for (j, &c) in FLAP_ANGLES.iter().enumerate() {
            let (mut xp, mut xm) = (x0, x0);
            xp[c] += h;
            xm[c] -= h;
            let (tp, tm) = (tpp(&xp), tpp(&xm));
            for i in 0..3 {
                t3[(i, j)] += (tp[i] - tm[i]) / (2.0 * h * spr as f64);
            }
        }
        orbit
            .step(&Stick::default())
            .map_err(|_| LinearError::Diverged)?;
    }
    Ok(t3)
}

impl FlapPoint {
    /// Identify the flap dynamics of the blade-element vehicle `p` about
    /// `t` (a trim, or a held state in its place; 24-azimuth linearisation,
    /// reduced), in tip-path-plane coordinates, at (μ, μz, loading).
    fn identify_at(
        p: &Params,
        t: &TrimResult,
        (mu, mu_z, loading): (f64, f64, f64),
    ) -> Result<FlapPoint, LinearError> {
        let lin = linearize(p, t, 24)?;
        let (a, _) = qs_reduce(&lin.a, &lin.b, &KEEP, &ELIMINATE)?;
        // x_tpp = T x_β (angles and rates alike): A_ff T⁻¹ on both sides.
        let t3 = tpp_per_flap(p, t)?;
        let mut t6 = DMatrix::zeros(N_FLAP, N_FLAP);
        t6.view_mut((0, 0), (3, 3)).copy_from(&t3);
        t6.view_mut((3, 3), (3, 3)).copy_from(&t3);
        let t_inv = t6
            .clone()
            .try_inverse()
            .ok_or(LinearError::SingularTipPath)?;
        let n = N_BODY;
        let a_ff = &t6 * a.view((n, n), (N_FLAP, N_FLAP)) * &t_inv;
        let a_bf = a.view((0, n), (6, N_FLAP)) * &t_inv;
        Ok(FlapPoint {
            mu,
            mu_z,
            loading,
            a_ff: block(&a_ff, 0, 0),
            a_bf: block(&a_bf, 0, 0),
        })
    }

    /// The column of points at the trim `t` of the blade-element vehicle
    /// `p`: the trim itself, and its rotor settled (body held) with the
    /// body's normal velocity w changed by each of `offsets` (ft/s;
    /// positive sends more air up through the disc and loads it). A loaded
    /// point whose rotor does not settle or whose identification fails is
    /// left out; the trim's failure is the column's. Ordered by loading.
    pub fn column(
        p: &Params,
        t: &TrimResult,
        offsets: &[f64],
    ) -> Result<Vec<FlapPoint>, LinearError> {
        let (mu, mu_z0) = advance_ratios(p, &trimmed_model(p, t));
        let mut points = vec![Self::identify_at(p, t, (mu, mu_z0, 0.0))?];
        for &dw in offsets.iter().filter(|&&dw| dw != 0.0) {
            let mut m = trimmed_model(p, t);
            let mut s = *m.state();
            s.x[VEL + 2] += dw;
            m.set_state(s);
            m.set_body_mode(BodyMode::Held);
            let settled =
                (0..SETTLE_REVS * p.steps_per_rev).all(|_| m.step(&Stick::default()).is_ok());
            if !settled {
                continue;
            }
            let (_, mu_z) = advance_ratios(p, &m);
            let mut held = t.clone();
            held.state = *m.state();
            if let Ok(pt) = Self::identify_at(p, &held, (mu, mu_z, mu_z - mu_z0)) {
                points.push(pt);
            }
        }
        points.sort_by(|a, b| a.loading.total_cmp(&b.loading));
        Ok(points)
    }

    /// Every number it holds.
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        [self.mu, self.mu_z, self.loading]
            .into_iter()
            .chain(self.a_ff.iter().flatten().copied())
            .chain(self.a_bf.iter().flatten().copied())
    }
}

/// The settled flapping x_f* for a quasi-static tip-path plane (a0, a1s,
/// b1s): the plane itself, at rest.
pub fn settled(tpp: [f64; 3]) -> [f64; N_FLAP] {
    [tpp[0], tpp[1], tpp[2], 0.0, 0.0, 0.0]
}

/// Why a flap-dynamics table is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlapTableError {
    #[error("point {0} holds a non-finite value")]
    NonFinite(usize),
    #[error("point {0} is at a smaller advance ratio than the one before")]
    NotAscending(usize),
    #[error("point {0} is not at a larger loading than the one before it in its column")]
    LoadingNotAscending(usize),
    #[error("point {0} does not share its column's trim (μz less loading differs)")]
    ColumnTrim(usize),
}

/// The flap dynamics on a grid: columns of loadings at the trims' advance
/// ratios, ordered by μ, then by loading. The points are fixed once made
/// (a changed table is a new one), so where each column starts is found
/// once, on the first lookup, not at every step.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct FlapDynamics {
    points: Vec<FlapPoint>,
    #[serde(skip)]
    starts: std::sync::OnceLock<Vec<usize>>,
}

impl PartialEq for FlapDynamics {
    fn eq(&self, other: &Self) -> bool {
        self.points == other.points
    }
}

/// What the flapping does at one instant: its state's derivative and the
/// body accelerations it adds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlapAnswer {
    pub rate: [f64; N_FLAP],
    /// u̇, v̇, ẇ (ft/s², body axes), ṗ, q̇, ṙ (rad/s², body axes).
    pub acceleration: [f64; 6],
}

/// Up to four points and their weights (summing to 1).
type Blend<'a> = [(&'a FlapPoint, f64); 4];

/// Names of the axes of [`FlapDynamics::beyond`], in its bit order.
pub const FLAP_AXES: [&str; 2] = ["flap-dynamics μ", "flap-dynamics loading μz − μz_trim"];

/// Where a query falls among the columns (see [`FlapDynamics::place`]).
struct Place<'a> {
    lo: &'a [FlapPoint],
    hi: &'a [FlapPoint],
    /// Weight of `hi`.
    w: f64,
    loading: f64,
    mu_below: bool,
    mu_above: bool,
}

impl FlapDynamics {
    pub fn new(points: Vec<FlapPoint>) -> FlapDynamics {
        FlapDynamics {
            points,
            starts: std::sync::OnceLock::new(),
        }
    }

    pub fn points(&self) -> &[FlapPoint] {
        &self.points
    }

    /// Check a table read from outside: finite values, ascending μ, and
    /// within a column ascending loading about one trim.
    pub fn validate(&self) -> Result<(), FlapTableError> {
        for (i, p) in self.points.iter().enumerate() {
            if !p.values().all(f64::is_finite) {
                return Err(FlapTableError::NonFinite(i));
            }
            let Some(prev) = i.checked_sub(1).map(|k| &self.points[k]) else {
                continue;
            };
            if p.mu < prev.mu {
                return Err(FlapTableError::NotAscending(i));
            }
            if p.mu == prev.mu {
                if p.loading <= prev.loading {
                    return Err(FlapTableError::LoadingNotAscending(i));
                }
                let trim = |q: &FlapPoint| q.mu_z - q.loading;
                if (trim(p) - trim(prev)).abs() > 1e-9 {
                    return Err(FlapTableError::ColumnTrim(i));
                }
            }
        }
        Ok(())
    }

    /// How many level trims the points are about (one a column).
    pub fn trims(&self) -> usize {
        self.points.iter().filter(|p| p.loading == 0.0).count()
    }

    /// Where each column starts, and the end.
    fn starts(&self) -> &[usize] {
        self.starts.get_or_init(|| {
            let pts = &self.points;
            (0..pts.len())
                .filter(|&i| i == 0 || pts[i].mu != pts[i - 1].mu)
                .chain(std::iter::once(pts.len()))
                .collect()
        })
    }

    /// The two columns about `mu`, the weight of the second, and the
    /// loading μz − μz_trim(μ), μz_trim interpolated between the columns'
    /// trims. Held beyond the ends of μ; `None` for an empty table.
    fn place(&self, mu: f64, mu_z: f64) -> Option<Place<'_>> {
        let pts = &self.points;
        let starts = self.starts();
        let n = starts.len().checked_sub(1).filter(|&n| n > 0)?;
        let column = |c: usize| &pts[starts[c]..starts[c + 1]];
        let k = starts[..n].partition_point(|&s| pts[s].mu <= mu);
        let (lo, hi, w) = if k == 0 {
            (column(0), column(0), 0.0)
        } else if k == n {
            (column(n - 1), column(n - 1), 0.0)
        } else {
            let (a, b) = (column(k - 1), column(k));
            (a, b, (mu - a[0].mu) / (b[0].mu - a[0].mu))
        };
        let trim = |c: &[FlapPoint]| c[0].mu_z - c[0].loading;
        let loading = mu_z - (trim(lo) + (trim(hi) - trim(lo)) * w);
        Some(Place {
            lo,
            hi,
            w,
            loading,
            mu_below: k == 0,
            mu_above: k == n && mu > pts[starts[n - 1]].mu,
        })
    }

    /// The points about (`mu`, `mu_z`) and their weights: linear in μ
    /// between the two columns about it, and in each column linear in the
    /// loading μz − μz_trim(μ). Held beyond every end; `None` for an empty
    /// table.
    fn blend(&self, mu: f64, mu_z: f64) -> Option<Blend<'_>> {
        let Place {
            lo, hi, w, loading, ..
        } = self.place(mu, mu_z)?;
        let (a0, a1, wa) = along(lo, loading)?;
        let (b0, b1, wb) = along(hi, loading)?;
        Some([
            (a0, (1.0 - w) * (1.0 - wa)),
            (a1, (1.0 - w) * wa),
            (b0, w * (1.0 - wb)),
            (b1, w * wb),
        ])
    }

    /// Where (`mu`, `mu_z`) lies beyond the points, so that
    /// [`FlapDynamics::answer`] holds an edge's dynamics: bit 0 for μ past
    /// the first or last trim, bit 1 for a loading past the ends of a
    /// column it reads ([`FLAP_AXES`] names them). Inside for an empty
    /// table, which answers nothing anyway.
    pub fn beyond(&self, mu: f64, mu_z: f64) -> OffTable {
        let Some(at) = self.place(mu, mu_z) else {
            return OffTable::INSIDE;
        };
        let mut o = OffTable::INSIDE;
        o.below |= u8::from(at.mu_below);
        o.above |= u8::from(at.mu_above);
        let read = [Some(at.lo), (at.w != 0.0).then_some(at.hi)];
        for column in read.into_iter().flatten() {
            let (Some(first), Some(last)) = (column.first(), column.last()) else {
                continue;
            };
            o.below |= u8::from(at.loading < first.loading) << 1;
            o.above |= u8::from(at.loading > last.loading) << 1;
        }
        o
    }

    /// The flapping `x_f` away from its settled value `settled` at
    /// (`mu`, `mu_z`): how it moves and what it adds to the body's
    /// accelerations (nothing for an empty table).
    pub fn answer(
        &self,
        (mu, mu_z): (f64, f64),
        settled: &[f64; N_FLAP],
        x_f: &[f64],
    ) -> FlapAnswer {
        let mut out = FlapAnswer {
            rate: [0.0; N_FLAP],
            acceleration: [0.0; 6],
        };
        let Some(blend) = self.blend(mu, mu_z) else {
            return out;
        };
        let e: [f64; N_FLAP] = std::array::from_fn(|i| x_f[i] - settled[i]);
        for (p, w) in blend.iter().filter(|(_, w)| *w != 0.0) {
            for (r, row) in out.rate.iter_mut().zip(&p.a_ff) {
                *r += w * dot(row, &e);
            }
            for (a, row) in out.acceleration.iter_mut().zip(&p.a_bf) {
                *a += w * dot(row, &e);
            }
        }
        out
    }
}

fn dot(a: &[f64; N_FLAP], b: &[f64; N_FLAP]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The two points of `column` about `loading` and the weight of the second
/// (held at the ends).
fn along(column: &[FlapPoint], loading: f64) -> Option<(&FlapPoint, &FlapPoint, f64)> {
    let first = column.first()?;
    let last = column.last()?;
    if loading <= first.loading || column.len() == 1 {
        return Some((first, first, 0.0));
    }
    if loading >= last.loading {
        return Some((last, last, 0.0));
    }
    let k = column
        .partition_point(|p| p.loading <= loading)
        .clamp(1, column.len() - 1);
    let (a, b) = (&column[k - 1], &column[k]);
    Some((a, b, (loading - a.loading) / (b.loading - a.loading)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point whose flapping decays at `decay` in every state and adds 3
    /// ft/s² of ẇ per unit of coning away from its settled value.
    fn point(mu: f64, loading: f64, decay: f64) -> FlapPoint {
        let mut a_ff = [[0.0; N_FLAP]; N_FLAP];
        for (i, row) in a_ff.iter_mut().enumerate() {
            row[i] = -decay;
        }
        let mut a_bf = [[0.0; N_FLAP]; 6];
        a_bf[2][0] = 3.0;
        FlapPoint {
            mu,
            mu_z: -0.05 + loading,
            loading,
            a_ff,
            a_bf,
        }
    }

    fn points() -> Vec<FlapPoint> {
        vec![
            point(0.0, 0.0, 10.0),
            point(0.0, 0.02, 4.0),
            point(0.2, -0.01, 12.0),
            point(0.2, 0.0, 8.0),
            point(0.2, 0.02, 4.0),
        ]
    }

    fn grid() -> FlapDynamics {
        FlapDynamics::new(points())
    }

    /// Decay of the coning at (μ, μz), one unit away from its settled value.
    fn decay(t: &FlapDynamics, mu: f64, mu_z: f64) -> f64 {
        let x_f = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        -t.answer((mu, mu_z), &[0.0; N_FLAP], &x_f).rate[0]
    }

    /// On its settled value the flapping neither moves nor adds anything:
    /// a steady state (a trim) is the quasi-static model's.
    #[test]
    fn settled_flapping_adds_nothing() {
        let t = grid();
        let x = settled([0.05, -0.01, 0.02]);
        let a = t.answer((0.07, -0.04), &x, &x);
        assert_eq!(a.rate, [0.0; N_FLAP]);
        assert_eq!(a.acceleration, [0.0; 6]);
        assert_eq!(x[3..], [0.0; 3]);
    }

    /// Between two trims the dynamics are interpolated linearly in μ, and
    /// held beyond the ends.
    #[test]
    fn interpolated_between_trims_and_held_beyond() {
        let t = grid();
        assert!((decay(&t, 0.1, -0.05) - 9.0).abs() < 1e-12);
        assert!((decay(&t, 0.5, -0.05) - 8.0).abs() < 1e-12);
        assert!((decay(&t, -0.1, -0.05) - 10.0).abs() < 1e-12);
        let x_f = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let a = t.answer((0.1, -0.05), &[0.0; N_FLAP], &x_f);
        assert_eq!(a.acceleration[2], 3.0);
        assert!(t.validate().is_ok());
        let bad = FlapDynamics::new(vec![point(0.2, 0.0, 10.0), point(0.1, 0.0, 10.0)]);
        assert_eq!(bad.validate(), Err(FlapTableError::NotAscending(1)));
    }

    /// In a column the dynamics follow the loading: a loaded disc's slower
    /// flapping is blended in by μz off the trim, and held past the
    /// column's ends.
    #[test]
    fn loading_blends_within_the_column() {
        let t = grid();
        assert!((decay(&t, 0.2, -0.05) - 8.0).abs() < 1e-12);
        assert!((decay(&t, 0.2, -0.04) - 6.0).abs() < 1e-12);
        assert!((decay(&t, 0.2, -0.03) - 4.0).abs() < 1e-12);
        assert!((decay(&t, 0.2, 0.5) - 4.0).abs() < 1e-12);
        assert!((decay(&t, 0.2, -0.055) - 10.0).abs() < 1e-12);
        assert!((decay(&t, 0.2, -0.5) - 12.0).abs() < 1e-12);
        // Halfway in μ and in loading: (10 + 4)/2 and (8 + 4)/2, averaged.
        assert!((decay(&t, 0.1, -0.04) - 6.5).abs() < 1e-12);
        let mut bad = points();
        bad[4].loading = -0.5;
        let bad = FlapDynamics::new(bad);
        assert_eq!(bad.validate(), Err(FlapTableError::LoadingNotAscending(4)));
        let mut bad = points();
        bad[4].mu_z += 0.01;
        let bad = FlapDynamics::new(bad);
        assert_eq!(bad.validate(), Err(FlapTableError::ColumnTrim(4)));
    }

    /// Where the dynamics are held at an edge, `beyond` says so, and
    /// nowhere else: μ past the last trim, a loading past a column's ends
    /// (either column read, so the loading range narrows to the
    /// narrower column's where one is).
    #[test]
    fn beyond_names_where_the_dynamics_are_held() {
        let t = grid();
        let at = |mu: f64, mu_z: f64| {
            let o = t.beyond(mu, mu_z);
            (o.below, o.above)
        };
        // Inside: on the trims, within both columns, and on an end.
        assert_eq!(at(0.0, -0.05), (0, 0));
        assert_eq!(at(0.2, -0.06), (0, 0));
        assert_eq!(at(0.2, -0.031), (0, 0));
        assert_eq!(at(0.1, -0.04), (0, 0));
        // μ past the last trim, where the answer is the last column's.
        assert_eq!(at(0.25, -0.05), (0, 0b01));
        assert_eq!(decay(&t, 0.25, -0.05), decay(&t, 0.2, -0.05));
        // A loading past the column's ends, held there.
        assert_eq!(at(0.2, -0.07), (0b10, 0));
        assert_eq!(at(0.2, -0.02), (0, 0b10));
        assert_eq!(at(0.3, 0.5), (0, 0b11));
        // Halfway in μ the hover column (loading 0 to 0.02) is read too:
        // a loading of −0.005 is below it, though inside the other.
        assert_eq!(at(0.1, -0.055), (0b10, 0));
        assert_eq!(at(0.0, -0.055), (0b10, 0));
        assert_eq!(
            FlapDynamics::new(Vec::new()).beyond(0.3, 0.5),
            OffTable::INSIDE
        );
    }
}
