//! What the bridge logs to Rerun, and the layout it ships with it.
//!
//! Frames: `world` is the earth frame, north-east-down (FRD in Rerun's
//! terms); `world/vehicle` carries the `world_from_body` transform, and
//! everything under it is in body axes (x forward, y right, z down) from
//! the centre of gravity, in feet. Time series live under `plots/<group>`,
//! one group per view, units in the names. Every row is on two timelines:
//! `sim_time` (s) and `frame`.

use rerun::blueprint::{Blueprint, ContainerLike, Grid, Horizontal, Spatial3DView, TimeSeriesView};
use rerun::RecordingStream;
use rotorlab_wire::types::flags;
use rotorlab_wire::{Health, SimState};
use std::collections::VecDeque;

/// Geometry the state does not carry, from the vehicle config.
#[derive(Debug, Clone, Copy)]
pub struct Geometry {
    pub rotor_radius_ft: f64,
    pub tail_rotor_radius_ft: f64,
}

/// The time-series groups, each a view in the layout.
pub const GROUPS: [&str; 8] = [
    "attitude",
    "rates",
    "flight",
    "stick",
    "swashplate",
    "flapping",
    "rotor",
    "health",
];

/// Trail points kept (one every `TRAIL_EVERY` frames).
const TRAIL_LEN: usize = 2000;
const TRAIL_EVERY: u64 = 4;

pub struct Scene {
    rec: RecordingStream,
    geometry: Geometry,
    static_done: bool,
    trail: VecDeque<[f32; 3]>,
}

fn v3(a: [f64; 3]) -> [f32; 3] {
    [a[0] as f32, a[1] as f32, a[2] as f32]
}

fn circle(centre: [f64; 3], radius: f64, plane_xz: bool) -> Vec<[f32; 3]> {
    (0..=48)
        .map(|k| {
            let a = k as f64 / 48.0 * std::f64::consts::TAU;
            let (s, c) = a.sin_cos();
            if plane_xz {
                v3([centre[0] + radius * c, centre[1], centre[2] + radius * s])
            } else {
                v3([centre[0] + radius * c, centre[1] + radius * s, centre[2]])
            }
        })
        .collect()
}

/// The layout a recording opens with: the 3-D scene beside a grid of
/// time-series views, one per group.
pub fn blueprint() -> Blueprint {
    let plots: Vec<ContainerLike> = GROUPS
        .iter()
        .map(|g| {
            TimeSeriesView::new(*g)
                .with_origin(format!("plots/{g}"))
                .into()
        })
        .collect();
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("vehicle").with_origin("world").into(),
        Grid::new(plots).into(),
    ]))
}

impl Scene {
    pub fn new(rec: RecordingStream, geometry: Geometry) -> Scene {
        Scene {
            rec,
            geometry,
            static_done: false,
            trail: VecDeque::new(),
        }
    }

    pub fn recording(&self) -> &RecordingStream {
        &self.rec
    }

    fn statics(&mut self, s: &SimState) -> rerun::RecordingStreamResult<()> {
        let r = &self.rec;
        r.log_static("world", &rerun::ViewCoordinates::FRD())?;
        // A schematic airframe: the PSH fuselage is about 50 ft nose to tail
        // rotor; an ellipsoid for the cabin, a line for the boom.
        r.log_static(
            "world/vehicle/fuselage",
            &rerun::Ellipsoids3D::from_centers_and_half_sizes(
                [(2.0, 0.0, 1.5)],
                [(14.0, 4.0, 4.5)],
            )
            .with_colors([rerun::Color::from_rgb(90, 110, 130)]),
        )?;
        let hub = s.hub_body_ft;
        let tr = s.tail_rotor_body_ft;
        r.log_static(
            "world/vehicle/tail_boom",
            &rerun::LineStrips3D::new([vec![v3([-10.0, 0.0, 1.0]), v3(tr)]]).with_radii([0.6]),
        )?;
        r.log_static(
            "world/vehicle/rotor/disc",
            &rerun::LineStrips3D::new([circle(hub, self.geometry.rotor_radius_ft, false)])
                .with_colors([rerun::Color::from_rgb(150, 150, 150)]),
        )?;
        r.log_static(
            "world/vehicle/tail_rotor",
            &rerun::LineStrips3D::new([circle(tr, self.geometry.tail_rotor_radius_ft, true)])
                .with_colors([rerun::Color::from_rgb(200, 120, 40)]),
        )?;
        blueprint().send(r, rerun::blueprint::BlueprintActivation::default())?;
        self.static_done = true;
        Ok(())
    }

