//! A DDS entity creation that never returns starts the process afresh.
//!
//! RustDDS 0.15 can deadlock when a participant creates a reader or writer while its
//! discovery is busy matching the endpoints of participants that start at the same time
//! (seen in tests/hosts, eight processes started together: a node stuck in 1 of 15 runs,
//! and in 1 of 20 more; docs/ros.md, "Process hygiene"). Its discovery thread holds the
//! discovery database's read lock while it sends match notifications into the bounded
//! channel of the participant's event loop; the event loop waits for that read lock behind
//! our thread's request for the write lock (the new endpoint), and Linux's `RwLock` lets no
//! new reader past a waiting writer. None of the three threads moves again, and nothing inside the
//! process can release them.
//!
//! Every DDS entity creation of this crate runs inside a [`Creating`] guard. A process that
//! called [`restart_on_stall`] (the node binaries, the recorder and in-process suite of
//! `ornithopter run --transport dds[-record]`) has a thread that, once one creation has
//! lasted [`STALL_LIMIT`], logs it and replaces the process image with a fresh one: the same
//! program, arguments and environment, hence the same PID, process group, network
//! namespace, standard streams and parent-death signal, and a new participant. Nothing of
//! the run exists before its endpoints do, so nothing is lost. Attempts are counted in
//! [`ATTEMPT_VAR`]; after [`MAX_ATTEMPTS`] the process exits 1 naming the stall. A stop
//! signal received meanwhile ends the process with 128 + the signal instead.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// How long one entity creation may take before the process starts afresh (creations take
/// milliseconds, a few hundred on a loaded machine).
pub const STALL_LIMIT: Duration = Duration::from_secs(5);

/// How many process images may try (the first included) before the process gives up.
pub const MAX_ATTEMPTS: u32 = 4;

/// The environment variable carrying the attempt number (unset: 1).
pub const ATTEMPT_VAR: &str = "ORNITHOPTER_DDS_SETUP_ATTEMPT";

/// Fault injection for the tests (`nodes/ros/tests/processes.rs`): set to `1`, the first
/// attempt's first creation blocks for good, as the deadlock does.
pub const FAULT_VAR: &str = "ORNITHOPTER_FAULT_STALL_SETUP";

/// How often the watchdog looks.
const LOOK_PERIOD: Duration = Duration::from_millis(100);

/// Creations in progress: id -> what and since when.
#[derive(Default)]
struct Registry {
    active: Mutex<BTreeMap<u64, (String, Instant)>>,
    next: AtomicU64,
}

impl Registry {
    fn enter(&self, what: String, now: Instant) -> u64 {
        let id = self.next.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut map) = self.active.lock() {
            map.insert(id, (what, now));
        }
        id
    }

    fn leave(&self, id: u64) {
        if let Ok(mut map) = self.active.lock() {
            map.remove(&id);
        }
    }

    /// The oldest creation in progress at `now` and how long it has lasted.
    fn oldest(&self, now: Instant) -> Option<(String, Duration)> {
        let map = self.active.lock().ok()?;
        map.values()
            .min_by_key(|(_, t)| *t)
            .map(|(what, t)| (what.clone(), now.saturating_duration_since(*t)))
    }
}

/// This process's creations.
fn registry() -> &'static Registry {
    static REGISTRY: OnceLock<Registry> = OnceLock::new();
    REGISTRY.get_or_init(Registry::default)
}

/// A DDS entity creation in progress (see the module docs); ends when dropped.
#[must_use = "the creation is watched while the guard lives"]
pub struct Creating {
    id: u64,
}

/// Marks the creation of `what` (e.g. `writer /sim/grant of /sim_clock`) as in progress.
pub fn creating(what: impl Into<String>) -> Creating {
    let id = registry().enter(what.into(), Instant::now());
    if id == 0 && attempt() == 1 && std::env::var(FAULT_VAR).is_ok_and(|v| v == "1") {
        tracing::warn!("{FAULT_VAR}=1: this creation blocks (fault injection)");
        loop {
            std::thread::park();
        }
    }
    Creating { id }
}

impl Drop for Creating {
    fn drop(&mut self) {
        registry().leave(self.id);
    }
}

/// This process image's attempt number (1 for the first).
pub fn attempt() -> u32 {
    std::env::var(ATTEMPT_VAR)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .filter(|&n| n >= 1)
        .unwrap_or(1)
}

