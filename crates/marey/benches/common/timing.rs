//! CPU-time measurement for the criterion benches (included by path from each bench file, in
//! marey and in marey-io): times are **on-CPU time** (Linux `clock_gettime`), so that a loaded
//! machine's waiting does not count; wall time elsewhere, or with `MAREY_BENCH_WALL=1`.
#![allow(dead_code)] // each bench uses the clocks it needs

use std::time::{Duration, Instant};

/// `CLOCK_THREAD_CPUTIME_ID`: the calling thread's CPU time.
pub const THREAD: i32 = 3;
/// `CLOCK_PROCESS_CPUTIME_ID`: every thread of the process together.
pub const PROCESS: i32 = 2;

/// Nanoseconds `clock` (one of [`THREAD`], [`PROCESS`]) has run on a CPU, on Linux.
#[cfg(target_os = "linux")]
fn clock_ns(clock: i32) -> Option<u64> {
    #[repr(C)]
    struct Timespec {
        sec: i64,
        nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    if std::env::var_os("MAREY_BENCH_WALL").is_some() {
        return None;
    }
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: clock_gettime writes one timespec (two 64-bit fields on 64-bit Linux) into `ts`.
    let rc = unsafe { clock_gettime(clock, &mut ts) };
    (rc == 0).then(|| ts.sec as u64 * 1_000_000_000 + ts.nsec as u64)
}

#[cfg(not(target_os = "linux"))]
fn clock_ns(_: i32) -> Option<u64> {
    None
}

/// Runs `f` `iters` times and returns the CPU time of `clock` (or wall time) for all of them.
pub fn timed_on(clock: i32, iters: u64, mut f: impl FnMut()) -> Duration {
    let (c0, w0) = (clock_ns(clock), Instant::now());
    for _ in 0..iters {
        f();
    }
    match (c0, clock_ns(clock)) {
        (Some(a), Some(b)) => Duration::from_nanos(b - a),
        _ => w0.elapsed(),
    }
}

/// Runs `f` `iters` times and returns the benchmark thread's CPU time for all of them.
pub fn timed(iters: u64, f: impl FnMut()) -> Duration {
    timed_on(THREAD, iters, f)
}
