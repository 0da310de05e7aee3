//! Crash-safe incremental output for long runs, and `--resume`.
//!
//! A command that writes a directory of results over hours (`validate`, `sweep`) opens a
//! [`Journal`] on the directory the user named. Its result files grow batch by batch,
//! and after each batch [`Journal::commit`] makes the batch durable:
//!
//! ```text
//! 1. flush every result file and fsync it            (the batch's bytes are on disk)
//! 2. write .trigrasp-run/manifest.json atomically     (temp file, fsync, rename, fsync dir)
//!    recording: units done, each file's committed length, the command's `extra` state
//! ```
//!
//! A run killed at any instant (SIGKILL, power loss) therefore leaves files whose first
//! `committed` bytes are exactly what an uninterrupted run writes first, plus perhaps a
//! torn tail. Opening the same directory with [`Mode::Resume`] checks that the run's
//! [`RunIdentity`] is the same, truncates every file to its committed length, and tells
//! the command how many units are done, so it continues from there; the finished
//! directory is byte for byte that of an uninterrupted run (the manifest included: it
//! holds no time stamps).
//!
//! **Atomic output and incremental writing.** While a run is going, or after it was
//! killed, the manifest says `"complete": false` and only the committed prefix of each
//! file is meaningful. [`Journal::finish`] sets `"complete": true`. A fresh run refuses a
//! directory that holds a run, finished or not ([`claim`]: it would destroy resumable
//! work or a finished campaign), unless told to resume it ([`Mode::Resume`]) or to
//! replace it ([`Mode::Force`]); no command writes into another command's run.
//!
//! **State for summaries.** Besides the result files, each journal has a records file
//! (`.trigrasp-run/records.jsonl`): one JSON value per finished unit, written with
//! [`Journal::record`] and read back on resume with [`Journal::records`], so that a
//! summary over the whole run can be rebuilt without redoing the work.
//!
//! How a command adopts it (this is what `validate` does):
//!
//! ```no_run
//! use std::io::Write;
//! use trigrasp::output::journal::{Journal, Mode, RunIdentity};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let id = RunIdentity::new("sweep", serde_json::json!({"seed": 1, "grasps": 500}));
//! let mut j = Journal::open("out".as_ref(), &id, &["sweep.csv"], Mode::Fresh)?;
//! if j.units_done() == 0 {
//!     j.writer("sweep.csv")?.write_all(b"half_angle_deg,fc\n")?; // the header
//!     j.commit(0, serde_json::Value::Null)?;
//! }
//! let rows: Vec<u64> = j.records()?; // state of the units already done (after a resume)
//! for unit in j.units_done()..10 {
//!     writeln!(j.writer("sweep.csv")?, "{unit},0.1")?;
//!     j.record(&unit)?;
//!     j.commit(unit + 1, serde_json::Value::Null)?; // per batch, not necessarily per unit
//! }
//! j.finish(10, serde_json::Value::Null)?;
//! # let _ = rows; Ok(()) }
//! ```

mod claim;
mod identity;
mod lock;
mod manifest;
mod run;

pub use claim::{claim, Mode, RunState};
pub use identity::{fnv1a64, RunIdentity};
pub(crate) use lock::open_run_dir;
pub use lock::RunLock;
pub use manifest::{write_file_atomic, Manifest};
pub use run::Journal;

/// The hidden directory, inside the output directory, that holds the journal.
pub const JOURNAL_DIR: &str = ".trigrasp-run";

/// The manifest's file name inside [`JOURNAL_DIR`].
pub const MANIFEST_FILE: &str = "manifest.json";

/// The records file's name inside [`JOURNAL_DIR`].
pub const RECORDS_FILE: &str = "records.jsonl";

/// A copy of the scenario file's bytes inside [`JOURNAL_DIR`], so that a run directory
/// is self-contained (`merge` rebuilds summaries and charts from it).
pub const SCENARIO_FILE: &str = "scenario.toml";

/// The manifest format written by this version; another format is refused by a resume
/// and by a merge, naming both formats. Format 2 records a
/// [`FileSum`](crate::output::FileSum) (length and BLAKE3) of every data file, where
/// format 1 had lengths only; format 3 names the physics `simulation` in every command's
/// identity, where format 2's `sweep` called it `sim`.
pub const MANIFEST_FORMAT: u32 = 3;

/// The largest manifest read back, in bytes.
pub const MAX_MANIFEST_BYTES: u64 = 16 << 20;

/// The lock file's name inside [`JOURNAL_DIR`].
pub const LOCK_FILE: &str = "lock";
