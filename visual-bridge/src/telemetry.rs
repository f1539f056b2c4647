//! The Zenoh payloads: compact little-endian records with a magic number
//! and version, laid out in docs/TELEMETRY.md, and a JSON form for humans.
//! Decoders check length and magic and return typed errors.

use rotorlab_wire::{Health, SimState};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// "RLS2": state record, version 2 (version 1 had no load factor).
pub const STATE_MAGIC: u32 = u32::from_le_bytes(*b"RLS2");
/// "RLH1": health record, version 1.
pub const HEALTH_MAGIC: u32 = u32::from_le_bytes(*b"RLH1");
/// "RLP1": remote pilot input, version 1.
pub const PILOT_MAGIC: u32 = u32::from_le_bytes(*b"RLP1");

pub const STATE_LEN: usize = 360;
pub const HEALTH_LEN: usize = 104;
pub const PILOT_LEN: usize = 72;

#[derive(Debug, Error, PartialEq)]
pub enum DecodeError {
    #[error("{what}: {len} bytes, expected {expected}")]
    Length {
        what: &'static str,
        len: usize,
        expected: usize,
    },
    #[error("{what}: magic {found:#010x}, expected {expected:#010x} (another format or version)")]
    Magic {
        what: &'static str,
        found: u32,
        expected: u32,
    },
    #[error("{what}: not JSON of the expected shape: {reason}")]
    Json { what: &'static str, reason: String },
}

/// Payload encoding on the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Encoding {
    Compact,
    Json,
}

struct Out(Vec<u8>);
impl Out {
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64s(&mut self, v: &[f64]) {
        v.iter().for_each(|x| self.f64(*x));
    }
    fn f32s(&mut self, v: &[f64]) {
        v.iter()
            .for_each(|x| self.0.extend_from_slice(&(*x as f32).to_le_bytes()));
    }
}

struct In<'a>(&'a [u8], usize);
impl In<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut b = [0u8; N];
        b.copy_from_slice(&self.0[self.1..self.1 + N]);
        self.1 += N;
        b
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take())
    }
    fn f64s<const N: usize>(&mut self) -> [f64; N] {
        std::array::from_fn(|_| self.f64())
    }
    fn f32s<const N: usize>(&mut self) -> [f64; N] {
        std::array::from_fn(|_| f32::from_le_bytes(self.take()) as f64)
    }
}

fn check(b: &[u8], what: &'static str, expected: usize, magic: u32) -> Result<(), DecodeError> {
    if b.len() != expected {
        return Err(DecodeError::Length {
            what,
            len: b.len(),
            expected,
        });
    }
    let found = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    if found != magic {
        return Err(DecodeError::Magic {
            what,
            found,
            expected: magic,
        });
    }
    Ok(())
}

/// What a remote consumer gets of each frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateRecord {
    pub flags: u32,
    pub epoch: u32,
    pub frame: u64,
    pub time_s: f64,
    pub position_ned_ft: [f64; 3],
    pub quat_earth_from_body: [f64; 4],
    pub velocity_body_fps: [f64; 3],
    pub rates_body_rps: [f64; 3],
    pub euler_rad: [f64; 3],
    pub airspeed_fps: f64,
    pub stick_in: [f64; 4],
    pub swashplate_rad: [f64; 4],
    pub rotor_thrust_lb: f64,
    pub shaft_power_ftlbps: f64,
    pub blades: u32,
    /// Per blade (first 8), single precision on the compact wire.
    pub flap_rad: [f64; 8],
    pub lag_rad: [f64; 8],
    pub azimuth_rad: [f64; 8],
    /// CLOCK_MONOTONIC when the model published the frame (ns): latency
    /// for consumers on the same machine.
    pub publish_ns: u64,
    /// The accelerometer's normal load factor (g; 1 in level flight).
    pub load_factor_g: f64,
}

impl StateRecord {
    pub fn of(s: &SimState) -> StateRecord {
        StateRecord {
            flags: s.flags,
            epoch: s.epoch,
            frame: s.frame,
            time_s: s.time_s,
            position_ned_ft: s.position_ned_ft,
            quat_earth_from_body: s.quat_earth_from_body,
            velocity_body_fps: s.velocity_body_fps,
            rates_body_rps: s.rates_body_rps,
            euler_rad: s.euler_rad,
            airspeed_fps: s.airspeed_fps,
            stick_in: s.stick_in,
            swashplate_rad: s.swashplate_rad,
            rotor_thrust_lb: s.rotor_thrust_lb,
            shaft_power_ftlbps: s.shaft_power_ftlbps,
            blades: s.blades,
            flap_rad: s.flap_rad,
            lag_rad: s.lag_rad,
            azimuth_rad: s.azimuth_rad,
            publish_ns: s.publish_ns,
            load_factor_g: s.load_factor_g,
        }
    }

