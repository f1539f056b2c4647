//! `rotorlab rotor-map probe`: the map between its nodes. At the
//! blade-element trim of a given airspeed, solve the node the map would
//! have there and set every tabulated value beside the map's interpolated
//! one. Shows where the interpolation, not the nodes, is wrong.

use crate::commands::linearize::level_trim;
use crate::commands::rotor::{vehicle, RotorArgs};
use anyhow::{Context, Result};
use rotor_map::layout::{names, K, NQ, SENS};
use serde::Serialize;
use sim_core::trim::trimmed_model;
use sim_core::Stick;
use std::path::PathBuf;

/// The largest `--dw` taken: past it the query leaves the table's μz range.
const MAX_DW_FT_S: f64 = 50.0;

/// The table's axes, in its order.
const AXES: [&str; 4] = ["μ", "μz", "θ0", "B1s"];

#[derive(Debug, Clone, clap::Args)]
pub struct ProbeArgs {
    /// The map to probe.
    pub map: PathBuf,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Level-flight airspeed whose blade-element trim is probed (kt).
    #[arg(long, default_value_t = 115.0)]
    pub speed: f64,
    /// List only values whose error exceeds this share of the largest
    /// magnitude of the same quantity at the probe (%).
    #[arg(long, default_value_t = 5.0)]
    pub threshold_pct: f64,
    /// Also list the 16 corner values of the cell for this tabulated value
    /// (a name from the table, e.g. `d_moment_y_ftlb_d_q_w`): which corner
    /// a large interpolation error comes from.
    #[arg(long)]
    pub corners: Option<String>,
    /// Probe the trim displaced by this much normal velocity w (ft/s,
    /// body axes; positive down): the map against the solved rotor off the
    /// trim line, where a derivative such as M_w is read.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub dw: f64,
    /// And by these body rates p,q,r (deg/s): the map's whole answer (its
    /// sensitivities to the rates added) against the rotor solved at them.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true,
          default_values_t = [0.0, 0.0, 0.0])]
    pub rates: Vec<f64>,
}

/// The largest body rate `--rates` takes (deg/s): a manoeuvre's, past
/// which the solved rotor is a long way from any node.
const MAX_RATE_DEG_S: f64 = 60.0;

/// One quantity: the map's value beside the solved rotor's.
#[derive(Debug, Clone, Serialize)]
pub struct Compared {
    pub name: String,
    pub map: f64,
    pub blade_element: f64,
    /// |map − blade-element| over `scale` (see [`Compared::new`]), %.
    pub error_pct: f64,
}

impl Compared {
    /// `scale`: the value's own size in the whole answer; in the node
    /// comparison, the largest |value| of its family (the same sensitivity
    /// over all 13 quantities, or the quantities themselves).
    fn new(name: &str, map: f64, blade_element: f64, scale: f64) -> Compared {
        Compared {
            name: name.to_owned(),
            map,
            blade_element,
            error_pct: 100.0 * (map - blade_element).abs() / scale.max(1e-12),
        }
    }
}

