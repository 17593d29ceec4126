//! Coordinated checkpoints on disk: each participant's state at an exchange boundary,
//! written atomically (a temporary file renamed over the final name, so a process killed
//! mid-write leaves the previous checkpoints intact), one file per participant and step, in
//! a directory per run:
//!
//! `$ORNITHOPTER_CHECKPOINT_DIR/run-<run id>/<node>.<step>.ckpt` (default directory: the
//! system's temporary directory, `ornithopter-checkpoints`), `<node>` being the fully
//! qualified name with `_` for `/` (`left_motor`). A file is the magic `ORNCKPT1`, the step
//! (u64, little-endian) and the state in CDR (every float as its 8 bytes). The files protect
//! against the death of a process, not of the host: nothing is synced to the disk.
//!
//! A motor also keeps a journal of the voltage commands it applied (`<node>.commands`, one
//! line `step volts-bits` each), so that a rollback, also in a restarted process, applies
//! them again at the same steps.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;

/// What went wrong with a checkpoint.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckpointError {
    /// A file could not be written, read or removed.
    #[error("{node}: checkpoint file {path}: {message}")]
    Io {
        /// Node name.
        node: String,
        /// The file or directory.
        path: String,
        /// The OS error.
        message: String,
    },
    /// A file does not hold the checkpoint it should.
    #[error("{node}: checkpoint file {path} is not the checkpoint of step {step}: {what}")]
    Corrupt {
        /// Node name.
        node: String,
        /// The file.
        path: String,
        /// The step expected.
        step: u64,
        /// What is wrong.
        what: String,
    },
    /// A state could not be (de)serialised.
    #[error("{node}: checkpoint state: {message}")]
    Encoding {
        /// Node name.
        node: String,
        /// The serialiser's error.
        message: String,
    },
}

const MAGIC: &[u8; 8] = b"ORNCKPT1";

/// The base directory of checkpoints: `$ORNITHOPTER_CHECKPOINT_DIR`, else
/// `<temporary directory>/ornithopter-checkpoints`.
pub fn base_dir() -> PathBuf {
    match std::env::var_os("ORNITHOPTER_CHECKPOINT_DIR") {
        Some(d) if !d.is_empty() => PathBuf::from(d),
        _ => std::env::temp_dir().join("ornithopter-checkpoints"),
    }
}

/// Removes the checkpoints of run `run_id` (its directory under [`base_dir`]), when nothing
/// can restart a participant of it any more: `suite_launcher` when it exits, the in-process
/// suite when its threads are done.
pub fn remove_run(run_id: u64) {
    let base = base_dir();
    let _ = std::fs::remove_dir_all(run_dir(&base, run_id));
    // The base directory too, when no other run has checkpoints there.
    let _ = std::fs::remove_dir(&base);
}

/// The directory of run `run_id`'s checkpoints under `base`.
fn run_dir(base: &Path, run_id: u64) -> PathBuf {
    base.join(format!("run-{run_id:016x}"))
}

/// The state a participant restores: its checkpoint (`saved`) decoded, or `initial` when
/// there is none (a rollback to the start of the run).
pub fn decode_or<T: DeserializeOwned + Clone>(
    node: &str,
    saved: Option<&[u8]>,
    initial: &T,
) -> Result<T, CheckpointError> {
    match saved {
        Some(bytes) => decode(node, bytes),
        None => Ok(initial.clone()),
    }
}

/// `state` in CDR, little-endian.
pub fn encode<T: Serialize>(node: &str, state: &T) -> Result<Vec<u8>, CheckpointError> {
    cdr_encoding::to_vec::<T, byteorder::LittleEndian>(state).map_err(|e| {
        CheckpointError::Encoding {
            node: node.to_string(),
            message: e.to_string(),
        }
    })
}

/// A state from its CDR bytes (all of them).
pub fn decode<T: DeserializeOwned>(node: &str, bytes: &[u8]) -> Result<T, CheckpointError> {
    let err = |message: String| CheckpointError::Encoding {
        node: node.to_string(),
        message,
    };
    let (value, used) = cdr_encoding::from_bytes::<T, byteorder::LittleEndian>(bytes)
        .map_err(|e| err(e.to_string()))?;
    // CDR pads to the alignment of the last field at most.
    if bytes.len().saturating_sub(used) >= 8 {
        return Err(err(format!("{} bytes, {used} decoded", bytes.len())));
    }
    Ok(value)
}

