//! Service names. Each carries the wire version and a per-run prefix, so
//! parallel runs (and parallel tests) never open each other's services.

use thiserror::Error;

/// Bumped whenever a payload layout or a service's settings change.
pub const WIRE_VERSION: u32 = 2;

/// The prefix used when none is given.
pub const DEFAULT_PREFIX: &str = "default";

/// A prefix that cannot name a service.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("prefix `{prefix}` {reason}")]
pub struct NameError {
    pub prefix: String,
    pub reason: &'static str,
}

/// The names of every service of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct ServiceNames {
    prefix: String,
}

impl ServiceNames {
    /// Names under `prefix`: 1 to 64 characters of `A-Z a-z 0-9 _ -`.
    pub fn new(prefix: &str) -> Result<ServiceNames, NameError> {
        let bad = |reason| NameError {
            prefix: prefix.to_string(),
            reason,
        };
        if prefix.is_empty() || prefix.len() > 64 {
            return Err(bad("must be 1 to 64 characters long"));
        }
        if !prefix
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(bad("may hold only letters, digits, `_` and `-`"));
        }
        Ok(ServiceNames {
            prefix: prefix.to_string(),
        })
    }

    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    fn name(&self, leaf: &str) -> String {
        format!("rotorlab/v{WIRE_VERSION}/{}/{leaf}", self.prefix)
    }

    /// SimState, every frame (publish-subscribe).
    pub fn state(&self) -> String {
        self.name("sim/state")
    }
    /// Wakes state subscribers (event).
    pub fn state_event(&self) -> String {
        self.name("sim/state-event")
    }
    /// Health, every second (publish-subscribe).
    pub fn health(&self) -> String {
        self.name("sim/health")
    }
    /// SimCommand (publish-subscribe).
    pub fn command(&self) -> String {
        self.name("sim/command")
    }
    /// PilotInput (publish-subscribe).
    pub fn pilot_input(&self) -> String {
        self.name("pilot/input")
    }
    /// Wakes the model when an input arrives (event).
    pub fn pilot_input_event(&self) -> String {
        self.name("pilot/input-event")
    }

    /// Every publish-subscribe service name of the run.
    pub fn publish_subscribe(&self) -> [String; 4] {
        [
            self.state(),
            self.health(),
            self.command(),
            self.pilot_input(),
        ]
    }
    /// Every event service name of the run.
    pub fn events(&self) -> [String; 2] {
        [self.state_event(), self.pilot_input_event()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_carry_version_and_prefix() {
        let n = ServiceNames::new("t-1").unwrap();
        assert_eq!(n.state(), format!("rotorlab/v{WIRE_VERSION}/t-1/sim/state"));
        assert_ne!(n.state(), ServiceNames::new("t-2").unwrap().state());
    }

    #[test]
    fn bad_prefixes_are_refused() {
        for p in ["", "a/b", "sp ace", &"x".repeat(65)] {
            assert!(ServiceNames::new(p).is_err(), "{p:?}");
        }
    }
}
