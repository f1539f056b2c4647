//! Joystick input: the pure mapping from raw axes and buttons to pilot
//! inches ([`mapping`]), profiles in `configs/joystick/*.toml`
//! ([`profile`]), and the gilrs device source behind the `joystick`
//! feature ([`device`]).

pub mod mapping;
pub mod profile;

#[cfg(feature = "joystick")]
pub mod device;
