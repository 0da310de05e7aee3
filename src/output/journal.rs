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

use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::output::checksum::{FileSum, SummedFile};
use crate::output::temp::{locked_temp_file, no_locks_here, remove_stray_temps};
use crate::Error;

/// The hidden directory, inside the output directory, that holds the journal.
pub const JOURNAL_DIR: &str = ".trigrasp-run";

/// The manifest's file name inside [`JOURNAL_DIR`].
pub const MANIFEST_FILE: &str = "manifest.json";

/// The records file's name inside [`JOURNAL_DIR`].
pub const RECORDS_FILE: &str = "records.jsonl";

/// A copy of the scenario file's bytes inside [`JOURNAL_DIR`], so that a run directory
/// is self-contained (`merge` rebuilds summaries and charts from it).
pub const SCENARIO_FILE: &str = "scenario.toml";

/// The manifest format written by this version; another format is refused on resume.
/// Format 2 records a [`FileSum`] (length and BLAKE3) of every data file, where format 1
/// had lengths only.
pub const MANIFEST_FORMAT: u32 = 2;

/// The largest manifest read back, in bytes.
pub const MAX_MANIFEST_BYTES: u64 = 16 << 20;

/// What makes two runs the same run: the tool version, the command, and every input that
/// changes what is written (a hash of the scenario file's bytes, the seed, the counts,
/// the physics). A run can only be resumed by the same identity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunIdentity {
    /// `trigrasp`'s version.
    pub version: String,
    /// The command (`validate`, `sweep`).
    pub command: String,
    /// The command's parameters (any JSON; object keys are sorted, so it is canonical).
    pub params: serde_json::Value,
}

impl RunIdentity {
    /// The identity of `command` with `params`, for this version of the tool.
    ///
    /// ```
    /// let a = trigrasp::output::journal::RunIdentity::new("validate", serde_json::json!({"seed": 1}));
    /// let b = trigrasp::output::journal::RunIdentity::new("validate", serde_json::json!({"seed": 2}));
    /// assert_ne!(a.hash(), b.hash());
    /// ```
    pub fn new(command: &str, params: serde_json::Value) -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").to_string(),
            command: command.to_string(),
            params,
        }
    }

    /// FNV-1a (64 bit) of the canonical JSON of the identity, as 16 hex digits.
    pub fn hash(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        format!("{:016x}", fnv1a64(text.as_bytes()))
    }

    /// The first thing that differs from `other`, for an error message.
    pub(crate) fn difference(&self, other: &RunIdentity) -> String {
        if self.version != other.version {
            return format!("trigrasp version {} vs {}", other.version, self.version);
        }
        if self.command != other.command {
            return format!("command {} vs {}", other.command, self.command);
        }
        if let (Some(a), Some(b)) = (self.params.as_object(), other.params.as_object()) {
            for (k, v) in a {
                if b.get(k) != Some(v) {
                    return k.to_string();
                }
            }
            for k in b.keys() {
                if !a.contains_key(k) {
                    return k.to_string();
                }
            }
        }
        "parameters".into()
    }
}

/// FNV-1a, 64 bit: a stable, dependency-free hash for identities (not for security).
///
/// ```text
/// h = 0xcbf29ce484222325;  for each byte b:  h = (h ^ b) · 0x100000001b3  (mod 2^64)
/// ```
///
/// ```
/// assert_eq!(trigrasp::output::journal::fnv1a64(b""), 0xcbf29ce484222325);
/// assert_eq!(trigrasp::output::journal::fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
/// ```
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The manifest: `.trigrasp-run/manifest.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_FORMAT`].
    pub format: u32,
    /// [`RunIdentity::hash`] of `identity`.
    pub identity_hash: String,
    /// The run's identity.
    pub identity: RunIdentity,
    /// Units (grasps, half-angles…) whose output is committed.
    pub units_done: u64,
    /// Whether the run finished.
    pub complete: bool,
    /// Committed length and checksum of each data file (paths relative to the output
    /// directory): the appended result files and the records file (their committed
    /// prefix), and the side files written whole ([`Journal::write_side`],
    /// [`Journal::seal`]). `merge` and `--resume` refuse a file that does not match.
    pub files: BTreeMap<String, FileSum>,
    /// The command's own committed state (e.g. how many side files it has written).
    pub extra: serde_json::Value,
    /// Whether the finished run's records file was dropped
    /// ([`Journal::drop_records_at_finish`]): its results are final, and it can be
    /// neither resumed nor merged. Absent (false) otherwise.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub journal_dropped: bool,
}