    pub fn encode(&self, e: Encoding) -> Vec<u8> {
        match e {
            Encoding::Json => serde_json::to_vec(self).unwrap_or_default(),
            Encoding::Compact => {
                let mut o = Out(Vec::with_capacity(STATE_LEN));
                o.u32(STATE_MAGIC);
                o.u32(self.flags);
                o.u64(self.frame);
                o.f64(self.time_s);
                o.f64s(&self.position_ned_ft);
                o.f64s(&self.quat_earth_from_body);
                o.f64s(&self.velocity_body_fps);
                o.f64s(&self.rates_body_rps);
                o.f64s(&self.euler_rad);
                o.f64(self.airspeed_fps);
                o.f64s(&self.stick_in);
                o.f64s(&self.swashplate_rad);
                o.f64(self.rotor_thrust_lb);
                o.f64(self.shaft_power_ftlbps);
                o.u32(self.blades);
                o.u32(self.epoch);
                o.f32s(&self.flap_rad);
                o.f32s(&self.lag_rad);
                o.f32s(&self.azimuth_rad);
                o.u64(self.publish_ns);
                o.f64(self.load_factor_g);
                o.0
            }
        }
    }

    /// Decode either form: JSON starts with `{`.
    pub fn decode(b: &[u8]) -> Result<StateRecord, DecodeError> {
        if b.first() == Some(&b'{') {
            return serde_json::from_slice(b).map_err(|e| DecodeError::Json {
                what: "state",
                reason: e.to_string(),
            });
        }
        check(b, "state", STATE_LEN, STATE_MAGIC)?;
        let mut i = In(b, 4);
        let flags = i.u32();
        let frame = i.u64();
        let time_s = i.f64();
        let position_ned_ft = i.f64s();
        let quat_earth_from_body = i.f64s();
        let velocity_body_fps = i.f64s();
        let rates_body_rps = i.f64s();
        let euler_rad = i.f64s();
        let airspeed_fps = i.f64();
        let stick_in = i.f64s();
        let swashplate_rad = i.f64s();
        let rotor_thrust_lb = i.f64();
        let shaft_power_ftlbps = i.f64();
        let blades = i.u32();
        let epoch = i.u32();
        Ok(StateRecord {
            flags,
            epoch,
            frame,
            time_s,
            position_ned_ft,
            quat_earth_from_body,
            velocity_body_fps,
            rates_body_rps,
            euler_rad,
            airspeed_fps,
            stick_in,
            swashplate_rad,
            rotor_thrust_lb,
            shaft_power_ftlbps,
            blades,
            flap_rad: i.f32s(),
            lag_rad: i.f32s(),
            azimuth_rad: i.f32s(),
            publish_ns: i.u64(),
            load_factor_g: i.f64(),
        })
    }
}

/// Health, as published once a second.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HealthRecord {
    pub frame: u64,
    pub wall_s: f64,
    pub frame_time_p50_us: f64,
    pub frame_time_p99_us: f64,
    pub frame_time_max_us: f64,
    pub lateness_p99_us: f64,
    pub overruns: u64,
    pub pilot_loss_events: u64,
    pub rejected_inputs: u64,
    pub clamped_inputs: u64,
    pub realtime_factor: f64,
    /// Frames the bridge dropped (it could not keep up).
    pub bridge_dropped_frames: u64,
    pub pilot_lost: u32,
    pub lockstep: u32,
}

impl HealthRecord {
    pub fn of(h: &Health, dropped: u64) -> HealthRecord {
        HealthRecord {
            frame: h.frame,
            wall_s: h.wall_s,
            frame_time_p50_us: h.frame_time_p50_us,
            frame_time_p99_us: h.frame_time_p99_us,
            frame_time_max_us: h.frame_time_max_us,
            lateness_p99_us: h.lateness_p99_us,
            overruns: h.overruns,
            pilot_loss_events: h.pilot_loss_events,
            rejected_inputs: h.rejected_inputs,
            clamped_inputs: h.clamped_inputs,
            realtime_factor: h.realtime_factor,
            bridge_dropped_frames: dropped,
            pilot_lost: h.pilot_lost,
            lockstep: h.lockstep,
        }
    }

    pub fn encode(&self, e: Encoding) -> Vec<u8> {
        match e {
            Encoding::Json => serde_json::to_vec(self).unwrap_or_default(),
            Encoding::Compact => {
                let mut o = Out(Vec::with_capacity(HEALTH_LEN));
                o.u32(HEALTH_MAGIC);
                o.u32(self.pilot_lost | (self.lockstep << 1));
                o.u64(self.frame);
                o.f64s(&[
                    self.wall_s,
                    self.frame_time_p50_us,
                    self.frame_time_p99_us,
                    self.frame_time_max_us,
                    self.lateness_p99_us,
                ]);
                o.u64(self.overruns);
                o.u64(self.pilot_loss_events);
                o.u64(self.rejected_inputs);
                o.u64(self.clamped_inputs);
                o.f64(self.realtime_factor);
                o.u64(self.bridge_dropped_frames);
                o.0
            }
        }
    }

