//! Helpers shared by the command-line tests.
// Each test crate uses a part of this module.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::ops::Deref;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A test's own path under the temporary directory (`ornithopter-NAME-PID`), empty at the
/// start and removed, file or directory, when dropped: also when the test fails.
pub struct Scratch(PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Self {
        Self::at(format!("ornithopter-{name}-{}", std::process::id()))
    }

    /// A file `ornithopter-NAME-PID.EXT`.
    pub fn file(name: &str, ext: &str) -> Self {
        Self::at(format!("ornithopter-{name}-{}.{ext}", std::process::id()))
    }

    fn at(file_name: String) -> Self {
        let path = std::env::temp_dir().join(file_name);
        remove(&path);
        Self(path)
    }
}

fn remove(path: &Path) {
    let _ = std::fs::remove_dir_all(path);
    let _ = std::fs::remove_file(path);
}

impl Drop for Scratch {
    fn drop(&mut self) {
        remove(&self.0);
    }
}

impl Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<OsStr> for Scratch {
    fn as_ref(&self) -> &OsStr {
        self.0.as_os_str()
    }
}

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
