//! Stop signals (SIGINT, SIGTERM, SIGHUP), caught whatever the process inherited.
//!
//! A process started in the background by a non-interactive shell inherits SIGINT (and
//! SIGQUIT) as *ignored*, and an ignored disposition survives `exec`: a node started that way
//! would never see Ctrl-C or `ros2 launch`'s SIGINT and would have to be killed. Like rclcpp,
//! which installs its own SIGINT/SIGTERM handlers, the node binaries and `suite_launcher`
//! install a handler here that only records the signal; their loops poll [`received`] and
//! stop in order (docs/ros.md, "Process hygiene").

use std::sync::atomic::{AtomicI32, Ordering};

/// The first stop signal received (0: none yet).
static RECEIVED: AtomicI32 = AtomicI32::new(0);

/// What a second stop signal does while the first is being handled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Second {
    /// Nothing more: the owner's shutdown is bounded (the launcher's).
    Record,
    /// `_exit(128 + signal)` at once: the user asked twice (a node stuck in its shutdown).
    Exit,
}

/// Set by [`install`]: whether a second signal exits at once.
static EXIT_ON_SECOND: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    // Only atomics and _exit: async-signal-safe.
    if RECEIVED
        .compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst)
        .is_err()
        && EXIT_ON_SECOND.load(Ordering::SeqCst) != 0
    {
        // SAFETY: _exit is async-signal-safe; nothing is flushed or unwound.
        unsafe { libc::_exit(128 + sig) };
    }
}

/// Routes `signals` to [`received`], replacing any inherited disposition (ignored included).
pub fn install(signals: &[libc::c_int], second: Second) -> std::io::Result<()> {
    EXIT_ON_SECOND.store(i32::from(second == Second::Exit), Ordering::SeqCst);
    for &sig in signals {
        // SAFETY: the handler only touches atomics (and _exit); sigaction with a zeroed,
        // then filled struct is the documented use.
        let rc = unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as *const () as libc::sighandler_t;
            action.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(sig, &action, std::ptr::null_mut())
        };
        if rc != 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok(())
}

/// The first stop signal received since [`install`], if any.
pub fn received() -> Option<i32> {
    match RECEIVED.load(Ordering::SeqCst) {
        0 => None,
        sig => Some(sig),
    }
}

/// The conventional name of a stop signal (`SIGINT`), for logs.
pub fn name(sig: i32) -> String {
    match sig {
        libc::SIGINT => "SIGINT".into(),
        libc::SIGTERM => "SIGTERM".into(),
        libc::SIGHUP => "SIGHUP".into(),
        other => format!("signal {other}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A handler installed over an *ignored* SIGINT sees a raised SIGINT: the disposition a
    /// background job inherits does not survive [`install`] (without it, `raise` would be a
    /// no-op and [`received`] would stay `None`). The only test of this module: the flag is
    /// process-wide.
    #[test]
    fn a_signal_ignored_before_install_is_received() {
        // SAFETY: setting SIGINT to SIG_IGN, then raising it in this test process only.
        unsafe { libc::signal(libc::SIGINT, libc::SIG_IGN) };
        install(&[libc::SIGINT], Second::Record).expect("sigaction");
        assert_eq!(received(), None);
        // SAFETY: the handler installed above only records the signal.
        assert_eq!(unsafe { libc::raise(libc::SIGINT) }, 0);
        assert_eq!(received(), Some(libc::SIGINT));
        assert_eq!(name(libc::SIGINT), "SIGINT");
    }
}
