//! The vehicle's level-flight trim line on the map's coordinates, which
//! the grid is sheared along ([`crate::grid::Axes::sheared`]), and the
//! blade-element rotor's flap dynamics identified about the trims on it
//! (docs/ROTOR_MAP.md, *Table axes*, *Flap dynamics*). The build takes
//! both before its first node.

use crate::grid::{Axes, Resolution};
use crate::map::WindFrame;
use sim_core::flap_dynamics::{FlapDynamics, FlapPoint};
use sim_core::trim::{trimmed_model, TrimResult};
use sim_core::{Params, Stick};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Changes of the body's normal velocity (ft/s, positive loading the disc)
/// at which the blade-element rotor's flap dynamics are identified about
/// each level trim, besides the trim itself. The lateral step and pedal
/// doublet at 115 kt reach +12 and +21 ft/s off the trim; the flap damping
/// halves by +10.
pub const FLAP_LOADINGS_FT_S: [f64; 8] = [-8.0, -4.0, 4.0, 8.0, 12.0, 16.0, 20.0, 24.0];

/// The vehicle's level-flight trim line on the map's coordinates (μ, μz,
/// θ0, B1s_w), from the blade-element trims at the airspeeds of the μ
/// nodes, each continued from the last, up to the first node that does
/// not trim; the fastest level trim short of that node ends it. The grid
/// is sheared along it ([`Axes::sheared`]). With
/// it, the blade-element rotor's flap dynamics about each of those trims
/// and at [`FLAP_LOADINGS_FT_S`] off them, on `threads` threads (a trim
/// whose linearisation fails is left out of them).
pub fn trim_line(p: &Params, r: &Resolution, threads: usize) -> (Vec<[f64; 4]>, FlapDynamics) {
    use sim_core::trim::{trim, TrimCondition, TrimOptions, KT_TO_FPS};
    let tip = p.rotor.nominal_speed * p.rotor.radius;
    let opts = TrimOptions::default();
    let mut prev = None;
    let mut line: Vec<[f64; 4]> = Vec::new();
    let mut trims = Vec::new();
    let level = |kt: f64, prev: Option<&TrimResult>| {
        trim(
            p,
            &TrimCondition::level(kt, p.initial.altitude),
            prev,
            &opts,
        )
        .ok()
        .filter(|t| t.converged)
    };
    let mut last_kt = 0.0;
    let mut beyond = None;
    for mu in Axes::for_vehicle(p, r).mu {
        let kt = mu * tip / KT_TO_FPS;
        let Some(t) = level(kt, prev.as_ref()) else {
            beyond = Some(kt);
            break;
        };
        push_trim(p, tip, &t, &mut line, &mut trims);
        last_kt = kt;
        prev = Some(t);
    }
    // Between the last node that trims and the first that does not, the
    // fastest level trim (in FASTEST_TRIM_STEP_KT steps): without it the
    // shear is held from the last trim on, and the cells up to the vehicle's
    // top speed straddle the stall the shear is there to follow.
    if let Some(end) = beyond {
        let mut fastest = None;
        let mut kt = last_kt + FASTEST_TRIM_STEP_KT;
        while kt < end {
            let Some(t) = level(kt, prev.as_ref()) else {
                break;
            };
            prev = Some(t.clone());
            fastest = Some(t);
            kt += FASTEST_TRIM_STEP_KT;
        }
        if let Some(t) = fastest {
            push_trim(p, tip, &t, &mut line, &mut trims);
        }
    }
    let next = AtomicUsize::new(0);
    let columns: Mutex<Vec<Vec<FlapPoint>>> = Mutex::new(vec![Vec::new(); trims.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(t) = trims.get(i) else {
                    return;
                };
                if let (Ok(c), Ok(mut all)) =
                    (FlapPoint::column(p, t, &FLAP_LOADINGS_FT_S), columns.lock())
                {
                    all[i] = c;
                }
            });
        }
    });
    let points = columns.into_inner().unwrap_or_default().concat();
    (line, FlapDynamics::new(points))
}

/// Speed step (kt) of the search for the fastest level trim past the last
/// μ node that trims ([`trim_line`]).
pub const FASTEST_TRIM_STEP_KT: f64 = 2.5;

/// Add trim `t` to the trim line (on the map's coordinates) and to the
/// trims the flap dynamics are identified about, if it lies past the
/// line's end in μ.
fn push_trim(
    p: &Params,
    tip: f64,
    t: &TrimResult,
    line: &mut Vec<[f64; 4]>,
    trims: &mut Vec<TrimResult>,
) {
    let m = trimmed_model(p, t);
    let q = sim_core::surrogate::hub_query(m.params(), m.state(), &Stick::default());
    let x = WindFrame::of(&q, tip).x;
    if line.last().is_none_or(|l| x[0] > l[0]) {
        line.push(x);
        trims.push(t.clone());
    }
}
