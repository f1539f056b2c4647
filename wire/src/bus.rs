//! The one place where rotorlab's iceoryx2 services are opened. Every
//! process opens them through here, so buffer sizes and limits agree (an
//! iceoryx2 service refuses an opener whose settings differ from the
//! creator's).
//!
//! Each data stream is a publish-subscribe service paired with an event
//! service: the sender notifies after publishing, so a receiver sleeps in
//! the kernel until data arrives instead of polling.

use crate::clock::monotonic_ns;
use crate::names::{NameError, ServiceNames};
use crate::types::{Health, PilotInput, SimCommand, SimState};
use iceoryx2::port::listener::{Listener, ListenerWaitError};
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory as PubSubFactory;
use std::fmt::Debug;
use std::time::Duration;
use thiserror::Error;

/// Errors of the shared-memory transport. Each names the service.
#[derive(Debug, Error)]
pub enum BusError {
    #[error(transparent)]
    Name(#[from] NameError),
    #[error("cannot create the iceoryx2 node `{node}`: {reason}")]
    Node { node: String, reason: String },
    #[error("cannot open the service `{service}`: {reason} (another rotorlab build with a different wire version may be using this prefix)")]
    Open { service: String, reason: String },
    #[error("cannot create a {port} on `{service}`: {reason}")]
    Port {
        service: String,
        port: &'static str,
        reason: String,
    },
    #[error("cannot send on `{service}`: {reason}")]
    Send { service: String, reason: String },
    #[error("cannot receive on `{service}`: {reason}")]
    Receive { service: String, reason: String },
}

/// Maps the iceoryx2 error of creating a `port` on `service`.
fn port_error<'a, E: Debug>(
    service: &'a str,
    port: &'static str,
) -> impl FnOnce(E) -> BusError + 'a {
    move |e| BusError::Port {
        service: service.to_string(),
        port,
        reason: format!("{e:?}"),
    }
}

/// Limits of one publish-subscribe stream.
#[derive(Debug, Clone, Copy)]
struct Qos {
    publishers: usize,
    subscribers: usize,
    buffer: usize,
    history: usize,
}

/// SimState: the recorder must absorb bursts of an as-fast-as-possible
/// run, so subscribers may buffer up to 2048 frames; late joiners get the
/// last state.
const STATE: Qos = Qos {
    publishers: 2,
    subscribers: 6,
    buffer: 2048,
    history: 1,
};
const INPUT: Qos = Qos {
    publishers: 4,
    subscribers: 4,
    buffer: 256,
    history: 0,
};
const COMMAND: Qos = Qos {
    publishers: 4,
    subscribers: 2,
    buffer: 64,
    history: 0,
};
const HEALTH: Qos = Qos {
    publishers: 2,
    subscribers: 6,
    buffer: 16,
    history: 1,
};

/// One process's connection to a run's services.
pub struct Bus {
    node: Node<ipc::Service>,
    names: ServiceNames,
    /// Dead nodes whose resources were removed when this bus opened.
    pub cleaned_dead_nodes: u64,
}

/// A typed publisher that wakes its receivers.
pub struct Sender<T: Debug + ZeroCopySend + Copy + 'static> {
    service: String,
    factory: PubSubFactory<ipc::Service, T, ()>,
    publisher: Publisher<ipc::Service, T, ()>,
    notifier: Option<Notifier<ipc::Service>>,
}

/// A typed subscriber that can sleep until data arrives.
pub struct Receiver<T: Debug + ZeroCopySend + Copy + 'static> {
    service: String,
    factory: PubSubFactory<ipc::Service, T, ()>,
    subscriber: Subscriber<ipc::Service, T, ()>,
    listener: Option<Listener<ipc::Service>>,
}

impl Bus {
    /// Create this process's node under `prefix` and remove what dead
    /// nodes left behind: after a `kill -9`, iceoryx2 otherwise refuses to
    /// reopen their services (iceoryx2 issues #601 and #1584).
    pub fn open(prefix: &str, node_name: &str) -> Result<Bus, BusError> {
        set_log_level(LogLevel::Error);
        crate::clock::tighten_timer_slack();
        let names = ServiceNames::new(prefix)?;
        let node_err = |reason: String| BusError::Node {
            node: node_name.to_string(),
            reason,
        };
        let name = NodeName::new(node_name).map_err(|e| node_err(format!("{e:?}")))?;
        let node = NodeBuilder::new()
            .name(&name)
            .create::<ipc::Service>()
            .map_err(|e| node_err(format!("{e:?}")))?;
        let cleaned = node.try_cleanup_dead_nodes();
        Ok(Bus {
            node,
            names,
            cleaned_dead_nodes: cleaned.cleanups,
        })
    }

    pub fn names(&self) -> &ServiceNames {
        &self.names
    }

    /// True once SIGINT or SIGTERM arrived (iceoryx2 installs the handler).
    pub fn termination_requested(&self) -> bool {
        self.node.wait(Duration::ZERO).is_err()
    }