/// One participant's checkpoint files of one run.
#[derive(Debug, Clone)]
pub struct CheckpointStore {
    node: String,
    dir: PathBuf,
    stem: String,
}

impl CheckpointStore {
    /// The files of `node` in run `run_id` under `base` (the directory is created).
    pub fn open(base: &Path, run_id: u64, node: &str) -> Result<Self, CheckpointError> {
        let dir = run_dir(base, run_id);
        std::fs::create_dir_all(&dir).map_err(|e| CheckpointError::Io {
            node: node.to_string(),
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        Ok(Self {
            node: node.to_string(),
            stem: node.trim_start_matches('/').replace('/', "_"),
            dir,
        })
    }

    /// The run's directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn path(&self, step: u64) -> PathBuf {
        self.dir.join(format!("{}.{step:020}.ckpt", self.stem))
    }

    fn io(&self, path: &Path, e: std::io::Error) -> CheckpointError {
        CheckpointError::Io {
            node: self.node.clone(),
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }

    /// Writes the checkpoint of `step` atomically; returns the bytes written.
    pub fn write(&self, step: u64, state: &[u8]) -> Result<usize, CheckpointError> {
        let path = self.path(step);
        let tmp = path.with_extension("tmp");
        let mut bytes = Vec::with_capacity(16 + state.len());
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&step.to_le_bytes());
        bytes.extend_from_slice(state);
        let write = || -> std::io::Result<()> {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(&bytes)?;
            drop(f);
            std::fs::rename(&tmp, &path)
        };
        write().map_err(|e| self.io(&path, e))?;
        Ok(bytes.len())
    }

    /// The state saved at `step`.
    pub fn read(&self, step: u64) -> Result<Vec<u8>, CheckpointError> {
        let path = self.path(step);
        let bytes = std::fs::read(&path).map_err(|e| self.io(&path, e))?;
        let corrupt = |what: String| CheckpointError::Corrupt {
            node: self.node.clone(),
            path: path.display().to_string(),
            step,
            what,
        };
        if bytes.len() < 16 || &bytes[..8] != MAGIC {
            return Err(corrupt("no ORNCKPT1 header".into()));
        }
        let mut saved = [0u8; 8];
        saved.copy_from_slice(&bytes[8..16]);
        let saved = u64::from_le_bytes(saved);
        if saved != step {
            return Err(corrupt(format!("it holds step {saved}")));
        }
        Ok(bytes[16..].to_vec())
    }

    /// Steps of the checkpoints on disk, ascending.
    pub fn steps(&self) -> Vec<u64> {
        let prefix = format!("{}.", self.stem);
        let mut steps: Vec<u64> = std::fs::read_dir(&self.dir)
            .map(|entries| {
                entries
                    .filter_map(|e| e.ok())
                    .filter_map(|e| {
                        let name = e.file_name().into_string().ok()?;
                        let step = name.strip_prefix(&prefix)?.strip_suffix(".ckpt")?;
                        step.parse().ok()
                    })
                    .collect()
            })
            .unwrap_or_default();
        steps.sort_unstable();
        steps
    }

    /// Removes the checkpoints of the steps `drop` selects (best effort: a file that cannot
    /// be removed stays, it is never read for another step).
    pub fn remove_where(&self, drop: impl Fn(u64) -> bool) {
        for step in self.steps().into_iter().filter(|&s| drop(s)) {
            let _ = std::fs::remove_file(self.path(step));
        }
    }

    fn journal(&self) -> PathBuf {
        self.dir.join(format!("{}.commands", self.stem))
    }

    /// Appends an applied command (step, volts) to the journal.
    pub fn append_command(&self, step: u64, volts: f64) -> Result<(), CheckpointError> {
        let path = self.journal();
        let append = || -> std::io::Result<()> {
            let mut f = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&path)?;
            writeln!(f, "{step} {:016x}", volts.to_bits())
        };
        append().map_err(|e| self.io(&path, e))
    }

    /// Rewrites the journal with `commands` only (after a rollback dropped the later ones).
    pub fn rewrite_commands(&self, commands: &[(u64, f64)]) -> Result<(), CheckpointError> {
        let path = self.journal();
        let mut text = String::new();
        for (step, volts) in commands {
            text.push_str(&format!("{step} {:016x}\n", volts.to_bits()));
        }
        let tmp = path.with_extension("tmp");
        std::fs::write(&tmp, text)
            .and_then(|()| std::fs::rename(&tmp, &path))
            .map_err(|e| self.io(&path, e))
    }

