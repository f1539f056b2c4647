//! Joystick profiles (`configs/joystick/*.toml`): which device axis and
//! button drives what, with calibration. Numbers carry a unit and a
//! source, as in every rotorlab config.

use super::mapping::AxisMap;
use serde::Deserialize;
use sim_core::quantity::{Quantity, Reader};
use sim_core::ConfigError;
use std::path::Path;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    /// gilrs axis name, e.g. `LeftStickX`.
    axis: String,
    #[serde(default)]
    invert: bool,
    travel: Quantity,
    deadband: Quantity,
    expo: Quantity,
    raw_min: Quantity,
    raw_centre: Quantity,
    raw_max: Quantity,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ButtonsFile {
    trim_release: String,
    beep_fwd: String,
    beep_aft: String,
    beep_left: String,
    beep_right: String,
    beep_rate: Quantity,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProfileFile {
    name: String,
    #[serde(default)]
    description: String,
    lat: AxisFile,
    lon: AxisFile,
    col: AxisFile,
    ped: AxisFile,
    buttons: ButtonsFile,
}

/// One stick axis bound to a device axis.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisBinding {
    pub device_axis: String,
    pub map: AxisMap,
}

/// A loaded profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub name: String,
    pub description: String,
    /// lat, lon, col, ped.
    pub axes: [AxisBinding; 4],
    /// trim release, beep fwd, aft, left, right (gilrs button names).
    pub buttons: [String; 5],
    pub beep_in_per_s: f64,
}

impl Profile {
    pub fn load(path: &Path) -> Result<Profile, ConfigError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError::new(path, "", format!("cannot read: {e}")))?;
        Profile::parse(&text, path)
    }

    pub fn parse(text: &str, path: &Path) -> Result<Profile, ConfigError> {
        let f: ProfileFile = toml::from_str(text)
            .map_err(|e| ConfigError::new(path, "", e.message().to_string()))?;
        let r = Reader { file: path };
        let axis = |a: &AxisFile, name: &str| -> Result<AxisBinding, ConfigError> {
            let field = |k: &str| format!("{name}.{k}");
            let map = AxisMap {
                invert: a.invert,
                raw_min: r.get(&a.raw_min, &field("raw_min"), "raw")?,
                raw_centre: r.get(&a.raw_centre, &field("raw_centre"), "raw")?,
                raw_max: r.get(&a.raw_max, &field("raw_max"), "raw")?,
                deadband: r.non_negative(&a.deadband, &field("deadband"), "fraction")?,
                expo: r.non_negative(&a.expo, &field("expo"), "fraction")?,
                travel_in: r.positive(&a.travel, &field("travel"), "in")?,
            };
            if !(map.raw_min < map.raw_centre && map.raw_centre < map.raw_max) {
                return Err(r.err(
                    &field("raw_centre"),
                    "calibration must satisfy raw_min < raw_centre < raw_max",
                ));
            }
            if map.deadband >= 1.0 {
                return Err(r.err(&field("deadband"), "must be below 1"));
            }
            if map.expo > 1.0 {
                return Err(r.err(&field("expo"), "must be between 0 and 1"));
            }
            Ok(AxisBinding {
                device_axis: a.axis.clone(),
                map,
            })
        };
        let b = &f.buttons;
        Ok(Profile {
            name: f.name.clone(),
            description: f.description.clone(),
            axes: [
                axis(&f.lat, "lat")?,
                axis(&f.lon, "lon")?,
                axis(&f.col, "col")?,
                axis(&f.ped, "ped")?,
            ],
            buttons: [
                b.trim_release.clone(),
                b.beep_fwd.clone(),
                b.beep_aft.clone(),
                b.beep_left.clone(),
                b.beep_right.clone(),
            ],
            beep_in_per_s: r.positive(&b.beep_rate, "buttons.beep_rate", "in/s")?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs/joystick/gamepad.toml")
    }

    #[test]
    fn the_shipped_profile_loads() {
        let p = Profile::load(&shipped()).unwrap();
        assert_eq!(p.axes[0].device_axis, "LeftStickX");
        assert!(p.axes.iter().all(|a| a.map.travel_in > 0.0));
    }

    #[test]
    fn bad_profiles_name_the_field() {
        let text = std::fs::read_to_string(shipped()).unwrap();
        let bad = text.replacen("unit = \"in\"", "unit = \"furlong\"", 1);
        let e = Profile::parse(&bad, Path::new("x.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.toml") && e.contains("lat.travel"), "{e}");
    }
}
