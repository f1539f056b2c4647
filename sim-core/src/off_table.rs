//! Where a flight left the region a rotor surrogate was built over.
//!
//! A table holds its edge values beyond its last node (a rotor map clamps
//! every axis), so there its answer is an extrapolation, not the
//! blade-element rotor's. The model flies on; these types say where and
//! how often that happened, so that a run can warn about it.

/// The table axes a query lay beyond: bit `d` of `below` when it was under
/// axis `d`'s first node, of `above` when it was over its last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct OffTable {
    pub below: u8,
    pub above: u8,
}

impl OffTable {
    /// Inside the table on every axis.
    pub const INSIDE: OffTable = OffTable { below: 0, above: 0 };

    pub fn any(&self) -> bool {
        self.below != 0 || self.above != 0
    }

    /// Both sets of axes.
    pub fn union(self, other: OffTable) -> OffTable {
        OffTable {
            below: self.below | other.below,
            above: self.above | other.above,
        }
    }

    /// The same axes numbered after `n` others, to join the axes of two
    /// tables in one set (the first's bits stay, the second's move up).
    /// The set holds eight axes, so `n` plus this table's axes stay within
    /// eight.
    pub fn after(self, n: u32) -> OffTable {
        OffTable {
            below: self.below << n,
            above: self.above << n,
        }
    }

    /// For people, with the surrogate's axis names (`μz below its first
    /// node, θ0 above its last`); an axis without a name is given by number.
    pub fn describe(&self, axes: &[&str]) -> String {
        let name = |d: usize| {
            axes.get(d)
                .map_or_else(|| format!("axis {d}"), |n| n.to_string())
        };
        let mut parts = Vec::new();
        for d in 0..8 {
            if self.below >> d & 1 == 1 {
                parts.push(format!("{} below its first node", name(d)));
            }
            if self.above >> d & 1 == 1 {
                parts.push(format!("{} above its last node", name(d)));
            }
        }
        if parts.is_empty() {
            "inside the table".to_string()
        } else {
            parts.join(", ")
        }
    }
}

/// A running count over a flight: how many frames were off the table,
/// when the first was, and every axis left.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OffTableTally {
    pub frames: u64,
    pub of_frames: u64,
    /// Sim time of the first frame off the table (s).
    pub first_time: Option<f64>,
    pub axes: OffTable,
}

impl OffTableTally {
    /// Count one frame at sim time `t`.
    pub fn record(&mut self, t: f64, o: OffTable) {
        self.of_frames += 1;
        if o.any() {
            self.frames += 1;
            self.first_time.get_or_insert(t);
            self.axes = self.axes.union(o);
        }
    }

    /// A warning for people, or `None` when every frame was inside.
    pub fn warning(&self, axes: &[&str]) -> Option<String> {
        let t = self.first_time?;
        Some(format!(
            "the rotor surrogate was read beyond its table in {} of {} frames, first at t = {t:.3} s ({}); \
             there it holds its edge values, so the rotor is not the blade-element rotor's",
            self.frames,
            self.of_frames,
            self.axes.describe(axes)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tally_names_the_axes_left_and_the_first_time() {
        let mut t = OffTableTally::default();
        t.record(0.0, OffTable::INSIDE);
        assert_eq!(t.warning(&["μ", "μz"]), None);
        t.record(
            0.5,
            OffTable {
                below: 0b10,
                above: 0,
            },
        );
        t.record(
            0.6,
            OffTable {
                below: 0,
                above: 0b1,
            },
        );
        t.record(0.7, OffTable::INSIDE);
        let w = t.warning(&["μ", "μz"]).unwrap();
        assert!(w.contains("in 2 of 4 frames, first at t = 0.500 s"), "{w}");
        assert!(
            w.contains("μ above its last node, μz below its first node"),
            "{w}"
        );
        // An axis the surrogate did not name is given by number.
        assert_eq!(
            OffTable {
                below: 0,
                above: 0b100
            }
            .describe(&["μ"]),
            "axis 2 above its last node"
        );
    }
}
