//! A fixed-size latency histogram: 1 µs bins to 100 ms. Recording is O(1)
//! and allocation-free, so the real-time loop can keep every frame of a
//! long run and still report exact-to-the-microsecond percentiles.

const BINS: usize = 100_000;

#[derive(Clone)]
pub struct Histogram {
    bins: Vec<u32>,
    over: u64,
    count: u64,
    max_ns: u64,
}

impl Default for Histogram {
    fn default() -> Self {
        Histogram {
            bins: vec![0; BINS],
            over: 0,
            count: 0,
            max_ns: 0,
        }
    }
}

impl Histogram {
    pub fn record_ns(&mut self, ns: u64) {
        let us = (ns / 1_000) as usize;
        if us < BINS {
            self.bins[us] = self.bins[us].saturating_add(1);
        } else {
            self.over += 1;
        }
        self.count += 1;
        self.max_ns = self.max_ns.max(ns);
    }

    pub fn count(&self) -> u64 {
        self.count
    }

    pub fn max_us(&self) -> f64 {
        self.max_ns as f64 / 1e3
    }

    /// The `q` quantile (0..1) in µs, as the upper edge of its bin; 0 when
    /// empty, the maximum when it falls past the last bin.
    pub fn quantile_us(&self, q: f64) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let rank = ((q.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0u64;
        for (us, n) in self.bins.iter().enumerate() {
            seen += *n as u64;
            if seen >= rank {
                return (us + 1) as f64;
            }
        }
        self.max_us()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_of_a_known_spread() {
        let mut h = Histogram::default();
        for us in 0..100u64 {
            h.record_ns(us * 1_000 + 500);
        }
        assert_eq!(h.quantile_us(0.5), 50.0);
        assert_eq!(h.quantile_us(0.99), 99.0);
        assert_eq!(h.quantile_us(1.0), 100.0);
        assert!((h.max_us() - 99.5).abs() < 1e-9);
        h.record_ns(5_000_000_000);
        assert_eq!(h.quantile_us(1.0), 5_000_000.0);
    }
}