/// What a stalled process does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Replace the process image; the new one is attempt `n`.
    Restart(u32),
    /// Exit with this status.
    Exit(i32),
}

/// The decision for a stall of attempt `attempt` when stop signal `signal` (0: none) was
/// received: a stop wins, then a fresh image while attempts are left, then exit 1.
pub fn action(attempt: u32, signal: i32) -> Action {
    if signal != 0 {
        Action::Exit(128 + signal)
    } else if attempt < MAX_ATTEMPTS {
        Action::Restart(attempt + 1)
    } else {
        Action::Exit(1)
    }
}

/// Starts the watchdog thread of this process (once; later calls do nothing). `program` names
/// the process in the log.
pub fn restart_on_stall(program: &str) {
    static STARTED: OnceLock<()> = OnceLock::new();
    if STARTED.set(()).is_err() {
        return;
    }
    let name = program.to_string();
    let spawned = std::thread::Builder::new()
        .name("dds-setup-watchdog".into())
        .spawn(move || watch(&name));
    if let Err(e) = spawned {
        tracing::warn!("{program}: no DDS setup watchdog: {e}");
    }
}

fn watch(program: &str) {
    loop {
        std::thread::sleep(LOOK_PERIOD);
        let Some((what, lasted)) = registry().oldest(Instant::now()) else {
            continue;
        };
        if lasted < STALL_LIMIT {
            continue;
        }
        let n = attempt();
        let signal = crate::stop_signal::received().unwrap_or(0);
        match action(n, signal) {
            Action::Restart(next) => {
                tracing::warn!(
                    "{program}: DDS setup stalled for {:.1} s creating {what} (attempt {n} of \
                     {MAX_ATTEMPTS}): starting afresh as attempt {next}",
                    lasted.as_secs_f64()
                );
                let e = reexec(next);
                tracing::error!("{program}: cannot start afresh: {e}");
                exit(1);
            }
            Action::Exit(code) => {
                tracing::error!(
                    "{program}: DDS setup stalled for {:.1} s creating {what} (attempt {n} of \
                     {MAX_ATTEMPTS}); exiting with {code}",
                    lasted.as_secs_f64()
                );
                exit(code);
            }
        }
    }
}

/// Replaces the process image with this program (same argv[0], arguments, environment but
/// the attempt); returns only on failure.
fn reexec(next: u32) -> std::io::Error {
    use std::os::unix::process::CommandExt;
    let mut args = std::env::args_os();
    let arg0 = args.next().unwrap_or_default();
    std::process::Command::new("/proc/self/exe")
        .arg0(arg0)
        .args(args)
        .env(ATTEMPT_VAR, next.to_string())
        .exec()
}

/// Exits at once: the other threads are stuck and must not be waited for.
fn exit(code: i32) -> ! {
    use std::io::Write as _;
    let _ = std::io::stderr().flush();
    // SAFETY: _exit ends the process without running destructors or atexit handlers, which
    // could wait on the deadlocked threads.
    unsafe { libc::_exit(code) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stop signal ends a stalled process with 128 + the signal whatever the attempt;
    /// otherwise attempts 1-3 start afresh as the next one and the fourth exits 1.
    #[test]
    fn a_stall_restarts_until_the_attempts_are_spent() {
        assert_eq!(action(1, 0), Action::Restart(2));
        assert_eq!(action(3, 0), Action::Restart(4));
        assert_eq!(action(MAX_ATTEMPTS, 0), Action::Exit(1));
        assert_eq!(action(1, libc::SIGTERM), Action::Exit(128 + libc::SIGTERM));
    }

    /// The watchdog sees the oldest creation in progress and forgets one that ended.
    #[test]
    fn the_oldest_creation_in_progress_is_watched() {
        let r = Registry::default();
        let t0 = Instant::now();
        let a = r.enter("first".into(), t0);
        let b = r.enter("second".into(), t0 + Duration::from_millis(20));
        let (what, lasted) = r.oldest(t0 + Duration::from_millis(50)).unwrap();
        assert_eq!(
            (what.as_str(), lasted),
            ("first", Duration::from_millis(50))
        );
        r.leave(a);
        let (what, lasted) = r.oldest(t0 + Duration::from_millis(50)).unwrap();
        assert_eq!(
            (what.as_str(), lasted),
            ("second", Duration::from_millis(30))
        );
        r.leave(b);
        assert!(r.oldest(t0).is_none());
    }
}