    /// Log one frame.
    pub fn state(&mut self, s: &SimState) -> rerun::RecordingStreamResult<()> {
        if !self.static_done {
            self.statics(s)?;
        }
        let r = &self.rec;
        r.set_duration_secs("sim_time", s.time_s);
        r.set_time_sequence("frame", s.frame as i64);
        let q = s.quat_earth_from_body;
        r.log(
            "world/vehicle",
            &rerun::Transform3D::from_translation_rotation(
                v3(s.position_ned_ft),
                rerun::Quaternion::from_xyzw([q[1] as f32, q[2] as f32, q[3] as f32, q[0] as f32]),
            ),
        )?;
        let nb = (s.blades as usize).min(s.tip_body_ft.len());
        let blades: Vec<Vec<[f32; 3]>> = (0..nb)
            .map(|i| vec![v3(s.hub_body_ft), v3(s.tip_body_ft[i])])
            .collect();
        r.log(
            "world/vehicle/rotor/blades",
            &rerun::LineStrips3D::new(blades).with_radii([0.3]),
        )?;
        let p = s.position_ned_ft;
        let v = s.velocity_ned_fps;
        r.log(
            "world/velocity_quarter_second",
            &rerun::Arrows3D::from_vectors([v3([v[0] * 0.25, v[1] * 0.25, v[2] * 0.25])])
                .with_origins([v3(p)]),
        )?;
        if s.frame.is_multiple_of(TRAIL_EVERY) {
            self.trail.push_back(v3(p));
            if self.trail.len() > TRAIL_LEN {
                self.trail.pop_front();
            }
            r.log(
                "world/trail",
                &rerun::LineStrips3D::new([self.trail.iter().copied().collect::<Vec<_>>()]),
            )?;
        }
        let d = f64::to_degrees;
        let [phi, theta, psi] = s.euler_rad;
        let [pr, qr, rr] = s.rates_body_rps;
        let [lat, lon, col, ped] = s.stick_in;
        let [th0, a1s, b1s, thtr] = s.swashplate_rad;
        let [a0, a1, b1] = s.tpp_rad;
        let off_table = f64::from(u8::from(s.flags & flags::ROTOR_OFF_TABLE != 0));
        let series: [(&str, f64); 25] = [
            ("attitude/roll_deg", d(phi)),
            ("attitude/pitch_deg", d(theta)),
            ("attitude/yaw_deg", d(psi)),
            ("rates/p_dps", d(pr)),
            ("rates/q_dps", d(qr)),
            ("rates/r_dps", d(rr)),
            (
                "flight/airspeed_kt",
                s.airspeed_fps / sim_core::trim::KT_TO_FPS,
            ),
            ("flight/altitude_ft", -p[2]),
            ("flight/vertical_speed_fpm", -v[2] * 60.0),
            ("flight/nz_g", s.load_factor_g),
            ("stick/lat_in", lat),
            ("stick/lon_in", lon),
            ("stick/col_in", col),
            ("stick/ped_in", ped),
            ("swashplate/collective_deg", d(th0)),
            ("swashplate/a1s_deg", d(a1s)),
            ("swashplate/b1s_deg", d(b1s)),
            ("swashplate/tail_rotor_deg", d(thtr)),
            ("flapping/tpp_coning_deg", d(a0)),
            ("flapping/tpp_a1s_deg", d(a1)),
            ("flapping/tpp_b1s_deg", d(b1)),
            ("rotor/thrust_lb", s.rotor_thrust_lb),
            ("rotor/torque_ftlb", s.shaft_torque_ftlb),
            ("rotor/power_hp", s.shaft_power_ftlbps / 550.0),
            // 1 where a rotor map is read beyond its table.
            ("health/rotor_off_table", off_table),
        ];
        for (name, value) in series {
            r.log(format!("plots/{name}"), &rerun::Scalars::single(value))?;
        }
        for i in 0..nb.min(4) {
            r.log(
                format!("plots/flapping/flap{}_deg", i + 1),
                &rerun::Scalars::single(d(s.flap_rad[i])),
            )?;
        }
        Ok(())
    }

    /// Log the model's health and the bridge's own drop count.
    pub fn health(&mut self, h: &Health, dropped: u64) -> rerun::RecordingStreamResult<()> {
        let r = &self.rec;
        let series = [
            ("health/frame_time_p99_us", h.frame_time_p99_us),
            ("health/lateness_p99_us", h.lateness_p99_us),
            ("health/overruns", h.overruns as f64),
            ("health/pilot_loss_events", h.pilot_loss_events as f64),
            ("health/bridge_dropped_frames", dropped as f64),
        ];
        for (name, value) in series {
            r.log(format!("plots/{name}"), &rerun::Scalars::single(value))?;
        }
        Ok(())
    }
}
