//! `rotorlab trim`: a trim sweep across airspeeds, written as JSON (and
//! optionally CSV), with the thesis's diagonal trim matrix at each point.

use anyhow::{bail, Context, Result};
use serde::Serialize;
use sim_core::trim::{trim, TrimCondition, TrimOptions, TrimResult, RESIDUALS, UNKNOWNS};
use sim_core::{Model, Params, Stick};
use std::path::PathBuf;

#[derive(Debug, Clone, clap::Args)]
pub struct TrimArgs {
    #[command(flatten)]
    pub rotor: crate::commands::rotor::RotorArgs,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    /// Equivalent airspeeds (kt): a list `0,60,115` or a range `a:b:step`.
    #[arg(long, default_value = "0:140:5")]
    pub speeds: String,
    /// Rate of climb (ft/min); negative descends.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub climb_fpm: f64,
    /// Pressure altitude (ft); default: the config's initial altitude.
    #[arg(long)]
    pub altitude_ft: Option<f64>,
    /// Horizontal flight-path angle relative to the nose (deg, + right).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub track_deg: f64,
    /// Write the sweep here (JSON).
    #[arg(long, default_value = "trim.json")]
    pub out: PathBuf,
    /// Also write one CSV row per point.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Also draw stick positions, attitudes and power (SVG).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Keep going past a failed point (default: stop at the first control limit).
    #[arg(long)]
    pub keep_going: bool,
}

/// Parse `0,60,115` or `a:b:step` (inclusive).
pub fn parse_speeds(s: &str) -> Result<Vec<f64>> {
    parse_speeds_for("--speeds", s)
}

/// [`parse_speeds`] for the option `flag`, which its errors name.
pub fn parse_speeds_for(flag: &str, s: &str) -> Result<Vec<f64>> {
    let bad = |why: &str| {
        anyhow::anyhow!(
            "{flag} `{s}`: {why} (expected a list like 0,60,115 or a range like 0:140:5)"
        )
    };
    let v: Vec<f64> = if s.contains(':') {
        let p: Vec<f64> = s
            .split(':')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad("not a number"))?;
        let [a, b, step] = p[..] else {
            return Err(bad("a range needs start:end:step"));
        };
        if step.is_nan() || step <= 0.0 || b < a {
            return Err(bad("the step must be positive and end ≥ start"));
        }
        let n = ((b - a) / step + 1e-9).floor() as usize;
        if n > 10_000 {
            return Err(bad("more than 10,000 points"));
        }
        (0..=n).map(|k| a + step * k as f64).collect()
    } else {
        s.split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad("not a number"))?
    };
    if v.is_empty() || v.iter().any(|x| !x.is_finite() || *x < 0.0) {
        return Err(bad("speeds must be finite and not negative"));
    }
    Ok(v)
}

#[derive(Debug, Serialize)]
pub struct Axes4 {
    pub lat: f64,
    pub lon: f64,
    pub col: f64,
    pub ped: f64,
}

#[derive(Debug, Serialize)]
pub struct Swash {
    pub collective: f64,
    pub a1s: f64,
    pub b1s: f64,
}

#[derive(Debug, Serialize)]
pub struct Flapping {
    pub a0: f64,
    pub a1s: f64,
    pub b1s: f64,
}

/// One point of `"points"`.
#[derive(Debug, Serialize)]
pub struct TrimPoint {
    pub airspeed_kt: f64,
    pub climb_fpm: f64,
    pub altitude_ft: f64,
    pub converged: bool,
    pub iterations: usize,
    /// Largest |averaged acceleration| (ft/s², rad/s²).
    pub residual: f64,
    pub residual_components: [f64; 6],
    pub limiting_control: Option<String>,
    pub message: Option<String>,
    /// With a rotor map: the table axes the trim lies beyond, where the map
    /// holds its edge values (`None` inside the table).
    pub off_table: Option<String>,
    pub pitch_deg: f64,
    pub roll_deg: f64,
    pub stick_in: Axes4,
    pub stick_pct: Axes4,
    pub swashplate_deg: Swash,
    pub tail_rotor_pitch_deg: f64,
    pub main_rotor_thrust_lb: f64,
    pub main_rotor_torque_ftlb: f64,
    pub main_rotor_power_hp: f64,
    pub tail_rotor_thrust_lb: f64,
    pub tail_rotor_power_hp: f64,
    pub flapping_deg: Flapping,
    pub inflow_ratio: f64,
    /// d(u̇)/dθ, d(v̇)/dφ, d(ẇ)/dxc, d(ṗ)/dxa, d(q̇)/dxb, d(ṙ)/dxp.
    pub trim_matrix_diag: [f64; 6],
    /// Residual (max |component|) after each Newton iteration.
    pub residual_history: Vec<f64>,
}

