//! Where the pilot's stick comes from. Every source answers one question:
//! given the state of frame n, what is the pilot input (inches from trim)
//! for the step that starts at frame n?

use rotorlab_wire::input_log::{InputLog, InputLogError};
use rotorlab_wire::types::InputSource;
use rotorlab_wire::SimState;
use sim_core::maneuver::Maneuver;
use sim_core::{ConfigError, Stick};
use std::path::Path;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SourceError {
    #[error(transparent)]
    Script(#[from] ConfigError),
    #[error(transparent)]
    Log(#[from] InputLogError),
    #[error("{0}")]
    Device(String),
}

/// A stick source.
pub trait StickSource {
    /// What goes in [`rotorlab_wire::PilotInput::source`].
    fn kind(&self) -> InputSource;
    /// Pilot input for the step starting at `state`, plus button bits.
    fn sample(&mut self, state: &SimState) -> Result<(Stick, u32), SourceError>;
    /// Sim time (s from the epoch start) after which the source has nothing
    /// more to say, if it ends.
    fn duration(&self) -> Option<f64> {
        None
    }
}

/// Sim time since the state's epoch began: the script clock. It restarts
/// on reset and restore, and a station that joins late picks up the
/// script where the flight is.
pub fn script_time(s: &SimState) -> f64 {
    s.time_s - s.epoch_time_s
}

/// A maneuver file, added to a held stick (as `rotorlab sim --script`).
pub struct ScriptSource {
    maneuver: Maneuver,
    base: Stick,
}

impl ScriptSource {
    pub fn load(path: &Path, base: Stick) -> Result<ScriptSource, SourceError> {
        Ok(ScriptSource {
            maneuver: Maneuver::load(path)?,
            base,
        })
    }
}

impl StickSource for ScriptSource {
    fn kind(&self) -> InputSource {
        InputSource::Script
    }
    fn sample(&mut self, s: &SimState) -> Result<(Stick, u32), SourceError> {
        Ok((self.base + self.maneuver.stick(script_time(s)), 0))
    }
    fn duration(&self) -> Option<f64> {
        self.maneuver.duration
    }
}

/// A recorded input log, frame by frame.
pub struct ReplaySource {
    log: InputLog,
}

impl ReplaySource {
    pub fn load(path: &Path) -> Result<ReplaySource, SourceError> {
        Ok(ReplaySource {
            log: InputLog::load(path)?,
        })
    }
    pub fn log(&self) -> &InputLog {
        &self.log
    }
}

impl StickSource for ReplaySource {
    fn kind(&self) -> InputSource {
        InputSource::Replay
    }
    fn sample(&mut self, s: &SimState) -> Result<(Stick, u32), SourceError> {
        let [lat, lon, col, ped] = self.log.at(s.frame);
        Ok((Stick { lat, lon, col, ped }, 0))
    }
    fn duration(&self) -> Option<f64> {
        let last = self.log.rows.last()?;
        let first = self.log.rows.first()?;
        Some(last.time_s - first.time_s)
    }
}

/// One stick held for ever. Values are passed on unchecked, NaN included:
/// this is also the fault-injection source that proves the model's guard.
pub struct HoldSource {
    pub stick: Stick,
}

impl StickSource for HoldSource {
    fn kind(&self) -> InputSource {
        InputSource::Constant
    }
    fn sample(&mut self, _: &SimState) -> Result<(Stick, u32), SourceError> {
        Ok((self.stick, 0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_script_clock_restarts_with_the_epoch() {
        let mut s = SimState::zeroed();
        s.time_s = 3.5;
        s.epoch_time_s = 1.25;
        assert_eq!(script_time(&s), 2.25);
    }
}
