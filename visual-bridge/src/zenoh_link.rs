//! Zenoh publication: state and health for remote consumers, and the
//! optional remote-pilot subscriber. Zenoh is the network layer; this
//! module only chooses a safe default configuration: peer mode, listening
//! on loopback only, multicast scouting off. Reaching another machine is
//! an explicit `--zenoh-listen` / `--zenoh-connect`.

use crate::telemetry::{Encoding, HealthRecord, PilotRecord, StateRecord};
use rotorlab_wire::{Health, SimState};
use thiserror::Error;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::sample::Sample;
use zenoh::Wait;

#[derive(Debug, Error)]
pub enum ZenohError {
    #[error("zenoh configuration `{key}` = {value}: {reason}")]
    Config {
        key: String,
        value: String,
        reason: String,
    },
    #[error("cannot open the zenoh session: {0}")]
    Open(String),
    #[error("zenoh `{key}`: {reason}")]
    Declare { key: String, reason: String },
    #[error("zenoh put on `{key}`: {reason}")]
    Put { key: String, reason: String },
}

/// Where the session listens and connects.
#[derive(Debug, Clone)]
pub struct Endpoints {
    pub listen: Vec<String>,
    pub connect: Vec<String>,
}

/// Key expressions of one vehicle.
pub fn keys(vehicle: &str) -> [String; 3] {
    [
        format!("rotorlab/{vehicle}/state"),
        format!("rotorlab/{vehicle}/health"),
        format!("rotorlab/{vehicle}/pilot"),
    ]
}

/// A zenoh config: peer, the given endpoints, multicast scouting off.
pub fn config(e: &Endpoints) -> Result<zenoh::Config, ZenohError> {
    let mut c = zenoh::Config::default();
    let list = |v: &[String]| serde_json::to_string(v).unwrap_or_else(|_| "[]".into());
    let settings = [
        ("mode", "\"peer\"".to_string()),
        ("listen/endpoints", list(&e.listen)),
        ("connect/endpoints", list(&e.connect)),
        ("scouting/multicast/enabled", "false".to_string()),
    ];
    for (key, value) in settings {
        c.insert_json5(key, &value)
            .map_err(|err| ZenohError::Config {
                key: key.to_string(),
                value: value.clone(),
                reason: err.to_string(),
            })?;
    }
    Ok(c)
}

pub fn open(e: &Endpoints) -> Result<zenoh::Session, ZenohError> {
    zenoh::open(config(e)?)
        .wait()
        .map_err(|err| ZenohError::Open(err.to_string()))
}

/// The bridge's side: two publishers and, when asked for, a subscriber.
pub struct ZenohLink {
    _session: zenoh::Session,
    keys: [String; 3],
    state: Publisher<'static>,
    health: Publisher<'static>,
    pilot: Option<Subscriber<FifoChannelHandler<Sample>>>,
    encoding: Encoding,
    pub bad_pilot_payloads: u64,
}

impl ZenohLink {
    pub fn open(
        vehicle: &str,
        e: &Endpoints,
        encoding: Encoding,
        remote_pilot: bool,
    ) -> Result<ZenohLink, ZenohError> {
        let session = open(e)?;
        let keys = keys(vehicle);
        let declare = |k: &String| {
            session
                .declare_publisher(k.clone())
                .congestion_control(zenoh::qos::CongestionControl::Drop)
                .wait()
                .map_err(|err| ZenohError::Declare {
                    key: k.clone(),
                    reason: err.to_string(),
                })
        };
        let state = declare(&keys[0])?;
        let health = declare(&keys[1])?;
        let pilot = if remote_pilot {
            Some(
                session
                    .declare_subscriber(keys[2].clone())
                    .wait()
                    .map_err(|err| ZenohError::Declare {
                        key: keys[2].clone(),
                        reason: err.to_string(),
                    })?,
            )
        } else {
            None
        };
        Ok(ZenohLink {
            _session: session,
            keys,
            state,
            health,
            pilot,
            encoding,
            bad_pilot_payloads: 0,
        })
    }

    pub fn state(&self, s: &SimState) -> Result<(), ZenohError> {
        self.state
            .put(StateRecord::of(s).encode(self.encoding))
            .wait()
            .map_err(|err| ZenohError::Put {
                key: self.keys[0].clone(),
                reason: err.to_string(),
            })
    }

    pub fn health(&self, h: &Health, dropped: u64) -> Result<(), ZenohError> {
        self.health
            .put(HealthRecord::of(h, dropped).encode(self.encoding))
            .wait()
            .map_err(|err| ZenohError::Put {
                key: self.keys[1].clone(),
                reason: err.to_string(),
            })
    }

    /// Remote pilot inputs received since the last call (none when the
    /// subscriber is off). Undecodable payloads are counted and dropped.
    pub fn pilot_inputs(&mut self) -> Vec<PilotRecord> {
        let mut out = Vec::new();
        let Some(sub) = &self.pilot else {
            return out;
        };
        while let Ok(Some(sample)) = sub.try_recv() {
            match PilotRecord::decode(&sample.payload().to_bytes()) {
                Ok(r) => out.push(r),
                Err(e) => {
                    self.bad_pilot_payloads += 1;
                    eprintln!("bridge: remote pilot payload refused: {e}");
                }
            }
        }
        out
    }
}