    /// The journal's commands (step, volts) in order; none when there is no journal.
    pub fn commands(&self) -> Result<Vec<(u64, f64)>, CheckpointError> {
        let path = self.journal();
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
            Err(e) => return Err(self.io(&path, e)),
        };
        text.lines()
            .map(|line| {
                let mut parts = line.split_whitespace();
                let step = parts.next().and_then(|s| s.parse::<u64>().ok());
                let bits = parts.next().and_then(|b| u64::from_str_radix(b, 16).ok());
                match (step, bits) {
                    (Some(s), Some(b)) => Ok((s, f64::from_bits(b))),
                    _ => Err(CheckpointError::Corrupt {
                        node: self.node.clone(),
                        path: path.display().to_string(),
                        step: 0,
                        what: format!("journal line `{line}`"),
                    }),
                }
            })
            .collect()
    }

    /// Removes every file of this participant, and the run's directory once it is empty
    /// (at the end of a run that finished).
    pub fn remove_all(&self) {
        self.remove_where(|_| true);
        let _ = std::fs::remove_file(self.journal());
        let _ = std::fs::remove_dir(&self.dir);
    }
}

/// The run id of `$ORNITHOPTER_RUN_ID` (`None` when unset or empty).
pub fn run_id_from_env() -> Result<Option<u64>, String> {
    match std::env::var(crate::protocol::RUN_ID_VAR) {
        Ok(v) if !v.trim().is_empty() => crate::protocol::parse_run_id(&v).map(Some),
        _ => Ok(None),
    }
}

/// A fresh 64-bit id: the time, the process id and the standard library's per-process
/// random hash keys, mixed (run ids, incarnations).
pub fn fresh_id() -> u64 {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos()),
    );
    h.write_u32(std::process::id());
    h.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A state written and read back is the same bits (NaN payload, −0.0, subnormals
    /// included); reading another step, a truncated or foreign file is an error naming it;
    /// pruning keeps exactly the selected steps; the journal round-trips the volts exactly.
    #[test]
    fn files_round_trip_exactly_and_bad_files_are_named() {
        let base = std::env::temp_dir().join(format!("orn-ckpt-test-{}", fresh_id()));
        let store = CheckpointStore::open(&base, 0xabc, "/left/motor").unwrap();
        let values = (
            vec![
                f64::from_bits(0x7ff8_dead_beef_0001),
                -0.0,
                5e-324,
                1.0 / 3.0,
            ],
            Some((7u64, -2i64)),
            [0.1f64; 12],
        );
        let bytes = encode("/left/motor", &values).unwrap();
        for step in [15, 31, 47] {
            store.write(step, &bytes).unwrap();
        }
        type V = (Vec<f64>, Option<(u64, i64)>, [f64; 12]);
        let back: V = decode("/left/motor", &store.read(31).unwrap()).unwrap();
        let bits = |v: &V| {
            (
                v.0.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                v.1,
                v.2,
            )
        };
        assert_eq!(bits(&back), bits(&values));
        assert_eq!(store.steps(), [15, 31, 47]);
        let e = store.read(63).unwrap_err();
        assert!(
            e.to_string().contains("left_motor.00000000000000000063"),
            "{e}"
        );
        std::fs::write(store.path(63), b"ORNCKPT1\x0f\0\0\0\0\0\0\0").unwrap();
        let e = store.read(63).unwrap_err();
        assert!(e.to_string().contains("holds step 15"), "{e}");
        assert!(decode::<V>("/left/motor", &bytes[..bytes.len() - 9]).is_err());
        store.remove_where(|s| s < 31);
        assert_eq!(store.steps(), [31, 47, 63]);
        store.append_command(16, 4.5).unwrap();
        store.append_command(48, 0.1 + 0.2).unwrap();
        assert_eq!(store.commands().unwrap(), [(16, 4.5), (48, 0.1 + 0.2)]);
        store.rewrite_commands(&[(16, 4.5)]).unwrap();
        assert_eq!(store.commands().unwrap(), [(16, 4.5)]);
        store.remove_all();
        assert!(!store.dir().exists());
        let _ = std::fs::remove_dir(&base);
        assert_ne!(fresh_id(), fresh_id());
    }
}