    /// Sleep up to `d`, waking early on SIGINT/SIGTERM; false if asked to stop.
    pub fn sleep(&self, d: Duration) -> bool {
        self.node.wait(d).is_ok()
    }

    fn pubsub<T: Debug + ZeroCopySend + Copy + 'static>(
        &self,
        service: &str,
        q: Qos,
    ) -> Result<PubSubFactory<ipc::Service, T, ()>, BusError> {
        let open_err = |reason: String| BusError::Open {
            service: service.to_string(),
            reason,
        };
        let name = ServiceName::new(service).map_err(|e| open_err(format!("{e:?}")))?;
        self.node
            .service_builder(&name)
            .publish_subscribe::<T>()
            .max_publishers(q.publishers)
            .max_subscribers(q.subscribers)
            .subscriber_max_buffer_size(q.buffer)
            .history_size(q.history)
            .enable_safe_overflow(true)
            .open_or_create()
            .map_err(|e| open_err(format!("{e:?}")))
    }

    fn event(
        &self,
        service: &str,
    ) -> Result<iceoryx2::service::port_factory::event::PortFactory<ipc::Service>, BusError> {
        let open_err = |reason: String| BusError::Open {
            service: service.to_string(),
            reason,
        };
        let name = ServiceName::new(service).map_err(|e| open_err(format!("{e:?}")))?;
        self.node
            .service_builder(&name)
            .event()
            .max_notifiers(8)
            .max_listeners(8)
            .open_or_create()
            .map_err(|e| open_err(format!("{e:?}")))
    }

    fn sender<T: Debug + ZeroCopySend + Copy + 'static>(
        &self,
        service: String,
        event: Option<String>,
        q: Qos,
    ) -> Result<Sender<T>, BusError> {
        let factory = self.pubsub::<T>(&service, q)?;
        let publisher = factory
            .publisher_builder()
            .backpressure_strategy(BackpressureStrategy::DiscardData)
            .create()
            .map_err(port_error(&service, "publisher"))?;
        let notifier = event
            .map(|ev| {
                self.event(&ev)?
                    .notifier_builder()
                    .create()
                    .map_err(port_error(&service, "notifier"))
            })
            .transpose()?;
        Ok(Sender {
            service,
            factory,
            publisher,
            notifier,
        })
    }

    fn receiver<T: Debug + ZeroCopySend + Copy + 'static>(
        &self,
        service: String,
        event: Option<String>,
        q: Qos,
        buffer: usize,
    ) -> Result<Receiver<T>, BusError> {
        let factory = self.pubsub::<T>(&service, q)?;
        let subscriber = factory
            .subscriber_builder()
            .buffer_size(buffer.clamp(1, q.buffer))
            .create()
            .map_err(port_error(&service, "subscriber"))?;
        let listener = event
            .map(|ev| {
                self.event(&ev)?
                    .listener_builder()
                    .create()
                    .map_err(port_error(&service, "listener"))
            })
            .transpose()?;
        Ok(Receiver {
            service,
            factory,
            subscriber,
            listener,
        })
    }

    pub fn state_sender(&self) -> Result<Sender<SimState>, BusError> {
        let n = &self.names;
        self.sender(n.state(), Some(n.state_event()), STATE)
    }
    /// `buffer`: how many frames may queue before the oldest is dropped.
    pub fn state_receiver(&self, buffer: usize) -> Result<Receiver<SimState>, BusError> {
        let n = &self.names;
        self.receiver(n.state(), Some(n.state_event()), STATE, buffer)
    }
    pub fn input_sender(&self) -> Result<Sender<PilotInput>, BusError> {
        let n = &self.names;
        self.sender(n.pilot_input(), Some(n.pilot_input_event()), INPUT)
    }
    pub fn input_receiver(&self) -> Result<Receiver<PilotInput>, BusError> {
        let n = &self.names;
        self.receiver(
            n.pilot_input(),
            Some(n.pilot_input_event()),
            INPUT,
            INPUT.buffer,
        )
    }
    pub fn command_sender(&self) -> Result<Sender<SimCommand>, BusError> {
        self.sender(self.names.command(), None, COMMAND)
    }
    pub fn command_receiver(&self) -> Result<Receiver<SimCommand>, BusError> {
        self.receiver(self.names.command(), None, COMMAND, COMMAND.buffer)
    }
    pub fn health_sender(&self) -> Result<Sender<Health>, BusError> {
        self.sender(self.names.health(), None, HEALTH)
    }
    pub fn health_receiver(&self) -> Result<Receiver<Health>, BusError> {
        self.receiver(self.names.health(), None, HEALTH, HEALTH.buffer)
    }
}