#[derive(Debug, Serialize)]
pub struct TrimSweep {
    pub config: String,
    pub unknowns: [&'static str; 6],
    pub residuals: [&'static str; 6],
    pub trim_matrix_diag_names: [&'static str; 6],
    pub wall_s: f64,
    pub points: Vec<TrimPoint>,
}

/// Averages of the outputs over one revolution of free flight from the trim.
fn point(p: &Params, t: &TrimResult) -> TrimPoint {
    let mut m: Model = sim_core::trim::trimmed_model(p, t);
    m.set_body_mode(sim_core::BodyMode::Held);
    let spr = p.steps_per_rev;
    let u = Stick::default();
    let (mut thrust, mut torque, mut power, mut trt, mut trp, mut lam) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let mut tpp = [0.0; 3];
    let mut o = m.outputs(&u);
    let off = m.off_table_steady(&u);
    let off_table = off.any().then(|| off.describe(p.rotor_model.table_axes()));
    for _ in 0..spr {
        // The held model cannot diverge from a trim it has just produced; a
        // failure would only stop the averaging early.
        if m.step(&u).is_err() {
            break;
        }
        o = m.outputs(&u);
        let n = spr as f64;
        thrust += o.rotor_thrust / n;
        torque += o.shaft_torque / n;
        power += o.shaft_power / n;
        trt += o.tail_rotor.thrust / n;
        trp += o.tail_rotor.power / n;
        lam += o.lambda_total / n;
        for (acc, v) in tpp.iter_mut().zip(o.tpp) {
            *acc += v / n;
        }
    }
    let r = &p.rigging;
    let pct = |rig: &sim_core::controls::AxisRig, v: f64| {
        let (lo, hi) = rig.stops();
        100.0 * (v - lo) / (hi - lo)
    };
    let s = t.stick;
    let d = f64::to_degrees;
    TrimPoint {
        airspeed_kt: t.condition.airspeed_kt,
        climb_fpm: t.condition.climb_fpm,
        altitude_ft: t.condition.altitude_ft,
        converged: t.converged,
        iterations: t.iterations,
        residual: t.residual.iter().fold(0.0f64, |a, v| a.max(v.abs())),
        residual_components: t.residual,
        limiting_control: t.limiting_control.map(str::to_string),
        message: t.message.clone(),
        off_table,
        pitch_deg: d(t.pitch),
        roll_deg: d(t.roll),
        stick_in: Axes4 {
            lat: s.lat,
            lon: s.lon,
            col: s.col,
            ped: s.ped,
        },
        stick_pct: Axes4 {
            lat: pct(&r.lat, s.lat),
            lon: pct(&r.lon, s.lon),
            col: pct(&r.col, s.col),
            ped: pct(&r.ped, s.ped),
        },
        swashplate_deg: Swash {
            collective: d(o.swashplate.collective),
            a1s: d(o.swashplate.a1s),
            b1s: d(o.swashplate.b1s),
        },
        tail_rotor_pitch_deg: d(o.swashplate.tail_rotor),
        main_rotor_thrust_lb: thrust,
        main_rotor_torque_ftlb: torque,
        main_rotor_power_hp: power / 550.0,
        tail_rotor_thrust_lb: trt,
        tail_rotor_power_hp: trp / 550.0,
        flapping_deg: Flapping {
            a0: d(tpp[0]),
            a1s: d(tpp[1]),
            b1s: d(tpp[2]),
        },
        inflow_ratio: lam,
        trim_matrix_diag: t.jacobian_diag,
        residual_history: t
            .history
            .iter()
            .map(|h| h.residual.iter().fold(0.0f64, |a, v| a.max(v.abs())))
            .collect(),
    }
}

/// Trim at each condition in turn, each from the last one that converged
/// (the continuation every sweep of speeds uses: a trim far from its
/// guess may not converge); stop after the first that does not converge
/// unless `keep_going`. `each` sees every result as it comes.
pub fn continued(
    p: &Params,
    conds: &[TrimCondition],
    keep_going: bool,
    mut each: impl FnMut(&TrimResult),
) -> Result<Vec<TrimResult>> {
    let opts = TrimOptions::default();
    let mut last_good: Option<usize> = None;
    let mut results: Vec<TrimResult> = vec![];
    for cond in conds {
        let kt = cond.airspeed_kt;
        let from = last_good.map(|i| &results[i]);
        let t = trim(p, cond, from, &opts)
            .with_context(|| format!("trim at {kt} kt ({})", p.rotor_model.describe()))?;
        each(&t);
        let ok = t.converged;
        results.push(t);
        if ok {
            last_good = Some(results.len() - 1);
        } else if !keep_going {
            break;
        }
    }
    Ok(results)
}

/// [`continued`], as the points `rotorlab trim` prints.
pub fn sweep(
    p: &Params,
    conds: &[TrimCondition],
    keep_going: bool,
    progress: impl Fn(&TrimPoint),
) -> Result<Vec<TrimPoint>> {
    let mut points = vec![];
    continued(p, conds, keep_going, |t| {
        let pt = point(p, t);
        progress(&pt);
        points.push(pt);
    })?;
    Ok(points)
}

pub fn run(a: &TrimArgs, progress: impl Fn(&TrimPoint)) -> Result<TrimSweep> {
    let speeds = parse_speeds(&a.speeds)?;
    for (name, v) in [("--climb-fpm", a.climb_fpm), ("--track-deg", a.track_deg)] {
        if !v.is_finite() {
            bail!("{name} must be a finite number");
        }
    }
    let p = crate::commands::rotor::vehicle(&a.config, &a.rotor)?;
    let altitude = a.altitude_ft.unwrap_or(p.initial.altitude);
    let t0 = std::time::Instant::now();
    let conds: Vec<TrimCondition> = speeds
        .iter()
        .map(|&kt| TrimCondition {
            airspeed_kt: kt,
            climb_fpm: a.climb_fpm,
            track_deg: a.track_deg,
            altitude_ft: altitude,
        })
        .collect();
    // A map's qualification on the fastest of these speeds it cautions
    // about (the note names the speeds it found inside).
    if let Some(n) = speeds
        .iter()
        .rev()
        .find_map(|&kt| crate::commands::rotor::level_trim_note(&p, kt))
    {
        eprintln!("note: {n}");
    }
    let points = sweep(&p, &conds, a.keep_going, progress)?;
    let sweep = TrimSweep {
        config: a.config.display().to_string(),
        unknowns: UNKNOWNS,
        residuals: RESIDUALS,
        trim_matrix_diag_names: [
            "d(udot)/d(theta)",
            "d(vdot)/d(phi)",
            "d(wdot)/d(xc)",
            "d(pdot)/d(xa)",
            "d(qdot)/d(xb)",
            "d(rdot)/d(xp)",
        ],
        wall_s: t0.elapsed().as_secs_f64(),
        points,
    };
    std::fs::write(&a.out, serde_json::to_string_pretty(&sweep)? + "\n")
        .with_context(|| format!("cannot write {}", a.out.display()))?;
    if let Some(path) = &a.csv {
        std::fs::write(path, csv(&sweep))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let Some(path) = &a.plot {
        plot(path, &sweep, &p.engines)?;
    }
    Ok(sweep)
}

fn csv(s: &TrimSweep) -> String {
    let mut out = String::from(
        "airspeed_kt,converged,iterations,residual,limiting_control,pitch_deg,roll_deg,stick_lat_in,stick_lon_in,stick_col_in,stick_ped_in,\
         stick_lat_pct,stick_lon_pct,stick_col_pct,stick_ped_pct,collective_deg,a1s_deg,b1s_deg,tail_rotor_pitch_deg,\
         main_rotor_thrust_lb,main_rotor_torque_ftlb,main_rotor_power_hp,tail_rotor_thrust_lb,tail_rotor_power_hp,\
         flap_a0_deg,flap_a1s_deg,flap_b1s_deg,inflow_ratio\n",
    );
    for p in &s.points {
        let v = [
            p.airspeed_kt,
            p.iterations as f64,
            p.residual,
            p.pitch_deg,
            p.roll_deg,
            p.stick_in.lat,
            p.stick_in.lon,
            p.stick_in.col,
            p.stick_in.ped,
            p.stick_pct.lat,
            p.stick_pct.lon,
            p.stick_pct.col,
            p.stick_pct.ped,
            p.swashplate_deg.collective,
            p.swashplate_deg.a1s,
            p.swashplate_deg.b1s,
            p.tail_rotor_pitch_deg,
            p.main_rotor_thrust_lb,
            p.main_rotor_torque_ftlb,
            p.main_rotor_power_hp,
            p.tail_rotor_thrust_lb,
            p.tail_rotor_power_hp,
            p.flapping_deg.a0,
            p.flapping_deg.a1s,
            p.flapping_deg.b1s,
            p.inflow_ratio,
        ];
        let f: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
        out += &format!(
            "{},{},{},{},{},{}\n",
            f[0],
            p.converged,
            f[1],
            f[2],
            p.limiting_control.as_deref().unwrap_or(""),
            f[3..].join(",")
        );
    }
    out
}

/// The thesis's Figure 14 (stick positions against airspeed), plus the
/// attitudes and the power required against the installed engine ratings.
fn plot(path: &std::path::Path, s: &TrimSweep, e: &sim_core::params::EngineLimits) -> Result<()> {
    use crate::plot::{panels, Panel, Series};
    let ok: Vec<&TrimPoint> = s.points.iter().filter(|p| p.converged).collect();
    let line = |name: &str, f: &dyn Fn(&TrimPoint) -> f64| {
        Series::line(name, ok.iter().map(|p| (p.airspeed_kt, f(p))).collect())
    };
    let (v0, v1) = (
        ok.first().map_or(0.0, |p| p.airspeed_kt),
        ok.last().map_or(1.0, |p| p.airspeed_kt),
    );
    let flat = |name: String, hp: f64| Series::limit(name, vec![(v0, hp), (v1, hp)]);
    panels(
        path,
        &format!("Trim sweep, {}", s.config),
        "equivalent airspeed (kt)",
        &[
            Panel {
                y_label: "stick position (% of travel)".into(),
                series: vec![
                    line("lateral (0 = full left)", &|p| p.stick_pct.lat),
                    line("longitudinal (0 = full aft)", &|p| p.stick_pct.lon),
                    line("collective (0 = full down)", &|p| p.stick_pct.col),
                    line("pedal (0 = full left)", &|p| p.stick_pct.ped),
                ],
            },
            Panel {
                y_label: "attitude (deg)".into(),
                series: vec![
                    line("pitch", &|p| p.pitch_deg),
                    line("roll", &|p| p.roll_deg),
                ],
            },
            Panel {
                y_label: "power (hp)".into(),
                series: vec![
                    line("main rotor", &|p| p.main_rotor_power_hp),
                    line("main + tail rotor", &|p| {
                        p.main_rotor_power_hp + p.tail_rotor_power_hp
                    }),
                    flat(
                        format!(
                            "max continuous ({:.0} hp)",
                            e.installed(e.max_continuous_hp)
                        ),
                        e.installed(e.max_continuous_hp),
                    ),
                    flat(
                        format!("take-off ({:.0} hp)", e.installed(e.takeoff_hp)),
                        e.installed(e.takeoff_hp),
                    ),
                ],
            },
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::parse_speeds;

    #[test]
    fn speeds_parse_as_lists_and_ranges() {
        assert_eq!(parse_speeds("0,60,115").unwrap(), vec![0.0, 60.0, 115.0]);
        assert_eq!(parse_speeds("0:140:5").unwrap().len(), 29);
        assert_eq!(*parse_speeds("0:140:5").unwrap().last().unwrap(), 140.0);
        assert!(parse_speeds("0:10").is_err());
        assert!(parse_speeds("a,b").is_err());
        assert!(parse_speeds("10:0:5").is_err());
        assert!(parse_speeds("-5").is_err());
    }
}