/// One tabulated value at the query, with its cell's corners.
#[derive(Debug, Clone, Serialize)]
pub struct ProbeValue {
    #[serde(flatten)]
    pub value: Compared,
    /// Which axis the corners differ most along (μ, μz, θ0, B1s).
    pub steepest_axis: &'static str,
    /// The 16 corner values, corner c at node + (c >> d & 1) along axis d
    /// (μ, μz, θ0, B1s).
    pub corners: Vec<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ProbeReport {
    pub airspeed_kt: f64,
    /// The normal velocity added to the trim before probing (ft/s).
    pub dw_ft_s: f64,
    /// (μ, μz, θ0, B1s_w) of the trim on the map's axes.
    pub coordinates: [f64; 4],
    /// The trim's lateral cyclic A1s_w (rad, wind axes). The nodes, and
    /// so this probe's solved rotor, sit at A1s_w = 0; the map adds the
    /// rest by its sensitivity, which this probe does not judge
    /// (docs/ROTOR_MAP_LOG.md, *Session 33*); [`ProbeReport::whole`] does.
    pub lateral_cyclic_w: f64,
    /// The body rates added (rad/s), and the hub's in wind axes.
    pub rates: [f64; 3],
    pub rates_w: [f64; 3],
    /// The map's whole answer at the query (interpolated nodes plus their
    /// sensitivities to the lateral cyclic and the rates; unaccelerated,
    /// wind axes) against the rotor solved at the query's lateral cyclic
    /// and rates: what the flight reads, where `values` judges only the
    /// interpolation.
    pub whole: Vec<Compared>,
    /// Where in its cell the trim lies: per axis the low node's index and
    /// the fraction of the way to the next (0 on a node line).
    pub cell: [(usize, f64); 4],
    /// The cell's two nodes along each axis, on the unsheared axes (the
    /// trim line's shift taken off; rad for θ0 and B1s).
    pub cell_nodes: [[f64; 2]; 4],
    pub values: Vec<ProbeValue>,
}

pub fn run(a: &ProbeArgs) -> Result<ProbeReport> {
    if !a.dw.is_finite() || a.dw.abs() > MAX_DW_FT_S {
        anyhow::bail!(
            "--dw {} is not a displacement of the normal velocity within ±{MAX_DW_FT_S} ft/s",
            a.dw
        );
    }
    if a.rates.len() != 3
        || a.rates
            .iter()
            .any(|r| !r.is_finite() || r.abs() > MAX_RATE_DEG_S)
    {
        anyhow::bail!(
            "--rates {:?} is not three body rates p,q,r within ±{MAX_RATE_DEG_S} deg/s",
            a.rates
        );
    }
    if let Some(n) = &a.corners {
        if !names().contains(n) {
            anyhow::bail!(
                "--corners {n:?} is not a tabulated value; the names are those `rotor-map probe` lists (e.g. d_moment_y_ftlb_d_q_w)"
            );
        }
    }
    let be = vehicle(&a.config, &RotorArgs::default())?;
    let text =
        std::fs::read(&a.config).with_context(|| format!("cannot read {}", a.config.display()))?;
    let map = rotor_map::file::read(&a.map)?;
    map.check_config(&a.config, &rotor_map::file::sha256_hex(&text))?;
    // A probe about a trim that did not converge would compare the map at
    // a point no flight reaches: refused, with the trim's reason.
    let t = level_trim(&be, a.speed, be.initial.altitude)
        .with_context(|| format!("blade-element trim at {} kt", a.speed))?;
    let m = trimmed_model(&be, &t);
    let mut state = *m.state();
    state.x[sim_core::state::VEL + 2] += a.dw;
    let rates: [f64; 3] = std::array::from_fn(|i| a.rates[i].to_radians());
    for (i, r) in rates.iter().enumerate() {
        state.x[sim_core::state::RATE + i] += r;
    }
    let q = sim_core::surrogate::hub_query(m.params(), &state, &Stick::default());
    let wind = rotor_map::map::WindFrame::of(&q, map.header.tip_speed_ft_s);
    let x = wind.x;
    let interp = map.interpolate(x);
    let reference = rotor_map::build::reference(&be, x, rotor_map::build::Method::Shoot)?;
    let rates_w = wind.rates(q.rates);
    let solved =
        rotor_map::build::reference_at(&be, x, wind.a_w, rates_w, rotor_map::build::Method::Shoot)?;
    let answer = map.answer_values(&q);
    let names = names();
    let whole = (0..NQ)
        .map(|k| Compared::new(&names[k], answer[k], solved[k], solved[k].abs()))
        .collect();
    // Families: the averaged quantities, the N/rev block, each sensitivity.
    let family = |k: usize| {
        if k < SENS {
            0..SENS
        } else {
            let b = SENS + (k - SENS) / NQ * NQ;
            b..b + NQ
        }
    };
    let axes = &map.header.axes;
    let cells = axes.locate(x);
    let corners: Vec<[f64; K]> = (0..16)
        .map(|c| {
            let ix: [usize; 4] = std::array::from_fn(|d| cells[d].0 + (c >> d & 1));
            map.node(ix[0], ix[1], ix[2], ix[3])
        })
        .collect();
    let values = (0..K)
        .map(|k| {
            let scale = family(k).map(|j| reference[j].abs()).fold(0.0, f64::max);
            let at: Vec<f64> = corners.iter().map(|c| c[k]).collect();
            // Mean |difference| across the cell along each axis.
            let spread = |d: usize| {
                (0..16)
                    .filter(|c| c >> d & 1 == 0)
                    .map(|c| (at[c | 1 << d] - at[c]).abs())
                    .sum::<f64>()
            };
            let steepest = (0..4)
                .max_by(|&i, &j| spread(i).total_cmp(&spread(j)))
                .unwrap_or(0);
            ProbeValue {
                value: Compared::new(&names[k], interp[k], reference[k], scale),
                steepest_axis: AXES[steepest],
                corners: at,
            }
        })
        .collect();
    Ok(ProbeReport {
        airspeed_kt: a.speed,
        dw_ft_s: a.dw,
        coordinates: x,
        lateral_cyclic_w: wind.a_w,
        rates,
        rates_w: rates_w.to_array(),
        whole,
        cell: cells,
        cell_nodes: std::array::from_fn(|d| {
            let a = axes.all()[d];
            [a[cells[d].0], a[cells[d].0 + 1]]
        }),
        values,
    })
}

impl ProbeValue {
    /// Smallest and largest value at the 16 corners of the cell: a wide
    /// spread means the cell straddles a steep change (stall).
    pub fn corner_range(&self) -> (f64, f64) {
        self.corners
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            })
    }
}