    pub fn decode(b: &[u8]) -> Result<HealthRecord, DecodeError> {
        if b.first() == Some(&b'{') {
            return serde_json::from_slice(b).map_err(|e| DecodeError::Json {
                what: "health",
                reason: e.to_string(),
            });
        }
        check(b, "health", HEALTH_LEN, HEALTH_MAGIC)?;
        let mut i = In(b, 4);
        let bits = i.u32();
        let frame = i.u64();
        let [wall_s, frame_time_p50_us, frame_time_p99_us, frame_time_max_us, lateness_p99_us] =
            i.f64s();
        Ok(HealthRecord {
            frame,
            wall_s,
            frame_time_p50_us,
            frame_time_p99_us,
            frame_time_max_us,
            lateness_p99_us,
            overruns: i.u64(),
            pilot_loss_events: i.u64(),
            rejected_inputs: i.u64(),
            clamped_inputs: i.u64(),
            realtime_factor: i.f64(),
            bridge_dropped_frames: i.u64(),
            pilot_lost: bits & 1,
            lockstep: (bits >> 1) & 1,
        })
    }
}

/// A pilot input from a remote station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PilotRecord {
    /// The frame it answers (the remote station saw this state).
    pub frame: u64,
    pub time_s: f64,
    /// Inches from trim: lat, lon, col, ped.
    pub stick_in: [f64; 4],
    pub buttons: u32,
    pub epoch: u32,
    pub seq: u64,
}

impl PilotRecord {
    pub fn encode(&self, e: Encoding) -> Vec<u8> {
        match e {
            Encoding::Json => serde_json::to_vec(self).unwrap_or_default(),
            Encoding::Compact => {
                let mut o = Out(Vec::with_capacity(PILOT_LEN));
                o.u32(PILOT_MAGIC);
                o.u32(self.buttons);
                o.u64(self.frame);
                o.f64(self.time_s);
                o.f64s(&self.stick_in);
                o.u32(self.epoch);
                o.u32(0);
                o.u64(self.seq);
                o.0
            }
        }
    }

    pub fn decode(b: &[u8]) -> Result<PilotRecord, DecodeError> {
        if b.first() == Some(&b'{') {
            return serde_json::from_slice(b).map_err(|e| DecodeError::Json {
                what: "pilot",
                reason: e.to_string(),
            });
        }
        check(b, "pilot", PILOT_LEN, PILOT_MAGIC)?;
        let mut i = In(b, 4);
        let buttons = i.u32();
        let frame = i.u64();
        let time_s = i.f64();
        let stick_in = i.f64s();
        let epoch = i.u32();
        let _ = i.u32();
        Ok(PilotRecord {
            frame,
            time_s,
            stick_in,
            buttons,
            epoch,
            seq: i.u64(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> SimState {
        let mut s = SimState::zeroed();
        s.frame = 42;
        s.time_s = 0.5;
        s.position_ned_ft = [1.0, -2.0, -500.0];
        s.blades = 4;
        s.flap_rad[3] = 0.125;
        s.stick_in = [4.7, 4.3, 10.5, 2.6];
        s.load_factor_g = 1.25;
        s
    }

    #[test]
    fn compact_records_have_the_documented_length_and_round_trip() {
        let r = StateRecord::of(&state());
        let b = r.encode(Encoding::Compact);
        assert_eq!(b.len(), STATE_LEN);
        assert_eq!(StateRecord::decode(&b).unwrap(), r);
        let j = r.encode(Encoding::Json);
        assert_eq!(StateRecord::decode(&j).unwrap(), r);
        let h = HealthRecord::of(&Health::default(), 3);
        let b = h.encode(Encoding::Compact);
        assert_eq!(b.len(), HEALTH_LEN);
        assert_eq!(HealthRecord::decode(&b).unwrap(), h);
        let p = PilotRecord {
            frame: 7,
            time_s: 0.1,
            stick_in: [0.5, 0.0, -0.25, 0.0],
            buttons: 1,
            epoch: 0,
            seq: 9,
        };
        let b = p.encode(Encoding::Compact);
        assert_eq!(b.len(), PILOT_LEN);
        assert_eq!(PilotRecord::decode(&b).unwrap(), p);
    }

    #[test]
    fn truncated_or_foreign_payloads_are_refused() {
        let b = StateRecord::of(&state()).encode(Encoding::Compact);
        assert!(matches!(
            StateRecord::decode(&b[..100]),
            Err(DecodeError::Length { .. })
        ));
        let mut v1 = b[..352].to_vec();
        v1[..4].copy_from_slice(b"RLS1");
        assert!(matches!(
            StateRecord::decode(&v1),
            Err(DecodeError::Length { .. })
        ));
        let mut bad = b.clone();
        bad[0] = b'X';
        assert!(matches!(
            StateRecord::decode(&bad),
            Err(DecodeError::Magic { .. })
        ));
        assert!(StateRecord::decode(b"{\"frame\": 1}").is_err());
    }
}