/// Whether to start a run or continue one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Start: the directory must not hold a run (finished or not).
    Fresh,
    /// Start, replacing a run of the same command that the directory holds (`--force`).
    Force,
    /// Continue the run in the directory, which must have the same identity (a
    /// finished one is then finished again, to the same bytes).
    Resume,
}

/// The one check of every command that writes a run directory (`validate`, `sweep`,
/// `sample --shard`, `merge`) before it writes anything: whether `dir` may receive a run
/// of `command` in `mode`. Returns the manifest the directory holds, if any.
///
/// Refused, as [`Error::Usage`] naming `--output` or `--resume` (exit code 2), changing
/// nothing:
/// - `dir` exists and is not a directory;
/// - `dir` holds a run of another command (its files would be mixed with this one's),
///   whatever the mode;
/// - [`Mode::Fresh`] and `dir` holds a run of `command`, finished or not (`--resume`
///   continues or reuses it, `--force` replaces it);
/// - [`Mode::Resume`] and `dir` holds no run.
///
/// ```
/// use trigrasp::output::journal::{claim, Mode};
/// let d = tempfile::tempdir()?;
/// assert!(claim(d.path(), "sweep", Mode::Fresh, true)?.is_none()); // an empty directory
/// assert!(claim(d.path(), "sweep", Mode::Resume, true).is_err()); // nothing to resume
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// `resumable` says whether the command has `--resume` (the message suggests it then).
pub fn claim(
    dir: &Path,
    command: &str,
    mode: Mode,
    resumable: bool,
) -> Result<Option<Manifest>, Error> {
    if dir.exists() && !dir.is_dir() {
        return Err(usage(
            "--output",
            format!("{} exists and is not a directory", dir.display()),
        ));
    }
    let old = read_manifest(dir)?;
    let Some(m) = old else {
        if mode == Mode::Resume {
            return Err(no_run_to_resume(dir));
        }
        return Ok(None);
    };
    let state = if m.complete {
        "a finished"
    } else {
        "an unfinished"
    };
    if m.identity.command != command {
        return Err(usage(
            "--output",
            format!(
                "{} holds {state} {} run; {command} does not write into another command's \
                 run directory: choose another directory, or remove that one",
                dir.display(),
                m.identity.command
            ),
        ));
    }
    if mode == Mode::Fresh {
        let problem = if !resumable {
            format!(
                "{} holds {state} {command} run; add --force to replace it, or choose \
                 another directory",
                dir.display()
            )
        } else if m.complete {
            format!(
                "{} holds a finished {command} run; add --resume to keep it (with the same \
                 parameters there is nothing to redo), --force to replace it, or choose \
                 another directory",
                dir.display()
            )
        } else {
            format!(
                "{} holds an unfinished {command} run ({} units done); add --resume to \
                 continue it, --force to replace it, or choose another directory",
                dir.display(),
                m.units_done
            )
        };
        return Err(usage("--output", problem));
    }
    Ok(Some(m))
}

/// An open run directory (see the module docs).
pub struct Journal {
    dir: PathBuf,
    manifest: Manifest,
    writers: Vec<(String, BufWriter<SummedFile>)>,
    started: bool,
    keep_records: bool,
    write_records: bool,
    _lock: RunLock,
}

/// The lock file's name inside [`JOURNAL_DIR`].
pub const LOCK_FILE: &str = "lock";

/// An exclusive advisory lock (`flock`) on a run directory, through the empty file
/// `.trigrasp-run/lock`, held while the value lives: one writer per run directory. The
/// system drops it when the process ends, however it ends (SIGKILL included), so a
/// killed run's directory can be resumed at once.
///
/// ```
/// let d = tempfile::tempdir()?;
/// std::fs::create_dir(d.path().join(".trigrasp-run"))?;
/// let held = trigrasp::output::journal::RunLock::acquire(d.path())?;
/// let err = trigrasp::output::journal::RunLock::acquire(d.path()).err().unwrap();
/// assert!(err.to_string().contains("in use by another trigrasp run"));
/// drop(held);
/// assert!(trigrasp::output::journal::RunLock::acquire(d.path()).is_ok());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct RunLock {
    _file: Option<File>,
}

