//! The payloads. Each is `#[repr(C)]`, holds no pointers and is copied
//! into shared memory as it is. Angles are radians, lengths feet, forces
//! pounds; field names carry the unit. The iceoryx2 type name carries the
//! wire version, so a process built against another layout cannot open the
//! service and get garbage.

use iceoryx2::prelude::ZeroCopySend;
use sim_core::state::MAX_BLADES;

/// Axis order of every stick array: lateral, longitudinal, collective, pedal.
pub const STICK_AXES: [&str; 4] = ["lat", "lon", "col", "ped"];

/// One pilot sample. The stick is the pilot's input in inches *added to the
/// trim position* (the thesis's `Xa`, `Xb`, `Xc`, `Xp` with the trim offsets
/// `Xatrm`… kept apart), so a centred joystick flies the trim.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("rotorlab::PilotInput::v1")]
pub struct PilotInput {
    /// Counts up from 0 for each station run.
    pub seq: u64,
    /// The sim frame this input is for (the state frame it answers).
    pub frame: u64,
    /// CLOCK_MONOTONIC when the stick was sampled (ns), for latency.
    pub sample_ns: u64,
    /// Sim time of `frame` (s).
    pub time_s: f64,
    /// Pilot input in inches from trim: lat, lon, col, ped.
    pub stick_in: [f64; 4],
    /// Button bits ([`buttons`]); informational.
    pub buttons: u32,
    /// Which source produced it ([`InputSource`] as u32).
    pub source: u32,
    /// The state epoch this input answers (bumped by reset and restore).
    pub epoch: u32,
    pub _pad: u32,
}

/// Button bits of [`PilotInput::buttons`].
pub mod buttons {
    pub const TRIM_RELEASE: u32 = 1 << 0;
    pub const BEEP_FWD: u32 = 1 << 1;
    pub const BEEP_AFT: u32 = 1 << 2;
    pub const BEEP_LEFT: u32 = 1 << 3;
    pub const BEEP_RIGHT: u32 = 1 << 4;
}

/// Where a pilot input came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum InputSource {
    Script = 1,
    Replay = 2,
    Joystick = 3,
    Constant = 4,
    Remote = 5,
}

/// Bits of [`SimState::flags`].
pub mod flags {
    /// No pilot input for longer than the timeout: the last valid input is held.
    pub const PILOT_LOST: u32 = 1 << 0;
    /// The model is frozen (time does not advance).
    pub const FROZEN: u32 = 1 << 1;
    /// The last input received was rejected (NaN or infinite).
    pub const INPUT_REJECTED: u32 = 1 << 2;
    /// The last input received was clamped to the stops.
    pub const INPUT_CLAMPED: u32 = 1 << 3;
    /// A step failed (diverging state); the model holds the last good state.
    pub const DIVERGED: u32 = 1 << 4;
    /// The last state of the run; subscribers may exit.
    pub const END: u32 = 1 << 5;
    /// The model runs lock-step with the pilot.
    pub const LOCKSTEP: u32 = 1 << 6;
    /// The rotor surrogate (a rotor map) is read beyond its table at this
    /// state: it holds its edge values, so the rotor is extrapolated.
    pub const ROTOR_OFF_TABLE: u32 = 1 << 7;
}