impl ProbeReport {
    pub fn table(&self, threshold_pct: f64) -> String {
        let x = self.coordinates;
        let c = self.cell;
        let mut s = format!(
            "blade-element trim at {} kt{} sits at μ {:.4}, μz {:+.4}, θ0 {:.2}°, B1s_w {:+.2}°\nthe nodes, and the rotor solved to judge them, are at A1s_w 0 and no rates (the query's A1s_w {:+.2}° is in the whole answer below)\nin its cell (node + fraction to the next): μ {}+{:.3}, μz {}+{:.3}, θ0 {}+{:.3}, B1s {}+{:.3}\n{:<34} {:>12} {:>13} {:>7}  {:>25} steepest\n",
            self.airspeed_kt,
            if self.dw_ft_s == 0.0 {
                String::new()
            } else {
                format!(" with w {:+} ft/s", self.dw_ft_s)
            },
            x[0],
            x[1],
            x[2].to_degrees(),
            x[3].to_degrees(),
            self.lateral_cyclic_w.to_degrees(),
            c[0].0,
            c[0].1,
            c[1].0,
            c[1].1,
            c[2].0,
            c[2].1,
            c[3].0,
            c[3].1,
            "value",
            "map",
            "blade-element",
            "error %",
            "cell corners"
        );
        for v in self
            .values
            .iter()
            .filter(|v| v.value.error_pct > threshold_pct)
        {
            s += &format!(
                "{:<34} {:>12.4e} {:>13.4e} {:>7.1}  {:>11.4e} .. {:>11.4e} {}\n",
                v.value.name,
                v.value.map,
                v.value.blade_element,
                v.value.error_pct,
                v.corner_range().0,
                v.corner_range().1,
                v.steepest_axis
            );
        }
        let d = f64::to_degrees;
        let w = self.rates_w;
        s += &format!(
            "the whole answer at the query: A1s_w {:+.2}°, rates p_w q_w r {:+.2} {:+.2} {:+.2} deg/s (unaccelerated, wind axes)\n{:<34} {:>12} {:>13} {:>12} {:>7}\n",
            d(self.lateral_cyclic_w),
            d(w[0]),
            d(w[1]),
            d(w[2]),
            "value",
            "map",
            "blade-element",
            "difference",
            "error %"
        );
        for v in &self.whole {
            s += &format!(
                "{:<34} {:>12.4e} {:>13.4e} {:>+12.4e} {:>7.1}\n",
                v.name,
                v.map,
                v.blade_element,
                v.map - v.blade_element,
                v.error_pct
            );
        }
        s
    }

    /// The 16 corners of `name`'s cell, one line each, with where each
    /// corner lies; `None` for a name the map does not tabulate.
    pub fn corners(&self, name: &str) -> Option<String> {
        let v = self.values.iter().find(|v| v.value.name == name)?;
        let mut s = format!(
            "{name} at the cell's corners (map {:.4e}, blade-element {:.4e}); axes unsheared, θ0 and B1s in degrees:\n",
            v.value.map, v.value.blade_element
        );
        for (c, value) in v.corners.iter().enumerate() {
            let at: Vec<String> = (0..4)
                .map(|d| {
                    let x = self.cell_nodes[d][c >> d & 1];
                    let x = if d >= 2 { x.to_degrees() } else { x };
                    format!("{} {x:+.4}", AXES[d])
                })
                .collect();
            s += &format!("  {}: {value:.4e}\n", at.join(", "));
        }
        Some(s)
    }
}
