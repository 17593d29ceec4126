//! Helpers shared by the command-line tests.

use std::process::{Command, Output};

/// The `ornithopter` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ornithopter"))
}

/// Asserts that the command exited with `code`, showing `context` and its stderr otherwise.
#[track_caller]
pub fn assert_exit(o: &Output, code: i32, context: &str) {
    assert_eq!(
        o.status.code(),
        Some(code),
        "{context}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}