impl RunLock {
    /// Takes the lock of the run directory `dir` (whose [`JOURNAL_DIR`] must exist),
    /// without waiting.
    ///
    /// Edge cases: a lock held by another process (or another handle) is an
    /// [`Error::Usage`] naming `--output` (exit code 2); on a file system without locks
    /// (`ENOLCK`, `ENOSYS`, `EOPNOTSUPP`: some network file systems) the run goes on
    /// unlocked, as it did before locks existed.
    pub fn acquire(dir: &Path) -> Result<Self, Error> {
        let path = dir.join(JOURNAL_DIR).join(LOCK_FILE);
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| Error::io(&path, e))?;
        match file.try_lock() {
            Ok(()) => Ok(Self { _file: Some(file) }),
            Err(fs::TryLockError::WouldBlock) => Err(usage(
                "--output",
                format!(
                    "{} is in use by another trigrasp run (it holds {JOURNAL_DIR}/{LOCK_FILE}); \
                     wait for it to finish, or stop it, then --resume",
                    dir.display()
                ),
            )),
            Err(fs::TryLockError::Error(e)) if no_locks_here(&e) => Ok(Self { _file: None }),
            Err(fs::TryLockError::Error(e)) => Err(Error::io(&path, e)),
        }
    }
}

/// The start every command that writes a run directory shares (`validate`, `sweep`,
/// `calibrate` through [`Journal::open`]; `sample --shard` and `merge` through
/// [`crate::output::OutputDir::create`]), before it writes anything of its own:
///
/// ```text
/// 1. refuse an empty path, a path that is not a directory, a symlink inside the run
///    directory (--resume: a directory with no run)
/// 2. create DIR/.trigrasp-run and take the run lock (a second writer is refused)
/// 3. finish a replacement of the directory that a killed run had committed
///    (crate::output::OutputDir's switch), and drop the staging a killed run left
/// 4. claim: the directory may receive this run (one check for every command)
/// ```
///
/// Returns the lock (held by the caller until its last write) and the manifest the
/// directory holds, if any.
pub(crate) fn open_run_dir(
    dir: &Path,
    command: &str,
    mode: Mode,
    resumable: bool,
) -> Result<(RunLock, Option<Manifest>), Error> {
    if dir.as_os_str().is_empty() {
        return Err(usage("--output", "an empty path is not a directory".into()));
    }
    crate::output::nofollow::refuse_symlinks(dir)?;
    if dir.exists() && !dir.is_dir() {
        return Err(usage(
            "--output",
            format!("{} exists and is not a directory", dir.display()),
        ));
    }
    if mode == Mode::Resume && !dir.join(JOURNAL_DIR).join(MANIFEST_FILE).is_file() {
        return Err(no_run_to_resume(dir));
    }
    fs::create_dir_all(dir.join(JOURNAL_DIR)).map_err(|e| Error::io(dir, e))?;
    // Everything from here on happens under the directory's lock, the check included.
    let lock = RunLock::acquire(dir)?;
    crate::output::outdir::recover(dir)?;
    let old = claim(dir, command, mode, resumable)?;
    Ok((lock, old))
}