/// The model's state at the start of a frame, with the controls that were
/// applied over the step that led here (the stick is a zero-order hold, so
/// they are also the controls in effect now, until the next input).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("rotorlab::SimState::v2")]
pub struct SimState {
    pub frame: u64,
    /// Bumped by reset and restore, so stations can rebase their scripts.
    pub epoch: u32,
    /// [`flags`] bits.
    pub flags: u32,
    pub time_s: f64,
    pub dt_s: f64,
    /// Sim time at which the current epoch began (s).
    pub epoch_time_s: f64,
    pub position_ned_ft: [f64; 3],
    pub velocity_body_fps: [f64; 3],
    pub rates_body_rps: [f64; 3],
    /// Roll, pitch, yaw (rad).
    pub euler_rad: [f64; 3],
    /// earth_from_body rotation as w, x, y, z.
    pub quat_earth_from_body: [f64; 4],
    /// Earth-axis velocity (ft/s), north, east, down.
    pub velocity_ned_fps: [f64; 3],
    /// True airspeed (ft/s), no wind.
    pub airspeed_fps: f64,
    /// Normal load factor: the specific force along −z (body) over g, what
    /// an accelerometer at the cg reads (1 in level flight).
    pub load_factor_g: f64,
    /// Total stick (trim + pilot) clamped to the stops (in).
    pub stick_in: [f64; 4],
    /// The pilot input applied (in from trim).
    pub pilot_in: [f64; 4],
    /// Trim offsets (in).
    pub trim_in: [f64; 4],
    /// Collective, a1s, b1s, tail-rotor collective (rad).
    pub swashplate_rad: [f64; 4],
    /// Tip-path-plane coning, longitudinal (aft +), lateral (right +) (rad).
    pub tpp_rad: [f64; 3],
    pub inflow_ratio: f64,
    pub rotor_thrust_lb: f64,
    pub shaft_torque_ftlb: f64,
    pub shaft_power_ftlbps: f64,
    pub tail_rotor_thrust_lb: f64,
    pub rotor_speed_rps: f64,
    /// Blade forces on the hub and moment about it (body axes).
    pub hub_force_lb: [f64; 3],
    pub hub_moment_ftlb: [f64; 3],
    pub blades: u32,
    pub _pad: u32,
    pub flap_rad: [f64; MAX_BLADES],
    pub lag_rad: [f64; MAX_BLADES],
    pub azimuth_rad: [f64; MAX_BLADES],
    /// Tip positions from the cg, body axes (ft).
    pub tip_body_ft: [[f64; 3]; MAX_BLADES],
    /// Hub position from the cg, body axes (ft).
    pub hub_body_ft: [f64; 3],
    /// Tail-rotor hub position from the cg, body axes (ft).
    pub tail_rotor_body_ft: [f64; 3],
    /// `seq` and `sample_ns` of the pilot input applied (0 if none yet).
    pub input_seq: u64,
    pub input_sample_ns: u64,
    /// CLOCK_MONOTONIC when this state was published (ns).
    pub publish_ns: u64,
    pub pilot_loss_events: u64,
    pub rejected_inputs: u64,
    pub clamped_inputs: u64,
    /// Inputs applied one or more frames after the frame they were for.
    pub late_inputs: u64,
    pub overruns: u64,
}

/// What a command asks the model to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum CommandKind {
    Freeze = 1,
    Run = 2,
    /// Re-trim at `speed_kt`, `altitude_ft` and restart the epoch.
    Reset = 3,
    /// Keep a snapshot in `slot`.
    Save = 4,
    /// Go back to the snapshot in `slot`.
    Restore = 5,
    Quit = 6,
}

impl TryFrom<u32> for CommandKind {
    type Error = u32;
    fn try_from(v: u32) -> Result<Self, u32> {
        Ok(match v {
            1 => CommandKind::Freeze,
            2 => CommandKind::Run,
            3 => CommandKind::Reset,
            4 => CommandKind::Save,
            5 => CommandKind::Restore,
            6 => CommandKind::Quit,
            other => return Err(other),
        })
    }
}

/// A command to the model process.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("rotorlab::SimCommand::v1")]
pub struct SimCommand {
    pub seq: u64,
    /// [`CommandKind`] as u32; unknown values are refused and counted.
    pub kind: u32,
    pub slot: u32,
    pub speed_kt: f64,
    pub altitude_ft: f64,
}

impl SimCommand {
    pub fn new(kind: CommandKind) -> SimCommand {
        SimCommand {
            seq: 0,
            kind: kind as u32,
            slot: 0,
            speed_kt: 0.0,
            altitude_ft: 0.0,
        }
    }
}

