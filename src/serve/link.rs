//! The pilot link and its loss policy.
//!
//! Policy: the model never stops for the pilot. When no valid input has
//! arrived for `timeout` (default 100 ms), the link is *lost*: the model
//! flags it in every state, counts one loss event, holds the last valid
//! input and keeps flying (in lock-step it stops waiting and paces itself
//! in real time). Silence is counted on the model's clock from the frame
//! boundary at which it took the last input (inputs are drained there, so
//! that is at most a frame after the station sent it). Loss is only seen at
//! frame boundaries, so it is declared on the last frame that starts before
//! the timeout runs out: the flag is published no later than `timeout`
//! after the model took the last input, and between a frame before and a
//! frame after `timeout` counted from the station's send (measured by
//! `tests/server.rs`, the hung-station test). The first valid input after
//! that restores the link; in lock-step the model waits for the pilot again
//! from the next frame.

use sim_core::Stick;

#[derive(Debug, Clone)]
pub struct PilotLink {
    timeout_ns: u64,
    /// Silence that declares loss: the timeout less one frame.
    limit_ns: u64,
    /// When the last valid input arrived (or the link started).
    last_ns: u64,
    held: Stick,
    /// Frame the held input was stamped for.
    held_frame: Option<u64>,
    pub lost: bool,
    pub loss_events: u64,
    pub late_inputs: u64,
    pub seq: u64,
    pub sample_ns: u64,
}

impl PilotLink {
    pub fn new(timeout_ns: u64, frame_ns: u64, now_ns: u64) -> PilotLink {
        PilotLink {
            timeout_ns,
            limit_ns: timeout_ns.saturating_sub(frame_ns),
            last_ns: now_ns,
            held: Stick::default(),
            held_frame: None,
            lost: false,
            loss_events: 0,
            late_inputs: 0,
            seq: 0,
            sample_ns: 0,
        }
    }

    /// A new epoch (reset or restore): back to trim, counters kept.
    pub fn restart(&mut self, now_ns: u64) {
        *self = PilotLink {
            loss_events: self.loss_events,
            late_inputs: self.late_inputs,
            ..PilotLink::new(self.timeout_ns, self.timeout_ns - self.limit_ns, now_ns)
        };
    }

    /// A valid (guarded) input stamped for `frame` arrived at `now_ns`.
    pub fn receive(&mut self, frame: u64, stick: Stick, seq: u64, sample_ns: u64, now_ns: u64) {
        self.held = stick;
        self.held_frame = Some(frame);
        self.last_ns = now_ns;
        self.lost = false;
        self.seq = seq;
        self.sample_ns = sample_ns;
    }

    /// A rejected sample stamped for `frame` arrived: the station is alive
    /// and has answered the frame, but the held input stays.
    pub fn rejected(&mut self, frame: u64, now_ns: u64) {
        self.held_frame = Some(frame);
        self.last_ns = now_ns;
        self.lost = false;
    }

    /// A stale sample (from before a reset) arrived: the station is alive.
    pub fn heard(&mut self, now_ns: u64) {
        self.last_ns = now_ns;
    }

    /// Declare loss if the pilot has been silent too long; true on loss.
    pub fn check(&mut self, now_ns: u64) -> bool {
        if !self.lost && now_ns.saturating_sub(self.last_ns) > self.limit_ns {
            self.lost = true;
            self.loss_events += 1;
        }
        self.lost
    }

    /// Nanoseconds left before loss is declared.
    pub fn remaining_ns(&self, now_ns: u64) -> u64 {
        (self.last_ns + self.limit_ns).saturating_sub(now_ns)
    }

    pub fn has_input_for(&self, frame: u64) -> bool {
        self.held_frame == Some(frame)
    }

    /// The input for the step starting at `frame`: the held one. Counts it
    /// late when it was stamped for an earlier frame while the link is up.
    pub fn input_for(&mut self, frame: u64) -> Stick {
        if let Some(f) = self.held_frame {
            if f < frame && !self.lost {
                self.late_inputs += 1;
            }
        }
        self.held
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: u64 = 1_000_000;

    #[test]
    fn silence_beyond_the_timeout_is_one_loss_event_and_holds_the_input() {
        // 10 ms frames: loss is declared once 90 ms have passed, so that
        // the next published frame (at most 100 ms) carries the flag.
        let mut l = PilotLink::new(100 * MS, 10 * MS, 0);
        let s = Stick {
            lat: 1.0,
            ..Stick::default()
        };
        l.receive(0, s, 0, 0, 10 * MS);
        assert!(!l.check(100 * MS));
        assert!(l.check(101 * MS));
        assert!(l.check(500 * MS));
        assert_eq!(l.loss_events, 1);
        assert_eq!(l.input_for(40), s, "held while lost");
        assert_eq!(l.late_inputs, 0, "held input while lost is not 'late'");
        l.receive(41, Stick::default(), 1, 0, 501 * MS);
        assert!(!l.lost);
        assert!(!l.check(550 * MS));
    }

    #[test]
    fn an_input_for_an_earlier_frame_is_counted_late() {
        let mut l = PilotLink::new(100 * MS, 10 * MS, 0);
        l.receive(5, Stick::default(), 0, 0, 0);
        assert!(l.has_input_for(5));
        l.input_for(5);
        assert_eq!(l.late_inputs, 0);
        l.input_for(6);
        assert_eq!(l.late_inputs, 1);
    }
}