impl Journal {
    /// Opens the run directory `dir` for a run of `identity` writing the result files
    /// `files` (relative paths, directly in `dir`).
    ///
    /// The directory's [`RunLock`] is taken first and held until the journal is dropped
    /// (after [`Journal::finish`]): a second writer is refused while this one runs.
    ///
    /// Edge cases: a directory in use, whatever [`claim`] refuses, and [`Mode::Resume`]
    /// on a run of another format, another identity, or with a data file that does not
    /// match its recorded length and checksum (edited, cut, replaced), are
    /// [`Error::Usage`] errors naming `--output` / `--resume` (exit code 2), and change
    /// nothing.
    pub fn open(
        dir: &Path,
        identity: &RunIdentity,
        files: &[&str],
        mode: Mode,
    ) -> Result<Self, Error> {
        let (lock, old) = open_run_dir(dir, &identity.command, mode, true)?;
        let mut names: Vec<String> = files.iter().map(|s| s.to_string()).collect();
        names.push(format!("{JOURNAL_DIR}/{RECORDS_FILE}"));
        match mode {
            Mode::Fresh | Mode::Force => Self::start(dir, identity, &names, lock),
            Mode::Resume => {
                let Some(manifest) = old else {
                    return Err(no_run_to_resume(dir));
                };
                if manifest.format != MANIFEST_FORMAT {
                    return Err(usage(
                        "--resume",
                        format!(
                            "{} was written in journal format {}, this trigrasp writes {}",
                            dir.display(),
                            manifest.format,
                            MANIFEST_FORMAT
                        ),
                    ));
                }
                if manifest.identity != *identity || manifest.identity_hash != identity.hash() {
                    return Err(usage(
                        "--resume",
                        format!(
                            "{} was made by a different run ({} differs); rerun it without \
                             --resume into another directory",
                            dir.display(),
                            identity.difference(&manifest.identity)
                        ),
                    ));
                }
                if manifest.journal_dropped {
                    return Err(usage(
                        "--resume",
                        format!(
                            "{} holds a finished run whose journal was dropped: its results \
                             are final and there is nothing to resume (--force makes it again)",
                            dir.display()
                        ),
                    ));
                }
                if manifest.units_done == 0 && !manifest.complete {
                    // Nothing of the run is committed, not even what it writes before its
                    // first unit (CSV headers): start it again, as a fresh run would.
                    return Self::start(dir, identity, &names, lock);
                }
                // Every committed byte is checked before anything changes: the appended
                // files' committed prefixes, the side files whole.
                let mut hashers = Vec::new();
                for (n, sum) in &manifest.files {
                    let whole = !names.contains(n);
                    let h = crate::output::checksum::verify(&dir.join(n), sum, whole, "--resume")?;
                    hashers.push((n.clone(), h));
                }
                remove_stray_temps(dir, true)?;
                remove_stray_temps(&dir.join(JOURNAL_DIR), true)?;
                let mut writers = Vec::new();
                for n in &names {
                    let (committed, hasher) = manifest
                        .files
                        .get(n)
                        .zip(hashers.iter().find(|(m, _)| m == n).map(|(_, h)| h.clone()))
                        .ok_or_else(|| {
                            usage("--resume", format!("the manifest does not list {n}"))
                        })?;
                    let p = dir.join(n);
                    crate::output::nofollow::refuse_symlink(&p)?;
                    let f = OpenOptions::new()
                        .append(true)
                        .open(&p)
                        .map_err(|e| Error::io(&p, e))?;
                    // Drop the torn tail of the batch that was being written.
                    f.set_len(committed.len).map_err(|e| Error::io(&p, e))?;
                    let file = SummedFile::new(f, hasher, committed.len);
                    writers.push((n.clone(), BufWriter::with_capacity(1 << 16, file)));
                }
                Ok(Self {
                    dir: dir.to_path_buf(),
                    manifest,
                    writers,
                    started: false,
                    keep_records: true,
                    write_records: true,
                    _lock: lock,
                })
            }
        }
    }