/// The model's timing and fault counters, published every second.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("rotorlab::Health::v1")]
pub struct Health {
    pub frame: u64,
    /// Wall time since the loop started (s).
    pub wall_s: f64,
    /// Compute time of a frame (step + publish), over the whole run (µs).
    pub frame_time_p50_us: f64,
    pub frame_time_p99_us: f64,
    pub frame_time_max_us: f64,
    /// How late the loop woke after each deadline (µs); real time only.
    pub lateness_p50_us: f64,
    pub lateness_p99_us: f64,
    pub lateness_max_us: f64,
    /// Frames that finished after the next frame's deadline.
    pub overruns: u64,
    pub pilot_loss_events: u64,
    pub pilot_lost: u32,
    pub lockstep: u32,
    pub rejected_inputs: u64,
    pub clamped_inputs: u64,
    pub late_inputs: u64,
    pub unknown_commands: u64,
    /// Pilot sample to model wake-up (µs), measured in unpaced lock-step
    /// (`--afap`), where the model is waiting when the input lands; 0
    /// otherwise.
    pub input_hop_p50_us: f64,
    pub input_hop_p99_us: f64,
    /// Frames stepped since the start.
    pub frames_stepped: u64,
    /// Sim time over wall time.
    pub realtime_factor: f64,
}

impl SimState {
    /// All zeros: a placeholder before the first frame.
    pub fn zeroed() -> SimState {
        SimState {
            frame: 0,
            epoch: 0,
            flags: 0,
            time_s: 0.0,
            dt_s: 0.0,
            epoch_time_s: 0.0,
            position_ned_ft: [0.0; 3],
            velocity_body_fps: [0.0; 3],
            rates_body_rps: [0.0; 3],
            euler_rad: [0.0; 3],
            quat_earth_from_body: [1.0, 0.0, 0.0, 0.0],
            velocity_ned_fps: [0.0; 3],
            airspeed_fps: 0.0,
            load_factor_g: 0.0,
            stick_in: [0.0; 4],
            pilot_in: [0.0; 4],
            trim_in: [0.0; 4],
            swashplate_rad: [0.0; 4],
            tpp_rad: [0.0; 3],
            inflow_ratio: 0.0,
            rotor_thrust_lb: 0.0,
            shaft_torque_ftlb: 0.0,
            shaft_power_ftlbps: 0.0,
            tail_rotor_thrust_lb: 0.0,
            rotor_speed_rps: 0.0,
            hub_force_lb: [0.0; 3],
            hub_moment_ftlb: [0.0; 3],
            blades: 0,
            _pad: 0,
            flap_rad: [0.0; MAX_BLADES],
            lag_rad: [0.0; MAX_BLADES],
            azimuth_rad: [0.0; MAX_BLADES],
            tip_body_ft: [[0.0; 3]; MAX_BLADES],
            hub_body_ft: [0.0; 3],
            tail_rotor_body_ft: [0.0; 3],
            input_seq: 0,
            input_sample_ns: 0,
            publish_ns: 0,
            pilot_loss_events: 0,
            rejected_inputs: 0,
            clamped_inputs: 0,
            late_inputs: 0,
            overruns: 0,
        }
    }

    pub fn has(&self, flag: u32) -> bool {
        self.flags & flag != 0
    }
}

impl PilotInput {
    pub fn new(frame: u64, time_s: f64, stick_in: [f64; 4], source: InputSource) -> PilotInput {
        PilotInput {
            seq: 0,
            frame,
            sample_ns: 0,
            time_s,
            stick_in,
            buttons: 0,
            source: source as u32,
            epoch: 0,
            _pad: 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_have_no_hidden_padding() {
        // Every field is 8-byte aligned or paired, so the size is the sum.
        assert_eq!(std::mem::size_of::<PilotInput>(), 8 * 8 + 16);
        assert_eq!(std::mem::size_of::<SimCommand>() % 8, 0);
        assert_eq!(std::mem::align_of::<SimState>(), 8);
    }

    #[test]
    fn unknown_command_kinds_are_refused() {
        assert_eq!(CommandKind::try_from(3), Ok(CommandKind::Reset));
        assert_eq!(CommandKind::try_from(99), Err(99));
    }
}
