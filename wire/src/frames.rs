//! Following a stream of model frames as a consumer sees it.
//!
//! A frozen model publishes the same frame every tick, and at the end the
//! last frame comes again flagged `END`; a consumer that is too slow loses
//! frames. Every consumer (the launcher's recorder, the visual bridge,
//! `rotorlab watch`) handles each frame once and counts the numbers it
//! never saw, the same way, here.

/// The frame numbers seen so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameSequence {
    last: Option<u64>,
    fresh: u64,
    missing: u64,
}

impl FrameSequence {
    /// Note `frame`; true when it is new (after every frame seen so far),
    /// false for a repeat or an older frame.
    pub fn fresh(&mut self, frame: u64) -> bool {
        match self.last {
            Some(f) if frame <= f => false,
            Some(f) => {
                self.missing += frame - f - 1;
                self.last = Some(frame);
                self.fresh += 1;
                true
            }
            None => {
                self.last = Some(frame);
                self.fresh = 1;
                true
            }
        }
    }

    /// Distinct frames seen.
    pub fn count(&self) -> u64 {
        self.fresh
    }

    /// The latest frame seen.
    pub fn last(&self) -> Option<u64> {
        self.last
    }

    /// Frame numbers skipped between the frames seen.
    pub fn missing(&self) -> u64 {
        self.missing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeats_are_not_fresh_and_jumps_are_missing() {
        let mut s = FrameSequence::default();
        let fresh: Vec<bool> = [3, 4, 4, 7, 6, 8, 8].iter().map(|&f| s.fresh(f)).collect();
        assert_eq!(fresh, [true, true, false, true, false, true, false]);
        assert_eq!(s.last(), Some(8));
        assert_eq!(s.count(), 4);
        assert_eq!(s.missing(), 2, "5 and 6 were never seen in order");
    }
}
