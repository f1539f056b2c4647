//! `rotorlab rotor-map build|info`: make a rotor map from the config's own
//! blade-element rotor, and describe one.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rotor_map::{ConfigId, Resolution};
use serde::Serialize;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Clone, clap::Subcommand)]
pub enum RotorMapCommand {
    /// Build a map from the config's blade-element rotor.
    Build(BuildArgs),
    /// Check a map against a config and print what it holds.
    Info(InfoArgs),
    /// Judge a map against the blade-element rotor by the FAA bands: trim
    /// sweep and the four standard responses.
    Check(crate::commands::rotor_check::CheckArgs),
    /// Compare the map with the blade-element rotor between its nodes: at
    /// a blade-element trim, every tabulated value, interpolated and
    /// solved.
    Probe(crate::commands::rotor_probe::ProbeArgs),
    /// Drive the map's rotor along the blade-element model's own response
    /// and compare the body accelerations both give at the same states:
    /// the rotor model's error before the body's dynamics amplify it.
    Drive(crate::commands::rotor_drive::DriveArgs),
    /// How much of each input's answer the body feels at once (rotor
    /// states held) against settled, the map beside the blade-element
    /// rotor.
    Instant(crate::commands::rotor_instant::InstantArgs),
    /// At states of the blade-element vehicle's own flight, each departure
    /// from trim alone and together, body held and rotor settled: the map
    /// beside the blade-element rotor.
    Settled(crate::commands::rotor_settled::SettledArgs),
}

#[derive(Debug, Clone, clap::Args)]
pub struct BuildArgs {
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
    #[arg(long, default_value = "psh.rmap")]
    pub out: PathBuf,
    /// Nodes per axis: `N` for all four, or `Nμ,Nμz,Nθ0,NB1s`.
    #[arg(long, default_value_t = Resolution::default())]
    pub resolution: Resolution,
    /// Build threads (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar (for logs).
    #[arg(long)]
    pub quiet: bool,
    /// Skip the qualification: by default the build judges the new map
    /// against the blade-element rotor by the FAA bands (`rotor-map
    /// check`, level trims every 2.5 kt to the top level speed, and the four
    /// standard responses; a few seconds) and keeps the verdicts in the
    /// file, for whoever flies it.
    #[arg(long)]
    pub no_qualify: bool,
}

/// The qualification's trim sweep: from hover every 2.5 kt, as far as the
/// blade-element rotor trims (`CheckArgs::to_reference_top`).
pub const QUALIFY_SPEEDS: &str = "0:250:2.5";

#[derive(Debug, Clone, clap::Args)]
pub struct InfoArgs {
    pub map: PathBuf,
    #[arg(long, default_value = "configs/psh.toml")]
    pub config: PathBuf,
}

#[derive(Debug, Clone, Serialize)]
pub struct BuildReport {
    pub out: String,
    pub nodes: usize,
    pub threads: usize,
    pub seconds: f64,
    pub file_bytes: usize,
    pub memory_bytes: usize,
    pub load_lag_s: f64,
    pub lock_number: f64,
    pub filled_nodes: usize,
    /// Flap-dynamics points identified, and at how many level trims.
    pub flap_points: usize,
    pub flap_trims: usize,
    /// The qualification kept in the file, in one line, and its time (s);
    /// or why there is none.
    pub qualification: String,
    pub qualify_seconds: f64,
}

pub fn build(a: &BuildArgs) -> Result<BuildReport> {
    let text =
        std::fs::read(&a.config).with_context(|| format!("cannot read {}", a.config.display()))?;
    let p = sim_core::config::parse(&String::from_utf8_lossy(&text), &a.config)?;
    let id = ConfigId {
        file: a.config.display().to_string(),
        sha256: rotor_map::file::sha256_hex(&text),
    };
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let total = a.resolution.nodes();
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(total as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} nodes, {elapsed_precise} elapsed, ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_message(format!("building {} on {threads} threads", a.out.display()));
    let t0 = Instant::now();
    // Without a terminal (CI logs) the bar does not draw: a line every 10 %.
    let terminal = std::io::stderr().is_terminal();
    let mut map = rotor_map::build(&p, &id, &a.resolution, threads, &|done, total| {
        bar.set_position(done as u64);
        if !terminal && !a.quiet && (done * 10 / total != (done - 1) * 10 / total) {
            eprintln!(
                "rotor-map build: {done}/{total} nodes, {:.0} s",
                t0.elapsed().as_secs_f64()
            );
        }
    })?;
    bar.finish_and_clear();
    let seconds = t0.elapsed().as_secs_f64();
    let mut file_bytes = rotor_map::file::write(&map, &a.out)?;
    let t1 = Instant::now();
    let qualification = if a.no_qualify {
        "none (--no-qualify)".to_string()
    } else {
        if !a.quiet {
            eprintln!("qualifying the map against the blade-element rotor (FAA bands)");
        }
        let quiet = a.quiet;
        let mut progress = |s: &str| {
            if !quiet {
                eprintln!("  {s}");
            }
        };
        // The check reads the file just written, as whoever flies it will
        // (its reading is checked on the way); the verdicts then go into
        // the header and the file is written again.
        match qualify(&a.out, &a.config, &mut progress) {
            Ok(q) => {
                let summary = q.summary();
                map.header.qualification = Some(q);
                file_bytes = rotor_map::file::write(&map, &a.out)?;
                summary
            }
            // The map itself is good; say why it carries no verdicts.
            Err(e) => format!("none: the qualification could not run: {e:#}"),
        }
    };
    Ok(BuildReport {
        out: a.out.display().to_string(),
        nodes: total,
        threads,
        seconds,
        file_bytes,
        memory_bytes: map.data_bytes() + std::mem::size_of_val(&map),
        load_lag_s: map.header.load_lag_s,
        lock_number: map.header.lock_number,
        filled_nodes: map.header.filled_nodes,
        flap_points: map.header.flap.points().len(),
        flap_trims: map.header.flap.trims(),
        qualification,
        qualify_seconds: t1.elapsed().as_secs_f64(),
    })
}

