//! The launcher's recorder: a state subscriber outside the model process.
//! It writes the CSV history (the `rotorlab sim --csv` format), measures
//! the shared-memory hop and the stick-to-state delay, and notices gaps.

use crate::history;
use crate::stats::Histogram;
use anyhow::{Context, Result};
use rotorlab_wire::clock::monotonic_ns;
use rotorlab_wire::types::flags;
use rotorlab_wire::{FrameSequence, SimState};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

#[derive(Default)]
pub struct Recorder {
    csv: Option<BufWriter<File>>,
    /// Each frame written once; the numbers never received are frames
    /// the subscriber's buffer overflowed on.
    frames: FrameSequence,
    pub hop: Histogram,
    pub stick_to_state: Histogram,
    pub last: Option<SimState>,
    pub ended: bool,
    /// Frames received with the rotor map read beyond its table.
    pub off_table_frames: u64,
    last_seq: Option<u64>,
}

impl Recorder {
    pub fn new(csv: Option<&Path>) -> Result<Recorder> {
        let csv = match csv {
            Some(p) => {
                let f =
                    File::create(p).with_context(|| format!("cannot create {}", p.display()))?;
                let mut w = BufWriter::new(f);
                history::write_header(&mut w)?;
                Some(w)
            }
            None => None,
        };
        Ok(Recorder {
            csv,
            ..Recorder::default()
        })
    }

    /// Take one received state. Repeated frames (a frozen model publishes
    /// the same frame each tick) are written once.
    pub fn take(&mut self, s: &SimState) -> Result<()> {
        let now = monotonic_ns();
        self.hop.record_ns(now.saturating_sub(s.publish_ns));
        // Each input once: the first state that carries it.
        if s.input_sample_ns > 0 && self.last_seq != Some(s.input_seq) {
            self.last_seq = Some(s.input_seq);
            self.stick_to_state
                .record_ns(now.saturating_sub(s.input_sample_ns));
        }
        if s.has(flags::END) {
            self.ended = true;
        }
        if self.frames.fresh(s.frame) {
            if let Some(w) = self.csv.as_mut() {
                history::write_row(w, s)?;
            }
            if s.has(flags::ROTOR_OFF_TABLE) {
                self.off_table_frames += 1;
            }
        }
        self.last = Some(*s);
        Ok(())
    }

    /// Rows written: each distinct frame once.
    pub fn rows(&self) -> u64 {
        self.frames.count()
    }

    /// Frames the recorder never received (subscriber buffer overflowed).
    pub fn missed_frames(&self) -> u64 {
        self.frames.missing()
    }

    pub fn finish(&mut self) -> Result<()> {
        if let Some(w) = self.csv.as_mut() {
            w.flush()?;
        }
        Ok(())
    }
}
