//! The gilrs joystick source (cargo feature `joystick`). Only reading the
//! device lives here; everything that decides inches is in
//! [`super::mapping`], tested without hardware.

use super::mapping::{TrimButtons, TrimState};
use super::profile::Profile;
use crate::source::{SourceError, StickSource};
use gilrs::{Axis, Button, GamepadId, Gilrs};
use rotorlab_wire::types::{buttons, InputSource};
use rotorlab_wire::SimState;
use sim_core::Stick;

fn axis(name: &str) -> Option<Axis> {
    Some(match name {
        "LeftStickX" => Axis::LeftStickX,
        "LeftStickY" => Axis::LeftStickY,
        "LeftZ" => Axis::LeftZ,
        "RightStickX" => Axis::RightStickX,
        "RightStickY" => Axis::RightStickY,
        "RightZ" => Axis::RightZ,
        "DPadX" => Axis::DPadX,
        "DPadY" => Axis::DPadY,
        _ => return None,
    })
}

fn button(name: &str) -> Option<Button> {
    Some(match name {
        "South" => Button::South,
        "East" => Button::East,
        "North" => Button::North,
        "West" => Button::West,
        "LeftTrigger" => Button::LeftTrigger,
        "LeftTrigger2" => Button::LeftTrigger2,
        "RightTrigger" => Button::RightTrigger,
        "RightTrigger2" => Button::RightTrigger2,
        "Select" => Button::Select,
        "Start" => Button::Start,
        "LeftThumb" => Button::LeftThumb,
        "RightThumb" => Button::RightThumb,
        "DPadUp" => Button::DPadUp,
        "DPadDown" => Button::DPadDown,
        "DPadLeft" => Button::DPadLeft,
        "DPadRight" => Button::DPadRight,
        _ => return None,
    })
}

/// A gamepad or joystick read through gilrs.
pub struct JoystickSource {
    /// None when the joystick subsystem could not be opened at all.
    gilrs: Option<Gilrs>,
    pad: Option<GamepadId>,
    profile: Profile,
    axes: [Axis; 4],
    buttons: [Button; 5],
    trim: TrimState,
}

impl JoystickSource {
    /// Open the first connected device. With none, warn and fly hands-off
    /// (the trim) until one is plugged in.
    pub fn open(profile: Profile) -> Result<JoystickSource, SourceError> {
        let mut axes = [Axis::Unknown; 4];
        for (k, b) in profile.axes.iter().enumerate() {
            axes[k] = axis(&b.device_axis).ok_or_else(|| {
                SourceError::Device(format!(
                    "profile `{}`: unknown gilrs axis `{}`",
                    profile.name, b.device_axis
                ))
            })?;
        }
        let mut btns = [Button::Unknown; 5];
        for (k, n) in profile.buttons.iter().enumerate() {
            btns[k] = button(n).ok_or_else(|| {
                SourceError::Device(format!(
                    "profile `{}`: unknown gilrs button `{n}`",
                    profile.name
                ))
            })?;
        }
        let gilrs = match Gilrs::new() {
            Ok(g) => Some(g),
            Err(e) => {
                eprintln!(
                    "joystick: cannot open the joystick subsystem ({e}); flying hands-off (trim)"
                );
                None
            }
        };
        let pad = gilrs.as_ref().and_then(|g| {
            g.gamepads().next().map(|(id, pad)| {
                eprintln!("joystick: {} ({} profile)", pad.name(), profile.name);
                id
            })
        });
        if gilrs.is_some() && pad.is_none() {
            eprintln!("joystick: no device found; flying hands-off (trim) until one is connected");
        }
        Ok(JoystickSource {
            gilrs,
            pad,
            profile,
            axes,
            buttons: btns,
            trim: TrimState::default(),
        })
    }
}

impl StickSource for JoystickSource {
    fn kind(&self) -> InputSource {
        InputSource::Joystick
    }

    fn sample(&mut self, s: &SimState) -> Result<(Stick, u32), SourceError> {
        let mut defl = [0.0; 4];
        let mut centred = [true; 4];
        let mut held = [false; 5];
        if let Some(gilrs) = self.gilrs.as_mut() {
            while let Some(ev) = gilrs.next_event() {
                if self.pad.is_none() {
                    eprintln!("joystick: {} connected", gilrs.gamepad(ev.id).name());
                    self.pad = Some(ev.id);
                }
            }
        }
        if let (Some(id), Some(gilrs)) = (self.pad, self.gilrs.as_ref()) {
            let g = gilrs.gamepad(id);
            if g.is_connected() {
                for k in 0..4 {
                    let raw = g.axis_data(self.axes[k]).map_or(0.0, |d| d.value() as f64);
                    let m = &self.profile.axes[k].map;
                    defl[k] = m.inches(raw);
                    centred[k] = m.centred(raw);
                }
                for (h, b) in held.iter_mut().zip(self.buttons) {
                    *h = g.is_pressed(b);
                }
            }
        }
        let b = TrimButtons {
            release: held[0],
            fwd: held[1],
            aft: held[2],
            left: held[3],
            right: held[4],
        };
        let [lat, lon, col, ped] =
            self.trim
                .update(defl, centred, b, self.profile.beep_in_per_s, s.dt_s);
        let bits = [
            buttons::TRIM_RELEASE,
            buttons::BEEP_FWD,
            buttons::BEEP_AFT,
            buttons::BEEP_LEFT,
            buttons::BEEP_RIGHT,
        ]
        .iter()
        .zip(held)
        .filter(|(_, h)| *h)
        .fold(0, |acc, (bit, _)| acc | bit);
        Ok((Stick { lat, lon, col, ped }, bits))
    }
}
