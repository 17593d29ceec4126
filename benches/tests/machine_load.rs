//! The benches' reading of the machine's load (`machine`): exact on a known `/proc/stat`, and
//! on this machine it sees at least the load this test makes itself.

use ornithopter_benches::machine::{Load, MachineTicks};
use ornithopter_benches::thread_cpu_s;
use std::time::Instant;

/// The `cpu` line's fields are user nice system idle iowait irq softirq steal guest
/// guest_nice: busy = 10 + 1 + 5 + 3 + 2 = 21, idle = 100 + 4 = 104, steal 7 (the per-core
/// lines and guest time, already inside user, are not added). A second reading 50 busy,
/// 40 idle and 10 stolen ticks later is a load of 50 % busy and 10 % steal; a line with a
/// field missing, or counters that went backwards, give nothing.
#[test]
fn proc_stat_is_read_field_by_field() {
    let text = "cpu  10 1 5 100 4 3 2 7 9 0\ncpu0 5 0 2 50 2 1 1 3 4 0\nintr 1 2 3\n";
    let a = MachineTicks::parse(text).unwrap();
    assert_eq!(
        a,
        MachineTicks {
            busy: 21,
            idle: 104,
            steal: 7
        }
    );
    let b = MachineTicks {
        busy: a.busy + 50,
        idle: a.idle + 40,
        steal: a.steal + 10,
    };
    let load = Load::between(&a, &b).unwrap();
    assert_eq!((load.busy, load.steal), (0.5, 0.1));
    assert_eq!(MachineTicks::parse("cpu  1 2 3 4 5 6 7\n"), None);
    assert_eq!(Load::between(&b, &a), None);
    assert_eq!(Load::between(&a, &a), None);
}

/// Spinning one thread for 0.5 s keeps one core busy: the machine's busy share over that
/// time is at least this thread's CPU time over (wall time × cores), less a tick of
/// rounding at each end (0.8 of it). Other processes only add to the busy share; a reading
/// that missed the bench's own work would fail.
#[test]
fn this_machine_shows_the_load_of_a_spinning_thread() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as f64;
    let before = MachineTicks::read().expect("/proc/stat");
    let (c0, w0) = (thread_cpu_s().expect("CPU clock"), Instant::now());
    while w0.elapsed().as_secs_f64() < 0.5 {
        std::hint::black_box(0u64);
    }
    let own = (thread_cpu_s().expect("CPU clock") - c0) / (w0.elapsed().as_secs_f64() * cores);
    let load = Load::between(&before, &MachineTicks::read().expect("/proc/stat")).unwrap();
    assert!(
        load.busy >= 0.8 * own,
        "busy {:.3}, own share {own:.3}",
        load.busy
    );
    assert!((0.0..=1.0).contains(&load.steal));
}