impl<T: Debug + ZeroCopySend + Copy + 'static> Sender<T> {
    /// Publishers connected to this stream now, this one included: more
    /// than one on the state stream means a second model on the prefix.
    pub fn publishers(&self) -> usize {
        self.factory.dynamic_config().number_of_publishers()
    }

    /// Publish `value` into shared memory and wake the receivers.
    pub fn send(&self, value: T) -> Result<(), BusError> {
        let send_err = |reason: String| BusError::Send {
            service: self.service.clone(),
            reason,
        };
        let sample = self
            .publisher
            .loan_uninit()
            .map_err(|e| send_err(format!("{e:?}")))?;
        sample
            .write_payload(value)
            .send()
            .map_err(|e| send_err(format!("{e:?}")))?;
        if let Some(n) = &self.notifier {
            n.notify().map_err(|e| send_err(format!("{e:?}")))?;
        }
        Ok(())
    }

    /// Subscribers connected to this stream now.
    pub fn subscribers(&self) -> usize {
        self.factory.dynamic_config().number_of_subscribers()
    }
}

impl<T: Debug + ZeroCopySend + Copy + 'static> Receiver<T> {
    /// The next queued value, if any.
    pub fn try_recv(&self) -> Result<Option<T>, BusError> {
        match self.subscriber.receive() {
            Ok(Some(s)) => Ok(Some(*s)),
            Ok(None) => Ok(None),
            Err(e) => Err(BusError::Receive {
                service: self.service.clone(),
                reason: format!("{e:?}"),
            }),
        }
    }

    /// Sleep until the sender notifies or `timeout` passes. Without an
    /// event service this sleeps the whole timeout.
    pub fn wait(&self, timeout: Duration) -> Result<(), BusError> {
        match &self.listener {
            Some(l) => match l.timed_wait(|_| {}, timeout) {
                // A signal cut the wait short: the caller's loop asks the
                // node whether it was a termination request.
                Ok(_) | Err(ListenerWaitError::InterruptSignal) => Ok(()),
                Err(e) => Err(BusError::Receive {
                    service: self.service.clone(),
                    reason: format!("{e:?}"),
                }),
            },
            None => {
                std::thread::sleep(timeout);
                Ok(())
            }
        }
    }

    /// Like [`Receiver::wait`], but spin instead of sleeping within `spin`
    /// of `expected_ns` (CLOCK_MONOTONIC), when the next sample is due.
    /// Waking a sleeping process costs tens of microseconds on a virtual
    /// machine; spinning a short window around a known deadline does not.
    pub fn wait_hot(
        &self,
        timeout: Duration,
        expected_ns: u64,
        spin: Duration,
    ) -> Result<(), BusError> {
        let Some(l) = &self.listener else {
            return self.wait(timeout);
        };
        let spin = spin.as_nanos() as u64;
        let t0 = monotonic_ns();
        let deadline = t0 + timeout.as_nanos() as u64;
        // Samples come at or just after their due time, so the window
        // opens a quarter of the way before it.
        let start_spin = expected_ns.saturating_sub(spin / 4);
        // Nap on the listener, which wakes at once when data comes early
        // (an unpaced run), but can oversleep its timeout by about a
        // millisecond; so the last 2 ms before the window are short sleeps
        // that look for data between them.
        let nap_end = start_spin.min(deadline);
        const MARGIN: u64 = 2_000_000;
        if nap_end > t0 + MARGIN {
            self.wait(Duration::from_nanos(nap_end - t0 - MARGIN))?;
        }
        loop {
            let now = monotonic_ns();
            if now >= nap_end || self.subscriber.has_samples().unwrap_or(true) {
                break;
            }
            std::thread::sleep(Duration::from_nanos((nap_end - now).min(200_000)));
        }
        let stop = (expected_ns + spin).min(deadline);
        loop {
            if self.subscriber.has_samples().unwrap_or(true) {
                // Consume the notification that came with it, so the next
                // nap is not cut short.
                let _ = l.try_wait(|_| {});
                return Ok(());
            }
            let now = monotonic_ns();
            if now >= stop {
                break;
            }
            std::hint::spin_loop();
        }
        let now = monotonic_ns();
        if now < deadline {
            self.wait(Duration::from_nanos(deadline - now))?;
        }
        Ok(())
    }

    /// Publishers connected to this stream now.
    pub fn publishers(&self) -> usize {
        self.factory.dynamic_config().number_of_publishers()
    }
}

/// Whether any of the run's services still exists (for leak checks).
pub fn any_service_exists(names: &ServiceNames) -> Result<bool, BusError> {
    let cfg = Config::global_config();
    let check = |service: &str, pattern| -> Result<bool, BusError> {
        let err = |reason: String| BusError::Open {
            service: service.to_string(),
            reason,
        };
        let name = ServiceName::new(service).map_err(|e| err(format!("{e:?}")))?;
        ipc::Service::does_exist(&name, cfg, pattern).map_err(|e| err(format!("{e:?}")))
    };
    for s in names.publish_subscribe() {
        if check(&s, MessagingPattern::PublishSubscribe)? {
            return Ok(true);
        }
    }
    for s in names.events() {
        if check(&s, MessagingPattern::Event)? {
            return Ok(true);
        }
    }
    Ok(false)
}
