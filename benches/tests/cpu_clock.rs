//! The benches' CPU clock (`thread_cpu_s`): fine-grained and bounded by the wall clock.

use ornithopter_benches::thread_cpu_s;
use std::time::Instant;

/// Spinning on the clock, each change it shows is the time of a few reads (µs), not a
/// scheduler tick: a clock that advanced only at ticks (4 ms at 250 Hz, as
/// `/proc/thread-self/schedstat` does) would change by about a tick each time, and five
/// changes in a row under 1 ms would not happen. Over 20 ms of spinning the thread's CPU time
/// is positive and at most the wall time that passed (a thread cannot run longer than the
/// time elapsed), with a 1 ms allowance for the reads.
#[test]
fn the_thread_cpu_clock_is_fine_grained_and_bounded_by_the_wall_clock() {
    let Some(mut last) = thread_cpu_s() else {
        panic!("CLOCK_THREAD_CPUTIME_ID refused")
    };
    for _ in 0..5 {
        let next = loop {
            let c = thread_cpu_s().unwrap_or(last);
            if c != last {
                break c;
            }
        };
        let change = next - last;
        assert!(
            change > 0.0 && change < 1e-3,
            "a change of the CPU clock of {change} s"
        );
        last = next;
    }
    let (w0, c1) = (Instant::now(), thread_cpu_s().unwrap_or(f64::NAN));
    while w0.elapsed().as_secs_f64() < 0.02 {
        std::hint::black_box(0u64);
    }
    let cpu = thread_cpu_s().unwrap_or(f64::NAN) - c1;
    let wall = w0.elapsed().as_secs_f64();
    assert!(
        cpu > 0.0 && cpu <= wall + 1e-3,
        "cpu {cpu} s, wall {wall} s"
    );
}
