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

/// How long a receiver spins around a sample's due time: `max_us`, but
/// never more than a tenth of the frame (a 1 kHz loop spins 100 µs).
pub fn spin_window(dt_s: f64, max_us: u64) -> std::time::Duration {
    let tenth = (dt_s.max(0.0) * 1e5) as u64; // dt/10 in µs
    std::time::Duration::from_micros(max_us.min(tenth))
}

/// Ask the kernel to wake this process's sleeps on time: the default 50 µs
/// timer slack would otherwise add up to 50 µs to every frame's wake-up.
pub fn tighten_timer_slack() {
    // SAFETY: PR_SET_TIMERSLACK takes a plain integer and touches no memory.
    unsafe {
        libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong);
    }
}

/// Ask for SCHED_FIFO at `priority` (1–99) for this process, so a build or
/// a browser on the same cores cannot push a frame past its deadline.
/// Needs CAP_SYS_NICE (or root, or an rtprio limit); the error says why.
pub fn request_realtime(priority: i32) -> Result<(), String> {
    let p = libc::sched_param {
        sched_priority: priority.clamp(1, 99),
    };
    // SAFETY: pid 0 is this process; `p` is a valid sched_param.
    let rc = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &p) };
    if rc == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error().to_string())
    }
}
