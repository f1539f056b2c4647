//! Real-time pacing against absolute deadlines, with the clock injected
//! so the policy is tested without waiting (copper-rs style: sim time
//! never reads the wall clock; only the pacer does, through [`Clock`]).
//!
//! Deadline k is `start + k·period`: no drift accumulates. A frame that
//! ends after the next deadline is an overrun; the loop then starts the
//! next frame at once, late. If it falls more than a whole period behind,
//! the schedule is moved to now instead of bursting through the missed
//! frames (a burst would show the pilot a fast-forward).

use std::time::Duration;

/// Where the pacer gets time.
pub trait Clock {
    fn now_ns(&self) -> u64;
    fn sleep_until_ns(&self, t: u64);
}

/// CLOCK_MONOTONIC; sleeps in the kernel, then spins the last stretch,
/// which the kernel's timer slack would otherwise overshoot.
pub struct MonotonicClock {
    pub spin: Duration,
}

impl Default for MonotonicClock {
    fn default() -> Self {
        MonotonicClock {
            spin: Duration::from_micros(60),
        }
    }
}

impl Clock for MonotonicClock {
    fn now_ns(&self) -> u64 {
        rotorlab_wire::clock::monotonic_ns()
    }
    fn sleep_until_ns(&self, t: u64) {
        let spin = self.spin.as_nanos() as u64;
        let now = self.now_ns();
        if t > now + spin {
            std::thread::sleep(Duration::from_nanos(t - now - spin));
        }
        while self.now_ns() < t {
            std::thread::yield_now();
        }
    }
}

/// One wake-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    pub deadline_ns: u64,
    pub woke_ns: u64,
}

impl Tick {
    pub fn lateness_ns(&self) -> u64 {
        self.woke_ns.saturating_sub(self.deadline_ns)
    }
}

/// The deadline schedule.
#[derive(Debug, Clone)]
pub struct Pacer {
    anchor_ns: u64,
    period_ns: u64,
    k: u64,
    pub overruns: u64,
    /// Times the schedule was moved because the loop fell a period behind.
    pub slips: u64,
}

impl Pacer {
    /// Deadlines `start + period`, `start + 2·period`, …
    pub fn new(start_ns: u64, period_ns: u64) -> Pacer {
        Pacer {
            anchor_ns: start_ns,
            period_ns: period_ns.max(1),
            k: 0,
            overruns: 0,
            slips: 0,
        }
    }

    pub fn next_deadline_ns(&self) -> u64 {
        self.anchor_ns + (self.k + 1) * self.period_ns
    }

    /// Sleep to the next deadline.
    pub fn wait(&mut self, clock: &impl Clock) -> Tick {
        let deadline = self.next_deadline_ns();
        if clock.now_ns() < deadline {
            clock.sleep_until_ns(deadline);
        }
        self.k += 1;
        Tick {
            deadline_ns: deadline,
            woke_ns: clock.now_ns(),
        }
    }

    /// Report when the frame's work ended: counts an overrun if it ran
    /// past the next deadline, and slips the schedule if a whole period
    /// was lost.
    pub fn frame_done(&mut self, end_ns: u64) -> bool {
        let next = self.next_deadline_ns();
        if end_ns <= next {
            return false;
        }
        self.overruns += 1;
        if end_ns > next + self.period_ns {
            self.slips += 1;
            // The frame after this one starts now, then the grid resumes.
            self.anchor_ns = end_ns - (self.k + 1) * self.period_ns;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// A clock that jumps to wherever it is asked to sleep.
    struct FakeClock(Cell<u64>);
    impl Clock for FakeClock {
        fn now_ns(&self) -> u64 {
            self.0.get()
        }
        fn sleep_until_ns(&self, t: u64) {
            self.0.set(t.max(self.0.get()));
        }
    }

    #[test]
    fn deadlines_are_absolute_so_work_time_does_not_drift() {
        let c = FakeClock(Cell::new(1_000));
        let mut p = Pacer::new(1_000, 100);
        for k in 1..=1000u64 {
            let t = p.wait(&c);
            assert_eq!(t.deadline_ns, 1_000 + 100 * k);
            assert_eq!(t.lateness_ns(), 0);
            // 37 ns of work each frame must not push later deadlines.
            c.0.set(c.0.get() + 37);
            assert!(!p.frame_done(c.now_ns()));
        }
        assert_eq!(p.overruns, 0);
    }

    #[test]
    fn an_overrun_is_counted_and_the_next_frame_starts_at_once() {
        let c = FakeClock(Cell::new(0));
        let mut p = Pacer::new(0, 100);
        p.wait(&c); // woke at 100
        c.0.set(250); // work past the 200 deadline, within a period
        assert!(p.frame_done(250));
        let t = p.wait(&c);
        assert_eq!((t.deadline_ns, t.woke_ns), (200, 250));
        assert_eq!(p.slips, 0);
        // The grid is unchanged: the next deadline is still 300.
        assert_eq!(p.next_deadline_ns(), 300);
    }

    #[test]
    fn a_long_stall_moves_the_schedule_instead_of_bursting() {
        let c = FakeClock(Cell::new(0));
        let mut p = Pacer::new(0, 100);
        p.wait(&c); // 100
        c.0.set(1_000); // stalled for nine periods
        assert!(p.frame_done(1_000));
        assert_eq!(p.slips, 1);
        let t = p.wait(&c);
        assert_eq!(t.woke_ns, 1_000, "next frame at once");
        let t = p.wait(&c);
        assert_eq!(t.deadline_ns, 1_100, "then one frame per period, no burst");
    }
}