    /// A run from nothing: the manifest (no unit done), then every file truncated.
    fn start(
        dir: &Path,
        identity: &RunIdentity,
        names: &[String],
        lock: RunLock,
    ) -> Result<Self, Error> {
        fs::create_dir_all(dir.join(JOURNAL_DIR)).map_err(|e| Error::io(dir, e))?;
        remove_stray_temps(dir, true)?;
        remove_stray_temps(&dir.join(JOURNAL_DIR), true)?;
        let manifest = Manifest {
            format: MANIFEST_FORMAT,
            identity_hash: identity.hash(),
            identity: identity.clone(),
            units_done: 0,
            complete: false,
            files: names
                .iter()
                .map(|n| (n.clone(), FileSum::of(b"")))
                .collect(),
            extra: serde_json::Value::Null,
            journal_dropped: false,
        };
        // The manifest first: a crash between it and the truncation leaves a resumable
        // empty run (which a resume starts again), never a "complete" one with truncated
        // files.
        write_manifest(dir, &manifest)?;
        let mut writers = Vec::new();
        for n in names {
            let p = dir.join(n);
            crate::output::nofollow::refuse_symlink(&p)?;
            let f = File::create(&p).map_err(|e| Error::io(&p, e))?;
            let file = SummedFile::new(f, blake3::Hasher::new(), 0);
            writers.push((n.clone(), BufWriter::with_capacity(1 << 16, file)));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            manifest,
            writers,
            started: true,
            keep_records: true,
            write_records: true,
            _lock: lock,
        })
    }

    /// Whether the run starts from nothing (a fresh run, or a resumed one that had
    /// committed nothing): the command writes what precedes its first unit (headers)
    /// and commits it. Otherwise it continues after [`Journal::units_done`] units.
    pub fn started(&self) -> bool {
        self.started
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Keeps a copy of the scenario's bytes in the journal ([`SCENARIO_FILE`]), written
    /// atomically.
    pub fn save_scenario(&mut self, source: &[u8]) -> Result<(), Error> {
        self.write_side(&format!("{JOURNAL_DIR}/{SCENARIO_FILE}"), source)
    }

    /// Writes the side file `name` (a path relative to the directory: a disagreement
    /// file, a chart…) atomically, and records its length and checksum for the next
    /// commit.
    pub fn write_side(&mut self, name: &str, bytes: &[u8]) -> Result<(), Error> {
        write_file_atomic(&self.dir.join(name), bytes)?;
        self.manifest
            .files
            .insert(name.to_string(), FileSum::of(bytes));
        Ok(())
    }

    /// Records the length and checksum of the file `name` (relative to the directory),
    /// written whole by the command itself, for the next commit.
    pub fn seal(&mut self, name: &str) -> Result<(), Error> {
        let sum = crate::output::checksum::sum_file(&self.dir.join(name))?;
        self.manifest.files.insert(name.to_string(), sum);
        Ok(())
    }

    /// Forgets the side file `name` (removed by the command): the next commit no longer
    /// lists it.
    pub fn forget(&mut self, name: &str) {
        self.manifest.files.remove(name);
    }

    /// The records file's path.
    pub fn records_path(&self) -> PathBuf {
        self.dir.join(JOURNAL_DIR).join(RECORDS_FILE)
    }

    /// The identity the run was opened with.
    pub fn identity(&self) -> &RunIdentity {
        &self.manifest.identity
    }

    /// Units whose output is committed: where a resumed run continues.
    pub fn units_done(&self) -> u64 {
        self.manifest.units_done
    }

    /// The command's state as of the last commit (`null` before the first).
    pub fn extra(&self) -> &serde_json::Value {
        &self.manifest.extra
    }

    /// The appending writer of result file `name` (one of those given to
    /// [`Journal::open`]).
    pub fn writer(&mut self, name: &str) -> Result<&mut dyn Write, Error> {
        let dir = self.dir.clone();
        self.writers
            .iter_mut()
            .find(|(n, _)| n == name)
            .map(|(_, w)| w as &mut dyn Write)
            .ok_or_else(|| Error::io(dir.join(name), std::io::Error::other("not a result file")))
    }

    /// Appends one state record (one JSON line) for a finished unit.
    pub fn record<T: Serialize>(&mut self, value: &T) -> Result<(), Error> {
        if !self.write_records {
            return Ok(());
        }
        let name = format!("{JOURNAL_DIR}/{RECORDS_FILE}");
        let path = self.dir.join(&name);
        let w = self.writer(&name)?;
        serde_json::to_writer(&mut *w, value)
            .map_err(|e| Error::io(&path, std::io::Error::other(e)))?;
        w.write_all(b"\n").map_err(|e| Error::io(&path, e))
    }

    /// The committed state records, in order (call before writing new ones).
    pub fn records<T: DeserializeOwned>(&self) -> Result<Vec<T>, Error> {
        let path = self.dir.join(JOURNAL_DIR).join(RECORDS_FILE);
        let f = File::open(&path).map_err(|e| Error::io(&path, e))?;
        let mut out = Vec::new();
        for (i, line) in BufReader::new(f).lines().enumerate() {
            let line = line.map_err(|e| Error::io(&path, e))?;
            out.push(serde_json::from_str(&line).map_err(|e| Error::Line {
                file: path.display().to_string(),
                line: i as u64 + 1,
                problem: format!("damaged journal record ({e})"),
            })?);
        }
        Ok(out)
    }

    /// Makes everything written so far durable and records `units_done` and `extra` in
    /// the manifest (see the module docs for the order of operations).
    pub fn commit(&mut self, units_done: u64, extra: serde_json::Value) -> Result<(), Error> {
        for (name, w) in &mut self.writers {
            let p = self.dir.join(&*name);
            w.flush().map_err(|e| Error::io(&p, e))?;
            let f = w.get_ref();
            f.file.sync_data().map_err(|e| Error::io(&p, e))?;
            self.manifest.files.insert(name.clone(), f.sum());
        }
        self.manifest.units_done = units_done;
        self.manifest.extra = extra;
        write_manifest(&self.dir, &self.manifest)
    }

    /// The last commit: as [`Journal::commit`], and marks the run complete; then, after
    /// [`Journal::drop_records_at_finish`], drops the records file.
    ///
    /// ```text
    /// dropping: 1. the complete manifest with its records (a finished run as any other)
    ///           2. the manifest without them, journal_dropped (atomic rename, fsync)
    ///           3. the records file unlinked
    /// ```
    ///
    /// A kill between 2 and 3 leaves an unlisted records file, which nothing reads (a
    /// resume and a merge of the run are refused, whatever its bytes).
    pub fn finish(mut self, units_done: u64, extra: serde_json::Value) -> Result<(), Error> {
        self.manifest.complete = true;
        self.commit(units_done, extra)?;
        if self.keep_records {
            return Ok(());
        }
        let name = format!("{JOURNAL_DIR}/{RECORDS_FILE}");
        self.manifest.files.remove(&name);
        self.manifest.journal_dropped = true;
        write_manifest(&self.dir, &self.manifest)?;
        self.writers.retain(|(n, _)| *n != name);
        let path = self.dir.join(&name);
        match fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(&path, e)),
            _ => Ok(()),
        }
    }

    /// Makes [`Journal::finish`] drop the records file of the finished run, for a run
    /// nobody will resume or merge (a merged run, a whole run that need not be kept
    /// resumable): its results and their checksums stay; the records, about 15 bytes
    /// per grasp and half-angle of a sweep and 560 per grasp of a validate run, go.
    pub fn drop_records_at_finish(&mut self) {
        self.keep_records = false;
    }

    /// Writes no records at all ([`Journal::record`] does nothing) and drops the empty
    /// records file at [`Journal::finish`]: for a run written in one go into a staging
    /// directory that a crash discards (a merge), never for one that may be resumed.
    pub fn skip_records(&mut self) {
        self.keep_records = false;
        self.write_records = false;
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, fsynced,
/// then renamed over `path`. For side files (one per disagreement, a plot…) that must
/// appear whole or not at all.
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    crate::output::nofollow::refuse_symlink(path)?;
    let mut tmp = locked_temp_file(&dir)?;
    tmp.write_all(bytes).map_err(|e| Error::io(path, e))?;
    tmp.as_file().sync_data().map_err(|e| Error::io(path, e))?;
    tmp.persist(path).map_err(|e| Error::io(path, e.error))?;
    Ok(())
}