/// `rotor-map check --envelope` on the map at `map`, to the blade-element
/// rotor's top level speed: what the build keeps in the file. `progress` gets each
/// stage.
pub fn qualify(
    map: &Path,
    config: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<rotor_map::Qualification> {
    use crate::commands::rotor_check::{self, CheckArgs};
    let c = CheckArgs {
        map: map.to_path_buf(),
        config: config.to_path_buf(),
        speeds: QUALIFY_SPEEDS.into(),
        response_speed: 115.0,
        seconds: 5.0,
        amplitude: None,
        envelope: true,
        stability: None,
        json: None,
        plots: None,
        to_reference_top: true,
    };
    let report = rotor_check::run(&c, progress)?;
    Ok(report.qualification(&c))
}

pub fn info(a: &InfoArgs) -> Result<String> {
    let mut p = sim_core::config::load(&a.config)?;
    let map = rotor_map::install(&mut p, &a.map, &a.config)?;
    let h = &map.header;
    let pts = h.flap.points();
    let flap = match (pts.first(), pts.last()) {
        (Some(a), Some(b)) => {
            let trims = h.flap.trims();
            let (lo, hi) = pts.iter().fold((0.0f64, 0.0f64), |(lo, hi), p| {
                (lo.min(p.loading), hi.max(p.loading))
            });
            format!(
                "flap dynamics at {} points: {trims} level trims, μ {:.3} to {:.3}, each with loadings μz {lo:+.4} to {hi:+.4} off it (held beyond)",
                pts.len(),
                a.mu,
                b.mu
            )
        }
        _ => "no flap dynamics: the flapping is quasi-static".to_string(),
    };
    // The table's ranges where they are flown: at the first and last μ
    // node, in the flight's own values (the grid is sheared along the
    // level trims).
    let x = &h.axes;
    let r = x.resolution();
    let d = f64::to_degrees;
    let at = |i: usize| {
        let (lo, hi) = (
            x.point(i, 0, 0, 0),
            x.point(i, r.mu_z - 1, r.collective - 1, r.cyclic - 1),
        );
        format!(
            "at μ {:.3}: μz {:+.4} to {:+.4}, θ0 {:.2}° to {:.2}°, B1s_w {:+.2}° to {:+.2}°",
            lo[0],
            lo[1],
            hi[1],
            d(lo[2]),
            d(hi[2]),
            d(lo[3]),
            d(hi[3])
        )
    };
    let table = format!(
        "table: μ to {:.3} (an in-plane airspeed of {:.0} kt); {}; {}; held at its edges beyond (runs that go there are warned of)",
        x.mu[r.mu - 1],
        x.mu[r.mu - 1] * h.tip_speed_ft_s / sim_core::trim::KT_TO_FPS,
        at(0),
        at(r.mu - 1)
    );
    Ok(format!(
        "{}\nvehicle {}, built at {:.0} ft (ρ {:.6} slug/ft³), Ω {:.3} rad/s, Lock number {:.2}, load lag {:.4} s\n{table}\n{} values per node, {} bytes in memory\n{flap}; {} solves marched instead of shot, {} nodes filled",
        sim_core::RotorSurrogate::describe(map.as_ref()),
        h.vehicle,
        h.altitude_ft,
        h.rho_slug_ft3,
        h.rotor_speed_rad_s,
        h.lock_number,
        h.load_lag_s,
        h.values.len(),
        map.data_bytes(),
        h.marched_solves,
        h.filled_nodes,
    ) + &match &h.qualification {
        Some(q) => format!("\nqualified at build against the blade-element rotor: {}", q.summary()),
        None => "\nnot qualified at build (built with --no-qualify or by the library): run `rotorlab rotor-map check`".to_string(),
    })
}
