//! Wall-clock time shared by processes: CLOCK_MONOTONIC is one clock for
//! every process on the machine, so a stamp taken in one process can be
//! compared with the time read in another (latency measurements).
//! The model's sim time never comes from here.

/// CLOCK_MONOTONIC in nanoseconds.
pub fn monotonic_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid timespec; CLOCK_MONOTONIC always exists on
    // Linux, and the call only writes `ts`.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}