fn no_run_to_resume(dir: &Path) -> Error {
    usage(
        "--resume",
        format!(
            "{} holds no run to resume (no {JOURNAL_DIR}/{MANIFEST_FILE})",
            dir.display()
        ),
    )
}

fn usage(option: &str, problem: String) -> Error {
    Error::Usage {
        option: option.into(),
        problem,
    }
}

impl Manifest {
    /// The manifest of the run directory `dir`, if it has one.
    ///
    /// Edge cases: a damaged manifest is an [`Error::Key`] error.
    ///
    /// ```
    /// let d = tempfile::tempdir()?;
    /// assert!(trigrasp::output::journal::Manifest::read(d.path())?.is_none());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn read(dir: &Path) -> Result<Option<Manifest>, Error> {
        read_manifest(dir)
    }
}

fn read_manifest(dir: &Path) -> Result<Option<Manifest>, Error> {
    let path = dir.join(JOURNAL_DIR).join(MANIFEST_FILE);
    if !path.exists() {
        return Ok(None);
    }
    let text = crate::output::io::read_bounded(&path, MAX_MANIFEST_BYTES)?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| Error::Key {
            file: path.display().to_string(),
            key: "manifest".into(),
            problem: format!("damaged ({e}); remove the directory and start again"),
        })
}

fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), Error> {
    let path = dir.join(JOURNAL_DIR).join(MANIFEST_FILE);
    let mut text =
        serde_json::to_string_pretty(m).map_err(|e| Error::io(&path, std::io::Error::other(e)))?;
    text.push('\n');
    write_file_atomic(&path, text.as_bytes())?;
    // The rename is durable once the directory is.
    #[cfg(unix)]
    if let Ok(d) = File::open(dir.join(JOURNAL_DIR)) {
        d.sync_all().map_err(|e| Error::io(dir, e))?;
    }
    Ok(())
}
