//! Vehicle config files (`configs/*.toml`) and their validation.
//!
//! Every number carries its unit and source (see [`crate::quantity`]).
//! Unknown fields are rejected; negative masses, mismatched table sizes and
//! non-monotonic breakpoints are rejected with an error naming the file,
//! the field and the reason.

use crate::controls::{AxisRig, Rigging, SecondOrderFilter, Stick};
use crate::error::ConfigError;
use crate::fuselage::{FuselageParams, SplitTable};
use crate::inflow::{SkewVariation, UniformMomentum};
use crate::interference::InterferenceTables;
use crate::params::{Drivetrain, EngineLimits, InitialCondition, Interference, Params, Physics};
use crate::quantity::{Axis, Quantity, Reader};
use crate::rotor::{BladeLayout, BladeMass, RotorParams};
use crate::rotor_model::Rotor;
use crate::section::SectionTables;
use crate::stabilizer::SurfaceParams;
use crate::table::{odli, Breakpoints, Table1, Table2};
use crate::tail_rotor::TailRotorParams;
use crate::vec3::{Mat3, Vec3};
use serde::Deserialize;
use std::path::Path;

type Q = Quantity;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    meta: Meta,
    integration: Integration,
    environment: Environment,
    initial: Initial,
    mass: Mass,
    main_rotor: MainRotor,
    fuselage: Fuselage,
    horizontal_tail: Surface,
    vertical_tail: Surface,
    tail_rotor: TailRotor,
    inflow: Inflow,
    drivetrain: DrivetrainCfg,
    controls: Controls,
    interference: InterferenceCfg,
    engines: Engines,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Engines {
    count: Q,
    takeoff: Q,
    intermediate: Q,
    max_continuous: Q,
    installation_efficiency: Q,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Meta {
    name: String,
    format: u32,
    /// Free text for readers of the file.
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Integration {
    steps_per_rev: Q,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Environment {
    gravity: Q,
    ground_altitude: Q,
    wind_north: Q,
    wind_east: Q,
    wind_down: Q,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Initial {
    airspeed: Q,
    altitude: Q,
    pitch: Q,
    roll: Q,
    heading: Q,
    coning: Q,
    inflow: Q,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Mass {
    gross_weight: Q,
    ixx: Q,
    iyy: Q,
    izz: Q,
    ixy: Q,
    ixz: Q,
    iyz: Q,
    cg_fs: Q,
    cg_bl: Q,
    cg_wl: Q,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MainRotor {
    blades: Q,
    radius: Q,
    chord: Q,
    hinge_offset: Q,
    root_cutout: Q,
    twist: Q,
    mass_per_length: Q,
    segments: Q,
    tip_loss_factor: Q,
    use_tip_loss: bool,
    rotor_speed: Q,
    lag_damper: Q,
    lag_spring: Q,
    flap_spring: Q,
    hub_x: Q,
    hub_y: Q,
    hub_z: Q,
    shaft_tilt: Q,
    swashplate_phase: Q,
    nominal_lift_slope: Q,
    airfoil: Airfoil,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Airfoil {
    switch_angle: Q,
    high: HighTable,
    low: LowTable,
    #[serde(default)]
    corrections: Vec<Correction>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HighTable {
    source: String,
    alpha: Axis,
    mach: Vec<f64>,
    cl: Vec<Vec<f64>>,
    cd: Vec<Vec<f64>>,
    cm: Vec<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LowTable {
    source: String,
    alpha: Axis,
    cl: Vec<f64>,
    cd: Vec<f64>,
    cm: Vec<f64>,
}

/// A typing error in the printed thesis, corrected in the table above.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Correction {
    table: String,
    column: String,
    row: usize,
    original: f64,
    corrected: f64,
    reason: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Fuselage {
    fs: Q,
    bl: Q,
    wl: Q,
    alpha_switch: Q,
    beta_switch: Q,
    high_alpha: Axis,
    high_beta: Axis,
    low_alpha: Axis,
    low_beta: Axis,
    /// How the low-resolution tables are made: "odli" (thesis) only.
    low_method: String,
    lift: Column,
    drag: Column,
    pitch: Column,
    side: Column,
    roll: Column,
    yaw: Column,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Column {
    values: Vec<f64>,
    unit: String,
    source: String,
    /// Free text for readers (corrections, caveats).
    #[serde(default)]
    #[allow(dead_code)]
    note: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Surface {
    fs: Q,
    bl: Q,
    wl: Q,
    chord: Q,
    span: Q,
    incidence: Q,
    lift_deficiency: Q,
    span_axis: [f64; 3],
    chord_axis: [f64; 3],
    normal_axis: [f64; 3],
    axes_source: String,
    airfoil: Airfoil,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TailRotor {
    fs: Q,
    bl: Q,
    wl: Q,
    rotation_about_x: Q,
    blades: Q,
    radius: Q,
    chord: Q,
    rotor_speed: Q,
    lift_slope: Q,
    twist: Q,
    tip_loss: Q,
    tan_delta3: Q,
    coning_per_thrust: Q,
    drag_d0: Q,
    drag_d1: Q,
    drag_d2: Q,
    blockage_low: Q,
    blockage_high: Q,
    blockage_speed: Q,
    pitch_bias: Q,
    rotation_sign: Q,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Inflow {
    time_constant: Q,
    gef1: Q,
    gef2: Q,
    skew: SkewVariation,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, tag = "mode", rename_all = "kebab-case")]
enum DrivetrainCfg {
    Governed,
    FreeWheel { engine_torque: Q, inertia: Q },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Controls {
    lateral: AxisCfg,
    longitudinal: AxisCfg,
    collective: AxisCfg,
    pedal: AxisCfg,
    yaw_filter_damping: Q,
    yaw_filter_frequency: Q,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisCfg {
    bias: Q,
    gain: Q,
    lower_limit: Q,
    upper_limit: Q,
    trim: Q,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InterferenceCfg {
    fuselage: InterfCfg,
    horizontal_tail: InterfCfg,
    vertical_tail: InterfCfg,
    tail_rotor: InterfCfg,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InterfCfg {
    q_ratio: Table2Cfg,
    fuselage_downwash: Table2Cfg,
    fuselage_sidewash: Table2Cfg,
    rotor_wash_x: Table2Cfg,
    rotor_wash_y: Table2Cfg,
    rotor_wash_z: Table2Cfg,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Table2Cfg {
    x: Axis,
    y: Axis,
    values: Vec<Vec<f64>>,
    unit: String,
    source: String,
    #[serde(default)]
    original: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    note: Option<String>,
}

/// Read and validate a vehicle config.
pub fn load(path: &Path) -> Result<Params, ConfigError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ConfigError::new(path, "(file)", format!("cannot read: {e}")))?;
    parse(&text, path)
}

/// Parse config text; `path` names the file in errors.
pub fn parse(text: &str, path: &Path) -> Result<Params, ConfigError> {
    let file: File = toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
        let field = line.map_or("(parse)".to_string(), |l| format!("(line {l})"));
        ConfigError::new(path, field, e.message().to_string())
    })?;
    build(&file, &Reader { file: path })
}

fn station(r: &Reader, fs: &Q, bl: &Q, wl: &Q, cg: Vec3, field: &str) -> Result<Vec3, ConfigError> {
    // Thesis psh.prolog: loc = [(fscg − fs) (blcg − bl) (wlcg − wl)]/12.
    let f = r.get(fs, &format!("{field}.fs"), "ft")?;
    let b = r.get(bl, &format!("{field}.bl"), "ft")?;
    let w = r.get(wl, &format!("{field}.wl"), "ft")?;
    Ok(Vec3::new(cg.x - f, cg.y - b, cg.z - w))
}

fn airfoil(r: &Reader, a: &Airfoil, field: &str) -> Result<SectionTables, ConfigError> {
    let hf = format!("{field}.high");
    let lf = format!("{field}.low");
    let high_alpha = r.axis(&a.high.alpha, &format!("{hf}.alpha"), "rad")?;
    let n = high_alpha.len();
    if a.high.mach.is_empty() {
        return Err(r.err(&format!("{hf}.mach"), "needs at least one Mach breakpoint"));
    }
    let nm = a.high.mach.len();
    for (name, col) in [("cl", &a.high.cl), ("cd", &a.high.cd), ("cm", &a.high.cm)] {
        if col.len() != nm {
            return Err(r.err(
                &format!("{hf}.{name}"),
                format!("has {} Mach columns but `mach` has {nm}", col.len()),
            ));
        }
        for (j, c) in col.iter().enumerate() {
            r.values(c, n, &format!("{hf}.{name}[{j}]"))?;
        }
    }
    if a.high.source.trim().is_empty() || a.low.source.trim().is_empty() {
        return Err(r.err(field, "tables need a `source`"));
    }
    // A single Mach column is duplicated so that interpolation is flat in Mach.
    let (mach, cols): (Vec<f64>, Vec<usize>) = if nm == 1 {
        (vec![0.0, 1.0], vec![0, 0])
    } else {
        (a.high.mach.clone(), (0..nm).collect())
    };
    let high_mach = r.breakpoints(&mach, "nd", &format!("{hf}.mach"), "nd")?;
    let mut high = Vec::with_capacity(n * cols.len());
    for i in 0..n {
        for &j in &cols {
            high.push([a.high.cl[j][i], a.high.cd[j][i], a.high.cm[j][i]]);
        }
    }
    let low_alpha = r.axis(&a.low.alpha, &format!("{lf}.alpha"), "rad")?;
    let nl = low_alpha.len();
    let (cl, cd, cm) = (
        r.values(&a.low.cl, nl, &format!("{lf}.cl"))?,
        r.values(&a.low.cd, nl, &format!("{lf}.cd"))?,
        r.values(&a.low.cm, nl, &format!("{lf}.cm"))?,
    );
    for (k, c) in a.corrections.iter().enumerate() {
        let cf = format!("{field}.corrections[{k}]");
        let col = match (c.table.as_str(), c.column.as_str()) {
            ("low", "cl") => cl,
            ("low", "cd") => cd,
            ("low", "cm") => cm,
            ("high", "cl") => a.high.cl[0].as_slice(),
            ("high", "cd") => a.high.cd[0].as_slice(),
            ("high", "cm") => a.high.cm[0].as_slice(),
            _ => {
                return Err(r.err(
                    &cf,
                    "table must be `high` or `low`, column `cl`, `cd` or `cm`",
                ))
            }
        };
        match col.get(c.row) {
            Some(&v) if v == c.corrected => {}
            Some(&v) => {
                return Err(r.err(
                    &cf,
                    format!(
                        "row {} holds {v}, not the corrected value {}",
                        c.row, c.corrected
                    ),
                ))
            }
            None => return Err(r.err(&cf, format!("row {} is outside the table", c.row))),
        }
        if c.reason.trim().is_empty() || c.original == c.corrected {
            return Err(r.err(
                &cf,
                "a correction needs a reason and an original that differs",
            ));
        }
    }
    let low = (0..nl).map(|i| [cl[i], cd[i], cm[i]]).collect();
    let switch = r.positive(&a.switch_angle, &format!("{field}.switch_angle"), "rad")?;
    Ok(SectionTables::new(
        switch, high_alpha, high_mach, high, low_alpha, low,
    ))
}

fn split(
    r: &Reader,
    c: &Column,
    hi: &Breakpoints,
    lo: &Breakpoints,
    switch: f64,
    unit: &str,
    field: &str,
) -> Result<SplitTable, ConfigError> {
    if c.unit != unit {
        return Err(r.err(
            &format!("{field}.unit"),
            format!("expected `{unit}`, found `{}`", c.unit),
        ));
    }
    if c.source.trim().is_empty() {
        return Err(r.err(&format!("{field}.source"), "every table needs a source"));
    }
    let v = r.values(&c.values, hi.len(), &format!("{field}.values"))?;
    let low = odli(lo.values(), hi, v).map_err(|e| r.err(field, e.to_string()))?;
    let mk = |x: &Breakpoints, y: Vec<f64>| {
        Table1::new(x.clone(), y).map_err(|e| r.err(field, e.to_string()))
    };
    Ok(SplitTable {
        switch_rad: switch,
        high: mk(hi, v.to_vec())?,
        low: mk(lo, low)?,
    })
}

fn table2(r: &Reader, t: &Table2Cfg, field: &str) -> Result<Table2, ConfigError> {
    let x = r.axis(&t.x, &format!("{field}.x"), "rad")?;
    let y = r.axis(&t.y, &format!("{field}.y"), "rad")?;
    if t.unit != "nd" {
        return Err(r.err(
            &format!("{field}.unit"),
            format!("expected `nd`, found `{}`", t.unit),
        ));
    }
    if t.source.trim().is_empty() {
        return Err(r.err(&format!("{field}.source"), "every table needs a source"));
    }
    if t.values.len() != x.len() {
        return Err(r.err(
            &format!("{field}.values"),
            format!("has {} rows but `x` has {}", t.values.len(), x.len()),
        ));
    }
    let mut z = Vec::with_capacity(x.len() * y.len());
    for (i, row) in t.values.iter().enumerate() {
        z.extend_from_slice(r.values(row, y.len(), &format!("{field}.values[{i}]"))?);
    }
    if t.original.is_some() && t.note.is_none() {
        return Err(r.err(
            &format!("{field}.note"),
            "a table with an `original` needs a `note` saying why",
        ));
    }
    Table2::new(x, y, z).map_err(|e| r.err(field, e.to_string()))
}

fn interference(r: &Reader, c: &InterfCfg, field: &str) -> Result<InterferenceTables, ConfigError> {
    let t = |tab: &Table2Cfg, name: &str| table2(r, tab, &format!("{field}.{name}"));
    Ok(InterferenceTables {
        q_ratio: t(&c.q_ratio, "q_ratio")?,
        fuselage_downwash: t(&c.fuselage_downwash, "fuselage_downwash")?,
        fuselage_sidewash: t(&c.fuselage_sidewash, "fuselage_sidewash")?,
        rotor_wash: [
            t(&c.rotor_wash_x, "rotor_wash_x")?,
            t(&c.rotor_wash_y, "rotor_wash_y")?,
            t(&c.rotor_wash_z, "rotor_wash_z")?,
        ],
    })
}

fn unit_axes(r: &Reader, s: &Surface, field: &str) -> Result<Mat3, ConfigError> {
    let v = |a: [f64; 3]| Vec3::from_array(a);
    let (x, y, z) = (v(s.span_axis), v(s.chord_axis), v(s.normal_axis));
    let ortho = [x.dot(y), y.dot(z), z.dot(x)]
        .iter()
        .all(|d| d.abs() < 1e-9);
    let unit = [x, y, z].iter().all(|a| (a.norm() - 1.0).abs() < 1e-9);
    let right = (x.cross(y) - z).norm() < 1e-9;
    if !(ortho && unit && right) {
        return Err(r.err(
            &format!("{field}.span_axis"),
            "span, chord and normal axes must be a right-handed orthonormal set",
        ));
    }
    if s.axes_source.trim().is_empty() {
        return Err(r.err(
            &format!("{field}.axes_source"),
            "say where the axes come from",
        ));
    }
    Ok(Mat3::from_rows(x, y, z))
}

fn surface(r: &Reader, s: &Surface, cg: Vec3, field: &str) -> Result<SurfaceParams, ConfigError> {
    Ok(SurfaceParams {
        location: station(r, &s.fs, &s.bl, &s.wl, cg, field)?,
        surface_from_body: unit_axes(r, s, field)?,
        chord: r.positive(&s.chord, &format!("{field}.chord"), "ft")?,
        span: r.positive(&s.span, &format!("{field}.span"), "ft")?,
        incidence: r.get(&s.incidence, &format!("{field}.incidence"), "rad")?,
        lift_factor: r.non_negative(
            &s.lift_deficiency,
            &format!("{field}.lift_deficiency"),
            "nd",
        )?,
        tables: airfoil(r, &s.airfoil, &format!("{field}.airfoil"))?,
    })
}

fn axis_rig(r: &Reader, a: &AxisCfg, field: &str) -> Result<(AxisRig, f64), ConfigError> {
    let f = |n: &str| format!("{field}.{n}");
    let gain = r.get(&a.gain, &f("gain"), "rad/in")?;
    if gain == 0.0 {
        return Err(r.err(&f("gain"), "must not be zero"));
    }
    let lower = r.get(&a.lower_limit, &f("lower_limit"), "rad")?;
    let upper = r.get(&a.upper_limit, &f("upper_limit"), "rad")?;
    if !(upper > lower) {
        return Err(r.err(&f("upper_limit"), "must be above lower_limit"));
    }
    let rig = AxisRig {
        bias: r.get(&a.bias, &f("bias"), "rad")?,
        gain,
        lower,
        upper,
    };
    Ok((rig, r.get(&a.trim, &f("trim"), "in")?))
}

fn build(f: &File, r: &Reader) -> Result<Params, ConfigError> {
    if f.meta.format != 1 {
        return Err(r.err(
            "meta.format",
            format!("format {} is not supported (expected 1)", f.meta.format),
        ));
    }
    let g = r.positive(&f.environment.gravity, "environment.gravity", "ft/s2")?;
    let m = &f.mass;
    let cg = Vec3::new(
        r.get(&m.cg_fs, "mass.cg_fs", "ft")?,
        r.get(&m.cg_bl, "mass.cg_bl", "ft")?,
        r.get(&m.cg_wl, "mass.cg_wl", "ft")?,
    );

    // Main rotor.
    let mr = &f.main_rotor;
    let blades = r.count(&mr.blades, "main_rotor.blades", 2)?;
    if blades > crate::state::MAX_BLADES {
        return Err(r.err(
            "main_rotor.blades",
            format!("at most {} blades are supported", crate::state::MAX_BLADES),
        ));
    }
    let radius = r.positive(&mr.radius, "main_rotor.radius", "ft")?;
    let hinge_offset = r.non_negative(&mr.hinge_offset, "main_rotor.hinge_offset", "ft")?;
    let root_cutout = r.non_negative(&mr.root_cutout, "main_rotor.root_cutout", "ft")?;
    if !(hinge_offset < root_cutout && root_cutout < radius) {
        return Err(r.err(
            "main_rotor.root_cutout",
            "need hinge_offset < root_cutout < radius",
        ));
    }
    let tip_loss = r.positive(&mr.tip_loss_factor, "main_rotor.tip_loss_factor", "nd")?;
    if tip_loss > 1.0 {
        return Err(r.err("main_rotor.tip_loss_factor", "must not exceed 1"));
    }
    let layout = BladeLayout {
        radius,
        hinge_offset,
        root_cutout,
        segments: r.count(&mr.segments, "main_rotor.segments", 1)?,
        mass_per_length: r.positive(
            &mr.mass_per_length,
            "main_rotor.mass_per_length",
            "slug/ft",
        )?,
        twist: r.get(&mr.twist, "main_rotor.twist", "rad")?,
        tip_loss: mr.use_tip_loss.then_some(tip_loss),
    };
    let (segments, points) = layout.build();
    // Only for the Lock-number consistency check; validated here.
    r.positive(
        &mr.nominal_lift_slope,
        "main_rotor.nominal_lift_slope",
        "1/rad",
    )?;
    let rotor = RotorParams {
        blades,
        radius,
        chord: r.positive(&mr.chord, "main_rotor.chord", "ft")?,
        hinge_offset,
        root_cutout,
        nominal_speed: r.positive(&mr.rotor_speed, "main_rotor.rotor_speed", "rad/s")?,
        lag_damper: r.non_negative(&mr.lag_damper, "main_rotor.lag_damper", "ft*lb*s/rad")?,
        lag_spring: r.non_negative(&mr.lag_spring, "main_rotor.lag_spring", "ft*lb/rad")?,
        flap_spring: r.non_negative(&mr.flap_spring, "main_rotor.flap_spring", "ft*lb/rad")?,
        swash_phase: r.get(&mr.swashplate_phase, "main_rotor.swashplate_phase", "rad")?,
        hub: Vec3::new(
            r.get(&mr.hub_x, "main_rotor.hub_x", "ft")?,
            r.get(&mr.hub_y, "main_rotor.hub_y", "ft")?,
            r.get(&mr.hub_z, "main_rotor.hub_z", "ft")?,
        ),
        // Thesis `hub` rotate: π − i_mr about body y (x aft, z up).
        shaft_from_body: Mat3::child_from_parent_y(
            std::f64::consts::PI - r.get(&mr.shaft_tilt, "main_rotor.shaft_tilt", "rad")?,
        ),
        mass: BladeMass::from_points(&points),
        segments,
        points,
        airfoil: airfoil(r, &mr.airfoil, "main_rotor.airfoil")?,
    };
    let gross = r.positive(&m.gross_weight, "mass.gross_weight", "lb")? / g;
    let fuselage_mass = gross - blades as f64 * rotor.mass.mass;
    if !(fuselage_mass > 0.0) {
        return Err(r.err(
            "mass.gross_weight",
            "gross weight must exceed the blades' weight",
        ));
    }
    let inertia = {
        let i = |q: &Q, n: &str| r.get(q, &format!("mass.{n}"), "slug*ft2");
        let (ixx, iyy, izz) = (
            r.positive(&m.ixx, "mass.ixx", "slug*ft2")?,
            r.positive(&m.iyy, "mass.iyy", "slug*ft2")?,
            r.positive(&m.izz, "mass.izz", "slug*ft2")?,
        );
        let (ixy, ixz, iyz) = (i(&m.ixy, "ixy")?, i(&m.ixz, "ixz")?, i(&m.iyz, "iyz")?);
        // Thesis finertia = [ixx ixy ixz; ixy iyy iyz; ixz iyz izz].
        let t = Mat3::from_rows(
            Vec3::new(ixx, ixy, ixz),
            Vec3::new(ixy, iyy, iyz),
            Vec3::new(ixz, iyz, izz),
        );
        let d1 = ixx;
        let d2 = ixx * iyy - ixy * ixy;
        let d3 = t.r[0].dot(t.r[1].cross(t.r[2]));
        if !(d1 > 0.0 && d2 > 0.0 && d3 > 0.0) {
            return Err(r.err("mass.ixy", "the inertia tensor is not positive definite"));
        }
        t
    };

    // Fuselage.
    let fu = &f.fuselage;
    if fu.low_method != "odli" {
        return Err(r.err(
            "fuselage.low_method",
            "only \"odli\" (the thesis's linear extrapolation) is supported",
        ));
    }
    let (ha, hb) = (
        r.axis(&fu.high_alpha, "fuselage.high_alpha", "rad")?,
        r.axis(&fu.high_beta, "fuselage.high_beta", "rad")?,
    );
    let (la, lb) = (
        r.axis(&fu.low_alpha, "fuselage.low_alpha", "rad")?,
        r.axis(&fu.low_beta, "fuselage.low_beta", "rad")?,
    );
    let asw = r.positive(&fu.alpha_switch, "fuselage.alpha_switch", "rad")?;
    let bsw = r.positive(&fu.beta_switch, "fuselage.beta_switch", "rad")?;
    let fuselage = FuselageParams {
        location: station(r, &fu.fs, &fu.bl, &fu.wl, cg, "fuselage")?,
        lift: split(r, &fu.lift, &ha, &la, asw, "ft2", "fuselage.lift")?,
        drag: split(r, &fu.drag, &ha, &la, asw, "ft2", "fuselage.drag")?,
        pitch: split(r, &fu.pitch, &ha, &la, asw, "ft3", "fuselage.pitch")?,
        side: split(r, &fu.side, &hb, &lb, bsw, "ft2", "fuselage.side")?,
        roll: split(r, &fu.roll, &hb, &lb, bsw, "ft3", "fuselage.roll")?,
        yaw: split(r, &fu.yaw, &hb, &lb, bsw, "ft3", "fuselage.yaw")?,
    };

    // Tail rotor.
    let t = &f.tail_rotor;
    let sign = r.get(&t.rotation_sign, "tail_rotor.rotation_sign", "nd")?;
    if sign != 1.0 && sign != -1.0 {
        return Err(r.err("tail_rotor.rotation_sign", "must be +1 or −1"));
    }
    // Recorded and unit-checked, not used: its meaning is not printed.
    r.get(&t.pitch_bias, "tail_rotor.pitch_bias", "rad")?;
    let tail_rotor = TailRotorParams {
        location: station(r, &t.fs, &t.bl, &t.wl, cg, "tail_rotor")?,
        rotor_from_body: Mat3::child_from_parent_x(r.get(
            &t.rotation_about_x,
            "tail_rotor.rotation_about_x",
            "rad",
        )?),
        blades: r.count(&t.blades, "tail_rotor.blades", 2)? as f64,
        radius: r.positive(&t.radius, "tail_rotor.radius", "ft")?,
        chord: r.positive(&t.chord, "tail_rotor.chord", "ft")?,
        omega: r.positive(&t.rotor_speed, "tail_rotor.rotor_speed", "rad/s")?,
        lift_slope: r.positive(&t.lift_slope, "tail_rotor.lift_slope", "1/rad")?,
        twist: r.get(&t.twist, "tail_rotor.twist", "rad")?,
        tip_loss: r.positive(&t.tip_loss, "tail_rotor.tip_loss", "nd")?,
        tan_delta3: r.get(&t.tan_delta3, "tail_rotor.tan_delta3", "nd")?,
        coning_per_thrust: r.non_negative(
            &t.coning_per_thrust,
            "tail_rotor.coning_per_thrust",
            "rad/lb",
        )?,
        drag_poly: [
            r.get(&t.drag_d0, "tail_rotor.drag_d0", "nd")?,
            r.get(&t.drag_d1, "tail_rotor.drag_d1", "1/rad")?,
            r.get(&t.drag_d2, "tail_rotor.drag_d2", "1/rad2")?,
        ],
        blockage_low: r.non_negative(&t.blockage_low, "tail_rotor.blockage_low", "nd")?,
        blockage_high: r.non_negative(&t.blockage_high, "tail_rotor.blockage_high", "nd")?,
        blockage_speed: r.positive(&t.blockage_speed, "tail_rotor.blockage_speed", "ft/s")?,
        rotation_sign: sign,
    };

    // Controls.
    let c = &f.controls;
    let (lat, lat_t) = axis_rig(r, &c.lateral, "controls.lateral")?;
    let (lon, lon_t) = axis_rig(r, &c.longitudinal, "controls.longitudinal")?;
    let (col, col_t) = axis_rig(r, &c.collective, "controls.collective")?;
    let (ped, ped_t) = axis_rig(r, &c.pedal, "controls.pedal")?;

    let i = &f.initial;
    let ic = InitialCondition {
        airspeed: r.non_negative(&i.airspeed, "initial.airspeed", "ft/s")?,
        altitude: r.get(&i.altitude, "initial.altitude", "ft")?,
        pitch: r.get(&i.pitch, "initial.pitch", "rad")?,
        roll: r.get(&i.roll, "initial.roll", "rad")?,
        heading: r.get(&i.heading, "initial.heading", "rad")?,
        coning: r.get(&i.coning, "initial.coning", "rad")?,
        inflow: r.get(&i.inflow, "initial.inflow", "nd")?,
    };
    let inflow = UniformMomentum {
        time_constant: r.positive(&f.inflow.time_constant, "inflow.time_constant", "s")?,
        gef1: r.non_negative(&f.inflow.gef1, "inflow.gef1", "nd")?,
        gef2: r.non_negative(&f.inflow.gef2, "inflow.gef2", "nd")?,
        skew: f.inflow.skew,
    };
    let drivetrain = match &f.drivetrain {
        DrivetrainCfg::Governed => Drivetrain::Governed,
        DrivetrainCfg::FreeWheel {
            engine_torque,
            inertia,
        } => Drivetrain::FreeWheel {
            engine_torque: r.get(engine_torque, "drivetrain.engine_torque", "ft*lb")?,
            inertia: r.non_negative(inertia, "drivetrain.inertia", "slug*ft2")?,
        },
    };
    let steps_per_rev = r.count(&f.integration.steps_per_rev, "integration.steps_per_rev", 4)?;
    let e = &f.environment;
    Ok(Params {
        name: f.meta.name.clone(),
        gravity: g,
        fuselage_mass,
        inertia,
        htail: surface(r, &f.horizontal_tail, cg, "horizontal_tail")?,
        vtail: surface(r, &f.vertical_tail, cg, "vertical_tail")?,
        rotor,
        rotor_model: Rotor::BladeElement,
        fuselage,
        tail_rotor,
        inflow,
        interference: Interference {
            fuselage: interference(r, &f.interference.fuselage, "interference.fuselage")?,
            htail: interference(
                r,
                &f.interference.horizontal_tail,
                "interference.horizontal_tail",
            )?,
            vtail: interference(
                r,
                &f.interference.vertical_tail,
                "interference.vertical_tail",
            )?,
            tail_rotor: interference(r, &f.interference.tail_rotor, "interference.tail_rotor")?,
        },
        rigging: Rigging { lat, lon, col, ped },
        yaw_filter: SecondOrderFilter {
            zeta: r.positive(&c.yaw_filter_damping, "controls.yaw_filter_damping", "nd")?,
            omega: r.positive(
                &c.yaw_filter_frequency,
                "controls.yaw_filter_frequency",
                "rad/s",
            )?,
        },
        drivetrain,
        steps_per_rev,
        ground_altitude: r.get(&e.ground_altitude, "environment.ground_altitude", "ft")?,
        wind_ned: Vec3::new(
            r.get(&e.wind_north, "environment.wind_north", "ft/s")?,
            r.get(&e.wind_east, "environment.wind_east", "ft/s")?,
            r.get(&e.wind_down, "environment.wind_down", "ft/s")?,
        ),
        physics: Physics::default(),
        trim: Stick {
            lat: lat_t,
            lon: lon_t,
            col: col_t,
            ped: ped_t,
        },
        initial: ic,
        engines: EngineLimits {
            count: r.count(&f.engines.count, "engines.count", 1)?,
            takeoff_hp: r.positive(&f.engines.takeoff, "engines.takeoff", "hp")?,
            intermediate_hp: r.positive(&f.engines.intermediate, "engines.intermediate", "hp")?,
            max_continuous_hp: r.positive(
                &f.engines.max_continuous,
                "engines.max_continuous",
                "hp",
            )?,
            installation_efficiency: r.positive(
                &f.engines.installation_efficiency,
                "engines.installation_efficiency",
                "nd",
            )?,
        },
    })
}
